//! The improvement phase of `auto`: better valid plans from the incumbent until it meets the
//! objective's lower bound, the budget ends or `improvement_patience` steps in a row find
//! nothing ([`Schedule`] orders the steps). Under `weighted`, "better" is a smaller weighted
//! action count (fewer actions breaking ties) and the bound is the weighted one; under
//! `travel` and `time`, a shorter tour or execution time with no more actions, and no bound
//! stops the phase (the action bound says nothing about the tour).
//!
//! Five operators, each producing a candidate that the validator replays before it may
//! replace the incumbent:
//! - **buffer-visit removal**: an object that goes to a buffer and later on moves either
//!   straight to its next pose at once, or stays where it was until that later move, when the
//!   actions in between allow it (checked pose against pose, then the whole plan replayed);
//! - **buffer re-choice**: buffer poses that cover goals filled later move to poses covering
//!   fewer, so that more buffer visits can go ([`rechoose_buffers`]);
//! - **window re-plan**: the arrangements before and after a stretch of the plan around a
//!   buffer visit are planned between afresh, and a shorter stretch is spliced in;
//! - **window repair**: destroy and repair where buffer visits cluster, the window closed over
//!   the visits begun in it and skipped when it meets its sub-problem's lower bound
//!   ([`repair`]);
//! - **re-plan**: a member of the portfolio plans the whole instance again with a fresh seed.

use rand::RngExt;

use super::repair::{rechoose_buffers, repair};
use super::{Auto, Effort, Member};
use crate::config::AutoConfig;
use crate::execution::{Objective, weighted_actions};
use crate::finish::{Checked, check_actions, cleaned_actions, to_moves};
use crate::geometry::Aabb;
use crate::geometry::grid::Grid;
use crate::model::{Arrangement, Instance, Pose};
use crate::plan::Move;
use crate::plan::{Action, ActionKind, Improvement};
use crate::run::{Best, Claim, Stop};
use crate::travel::shorten_tour;
use crate::validate::Summary;

/// Smallest caps of a whole re-plan of `objects` objects.
fn min_replan(config: &AutoConfig, objects: usize) -> Effort {
    Effort {
        expansions: config.min_replan_expansions,
        checks: config.min_replan_checks + config.min_replan_checks_per_object * objects as u64,
    }
}

/// One step of the improvement phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Step {
    /// Buffer-visit removal on the incumbent.
    RemoveVisits,
    /// Buffer poses re-chosen to free goals filled later, then buffer-visit removal (see
    /// [`rechoose_buffers`]).
    Rebuffer,
    /// A window re-plan by the `k`-th TRLB member.
    Window(usize),
    /// A destroy-and-repair window where buffers cluster, re-planned by the `k`-th TRLB
    /// member (see [`repair`]).
    Repair(usize),
    /// A whole re-plan by the `k`-th member.
    Replan(usize),
}

/// The schedule of steps: repair `2k`, window re-plan `k`, repair `2k + 1` and whole re-plan
/// `k` for k = 1, 2, ... (members taken in turn), where a due buffer-visit removal and
/// buffer re-choice (at the start and after every improvement) take the places of the next
/// two steps. Repairs come twice
/// as often as the others: each costs a search on a sub-problem of a few objects.
pub(super) struct Schedule {
    rotation: Box<dyn Iterator<Item = Step>>,
    /// The steps due before the rotation goes on, the next one last.
    due: Vec<Step>,
}

impl Schedule {
    /// The schedule over `windows` TRLB members and `replans` members (at least one).
    pub(super) fn new(windows: usize, replans: usize) -> Schedule {
        let replan = move |k: usize| Step::Replan(k % replans);
        let rotation: Box<dyn Iterator<Item = Step>> = match windows {
            0 => Box::new((0..).map(replan)),
            w => Box::new(std::iter::once(replan(0)).chain((1..).flat_map(move |k| {
                [
                    Step::Repair(2 * k % w),
                    Step::Window(k % w),
                    Step::Repair((2 * k + 1) % w),
                    replan(k),
                ]
            }))),
        };
        Schedule {
            rotation,
            due: vec![Step::Rebuffer, Step::RemoveVisits],
        }
    }

    /// An improvement was accepted: buffer-visit removal is due again.
    pub(super) fn improved(&mut self) {
        self.due = vec![Step::Rebuffer, Step::RemoveVisits];
    }
}

impl Iterator for Schedule {
    type Item = Step;

