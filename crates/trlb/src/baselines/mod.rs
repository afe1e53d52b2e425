//! The baselines the paper compares against (§V-B), behind the same planner interface as
//! TRLB: BiRRT with the fmRS monotone local planner (Krontiris and Bekris 2016, [`fmrs`]) and
//! Monte-Carlo tree search (Labbé et al. 2020, [`mcts`]).
//!
//! Both work for every shape kind: they see objects only through the [`Scene`] (footprints,
//! the counted collision test, the dependency graph), so collision checks are counted exactly
//! as for the TRLB planners. Neither uses the primitive planner, buffer allocation or PP.
//!
//! Invariant: every move either planner emits goes from the object's current pose to a pose
//! that is inside the workspace, reachable, and free of every other object's current footprint, so the
//! plans are valid by construction (and `solve` validates them anyway).

mod fmrs;
mod mcts;
#[cfg(test)]
mod tests;

pub(crate) use fmrs::fmrs_birrt;
pub(crate) use mcts::mcts;

use std::f64::consts::TAU;

use rand::RngExt;

use crate::model::{Pose, Shape};
use crate::rng::Rng;
use crate::scene::Scene;

/// A uniformly random pose of object `i` whose footprint lies inside the workspace by
/// construction (the position is drawn from the exact range the turned shape allows,
/// narrowed to the reach's bounding box). The orientation is `theta` half of the time and
/// uniform in `[0, 2 pi)` otherwise; discs always keep `theta`, since turning a disc changes
/// nothing but the plan's numbers. Reachable unless [`Scene::reachable_draw`] found none (callers
/// test [`Scene::reaches`]). No collision test is made. O(1), O(m) for an m-gon.
fn sample_inside(scene: &Scene, rng: &mut Rng, i: usize, theta: f64) -> Pose {
    scene.reachable_draw(|| draw_inside(scene, rng, i, theta))
}

/// One draw of [`sample_inside`].
fn draw_inside(scene: &Scene, rng: &mut Rng, i: usize, theta: f64) -> Pose {
    let inst = scene.instance;
    let ws = inst.workspace();
    let is_disc = matches!(inst.objects()[i].shape, Shape::Disc { .. });
    let theta = if is_disc || rng.random_bool(0.5) {
        theta
    } else {
        rng.random_range(0.0..TAU)
    };
    let [x0, x1, y0, y1] = inst.shape_geometry(i).extents(theta);
    // An object as wide as the workspace has a single admissible coordinate.
    let uniform = |rng: &mut Rng, lo: f64, hi: f64| {
        if lo < hi {
            rng.random_range(lo..hi)
        } else {
            (lo + hi) / 2.0
        }
    };
    let [lo_x, hi_x, lo_y, hi_y] = inst.reach_box([-x0, ws.width - x1, -y0, ws.height - y1]);
    let x = uniform(rng, lo_x, hi_x);
    let y = uniform(rng, lo_y, hi_y);
    Pose::new(x, y, theta)
}
