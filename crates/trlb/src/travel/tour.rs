//! The tour over a plan's partial order (ours): the reordering half of the travel pass.
//!
//! **The partial order.** Action `e` must stay before a later action `l` when they do not
//! *commute*: same object, or `l`'s place overlaps `e`'s object where it stood before `e`,
//! or the two places overlap. Every order of the actions consistent with these precedences
//! (a linear extension) is a valid plan when the original was: for any other object `u`,
//! `l` then sees `u` at the pose of an action of `u` that commutes with `l` (or at the
//! original pose), and commuting is exactly what makes that pose clear of `l`'s place. So
//! reordering is a dependency-respecting TSP (a sequential ordering problem) and the local
//! search below never needs a collision test: the precedences are computed once, by a sort
//! and sweep over the footprints' boxes (`geometry::cross_pairs`, `all_pairs`), near-linear.
//!
//! **Blocks.** The connected components of the precedence relation are independent: any
//! interleaving of them is valid. Inside a component, the actions are ordered by the
//! precedences only.
//!
//! **Construction.** Three starts: the plan's own order, the nearest neighbour over the
//! *ready set* (the actions whose predecessors are all done; nearest pick from where the end
//! effector is), and the same finishing each component before the next (the components in
//! nearest-neighbour order).
//!
//! **Local search** from each start, the shortest kept, until no move gains:
//! - *Or-opt*: a block of 1 to [`MAX_BLOCK`] consecutive actions moves to a better position
//!   when no action it passes is ordered with it: every allowed position in plans of up to
//!   [`SCAN_ALL`] actions; in longer ones [`SCAN`] positions each side, the ends of the
//!   allowed range and next to the stops nearest to the block's ends ([`NEAR`] of them, from
//!   a grid);
//! - *2-opt*: a segment of at most [`MAX_REVERSAL`] actions, no two of them ordered, is
//!   reversed (the tour is directed: each action goes from its pick to its place, so the gain
//!   is summed along the segment, incrementally);
//! - *component moves*: every component's actions leave their places and go, in their order,
//!   as one contiguous block to the best position of the remaining tour.
//!
//! Precedence checks are O(degree) from the actions' positions and a move's gain O(1), so an
//! Or-opt or 2-opt sweep is quadratic in the plan's length up to [`SCAN_ALL`] actions and
//! about linear beyond; a component move costs O(n) (one per component of two or more
//! actions a sweep). The caller's clock is polled every few steps.

use std::cell::Cell;

use crate::execution::dist;
use crate::geometry::Aabb;
use crate::geometry::grid::Grid;
use crate::plan::Action;
pub(crate) use crate::precedence::Order;
use crate::scene::Scene;

type Point = (f64, f64);

/// Longest block of consecutive actions an Or-opt move takes.
const MAX_BLOCK: usize = 3;
/// Longest segment a 2-opt move reverses.
const MAX_REVERSAL: usize = 48;
/// Stops nearest to a block's pick (by place) and to its place (by pick) that it may be moved
/// next to.
const NEAR: usize = 8;
/// Positions on each side of a block that Or-opt tries, all of them, in plans of more than
/// [`SCAN_ALL`] actions; beyond, only the ends of the allowed range and next to the nearest
/// stops. Up to [`SCAN_ALL`] actions every allowed position is tried (O(n^2) a sweep).
const SCAN: usize = 32;
/// See [`SCAN`].
const SCAN_ALL: usize = 400;
/// Steps between two polls of the clock.
const POLL_EVERY: u32 = 64;

/// The caller's stop condition, polled every [`POLL_EVERY`] calls and latched once true.
pub(super) struct Poll<'a> {
    stop: &'a dyn Fn() -> bool,
    calls: Cell<u32>,
    stopped: Cell<bool>,
}

