//! What buffer generation tests against, behind uniform grids so that a candidate pose costs
//! the footprints near it, not a scan of every object.
//!
//! A buffer's constraints are not stored as lists: every fixed footprint of the walk (each
//! object's pose at the start of the allocation, each goal when it is filled, each buffer pose
//! an object has left for good) is one *placement* with the ticks during which it stood. A
//! buffer born at tick `t` must avoid exactly the placements of other objects still standing
//! at `t` or placed later, i.e. those with `death > t`. Candidates are visited in the order the
//! former per-buffer lists had (standing ones by object, then later ones as they were added),
//! so sums, first hits and the collision-test counter are those of the lists.

use std::cell::RefCell;

use crate::geometry::grid::Grid;
use crate::geometry::{Aabb, Footprint};
use crate::model::{Arrangement, Pose, Workspace};
use crate::scene::Scene;

/// Ticks of the walk: step `t` of the primitive plan happens at tick `t + 1`; tick 0 is the
/// arrangement the allocation starts from.
pub(crate) type Tick = usize;

/// A placement that has not left (a goal not filled, a tick not planned).
pub(crate) const NEVER: Tick = Tick::MAX;

/// Placements added since a check up to which [`Obstacles::any_since`] scans one by one
/// rather than querying the grid.
const SHORT_SUFFIX: usize = 32;

/// A grid over the workspace for about `expected` footprints of objects at most `cell` across
/// (coarser cells when that would make more than about `4 * expected`, at least 64).
fn workspace_grid(ws: &Workspace, cell: f64, expected: usize) -> Grid {
    Grid::new([0.0, 0.0], [ws.width, ws.height], cell, (4 * expected).max(64))
}

/// Cell size for an instance's objects: the largest bounding diameter.
pub(crate) fn cell_size(scene: &Scene) -> f64 {
    let inst = scene.instance;
    2.0 * (0..inst.len())
        .map(|i| inst.shape_geometry(i).bounding_radius())
        .fold(0.0, f64::max)
}

/// What a query of [`Obstacles`] reads of each placement it visits before any narrow-phase
/// test, in one record (a cache line): the footprints themselves are several times larger,
/// and reading their boxes among thousands of them was a quarter of buffer sampling's time
/// on `mixed:n=1000:density=0.5`.
#[derive(Debug, Clone, Copy)]
struct Meta {
    /// The footprint's box.
    aabb: Aabb,
    object: usize,
    /// Placement in an object's standing pose (start or goal, as opposed to a buffer left):
    /// the tick it was placed at, or `None` for a buffer pose.
    standing_since: Option<Tick>,
    /// The tick after the last one the placement stood at; placement `k < n` is object `k`'s
    /// pose at tick 0.
    death: Tick,
}

/// The fixed footprints of one allocation walk (see the module documentation).
#[derive(Debug)]
pub(crate) struct Obstacles {
    grid: Grid,
    fps: Vec<Footprint>,
    /// Per placement, what queries test first ([`Meta`]).
    meta: Vec<Meta>,
    /// Per placement: its serial, increasing and never reused (a placement popped and another
    /// pushed in its place get different serials), so that "placed since serial s" is exact.
    serial: Vec<u64>,
    next_serial: u64,
    /// (visit order key, placement) of one query; reused so a query allocates nothing.
    scratch: RefCell<Vec<(u64, u32)>>,
}

impl Obstacles {
    /// Every object standing at its pose in `current`, from tick 0 on.
    pub(crate) fn new(scene: &Scene, current: &Arrangement) -> Self {
        let n = current.len();
        let mut o = Obstacles {
            grid: workspace_grid(&scene.instance.workspace(), cell_size(scene), n),
            fps: Vec::with_capacity(n + 16),
            meta: Vec::with_capacity(n + 16),
            serial: Vec::with_capacity(n + 16),
            next_serial: 0,
            scratch: RefCell::new(Vec::new()),
        };
        for k in 0..n {
            o.push(scene.footprint(k, current.pose(k)), k, Some(0), NEVER);
        }
        o
    }

    fn push(&mut self, f: Footprint, object: usize, since: Option<Tick>, death: Tick) -> u32 {
        let id = self.fps.len() as u32;
        self.grid.insert(id, &f.aabb());
        self.meta.push(Meta {
            aabb: f.aabb(),
            object,
            standing_since: since,
            death,
        });
        self.fps.push(f);
        self.serial.push(self.next_serial);
        self.next_serial += 1;
        id
    }

