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

pub(crate) use allocation::{Allocation, Step, allocate};
pub(crate) use index::cell_size;

use crate::budget::Budget;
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
    /// The tick the plan moves it to its goal at ([`index::NEVER`] when unknown): `+near`
    /// keeps it off the goals filled before then.
    pub leaves: Tick,
    /// Poses to sample near first (where the object is and where it is going).
    pub hints: [Pose; 2],
    /// What is known of `pose`: valid only while `pose` and `born` are those it records.
    pub clear: Option<Clear>,
}

/// A buffer pose known to be inside the workspace and clear of every placement it must
/// avoid with a serial below `upto` ([`index::Obstacles::next_serial`]): re-checking it
/// costs the placements added since, not a query of everything near it. Placements only
/// ever join a buffer's constraints (a placement leaving never frees a buffer already born),
/// so what was clear stays clear of them.
#[derive(Debug, Clone)]
pub(crate) struct Clear {
    pose: Pose,
    born: Tick,
    fp: Footprint,
    upto: u64,
}

impl LiveBuffer {
    /// A buffer of `object` born at `born` and leaving at `leaves`, with no pose yet.
    pub(crate) fn new(object: usize, born: Tick, leaves: Tick, hints: [Pose; 2]) -> Self {
        LiveBuffer {
            object,
            pose: None,
            born,
            leaves,
            hints,
            clear: None,
        }
    }

    /// The footprint at `pose` when the cache holds it.
    pub(crate) fn cached_footprint(&self) -> Option<&Footprint> {
        self.clear
            .as_ref()
            .filter(|c| Some(c.pose) == self.pose && c.born == self.born)
            .map(|c| &c.fp)
    }
}

/// Everything buffers are tested against during one allocation walk: the fixed footprints
/// (hard constraints) and the goals still to be filled (soft constraints: among free samples
/// the one overlapping the fewest of those filled while the buffer stands is preferred, so
/// that a buffer obstructs as few upcoming placements as possible, the paper's "choose
/// acquired constraints carefully"; a sample overlapping none is taken at once).
#[derive(Debug)]
pub(crate) struct Constraints {
    pub obstacles: Obstacles,
    pub targets: Targets,
    /// Grid cell size for the instance's objects ([`index::cell_size`], computed once).
    pub cell: f64,
}

impl Constraints {
    /// True when `f` (a pose of buffer `b`) overlaps something `b` must avoid.
    fn blocked(&self, scene: &Scene, b: &LiveBuffer, f: &Footprint) -> bool {
        self.obstacles
            .any_near(scene, b.object, b.born, f, |a| scene.overlap(a, f))
    }

    /// True when `b` has a pose that is inside, reachable and avoids what `b` must avoid (not
    /// other buffers); answered from and recorded in `b.clear`.
    fn clear(&self, scene: &Scene, b: &mut LiveBuffer) -> bool {
        let Some(p) = b.pose else { return false };
        let now = self.obstacles.next_serial();
        let (object, born) = (b.object, b.born);
        if let Some(c) = b.clear.as_mut().filter(|c| c.pose == p && c.born == born) {
            if c.upto < now {
                let fp = &c.fp;
                if self
                    .obstacles
                    .any_since(scene, object, born, fp, c.upto, |a| scene.overlap(a, fp))
                {
                    return false;
                }
                c.upto = now;
            }
            return true;
        }
        let f = scene.footprint(object, p);
        if !scene.inside(&f) || !scene.reaches(&p) || self.blocked(scene, b, &f) {
            return false;
        }
        self.record(b, f);
        true
    }

    /// Records that `b`'s pose, with footprint `f`, was just found inside and clear.
    fn record(&self, b: &mut LiveBuffer, fp: Footprint) {
        if let Some(pose) = b.pose {
            b.clear = Some(Clear {
                pose,
                born: b.born,
                fp,
                upto: self.obstacles.next_serial(),
            });
        }
    }

    /// How many placements of its lifetime still to come a buffer of `b` at `f` would
    /// obstruct (each would force it to a new pose, valid since its birth, or a relocation).
    fn obstruction(&self, scene: &Scene, b: &LiveBuffer, f: &Footprint) -> usize {
        self.targets.obstructed(scene, b.object, b.leaves, f)
    }
}

/// How buffer poses are generated inside lazy buffer allocation (paper §IV-A.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BufferMethod {
    /// `SP`: sampling free poses.
    Sampling,
    /// `OPT`: optimisation, relaxing all live buffers out of overlap at once.
    Optimization {
        /// `+presample` (ours): one round of sampling first, optimising only when it fails.
        presample: bool,
    },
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
    if all_kept(scene, cons, live, budget) {
        return true;
    }
    match opts.method {
        BufferMethod::Sampling => sampling::generate(scene, cons, live, opts, rng, budget),
        BufferMethod::Optimization { presample } => {
            (presample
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

/// [`all_valid`] when the poses there are are known to avoid each other (every successful
/// generation leaves them so, and a failed one leaves them unchanged): each buffer is tested
/// against its constraints only, most of them answered by its [`Clear`] record.
fn all_kept(scene: &Scene, cons: &Constraints, live: &mut [LiveBuffer], budget: &Budget) -> bool {
    debug_assert!(live.len() > 32 || apart(scene, live), "kept buffer poses overlap");
    for b in live.iter_mut() {
        if budget.expired_precise() || !cons.clear(scene, b) {
            return false;
        }
    }
    true
}

/// No two posed buffers overlap (uncounted tests: a debug check of [`all_kept`]'s premise).
fn apart(scene: &Scene, live: &[LiveBuffer]) -> bool {
    live.iter().enumerate().all(|(k, a)| {
        live[..k]
            .iter()
            .all(|b| match (a.cached_footprint(), b.cached_footprint()) {
                (Some(fa), Some(fb)) => !crate::geometry::overlaps(fa, fb, scene.tol),
                _ => true,
            })
    })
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
        if !scene.inside(&f) || !scene.reaches(&p) || cons.blocked(scene, b, &f) {
            return false;
        }
        if before.any_overlap(scene, &f) {
            return false;
        }
        before.push(f);
    }
    true
}

/// Inside the workspace and the reach (`f` is the footprint at `p`), free of what `b` must
/// avoid and of `placed`.
fn is_free(
    scene: &Scene,
    cons: &Constraints,
    b: &LiveBuffer,
    (p, f): (&Pose, &Footprint),
    placed: &mut impl index::Occupied,
) -> bool {
    scene.inside(f) && scene.reaches(p) && !cons.blocked(scene, b, f) && !placed.any_overlap(scene, f)
}