    fn next(&mut self) -> Option<Step> {
        let step = self.rotation.next()?;
        Some(self.due.pop().unwrap_or(step))
    }
}

/// Improves `best` (found with `first_cost` of effort) as far as the budget and the
/// patience allow, until it meets `bound`; never returns a worse plan than `best` for the
/// objective. `Err` when the validator rejects a candidate (a bug, reported).
pub(super) fn improve(
    auto: &mut Auto,
    portfolio: &[Member],
    mut best: Best,
    first_cost: Effort,
    start: &Arrangement,
    goal: &Arrangement,
    bound: &Bound,
) -> Result<Best, Stop> {
    let config = auto.config;
    let floor = min_replan(config, auto.run.scene.instance.len());
    let mut replan_caps = vec![first_cost.times(config.replan_factor).max(floor); portfolio.len()];
    let window_cap = Effort {
        expansions: config.window_expansions,
        checks: first_cost.checks.max(config.min_replan_checks / 4),
    };
    let trlb: Vec<&Member> = portfolio
        .iter()
        .filter(|m| matches!(m, Member::Trlb(_)))
        .collect();
    let mut stale = 0usize;
    let mut schedule = Schedule::new(trlb.len(), portfolio.len());
    while stale < config.improvement_patience
        && !bound.met(auto.run.scene.instance, &best.actions)
        && auto.limit().is_none()
    {
        let Some(step) = schedule.next() else { break };
        let candidate = match step {
            Step::RemoveVisits => {
                let a = polished(auto, best.actions.clone());
                (a.len() < best.actions.len()).then(|| (a, "buffer-visit removal".to_string()))
            }
            Step::Rebuffer => {
                rechoose_buffers(auto, &best.actions).map(|a| (a, "buffer re-choice".to_string()))
            }
            Step::Window(k) => window(auto, trlb[k], &best.actions, window_cap)
                .map(|a| (a, format!("window re-plan ({})", trlb[k].label()))),
            Step::Repair(k) => repair(auto, trlb[k], &best.actions, window_cap),
            Step::Replan(k) => {
                let found = replan(auto, &portfolio[k], start, goal, replan_caps[k], &best.actions);
                if found.is_none() {
                    replan_caps[k] = replan_caps[k].times(2);
                }
                found.map(|a| (a, format!("re-plan ({})", portfolio[k].label())))
            }
        };
        let accepted = match candidate {
            Some((a, by)) => accept(auto, a, &best.actions, &by)?.map(|c| (c, by)),
            None => None,
        };
        match accepted {
            Some(((actions, summary), by)) => {
                best.trace.push(Improvement {
                    time_s: auto.elapsed_s(),
                    actions: summary.actions,
                    by,
                });
                best.actions = actions;
                best.summary = summary;
                stale = 0;
                schedule.improved();
            }
            None => stale += 1,
        }
    }
    // On small tables the time left goes to the optimal search once the steps stop paying:
    // the shortest plan among its candidate poses when it closes in time. Actions only: the
    // search minimises actions, not tours or weights.
    let small = auto.run.scene.instance.len() <= config.optimal_max_objects;
    if small
        && config.objective == Objective::Actions
        && !bound.met(auto.run.scene.instance, &best.actions)
        && auto.limit().is_none()
    {
        let by = "optimal search";
        match optimal_plan(auto, start, goal, &best.actions) {
            Searched::Shorter(a, claim) => {
                if let Some((actions, summary)) = accept(auto, a, &best.actions, by)? {
                    best.trace.push(Improvement {
                        time_s: auto.elapsed_s(),
                        actions: summary.actions,
                        by: by.to_string(),
                    });
                    best.actions = actions;
                    best.summary = summary;
                    best.claim = claim;
                }
            }
            Searched::Proved(claim) => best.claim = Some(claim),
            Searched::Nothing => {}
        }
    }
    Ok(best)
}

/// What the optimal-search step found.
enum Searched {
    /// A plan shorter than the incumbent (cleaned and polished), with the search's claim when
    /// it proved that plan shortest among its candidates.
    Shorter(Vec<Action>, Option<Claim>),
    /// No shorter plan over some level's candidates: the incumbent is optimal among them.
    Proved(Claim),
    /// Neither (the budget ended first).
    Nothing,
}

