//! Handoffs (ours, issue 30): a valid sequential plan whose every action one arm can make.
//!
//! An action whose pick point (where its object stands) and place point no single arm
//! reaches becomes a chain: the shortest chain of arms over the overlap graph (two arms
//! linked when their reaches share a point; one link with two arms, more with three or more
//! arms in a row), and per link an action to a **buffer pose inside the overlap** of the two
//! arms (marked as the handoff) or, when no such pose is free, a **direct transfer**
//! ([`crate::ActionKind::Handover`]: the object held in the air at a transfer point both
//! reach, the shortest detour, on the chain's last link the shortest whose release keeps the
//! arms apart, see `release_apart`, taken over by the next action), then the original action
//! from there. The buffer pose is free in the arrangement at that point of the plan:
//! inside the workspace, within both arms' reach, clear of every object standing then (the
//! moving object excepted: it is held). Nothing else needs it to stay free, because the next
//! action of the plan takes the object on at once. Candidates are a grid over the box of the
//! two reach regions' overlap (within the workspace; when none is free, a finer grid over the
//! part of that box where the object fits on the table), tried in order of the detour
//! `|pick - b| + |b - place|`; a candidate clear of every later place of another object is
//! preferred (no later action then has to wait for the second arm to clear it, and the arm
//! that placed it can leave for its next action before the other one arrives). The result is
//! replayed by [`crate::validate`].

use super::{ArmModel, ScheduleError};
use crate::execution::dist;
use crate::geometry::Footprint;
use crate::model::{Instance, Pose};
use crate::plan::{Action, ActionKind};
use crate::scene::Scene;
use crate::types::Arm;

/// Grid points per side of an overlap box at most (so at most this squared candidates).
const GRID_MAX: usize = 64;
/// Earlier handoffs whose buffer points a new one keeps away from when it can.
const RECENT: usize = 4;

/// Whether `arm` reaches the point `p` within the instance's tolerance.
pub(crate) fn arm_reaches(instance: &Instance, arm: &Arm, p: (f64, f64)) -> bool {
    arm.reach.out_by(arm.base, p.0, p.1) <= instance.tolerance()
}

/// The arms (indices) that reach `p`.
pub(crate) fn reaching(instance: &Instance, arms: &[Arm], p: (f64, f64)) -> Vec<usize> {
    (0..arms.len())
        .filter(|&a| arm_reaches(instance, &arms[a], p))
        .collect()
}

/// When a handoff goes hand to hand ([`crate::ActionKind::Handover`]) rather than through a
/// free pose on the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Transfers {
    /// Only when the overlap has no free table pose (the default, [`TRANSFERS`]).
    Fallback,
    /// Always (every handoff a direct transfer): the alternative the measurement compares
    /// (`arms_measurement` in the tests), not used by the schedulers.
    #[cfg_attr(not(test), allow(dead_code))]
    Always,
}

/// The policy [`insert_handoffs`] follows (docs/RESULTS.md, "Direct transfers").
pub(crate) const TRANSFERS: Transfers = Transfers::Fallback;

