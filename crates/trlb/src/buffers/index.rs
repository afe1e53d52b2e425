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

use crate::geometry::{Aabb, Footprint};
use crate::model::{Arrangement, Pose, Workspace};
use crate::scene::Scene;

/// Ticks of the walk: step `t` of the primitive plan happens at tick `t + 1`; tick 0 is the
/// arrangement the allocation starts from.
pub(crate) type Tick = usize;

/// A placement that has not left.
const NEVER: Tick = Tick::MAX;

/// Placements added since a check up to which [`Obstacles::any_since`] scans one by one
/// rather than querying the grid.
const SHORT_SUFFIX: usize = 32;

/// Ids of boxes bucketed by the cell of their centre; a query visits the cells within the
/// largest inserted half-extent of its box, so each id is seen at most once.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    cell: f64,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<u32>>,
    /// Largest half-extent of any box inserted so far.
    reach: f64,
}

impl Grid {
    /// A grid over the workspace with cells of about `cell`, coarser when that would make
    /// more than about `4 * expected` cells.
    pub(crate) fn new(ws: &Workspace, cell: f64, expected: usize) -> Self {
        let limit = (4 * expected).max(64) as f64;
        let mut cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            ws.width.max(ws.height)
        };
        // Too many cells for the objects (tiny objects on a huge table): coarser cells.
        if (ws.width / cell).ceil() * (ws.height / cell).ceil() > limit {
            cell = (ws.width * ws.height / limit).sqrt();
        }
        let cols = ((ws.width / cell).ceil() as usize).clamp(1, 1 << 16);
        let rows = ((ws.height / cell).ceil() as usize).clamp(1, 1 << 16);
        Grid {
            cell,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
            reach: 0.0,
        }
    }

    fn col(&self, x: f64) -> usize {
        // `as` saturates: negative and NaN go to 0, huge values to the last column.
        ((x / self.cell) as usize).min(self.cols - 1)
    }

    fn row(&self, y: f64) -> usize {
        ((y / self.cell) as usize).min(self.rows - 1)
    }

    fn slot(&self, b: &Aabb) -> usize {
        let c = [0.5 * (b.min[0] + b.max[0]), 0.5 * (b.min[1] + b.max[1])];
        self.row(c[1]) * self.cols + self.col(c[0])
    }

    /// Adds `id` with box `b`.
    pub(crate) fn insert(&mut self, id: u32, b: &Aabb) {
        let h = 0.5 * (b.max[0] - b.min[0]).max(b.max[1] - b.min[1]);
        self.reach = self.reach.max(h);
        let s = self.slot(b);
        self.cells[s].push(id);
    }

    /// Removes `id`, which must be the last id inserted into its cell.
    pub(crate) fn remove_last(&mut self, id: u32, b: &Aabb) {
        let s = self.slot(b);
        let popped = self.cells[s].pop();
        debug_assert_eq!(popped, Some(id));
    }

    /// Removes `id`, inserted with box `b` (kept order of the rest of its cell).
    pub(crate) fn remove(&mut self, id: u32, b: &Aabb) {
        let s = self.slot(b);
        let cell = &mut self.cells[s];
        if let Some(k) = cell.iter().position(|&x| x == id) {
            cell.remove(k);
        }
        debug_assert!(!cell.contains(&id));
    }

    /// Calls `f` with every id whose box may come within `margin` of `b` (a superset).
    pub(crate) fn near(&self, b: &Aabb, margin: f64, mut f: impl FnMut(u32)) {
        // Doubled margin: cell arithmetic must never drop a box at the edge of the range.
        let r = self.reach + 2.0 * margin;
        let (c0, c1) = (self.col(b.min[0] - r), self.col(b.max[0] + r));
        let (r0, r1) = (self.row(b.min[1] - r), self.row(b.max[1] + r));
        for row in r0..=r1 {
            for &id in self.cells[row * self.cols + c0..=row * self.cols + c1]
                .iter()
                .flatten()
            {
                f(id);
            }
        }
    }
}

/// Cell size for an instance's objects: the largest bounding diameter.
pub(crate) fn cell_size(scene: &Scene) -> f64 {
    let inst = scene.instance;
    2.0 * (0..inst.len())
        .map(|i| inst.shape_geometry(i).bounding_radius())
        .fold(0.0, f64::max)
}

