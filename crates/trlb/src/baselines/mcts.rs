//! MCTS (Labbé et al., RA-L 2020): UCT over arrangements with the actions "bring object k
//! to its goal, or, when the goal is blocked, move the blocker nearest to it aside".
//!
//! A node is an arrangement reached from the start; an edge is one pick-n-place. Expanding a
//! node tries one object k not yet tried there among those off their goal: if k's goal is
//! free, k moves there; otherwise the object overlapping k's goal whose position is nearest
//! to it moves to a uniformly sampled free pose that leaves k's goal clear (up to
//! [`BUFFER_TRIES`] samples; an action without a free pose makes no child). A node is fully
//! expanded once every off-goal object has been tried; selection then descends to the child
//! of highest UCT score `W/N + c sqrt(ln N_parent / N)`. The reward of a new node is the
//! fraction of objects at their goal (Labbé's "number of objects at target", divided by n
//! so that the exploration constant `c` means the same for every n); rewards are summed up
//! the path. The search stops at the first arrangement with every object at its goal.
//!
//! Extended beyond the original (equal discs, no orientation) to every shape kind: the
//! blocker and free-pose tests use the scene's footprints and counted collision test, and a
//! non-disc buffer keeps its orientation half of the time and is turned uniformly otherwise.
//! A fully expanded node without live children is marked dead, so an infeasible instance
//! ends with `AttemptsExhausted` instead of spinning until the iteration budget is spent.
//!
//! Nodes store only their move; the arrangement of a node is rebuilt by replaying the path
//! from the start (O(n + depth) per iteration), which keeps 10^5 nodes of 100 objects in a
//! few megabytes instead of gigabytes.

use rand::RngExt;

use super::sample_inside;
use crate::geometry::Footprint;
use crate::model::{Arrangement, Pose};
use crate::plan::Move;
use crate::run::{Run, Status};

/// Free-pose samples per blocker move (the authors' Python MCTS uses 100).
const BUFFER_TRIES: usize = 1000;

/// One node of the search tree.
struct Node {
    parent: usize,
    /// The pick-n-place from the parent (object, new pose); a placeholder at the root.
    step: (usize, Pose),
    children: Vec<usize>,
    /// Objects whose action has been tried here.
    tried: Vec<usize>,
    /// Objects off their goal here (the actions available).
    candidates: usize,
    visits: u64,
    /// Sum of the rewards backed up through this node.
    value: f64,
    dead: bool,
}

impl Node {
    fn new(parent: usize, step: (usize, Pose), candidates: usize) -> Self {
        Node {
            parent,
            step,
            children: Vec::new(),
            tried: Vec::new(),
            candidates,
            visits: 0,
            value: 0.0,
            dead: false,
        }
    }

    fn fully_expanded(&self) -> bool {
        self.tried.len() >= self.candidates
    }
}

/// The search tree and what every iteration needs.
struct Search<'s> {
    nodes: Vec<Node>,
    start: &'s Arrangement,
    goal: &'s Arrangement,
    /// Exploration constant `c`.
    c: f64,
}

impl Search<'_> {
    /// The path of moves from the root to `node`, with their `from` poses.
    fn path(&self, node: usize) -> Vec<Move> {
        let mut steps = Vec::new();
        let mut k = node;
        while k != 0 {
            steps.push(self.nodes[k].step);
            k = self.nodes[k].parent;
        }
        let mut state = self.start.clone();
        steps
            .into_iter()
            .rev()
            .map(|(object, to)| {
                let from = state.pose(object);
                state.set(object, to);
                Move { object, from, to }
            })
            .collect()
    }

    /// Objects of `state` off their goal.
    fn off_goal(&self, cx: &Run, state: &Arrangement) -> Vec<usize> {
        (0..state.len())
            .filter(|&i| !cx.scene.instance.at_target(i, &state.pose(i), &self.goal.pose(i)))
            .collect()
    }

    /// The child of `node` with the highest UCT score among those not dead (first on ties).
    fn select(&self, node: usize) -> Option<usize> {
        let ln_n = (self.nodes[node].visits.max(1) as f64).ln();
        let mut best: Option<(f64, usize)> = None;
        for &ch in &self.nodes[node].children {
            let n = &self.nodes[ch];
            if n.dead {
                continue;
            }
            let v = n.visits.max(1) as f64;
            let score = n.value / v + self.c * (ln_n / v).sqrt();
            if best.is_none_or(|(s, _)| score > s) {
                best = Some((score, ch));
            }
        }
        best.map(|(_, ch)| ch)
    }

    /// Selection: down the fully expanded part of the tree from the root, replaying the moves
    /// on a copy of the start. Returns the node reached and its arrangement, or `None` when a
    /// fully expanded node had no live child (it is buried).
    fn descend(&mut self) -> Option<(usize, Arrangement)> {
        let mut state = self.start.clone();
        let mut node = 0;
        while self.nodes[node].fully_expanded() {
            let Some(ch) = self.select(node) else {
                self.bury(node);
                return None;
            };
            let (o, p) = self.nodes[ch].step;
            state.set(o, p);
            node = ch;
        }
        Some((node, state))
    }

    /// Expansion: tries the untried actions of `node` (at `state`), in random order, until
    /// one makes a child; returns its move, or `None` when every action failed.
    fn expand(
        &mut self,
        cx: &mut Run,
        node: usize,
        state: &Arrangement,
    ) -> Result<Option<(usize, Pose)>, Status> {
        let fps: Vec<Footprint> = (0..state.len())
            .map(|i| cx.scene.footprint(i, state.pose(i)))
            .collect();
        let mut untried: Vec<usize> = self
            .off_goal(cx, state)
            .into_iter()
            .filter(|o| !self.nodes[node].tried.contains(o))
            .collect();
        while !untried.is_empty() {
            if let Some(st) = limit(cx, self.nodes.len(), false) {
                return Err(st);
            }
            let k = untried.swap_remove(cx.rng.random_range(0..untried.len()));
            self.nodes[node].tried.push(k);
            cx.expansion();
            if let Some(step) = action(cx, state, &fps, self.goal, k)? {
                return Ok(Some(step));
            }
        }
        Ok(None)
    }

    /// Marks `node` dead and every ancestor that thereby has no live way forward.
    fn bury(&mut self, mut node: usize) {
        loop {
            self.nodes[node].dead = true;
            if node == 0 {
                return;
            }
            node = self.nodes[node].parent;
            let n = &self.nodes[node];
            if !n.fully_expanded() || n.children.iter().any(|&ch| !self.nodes[ch].dead) {
                return;
            }
        }
    }

    /// Adds `reward` and one visit to `node` and all its ancestors.
    fn back_up(&mut self, mut node: usize, reward: f64) {
        loop {
            self.nodes[node].visits += 1;
            self.nodes[node].value += reward;
            if node == 0 {
                return;
            }
            node = self.nodes[node].parent;
        }
    }
}