    /// The serial the next placement will get: every placement standing now has a smaller one.
    pub(crate) fn next_serial(&self) -> u64 {
        self.next_serial
    }

    /// Object `o` leaves its pose of tick 0 at tick `t` (buffers born later need not avoid it).
    pub(crate) fn leave(&mut self, o: usize, t: Tick) {
        self.meta[o].death = t + 1;
    }

    /// Object `o` stands at its goal (footprint `f`) from tick `t` on.
    pub(crate) fn fill(&mut self, o: usize, f: Footprint, t: Tick) {
        self.push(f, o, Some(t), NEVER);
    }

    /// Object `o` leaves the buffer pose with footprint `f` for good at tick `t`: buffers alive
    /// then avoid it. Returns the placement, for [`Obstacles::pop`].
    pub(crate) fn freeze(&mut self, o: usize, f: Footprint, t: Tick) -> u32 {
        self.push(f, o, None, t + 1)
    }

    /// Undoes the last [`Obstacles::freeze`] (`id` is what it returned).
    pub(crate) fn pop(&mut self, id: u32) {
        debug_assert_eq!(id as usize + 1, self.fps.len());
        self.fps.pop().expect("placement to pop");
        self.grid.remove(id);
        self.meta.pop();
        self.serial.pop();
    }

    /// Like [`Obstacles::any_near`], restricted to the placements with a serial of at least
    /// `since` (those added after a check that covered the older ones): a short suffix is
    /// scanned directly, a long one through the grid.
    pub(crate) fn any_since(
        &self,
        scene: &Scene,
        object: usize,
        born: Tick,
        f: &Footprint,
        since: u64,
        mut visit: impl FnMut(&Footprint) -> bool,
    ) -> bool {
        let first = self.serial.partition_point(|&s| s < since);
        if self.fps.len() - first > SHORT_SUFFIX {
            return self.any_near(scene, object, born, f, visit);
        }
        let b = f.aabb();
        (first..self.fps.len()).any(|k| {
            let m = &self.meta[k];
            m.object != object && m.death > born && scene.aabbs_near(&m.aabb, &b) && visit(&self.fps[k])
        })
    }

    /// Visits the footprints a buffer of `object` born at tick `born` must avoid and whose boxes
    /// pass [`Scene::boxes_near`] with `f`, in list order, until `visit` returns true; returns
    /// whether it did.
    pub(crate) fn any_near(
        &self,
        scene: &Scene,
        object: usize,
        born: Tick,
        f: &Footprint,
        mut visit: impl FnMut(&Footprint) -> bool,
    ) -> bool {
        let mut found = self.scratch.borrow_mut();
        found.clear();
        let b = f.aabb();
        self.grid.near(&b, scene.tol, |id| {
            let m = &self.meta[id as usize];
            if m.object != object && m.death > born && scene.aabbs_near(&m.aabb, &b) {
                // Standing since before the buffer's birth: it was in the list by object.
                let key = match m.standing_since {
                    Some(s) if s < born => m.object as u64,
                    _ => (1u64 << 40) + id as u64,
                };
                found.push((key, id));
            }
        });
        found.sort_unstable();
        found.iter().any(|&(_, id)| visit(&self.fps[id as usize]))
    }
}

/// Footprints placed one by one (the buffers of one generation round), with a grid so that a
/// candidate is tested against the ones near it only, in the order they were placed (so the
/// tests made are those of a scan of the list).
#[derive(Debug)]
pub(crate) struct Placed {
    grid: Grid,
    fps: Vec<Footprint>,
    scratch: Vec<u32>,
}

impl Placed {
    /// Room for about `expected` footprints of objects at most `cell` across.
    pub(crate) fn new(scene: &Scene, cell: f64, expected: usize) -> Self {
        Placed {
            grid: workspace_grid(&scene.instance.workspace(), cell, expected),
            fps: Vec::with_capacity(expected),
            scratch: Vec::new(),
        }
    }

    /// Adds `f`.
    pub(crate) fn push(&mut self, f: Footprint) {
        self.grid.insert(self.fps.len() as u32, &f.aabb());
        self.fps.push(f);
    }

