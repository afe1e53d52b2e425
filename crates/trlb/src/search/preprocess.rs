//! PP (paper §IV-C): before the labeled planning of a "complex" strongly connected component
//! (one that is not a single vertex or a simple cycle), solve it as an *unlabeled* problem —
//! the component's goal poses are interchangeable slots — with the fewest running buffers,
//! and execute that. Afterwards every object of the component sits on one of the
//! component's goal slots, so the remaining labeled problem is a permutation: disjoint cycles,
//! each needing one running buffer.
//!
//! Unlabeled model (our own formulation): slots are filled one at a time. Filling slot g
//! requires vacating every object still at its start that overlaps g (`U[g]`). With `k`
//! new vacates and `b` objects in buffers, the last vacated object goes straight into g
//! (peak `b + k - 1`); with `k = 0` an object comes from a buffer (peak `b`) or, when the
//! buffers are empty, from its start. Filling a slot with `k = 1`, or with `k = 0` from a
//! non-empty buffer, never raises any later peak (it only grows the vacated set or shrinks
//! the buffer), so those fills are applied eagerly; the search (iterative deepening on the
//! peak, with memory of visited states) branches only on the others.

use std::collections::HashSet;

use rand::seq::SliceRandom;

use super::Context;
use crate::budget::Budget;
use crate::buffers::{Allocation, Step, allocate};
use crate::graph::{Digraph, strongly_connected_components};
use crate::model::Arrangement;
use crate::rng::Rng;

/// States explored by one unlabeled search before falling back to the greedy order.
const UNLABELED_MAX_STATES: usize = 50_000;

/// The local planner with preprocessing, component by component in dependency order.
pub(super) fn local_plan_pp(cx: &mut Context, current: &Arrangement, target: &Arrangement) -> Allocation {
    let moving = cx.run.scene.moving(current, target);
    let g = cx.run.scene.dependency_graph(current, target, &moving);
    let mut done = Allocation {
        moves: Vec::new(),
        reached: current.clone(),
        complete: true,
    };
    // Allocates and executes `steps` toward `goal`, appending to `done`; false on failure.
    let run = |cx: &mut Context, done: &mut Allocation, goal: &Arrangement, steps: &[Step]| {
        let a = allocate(
            &cx.run.scene,
            &done.reached,
            goal,
            steps,
            &cx.generation,
            &mut cx.run.rng,
            &cx.run.budget,
        );
        done.moves.extend(a.moves);
        done.reached = a.reached;
        done.complete = a.complete;
        a.complete
    };
    for comp in strongly_connected_components(&g) {
        if cx.run.budget.expired_precise() {
            done.complete = false;
            return done;
        }
        let mut objects: Vec<usize> = comp.iter().map(|&v| moving[v]).collect();
        let mut sub = cx.run.scene.dependency_graph(&done.reached, target, &objects);
        if is_complex(&sub) && same_shape(cx, &objects) {
            let Some((slot_target, steps)) = reduce(cx, &done.reached, target, &objects) else {
                // Out of time: stop here, like an allocation cut short.
                done.complete = false;
                return done;
            };
            if !run(cx, &mut done, &slot_target, &steps) {
                return done;
            }
            objects.retain(|&o| {
                !cx.run
                    .scene
                    .instance
                    .same_pose(o, &done.reached.pose(o), &target.pose(o))
            });
            sub = cx.run.scene.dependency_graph(&done.reached, target, &objects);
        }
        let steps = cx.primitive_steps(&sub, &objects);
        if !run(cx, &mut done, target, &steps) {
            return done;
        }
    }
    done
}

/// Goal slots are interchangeable only among objects of one shape; mixed components are
/// planned labeled only.
fn same_shape(cx: &Context, objects: &[usize]) -> bool {
    let objs = cx.run.scene.instance.objects();
    objects.iter().all(|&o| objs[o].shape == objs[objects[0]].shape)
}

/// Not a single vertex or a simple cycle: some vertex has more than one successor.
pub(crate) fn is_complex(g: &Digraph) -> bool {
    (0..g.len()).any(|v| g.successors(v).len() > 1)
}

/// How a slot gets its object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fill {
    /// The last of the new vacates goes straight in.
    Direct,
    /// From a buffer.
    FromBuffer,
    /// From its start (buffers empty, no new vacate): the object with this local index.
    FromStart(usize),
}

