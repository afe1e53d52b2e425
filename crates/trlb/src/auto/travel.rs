//! The travel pass (ours): a shorter end-effector tour for a valid plan by reordering its
//! actions, the number of actions and every pose unchanged.
//!
//! Each action is a node of a tour with an entry (the pick, where its object stands) and an
//! exit (the place); the tour starts and ends at the robot's home. The pass is a
//! dependency-respecting Or-opt local search: a block of 1 to [`MAX_BLOCK`] consecutive actions
//! moves to another position when that shortens the tour and the block *commutes* with every
//! action it passes. Two actions `e` (earlier) and `l` (later) of different objects commute
//! when `l`'s place is clear of `e`'s object where it stood before `e`, and `e`'s place is clear
//! of `l`'s object at `l`'s place: exactly what makes the swapped pair valid when the original
//! was (no other object moves in between, and an object's own actions keep their order, so
//! every pick is where it was). The result is replayed by the validator before it is used.

use crate::budget::Budget;
use crate::execution::{Objective, dist};
use crate::finish::{Checked, check_actions};
use crate::geometry::Footprint;
use crate::model::Pose;
use crate::plan::Action;
use crate::scene::Scene;
use crate::validate::{Summary, Violation};

/// For an objective other than `actions`: the plan after the travel pass when the validator
/// accepts it and it is better for `objective` (actions break ties); `Ok(None)` when the pass
/// finds nothing better or the budget ends; `Err` when the validator rejects the pass's plan
/// (a bug, reported as such).
pub(crate) fn improve_for(
    scene: &Scene,
    objective: Objective,
    actions: &[Action],
    budget: &Budget,
) -> Result<Option<(Vec<Action>, Summary)>, Violation> {
    // Reordering changes neither the actions nor their weights.
    if matches!(objective, Objective::Actions | Objective::Weighted) {
        return Ok(None);
    }
    let Some(candidate) = shorten_tour(scene, actions, &|| budget.expired_precise()) else {
        return Ok(None);
    };
    let instance = scene.instance;
    if objective.cost(instance, &candidate) >= objective.cost(instance, actions) {
        return Ok(None);
    }
    match check_actions(instance, candidate, budget) {
        Checked::Valid(a, s) => Ok(Some((a, s))),
        Checked::Invalid(v) => Err(v),
        Checked::TimedOut => Ok(None),
    }
}

/// Longest block of consecutive actions moved at once.
const MAX_BLOCK: usize = 3;
/// A move must shorten the tour by more than this fraction of the workspace's longer side:
/// rounding never makes the pass cycle.
const MIN_GAIN: f64 = 1e-9;

/// The plan's actions reordered for a shorter tour, or `None` when no move shortens it.
/// `stop` is polled between sweeps (the budget); the pass also ends when a sweep finds nothing.
pub(crate) fn shorten_tour(
    scene: &Scene,
    actions: &[Action],
    stop: &dyn Fn() -> bool,
) -> Option<Vec<Action>> {
    let instance = scene.instance;
    let m = actions.len();
    if m < 2 {
        return None;
    }
    let ws = instance.workspace();
    let min_gain = MIN_GAIN * ws.width.max(ws.height);
    let home = instance.robot().home;
    // Per action: its object, where the object stood before it, its place, and footprints.
    let mut poses: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
    let mut nodes: Vec<Node> = actions
        .iter()
        .map(|a| {
            let from = std::mem::replace(&mut poses[a.object], a.to);
            Node {
                action: *a,
                pick: (from.x, from.y),
                place: (a.to.x, a.to.y),
                fp_from: scene.footprint(a.object, from),
                fp_to: scene.footprint(a.object, a.to),
            }
        })
        .collect();
    let commute = |e: &Node, l: &Node| {
        e.action.object != l.action.object
            && !scene.overlap(&l.fp_to, &e.fp_from)
            && !scene.overlap(&e.fp_to, &l.fp_to)
    };
    let mut improved = false;
    loop {
        if stop() {
            break;
        }
        let mut moved = false;
        for len in 1..=MAX_BLOCK.min(m - 1) {
            let mut i = 0;
            while i + len <= m {
                if let Some(j) = best_move(&nodes, i, len, home, min_gain, &commute) {
                    let block: Vec<Node> = nodes.drain(i..i + len).collect();
                    // `j` is the insertion index in the sequence without the block.
                    let at = if j <= i { j } else { j - len };
                    nodes.splice(at..at, block);
                    moved = true;
                }
                i += 1;
            }
        }
        if !moved {
            break;
        }
        improved = true;
    }
    improved.then(|| nodes.into_iter().map(|n| n.action).collect())
}

