//! Algorithm 1: walk a primitive plan, accumulate every buffer's lifetime constraints,
//! generate buffers after every step, and execute the plan up to the first step where no
//! feasible buffers exist (a feasible partial plan).

use std::collections::BTreeMap;

use super::index::{self, Obstacles, Targets, Tick};
use super::{Constraints, GenerationOptions, LiveBuffer, generate};
use crate::budget::Budget;
use crate::geometry::Footprint;
use crate::model::{Arrangement, Pose};
use crate::rng::Rng;
use crate::scene::Scene;

/// One step of a primitive plan, in object indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Step {
    /// Move from the current pose to a buffer.
    ToBuffer(usize),
    /// Move from its buffer to the target.
    BufferToGoal(usize),
    /// Move from the current pose straight to the target.
    StartToGoal(usize),
}

/// A pick-n-place with its origin, so that a path can be replayed backwards.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Move {
    pub object: usize,
    pub from: Pose,
    pub to: Pose,
}

/// Result of allocating and executing (a prefix of) a primitive plan.
#[derive(Debug, Clone)]
pub(crate) struct Allocation {
    pub moves: Vec<Move>,
    pub reached: Arrangement,
    pub complete: bool,
}

/// Allocates buffers for `steps` (a valid primitive plan from `current` toward `target`) and
/// executes it. Subproblems (maximal stretches with a non-empty buffer set) are allocated
/// independently; steps outside them are direct moves. Stops at the first failing step or
/// when the budget expires, returning what was executed.
pub(crate) fn allocate(
    scene: &Scene,
    current: &Arrangement,
    target: &Arrangement,
    steps: &[Step],
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
) -> Allocation {
    let mut state = current.clone();
    let mut moves = Vec::with_capacity(steps.len() + 8);
    // Built at the first subproblem (a monotone plan never needs it); step t is tick t + 1.
    let mut cons: Option<Constraints> = None;
    let mut t = 0;
    while t < steps.len() {
        // A step can cost many collision tests: read the clock at every one.
        if budget.expired_precise() {
            return Allocation {
                moves,
                reached: state,
                complete: false,
            };
        }
        match steps[t] {
            Step::StartToGoal(o) | Step::BufferToGoal(o) => {
                // Outside any subproblem a goal step is a direct move (no buffer is live).
                moves.push(Move {
                    object: o,
                    from: state.pose(o),
                    to: target.pose(o),
                });
                state.set(o, target.pose(o));
                if let Some(c) = cons.as_mut() {
                    c.obstacles.leave(o, t + 1);
                    c.obstacles.fill(o, scene.footprint(o, target.pose(o)), t + 1);
                    c.targets.fill(o, t + 1);
                }
                t += 1;
            }
            Step::ToBuffer(_) => {
                let end = subproblem_end(steps, t);
                let c = cons.get_or_insert_with(|| Constraints {
                    obstacles: Obstacles::new(scene, &state),
                    targets: Targets::new(scene, &state, target),
                    since: 0,
                    cell: index::cell_size(scene),
                });
                c.since = t + 1;
                let mut walk = Walk {
                    scene,
                    target,
                    cons: c,
                    live: Vec::new(),
                    frozen: BTreeMap::new(),
                    events: Vec::with_capacity(end - t),
                };
                let (done, ok) = walk.run(&state, &steps[t..end], t + 1, opts, rng, budget);
                let executed = walk.execute(&mut state, &mut moves);
                debug_assert_eq!(executed, done);
                if !ok {
                    debug_assert!(done < end - t);
                    return Allocation {
                        moves,
                        reached: state,
                        complete: false,
                    };
                }
                t = end;
            }
        }
    }
    Allocation {
        moves,
        reached: state,
        complete: true,
    }
}

/// Index one past the step after which no buffer is live again.
fn subproblem_end(steps: &[Step], start: usize) -> usize {
    let mut live = 0usize;
    for (k, s) in steps.iter().enumerate().skip(start) {
        match s {
            Step::ToBuffer(_) => live += 1,
            Step::BufferToGoal(_) => live -= 1,
            Step::StartToGoal(_) => {}
        }
        if live == 0 {
            return k + 1;
        }
    }
    steps.len()
}

/// What happened at one point of the walk: a primitive step, or (repair) a buffered object
/// moving from its buffer to a fresh one just before the next step.
#[derive(Debug, Clone, Copy)]
enum Event {
    Step(Step),
    Relocate(usize),
}

/// Algorithm 1 on one subproblem: the walk's state.
struct Walk<'w, 's> {
    scene: &'w Scene<'s>,
    target: &'w Arrangement,
    cons: &'w mut Constraints,
    live: Vec<LiveBuffer>,
    /// Buffer poses each object has left for good, in order.
    frozen: BTreeMap<usize, Vec<Pose>>,
    events: Vec<Event>,
}

impl Walk<'_, '_> {
    /// Walks `sub` (its step `k` at tick `first + k`) from `origin`; returns (steps that can be
    /// executed, whole subproblem succeeded).
    ///
    /// With `opts.repair`, a step for which no buffers exist is retried after relocating one
    /// live buffer (buffer -> buffer move): the relocated buffer's constraints start afresh
    /// from the current arrangement, which has more free space than when it was created. The
    /// old buffer pose becomes fixed and the other live buffers must keep avoiding it.
    fn run(
        &mut self,
        origin: &Arrangement,
        sub: &[Step],
        first: Tick,
        opts: &GenerationOptions,
        rng: &mut Rng,
        budget: &Budget,
    ) -> (usize, bool) {
        for (k, &step) in sub.iter().enumerate() {
            if budget.expired_precise() {
                return (k, false);
            }
            let tick = first + k;
            let goal = match step {
                Step::ToBuffer(o) => {
                    self.live
                        .push(LiveBuffer::new(o, tick, [origin.pose(o), self.target.pose(o)]));
                    None
                }
                Step::BufferToGoal(o) | Step::StartToGoal(o) => Some(self.goal_filled(o, tick)),
            };
            if !self.still_valid(goal.as_ref())
                && !generate(self.scene, self.cons, &mut self.live, opts, rng, budget)
            {
                let goal_of_step = goal.map(|(o, _)| o);
                match opts.repair {
                    true => match self.repair(goal_of_step, tick, opts, rng, budget) {
                        Some(b) => self.events.push(Event::Relocate(b)),
                        None => return (k, false),
                    },
                    false => return (k, false),
                }
            }
            self.events.push(Event::Step(step));
            self.advance(step, tick);
        }
        (sub.len(), true)
    }

