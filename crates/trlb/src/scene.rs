//! The planners' view of an instance: footprints at any pose, counted collision tests and the
//! dependency graph between a current and a target arrangement.

use crate::budget::Meter;
use crate::geometry::{self, Aabb, Footprint};
use crate::graph::Digraph;
use crate::model::{Arrangement, Instance, Pose};

/// An instance plus the meter of one planning run, on which it counts its collision tests
/// (the run's budgets read their collision-test caps from it: `Budget::max_checks`).
#[derive(Debug)]
pub(crate) struct Scene<'a> {
    /// The instance planned on.
    pub(crate) instance: &'a Instance,
    /// Geometric tolerance (see [`crate::Instance::tolerance`]).
    pub(crate) tol: f64,
    meter: Meter,
}

impl<'a> Scene<'a> {
    /// A scene with a fresh meter.
    pub(crate) fn new(instance: &'a Instance) -> Self {
        Scene {
            instance,
            tol: instance.tolerance(),
            meter: Meter::default(),
        }
    }

    /// Number of narrow-phase tests made so far.
    pub(crate) fn collision_checks(&self) -> u64 {
        self.meter.read().checks
    }

    /// The meter the scene counts on (a run's budget counts on it too: `Run::new`).
    pub(crate) fn meter(&self) -> &Meter {
        &self.meter
    }

    /// Adds `k` narrow-phase tests to the counter.
    pub(crate) fn count(&self, k: u64) {
        self.meter.checks(k);
    }

    /// Footprint of object `i` at `pose`.
    pub(crate) fn footprint(&self, i: usize, pose: Pose) -> Footprint {
        self.instance.footprint(i, pose)
    }

    /// The bounding-box part of [`Scene::overlap`]: false when the boxes are apart by more
    /// than the tolerance (then the footprints cannot overlap). Not counted.
    pub(crate) fn boxes_near(&self, a: &Footprint, b: &Footprint) -> bool {
        self.aabbs_near(&a.aabb(), &b.aabb())
    }

    /// [`Scene::boxes_near`] of two boxes (for indexes that keep the boxes apart from the
    /// footprints).
    #[inline]
    pub(crate) fn aabbs_near(&self, p: &Aabb, q: &Aabb) -> bool {
        let t = self.tol;
        !(p.min[0] > q.max[0] + t
            || q.min[0] > p.max[0] + t
            || p.min[1] > q.max[1] + t
            || q.min[1] > p.max[1] + t)
    }

    /// Overlap test with bounding-box reject; only narrow-phase tests are counted.
    pub(crate) fn overlap(&self, a: &Footprint, b: &Footprint) -> bool {
        if !self.boxes_near(a, b) {
            return false;
        }
        self.count(1);
        geometry::overlaps(a, b, self.tol)
    }

    /// True when `f` lies inside the workspace (within tolerance).
    pub(crate) fn inside(&self, f: &Footprint) -> bool {
        geometry::outside_by(f, &self.instance.workspace()) <= self.tol
    }

    /// True when the robot reaches `pose` ([`Instance::reaches`]): every buffer and
    /// candidate pose a planner makes is tested with it next to [`Scene::inside`].
    pub(crate) fn reaches(&self, pose: &Pose) -> bool {
        self.instance.reaches(pose)
    }

    /// Draws a pose the robot reaches ([`Scene::reaches`]) among up to
    /// [`crate::reach::REACH_TRIES`] from `draw` (buffer sampling, the baselines): with the
    /// default reach the first draw, so plans are those of a robot without a reach; otherwise
    /// the last draw when none is reachable (the caller's test refuses it).
    pub(crate) fn reachable_draw(&self, mut draw: impl FnMut() -> Pose) -> Pose {
        let mut p = draw();
        if self.instance.robot().reaches_everything() {
            return p;
        }
        for _ in 1..crate::reach::REACH_TRIES {
            if self.reaches(&p) {
                break;
            }
            p = draw();
        }
        p
    }

    /// Objects not at their pose of `target` in `current` ([`Instance::at_target`]).
    pub(crate) fn moving(&self, current: &Arrangement, target: &Arrangement) -> Vec<usize> {
        (0..current.len())
            .filter(|&i| !self.instance.at_target(i, &current.pose(i), &target.pose(i)))
            .collect()
    }

    /// Pairs `(k, l)` of indices into `objects` whose target footprint of `objects[k]` overlaps
    /// the current footprint of `objects[l]` (`k == l` included). Broad phase first, so it
    /// costs about n log n plus the true pairs.
    pub(crate) fn blocking_pairs(
        &self,
        current: &Arrangement,
        target: &Arrangement,
        objects: &[usize],
    ) -> Vec<(usize, usize)> {
        let at = |arr: &Arrangement| -> Vec<Footprint> {
            objects.iter().map(|&o| self.footprint(o, arr.pose(o))).collect()
        };
        let (pairs, tests) = geometry::cross_pairs(&at(target), &at(current), self.tol);
        self.count(tests);
        pairs
    }

    /// The dependency graph on `objects` (vertex `k` is object `objects[k]`): an edge
    /// `k -> l` when the target footprint of `objects[k]` overlaps the current footprint of
    /// `objects[l]`.
    pub(crate) fn dependency_graph(
        &self,
        current: &Arrangement,
        target: &Arrangement,
        objects: &[usize],
    ) -> Digraph {
        Digraph::from_edges(objects.len(), &self.blocking_pairs(current, target, objects))
    }
}

/// The dependency graph from `current` to `target`: its vertices are the objects
/// not at their target, in index order (vertex `k` is object `objects[k]` of the returned
/// list), and an edge `k -> l` says that object `objects[k]`'s target footprint overlaps
/// object `objects[l]`'s current one: `objects[l]` has to leave before `objects[k]` can
/// arrive (no self-loops: an object never blocks itself). This is the graph
/// the planners and `inspect` work on.
///
/// Cost: a sort-and-sweep broad phase over the moving objects' footprints, about n log n
/// plus the overlapping pairs.
///
/// ```
/// use trlb::{Instance, ObjectSpec, Pose, Shape, Side, Workspace, dependency_graph};
/// use trlb::graph::strongly_connected_components;
/// // Disc 0 goes where disc 1 starts; disc 2 stays put.
/// let disc = |id, sx: f64, gx: f64| ObjectSpec {
///     id,
///     shape: Shape::Disc { radius: 1.0 },
///     start: Pose::new(sx, 3.0, 0.0),
///     goal: Pose::new(gx, 3.0, 0.0),
///     weight: 1.0,
/// };
/// let ws = Workspace { width: 12.0, height: 6.0 };
/// let inst = Instance::new(None, ws, vec![disc(0, 2.0, 5.0), disc(1, 5.0, 8.0), disc(2, 10.5, 10.5)])?;
/// let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
/// let (objects, g) = dependency_graph(&inst, &start, &goal);
/// assert_eq!(objects, [0, 1]);
/// assert_eq!(g.edges().collect::<Vec<_>>(), [(0, 1)]);
/// assert_eq!(strongly_connected_components(&g).len(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn dependency_graph(
    instance: &Instance,
    current: &Arrangement,
    target: &Arrangement,
) -> (Vec<usize>, Digraph) {
    let scene = Scene::new(instance);
    let objects = scene.moving(current, target);
    let g = scene.dependency_graph(current, target, &objects);
    (objects, g)
}
