//! Algorithm 1: walk a primitive plan, accumulate every buffer's lifetime constraints,
//! generate buffers after every step, and execute the plan up to the first step where no
//! feasible buffers exist (a feasible partial plan).

use std::rc::Rc;

use super::{GenerationOptions, LiveBuffer, generate};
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
    let mut t = 0;
    while t < steps.len() {
        // Steps can cost O(n) collision tests each: read the clock at every one.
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
                t += 1;
            }
            Step::ToBuffer(_) => {
                let end = subproblem_end(steps, t);
                let (done, ok) = allocate_subproblem(
                    scene,
                    &mut state,
                    target,
                    &steps[t..end],
                    opts,
                    rng,
                    budget,
                    &mut moves,
                );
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

/// Algorithm 1 on one subproblem; executes its successful prefix into `state`/`moves`.
/// Returns (steps executed, whole subproblem succeeded).
///
/// With `opts.repair`, a step for which no buffers exist is retried after relocating one
/// live buffer (buffer -> buffer move): the relocated buffer's constraints start afresh from
/// the current arrangement, which has more free space than when it was created. The old
/// buffer pose becomes fixed and the other live buffers must keep avoiding it.
#[allow(clippy::too_many_arguments)]
fn allocate_subproblem(
    scene: &Scene,
    state: &mut Arrangement,
    target: &Arrangement,
    sub: &[Step],
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
    moves: &mut Vec<Move>,
) -> (usize, bool) {
    let n = state.len();
    let origin = state.clone();
    // Where each object stands during the walk (None while in a buffer).
    let mut standing: Vec<Option<Pose>> = origin.iter().copied().map(Some).collect();
    let mut live: Vec<LiveBuffer> = Vec::new();
    // Buffer poses each object has left for good (in order).
    let mut frozen: Vec<Vec<Pose>> = vec![Vec::new(); n];
    let mut events: Vec<Event> = Vec::with_capacity(sub.len());
    let mut failed_at = None;
    let prefer_avoid: Rc<Vec<(usize, Footprint)>> = Rc::new(
        (0..n)
            .filter(|&k| !scene.instance.same_pose(k, &origin.pose(k), &target.pose(k)))
            .map(|k| (k, scene.footprint(k, target.pose(k))))
            .collect(),
    );
    let avoid_now = |standing: &[Option<Pose>], o: usize| -> Vec<Footprint> {
        (0..n)
            .filter(|&k| k != o)
            .filter_map(|k| standing[k].map(|p| scene.footprint(k, p)))
            .collect()
    };
    for (t, &step) in sub.iter().enumerate() {
        if budget.expired_precise() {
            failed_at = Some(t);
            break;
        }
        let fresh = match step {
            Step::ToBuffer(o) => {
                live.push(LiveBuffer {
                    object: o,
                    pose: None,
                    avoid: avoid_now(&standing, o),
                    hints: [origin.pose(o), target.pose(o)],
                    prefer_avoid: Rc::clone(&prefer_avoid),
                });
                Vec::new()
            }
            Step::BufferToGoal(o) | Step::StartToGoal(o) => goal_filled(scene, &mut live, o, target),
        };
        // Only the buffers that got a new constraint (or no pose yet) can have become invalid.
        let still_valid = live.iter().all(|b| match b.pose {
            None => false,
            Some(p) => {
                !fresh.contains(&b.object) || {
                    let f = scene.footprint(b.object, p);
                    !scene.overlap(b.avoid.last().expect("constraint just added"), &f)
                }
            }
        });
        if !still_valid && !generate(scene, &mut live, opts, rng, budget) {
            let goal_of_step = match step {
                Step::ToBuffer(_) => None,
                Step::BufferToGoal(o) | Step::StartToGoal(o) => Some(o),
            };
            let relocated = if opts.repair {
                repair(
                    scene,
                    &standing,
                    &mut live,
                    &mut frozen,
                    goal_of_step,
                    target,
                    opts,
                    rng,
                    budget,
                    &avoid_now,
                )
            } else {
                None
            };
            match relocated {
                Some(b) => events.push(Event::Relocate(b)),
                None => {
                    failed_at = Some(t);
                    break;
                }
            }
        }
        events.push(Event::Step(step));
        advance(scene, step, &mut standing, &mut live, &mut frozen, target);
    }
    let done = failed_at.unwrap_or(sub.len());
    let executed = execute(&events, &frozen, &live, state, target, moves);
    debug_assert_eq!(executed, done);
    (done, failed_at.is_none())
}

/// A goal is filled by `o`: every other live buffer must avoid it from now on. Returns the
/// buffers that got the new constraint.
fn goal_filled(scene: &Scene, live: &mut [LiveBuffer], o: usize, target: &Arrangement) -> Vec<usize> {
    let f = scene.footprint(o, target.pose(o));
    let mut fresh = Vec::new();
    for b in live.iter_mut().filter(|b| b.object != o) {
        b.avoid.push(f.clone());
        fresh.push(b.object);
    }
    fresh
}

/// The walk's state after `step`: who stands where, which buffers are live, which are retired
/// (the buffer an object leaves for good becomes an obstacle for the other live buffers).
fn advance(
    scene: &Scene,
    step: Step,
    standing: &mut [Option<Pose>],
    live: &mut Vec<LiveBuffer>,
    frozen: &mut [Vec<Pose>],
    target: &Arrangement,
) {
    match step {
        Step::ToBuffer(o) => standing[o] = None,
        Step::BufferToGoal(o) => {
            let k = live
                .iter()
                .position(|b| b.object == o)
                .expect("buffered object is live");
            let b = live.remove(k);
            let p = b.pose.expect("live buffers have poses after generation");
            let f = scene.footprint(o, p);
            for other in live.iter_mut() {
                other.avoid.push(f.clone());
            }
            frozen[o].push(p);
            standing[o] = Some(target.pose(o));
        }
        Step::StartToGoal(o) => standing[o] = Some(target.pose(o)),
    }
}

/// Replays the walk's events as moves from `state` (updated), with the final buffer poses;
/// returns the primitive steps executed.
fn execute(
    events: &[Event],
    frozen: &[Vec<Pose>],
    live: &[LiveBuffer],
    state: &mut Arrangement,
    target: &Arrangement,
    moves: &mut Vec<Move>,
) -> usize {
    let n = state.len();
    // The k-th buffer pose of object o: frozen ones first, then its live one.
    let buffer_pose = |o: usize, k: usize| -> Pose {
        frozen[o].get(k).copied().unwrap_or_else(|| {
            live.iter()
                .find(|b| b.object == o)
                .and_then(|b| b.pose)
                .expect("every executed buffer step has a pose")
        })
    };
    let mut visits = vec![0usize; n];
    let mut executed = 0;
    for e in events {
        let (o, to) = match *e {
            Event::Step(Step::ToBuffer(o)) => (o, buffer_pose(o, 0)),
            Event::Relocate(o) => {
                visits[o] += 1;
                (o, buffer_pose(o, visits[o]))
            }
            Event::Step(Step::BufferToGoal(o) | Step::StartToGoal(o)) => (o, target.pose(o)),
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

/// Footprints that a buffer created now for object `o` must avoid.
type AvoidNow<'a> = dyn Fn(&[Option<Pose>], usize) -> Vec<Footprint> + 'a;

/// Tries relocating one live buffer (the ones overlapping the goal being filled first) so that
/// generation succeeds; on success returns the relocated object, with `live` and `frozen`
/// updated; on failure leaves them unchanged.
#[allow(clippy::too_many_arguments)]
fn repair(
    scene: &Scene,
    standing: &[Option<Pose>],
    live: &mut Vec<LiveBuffer>,
    frozen: &mut [Vec<Pose>],
    goal_of_step: Option<usize>,
    target: &Arrangement,
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
    avoid_now: &AvoidNow,
) -> Option<usize> {
    let goal_fp = goal_of_step.map(|o| scene.footprint(o, target.pose(o)));
    let mut order: Vec<usize> = (0..live.len())
        .filter(|&k| live[k].pose.is_some() && Some(live[k].object) != goal_of_step)
        .collect();
    // Buffers in the way of the goal being filled are the likely culprits.
    order.sort_by_key(|&k| {
        let f = scene.footprint(live[k].object, live[k].pose.expect("filtered"));
        !goal_fp.as_ref().is_some_and(|g| scene.overlap(g, &f))
    });
    for k in order {
        // Each trial copies every live buffer's constraints: O(live x n).
        if budget.expired_precise() {
            return None;
        }
        let mut trial = live.clone();
        let old = trial[k].pose.expect("filtered");
        let o = trial[k].object;
        let old_fp = scene.footprint(o, old);
        for (j, b) in trial.iter_mut().enumerate() {
            if j != k {
                b.avoid.push(old_fp.clone());
            }
        }
        let mut avoid = avoid_now(standing, o);
        if let (Some(g), Some(x)) = (&goal_fp, goal_of_step)
            && x != o
        {
            avoid.push(g.clone());
        }
        trial[k].avoid = avoid;
        trial[k].pose = None;
        if generate(scene, &mut trial, opts, rng, budget) {
            frozen[o].push(old);
            *live = trial;
            return Some(o);
        }
    }
    None
}
