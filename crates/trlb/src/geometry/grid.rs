//! The planners' broad-phase index: one uniform grid of ids bucketed by the cell of their box
//! centre (or point), updated in O(1) per insertion, removal or move instead of rebuilt. It
//! serves buffer generation (`buffers::index`: placements, goals, live buffers), buffer-visit
//! removal (`auto`), the tour's nearest stops and the generator's packing sweeps. The
//! validator keeps a grid of its own on purpose: it is the independent check of what the
//! planners built, so it shares nothing with them but the geometry kernels.
//!
//! Two queries, for two kinds of users:
//! - [`Grid::near`]: every id whose box may come within a margin of a box, whatever their
//!   sizes (the cells within the largest inserted half-extent);
//! - [`Grid::around`]: the ids in the 3 x 3 cells around a box's centre, which holds every box
//!   overlapping it when no box is larger than a cell (grids made by [`Grid::of_boxes`]): two
//!   overlapping boxes have centres less than one box size apart along each axis. Centres
//!   outside the region fall into the border cells, which keeps that argument true (clamping
//!   cell indices never separates two indices by more than one).
//!
//! Within a cell ids are in insertion order but for removals (the last one takes the removed
//! one's place), and cells are visited row by row: callers whose count of narrow-phase tests
//! depends on the order (buffer-visit removal stops at a first hit) see it unchanged by
//! queries, and the others sort what they find.

use crate::geometry::Aabb;

/// An id that is in no cell.
const NOWHERE: u32 = u32::MAX;

/// The grid (see the module documentation).
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    lo: [f64; 2],
    cell: f64,
    cols: usize,
    rows: usize,
    /// Ids of each cell.
    cells: Vec<Vec<u32>>,
    /// The cell of each id ([`NOWHERE`]: not in the grid).
    slot: Vec<u32>,
    /// Largest half-extent of any box inserted so far.
    reach: f64,
}

fn centre(b: &Aabb) -> [f64; 2] {
    [0.5 * (b.min[0] + b.max[0]), 0.5 * (b.min[1] + b.max[1])]
}

