//! Feasible random arrangements of given shapes, dense ones included, by compression and
//! overlap relaxation.
//!
//! Random sequential addition jams near density 0.5 for discs. Instead the shapes are
//! scattered at random (overlaps allowed) in an enlarged workspace where the density is low,
//! and the workspace is shrunk step by step to its true size; after each step overlaps are
//! relaxed by moving both objects of every overlapping pair apart along their minimum
//! translation (half each, Jacobi style), clamped inside the workspace. This is a soft-body
//! compression in the spirit of Lubachevsky–Stillinger; it reaches disc densities well above
//! 0.6 as long as a packing exists with some slack.

use rand::RngExt;

use crate::geometry::{Aabb, Footprint, ShapeGeometry, all_pairs, overlaps, push_out};
use crate::model::{Pose, Workspace};
use crate::rng::Rng;

/// Effort settings of [`pack`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct PackOptions {
    /// Restarts from a fresh random scatter before giving up.
    pub attempts: usize,
    /// Density of the enlarged workspace the compression starts from.
    pub start_density: f64,
    /// Compression steps from the start density to the true one.
    pub steps: usize,
    /// Relaxation sweeps after each compression step.
    pub sweeps_per_step: usize,
    /// Relaxation sweeps at the true size before a restart.
    pub final_sweeps: usize,
}

impl Default for PackOptions {
    fn default() -> Self {
        PackOptions {
            attempts: 12,
            start_density: 0.25,
            steps: 60,
            sweeps_per_step: 30,
            final_sweeps: 4000,
        }
    }
}

/// Pair separation beyond exact contact, relative to the workspace size: relaxed pairs end a
/// little apart, far above the validity tolerance (1e-7 x size), so float noise cannot make
/// them overlap.
const SEPARATION: f64 = crate::tolerance::PACKING_SEPARATION;

/// Packs the shapes into `ws` at random: returns one pose per shape, no two footprints
/// overlapping, all inside; `None` when `opts.attempts` restarts all failed. `rotate`: whether
/// orientations are random (uniform in [0, 2 pi)) or 0. Deterministic in `rng`.
pub(crate) fn pack(
    geoms: &[ShapeGeometry],
    ws: Workspace,
    rotate: bool,
    rng: &mut Rng,
    opts: PackOptions,
) -> Option<Vec<Pose>> {
    let area: f64 = geoms.iter().map(|g| g.area()).sum();
    let density = area / ws.area();
    let size = ws.width.max(ws.height);
    let sep = SEPARATION * size;
    for _ in 0..opts.attempts {
        let thetas: Vec<f64> = geoms
            .iter()
            .map(|_| {
                if rotate {
                    rng.random_range(0.0..std::f64::consts::TAU)
                } else {
                    0.0
                }
            })
            .collect();
        let ext: Vec<[f64; 4]> = geoms.iter().zip(&thetas).map(|(g, &t)| g.extents(t)).collect();
        if ext
            .iter()
            .any(|e| e[1] - e[0] > ws.width || e[3] - e[2] > ws.height)
        {
            continue;
        }
        // Linear scale of the enlarged workspace: its density is `density / scale^2`.
        let mut scale = (density / opts.start_density).sqrt().min(1.0);
        let mut xy: Vec<[f64; 2]> = ext
            .iter()
            .map(|e| {
                let (w, h) = (ws.width / scale, ws.height / scale);
                [
                    rng.random_range(-e[0]..=(w - e[1])),
                    rng.random_range(-e[2]..=(h - e[3])),
                ]
            })
            .collect();
        let steps = if scale < 1.0 { opts.steps } else { 0 };
        let growth = (1.0 / scale).powf(1.0 / steps.max(1) as f64);
        for k in 0..=steps {
            if k > 0 {
                let next = if k == steps {
                    1.0
                } else {
                    (scale * growth).min(1.0)
                };
                let f = scale / next;
                for p in &mut xy {
                    p[0] *= f;
                    p[1] *= f;
                }
                scale = next;
            }
            let virt = Workspace {
                width: ws.width / scale,
                height: ws.height / scale,
            };
            clamp(&mut xy, &ext, virt);
            let sweeps = if k == steps {
                opts.final_sweeps
            } else {
                opts.sweeps_per_step
            };
            let done = relax(geoms, &thetas, &ext, &mut xy, virt, sep, sweeps, rng);
            if done && k == steps {
                return Some(
                    xy.iter()
                        .zip(&thetas)
                        .map(|(p, &t)| Pose::new(p[0], p[1], t))
                        .collect(),
                );
            }
        }
    }
    None
}

/// Keeps every reference point where its footprint lies inside `ws`.
fn clamp(xy: &mut [[f64; 2]], ext: &[[f64; 4]], ws: Workspace) {
    for (p, e) in xy.iter_mut().zip(ext) {
        p[0] = p[0].clamp(-e[0], ws.width - e[1]);
        p[1] = p[1].clamp(-e[2], ws.height - e[3]);
    }
}

