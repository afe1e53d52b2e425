//! A uniform grid of bounding-box centres for objects that move one at a time, updated in
//! O(1) per move instead of rebuilt: the broad phase of the generator's packing sweeps and of
//! buffer-visit removal (`auto`).
//!
//! Cells are at least as large as the largest box, so two boxes that overlap have centres in
//! the same or neighbouring cells (their centres are less than one box size apart along each
//! axis). Centres outside the region fall into the border cells, which keeps that argument
//! true (clamping cell indices never separates two indices by more than one).

use crate::geometry::Aabb;

/// The grid: every object sits in the cell of its box centre.
#[derive(Debug, Clone)]
pub(crate) struct CentreGrid {
    lo: [f64; 2],
    cell: f64,
    cols: usize,
    rows: usize,
    /// Objects of each cell, in no particular order.
    cells: Vec<Vec<u32>>,
    /// The cell of each object.
    slot: Vec<u32>,
}

fn centre(b: &Aabb) -> [f64; 2] {
    [0.5 * (b.min[0] + b.max[0]), 0.5 * (b.min[1] + b.max[1])]
}

impl CentreGrid {
    /// A grid over the region `[lo, hi]` holding `boxes` (object `i` has box `i`). `size`: the
    /// largest side of any box that will ever be inserted or queried. At most about 4 cells
    /// an object, so a sparse scene of few objects does not allocate a huge grid.
    pub(crate) fn new(boxes: &[Aabb], lo: [f64; 2], hi: [f64; 2], size: f64) -> Self {
        let n = boxes.len().max(1);
        let span = [(hi[0] - lo[0]).max(0.0), (hi[1] - lo[1]).max(0.0)];
        let mut cell = size.max(f64::MIN_POSITIVE);
        if (span[0] / cell + 1.0) * (span[1] / cell + 1.0) > 4.0 * n as f64 {
            cell = ((span[0] + cell) * (span[1] + cell) / (4.0 * n as f64))
                .sqrt()
                .max(cell);
        }
        let cols = (span[0] / cell) as usize + 1;
        let rows = (span[1] / cell) as usize + 1;
        let mut grid = CentreGrid {
            lo,
            cell,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
            slot: Vec::with_capacity(boxes.len()),
        };
        for (i, b) in boxes.iter().enumerate() {
            let c = grid.cell_of(b);
            grid.cells[c].push(i as u32);
            grid.slot.push(c as u32);
        }
        grid
    }

    /// Column and row of a box centre, clamped into the grid.
    fn coords(&self, b: &Aabb) -> (usize, usize) {
        let c = centre(b);
        // `as usize` saturates: negative offsets give column 0.
        let x = ((c[0] - self.lo[0]) / self.cell) as usize;
        let y = ((c[1] - self.lo[1]) / self.cell) as usize;
        (x.min(self.cols - 1), y.min(self.rows - 1))
    }

    fn cell_of(&self, b: &Aabb) -> usize {
        let (x, y) = self.coords(b);
        y * self.cols + x
    }

    /// Object `i` now has box `b`.
    pub(crate) fn update(&mut self, i: usize, b: &Aabb) {
        let new = self.cell_of(b);
        let old = self.slot[i] as usize;
        if new == old {
            return;
        }
        let members = &mut self.cells[old];
        let at = members
            .iter()
            .position(|&m| m as usize == i)
            .expect("an object is in the cell of its slot");
        members.swap_remove(at);
        self.cells[new].push(i as u32);
        self.slot[i] = new as u32;
    }

    /// Calls `f` with every object whose box may overlap `b` (those in the 3 x 3 cells around
    /// `b`'s centre), each once, in no particular order; `b` must be no larger than the size
    /// the grid was made for.
    #[inline]
    pub(crate) fn for_each_near(&self, b: &Aabb, mut f: impl FnMut(usize)) {
        let (x, y) = self.coords(b);
        for yy in y.saturating_sub(1)..=(y + 1).min(self.rows - 1) {
            for xx in x.saturating_sub(1)..=(x + 1).min(self.cols - 1) {
                for &j in &self.cells[yy * self.cols + xx] {
                    f(j as usize);
                }
            }
        }
    }

    /// The objects of [`CentreGrid::for_each_near`], appended to `out`.
    pub(crate) fn near(&self, b: &Aabb, out: &mut Vec<u32>) {
        self.for_each_near(b, |j| out.push(j as u32));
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
        /// `near` returns every object whose box overlaps the query's, after any sequence of
        /// moves, and never returns one twice.
        #[test]
        fn near_finds_every_overlapping_box(
            start in boxes(),
            moves in prop::collection::vec((0usize..1000, -20.0..120.0f64, -20.0..120.0f64), 0..60),
            query in (-20.0..120.0f64, -20.0..120.0f64, 0.01..8.0f64, 0.01..8.0f64),
        ) {
            let mut bs: Vec<Aabb> = start.iter().map(|&(x, y, w, h)| aabb(x, y, w, h)).collect();
            let mut grid = CentreGrid::new(&bs, [0.0, 0.0], [100.0, 100.0], 8.0);
            for &(k, x, y) in &moves {
                let i = k % bs.len();
                let (w, h) = (bs[i].max[0] - bs[i].min[0], bs[i].max[1] - bs[i].min[1]);
                bs[i] = aabb(x, y, w, h);
                grid.update(i, &bs[i]);
            }
            let q = aabb(query.0, query.1, query.2, query.3);
            let mut found = Vec::new();
            grid.near(&q, &mut found);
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

    #[test]
    fn a_sparse_scene_gets_a_small_grid() {
        let bs = vec![aabb(1.0, 1.0, 0.001, 0.001), aabb(999.0, 999.0, 0.001, 0.001)];
        let grid = CentreGrid::new(&bs, [0.0, 0.0], [1000.0, 1000.0], 0.001);
        assert!(grid.cols * grid.rows <= 16, "{} x {}", grid.cols, grid.rows);
        let mut out = Vec::new();
        grid.near(&bs[0], &mut out);
        assert!(out.contains(&0));
    }
}
