//! Lazy buffer allocation (paper §IV-A.2, Algorithm 1): turn a primitive plan into real
//! pick-n-place actions by choosing buffer poses inside the workspace.
//!
//! A buffer's pose is fixed for its whole lifetime but may be re-chosen retroactively at any
//! later step, so each live buffer must avoid everything that stood still when it was
//! created, goals filled while it is occupied, and buffers that retired during its lifetime;
//! live buffers must also avoid each other. These lists are not stored per buffer: one
//! spatial index of the walk's placements with their lifetimes answers them ([`index`]), so
//! a candidate pose costs the footprints near it. Generation is by sampling ([`sampling`]) or
//! by optimisation ([`optimization`]).

mod allocation;
mod index;
mod optimization;
mod sampling;
#[cfg(test)]
mod tests;

pub(crate) use allocation::{Allocation, Move, Step, allocate};

use crate::budget::Budget;
use crate::config::BufferMethod;
use crate::geometry::Footprint;
use crate::model::Pose;
use crate::rng::Rng;
use crate::scene::Scene;
use index::{Obstacles, Placed, Targets, Tick};

/// A buffer that is occupied now: its object, its current choice of pose and when it was
/// born (it must avoid every placement of the walk standing at or after that tick).
#[derive(Debug, Clone)]
pub(crate) struct LiveBuffer {
    pub object: usize,
    pub pose: Option<Pose>,
    pub born: Tick,
    /// Poses to sample near first (where the object is and where it is going).
    pub hints: [Pose; 2],
}

/// Everything buffers are tested against during one allocation walk: the fixed footprints
/// (hard constraints) and the goals still to be filled (soft constraints: among free samples
/// the one overlapping the fewest of these is preferred, so that a buffer obstructs as few
/// upcoming placements as possible, the paper's "choose acquired constraints carefully"; a
/// sample overlapping none is taken at once).
#[derive(Debug)]
pub(crate) struct Constraints {
    pub obstacles: Obstacles,
    pub targets: Targets,
    /// Tick at which the current subproblem began: goals filled before it are no longer
    /// upcoming.
    pub since: Tick,
    /// Grid cell size for the instance's objects ([`index::cell_size`], computed once).
    pub cell: f64,
}

impl Constraints {
    /// True when `f` (a pose of buffer `b`) overlaps something `b` must avoid.
    fn blocked(&self, scene: &Scene, b: &LiveBuffer, f: &Footprint) -> bool {
        self.obstacles
            .any_near(scene, b.object, b.born, f, |a| scene.overlap(a, f))
    }

    /// How many upcoming placements a buffer of `b` at `f` would obstruct.
    fn obstruction(&self, scene: &Scene, b: &LiveBuffer, f: &Footprint) -> usize {
        self.targets.obstructed(scene, b.object, self.since, f)
    }
}

/// Effort settings of buffer generation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GenerationOptions {
    pub method: BufferMethod,
    pub samples_per_buffer: usize,
    pub rounds: usize,
    pub optimization_starts: usize,
    /// `+near`: samples near the hints, scored by the upcoming placements they obstruct.
    pub near: bool,
    /// `+presample`: OPT first tries one round of sampling.
    pub presample: bool,
    /// `+repair`: buffer -> buffer relocations when no buffers exist for a step.
    pub repair: bool,
}

/// Chooses poses for every live buffer so that each avoids its constraints and the others. On
/// success every `pose` is `Some` and valid; on failure (or when the budget expires) the
/// poses are left as they were.
pub(crate) fn generate(
    scene: &Scene,
    cons: &Constraints,
    live: &mut [LiveBuffer],
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
) -> bool {
    if all_valid(scene, cons, live, budget) {
        return true;
    }
    match opts.method {
        crate::config::BufferMethod::Sampling => sampling::generate(scene, cons, live, opts, rng, budget),
        crate::config::BufferMethod::Optimization => {
            (opts.presample
                && sampling::generate(
                    scene,
                    cons,
                    live,
                    &GenerationOptions { rounds: 1, ..*opts },
                    rng,
                    budget,
                ))
                || optimization::generate(scene, cons, live, opts, rng, budget)
        }
    }
}

/// True when every live buffer has a pose that is inside, avoids its constraints and the others;
/// false as soon as the budget has expired (each buffer costs the footprints near it).
fn all_valid(scene: &Scene, cons: &Constraints, live: &[LiveBuffer], budget: &Budget) -> bool {
    // The buffers before k, behind a grid: the test of k against them is not O(live).
    let mut before = Placed::new(scene, cons.cell, live.len());
    for b in live {
        let Some(p) = b.pose else { return false };
        let f = scene.footprint(b.object, p);
        if budget.expired_precise() {
            return false;
        }
        if !scene.inside(&f) || cons.blocked(scene, b, &f) {
            return false;
        }
        if before.any_overlap(scene, &f) {
            return false;
        }
        before.push(f);
    }
    true
}

/// Inside the workspace, free of what `b` must avoid and of `placed`.
fn is_free(scene: &Scene, cons: &Constraints, b: &LiveBuffer, f: &Footprint, placed: &mut Placed) -> bool {
    scene.inside(f) && !cons.blocked(scene, b, f) && !placed.any_overlap(scene, f)
}
