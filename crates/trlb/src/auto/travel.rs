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
//! every pick is where it was). Two starts are searched: the plan's own order and a
//! dependency-respecting nearest-neighbour order (the nearest pick among the actions that
//! commute with every action still before them). Then buffer placements move toward their
//! neighbouring stops on the tour when the new pose is inside the workspace, clear of every
//! object where it stands when the buffer is placed and of every placement during the
//! buffer's lifetime (so it is free throughout); reordering and buffer moves alternate until
//! neither gains. The result is replayed by the validator before it is used.

use crate::budget::Budget;
use crate::execution::{Objective, dist};
use crate::finish::{Checked, check_actions};
use crate::geometry::Footprint;
use crate::model::Pose;
use crate::plan::{Action, ActionKind};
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

/// `candidate` as `auto`'s improvement phase compares it under the run's objective: itself
/// for `actions`; otherwise after the travel pass, and `None` unless better than `best` for
/// the objective (the validator checks it afterwards like every candidate).
pub(super) fn for_objective(
    auto: &super::Auto,
    candidate: Vec<Action>,
    best: &[Action],
) -> Option<Vec<Action>> {
    let objective = auto.config.objective;
    if objective == Objective::Actions {
        return Some(candidate);
    }
    let scene = &auto.run.scene;
    let shorter = match objective {
        Objective::Travel | Objective::Time => shorten_tour(scene, &candidate, &|| auto.limit().is_some()),
        _ => None,
    };
    let candidate = shorter.unwrap_or(candidate);
    let instance = scene.instance;
    (objective.cost(instance, &candidate) < objective.cost(instance, best)).then_some(candidate)
}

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
    let first = cost(actions);
    let (mut best, mut best_cost) = (actions.to_vec(), first);
    for round in 0..MAX_ROUNDS {
        let mut starts = vec![best.clone()];
        if round == 0 {
            // A second start: the dependency-respecting nearest-neighbour tour.
            starts.push(nearest_first(scene, &best));
        }
        for s in starts {
            if stop() {
                break;
            }
            let c = or_opt(scene, &s, min_gain, stop);
            let cc = cost(&c);
            if cc < best_cost - min_gain {
                (best, best_cost) = (c, cc);
            }
        }
        if stop() {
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

/// Nodes of `actions`: each action with its pick and its place, and their footprints.
fn nodes_of(scene: &Scene, actions: &[Action]) -> Vec<Node> {
    let mut poses: Vec<Pose> = scene.instance.objects().iter().map(|o| o.start).collect();
    actions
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
        .collect()
}

/// Whether `e` (earlier) and `l` (later) may swap (see the module's definition).
fn commute(scene: &Scene, e: &Node, l: &Node) -> bool {
    e.action.object != l.action.object
        && !scene.overlap(&l.fp_to, &e.fp_from)
        && !scene.overlap(&e.fp_to, &l.fp_to)
}

/// Or-opt until no block move shortens the tour (or `stop`).
fn or_opt(scene: &Scene, actions: &[Action], min_gain: f64, stop: &dyn Fn() -> bool) -> Vec<Action> {
    let m = actions.len();
    let home = scene.instance.robot().home;
    let mut nodes = nodes_of(scene, actions);
    let commute = |e: &Node, l: &Node| commute(scene, e, l);
    while !stop() {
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
    }
    nodes.into_iter().map(|n| n.action).collect()
}

/// The same actions in nearest-neighbour order: from where the end effector is, the action
/// with the nearest pick among those that commute with every action still before them.
fn nearest_first(scene: &Scene, actions: &[Action]) -> Vec<Action> {
    let nodes = nodes_of(scene, actions);
    let m = nodes.len();
    // Commutation of (earlier, later), computed once per pair when first asked.
    let mut memo: Vec<Option<bool>> = vec![None; m * m];
    let mut left: Vec<usize> = (0..m).collect();
    let mut here = scene.instance.robot().home;
    let mut out = Vec::with_capacity(m);
    while !left.is_empty() {
        let mut pick: Option<(f64, usize)> = None;
        for (p, &k) in left.iter().enumerate() {
            let d = dist(here, nodes[k].pick);
            if pick.is_some_and(|(b, _)| d >= b) {
                continue;
            }
            let free = left[..p]
                .iter()
                .all(|&e| *memo[e * m + k].get_or_insert_with(|| commute(scene, &nodes[e], &nodes[k])));
            if free {
                pick = Some((d, p));
            }
        }
        // The first action left always qualifies (nothing is before it).
        let (_, p) = pick.expect("the first action left is free");
        let k = left.remove(p);
        here = nodes[k].place;
        out.push(nodes[k].action);
    }
    out
}

/// Buffer placements moved toward the end effector's neighbouring stops where the pose is
/// free during the buffer's whole lifetime; `None` when none moves.
fn move_buffers(scene: &Scene, actions: &[Action], min_gain: f64) -> Option<Vec<Action>> {
    let instance = scene.instance;
    let mut acts = actions.to_vec();
    let mut moved = false;
    let m = acts.len();
    for k in 0..m {
        let a = acts[k];
        if a.kind != ActionKind::Buffer {
            continue;
        }
        let Some(l) = (k + 1..m).find(|&t| acts[t].object == a.object) else {
            continue;
        };
        let o = a.object;
        // The arrangement before action k (poses of the objects then).
        let mut poses: Vec<Pose> = instance.objects().iter().map(|x| x.start).collect();
        for b in &acts[..k] {
            poses[b.object] = b.to;
        }
        let pick_k = (poses[o].x, poses[o].y);
        let after_k = if k + 1 == l {
            (acts[l].to.x, acts[l].to.y)
        } else {
            let nb = acts[k + 1];
            let at = acts[..k + 1]
                .iter()
                .rev()
                .find(|b| b.object == nb.object)
                .map_or(instance.objects()[nb.object].start, |b| b.to);
            (at.x, at.y)
        };
        let before_l = if k + 1 == l {
            None
        } else {
            Some((acts[l - 1].to.x, acts[l - 1].to.y))
        };
        let place_l = (acts[l].to.x, acts[l].to.y);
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
        let found = candidates
            .into_iter()
            .map(|(q, _)| Pose::new(q.0, q.1, a.to.theta))
            .find(|&q| {
                if instance.same_pose(o, &q, &goal) {
                    return false;
                }
                let f = scene.footprint(o, q);
                scene.inside(&f)
                    && poses
                        .iter()
                        .enumerate()
                        .all(|(u, &p)| u == o || !scene.overlap(&f, &scene.footprint(u, p)))
                    && acts[k + 1..l]
                        .iter()
                        .all(|b| !scene.overlap(&f, &scene.footprint(b.object, b.to)))
            });
        if let Some(q) = found {
            acts[k].to = q;
            moved = true;
        }
    }
    moved.then_some(acts)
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