impl<'a> Poll<'a> {
    /// Polls `stop`.
    pub(super) fn new(stop: &'a dyn Fn() -> bool) -> Poll<'a> {
        Poll {
            stop,
            calls: Cell::new(0),
            stopped: Cell::new(false),
        }
    }

    /// Whether to stop; asks the clock every [`POLL_EVERY`] calls only.
    pub(super) fn stop(&self) -> bool {
        if self.stopped.get() {
            return true;
        }
        let c = self.calls.get().wrapping_add(1);
        self.calls.set(c);
        if c % POLL_EVERY == 1 && (self.stop)() {
            self.stopped.set(true);
        }
        self.stopped.get()
    }

    /// Asks the clock now.
    pub(super) fn stop_now(&self) -> bool {
        if !self.stopped.get() && (self.stop)() {
            self.stopped.set(true);
        }
        self.stopped.get()
    }
}

impl Order {
    /// Actions.
    pub(super) fn len(&self) -> usize {
        self.pick.len()
    }

    /// The travel of the actions in the order `seq`.
    pub(super) fn cost(&self, seq: &[usize]) -> f64 {
        let mut here = self.home;
        let mut sum = 0.0;
        for &k in seq {
            sum += dist(here, self.pick[k]) + dist(self.pick[k], self.place[k]);
            here = self.place[k];
        }
        sum + dist(here, self.home)
    }

    /// Whether `seq` (a permutation of the actions) keeps every precedence.
    #[cfg(test)]
    pub(super) fn respects(&self, seq: &[usize]) -> bool {
        let mut pos = vec![0; seq.len()];
        for (p, &k) in seq.iter().enumerate() {
            pos[k] = p;
        }
        (0..seq.len()).all(|k| self.pred[k].iter().all(|&e| pos[e] < pos[k]))
    }
}

/// The actions reordered for a shorter tour (the plan's own order when nothing is shorter):
/// from every start (only the plan's own order unless `all_starts`), the local search; the
/// shortest result.
pub(super) fn reorder(
    scene: &Scene,
    actions: &[Action],
    all_starts: bool,
    min_gain: f64,
    poll: &Poll,
) -> Vec<Action> {
    let order = Order::of(scene, actions);
    // Neighbour lists only where Or-opt does not try every position.
    let near = (order.len() > SCAN_ALL).then(|| Near::of(&order, SCAN));
    let mut starts = vec![(0..order.len()).collect::<Vec<usize>>()];
    if all_starts {
        starts.push(nearest_ready(&order, false));
        starts.push(nearest_ready(&order, true));
    }
    let mut best: Option<(f64, Vec<usize>)> = None;
    for start in starts {
        if poll.stop_now() && best.is_some() {
            break;
        }
        let mut tour = Tour::new(&order, start);
        local_search(&mut tour, near.as_ref(), min_gain, poll);
        let c = order.cost(&tour.seq);
        if best.as_ref().is_none_or(|(b, _)| c < *b - min_gain) {
            best = Some((c, tour.seq));
        }
    }
    let (_, seq) = best.expect("the plan's own order is a start");
    seq.into_iter().map(|k| actions[k]).collect()
}

/// A dependency-respecting nearest-neighbour order: from where the end effector is, the
/// ready action with the nearest pick (the earliest in the plan on ties); with
/// `by_component`, among the ready actions of the component begun while it is unfinished.
pub(super) fn nearest_ready(order: &Order, by_component: bool) -> Vec<usize> {
    let m = order.len();
    let mut missing: Vec<usize> = order.pred.iter().map(Vec::len).collect();
    let mut ready: Vec<usize> = (0..m).filter(|&k| missing[k] == 0).collect();
    let mut left = order.sizes.clone();
    let mut within: Option<usize> = None;
    let mut here = order.home;
    let mut out = Vec::with_capacity(m);
    while !ready.is_empty() {
        let d2 = |k: usize| {
            let p = order.pick[k];
            (p.0 - here.0).powi(2) + (p.1 - here.1).powi(2)
        };
        let allowed = |k: usize| within.is_none_or(|c| order.component[k] == c);
        // An unfinished component always has a ready action: its earliest one left.
        let (i, &k) = ready
            .iter()
            .enumerate()
            .filter(|&(_, &k)| allowed(k))
            .min_by(|a, b| d2(*a.1).total_cmp(&d2(*b.1)).then(a.1.cmp(b.1)))
            .expect("a ready action qualifies");
        ready.swap_remove(i);
        out.push(k);
        here = order.place[k];
        let c = order.component[k];
        left[c] -= 1;
        within = (by_component && left[c] > 0).then_some(c);
        for &s in &order.succ[k] {
            missing[s] -= 1;
            if missing[s] == 0 {
                ready.push(s);
            }
        }
    }
    out
}

/// For each action, the actions whose places are nearest its pick and those whose picks are
/// nearest its place: where a block starting or ending with it may go.
pub(super) struct Near {
    /// Positions on each side that Or-opt tries, all of them ([`SCAN`]).
    scan: usize,
    places_by_pick: Vec<Vec<usize>>,
    picks_by_place: Vec<Vec<usize>>,
}

impl Near {
    fn of(order: &Order, scan: usize) -> Near {
        let (places, picks) = (points_grid(&order.place), points_grid(&order.pick));
        let nearest = |grid: &Grid, points: &[Point], q: Point, k: usize| -> Vec<usize> {
            let near = grid.nearest([q.0, q.1], NEAR, k as u32, |i| dist(q, points[i as usize]));
            near.into_iter().map(|i| i as usize).collect()
        };
        let m = order.len();
        Near {
            scan,
            places_by_pick: (0..m)
                .map(|k| nearest(&places, &order.place, order.pick[k], k))
                .collect(),
            picks_by_place: (0..m)
                .map(|k| nearest(&picks, &order.pick, order.place[k], k))
                .collect(),
        }
    }
}

/// The points in a grid over their bounding box with about one point a cell (point `k` is
/// id `k`), for nearest-point queries.
fn points_grid(points: &[Point]) -> Grid {
    let fold =
        |f: fn(f64, f64) -> f64, init: f64, axis: fn(&Point) -> f64| points.iter().map(axis).fold(init, f);
    let lo = [
        fold(f64::min, f64::INFINITY, |p| p.0),
        fold(f64::min, f64::INFINITY, |p| p.1),
    ];
    let hi = [
        fold(f64::max, f64::NEG_INFINITY, |p| p.0),
        fold(f64::max, f64::NEG_INFINITY, |p| p.1),
    ];
    // Cells no finer than 1/1024 of the longer side: a bounded grid for points on a line.
    let cell = (hi[0] - lo[0]).max(hi[1] - lo[1]) / 1024.0;
    let mut grid = Grid::new(lo, hi, cell, points.len());
    for (k, p) in points.iter().enumerate() {
        let at = [p.0, p.1];
        grid.insert(k as u32, &Aabb { min: at, max: at });
    }
    grid
}

/// A tour being improved: the actions' order and each action's position in it.
pub(super) struct Tour<'o> {
    order: &'o Order,
    /// Actions in tour order.
    pub(super) seq: Vec<usize>,
    pos: Vec<usize>,
}