/// The `optimal` search from `start` to `goal` within what is left of the run's budget,
/// seeded with the incumbent's length as its upper bound (it only looks for shorter plans).
/// Only claims of optimality among candidates are kept: a cut search's frontier bound is not
/// carried into `auto`'s statistics.
fn optimal_plan(auto: &mut Auto, start: &Arrangement, goal: &Arrangement, incumbent: &[Action]) -> Searched {
    let instance = auto.run.scene.instance;
    let mut attempt = auto.run.attempt(auto.base.child());
    let found = crate::search::optimal_below(&mut attempt, start, goal, Some(incumbent.len()));
    attempt.set_nodes(0);
    auto.run.absorb(attempt);
    let Ok(found) = found else {
        return Searched::Nothing;
    };
    let claim = found.claim.filter(|c| c.optimal);
    match found.moves {
        Some(moves) => {
            let actions = polished(auto, cleaned_actions(instance, moves));
            if promising(auto, &actions, incumbent) {
                Searched::Shorter(actions, claim)
            } else {
                Searched::Nothing
            }
        }
        None => claim.map_or(Searched::Nothing, Searched::Proved),
    }
}

/// What the improvement phase stops at: the run's objective's lower bound.
pub(super) enum Bound {
    /// `actions`: a lower bound on any plan's actions.
    Actions(usize),
    /// `weighted`: a lower bound on any plan's weighted action count (objects off target
    /// plus a minimum-weight feedback vertex set's bound).
    Weighted(f64),
    /// `travel`, `time`: no bound is computed (meeting the action bound proves nothing about
    /// the tour), so the phase ends on the limit or the patience.
    Unknown,
}

impl Bound {
    /// True when `actions` is proven optimal for the run's objective by the bound.
    pub(super) fn met(&self, instance: &Instance, actions: &[Action]) -> bool {
        match *self {
            Bound::Weighted(w) => weighted_actions(instance, actions) <= w + margin(w),
            Bound::Actions(a) => actions.len() <= a,
            Bound::Unknown => false,
        }
    }
}

/// Slack of weighted comparisons (sums of floats in different orders).
fn margin(w: f64) -> f64 {
    1e-9 * w.abs().max(1.0)
}

/// True when `candidate` is worth comparing with `incumbent` for the objective: fewer
/// actions; under `weighted`, a smaller weighted action count, fewer actions breaking ties;
/// under `travel` and `time`, no more actions (its tour is compared after its travel pass).
pub(super) fn promising(auto: &Auto, candidate: &[Action], incumbent: &[Action]) -> bool {
    match auto.config.objective {
        Objective::Actions => candidate.len() < incumbent.len(),
        Objective::Travel | Objective::Time => candidate.len() <= incumbent.len(),
        // Under several arms a plan with more actions may have a shorter makespan.
        Objective::Makespan => true,
        Objective::Weighted => {
            let instance = auto.run.scene.instance;
            let (c, i) = (
                weighted_actions(instance, candidate),
                weighted_actions(instance, incumbent),
            );
            c < i - margin(i) || (c <= i + margin(i) && candidate.len() < incumbent.len())
        }
    }
}

/// True when `candidate` is better than `incumbent` for the objective (see [`promising`];
/// under `travel` and `time`: a smaller cost, actions breaking ties).
fn better(auto: &Auto, candidate: &[Action], incumbent: &[Action]) -> bool {
    match auto.config.objective {
        o @ (Objective::Travel | Objective::Time | Objective::Makespan) => {
            let instance = auto.run.scene.instance;
            promising(auto, candidate, incumbent) && o.cost(instance, candidate) < o.cost(instance, incumbent)
        }
        _ => promising(auto, candidate, incumbent),
    }
}

/// The validator's verdict on a candidate (made `by` an operator) better than `best`: its
/// actions and summary when valid and still better; `Err` when the validator rejects it.
pub(super) fn accept(
    auto: &Auto,
    actions: Vec<Action>,
    best: &[Action],
    by: &str,
) -> Result<Option<(Vec<Action>, Summary)>, Stop> {
    if !promising(auto, &actions, best) {
        return Ok(None);
    }
    // With travel or time, also better for it (after its travel pass); reordering cannot
    // change a weighted count.
    let actions = match auto.config.objective {
        Objective::Weighted => actions,
        _ => match for_objective(auto, actions, best) {
            Some(a) => a,
            None => return Ok(None),
        },
    };
    match check_actions(auto.run.scene.instance, actions, &auto.base) {
        Checked::Valid(a, s) if better(auto, &a, best) => Ok(Some((a, s))),
        // A bug of an operator: reported, never dropped.
        Checked::Invalid(v) => Err(Stop::Invalid(v, by.to_string())),
        _ => Ok(None),
    }
}

