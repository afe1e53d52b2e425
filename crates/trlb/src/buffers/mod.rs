//! Lazy buffer allocation (paper §IV-A.2, Algorithm 1): turn a primitive plan into real
//! pick-n-place actions by choosing buffer poses inside the workspace.
//!
//! A buffer's pose is fixed for its whole lifetime but may be re-chosen retroactively at any
//! later step, so each live buffer carries the list of footprints it must avoid: everything
//! that stood still when it was created, goals filled while it is occupied, and buffers that
//! retired during its lifetime; live buffers must also avoid each other. Generation is by
//! sampling ([`sampling`]) or by optimisation ([`optimization`]).

mod allocation;
mod optimization;
mod sampling;
#[cfg(test)]
mod tests;

pub(crate) use allocation::{Allocation, Move, Step, allocate};

use std::rc::Rc;

use crate::budget::Budget;
use crate::config::BufferMethod;
use crate::geometry::Footprint;
use crate::model::Pose;
use crate::rng::Rng;
use crate::scene::Scene;

/// A buffer that is occupied now: its object, its current choice of pose and what it must
/// avoid for its whole lifetime.
#[derive(Debug, Clone)]
pub(crate) struct LiveBuffer {
    pub object: usize,
    pub pose: Option<Pose>,
    pub avoid: Vec<Footprint>,
    /// Poses to sample near first (where the object is and where it is going).
    pub hints: [Pose; 2],
    /// Soft constraints: targets still to be filled (object, footprint). Among free samples
    /// the one overlapping the fewest of these is preferred, so that a buffer obstructs as
    /// few upcoming placements as possible (the paper's "choose acquired constraints
    /// carefully"); a sample overlapping none is taken at once.
    pub prefer_avoid: Rc<Vec<(usize, Footprint)>>,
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

/// Chooses poses for every live buffer so that each avoids its list and the others. On
/// success every `pose` is `Some` and valid; on failure (or when the budget expires) the
/// poses are left as they were.
pub(crate) fn generate(
    scene: &Scene,
    live: &mut [LiveBuffer],
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
) -> bool {
    if all_valid(scene, live, budget) {
        return true;
    }
    match opts.method {
        crate::config::BufferMethod::Sampling => sampling::generate(scene, live, opts, rng, budget),
        crate::config::BufferMethod::Optimization => {
            (opts.presample
                && sampling::generate(
                    scene,
                    live,
                    &GenerationOptions { rounds: 1, ..*opts },
                    rng,
                    budget,
                ))
                || optimization::generate(scene, live, opts, rng, budget)
        }
    }
}

/// True when every live buffer has a pose that is inside, avoids its list and the others;
/// false as soon as the budget has expired (each buffer costs O(its list) tests).
fn all_valid(scene: &Scene, live: &[LiveBuffer], budget: &Budget) -> bool {
    let fps: Vec<Option<Footprint>> = live
        .iter()
        .map(|b| b.pose.map(|p| scene.footprint(b.object, p)))
        .collect();
    for (k, b) in live.iter().enumerate() {
        let Some(f) = &fps[k] else { return false };
        if budget.expired_precise() {
            return false;
        }
        if !scene.inside(f) || b.avoid.iter().any(|a| scene.overlap(a, f)) {
            return false;
        }
        if fps[..k].iter().flatten().any(|g| scene.overlap(g, f)) {
            return false;
        }
    }
    true
}

/// Free of `avoid` and `placed`, and inside the workspace.
fn is_free(scene: &Scene, f: &Footprint, avoid: &[Footprint], placed: &[Footprint]) -> bool {
    scene.inside(f)
        && !avoid.iter().any(|a| scene.overlap(a, f))
        && !placed.iter().any(|a| scene.overlap(a, f))
}