/// The action for object `k` in `state` (footprints `fps`): `k` to its goal if that is free,
/// else the blocker nearest to `k`'s goal to a sampled free pose that leaves the goal clear.
/// `Ok(None)` when no free pose was found; `Err` on the time limit.
fn action(
    cx: &mut Run,
    state: &Arrangement,
    fps: &[Footprint],
    goal: &Arrangement,
    k: usize,
) -> Result<Option<(usize, Pose)>, Status> {
    let target = goal.pose(k);
    let gk = cx.scene.footprint(k, target);
    let mut blocker: Option<(f64, usize)> = None;
    for (j, f) in fps.iter().enumerate() {
        if j != k && cx.scene.overlap(&gk, f) {
            let p = state.pose(j);
            let d = (p.x - target.x).powi(2) + (p.y - target.y).powi(2);
            if blocker.is_none_or(|(b, _)| d < b) {
                blocker = Some((d, j));
            }
        }
    }
    let Some((_, j)) = blocker else {
        return Ok(Some((k, target)));
    };
    for _ in 0..BUFFER_TRIES {
        if cx.budget.expired() {
            return Err(Status::TimeLimit);
        }
        let p = sample_inside(cx.scene, &mut cx.rng, j, state.pose(j).theta);
        let f = cx.scene.footprint(j, p);
        if !cx.scene.inside(&f) || !cx.scene.reaches(&p) || cx.scene.overlap(&gk, &f) {
            continue;
        }
        if fps
            .iter()
            .enumerate()
            .all(|(l, g)| l == j || !cx.scene.overlap(g, &f))
        {
            return Ok(Some((j, p)));
        }
    }
    Ok(None)
}

/// Why the search must stop before its next iteration or expansion, if it must.
/// Inside an iteration (`between_iterations` false) the iteration cap does not apply: it is
/// checked before each iteration starts.
fn limit(cx: &mut Run, nodes: usize, between_iterations: bool) -> Option<Status> {
    cx.set_nodes(nodes);
    if between_iterations {
        return cx.limit();
    }
    let work = crate::budget::Work {
        iterations: 0,
        ..cx.budget.spent()
    };
    cx.budget
        .check_work(&work, cx.scene.instance.len())
        .map(Status::from)
}

/// MCTS from `start` to `goal` (see the module docs). Each iteration selects down the fully
/// expanded part of the tree, expands one leaf by one child and backs its reward up. One
/// expansion = one action tried. Stops on the first solution, the time limit, the expansion
/// cap, the node cap, the iteration budget (`AttemptsExhausted`), or when every branch is
/// dead (`AttemptsExhausted`).
pub(crate) fn mcts(
    cx: &mut Run,
    exploration: f64,
    start: &Arrangement,
    goal: &Arrangement,
) -> Result<Vec<Move>, Status> {
    let mut s = Search {
        nodes: Vec::new(),
        start,
        goal,
        c: exploration,
    };
    let n = start.len();
    let off = s.off_goal(cx, start).len();
    s.nodes.push(Node::new(0, (0, Pose::new(0.0, 0.0, 0.0)), off));
    cx.set_nodes(1);
    if off == 0 {
        return Ok(Vec::new());
    }
    loop {
        if let Some(st) = limit(cx, s.nodes.len(), true) {
            return Err(st);
        }
        if s.nodes[0].dead {
            return Err(Status::AttemptsExhausted);
        }
        cx.budget.meter().iteration();
        let Some((node, mut state)) = s.descend() else {
            continue;
        };
        let Some((o, p)) = s.expand(cx, node, &state)? else {
            if s.nodes[node].children.is_empty() {
                s.bury(node);
            }
            continue;
        };
        state.set(o, p);
        let off = s.off_goal(cx, &state).len();
        let id = s.nodes.len();
        s.nodes.push(Node::new(node, (o, p), off));
        s.nodes[node].children.push(id);
        cx.set_nodes(s.nodes.len());
        if off == 0 {
            return Ok(s.path(id));
        }
        s.back_up(id, (n - off) as f64);
    }
}
