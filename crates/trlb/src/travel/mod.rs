//! The travel pass (ours): a shorter end-effector tour for a valid plan by reordering its
//! actions, the number of actions and every pose unchanged.
//!
//! Each action is a stop of a tour with an entry (the pick, where its object stands) and an
//! exit (the place); the tour starts and ends at the robot's home. Reordering is a
//! dependency-respecting TSP over the plan's partial order ([`tour`]: precedences
//! from the commute condition, nearest-neighbour starts over the ready set and by component,
//! Or-opt, 2-opt and component moves). Then buffer placements move toward their
//! neighbouring stops on the tour when the new pose is inside the workspace, clear of every
//! object where it stands when the buffer is placed and of every placement during the
//! buffer's lifetime (so it is free throughout); reordering and buffer moves alternate until
//! neither gains. The result is replayed by the validator before it is used.

pub(crate) mod tour;

use crate::budget::Budget;
use crate::execution::{Objective, dist};
use crate::finish::{Checked, check_actions};
use crate::geometry::Footprint;
use crate::model::Pose;
use crate::plan::{Action, ActionKind, Improvement};
use crate::run::{Best, Stop};
use crate::scene::Scene;
use crate::validate::{Summary, Violation};
use tour::{Poll, reorder};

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

/// `best` after the travel pass when `objective` gains by it (see [`improve_for`]), the pass
/// recorded in the trace: the last step of every planner's run under `@travel` or `@time`.
pub(crate) fn for_objective(
    scene: &Scene,
    objective: Objective,
    mut best: Best,
    budget: &Budget,
) -> Result<Best, Stop> {
    match improve_for(scene, objective, &best.actions, budget) {
        Ok(Some((actions, summary))) => {
            best.trace.push(Improvement {
                time_s: budget.elapsed().as_secs_f64(),
                actions: summary.actions,
                by: "travel pass".to_string(),
            });
            best.actions = actions;
            best.summary = summary;
            Ok(best)
        }
        Ok(None) => Ok(best),
        Err(v) => Err(Stop::Invalid(v, "travel pass".to_string())),
    }
}

/// A move must shorten the tour by more than this fraction of the workspace's longer side:
/// rounding never makes the pass cycle.
const MIN_GAIN: f64 = 1e-9;

/// Rounds of (reorder, move buffers) at most.
const MAX_ROUNDS: usize = 8;
/// Fractions of the way from a buffer pose toward each anchor that a moved buffer may take.
const BUFFER_STEPS: [f64; 4] = [1.0, 0.75, 0.5, 0.25];

/// A plan with a shorter tour than `actions` (same length, same objects' order of moves), or
/// `None` when the pass finds none. `stop` is polled between steps (the budget).
pub(crate) fn shorten_tour(
    scene: &Scene,
    actions: &[Action],
    stop: &dyn Fn() -> bool,
) -> Option<Vec<Action>> {
    let instance = scene.instance;
    if actions.len() < 2 {
        return None;
    }
    let ws = instance.workspace();
    let min_gain = MIN_GAIN * ws.width.max(ws.height);
    let robot = instance.robot();
    let cost = |a: &[Action]| crate::execution::travel(instance, a, robot);
    let poll = Poll::new(stop);
    let first = cost(actions);
    let (mut best, mut best_cost) = (actions.to_vec(), first);
    for round in 0..MAX_ROUNDS {
        // Every start in the first round; afterwards the buffers moved, the best order.
        let reordered = reorder(scene, &best, round == 0, min_gain, &poll);
        let c = cost(&reordered);
        if c < best_cost - min_gain {
            (best, best_cost) = (reordered, c);
        }
        if poll.stop_now() {
            break;
        }
        match move_buffers(scene, &best, min_gain) {
            Some(moved) if cost(&moved) < best_cost - min_gain => {
                best_cost = cost(&moved);
                best = moved;
            }
            _ => break,
        }
    }
    (best_cost < first - min_gain).then_some(best)
}

/// Buffer placements moved toward the end effector's neighbouring stops where the pose is
/// free during the buffer's whole lifetime; `None` when none moves.
fn move_buffers(scene: &Scene, actions: &[Action], min_gain: f64) -> Option<Vec<Action>> {
    let instance = scene.instance;
    let mut acts = actions.to_vec();
    let mut moved = false;
    let m = acts.len();
    // The arrangement before action k, poses and footprints, kept as k advances.
    let mut poses: Vec<Pose> = instance.objects().iter().map(|x| x.start).collect();
    let mut fps: Vec<Footprint> = (0..poses.len()).map(|u| scene.footprint(u, poses[u])).collect();
    let places: Vec<Footprint> = acts.iter().map(|b| scene.footprint(b.object, b.to)).collect();
    for k in 0..m {
        let a = acts[k];
        let next = (a.kind == ActionKind::Buffer)
            .then(|| (k + 1..m).find(|&t| acts[t].object == a.object))
            .flatten();
        if let Some(l) = next
            && let Some(q) = buffer_pose(scene, &acts, (k, l), &poses, &fps, &places[k + 1..l], min_gain)
        {
            acts[k].to = q;
            moved = true;
        }
        let o = acts[k].object;
        poses[o] = acts[k].to;
        fps[o] = scene.footprint(o, poses[o]);
    }
    moved.then_some(acts)
}