    /// True when `f` overlaps a placed footprint ([`Scene::overlap`]).
    pub(crate) fn any_overlap(&mut self, scene: &Scene, f: &Footprint) -> bool {
        self.gather(scene, f);
        self.scratch
            .iter()
            .any(|&id| scene.overlap(&self.fps[id as usize], f))
    }

    /// The footprints whose boxes pass [`Scene::boxes_near`] with `f`, in placement order,
    /// into the scratch vector.
    fn gather(&mut self, scene: &Scene, f: &Footprint) {
        let (fps, found) = (&self.fps, &mut self.scratch);
        found.clear();
        self.grid.near(&f.aabb(), scene.tol, |id| {
            if scene.boxes_near(&fps[id as usize], f) {
                found.push(id);
            }
        });
        found.sort_unstable();
    }
}

/// What a candidate buffer pose must also avoid besides its constraints: other buffers.
pub(crate) trait Occupied {
    /// True when `f` overlaps one of the footprints held ([`Scene::overlap`]).
    fn any_overlap(&mut self, scene: &Scene, f: &Footprint) -> bool;
    /// Calls `visit` with every footprint held whose box passes [`Scene::boxes_near`] with
    /// `f`, in the order [`Occupied::any_overlap`] tests them.
    fn each_near(&mut self, scene: &Scene, f: &Footprint, visit: &mut dyn FnMut(&Footprint));
}

impl Occupied for Placed {
    fn any_overlap(&mut self, scene: &Scene, f: &Footprint) -> bool {
        Placed::any_overlap(self, scene, f)
    }

    fn each_near(&mut self, scene: &Scene, f: &Footprint, visit: &mut dyn FnMut(&Footprint)) {
        self.gather(scene, f);
        for &id in self.scratch.iter() {
            visit(&self.fps[id as usize]);
        }
    }
}

/// The poses of the live buffers of one allocation walk, by object, behind a grid: kept
/// current across steps, so that a step tests what it adds (a goal filled, a new buffer)
/// against the buffers near it instead of rebuilding a structure of all of them.
#[derive(Debug)]
pub(crate) struct LiveIndex {
    grid: Grid,
    /// Per object: its buffer's pose and footprint while it is in the index.
    entries: Vec<Option<(Pose, Footprint)>>,
    scratch: Vec<u32>,
}

impl LiveIndex {
    /// Empty, for the objects of `scene` (grid cells of `cell`).
    pub(crate) fn new(scene: &Scene, cell: f64) -> Self {
        let n = scene.instance.len();
        LiveIndex {
            grid: workspace_grid(&scene.instance.workspace(), cell, n),
            entries: vec![None; n],
            scratch: Vec::new(),
        }
    }

    /// The pose `object`'s buffer has in the index.
    pub(crate) fn pose(&self, object: usize) -> Option<Pose> {
        self.entries[object].as_ref().map(|(p, _)| *p)
    }

    /// Takes `object`'s buffer out, returning what it held.
    pub(crate) fn take(&mut self, object: usize) -> Option<(Pose, Footprint)> {
        self.grid.remove(object as u32);
        self.entries[object].take()
    }

    /// Puts `object`'s buffer at `pose` (footprint `f`), replacing what it held.
    pub(crate) fn put(&mut self, object: usize, pose: Pose, f: Footprint) {
        self.take(object);
        self.grid.insert(object as u32, &f.aabb());
        self.entries[object] = Some((pose, f));
    }

    /// Calls `hit` with every object (other than `except`) whose buffer overlaps `f`, in
    /// object order.
    pub(crate) fn overlapping(
        &mut self,
        scene: &Scene,
        f: &Footprint,
        except: usize,
        mut hit: impl FnMut(usize),
    ) {
        let found = self.near(scene, f);
        for &id in found.iter() {
            let (_, g) = self.entries[id as usize].as_ref().expect("indexed");
            if id as usize != except && scene.overlap(g, f) {
                hit(id as usize);
            }
        }
        self.scratch = found;
    }