    /// A goal is filled by `o` at `tick`: every other live buffer must avoid it from now on.
    fn goal_filled(&mut self, o: usize, tick: Tick) -> (usize, Footprint) {
        let f = self.scene.footprint(o, self.target.pose(o));
        self.cons.obstacles.fill(o, f.clone(), tick);
        self.cons.targets.fill(o, tick);
        (o, f)
    }

    /// Every live buffer has a pose, and the goal just filled (if any) misses the others: only
    /// a new constraint can invalidate a pose.
    fn still_valid(&self, goal: Option<&(usize, Footprint)>) -> bool {
        self.live.iter().all(|b| match (b.pose, goal) {
            (None, _) => false,
            (Some(_), None) => true,
            (Some(p), Some((o, g))) => {
                b.object == *o
                    || match b.cached_footprint() {
                        Some(f) => !self.scene.overlap(g, f),
                        None => !self.scene.overlap(g, &self.scene.footprint(b.object, p)),
                    }
            }
        })
    }

    /// The walk's state after `step`: which buffers are live, which are retired (the buffer an
    /// object leaves for good becomes an obstacle for the other live buffers).
    fn advance(&mut self, step: Step, tick: Tick) {
        match step {
            Step::ToBuffer(o) | Step::StartToGoal(o) => self.cons.obstacles.leave(o, tick),
            Step::BufferToGoal(o) => {
                let k = self
                    .live
                    .iter()
                    .position(|b| b.object == o)
                    .expect("buffered object is live");
                let b = self.live.remove(k);
                let p = b.pose.expect("live buffers have poses after generation");
                self.cons.obstacles.freeze(o, self.scene.footprint(o, p), tick);
                self.frozen.entry(o).or_default().push(p);
            }
        }
    }

    /// Replays the walk's events as moves from `state` (updated), with the final buffer poses;
    /// returns the primitive steps executed.
    fn execute(&self, state: &mut Arrangement, moves: &mut Vec<Move>) -> usize {
        // The k-th buffer pose of object o: frozen ones first, then its live one.
        let buffer_pose = |o: usize, k: usize| -> Pose {
            self.frozen
                .get(&o)
                .and_then(|v| v.get(k))
                .copied()
                .unwrap_or_else(|| {
                    self.live
                        .iter()
                        .find(|b| b.object == o)
                        .and_then(|b| b.pose)
                        .expect("every executed buffer step has a pose")
                })
        };
        let mut visits: BTreeMap<usize, usize> = BTreeMap::new();
        let mut executed = 0;
        for e in &self.events {
            let (o, to) = match *e {
                Event::Step(Step::ToBuffer(o)) => (o, buffer_pose(o, 0)),
                Event::Relocate(o) => {
                    let v = visits.entry(o).or_default();
                    *v += 1;
                    (o, buffer_pose(o, *v))
                }
                Event::Step(Step::BufferToGoal(o) | Step::StartToGoal(o)) => (o, self.target.pose(o)),
            };
            if let Event::Step(_) = e {
                executed += 1;
            }
            moves.push(Move {
                object: o,
                from: state.pose(o),
                to,
            });
            state.set(o, to);
        }
        executed
    }

    /// Tries relocating one live buffer (the ones overlapping the goal being filled first) so
    /// that generation succeeds; on success returns the relocated object, with `live` and
    /// `frozen` updated; on failure leaves them unchanged.
    fn repair(
        &mut self,
        goal_of_step: Option<usize>,
        tick: Tick,
        opts: &GenerationOptions,
        rng: &mut Rng,
        budget: &Budget,
    ) -> Option<usize> {
        let (scene, live) = (self.scene, &self.live);
        let goal_fp = goal_of_step.map(|o| scene.footprint(o, self.target.pose(o)));
        let mut order: Vec<usize> = (0..live.len())
            .filter(|&k| live[k].pose.is_some() && Some(live[k].object) != goal_of_step)
            .collect();
        // Buffers in the way of the goal being filled are the likely culprits.
        order.sort_by_key(|&k| {
            let f = scene.footprint(live[k].object, live[k].pose.expect("filtered"));
            !goal_fp.as_ref().is_some_and(|g| scene.overlap(g, &f))
        });
        for k in order {
            if budget.expired_precise() {
                return None;
            }
            let mut trial = self.live.clone();
            let old = trial[k].pose.expect("filtered");
            let o = trial[k].object;
            // The old pose stays an obstacle for the others; the relocated buffer is born now
            // (it avoids what stands now, the goal being filled included).
            let id = self.cons.obstacles.freeze(o, scene.footprint(o, old), tick);
            trial[k].born = tick;
            trial[k].pose = None;
            if generate(scene, self.cons, &mut trial, opts, rng, budget) {
                self.frozen.entry(o).or_default().push(old);
                self.live = trial;
                return Some(o);
            }
            self.cons.obstacles.pop(id);
        }
        None
    }
}
