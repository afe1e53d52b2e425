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

use super::Context;
use super::unlabeled::{Fill, Unlabeled};
use crate::buffers::{Allocation, Step, allocate};
use crate::graph::{Digraph, strongly_connected_components};
use crate::model::Arrangement;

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
            cx.run.scene,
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
        // Earlier components moved only their own objects: while this one's stand where they
        // stood, its graph is the induced part of the whole one (no new collision tests).
        let untouched = objects.iter().all(|&o| done.reached.pose(o) == current.pose(o));
        let mut sub = match untouched {
            true => g.induced(&comp),
            false => cx.run.scene.dependency_graph(&done.reached, target, &objects),
        };
        if is_complex(&sub) && same_shape(cx, &objects) {
            let Some((slot_target, steps)) = reduce(cx, &done.reached, target, &objects, &sub) else {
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
                    .at_target(o, &done.reached.pose(o), &target.pose(o))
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

/// `blockers[g]`: the objects whose footprint in `state` overlaps slot g, in index order: the
/// graph's successors of g, and g itself when its own start overlaps its goal (the graph
/// drops self-loops).
fn blockers(
    cx: &Context,
    state: &Arrangement,
    target: &Arrangement,
    objects: &[usize],
    sub: &Digraph,
) -> Vec<Vec<usize>> {
    let scene = &cx.run.scene;
    (0..objects.len())
        .map(|g| {
            let o = objects[g];
            let own = scene.overlap(
                &scene.footprint(o, target.pose(o)),
                &scene.footprint(o, state.pose(o)),
            );
            let mut b = sub.successors(g).to_vec();
            if own {
                let at = b.partition_point(|&k| k < g);
                b.insert(at, g);
            }
            b
        })
        .collect()
}

/// Solves component `objects` as an unlabeled problem. Returns the slot target (the target
/// with each object of the component sent to the slot it fills) and the primitive steps
/// toward it. Labels are chosen to leave as many objects as possible on their own goal.
/// `sub` is the component's dependency graph from `state`.
fn reduce(
    cx: &mut Context,
    state: &Arrangement,
    target: &Arrangement,
    objects: &[usize],
    sub: &Digraph,
) -> Option<(Arrangement, Vec<Step>)> {
    let blockers = blockers(cx, state, target, objects, sub);
    let problem = Unlabeled::new(blockers, &cx.run.budget);
    let order = problem.search(&mut cx.run.rng)?;

    let n = objects.len();
    let mut vacated = vec![false; n];
    let mut pool: Vec<usize> = Vec::new();
    let mut slot_of = vec![usize::MAX; n];
    let mut steps = Vec::new();
    for (g, fill) in order {
        let mut fresh: Vec<usize> = problem
            .blockers(g)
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