/// A pose nearer the tour's neighbouring stops for the buffer placed by `acts[k]` and picked
/// up by `acts[l]`, free from the arrangement before `k` (`poses`, footprints `fps`) to `l`
/// (the placements in between: `between`); `None` when no candidate shortens the tour.
fn buffer_pose(
    scene: &Scene,
    acts: &[Action],
    (k, l): (usize, usize),
    poses: &[Pose],
    fps: &[Footprint],
    between: &[Footprint],
    min_gain: f64,
) -> Option<Pose> {
    let instance = scene.instance;
    let a = acts[k];
    let o = a.object;
    let pick_k = (poses[o].x, poses[o].y);
    let place_l = (acts[l].to.x, acts[l].to.y);
    // The next pick after the buffer is placed (its object is not `o`: `l` is later) and
    // the place before the buffer is picked up again.
    let (after_k, before_l) = if k + 1 == l {
        (place_l, None)
    } else {
        let nb = poses[acts[k + 1].object];
        ((nb.x, nb.y), Some((acts[l - 1].to.x, acts[l - 1].to.y)))
    };
    // The buffer's share of the tour at position q.
    let share = |q: (f64, f64)| match before_l {
        None => dist(pick_k, q) + dist(q, place_l),
        Some(bl) => dist(pick_k, q) + dist(q, after_k) + dist(bl, q) + dist(q, place_l),
    };
    let here = (a.to.x, a.to.y);
    let now = share(here);
    let mut anchors = vec![pick_k, after_k, place_l];
    anchors.extend(before_l);
    let c = anchors.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1));
    anchors.push((c.0 / anchors.len() as f64, c.1 / anchors.len() as f64));
    let mut candidates: Vec<((f64, f64), f64)> = anchors
        .iter()
        .flat_map(|t| {
            BUFFER_STEPS
                .iter()
                .map(move |&f| (here.0 + f * (t.0 - here.0), here.1 + f * (t.1 - here.1)))
        })
        .map(|q| (q, share(q)))
        .filter(|&(_, c)| c < now - min_gain)
        .collect();
    candidates.sort_by(|x, y| x.1.total_cmp(&y.1));
    let goal = instance.objects()[o].goal;
    candidates
        .into_iter()
        .map(|(q, _)| Pose::new(q.0, q.1, a.to.theta))
        .find(|&q| {
            if instance.same_pose(o, &q, &goal) {
                return false;
            }
            let f = scene.footprint(o, q);
            scene.inside(&f)
                && scene.reaches(&q)
                && fps
                    .iter()
                    .enumerate()
                    .all(|(u, g)| u == o || !scene.overlap(&f, g))
                && between.iter().all(|b| !scene.overlap(&f, b))
        })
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
            speed_given: true,
            ..RobotModel::default_for(&ws)
        };
        let inst = Instance::new(None, ws, objs)
            .unwrap()
            .with_robot(robot.clone())
            .unwrap();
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

    #[test]
    fn auto_at_travel_optimises_its_first_plan_at_once() {
        let spec = "discs:n=40:density=0.5:seed=3".parse().unwrap();
        let inst = crate::generate::generate(&spec).unwrap();
        let run = |name: &str| {
            let config: crate::PlannerConfig = name.parse().unwrap();
            let budget = Budget::unlimited()
                .with_max_expansions(400)
                .with_first_plan_only();
            crate::solve(&inst, &config, 1, &budget).unwrap().plan.unwrap()
        };
        let (plain, first) = (run("auto"), run("auto@travel"));
        let trace = &first.stats.improvements;
        // The member's plan, maybe its buffer-visit removal, then the pass on it.
        assert_eq!(trace[0].by, plain.stats.improvements[0].by);
        assert_eq!(trace.last().unwrap().by, "travel pass", "{trace:?}");
        assert!(trace.len() <= 3);
        assert!(first.actions.len() <= plain.actions.len());
        assert!(first.stats.travel < plain.stats.travel);
        assert_eq!(run("auto@travel").actions, first.actions);
    }

    #[test]
    fn an_objective_gives_the_same_plan_for_the_same_seed_and_no_longer_tour() {
        let spec = "discs:n=30:density=0.5:seed=2".parse().unwrap();
        let inst = crate::generate::generate(&spec).unwrap();
        let budget = || Budget::unlimited().with_max_expansions(400);
        let run = |name: &str| {
            let config: crate::PlannerConfig = name.parse().unwrap();
            crate::solve(&inst, &config, 5, &budget()).unwrap().plan.unwrap()
        };
        let plain = run("auto");
        let (a, b) = (run("auto@travel"), run("auto@travel"));
        assert_eq!(a.actions, b.actions);
        assert_eq!(a.stats.planner, "auto@travel");
        assert!(
            a.stats.travel < plain.stats.travel,
            "{} vs {}",
            a.stats.travel,
            plain.stats.travel
        );
        // Actions may only grow a little (candidates are compared by travel first).
        assert!(a.stats.actions * 100 <= plain.stats.actions * 110);
        // A paper planner's one plan gets the pass too: same actions, no longer tour.
        let paper = run("RBM-SP-BST");
        let paper_t = run("RBM-SP-BST@travel");
        assert_eq!(paper.stats.actions, paper_t.stats.actions);
        assert!(paper_t.stats.travel <= paper.stats.travel);
    }
}
