//! Algorithm 1: walk a primitive plan, accumulate every buffer's lifetime constraints,
//! generate buffers after every step, and execute the plan up to the first step where no
//! feasible buffers exist (a feasible partial plan).

use std::collections::BTreeMap;

use super::index::{self, LiveIndex, Obstacles, Targets, Tick};
use super::{BufferMethod, Constraints, GenerationOptions, LiveBuffer, generate, sampling};
use crate::budget::Budget;
use crate::geometry::Footprint;
use crate::model::{Arrangement, Pose};
use crate::plan::Move;
use crate::rng::Rng;
use crate::scene::Scene;

/// Buffer placements the full attempts of one repair may cost (each candidate's attempt
/// places every live buffer): with few live buffers every candidate gets one.
const REPAIR_FULL_WORK: usize = 4096;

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
    // Built at the first subproblem (a monotone plan never needs them); step t is tick t + 1.
    // The live index is empty between subproblems (every buffer has retired).
    let mut cons: Option<(Constraints, LiveIndex)> = None;
    let mut t = 0;
    while t < steps.len() {
        // A step can cost many collision tests: read the clock and the cap at every one.
        if stop(budget) {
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
                if let Some((c, _)) = cons.as_mut() {
                    c.obstacles.leave(o, t + 1);
                    c.obstacles.fill(o, scene.footprint(o, target.pose(o)), t + 1);
                    c.targets.fill(o, t + 1);
                }
                t += 1;
            }
            Step::ToBuffer(_) => {
                let end = subproblem_end(steps, t);
                let (c, live_index) = cons.get_or_insert_with(|| {
                    let cell = index::cell_size(scene);
                    let mut targets = Targets::new(scene, &state, target);
                    for (k, s) in steps.iter().enumerate() {
                        if let Step::StartToGoal(o) | Step::BufferToGoal(o) = *s {
                            targets.schedule(o, k + 1);
                        }
                    }
                    let c = Constraints {
                        obstacles: Obstacles::new(scene, &state),
                        targets,
                        cell,
                    };
                    (c, LiveIndex::new(scene, cell))
                });
                let mut walk = Walk {
                    scene,
                    target,
                    cons: c,
                    index: live_index,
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

/// The walk ends where it is: the time is up, the run is cancelled or the budget's
/// collision-test cap is reached (a cap `auto` gives an attempt; one allocation of 10,000
/// objects can cost seconds).
fn stop(budget: &Budget) -> bool {
    budget.midway().is_some()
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
    /// The poses of `live`, behind a grid (kept in step with `live`).
    index: &'w mut LiveIndex,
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
            if stop(budget) {
                return (k, false);
            }
            let tick = first + k;
            let goal = match step {
                Step::ToBuffer(o) => {
                    let leaves = self.cons.targets.planned(o);
                    let hints = [origin.pose(o), self.target.pose(o)];
                    self.live.push(LiveBuffer::new(o, tick, leaves, hints));
                    None
                }
                Step::BufferToGoal(o) | Step::StartToGoal(o) => Some(self.goal_filled(o, tick)),
            };
            if !self.buffers_for_step(goal.as_ref(), opts, rng, budget) {
                let goal_of_step = goal.map(|(o, _)| o);
                match opts.repair {
                    true => match self.repair(goal_of_step, tick, opts, rng, budget) {
                        Some(b) => self.events.push(Event::Relocate(b)),
                        None => return (k, false),
                    },
                    false => return (k, false),
                }
            }
            debug_assert!(
                self.live.len() > 64 || self.live.iter().all(|b| self.index.pose(b.object) == b.pose),
                "the live index is out of step"
            );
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

    /// Buffers for the walk after the goal just filled (if any) and the buffer just created:
    /// the old poses are adopted where they stay valid (only a new constraint can invalidate
    /// one); with sampling the invalid ones are re-sampled first ([`sampling::sample_needy`]),
    /// then, failing that, every buffer goes through [`generate`]. False when no buffers were
    /// found (`live` unchanged).
    fn buffers_for_step(
        &mut self,
        goal: Option<&(usize, Footprint)>,
        opts: &GenerationOptions,
        rng: &mut Rng,
        budget: &Budget,
    ) -> bool {
        let mut hit = Vec::new();
        if let Some((o, g)) = goal {
            self.index.overlapping(self.scene, g, *o, |b| hit.push(b));
        }
        let mut needy = self.needy(&hit);
        if needy.is_empty() {
            return true;
        }
        if opts.method == BufferMethod::Sampling && self.sample_needy(&mut needy, opts, rng, budget) {
            return true;
        }
        let ok = generate(self.scene, self.cons, &mut self.live, opts, rng, budget);
        self.sync_index();
        ok
    }

    /// The live buffers (indices into `live`) that need a pose: those without one and those of
    /// the objects in `hit` (whose poses a goal just filled overlaps).
    fn needy(&self, hit: &[usize]) -> Vec<usize> {
        (0..self.live.len())
            .filter(|&k| self.live[k].pose.is_none() || hit.contains(&self.live[k].object))
            .collect()
    }

    /// [`sampling::sample_needy`] on the live buffers `needy`.
    fn sample_needy(
        &mut self,
        needy: &mut [usize],
        opts: &GenerationOptions,
        rng: &mut Rng,
        budget: &Budget,
    ) -> bool {
        sampling::sample_needy(
            self.scene,
            self.cons,
            &mut self.live,
            needy,
            self.index,
            opts,
            rng,
            budget,
        )
    }

    /// Brings `index` in step with the poses of `live` (after a generation that may have
    /// moved any buffer).
    fn sync_index(&mut self) {
        for b in &self.live {
            if b.pose != self.index.pose(b.object) {
                match (b.pose, b.cached_footprint()) {
                    (Some(p), Some(f)) => self.index.put(b.object, p, f.clone()),
                    (Some(p), None) => self.index.put(b.object, p, self.scene.footprint(b.object, p)),
                    (None, _) => {
                        self.index.take(b.object);
                    }
                }
            }
        }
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
                let b = self.live.swap_remove(k);
                self.index.take(o);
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
    ///
    /// Each candidate is first tried in place with only the buffers that need a pose
    /// re-sampled ([`sampling::sample_needy`]); then, for as many candidates as
    /// [`REPAIR_FULL_WORK`] allows, with every buffer through [`generate`] (at 1,600 live
    /// buffers the full attempts for every candidate cost seconds a step).
    fn repair(
        &mut self,
        goal_of_step: Option<usize>,
        tick: Tick,
        opts: &GenerationOptions,
        rng: &mut Rng,
        budget: &Budget,
    ) -> Option<usize> {
        let scene = self.scene;
        let goal_fp = goal_of_step.map(|o| scene.footprint(o, self.target.pose(o)));
        let mut hit = Vec::new();
        if let (Some(o), Some(g)) = (goal_of_step, goal_fp.as_ref()) {
            self.index.overlapping(scene, g, o, |b| hit.push(b));
        }
        let live = &self.live;
        let mut order: Vec<usize> = (0..live.len())
            .filter(|&k| live[k].pose.is_some() && Some(live[k].object) != goal_of_step)
            .collect();
        // Buffers in the way of the goal being filled are the likely culprits.
        order.sort_by_key(|&k| !hit.contains(&live[k].object));
        if opts.method == BufferMethod::Sampling {
            for &k in &order {
                if stop(budget) {
                    return None;
                }
                if let Some(o) = self.relocate_needy(k, &hit, tick, opts, rng, budget) {
                    return Some(o);
                }
            }
        }
        let full = (REPAIR_FULL_WORK / self.live.len().max(1)).max(1);
        for &k in order.iter().take(full) {
            if stop(budget) {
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
                self.sync_index();
                return Some(o);
            }
            self.cons.obstacles.pop(id);
        }
        None
    }

    /// Relocation of live buffer `k` in place: it is born now, and it, the buffers without a
    /// pose and those in `hit` are re-sampled against the others. On failure everything is as
    /// it was.
    fn relocate_needy(
        &mut self,
        k: usize,
        hit: &[usize],
        tick: Tick,
        opts: &GenerationOptions,
        rng: &mut Rng,
        budget: &Budget,
    ) -> Option<usize> {
        let b = &self.live[k];
        let (o, old, born, clear) = (b.object, b.pose.expect("filtered"), b.born, b.clear.clone());
        let id = self.cons.obstacles.freeze(o, self.scene.footprint(o, old), tick);
        self.live[k].born = tick;
        self.live[k].pose = None;
        let mut needy = self.needy(hit);
        if self.sample_needy(&mut needy, opts, rng, budget) {
            self.frozen.entry(o).or_default().push(old);
            return Some(o);
        }
        self.cons.obstacles.pop(id);
        let b = &mut self.live[k];
        (b.born, b.pose, b.clear) = (born, Some(old), clear);
        None
    }
}