/// `candidate` as `auto`'s improvement phase compares it under the run's objective: itself
/// for `actions`; otherwise after the travel pass, and `None` unless better than `best` for
/// the objective (the validator checks it afterwards like every candidate).
fn for_objective(auto: &Auto, candidate: Vec<Action>, best: &[Action]) -> Option<Vec<Action>> {
    let objective = auto.config.objective;
    if objective == Objective::Actions {
        return Some(candidate);
    }
    let scene = &auto.run.scene;
    let shorter = match objective {
        Objective::Travel | Objective::Time | Objective::Makespan => {
            shorten_tour(scene, &candidate, &|| auto.limit().is_some())
        }
        _ => None,
    };
    let candidate = shorter.unwrap_or(candidate);
    let instance = scene.instance;
    (objective.cost(instance, &candidate) < objective.cost(instance, best)).then_some(candidate)
}

/// Clean-up (drop no-op moves, merge consecutive moves of one object) on actions.
pub(super) fn cleaned(instance: &Instance, actions: &[Action]) -> Vec<Action> {
    cleaned_actions(instance, to_moves(instance, actions))
}

/// Removes buffer visits where the actions around them allow; `None` when none can go.
///
/// One walk over the plan: at a buffer action of `o` whose next action puts it at `q`, `o`
/// goes straight to `q` when `q` is free now and no other object is placed over it before
/// that next action (which then goes), or else stays where it is when no placement before
/// that action covers its current pose (the buffer action goes). Grids of the current poses
/// and of the plan's placements answer both questions from the footprints nearby, so a walk
/// costs about linear time in the plan's length, not the product of visits and objects.
pub(super) fn remove_buffer_visits(auto: &Auto, actions: &[Action]) -> Option<Vec<Action>> {
    let instance = auto.run.scene.instance;
    let scene = &auto.run.scene;
    let m = actions.len();
    let mut acts = actions.to_vec();
    let mut live = vec![true; m];
    let mut next = next_positions(instance, &acts);
    let mut poses: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
    let (mut here, mut placed) = walk_grids(scene, &acts);
    // `o` at `pose` is clear of every live placement of another object strictly between
    // positions `from` and `to`.
    let clear_of_placements =
        |placed: &Grid, acts: &[Action], live: &[bool], o: usize, pose: Pose, from: usize, to: usize| {
            let f = scene.footprint(o, pose);
            let mut clear = true;
            placed.around(&f.aabb(), |t| {
                let t = t as usize;
                if clear && live[t] && from < t && t < to && acts[t].object != o {
                    clear = !scene.overlap(&f, &scene.footprint(acts[t].object, acts[t].to));
                }
            });
            clear
        };
    let live_from = |live: &[bool], mut t: usize| {
        while t < m && !live[t] {
            t += 1;
        }
        t
    };
    let mut removed = false;
    let mut k = live_from(&live, 0);
    while k < m {
        if auto.limit().is_some() {
            break;
        }
        let a = acts[k];
        let o = a.object;
        let l = next[k];
        if a.kind == ActionKind::Buffer && l < m {
            let q = acts[l].to;
            let fq = scene.footprint(o, q);
            let mut q_free_now = true;
            here.around(&fq.aabb(), |u| {
                let u = u as usize;
                if q_free_now && u != o {
                    q_free_now = !scene.overlap(&fq, &scene.footprint(u, poses[u]));
                }
            });
            if q_free_now && clear_of_placements(&placed, &acts, &live, o, q, k, l) {
                // Straight to the next pose now; the later move goes.
                acts[k] = acts[l];
                live[l] = false;
                next[k] = next[l];
                placed.update(k as u32, &fq.aabb());
                removed = true;
                continue;
            }
            if clear_of_placements(&placed, &acts, &live, o, poses[o], k, l) {
                // Stay put until the later move.
                live[k] = false;
                removed = true;
                k = live_from(&live, k + 1);
                continue;
            }
        }
        poses[o] = a.to;
        here.update(o as u32, &scene.footprint(o, a.to).aabb());
        k = live_from(&live, k + 1);
    }
    let kept: Vec<Action> = (0..m).filter(|&t| live[t]).map(|t| acts[t]).collect();
    removed.then(|| cleaned(instance, &kept))
}

