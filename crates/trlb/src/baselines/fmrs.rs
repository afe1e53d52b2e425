//! BiRRT(fmRS) (Krontiris and Bekris 2016, as run by the TRLB authors; see docs/planners.md):
//! a bidirectional RRT whose nodes are complete feasible arrangements and whose local planner
//! is fmRS, the monotone "move every object whose target is free, repeat" solver.
//!
//! The random samples play the role of buffers: an object reaches its goal by first moving to
//! its pose in some random arrangement. Differences from the authors' Python code, all
//! deliberate: the trees swap roles every round (as in RRT-Connect) instead of the start tree
//! always chasing the sample; samples are tested with the exact footprints instead of
//! inscribed 12-gons (which let discs overlap by up to 3.4 %); the nearest node also weighs
//! orientation (their cuboid variant ignores it); and the search stops on the time limit, the
//! expansion cap and the node cap instead of looping forever.

use super::sample_inside;
use crate::geometry::Footprint;
use crate::model::{Arrangement, angle_distance};
use crate::plan::Move;
use crate::run::{Run, Status, Tree};

/// Tries per object when building a random arrangement before starting it over (the
/// authors' value).
const TRIES_PER_OBJECT: usize = 10;

/// What one fmRS call achieved.
struct Extension {
    /// Moves executed, each straight from the current pose to the target pose.
    moves: Vec<Move>,
    /// The arrangement reached.
    reached: Arrangement,
    /// Every object reached its target (the problem was monotone from here).
    complete: bool,
}

/// fmRS from `current` toward `target` (both feasible arrangements): objects off target form
/// the dependency graph (i -> j when i's target overlaps j's current pose); every object with
/// no remaining out-edge moves to its target, which deletes its in-edges; repeat until no
/// object is free. Batches are executed in object order, as in the reference. One dependency
/// graph (broad phase + counted narrow tests), then O(n + edges).
fn fmrs(cx: &Run, current: &Arrangement, target: &Arrangement) -> Extension {
    let moving = cx.scene.moving(current, target);
    let g = cx.scene.dependency_graph(current, target, &moving);
    let mut preds: Vec<Vec<usize>> = vec![Vec::new(); moving.len()];
    let mut blockers: Vec<usize> = (0..moving.len()).map(|k| g.successors(k).len()).collect();
    for (k, l) in g.edges() {
        preds[l].push(k);
    }
    let mut reached = current.clone();
    let mut moves = Vec::new();
    let mut batch: Vec<usize> = (0..moving.len()).filter(|&k| blockers[k] == 0).collect();
    while !batch.is_empty() {
        let mut next = Vec::new();
        for &k in &batch {
            let o = moving[k];
            moves.push(Move {
                object: o,
                from: reached.pose(o),
                to: target.pose(o),
            });
            reached.set(o, target.pose(o));
            for &p in &preds[k] {
                blockers[p] -= 1;
                if blockers[p] == 0 {
                    next.push(p);
                }
            }
        }
        next.sort_unstable();
        batch = next;
    }
    Extension {
        complete: moves.len() == moving.len(),
        moves,
        reached,
    }
}

/// A random complete feasible arrangement: objects placed one by one at uniform poses inside
/// the workspace, each tested against those already placed; an object that finds no free
/// pose in [`TRIES_PER_OBJECT`] tries starts the whole arrangement over. `None` on the time
/// limit.
fn random_arrangement(cx: &mut Run, goal: &Arrangement) -> Option<Arrangement> {
    let n = goal.len();
    'restart: loop {
        let mut poses = Vec::with_capacity(n);
        let mut placed: Vec<Footprint> = Vec::with_capacity(n);
        for i in 0..n {
            let mut found = None;
            for _ in 0..TRIES_PER_OBJECT {
                if cx.budget.expired() {
                    return None;
                }
                let p = sample_inside(cx.scene, &mut cx.rng, i, goal.pose(i).theta);
                let f = cx.scene.footprint(i, p);
                if cx.scene.inside(&f)
                    && cx.scene.reaches(&p)
                    && !placed.iter().any(|q| cx.scene.overlap(q, &f))
                {
                    found = Some((p, f));
                    break;
                }
            }
            let Some((p, f)) = found else {
                continue 'restart;
            };
            poses.push(p);
            placed.push(f);
        }
        return Some(Arrangement::new(poses));
    }
}