/// `actions` with a handoff for every move no single arm makes, and per action of the result
/// whether it is the first half of a handoff: the shortest chain of arms from one reaching
/// the pick point to one reaching the place point over the arms' overlap graph (two arms are
/// linked when some point of the table lies in both reaches), one handoff per link, each
/// through a free table pose in that overlap or a direct transfer as `transfers` says (a
/// transfer needs no free pose: it only fails when the chain does not exist). Err names the
/// object whose move has no chain, or a pose no arm reaches.
pub(crate) fn insert_handoffs_with(
    instance: &Instance,
    actions: &[Action],
    transfers: Transfers,
) -> Result<(Vec<Action>, Vec<bool>), ScheduleError> {
    let arms = instance.robot().arm_list();
    let scene = Scene::new(instance);
    let mut poses: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
    let (mut out, mut marks) = (
        Vec::with_capacity(actions.len()),
        Vec::with_capacity(actions.len()),
    );
    let mut chosen: Vec<(f64, f64)> = Vec::new();
    let mut links = Links::new(instance, &arms);
    for (k, a) in actions.iter().enumerate() {
        let from = poses[a.object];
        let (p, q) = ((from.x, from.y), (a.to.x, a.to.y));
        let id = instance.objects()[a.object].id;
        let (at_p, at_q) = (reaching(instance, &arms, p), reaching(instance, &arms, q));
        if at_p.is_empty() || at_q.is_empty() {
            let (x, y) = if at_p.is_empty() { p } else { q };
            return Err(ScheduleError::Unreachable { object: id, x, y });
        }
        if !at_p.iter().any(|i| at_q.contains(i)) {
            let chain = links.chain(&at_p, &at_q).ok_or(ScheduleError::NoHandoffPose {
                object: id,
                overlap: false,
            })?;
            let later: Vec<Footprint> = actions[k + 1..]
                .iter()
                .filter(|l| l.object != a.object)
                .map(|l| scene.footprint(l.object, l.to))
                .collect();
            let mut cur = p;
            for leg in chain.windows(2) {
                let (giver, taker) = ([leg[0]], [leg[1]]);
                let table = match transfers {
                    Transfers::Fallback => {
                        buffer_pose(&scene, &arms, &poses, a, cur, &giver, &taker, &later, &chosen)
                    }
                    Transfers::Always => None,
                };
                let step = match table {
                    Some(b) => {
                        chosen.push((b.x, b.y));
                        Action {
                            object: a.object,
                            to: b,
                            kind: ActionKind::Buffer,
                        }
                    }
                    None => {
                        // In the air: any point both reach (no free space needed), the
                        // shortest detour of the coarse grid, else of the fine one; on the
                        // chain's last link one whose release keeps the arms apart first.
                        let grids: Vec<_> = [false, true]
                            .into_iter()
                            .map(|fine| candidates(&scene, &arms, a, cur, &giver, &taker, fine))
                            .collect();
                        let last = leg[1] == *chain.last().expect("a chain");
                        let apart =
                            |x: (f64, f64)| !last || release_apart(instance, &arms, leg[0], leg[1], x, q);
                        let x = grids
                            .iter()
                            .flatten()
                            .map(|c| c.1)
                            .find(|&x| apart(x))
                            .or_else(|| grids.iter().flatten().next().map(|c| c.1))
                            .ok_or(ScheduleError::NoHandoffPose {
                                object: id,
                                overlap: true,
                            })?;
                        Action {
                            object: a.object,
                            to: Pose::new(x.0, x.1, a.to.theta),
                            kind: ActionKind::Handover,
                        }
                    }
                };
                out.push(step);
                marks.push(true);
                poses[a.object] = step.to;
                cur = (step.to.x, step.to.y);
            }
        }
        out.push(*a);
        // A transfer already in the plan is a handoff (its mark is required).
        marks.push(a.kind == ActionKind::Handover);
        poses[a.object] = a.to;
    }
    if out.len() > actions.len() {
        crate::validate(instance, &out).map_err(ScheduleError::InvalidPlan)?;
    }
    Ok((out, marks))
}

/// Whether a direct transfer at `x` from arm `giver` to arm `taker`, whose taker carries the
/// object on to `next`, keeps the two arms apart once the giver lets go: from then the taker
/// carries from its exchange point to `next` while the giver (a handoff's first half)
/// retreats home from its own, both at once whatever the schedule's times, so the pair must
/// stay the separation plus the tolerance apart (what the schedulers require) throughout. A
/// `next` within the exchange offset of `x` on the taker's side sends the taker back toward
/// the giver: no start of the transfer would keep the separation (issue 30's "no start
/// keeps the arms at their separation" on a valid plan).
pub(crate) fn release_apart(
    instance: &Instance,
    arms: &[Arm],
    giver: usize,
    taker: usize,
    x: (f64, f64),
    next: (f64, f64),
) -> bool {
    let robot = instance.robot();
    if robot.arm_separation <= 0.0 {
        return true;
    }
    let d = super::exchange_offset(instance);
    let (g, t) = super::exchange_points(arms[giver].base, arms[taker].base, x, d, instance.tolerance());
    let (mg, mt) = (
        ArmModel::of(robot, &arms[giver]),
        ArmModel::of(robot, &arms[taker]),
    );
    let giver_path = [(0.0, g), (mg.home_from(g), mg.home)];
    let taker_path = [(0.0, t), (dist(t, next) / mt.speed, next)];
    super::closest_approach(&giver_path, &taker_path).0 >= robot.arm_separation + instance.tolerance()
}