/// Up to `sweeps` relaxation sweeps; true as soon as no pair overlaps.
#[allow(clippy::too_many_arguments)]
fn relax(
    geoms: &[ShapeGeometry],
    thetas: &[f64],
    ext: &[[f64; 4]],
    xy: &mut [[f64; 2]],
    ws: Workspace,
    sep: f64,
    sweeps: usize,
    rng: &mut Rng,
) -> bool {
    let n = xy.len();
    let mut disp = vec![[0.0f64; 2]; n];
    let mut stuck = 0usize;
    let mut best = usize::MAX;
    for _ in 0..sweeps {
        let fps: Vec<Footprint> = (0..n)
            .map(|i| Footprint::new(&geoms[i], Pose::new(xy[i][0], xy[i][1], thetas[i])))
            .collect();
        let pairs = overlapping_pairs(&fps);
        if pairs.is_empty() {
            return true;
        }
        // A plateau (the same overlaps for a long time) means a jammed cluster: shake it.
        if pairs.len() < best {
            best = pairs.len();
            stuck = 0;
        } else {
            stuck += 1;
        }
        let shake = stuck > 200;
        if shake {
            stuck = 0;
            best = usize::MAX;
        }
        disp.iter_mut().for_each(|d| *d = [0.0; 2]);
        for &(i, j) in &pairs {
            let (d, u) = match push_out(&fps[i], &fps[j]) {
                Some(m) => m,
                // Reported by the broad phase with depth at the noise level: separate along
                // the line between the reference points.
                None => {
                    let (dx, dy) = (xy[j][0] - xy[i][0], xy[j][1] - xy[i][1]);
                    let l = dx.hypot(dy).max(f64::MIN_POSITIVE);
                    (0.0, [dx / l, dy / l])
                }
            };
            let m = 0.5 * d + sep;
            disp[i][0] -= u[0] * m;
            disp[i][1] -= u[1] * m;
            disp[j][0] += u[0] * m;
            disp[j][1] += u[1] * m;
            if shake {
                let r = 0.5 * (geoms[i].bounding_radius() + geoms[j].bounding_radius()) * 0.2;
                for k in [i, j] {
                    disp[k][0] += rng.random_range(-r..r);
                    disp[k][1] += rng.random_range(-r..r);
                }
            }
        }
        for (p, d) in xy.iter_mut().zip(&disp) {
            p[0] += d[0];
            p[1] += d[1];
        }
        clamp(xy, ext, ws);
    }
    false
}

/// The overlapping pairs `(i, j)`, `i < j`, sorted: the pairs of [`all_pairs`] with tolerance
/// 0, found through a uniform grid of box centres (cells as large as the largest box), so a
/// sweep over many objects costs about n, not the n^1.5 of a one-axis sweep. Each pair is
/// tested with the footprint of smaller box `min x` first, as the sweep does.
pub(crate) fn overlapping_pairs(fps: &[Footprint]) -> Vec<(usize, usize)> {
    let n = fps.len();
    if n < 64 {
        return all_pairs(fps, 0.0).0;
    }
    let boxes: Vec<Aabb> = fps.iter().map(|f| f.aabb()).collect();
    let centre = |b: &Aabb| [0.5 * (b.min[0] + b.max[0]), 0.5 * (b.min[1] + b.max[1])];
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut size: f64 = 0.0;
    for b in &boxes {
        let c = centre(b);
        for a in 0..2 {
            lo[a] = lo[a].min(c[a]);
            hi[a] = hi[a].max(c[a]);
            size = size.max(b.max[a] - b.min[a]);
        }
    }
    // Two overlapping boxes have centres less than `cell` apart along each axis: neighbours.
    let mut cell = size.max(f64::MIN_POSITIVE);
    let span = [hi[0] - lo[0], hi[1] - lo[1]];
    if (span[0] / cell + 1.0) * (span[1] / cell + 1.0) > 4.0 * n as f64 {
        cell = ((span[0] + cell) * (span[1] + cell) / (4.0 * n as f64))
            .sqrt()
            .max(cell);
    }
    let cols = (span[0] / cell) as usize + 1;
    let rows = (span[1] / cell) as usize + 1;
    let slot = |b: &Aabb| {
        let c = centre(b);
        let (x, y) = (((c[0] - lo[0]) / cell) as usize, ((c[1] - lo[1]) / cell) as usize);
        (x.min(cols - 1), y.min(rows - 1))
    };
    // Cells as one array of indices (counting sort by cell).
    let mut start = vec![0usize; cols * rows + 1];
    let slots: Vec<(usize, usize)> = boxes.iter().map(slot).collect();
    for &(x, y) in &slots {
        start[y * cols + x + 1] += 1;
    }
    for k in 1..start.len() {
        start[k] += start[k - 1];
    }
    let mut fill = start.clone();
    let mut members = vec![0usize; n];
    for (i, &(x, y)) in slots.iter().enumerate() {
        members[fill[y * cols + x]] = i;
        fill[y * cols + x] += 1;
    }
    let boxes_overlap = |p: &Aabb, q: &Aabb| {
        let lt = |a: f64, b: f64| if a < b { a } else { b };
        let x = lt(p.max[0] - q.min[0], q.max[0] - p.min[0]);
        let y = lt(p.max[1] - q.min[1], q.max[1] - p.min[1]);
        lt(x, y) > 0.0
    };
    let mut out = Vec::new();
    for (i, &(x, y)) in slots.iter().enumerate() {
        for yy in y.saturating_sub(1)..=(y + 1).min(rows - 1) {
            for xx in x.saturating_sub(1)..=(x + 1).min(cols - 1) {
                let c = yy * cols + xx;
                for &j in &members[start[c]..start[c + 1]] {
                    if j <= i || !boxes_overlap(&boxes[i], &boxes[j]) {
                        continue;
                    }
                    let first_i = boxes[i].min[0] <= boxes[j].min[0];
                    let (a, b) = if first_i { (i, j) } else { (j, i) };
                    if overlaps(&fps[a], &fps[b], 0.0) {
                        out.push((i, j));
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out
}
