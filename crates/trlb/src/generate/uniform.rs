//! `placement=uniform`: arrangements by independent uniform random placement with rejection
//! (random sequential addition), the way other published benchmark sets make their tables.
//!
//! Objects are placed one at a time in the order given: each draws a pose uniformly (position
//! with its footprint inside the workspace, orientation uniform when `rotate`) and keeps the
//! first one clear of every object already placed; an object that finds none in
//! [`UNIFORM_TRIES`] draws restarts the whole arrangement. Nothing is moved after it is
//! placed, so the arrangements are those of rejection sampling, not of a compression: above
//! the density where random sequential addition jams (about 0.55 for equal discs in the plane,
//! less in a bounded table) no arrangement comes out, and the caller reports that.

use rand::RngExt;

use crate::geometry::grid::Grid;
use crate::geometry::{Footprint, ShapeGeometry, overlap_depth};
use crate::model::{Pose, Workspace};
use crate::rng::Rng;
use crate::types::RobotModel;

/// Draws per object before the arrangement restarts (10,000: at density 0.5, 60 equal discs
/// need at most a few hundred; raising it to 100,000 moved the highest density reached by
/// 60 discs by less than 0.01, docs/RESULTS.md "Generators").
pub(crate) const UNIFORM_TRIES: usize = 10_000;

/// One arrangement of `geoms` in `ws` by rejection placement, within `attempts` restarts;
/// `None` when every attempt had an object that found no free pose. `sep` is the gap kept
/// between neighbours (the packer's, so files written with rounding stay overlap-free).
/// With `reach` (the robot, whose arms' reaches are not the whole table) a draw whose reference point the robot does
/// not reach is rejected like an overlapping one. Deterministic in `rng`.
pub(crate) fn place(
    geoms: &[ShapeGeometry],
    ws: Workspace,
    reach: Option<&RobotModel>,
    rotate: bool,
    rng: &mut Rng,
    attempts: usize,
    sep: f64,
) -> Option<Vec<Pose>> {
    let largest = geoms
        .iter()
        .map(|g| 2.0 * g.bounding_radius())
        .fold(0.0, f64::max);
    'attempt: for _ in 0..attempts {
        let mut grid = Grid::new([0.0, 0.0], [ws.width, ws.height], largest, 4 * geoms.len().max(1));
        // Each placed footprint with its reference point and bounding radius (a cheap reject).
        let mut placed: Vec<(Footprint, [f64; 2], f64)> = Vec::with_capacity(geoms.len());
        let mut poses = Vec::with_capacity(geoms.len());
        for g in geoms {
            let radius = g.bounding_radius();
            let found = (0..UNIFORM_TRIES).find_map(|_| {
                let theta = if rotate {
                    rng.random_range(0.0..std::f64::consts::TAU)
                } else {
                    0.0
                };
                let e = g.extents(theta);
                if e[1] - e[0] > ws.width || e[3] - e[2] > ws.height {
                    return None;
                }
                let pose = Pose::new(
                    rng.random_range(-e[0]..=(ws.width - e[1])),
                    rng.random_range(-e[2]..=(ws.height - e[3])),
                    theta,
                );
                if reach.is_some_and(|r| r.out_of_reach_by(pose.x, pose.y) > 0.0) {
                    return None;
                }
                let f = Footprint::new(g, pose);
                let b = f.aabb();
                let mut clear = true;
                grid.near(&b, sep, |j| {
                    let (other, c, r) = &placed[j as usize];
                    let reach = radius + r + sep;
                    let far = (pose.x - c[0]).powi(2) + (pose.y - c[1]).powi(2) > reach * reach;
                    clear = clear && (far || overlap_depth(&f, other) <= -sep);
                });
                clear.then_some((pose, f))
            });
            let Some((pose, f)) = found else {
                continue 'attempt;
            };
            grid.insert(placed.len() as u32, &f.aabb());
            placed.push((f, [pose.x, pose.y], radius));
            poses.push(pose);
        }
        return Some(poses);
    }
    None
}