/// Grid points per side of the test whether two arms' reaches share a point.
const LINK_GRID: usize = 16;

/// The arms' overlap graph, its edges computed when first asked.
struct Links<'a> {
    instance: &'a Instance,
    arms: &'a [Arm],
    known: Vec<Option<bool>>,
}

impl<'a> Links<'a> {
    fn new(instance: &'a Instance, arms: &'a [Arm]) -> Links<'a> {
        Links {
            instance,
            arms,
            known: vec![None; arms.len() * arms.len()],
        }
    }

    /// Whether arms `i` and `j` both reach some point of a grid over their overlap box.
    fn linked(&mut self, i: usize, j: usize) -> bool {
        let n = self.arms.len();
        let (instance, arms) = (self.instance, self.arms);
        *self.known[i * n + j].get_or_insert_with(|| {
            let Some(c) = overlap_box(instance, &arms[i], &arms[j]) else {
                return false;
            };
            let at = |lo: f64, hi: f64, s: usize| lo + (hi - lo).max(0.0) * s as f64 / LINK_GRID as f64;
            (0..=LINK_GRID).any(|sx| {
                (0..=LINK_GRID).any(|sy| {
                    let b = (at(c[0], c[1], sx), at(c[2], c[3], sy));
                    arm_reaches(instance, &arms[i], b) && arm_reaches(instance, &arms[j], b)
                })
            })
        })
    }

    /// The shortest chain of arms (breadth first, lowest arms first) from one of `from` to
    /// one of `to`, both ends included; `None` when the graph does not connect them.
    fn chain(&mut self, from: &[usize], to: &[usize]) -> Option<Vec<usize>> {
        let n = self.arms.len();
        let mut prev: Vec<Option<usize>> = vec![None; n];
        let mut seen = vec![false; n];
        let mut queue: std::collections::VecDeque<usize> = from.iter().copied().collect();
        for &a in from {
            seen[a] = true;
        }
        while let Some(a) = queue.pop_front() {
            if to.contains(&a) {
                let mut chain = vec![a];
                while let Some(b) = prev[*chain.last().expect("non-empty")] {
                    chain.push(b);
                }
                chain.reverse();
                return Some(chain);
            }
            for b in 0..n {
                if !seen[b] && self.linked(a, b) {
                    seen[b] = true;
                    prev[b] = Some(a);
                    queue.push_back(b);
                }
            }
        }
        None
    }
}

/// The box where arms `a` and `b` may both reach, within the workspace: the intersection of
/// their reach regions' boxes (the whole table for [`crate::Reach::Table`]); `None` when
/// empty.
fn overlap_box(instance: &Instance, a: &Arm, b: &Arm) -> Option<[f64; 4]> {
    let ws = instance.workspace();
    let table = [0.0, ws.width, 0.0, ws.height];
    let t = instance.tolerance();
    let clip = |r: Option<[f64; 4]>, c: [f64; 4]| {
        let r = r.unwrap_or(table);
        [c[0].max(r[0]), c[1].min(r[1]), c[2].max(r[2]), c[3].min(r[3])]
    };
    let c = clip(b.reach.bounds(b.base), clip(a.reach.bounds(a.base), table));
    (c[0] <= c[1] + t && c[2] <= c[3] + t).then_some(c)
}

/// A free pose for `action`'s object inside the overlap of an arm of `at_p` and one of
/// `at_q` (see the module's documentation), the nearest detour first; clear of `later` (the
/// later places of other objects) when any candidate is.
#[allow(clippy::too_many_arguments)]
fn buffer_pose(
    scene: &Scene,
    arms: &[Arm],
    poses: &[Pose],
    action: &Action,
    p: (f64, f64),
    at_p: &[usize],
    at_q: &[usize],
    later: &[Footprint],
    chosen: &[(f64, f64)],
) -> Option<Pose> {
    let first = |fine| {
        let candidates = candidates(scene, arms, action, p, at_p, at_q, fine);
        free_candidate(scene, poses, action, later, chosen, &candidates)
    };
    first(false).or_else(|| first(true))
}

