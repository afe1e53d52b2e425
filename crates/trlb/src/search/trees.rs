//! ST and BST: search trees whose nodes are feasible arrangements and whose edges are the
//! (partial) plans of local-planner calls. A failed allocation still makes progress: the
//! arrangement it reached becomes a node to resume from.

use super::Context;
use crate::model::Arrangement;
use crate::plan::Move;
use crate::run::{Status, Tree};

/// Why a tree search holding `nodes` nodes must stop now, if it must.
fn limit(cx: &mut Context, nodes: usize) -> Option<Status> {
    cx.run.set_nodes(nodes);
    cx.run.limit()
}

/// ST: expand a uniformly random node toward the goal until an expansion reaches it.
pub(super) fn forward(
    cx: &mut Context,
    start: &Arrangement,
    goal: &Arrangement,
) -> Result<Vec<Move>, Status> {
    let mut tree = Tree::new(start.clone());
    loop {
        if let Some(s) = limit(cx, tree.nodes.len()) {
            return Err(s);
        }
        let x = cx.run.pick(tree.nodes.len());
        let from = tree.nodes[x].clone();
        let a = cx.local_plan(&from, goal);
        let (node, _) = tree.add(a.reached, x, a.moves);
        if a.complete {
            cx.run.set_nodes(tree.nodes.len());
            return Ok(tree.path_from_root(node));
        }
    }
}

/// BST (Algorithm 2): trees rooted at start and goal grow toward each other. Each round
/// expands a random node of one tree toward the other tree's root, then the other tree's
/// node nearest to the new arrangement toward it; the trees swap roles every round. They
/// connect when an expansion reaches its target or lands on a node of the other tree.
pub(super) fn bidirectional(
    cx: &mut Context,
    start: &Arrangement,
    goal: &Arrangement,
) -> Result<Vec<Move>, Status> {
    // trees[0] is rooted at the start, trees[1] at the goal.
    cx.run.room_for_two_roots()?;
    let mut trees = [Tree::new(start.clone()), Tree::new(goal.clone())];
    let mut side = 0usize;
    loop {
        if let Some(s) = limit(cx, trees[0].nodes.len() + trees[1].nodes.len()) {
            return Err(s);
        }
        let (this, other) = (side, 1 - side);
        let x = cx.run.pick(trees[this].nodes.len());
        let from = trees[this].nodes[x].clone();
        let root = trees[other].nodes[0].clone();
        let a = cx.local_plan(&from, &root);
        let (new1, fresh) = trees[this].add(a.reached, x, a.moves);
        if a.complete {
            return Ok(stitch(&trees, this, new1, 0));
        }
        if let Some(m) = trees[other].find(&trees[this].nodes[new1]) {
            return Ok(stitch(&trees, this, new1, m));
        }
        if fresh {
            if let Some(s) = limit(cx, trees[0].nodes.len() + trees[1].nodes.len()) {
                return Err(s);
            }
            let target = trees[this].nodes[new1].clone();
            let near = trees[other].nearest(&target);
            let from = trees[other].nodes[near].clone();
            let b = cx.local_plan(&from, &target);
            let (new2, _) = trees[other].add(b.reached, near, b.moves);
            if b.complete {
                return Ok(stitch(&trees, other, new2, new1));
            }
            if let Some(m) = trees[this].find(&trees[other].nodes[new2]) {
                return Ok(stitch(&trees, other, new2, m));
            }
        }
        side = other;
    }
}

/// The plan through node `a` of tree `ta` and node `b` of the other tree, which hold the
/// same arrangement: start-tree path forward, then goal-tree path replayed backwards.
fn stitch(trees: &[Tree; 2], ta: usize, a: usize, b: usize) -> Vec<Move> {
    let (left, right) = if ta == 0 { (a, b) } else { (b, a) };
    let mut moves = trees[0].path_from_root(left);
    moves.extend(trees[1].path_to_root(right));
    moves
}