    /// The objects whose boxes pass [`Scene::boxes_near`] with `f`, sorted (the scratch
    /// vector, to be given back).
    fn near(&mut self, scene: &Scene, f: &Footprint) -> Vec<u32> {
        let mut found = std::mem::take(&mut self.scratch);
        found.clear();
        let entries = &self.entries;
        self.grid.near(&f.aabb(), scene.tol, |id| {
            let (_, g) = entries[id as usize].as_ref().expect("indexed");
            if scene.boxes_near(g, f) {
                found.push(id);
            }
        });
        found.sort_unstable();
        found
    }
}

impl Occupied for LiveIndex {
    fn any_overlap(&mut self, scene: &Scene, f: &Footprint) -> bool {
        let found = self.near(scene, f);
        let hit = found.iter().any(|&id| {
            let (_, g) = self.entries[id as usize].as_ref().expect("indexed");
            scene.overlap(g, f)
        });
        self.scratch = found;
        hit
    }

    fn each_near(&mut self, scene: &Scene, f: &Footprint, visit: &mut dyn FnMut(&Footprint)) {
        let found = self.near(scene, f);
        for &id in found.iter() {
            visit(&self.entries[id as usize].as_ref().expect("indexed").1);
        }
        self.scratch = found;
    }
}

/// The goals still to be filled (the `+near` soft constraints), with the tick each is filled
/// and the tick the primitive plan fills it at.
#[derive(Debug)]
pub(crate) struct Targets {
    grid: Grid,
    fps: Vec<Footprint>,
    object: Vec<usize>,
    filled: Vec<Tick>,
    /// The tick of the plan's step that fills each goal ([`Targets::schedule`]; [`NEVER`]
    /// when no step of the plan walked does).
    planned: Vec<Tick>,
    /// Each object's entry (`u32::MAX`: at its target from the start).
    slot: Vec<u32>,
}

impl Targets {
    /// The targets of the objects not at their target in `current`.
    pub(crate) fn new(scene: &Scene, current: &Arrangement, target: &Arrangement) -> Self {
        let n = current.len();
        let mut t = Targets {
            grid: workspace_grid(&scene.instance.workspace(), cell_size(scene), n),
            fps: Vec::new(),
            object: Vec::new(),
            filled: Vec::new(),
            planned: Vec::new(),
            slot: vec![u32::MAX; n],
        };
        for k in 0..n {
            if !scene.instance.at_target(k, &current.pose(k), &target.pose(k)) {
                let f = scene.footprint(k, target.pose(k));
                let id = t.fps.len() as u32;
                t.grid.insert(id, &f.aabb());
                t.fps.push(f);
                t.object.push(k);
                t.filled.push(NEVER);
                t.planned.push(NEVER);
                t.slot[k] = id;
            }
        }
        t
    }

    fn entry(&self, o: usize) -> Option<usize> {
        self.slot
            .get(o)
            .filter(|&&id| id != u32::MAX)
            .map(|&id| id as usize)
    }

    /// The plan fills object `o`'s target at tick `at`.
    pub(crate) fn schedule(&mut self, o: usize, at: Tick) {
        if let Some(k) = self.entry(o) {
            self.planned[k] = at;
        }
    }

    /// The tick the plan fills object `o`'s target at ([`NEVER`] when unknown).
    pub(crate) fn planned(&self, o: usize) -> Tick {
        self.entry(o).map_or(NEVER, |k| self.planned[k])
    }

    /// Object `o` reaches its target at tick `at`.
    pub(crate) fn fill(&mut self, o: usize, at: Tick) {
        if let Some(k) = self.entry(o) {
            self.filled[k] = at;
        }
    }

    /// How many targets of objects other than `object`, not filled yet and planned to be
    /// filled before tick `until` (while a buffer leaving at `until` stands), overlap `f`.
    /// Goals filled later never meet that buffer: counting them (as all goals still to be
    /// filled were counted) left few candidates with no obstruction on dense tables and
    /// ranked the others by goals that do not matter.
    pub(crate) fn obstructed(&self, scene: &Scene, object: usize, until: Tick, f: &Footprint) -> usize {
        let mut count = 0;
        self.grid.near(&f.aabb(), scene.tol, |id| {
            let k = id as usize;
            if self.object[k] != object
                && self.filled[k] == NEVER
                && self.planned[k] < until
                && scene.overlap(&self.fps[k], f)
            {
                count += 1;
            }
        });
        count
    }
}