impl Grid {
    /// An empty grid over the region `[lo, hi]` with square cells of side `cell` (the whole
    /// region when `cell` is not a positive number), coarser when that would make more than
    /// about `limit` cells: a sparse scene of few objects does not allocate a huge grid.
    pub(crate) fn new(lo: [f64; 2], hi: [f64; 2], cell: f64, limit: usize) -> Self {
        let span = [(hi[0] - lo[0]).max(0.0), (hi[1] - lo[1]).max(0.0)];
        let mut cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            span[0].max(span[1]).max(f64::MIN_POSITIVE)
        };
        let limit = limit.max(1) as f64;
        if (span[0] / cell + 1.0) * (span[1] / cell + 1.0) > limit {
            cell = ((span[0] + cell) * (span[1] + cell) / limit).sqrt().max(cell);
        }
        let cols = (span[0] / cell) as usize + 1;
        let rows = (span[1] / cell) as usize + 1;
        Grid {
            lo,
            cell,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
            slot: Vec::new(),
            reach: 0.0,
        }
    }

    /// A grid over `[lo, hi]` holding `boxes` (id `i` has box `i`), for [`Grid::around`]:
    /// `size` is the largest side of any box that will ever be inserted or queried; at most
    /// about 4 cells an object.
    pub(crate) fn of_boxes(boxes: &[Aabb], lo: [f64; 2], hi: [f64; 2], size: f64) -> Self {
        let mut grid = Grid::new(lo, hi, size.max(f64::MIN_POSITIVE), 4 * boxes.len().max(1));
        grid.slot.reserve(boxes.len());
        for (i, b) in boxes.iter().enumerate() {
            grid.insert(i as u32, b);
        }
        grid
    }

    /// Column and row of a point, clamped into the grid.
    fn coords(&self, p: [f64; 2]) -> (usize, usize) {
        // `as usize` saturates: negative offsets and NaN give 0, huge ones the last index.
        let x = ((p[0] - self.lo[0]) / self.cell) as usize;
        let y = ((p[1] - self.lo[1]) / self.cell) as usize;
        (x.min(self.cols - 1), y.min(self.rows - 1))
    }

    fn cell_of(&self, b: &Aabb) -> usize {
        let (x, y) = self.coords(centre(b));
        y * self.cols + x
    }

    /// Adds `id` (not in the grid) with box `b`.
    pub(crate) fn insert(&mut self, id: u32, b: &Aabb) {
        let h = 0.5 * (b.max[0] - b.min[0]).max(b.max[1] - b.min[1]);
        self.reach = self.reach.max(h);
        let c = self.cell_of(b);
        self.cells[c].push(id);
        let i = id as usize;
        if i >= self.slot.len() {
            self.slot.resize(i + 1, NOWHERE);
        }
        debug_assert_eq!(self.slot[i], NOWHERE, "id {id} inserted twice");
        self.slot[i] = c as u32;
    }

    /// Takes `id` out of its cell (the cell's last id takes its place: O(1) for the id
    /// inserted last).
    fn unlink(&mut self, id: u32, cell: usize) {
        let members = &mut self.cells[cell];
        let at = members
            .iter()
            .rposition(|&m| m == id)
            .expect("an id is in the cell of its slot");
        members.swap_remove(at);
    }

    /// Removes `id`, if it is in the grid.
    pub(crate) fn remove(&mut self, id: u32) {
        let Some(&c) = self.slot.get(id as usize).filter(|&&c| c != NOWHERE) else {
            return;
        };
        self.unlink(id, c as usize);
        self.slot[id as usize] = NOWHERE;
    }

    /// `id`, in the grid, now has box `b`.
    pub(crate) fn update(&mut self, id: u32, b: &Aabb) {
        let h = 0.5 * (b.max[0] - b.min[0]).max(b.max[1] - b.min[1]);
        self.reach = self.reach.max(h);
        let new = self.cell_of(b);
        let old = self.slot[id as usize] as usize;
        if new == old {
            return;
        }
        self.unlink(id, old);
        self.cells[new].push(id);
        self.slot[id as usize] = new as u32;
    }

    /// Calls `f` with the ids of the cells in columns `xs` and rows `ys`, row by row.
    #[inline]
    fn visit(&self, xs: (usize, usize), ys: (usize, usize), f: &mut impl FnMut(u32)) {
        for y in ys.0..=ys.1 {
            for &id in self.cells[y * self.cols + xs.0..=y * self.cols + xs.1]
                .iter()
                .flatten()
            {
                f(id);
            }
        }
    }

    /// Calls `f` with every id whose box may come within `margin` of `b` (a superset), each
    /// once.
    pub(crate) fn near(&self, b: &Aabb, margin: f64, mut f: impl FnMut(u32)) {
        // Doubled margin: cell arithmetic must never drop a box at the edge of the range.
        let r = self.reach + 2.0 * margin;
        let (x0, y0) = self.coords([b.min[0] - r, b.min[1] - r]);
        let (x1, y1) = self.coords([b.max[0] + r, b.max[1] + r]);
        self.visit((x0, x1), (y0, y1), &mut f);
    }

    /// Calls `f` with every id in the 3 x 3 cells around `b`'s centre, each once: all whose
    /// box may overlap `b` when no box is larger than a cell ([`Grid::of_boxes`]).
    #[inline]
    pub(crate) fn around(&self, b: &Aabb, mut f: impl FnMut(u32)) {
        let (x, y) = self.coords(centre(b));
        let xs = (x.saturating_sub(1), (x + 1).min(self.cols - 1));
        let ys = (y.saturating_sub(1), (y + 1).min(self.rows - 1));
        self.visit(xs, ys, &mut f);
    }

    /// The `k` ids nearest the point `q` other than `skip`, nearest first (lower id on ties),
    /// `dist(id)` being an id's distance from `q` (ids inserted as points, zero-size boxes):
    /// rings of cells outward until the next ring cannot hold a nearer one.
    pub(crate) fn nearest(&self, q: [f64; 2], k: usize, skip: u32, dist: impl Fn(u32) -> f64) -> Vec<u32> {
        let (cx, cy) = self.coords(q);
        let mut found: Vec<(f64, u32)> = Vec::with_capacity(4 * k);
        for r in 0..self.cols.max(self.rows) {
            // A point r rings out is at least (r - 1) cells away (q may lie outside the grid
            // only by its clamping, which moves it nearer, so the bound holds).
            let bound = (r as f64 - 1.0) * self.cell;
            if found.len() >= k && found[k - 1].0 <= bound {
                break;
            }
            self.ring(cx, cy, r, &mut |id| {
                if id != skip {
                    found.push((dist(id), id));
                }
            });
            found.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            found.truncate(k);
        }
        found.into_iter().map(|(_, i)| i).collect()
    }

    /// Calls `f` with the ids of each cell at Chebyshev distance `r` from `(cx, cy)`.
    fn ring(&self, cx: usize, cy: usize, r: usize, f: &mut impl FnMut(u32)) {
        let (cx, cy, r) = (cx as isize, cy as isize, r as isize);
        let (cols, rows) = (self.cols as isize, self.rows as isize);
        for y in (cy - r).max(0)..=(cy + r).min(rows - 1) {
            let edge = y == cy - r || y == cy + r;
            let step = if edge || r == 0 { 1 } else { 2 * r };
            let mut x = cx - r;
            while x <= cx + r {
                if x >= 0 && x < cols {
                    self.cells[(y * cols + x) as usize].iter().for_each(|&id| f(id));
                }
                x += step;
            }
        }
    }
}