/// The positions of `actions`' buffer actions, in order.
pub(super) fn buffer_positions(actions: &[Action]) -> Vec<usize> {
    (0..actions.len())
        .filter(|&t| actions[t].kind == ActionKind::Buffer)
        .collect()
}

/// For each action of `actions`, the position of its object's next action (`actions.len()`:
/// none).
pub(super) fn next_positions(instance: &Instance, actions: &[Action]) -> Vec<usize> {
    let m = actions.len();
    let mut next = vec![m; m];
    let mut later = vec![m; instance.len()];
    for t in (0..m).rev() {
        next[t] = later[actions[t].object];
        later[actions[t].object] = t;
    }
    next
}

/// The grids a walk over `actions` answers its questions from: the objects' footprints at
/// their start (ids: objects) and every action's placement (ids: positions).
pub(super) fn walk_grids(scene: &crate::scene::Scene, actions: &[Action]) -> (Grid, Grid) {
    let instance = scene.instance;
    let ws = instance.workspace();
    let (lo, hi) = ([0.0, 0.0], [ws.width, ws.height]);
    let size = crate::buffers::cell_size(scene);
    let boxes: Vec<Aabb> = instance
        .objects()
        .iter()
        .enumerate()
        .map(|(o, spec)| scene.footprint(o, spec.start).aabb())
        .collect();
    let here = Grid::of_boxes(&boxes, lo, hi, size);
    let boxes: Vec<Aabb> = actions
        .iter()
        .map(|a| scene.footprint(a.object, a.to).aabb())
        .collect();
    (here, Grid::of_boxes(&boxes, lo, hi, size))
}

/// The arrangement after the first `steps` actions.
pub(super) fn arrangement_after(instance: &Instance, actions: &[Action], steps: usize) -> Arrangement {
    let mut poses: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
    for a in &actions[..steps] {
        poses[a.object] = a.to;
    }
    Arrangement::new(poses)
}

/// Re-plans a random stretch of `actions` around a buffer visit with `member`; the plan
/// with the better stretch (see [`better`]) spliced in, or `None`.
fn window(auto: &mut Auto, member: &Member, actions: &[Action], cap: Effort) -> Option<Vec<Action>> {
    let instance = auto.run.scene.instance;
    let m = actions.len();
    let buffers = buffer_positions(actions);
    if buffers.is_empty() {
        return None;
    }
    let b = buffers[auto.run.rng.random_range(0..buffers.len())];
    let next = (b + 1..m)
        .find(|&t| actions[t].object == actions[b].object)
        .unwrap_or(m - 1);
    let reach = (m / 8).max(2);
    let i = b.saturating_sub(auto.run.rng.random_range(0..=reach));
    let j = (next + 1 + auto.run.rng.random_range(0..=reach)).min(m);
    let (from, to) = (
        arrangement_after(instance, actions, i),
        arrangement_after(instance, actions, j),
    );
    let differ = (0..instance.len())
        .filter(|&o| !instance.at_target(o, &from.pose(o), &to.pose(o)))
        .count();
    // A stretch that moves every object it touches once cannot get shorter.
    if j - i <= differ {
        return None;
    }
    let moves: Vec<Move> = auto.search(member, &from, &to, cap).ok()?.ok()?;
    let stretch = cleaned_actions(instance, moves);
    if !promising(auto, &stretch, &actions[i..j]) {
        return None;
    }
    let mut out = actions[..i].to_vec();
    out.extend(stretch);
    out.extend_from_slice(&actions[j..]);
    Some(polished(auto, cleaned(instance, &out)))
}

/// `actions` after buffer-visit removal until none applies.
pub(super) fn polished(auto: &Auto, mut actions: Vec<Action>) -> Vec<Action> {
    while let Some(shorter) = remove_buffer_visits(auto, &actions) {
        if shorter.len() >= actions.len() {
            break;
        }
        actions = shorter;
    }
    actions
}

/// A whole re-plan by `member` with a fresh seed; `None` unless better than `incumbent`
/// (see [`better`]).
fn replan(
    auto: &mut Auto,
    member: &Member,
    start: &Arrangement,
    goal: &Arrangement,
    cap: Effort,
    incumbent: &[Action],
) -> Option<Vec<Action>> {
    let instance = auto.run.scene.instance;
    let moves = auto.search(member, start, goal, cap).ok()?.ok()?;
    let actions = polished(auto, cleaned_actions(instance, moves));
    promising(auto, &actions, incumbent).then_some(actions)
}