/// Node of `tree` closest to `arr` in configuration space: squared Euclidean distance of the
/// positions plus, per object, its bounding radius times the angle difference, squared (so
/// a turn counts like the distance its far end travels). Oldest node on ties. O(nodes x n).
fn nearest(cx: &Run, tree: &Tree, arr: &Arrangement) -> usize {
    let inst = cx.scene.instance;
    let mut best = (f64::INFINITY, 0);
    for (k, node) in tree.nodes.iter().enumerate() {
        let d: f64 = node
            .iter()
            .zip(arr.iter())
            .enumerate()
            .map(|(i, (p, q))| {
                let r = inst.shape_geometry(i).bounding_radius() * angle_distance(p.theta, q.theta);
                (p.x - q.x).powi(2) + (p.y - q.y).powi(2) + r * r
            })
            .sum();
        if d < best.0 {
            best = (d, k);
        }
    }
    best.1
}

/// Records the trees' size in `cx` and says why the search must stop now, if it must (same
/// limits and order as ST/BST).
fn limit(cx: &mut Run, trees: &[Tree; 2]) -> Option<Status> {
    cx.set_nodes(trees[0].nodes.len() + trees[1].nodes.len());
    cx.limit()
}

/// One fmRS extension of node `from` of `tree` toward `target`, counted as an expansion.
/// Returns the node reached, `None` when the extension was frozen (nothing moved: no node).
/// A complete extension's node holds `target` itself.
fn extend(cx: &mut Run, tree: &mut Tree, from: usize, target: &Arrangement) -> Option<usize> {
    cx.expansion();
    let e = fmrs(cx, &tree.nodes[from], target);
    if e.moves.is_empty() && !e.complete {
        return None;
    }
    Some(tree.add(e.reached, from, e.moves).0)
}

/// The plan through node `a` of `trees[ta]` and node `b` of the other tree, which hold the
/// same arrangement: the start tree's path forward, then the goal tree's path backwards.
/// Records the trees' final size in `cx`.
fn stitch(cx: &mut Run, trees: &[Tree; 2], ta: usize, a: usize, b: usize) -> Vec<Move> {
    cx.set_nodes(trees[0].nodes.len() + trees[1].nodes.len());
    let (left, right) = if ta == 0 { (a, b) } else { (b, a) };
    let mut moves = trees[0].path_from_root(left);
    moves.extend(trees[1].path_to_root(right));
    moves
}

/// BiRRT(fmRS): trees rooted at start and goal. First fmRS straight from start to goal (a
/// monotone instance is solved here), then the goal tree toward what that reached. Then each
/// round samples a random complete arrangement, extends the nearest node of one tree toward
/// it and the nearest node of the other tree toward the node just made; the trees swap roles
/// every round. They connect when an extension reaches its target exactly or lands on a node
/// of the other tree. Each fmRS call is one expansion; stops on the time limit, the expansion
/// cap or the node cap (both trees together).
pub(crate) fn fmrs_birrt(cx: &mut Run, start: &Arrangement, goal: &Arrangement) -> Result<Vec<Move>, Status> {
    cx.room_for_two_roots()?;
    let mut trees = [Tree::new(start.clone()), Tree::new(goal.clone())];
    let mut side = 0;
    let mut pending: Option<Arrangement> = Some(goal.clone());
    loop {
        if let Some(s) = limit(cx, &trees) {
            return Err(s);
        }
        let (this, other) = (side, 1 - side);
        // The first round aims at the goal itself; later rounds at a random arrangement.
        let sample = match pending.take() {
            Some(a) => a,
            None => random_arrangement(cx, goal).ok_or(Status::TimeLimit)?,
        };
        let near = nearest(cx, &trees[this], &sample);
        if let Some(a) = extend(cx, &mut trees[this], near, &sample) {
            if let Some(b) = trees[other].find(&trees[this].nodes[a]) {
                return Ok(stitch(cx, &trees, this, a, b));
            }
            if let Some(s) = limit(cx, &trees) {
                return Err(s);
            }
            let target = trees[this].nodes[a].clone();
            let near = nearest(cx, &trees[other], &target);
            if let Some(b) = extend(cx, &mut trees[other], near, &target) {
                // A complete extension reached `target`, which is node `a`; a partial one may
                // still land on some other node of this tree.
                if let Some(m) = trees[this].find(&trees[other].nodes[b]) {
                    return Ok(stitch(cx, &trees, other, b, m));
                }
            }
        }
        side = other;
    }
}