/// Whether two boxes overlap by a positive amount along both axes (the packing's broad-phase
/// test; the same comparisons as the geometry's box test).
pub(crate) fn boxes_overlap(p: &Aabb, q: &Aabb) -> bool {
    let lt = |a: f64, b: f64| if a < b { a } else { b };
    let x = lt(p.max[0] - q.min[0], q.max[0] - p.min[0]);
    let y = lt(p.max[1] - q.min[1], q.max[1] - p.min[1]);
    lt(x, y) > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn aabb(x: f64, y: f64, w: f64, h: f64) -> Aabb {
        Aabb {
            min: [x - w / 2.0, y - h / 2.0],
            max: [x + w / 2.0, y + h / 2.0],
        }
    }

    fn boxes() -> impl Strategy<Value = Vec<(f64, f64, f64, f64)>> {
        // Centres may leave the region (up to 20 beyond it): they fall into border cells.
        prop::collection::vec(
            (-20.0..120.0f64, -20.0..120.0f64, 0.01..8.0f64, 0.01..8.0f64),
            1..120,
        )
    }

    proptest! {
        /// `around` returns every object whose box overlaps the query's, after any sequence of
        /// moves, and never returns one twice.
        #[test]
        fn around_finds_every_overlapping_box(
            start in boxes(),
            moves in prop::collection::vec((0usize..1000, -20.0..120.0f64, -20.0..120.0f64), 0..60),
            query in (-20.0..120.0f64, -20.0..120.0f64, 0.01..8.0f64, 0.01..8.0f64),
        ) {
            let mut bs: Vec<Aabb> = start.iter().map(|&(x, y, w, h)| aabb(x, y, w, h)).collect();
            let mut grid = Grid::of_boxes(&bs, [0.0, 0.0], [100.0, 100.0], 8.0);
            for &(k, x, y) in &moves {
                let i = k % bs.len();
                let (w, h) = (bs[i].max[0] - bs[i].min[0], bs[i].max[1] - bs[i].min[1]);
                bs[i] = aabb(x, y, w, h);
                grid.update(i as u32, &bs[i]);
            }
            let q = aabb(query.0, query.1, query.2, query.3);
            let mut found = Vec::new();
            grid.around(&q, |j| found.push(j));
            let mut sorted = found.clone();
            sorted.sort_unstable();
            sorted.dedup();
            prop_assert_eq!(sorted.len(), found.len());
            for (i, b) in bs.iter().enumerate() {
                if boxes_overlap(b, &q) {
                    prop_assert!(found.contains(&(i as u32)), "box {} missed", i);
                }
            }
        }
    }

    proptest! {
        /// `near` returns every box within the margin of the query's, whatever the boxes'
        /// sizes, after insertions and removals, and never one twice or one removed.
        #[test]
        fn near_finds_every_box_within_the_margin(
            start in boxes(),
            removed in prop::collection::vec(0usize..1000, 0..40),
            query in (-20.0..120.0f64, -20.0..120.0f64, 0.01..8.0f64, 0.01..8.0f64),
            margin in 0.0..2.0f64,
            cell in 0.5..30.0f64,
        ) {
            let bs: Vec<Aabb> = start.iter().map(|&(x, y, w, h)| aabb(x, y, w, h)).collect();
            let mut grid = Grid::new([0.0, 0.0], [100.0, 100.0], cell, 4 * bs.len());
            for (i, b) in bs.iter().enumerate() {
                grid.insert(i as u32, b);
            }
            let gone: Vec<usize> = removed.iter().map(|k| k % bs.len()).collect();
            for &i in &gone {
                grid.remove(i as u32);
            }
            let q = aabb(query.0, query.1, query.2, query.3);
            let mut found = Vec::new();
            grid.near(&q, margin, |j| found.push(j));
            let mut sorted = found.clone();
            sorted.sort_unstable();
            sorted.dedup();
            prop_assert_eq!(sorted.len(), found.len());
            for (i, b) in bs.iter().enumerate() {
                let grown = Aabb { min: [b.min[0] - margin, b.min[1] - margin], max: [b.max[0] + margin, b.max[1] + margin] };
                let there = found.contains(&(i as u32));
                if gone.contains(&i) {
                    prop_assert!(!there, "removed box {} found", i);
                } else if boxes_overlap(&grown, &q) {
                    prop_assert!(there, "box {} missed", i);
                }
            }
        }
    }

    #[test]
    fn nearest_finds_the_nearest_points() {
        use rand::RngExt;
        let mut rng = crate::rng::rng_from_seed(7);
        let points: Vec<[f64; 2]> = (0..300)
            .map(|_| [rng.random_range(0.0..50.0), rng.random_range(0.0..20.0)])
            .collect();
        let mut grid = Grid::new([0.0, 0.0], [50.0, 20.0], 0.0, points.len());
        for (i, p) in points.iter().enumerate() {
            grid.insert(i as u32, &Aabb { min: *p, max: *p });
        }
        let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        for q in 0..points.len() {
            let mut all: Vec<(f64, u32)> = (0..points.len())
                .filter(|&i| i != q)
                .map(|i| (d(points[q], points[i]), i as u32))
                .collect();
            all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let want: Vec<u32> = all.iter().take(8).map(|p| p.1).collect();
            let got = grid.nearest(points[q], 8, q as u32, |i| d(points[q], points[i as usize]));
            assert_eq!(got, want);
        }
    }

    #[test]
    fn a_sparse_scene_gets_a_small_grid() {
        let bs = vec![aabb(1.0, 1.0, 0.001, 0.001), aabb(999.0, 999.0, 0.001, 0.001)];
        let grid = Grid::of_boxes(&bs, [0.0, 0.0], [1000.0, 1000.0], 0.001);
        assert!(grid.cols * grid.rows <= 16, "{} x {}", grid.cols, grid.rows);
        let mut out = Vec::new();
        grid.around(&bs[0], |j| out.push(j));
        assert!(out.contains(&0));
    }
}