impl<'o> Tour<'o> {
    /// The tour `seq` (a linear extension of `order`).
    pub(super) fn new(order: &'o Order, seq: Vec<usize>) -> Tour<'o> {
        let mut pos = vec![0; seq.len()];
        for (p, &k) in seq.iter().enumerate() {
            pos[k] = p;
        }
        Tour { order, seq, pos }
    }

    /// Where the end effector is before the action at position `j`.
    fn exit_before(&self, j: usize) -> Point {
        if j == 0 {
            self.order.home
        } else {
            self.order.place[self.seq[j - 1]]
        }
    }

    /// Where it goes after the action at position `j - 1` (home after the last).
    fn entry_at(&self, j: usize) -> Point {
        if j == self.seq.len() {
            self.order.home
        } else {
            self.order.pick[self.seq[j]]
        }
    }

    fn reindex(&mut self, from: usize, to: usize) {
        for p in from..to {
            self.pos[self.seq[p]] = p;
        }
    }
}

/// Sweeps of the three moves until none gains (or `poll` stops).
pub(super) fn local_search(tour: &mut Tour, near: Option<&Near>, min_gain: f64, poll: &Poll) {
    loop {
        let mut gained = or_opt_sweep(tour, near, min_gain, poll);
        gained |= two_opt_sweep(tour, min_gain, poll);
        gained |= component_sweep(tour, min_gain, poll);
        if !gained || poll.stop_now() {
            break;
        }
    }
}

/// One Or-opt sweep over every block; whether a block moved.
fn or_opt_sweep(tour: &mut Tour, near: Option<&Near>, min_gain: f64, poll: &Poll) -> bool {
    let m = tour.seq.len();
    let mut moved = false;
    for len in 1..=MAX_BLOCK.min(m.saturating_sub(1)) {
        let mut i = 0;
        while i + len <= m && !poll.stop() {
            if let Some(j) = best_block_move(tour, near, i, len, min_gain) {
                let block: Vec<usize> = tour.seq.drain(i..i + len).collect();
                // `j` is the insertion index in the sequence without the block.
                let at = if j <= i { j } else { j - len };
                tour.seq.splice(at..at, block);
                let (a, b) = (i.min(at), (i + len).max(at + len));
                tour.reindex(a, b);
                moved = true;
            }
            i += 1;
        }
    }
    moved
}

/// The best improving destination of the block at positions `i..i + len`: an index `j` of
/// the current sequence before which it goes (`j < i`: earlier; `j > i + len`: later,
/// `j = m` for the end), or `None`. Candidates: [`SCAN`] positions each side, beyond them next
/// to the stops [`Near`] names, within the range the precedences allow.
fn best_block_move(tour: &Tour, near: Option<&Near>, i: usize, len: usize, min_gain: f64) -> Option<usize> {
    let (o, m) = (tour.order, tour.seq.len());
    let block = &tour.seq[i..i + len];
    let (first, last) = (block[0], block[len - 1]);
    // Earlier: before position j for j in lo..i; later: after position j for j in i+len..hi.
    let lo = block
        .iter()
        .flat_map(|&b| &o.pred[b])
        .map(|&p| tour.pos[p])
        .filter(|&p| p < i)
        .max()
        .map_or(0, |p| p + 1);
    let hi = block
        .iter()
        .flat_map(|&b| &o.succ[b])
        .map(|&s| tour.pos[s])
        .filter(|&p| p >= i + len)
        .min()
        .unwrap_or(m);
    let out = dist(tour.exit_before(i), o.pick[first]) + dist(o.place[last], tour.entry_at(i + len))
        - dist(tour.exit_before(i), tour.entry_at(i + len));
    let cost_in = |x: Point, y: Point| dist(x, o.pick[first]) + dist(o.place[last], y) - dist(x, y);
    // Candidate "before position j" (earlier) and "after position j" (later, returned as
    // j + 1), each only where the precedences allow it.
    let earlier =
        |j: usize| (j >= lo && j < i).then(|| (out - cost_in(tour.exit_before(j), o.pick[tour.seq[j]]), j));
    let later = |j: usize| {
        (j >= i + len && j < hi).then(|| (out - cost_in(o.place[tour.seq[j]], tour.entry_at(j + 1)), j + 1))
    };
    let mut best: Option<(f64, usize)> = None;
    let mut consider = |c: Option<(f64, usize)>| {
        if let Some((gain, j)) = c
            && gain > min_gain
            && best.is_none_or(|(g, b)| gain > g || (gain == g && j < b))
        {
            best = Some((gain, j));
        }
    };
    let (from, to) = match near {
        None => (lo, hi),
        Some(n) => (lo.max(i.saturating_sub(n.scan)), hi.min(i + len + n.scan)),
    };
    (from..i).for_each(|j| consider(earlier(j)));
    (i + len..to).for_each(|j| consider(later(j)));
    if let Some(near) = near
        && (from > lo || to < hi)
    {
        // Beyond the scanned window: the ends of the allowed range and the nearest stops.
        consider(earlier(lo));
        consider(later(hi - 1));
        for &u in &near.places_by_pick[first] {
            let p = tour.pos[u];
            consider(if p < i { earlier(p + 1) } else { later(p) });
        }
        for &v in &near.picks_by_place[last] {
            let p = tour.pos[v];
            consider(if p < i {
                earlier(p)
            } else {
                later(p.saturating_sub(1))
            });
        }
    }
    best.map(|(_, j)| j)
}

/// One 2-opt sweep: from each position, the best reversal of a segment starting there whose
/// actions are pairwise unordered; whether one was reversed.
fn two_opt_sweep(tour: &mut Tour, min_gain: f64, poll: &Poll) -> bool {
    let m = tour.seq.len();
    let mut moved = false;
    for i in 0..m {
        if poll.stop() {
            break;
        }
        if let Some(j) = best_reversal(tour, i, min_gain) {
            tour.seq[i..=j].reverse();
            tour.reindex(i, j + 1);
            moved = true;
        }
    }
    moved
}

/// The end `j` of the best improving reversal of positions `i..=j`, or `None`.
fn best_reversal(tour: &Tour, i: usize, min_gain: f64) -> Option<usize> {
    let (o, m, seq) = (tour.order, tour.seq.len(), &tour.seq);
    let x = tour.exit_before(i);
    let (mut forward, mut backward) = (0.0, 0.0);
    let mut best: Option<(f64, usize)> = None;
    for j in i + 1..m.min(i + MAX_REVERSAL) {
        // Stop at the first action ordered after one of the segment's.
        if o.pred[seq[j]].iter().any(|&p| tour.pos[p] >= i) {
            break;
        }
        forward += dist(o.place[seq[j - 1]], o.pick[seq[j]]);
        backward += dist(o.place[seq[j]], o.pick[seq[j - 1]]);
        let y = tour.entry_at(j + 1);
        let now = dist(x, o.pick[seq[i]]) + forward + dist(o.place[seq[j]], y);
        let then = dist(x, o.pick[seq[j]]) + backward + dist(o.place[seq[i]], y);
        let gain = now - then;
        if gain > min_gain && best.is_none_or(|(g, _)| gain > g) {
            best = Some((gain, j));
        }
    }
    best.map(|(_, j)| j)
}

/// One sweep of component moves: each component of at least two actions (Or-opt moves the
/// others), while not the whole plan, goes as one block to the best position of the rest
/// when that shortens the tour; whether one moved.
fn component_sweep(tour: &mut Tour, min_gain: f64, poll: &Poll) -> bool {
    let o = tour.order;
    let m = tour.seq.len();
    let mut moved = false;
    for c in 0..o.sizes.len() {
        if o.sizes[c] < 2 || o.sizes[c] == m || poll.stop() {
            continue;
        }
        let (block, rest): (Vec<usize>, Vec<usize>) = tour.seq.iter().partition(|&&k| o.component[k] == c);
        let now = o.cost(&tour.seq);
        let inner: f64 = block
            .windows(2)
            .map(|w| dist(o.place[w[0]], o.pick[w[1]]))
            .sum::<f64>()
            + block.iter().map(|&k| dist(o.pick[k], o.place[k])).sum::<f64>();
        let base = o.cost(&rest);
        let (first, last) = (o.pick[block[0]], o.place[block[block.len() - 1]]);
        let gap = |g: usize| {
            let x = if g == 0 { o.home } else { o.place[rest[g - 1]] };
            let y = if g == rest.len() { o.home } else { o.pick[rest[g]] };
            dist(x, first) + dist(last, y) - dist(x, y)
        };
        let (g, added) = (0..=rest.len())
            .map(|g| (g, gap(g)))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
            .expect("at least one gap");
        if base + inner + added < now - min_gain {
            let mut seq = rest;
            seq.splice(g..g, block);
            *tour = Tour::new(o, seq);
            moved = true;
        }
    }
    moved
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::execution::{RobotModel, travel};
    use crate::finish::{Checked, check_actions};
    use crate::model::Instance;
    use crate::model::Pose;
    use crate::plan::ActionKind;
    use crate::rng::rng_from_seed;
    use crate::types::Shape;
    use crate::{Budget, ObjectSpec, Workspace};
    use rand::RngExt;
    use rand::seq::SliceRandom;

    fn disc(id: usize, s: Point, g: Point) -> ObjectSpec {
        ObjectSpec {
            id: id as u64,
            shape: Shape::Disc { radius: 0.4 },
            start: Pose::new(s.0, s.1, 0.0),
            goal: Pose::new(g.0, g.1, 0.0),
            weight: 1.0,
        }
    }

    fn to_goal(inst: &Instance, o: usize) -> Action {
        Action {
            object: o,
            to: inst.objects()[o].goal,
            kind: ActionKind::Goal,
        }
    }

    fn line_robot(home: Point) -> RobotModel {
        RobotModel {
            home,
            speed: 1.0,
            pick_s: 0.0,
            place_s: 0.0,
            speed_given: true,
            ..RobotModel::default_for(&crate::Workspace {
                width: 1.0,
                height: 1.0,
            })
        }
    }

    fn valid(inst: &Instance, actions: Vec<Action>) -> bool {
        matches!(
            check_actions(inst, actions, &Budget::unlimited()),
            Checked::Valid(..)
        )
    }

    /// Two rows of discs, each row's goals a random permutation of its starts (cycles of
    /// dependence), and a valid plan: every disc of a row to a buffer row, then to its goal,
    /// the two rows' actions interleaved at random.
    fn random_plan(seed: u64) -> (Instance, Vec<Action>) {
        random_plan_of(seed, 4 + (seed % 4) as usize)
    }

    /// [`random_plan`] with `n` discs a row (`4 n` actions).
    fn random_plan_of(seed: u64, n: usize) -> (Instance, Vec<Action>) {
        let mut rng = rng_from_seed(seed);
        let mut objs = Vec::new();
        let mut rows: Vec<Vec<Action>> = Vec::new();
        for (r, y) in [(0usize, 1.0), (1, 9.0)] {
            let mut perm: Vec<usize> = (0..n).collect();
            perm.shuffle(&mut rng);
            let x = |k: usize| 1.0 + k as f64;
            objs.extend((0..n).map(|k| disc(r * n + k, (x(k), y), (x(perm[k]), y))));
            let mut first: Vec<usize> = (0..n).collect();
            first.shuffle(&mut rng);
            let mut row: Vec<Action> = first
                .iter()
                .map(|&k| Action {
                    object: r * n + k,
                    to: Pose::new(x(k) + rng.random_range(-0.05..0.05), y + 2.0, 0.0),
                    kind: ActionKind::Buffer,
                })
                .collect();
            let mut second: Vec<usize> = (0..n).collect();
            second.shuffle(&mut rng);
            row.extend(second.iter().map(|&k| Action {
                object: r * n + k,
                to: objs[r * n + k].goal,
                kind: ActionKind::Goal,
            }));
            rows.push(row);
        }
        let ws = Workspace {
            width: 1.0 + n as f64,
            height: 12.0,
        };
        let inst = Instance::new(None, ws, objs).unwrap();
        let (mut a, mut b) = (
            rows[0].clone().into_iter().peekable(),
            rows[1].clone().into_iter().peekable(),
        );
        let mut plan = Vec::new();
        while a.peek().is_some() || b.peek().is_some() {
            let take_a = b.peek().is_none() || (a.peek().is_some() && rng.random_range(0..2) == 0);
            plan.extend(if take_a { a.next() } else { b.next() });
        }
        (inst, plan)
    }

    /// A random linear extension of `order`: a random ready action each step.
    fn random_extension(order: &Order, seed: u64) -> Vec<usize> {
        let mut rng = rng_from_seed(seed);
        let mut missing: Vec<usize> = order.pred.iter().map(Vec::len).collect();
        let mut ready: Vec<usize> = (0..order.len()).filter(|&k| missing[k] == 0).collect();
        let mut out = Vec::new();
        while !ready.is_empty() {
            let k = ready.swap_remove(rng.random_range(0..ready.len()));
            out.push(k);
            for &s in &order.succ[k] {
                missing[s] -= 1;
                if missing[s] == 0 {
                    ready.push(s);
                }
            }
        }
        out
    }

    #[test]
    fn every_order_the_precedences_allow_and_every_move_keep_validity() {
        let never = || false;
        let poll = Poll::new(&never);
        for seed in 0..40u64 {
            let (inst, plan) = random_plan(seed);
            assert!(valid(&inst, plan.clone()), "seed {seed}: the test's plan");
            let scene = Scene::new(&inst);
            let order = Order::of(&scene, &plan);
            assert!(order.sizes.len() >= 2, "seed {seed}: the rows are independent");
            let as_actions = |seq: &[usize]| seq.iter().map(|&k| plan[k]).collect::<Vec<_>>();
            let check = |seq: &[usize], what: &str| {
                assert!(order.respects(seq), "seed {seed}: {what} breaks a precedence");
                assert!(valid(&inst, as_actions(seq)), "seed {seed}: {what} is invalid");
            };
            let shuffled = random_extension(&order, seed + 1000);
            check(&shuffled, "a random linear extension");
            check(&nearest_ready(&order, false), "nearest ready");
            check(&nearest_ready(&order, true), "nearest ready by component");
            // A window of one position: the neighbour lists give the other candidates.
            let near = Near::of(&order, 1);
            type Sweep = fn(&mut Tour, Option<&Near>, f64, &Poll) -> bool;
            let sweeps: [(&str, Sweep); 4] = [
                ("or-opt", |t, _, g, p| or_opt_sweep(t, None, g, p)),
                ("or-opt (neighbours)", or_opt_sweep),
                ("2-opt", |t, _, g, p| two_opt_sweep(t, g, p)),
                ("component moves", |t, _, g, p| component_sweep(t, g, p)),
            ];
            for (what, sweep) in sweeps {
                let mut tour = Tour::new(&order, shuffled.clone());
                let before = order.cost(&tour.seq);
                while sweep(&mut tour, Some(&near), 1e-9, &poll) {}
                assert!(
                    order.cost(&tour.seq) <= before + 1e-9,
                    "seed {seed}: {what} lengthened"
                );
                check(&tour.seq, what);
            }
            let out = reorder(&scene, &plan, true, 1e-9, &poll);
            let robot = inst.robot();
            assert!(travel(&inst, &out, robot) <= travel(&inst, &plan, robot) + 1e-9);
            assert!(valid(&inst, out), "seed {seed}: reorder");
        }
    }

    #[test]
    fn two_far_clusters_are_done_one_after_the_other_at_the_known_optimum() {
        // Two chains of four discs on y = 1, each disc's goal where the one before it starts
        // (so each chain goes left to right, each disc one to the left): cluster A at
        // x = 6..9, cluster B at x = 116..119, home (20, 1) near A, between the two. A chain
        // costs 10 inside (1 left, 2 right, ...), entered at its left end, left at its third
        // disc's start. A then B: 14 + 10 + 108 + 10 + 98 = 240; B then A: 96 + 10 + 112 + 10
        // + 12 = 240; any interleaving crosses home twice more (checked over all 70).
        let chain = |base: f64, id: usize| -> Vec<ObjectSpec> {
            (0..4)
                .map(|k| disc(id + k, (base + k as f64, 1.0), (base + k as f64 - 1.0, 1.0)))
                .collect()
        };
        let mut objs = chain(6.0, 0);
        objs.extend(chain(116.0, 4));
        let ws = Workspace {
            width: 121.0,
            height: 2.0,
        };
        let robot = line_robot((20.0, 1.0));
        let inst = Instance::new(None, ws, objs)
            .unwrap()
            .with_robot(robot.clone())
            .unwrap();
        // Chains in their forced order (leftmost first), interleaved A, B, A, B, ...
        let plan: Vec<Action> = [0, 4, 1, 5, 2, 6, 3, 7]
            .iter()
            .map(|&o| to_goal(&inst, o))
            .collect();
        assert!(valid(&inst, plan.clone()));
        let interleavings: Vec<f64> = (0..256u32)
            .filter(|m| m.count_ones() == 4)
            .map(|mask| {
                let (mut a, mut b) = (0..4, 4..8);
                let seq: Vec<Action> = (0..8)
                    .map(|t| if mask >> t & 1 == 1 { a.next() } else { b.next() })
                    .map(|o| to_goal(&inst, o.unwrap()))
                    .collect();
                travel(&inst, &seq, &robot)
            })
            .collect();
        let optimum = interleavings.iter().copied().fold(f64::INFINITY, f64::min);
        assert!((optimum - 240.0).abs() < 1e-9, "{optimum}");
        // Only the two cluster-after-cluster orders reach it.
        assert_eq!(interleavings.iter().filter(|&&t| t < 240.0 + 1e-9).count(), 2);
        let scene = Scene::new(&inst);
        let best = crate::travel::shorten_tour(&scene, &plan, &|| false).unwrap();
        assert!((travel(&inst, &best, &robot) - 240.0).abs() < 1e-9);
        let objects: Vec<usize> = best.iter().map(|a| a.object).collect();
        assert!(
            objects == [0, 1, 2, 3, 4, 5, 6, 7] || objects == [4, 5, 6, 7, 0, 1, 2, 3],
            "{objects:?}"
        );
        assert!(valid(&inst, best));
    }

    /// Three discs on y = 1 at x = 1, 4, 7, each moving right by 1; home (0, 1).
    fn arrows() -> Instance {
        let objs = (0..3)
            .map(|k| disc(k, (1.0 + 3.0 * k as f64, 1.0), (2.0 + 3.0 * k as f64, 1.0)))
            .collect();
        let ws = Workspace {
            width: 9.0,
            height: 2.0,
        };
        Instance::new(None, ws, objs)
            .unwrap()
            .with_robot(line_robot((0.0, 1.0)))
            .unwrap()
    }

    #[test]
    fn a_segment_of_unordered_actions_is_reversed_unless_two_are_ordered() {
        // Objects 2, 1, 0: 7 + 1 + 4 + 1 + 4 + 1 + 2 = 20. Reversed: the left-to-right tour,
        // 2 x 8 = 16, the shortest any tour out to x = 8 can be.
        let inst = arrows();
        let plan: Vec<Action> = [2, 1, 0].iter().map(|&o| to_goal(&inst, o)).collect();
        let scene = Scene::new(&inst);
        let order = Order::of(&scene, &plan);
        assert!(order.pred.iter().all(Vec::is_empty));
        let never = || false;
        let poll = Poll::new(&never);
        let mut tour = Tour::new(&order, (0..3).collect());
        assert!((order.cost(&tour.seq) - 20.0).abs() < 1e-9);
        assert!(two_opt_sweep(&mut tour, 1e-9, &poll));
        assert_eq!(tour.seq, [2, 1, 0]);
        assert!((order.cost(&tour.seq) - 16.0).abs() < 1e-9);
        assert!(!two_opt_sweep(&mut tour, 1e-9, &poll));
        // With plan action 0 (object 2) ordered before plan action 2 (object 0), the whole
        // plan may not be reversed: the best reversal left is of the first two (objects 1,
        // 2, 0: 4 + 1 + 2 + 1 + 7 + 1 + 2 = 18).
        let mut order = Order::of(&scene, &plan);
        order.pred[2].push(0);
        order.succ[0].push(2);
        let mut tour = Tour::new(&order, (0..3).collect());
        assert!(two_opt_sweep(&mut tour, 1e-9, &poll));
        assert_eq!(tour.seq, [1, 0, 2]);
        assert!((order.cost(&tour.seq) - 18.0).abs() < 1e-9);
        assert!(order.respects(&tour.seq));
    }

    #[test]
    fn the_same_plan_gives_the_same_tour() {
        let never = || false;
        let poll = Poll::new(&never);
        for seed in [3u64, 11, 29] {
            let (inst, plan) = random_plan(seed);
            let scene = Scene::new(&inst);
            let a = reorder(&scene, &plan, true, 1e-9, &poll);
            let b = reorder(&scene, &plan, true, 1e-9, &poll);
            assert_eq!(a, b);
            let near = Near::of(&Order::of(&scene, &plan), SCAN);
            let again = Near::of(&Order::of(&scene, &plan), SCAN);
            assert_eq!(near.places_by_pick, again.places_by_pick);
        }
    }

    #[test]
    fn a_plan_longer_than_the_full_scan_takes_the_neighbour_lists_and_stays_valid() {
        let (inst, plan) = random_plan_of(5, SCAN_ALL / 4 + 10);
        assert!(plan.len() > SCAN_ALL);
        let scene = Scene::new(&inst);
        let never = || false;
        let poll = Poll::new(&never);
        let out = reorder(&scene, &plan, true, 1e-9, &poll);
        let robot = inst.robot();
        assert!(travel(&inst, &out, robot) < travel(&inst, &plan, robot));
        assert!(valid(&inst, out.clone()));
        assert_eq!(reorder(&scene, &plan, true, 1e-9, &poll), out);
    }
}