/// Unlabeled search state: filled slots and vacated objects (local indices into `objects`).
#[derive(Clone, PartialEq, Eq, Hash)]
struct State {
    filled: Vec<bool>,
    vacated: Vec<bool>,
}

struct Unlabeled<'a> {
    /// `blockers[g]`: objects whose current footprint overlaps slot g (goal of `objects[g]`).
    blockers: Vec<Vec<usize>>,
    /// Large components make every step O(n^2): the search stops when this expires.
    budget: &'a Budget,
}

impl Unlabeled<'_> {
    fn new_vacates(&self, s: &State, g: usize) -> usize {
        self.blockers[g].iter().filter(|&&o| !s.vacated[o]).count()
    }

    fn buffered(s: &State) -> usize {
        s.vacated.iter().filter(|&&v| v).count() - s.filled.iter().filter(|&&f| f).count()
    }

    /// Applies fill of slot g; returns the peak of the transition.
    fn apply(&self, s: &mut State, g: usize, fill: Fill) -> usize {
        let b = Self::buffered(s);
        let k = self.new_vacates(s, g);
        for &o in &self.blockers[g] {
            s.vacated[o] = true;
        }
        if let Fill::FromStart(o) = fill {
            s.vacated[o] = true;
        }
        s.filled[g] = true;
        match fill {
            Fill::Direct => b + k - 1,
            Fill::FromBuffer | Fill::FromStart(_) => b,
        }
    }

    /// The fill a slot would use from this state.
    fn fill_for(&self, s: &State, g: usize, start_pick: impl Fn(&State) -> usize) -> Fill {
        if self.new_vacates(s, g) > 0 {
            Fill::Direct
        } else if Self::buffered(s) > 0 {
            Fill::FromBuffer
        } else {
            Fill::FromStart(start_pick(s))
        }
    }

    /// Eager fills that never hurt; appends them to `order`. False when the budget expired
    /// first (the state is then only partly closed).
    fn close(&self, s: &mut State, order: &mut Vec<(usize, Fill)>) -> bool {
        loop {
            if self.budget.expired_precise() {
                return false;
            }
            let free = (0..s.filled.len()).find(|&g| {
                !s.filled[g] && {
                    let k = self.new_vacates(s, g);
                    k == 1 || (k == 0 && Self::buffered(s) > 0)
                }
            });
            let Some(g) = free else { return true };
            let fill = if self.new_vacates(s, g) == 1 {
                Fill::Direct
            } else {
                Fill::FromBuffer
            };
            self.apply(s, g, fill);
            order.push((g, fill));
        }
    }

    /// With empty buffers and nothing to vacate: the object at start blocking most unfilled slots.
    fn start_pick(&self, s: &State) -> usize {
        let n = s.vacated.len();
        let mut score = vec![0usize; n];
        for g in (0..n).filter(|&g| !s.filled[g]) {
            for &o in &self.blockers[g] {
                score[o] += 1;
            }
        }
        (0..n)
            .filter(|&o| !s.vacated[o])
            .max_by_key(|&o| (score[o], std::cmp::Reverse(o)))
            .expect("an unfilled slot implies an object still at start")
    }

    /// Slot order with the fewest running buffers found (exact unless the state cap is hit);
    /// `None` when the budget expired first.
    fn search(&self, rng: &mut Rng) -> Option<Vec<(usize, Fill)>> {
        let n = self.blockers.len();
        let root = State {
            filled: vec![false; n],
            vacated: vec![false; n],
        };
        let mut budget = UNLABELED_MAX_STATES;
        for limit in 0..n {
            let mut seen = HashSet::new();
            let mut order = Vec::new();
            let mut s = root.clone();
            if !self.close(&mut s, &mut order) {
                return None;
            }
            if self.dfs(&mut s, limit, &mut order, &mut seen, &mut budget, rng) {
                return Some(order);
            }
            if self.budget.expired_precise() {
                return None;
            }
            if budget == 0 {
                break;
            }
        }
        self.greedy(rng)
    }

    fn dfs(
        &self,
        s: &mut State,
        limit: usize,
        order: &mut Vec<(usize, Fill)>,
        seen: &mut HashSet<State>,
        budget: &mut usize,
        rng: &mut Rng,
    ) -> bool {
        if s.filled.iter().all(|&f| f) {
            return true;
        }
        if *budget == 0 || self.budget.expired_precise() || !seen.insert(s.clone()) {
            return false;
        }
        *budget -= 1;
        let b = Self::buffered(s);
        let mut cands: Vec<(usize, usize)> = (0..s.filled.len())
            .filter(|&g| !s.filled[g])
            .map(|g| {
                let k = self.new_vacates(s, g);
                (if k > 0 { b + k - 1 } else { b }, g)
            })
            .filter(|&(peak, _)| peak <= limit)
            .collect();
        cands.shuffle(rng);
        cands.sort_by_key(|&(peak, _)| peak);
        for (_, g) in cands {
            let mut next = s.clone();
            let mark = order.len();
            let fill = self.fill_for(&next, g, |st| self.start_pick(st));
            self.apply(&mut next, g, fill);
            order.push((g, fill));
            if !self.close(&mut next, order) {
                return false;
            }
            if self.dfs(&mut next, limit, order, seen, budget, rng) {
                *s = next;
                return true;
            }
            order.truncate(mark);
        }
        false
    }

    /// Repeatedly the cheapest fill (used when the exact search gives up); `None` when the
    /// budget expired first.
    fn greedy(&self, rng: &mut Rng) -> Option<Vec<(usize, Fill)>> {
        let n = self.blockers.len();
        let mut s = State {
            filled: vec![false; n],
            vacated: vec![false; n],
        };
        let mut order = Vec::new();
        loop {
            if !self.close(&mut s, &mut order) {
                return None;
            }
            let b = Self::buffered(&s);
            let mut cands: Vec<(usize, usize)> = (0..n)
                .filter(|&g| !s.filled[g])
                .map(|g| (b + self.new_vacates(&s, g), g))
                .collect();
            if cands.is_empty() {
                return Some(order);
            }
            cands.shuffle(rng);
            cands.sort_by_key(|&(c, _)| c);
            let g = cands[0].1;
            let fill = self.fill_for(&s, g, |st| self.start_pick(st));
            self.apply(&mut s, g, fill);
            order.push((g, fill));
        }
    }
}