struct Node {
    action: Action,
    pick: (f64, f64),
    place: (f64, f64),
    fp_from: Footprint,
    fp_to: Footprint,
}

/// The best improving destination of the block `nodes[i..i + len]`: an index `j` of the
/// original sequence before which it goes (`j < i`: earlier; `j > i + len`: later, meaning
/// before node `j`, `j = m` for the end), or `None`.
fn best_move(
    nodes: &[Node],
    i: usize,
    len: usize,
    home: (f64, f64),
    min_gain: f64,
    commute: &dyn Fn(&Node, &Node) -> bool,
) -> Option<usize> {
    let m = nodes.len();
    let last = i + len - 1;
    let exit_before = |k: usize| if k == 0 { home } else { nodes[k - 1].place };
    let entry_at = |k: usize| if k == m { home } else { nodes[k].pick };
    let (first_pick, last_place) = (nodes[i].pick, nodes[last].place);
    // What taking the block out saves.
    let out = dist(exit_before(i), first_pick) + dist(last_place, entry_at(last + 1))
        - dist(exit_before(i), entry_at(last + 1));
    let cost_in = |x: (f64, f64), y: (f64, f64)| dist(x, first_pick) + dist(last_place, y) - dist(x, y);
    let mut best: Option<(f64, usize)> = None;
    // Earlier: the block passes nodes j..i, each must commute with every block node.
    for j in (0..i).rev() {
        if !nodes[i..=last].iter().all(|a| commute(&nodes[j], a)) {
            break;
        }
        let gain = out - cost_in(exit_before(j), nodes[j].pick);
        if gain > min_gain && best.is_none_or(|(g, _)| gain > g) {
            best = Some((gain, j));
        }
    }
    // Later: the block passes nodes last+1..j.
    for j in last + 1..m {
        if !nodes[i..=last].iter().all(|a| commute(a, &nodes[j])) {
            break;
        }
        let gain = out - cost_in(nodes[j].place, entry_at(j + 1));
        if gain > min_gain && best.is_none_or(|(g, _)| gain > g) {
            best = Some((gain, j + 1));
        }
    }
    best.map(|(_, j)| j)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::execution::{RobotModel, travel};
    use crate::finish::{Checked, check_actions};
    use crate::plan::ActionKind;
    use crate::rng::rng_from_seed;
    use crate::types::Shape;
    use crate::{Budget, Instance, ObjectSpec, Workspace};
    use rand::RngExt;
    use rand::seq::SliceRandom;

    fn disc(id: u64, s: (f64, f64), g: (f64, f64)) -> ObjectSpec {
        ObjectSpec {
            id,
            shape: Shape::Disc { radius: 0.4 },
            start: Pose::new(s.0, s.1, 0.0),
            goal: Pose::new(g.0, g.1, 0.0),
            weight: 1.0,
        }
    }

    fn goal_actions(inst: &Instance, order: &[usize]) -> Vec<Action> {
        order
            .iter()
            .map(|&o| Action {
                object: o,
                to: inst.objects()[o].goal,
                kind: ActionKind::Goal,
            })
            .collect()
    }

    #[test]
    fn objects_on_a_line_are_moved_outward_from_home() {
        // Object k at x = 2k + 1 on y = 1 moves right by 1; home at (0, 1). Every tour goes
        // out to x = 12 and back (24); the order of x does exactly that, so it is optimal.
        let n = 6;
        let objs = (0..n)
            .map(|k| disc(k as u64, (2.0 * k as f64 + 1.0, 1.0), (2.0 * k as f64 + 2.0, 1.0)))
            .collect();
        let ws = Workspace {
            width: 13.0,
            height: 4.0,
        };
        let robot = RobotModel {
            home: (0.0, 1.0),
            speed: 1.0,
            pick_s: 0.0,
            place_s: 0.0,
        };
        let inst = Instance::new(None, ws, objs).unwrap().with_robot(robot).unwrap();
        let scene = Scene::new(&inst);
        let shuffled = goal_actions(&inst, &[3, 0, 5, 1, 4, 2]);
        let best = shorten_tour(&scene, &shuffled, &|| false).unwrap();
        let sorted = goal_actions(&inst, &[0, 1, 2, 3, 4, 5]);
        let optimal = travel(&inst, &sorted, &robot);
        assert!((optimal - 24.0).abs() < 1e-12);
        let got = travel(&inst, &best, &robot);
        assert!(got <= optimal + 1e-9, "{got} vs optimal {optimal}");
        assert!(matches!(
            check_actions(&inst, best, &Budget::unlimited()),
            Checked::Valid(..)
        ));
        // Already optimal: nothing to do.
        assert!(shorten_tour(&scene, &sorted, &|| false).is_none());
    }

    #[test]
    fn reordering_never_breaks_validity() {
        // Random dense-ish instances (each goal where another disc starts), random valid
        // plans from a chain order with buffers; every reordered plan must validate.
        for seed in 0..40u64 {
            let mut rng = rng_from_seed(seed);
            let n = 6 + (seed % 5) as usize;
            // Discs on a row, goals a random permutation of the starts: cycles of dependence.
            let xs: Vec<f64> = (0..n).map(|k| 1.0 + 1.0 * k as f64).collect();
            let mut perm: Vec<usize> = (0..n).collect();
            perm.shuffle(&mut rng);
            let objs = (0..n)
                .map(|k| disc(k as u64, (xs[k], 1.0), (xs[perm[k]], 1.0)))
                .collect();
            let ws = Workspace {
                width: 1.0 + n as f64,
                height: 6.0,
            };
            let inst = Instance::new(None, ws, objs).unwrap();
            // A valid plan: everyone to a buffer row (random order), then goals in random order.
            let mut first: Vec<usize> = (0..n).collect();
            first.shuffle(&mut rng);
            let mut plan: Vec<Action> = first
                .iter()
                .map(|&o| Action {
                    object: o,
                    to: Pose::new(xs[o] + rng.random_range(-0.05..0.05), 3.0, 0.0),
                    kind: ActionKind::Buffer,
                })
                .collect();
            let mut second: Vec<usize> = (0..n).collect();
            second.shuffle(&mut rng);
            plan.extend(goal_actions(&inst, &second));
            let budget = Budget::unlimited();
            assert!(matches!(
                check_actions(&inst, plan.clone(), &budget),
                Checked::Valid(..)
            ));
            let scene = Scene::new(&inst);
            if let Some(better) = shorten_tour(&scene, &plan, &|| false) {
                assert_eq!(better.len(), plan.len());
                let robot = inst.robot();
                assert!(travel(&inst, &better, robot) < travel(&inst, &plan, robot));
                match check_actions(&inst, better, &budget) {
                    Checked::Valid(..) => {}
                    Checked::Invalid(v) => panic!("seed {seed}: reordered plan invalid: {v}"),
                    Checked::TimedOut => unreachable!(),
                }
            }
        }
    }
}