/// The fixed footprints of one allocation walk (see the module documentation).
#[derive(Debug)]
pub(crate) struct Obstacles {
    grid: Grid,
    fps: Vec<Footprint>,
    object: Vec<usize>,
    /// Placement in an object's standing pose (start or goal, as opposed to a buffer left):
    /// the tick it was placed at, or `None` for a buffer pose.
    standing_since: Vec<Option<Tick>>,
    /// The tick after the last one the placement stood at; placement `k < n` is object `k`'s
    /// pose at tick 0.
    death: Vec<Tick>,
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
            grid: Grid::new(&scene.instance.workspace(), cell_size(scene), n),
            fps: Vec::with_capacity(n + 16),
            object: Vec::with_capacity(n + 16),
            standing_since: Vec::with_capacity(n + 16),
            death: Vec::with_capacity(n + 16),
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
        self.fps.push(f);
        self.object.push(object);
        self.standing_since.push(since);
        self.death.push(death);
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
        self.death[o] = t + 1;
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
        let f = self.fps.pop().expect("placement to pop");
        self.grid.remove_last(id, &f.aabb());
        self.object.pop();
        self.standing_since.pop();
        self.death.pop();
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
        (first..self.fps.len()).any(|k| {
            self.object[k] != object
                && self.death[k] > born
                && scene.boxes_near(&self.fps[k], f)
                && visit(&self.fps[k])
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
            let k = id as usize;
            if self.object[k] != object && self.death[k] > born && scene.boxes_near(&self.fps[k], f) {
                // Standing since before the buffer's birth: it was in the list by object.
                let key = match self.standing_since[k] {
                    Some(s) if s < born => self.object[k] as u64,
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
            grid: Grid::new(&scene.instance.workspace(), cell, expected),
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
        let (fps, found) = (&self.fps, &mut self.scratch);
        found.clear();
        self.grid.near(&f.aabb(), scene.tol, |id| {
            if scene.boxes_near(&fps[id as usize], f) {
                found.push(id);
            }
        });
        found.sort_unstable();
        found.iter().any(|&id| scene.overlap(&fps[id as usize], f))
    }
}

/// What a candidate buffer pose must also avoid besides its constraints: other buffers.
pub(crate) trait Occupied {
    /// True when `f` overlaps one of the footprints held ([`Scene::overlap`]).
    fn any_overlap(&mut self, scene: &Scene, f: &Footprint) -> bool;
}

impl Occupied for Placed {
    fn any_overlap(&mut self, scene: &Scene, f: &Footprint) -> bool {
        Placed::any_overlap(self, scene, f)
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
            grid: Grid::new(&scene.instance.workspace(), cell, n),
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
        let e = self.entries[object].take();
        if let Some((_, f)) = &e {
            self.grid.remove(object as u32, &f.aabb());
        }
        e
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
}

/// The goals still to be filled (the `+near` soft constraints), with the tick each is filled.
#[derive(Debug)]
pub(crate) struct Targets {
    grid: Grid,
    fps: Vec<Footprint>,
    object: Vec<usize>,
    filled: Vec<Tick>,
    /// Each object's entry (`u32::MAX`: at its target from the start).
    slot: Vec<u32>,
}

impl Targets {
    /// The targets of the objects not at their target in `current`.
    pub(crate) fn new(scene: &Scene, current: &Arrangement, target: &Arrangement) -> Self {
        let n = current.len();
        let mut t = Targets {
            grid: Grid::new(&scene.instance.workspace(), cell_size(scene), n),
            fps: Vec::new(),
            object: Vec::new(),
            filled: Vec::new(),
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
                t.slot[k] = id;
            }
        }
        t
    }

    /// Object `o` reaches its target at tick `at`.
    pub(crate) fn fill(&mut self, o: usize, at: Tick) {
        if let Some(&id) = self.slot.get(o).filter(|&&id| id != u32::MAX) {
            self.filled[id as usize] = at;
        }
    }

    /// How many targets of objects other than `object`, not yet filled before tick `since`,
    /// overlap `f` (every candidate is tested, as the list was).
    pub(crate) fn obstructed(&self, scene: &Scene, object: usize, since: Tick, f: &Footprint) -> usize {
        let mut count = 0;
        self.grid.near(&f.aabb(), scene.tol, |id| {
            let k = id as usize;
            if self.object[k] != object && self.filled[k] >= since && scene.overlap(&self.fps[k], f) {
                count += 1;
            }
        });
        count
    }
}