/// Solves component `objects` as an unlabeled problem. Returns the slot target (the target
/// with each object of the component sent to the slot it fills) and the primitive steps
/// toward it. Labels are chosen to leave as many objects as possible on their own goal.
fn reduce(
    cx: &mut Context,
    state: &Arrangement,
    target: &Arrangement,
    objects: &[usize],
) -> Option<(Arrangement, Vec<Step>)> {
    let pairs = cx.run.scene.blocking_pairs(state, target, objects);
    let mut blockers = vec![Vec::new(); objects.len()];
    for (g, o) in pairs {
        blockers[g].push(o);
    }
    let problem = Unlabeled {
        blockers,
        budget: &cx.run.budget,
    };
    let order = problem.search(&mut cx.run.rng)?;

    let n = objects.len();
    let mut vacated = vec![false; n];
    let mut pool: Vec<usize> = Vec::new();
    let mut slot_of = vec![usize::MAX; n];
    let mut steps = Vec::new();
    for (g, fill) in order {
        let mut fresh: Vec<usize> = problem.blockers[g]
            .iter()
            .copied()
            .filter(|&o| !vacated[o])
            .collect();
        for &o in &fresh {
            vacated[o] = true;
        }
        let filler = match fill {
            Fill::Direct => {
                // Prefer the object whose own goal this slot is.
                let k = fresh.iter().position(|&o| o == g).unwrap_or(fresh.len() - 1);
                let d = fresh.remove(k);
                for &o in &fresh {
                    steps.push(Step::ToBuffer(objects[o]));
                    pool.push(o);
                }
                steps.push(Step::StartToGoal(objects[d]));
                d
            }
            Fill::FromBuffer => {
                debug_assert!(fresh.is_empty());
                let k = pool.iter().position(|&o| o == g).unwrap_or(0);
                let p = pool.remove(k);
                steps.push(Step::BufferToGoal(objects[p]));
                p
            }
            Fill::FromStart(o) => {
                vacated[o] = true;
                steps.push(Step::StartToGoal(objects[o]));
                o
            }
        };
        slot_of[filler] = g;
    }
    let mut slot_target = target.clone();
    for (k, &o) in objects.iter().enumerate() {
        debug_assert!(slot_of[k] != usize::MAX, "every object fills a slot");
        slot_target.set(o, target.pose(objects[slot_of[k]]));
    }
    Some((slot_target, steps))
}