/// The candidate buffer points of [`buffer_pose`], the nearest detour first: a grid over each
/// overlap box with a quarter of the object's size as its step, or (`fine`) over the part of
/// the box where the object fits on the table with a sixteenth (a free gap narrower than the
/// coarse step, or at the table's edge, is found).
fn candidates(
    scene: &Scene,
    arms: &[Arm],
    action: &Action,
    p: (f64, f64),
    at_p: &[usize],
    at_q: &[usize],
    fine: bool,
) -> Vec<(f64, (f64, f64), usize, usize)> {
    let instance = scene.instance;
    let q = (action.to.x, action.to.y);
    let b = scene.footprint(action.object, action.to).aabb();
    let size = (b.max[0] - b.min[0])
        .min(b.max[1] - b.min[1])
        .max(instance.tolerance());
    // How far the footprint reaches beyond its reference point on each side.
    let (left, right) = (q.0 - b.min[0], b.max[0] - q.0);
    let (below, above) = (q.1 - b.min[1], b.max[1] - q.1);
    let ws = instance.workspace();
    let mut candidates: Vec<(f64, (f64, f64), usize, usize)> = Vec::new();
    for &i in at_p {
        for &j in at_q {
            let Some(mut c) = overlap_box(instance, &arms[i], &arms[j]) else {
                continue;
            };
            if fine {
                c = [
                    c[0].max(left),
                    c[1].min(ws.width - right),
                    c[2].max(below),
                    c[3].min(ws.height - above),
                ];
                if c[0] > c[1] || c[2] > c[3] {
                    continue;
                }
            }
            let step = if fine { size / 16.0 } else { size / 4.0 };
            let axis = |lo: f64, hi: f64| -> Vec<f64> {
                let hi = hi.max(lo);
                let steps = (((hi - lo) / step).ceil() as usize).clamp(1, GRID_MAX - 1);
                (0..=steps)
                    .map(|s| lo + (hi - lo) * s as f64 / steps as f64)
                    .collect()
            };
            for &x in &axis(c[0], c[1]) {
                for &y in &axis(c[2], c[3]) {
                    let b = (x, y);
                    if arm_reaches(instance, &arms[i], b) && arm_reaches(instance, &arms[j], b) {
                        candidates.push((dist(p, b) + dist(b, q), b, i, j));
                    }
                }
            }
        }
    }
    candidates.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(a.1.0.total_cmp(&b.1.0))
            .then(a.1.1.total_cmp(&b.1.1))
    });
    candidates
}

/// The first of `candidates` free for `action`'s object (see [`buffer_pose`]), by tiers of
/// spacing from the recent buffer points and clearance of `later`.
fn free_candidate(
    scene: &Scene,
    poses: &[Pose],
    action: &Action,
    later: &[Footprint],
    chosen: &[(f64, f64)],
    candidates: &[(f64, (f64, f64), usize, usize)],
) -> Option<Pose> {
    let instance = scene.instance;
    let sep = instance.robot().arm_separation;
    let recent = &chosen[chosen.len().saturating_sub(RECENT)..];
    // (spacing from the recent handoffs' buffer points, clear of later places), best first.
    const TIERS: [(f64, bool); 5] = [(2.0, true), (1.0, true), (1.0, false), (0.0, true), (0.0, false)];
    let free = |b: (f64, f64), (spacing, strict): (f64, bool)| -> Option<Pose> {
        if recent.iter().any(|&c| dist(c, b) < spacing * sep) {
            return None;
        }
        let pose = Pose::new(b.0, b.1, action.to.theta);
        let f = scene.footprint(action.object, pose);
        if !scene.inside(&f) || !scene.reaches(&pose) {
            return None;
        }
        let clear = poses
            .iter()
            .enumerate()
            .filter(|&(o, _)| o != action.object)
            .all(|(o, &at)| !scene.overlap(&f, &scene.footprint(o, at)));
        let spare = !strict || later.iter().all(|l| !scene.overlap(&f, l));
        (clear && spare).then_some(pose)
    };
    TIERS
        .into_iter()
        .find_map(|tier| candidates.iter().find_map(|c| free(c.1, tier)))
}
