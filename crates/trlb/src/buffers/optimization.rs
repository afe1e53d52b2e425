//! OPT: buffer generation by optimisation.
//!
//! All live buffers are placed at once by minimising the total squared penetration depth
//! (against their avoid lists, against each other and against the workspace walls). The
//! gradient of `depth^2` with respect to a translation of one footprint is along the minimum
//! translation direction, so each iteration moves every buffer by the sum of its minimum
//! translation vectors (pairs between buffers split the push), plus a small margin so that
//! touching is reached from outside; non-disc shapes also try small rotations that reduce
//! the total depth. Starts: the current buffers first, then fresh samples for the buffers
//! still in conflict. The result is verified with the exact test before it is accepted, so
//! the optimiser can only fail, never return an overlapping buffer.
//!
//! This finds placements sampling cannot, e.g. a gap barely larger than the object: from any
//! start within the gap's basin the relaxation slides the footprint into it.

use rand::RngExt;

use super::sampling::sample_pose;
use super::{Constraints, GenerationOptions, LiveBuffer, all_valid};
use crate::budget::Budget;
use crate::geometry::{self, Footprint};
use crate::model::{Pose, Shape};
use crate::rng::Rng;
use crate::scene::Scene;

/// Relaxation iterations per start.
const ITERATIONS: usize = 150;

pub(super) fn generate(
    scene: &Scene,
    cons: &Constraints,
    live: &mut [LiveBuffer],
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
) -> bool {
    let original: Vec<Option<Pose>> = live.iter().map(|b| b.pose).collect();
    let mut poses: Vec<Pose> = live
        .iter()
        .map(|b| b.pose.unwrap_or_else(|| sample_pose(scene, b, opts.near, rng)))
        .collect();
    for start in 0..opts.optimization_starts.max(1) {
        if budget.expired_precise() {
            break;
        }
        if start > 0 {
            // Re-seed the buffers still in conflict; keep the others where they settled.
            let fps: Vec<Footprint> = live
                .iter()
                .zip(&poses)
                .map(|(b, &p)| scene.footprint(b.object, p))
                .collect();
            for k in 0..live.len() {
                if budget.expired_precise() {
                    break;
                }
                if conflict(scene, cons, live, &fps, k) > 0.0 {
                    poses[k] = if start % 2 == 0 {
                        sample_pose(scene, &live[k], opts.near, rng)
                    } else {
                        // Jitter around the settled pose: escapes shallow local minima.
                        let r = scene.instance.shape_geometry(live[k].object).bounding_radius();
                        let p = poses[k];
                        clamp_inside(
                            scene,
                            live[k].object,
                            Pose::new(
                                p.x + rng.random_range(-r..r),
                                p.y + rng.random_range(-r..r),
                                p.theta,
                            ),
                        )
                    };
                }
            }
        }
        if relax(scene, cons, live, &mut poses, budget) {
            for (b, p) in live.iter_mut().zip(&poses) {
                b.pose = Some(*p);
            }
            if all_valid(scene, cons, live, budget) {
                return true;
            }
        }
    }
    for (b, p) in live.iter_mut().zip(original) {
        b.pose = p;
    }
    false
}

/// Total penetration depth of buffer `k` against its list and the other buffers.
fn conflict(scene: &Scene, cons: &Constraints, live: &[LiveBuffer], fps: &[Footprint], k: usize) -> f64 {
    let f = &fps[k];
    let mut total = 0.0;
    let mut add = |a: &Footprint| {
        if scene.overlap(a, f) {
            total += geometry::overlap_depth(a, f).max(scene.tol);
        }
    };
    cons.obstacles
        .any_near(scene, live[k].object, live[k].born, f, |a| {
            add(a);
            false
        });
    for g in fps.iter().enumerate().filter(|(j, _)| *j != k).map(|(_, g)| g) {
        add(g);
    }
    total
}

/// Runs the relaxation from `poses`; true when no overlap remains.
fn relax(
    scene: &Scene,
    cons: &Constraints,
    live: &[LiveBuffer],
    poses: &mut [Pose],
    budget: &Budget,
) -> bool {
    let n = live.len();
    let margin = crate::tolerance::OPT_MARGIN * scene.tol;
    for it in 0..ITERATIONS {
        if budget.expired_precise() {
            return false;
        }
        let fps: Vec<Footprint> = (0..n)
            .map(|k| scene.footprint(live[k].object, poses[k]))
            .collect();
        let mut push = vec![[0.0f64; 2]; n];
        let mut any = false;
        for k in 0..n {
            // One buffer costs the footprints near it + live tests; with thousands of
            // buffers an iteration is long.
            if budget.expired_precise() {
                return false;
            }
            let (b, f) = (&live[k], &fps[k]);
            let mut pk = push[k];
            cons.obstacles.any_near(scene, b.object, b.born, f, |a| {
                if let Some((d, u)) = pushed(scene, a, f) {
                    pk[0] += (d + margin) * u[0];
                    pk[1] += (d + margin) * u[1];
                    any = true;
                }
                false
            });
            push[k] = pk;
            for j in 0..k {
                if let Some((d, u)) = pushed(scene, &fps[j], &fps[k]) {
                    let h = 0.5 * (d + margin);
                    push[k][0] += h * u[0];
                    push[k][1] += h * u[1];
                    push[j][0] -= h * u[0];
                    push[j][1] -= h * u[1];
                    any = true;
                }
            }
        }
        if !any {
            return true;
        }
        for k in 0..n {
            if push[k] == [0.0, 0.0] {
                continue;
            }
            let p = poses[k];
            let mut next = clamp_inside(
                scene,
                live[k].object,
                Pose::new(p.x + push[k][0], p.y + push[k][1], p.theta),
            );
            let rotates = !matches!(scene.instance.objects()[live[k].object].shape, Shape::Disc { .. });
            if rotates && it % 5 == 4 {
                if budget.expired_precise() {
                    return false;
                }
                next = best_rotation(scene, cons, live, poses, k, next);
            }
            poses[k] = next;
        }
    }
    false
}

/// The minimum translation moving `b` out of `a`, counted as one collision test.
fn pushed(scene: &Scene, a: &Footprint, b: &Footprint) -> Option<(f64, [f64; 2])> {
    if !scene.overlap(a, b) {
        return None;
    }
    geometry::push_out(a, b)
}

/// Of the pose and two small rotations of it, the one with the least conflict.
fn best_rotation(
    scene: &Scene,
    cons: &Constraints,
    live: &[LiveBuffer],
    poses: &[Pose],
    k: usize,
    p: Pose,
) -> Pose {
    let mut best = p;
    let mut best_c = f64::INFINITY;
    for dt in [0.0, 0.15, -0.15] {
        let q = clamp_inside(scene, live[k].object, Pose::new(p.x, p.y, p.theta + dt));
        let mut fps: Vec<Footprint> = (0..live.len())
            .map(|j| scene.footprint(live[j].object, poses[j]))
            .collect();
        fps[k] = scene.footprint(live[k].object, q);
        let c = conflict(scene, cons, live, &fps, k);
        if c < best_c {
            best_c = c;
            best = q;
        }
    }
    best
}

/// Moves the pose so that the footprint's extents lie inside the workspace and, when it is
/// out of the robot's reach, its reference point onto the nearest reachable point first (the
/// workspace clamp may move it out again where the two regions meet at an angle: the final
/// check refuses such a result).
pub(super) fn clamp_inside(scene: &Scene, object: usize, p: Pose) -> Pose {
    let inst = scene.instance;
    let ws = inst.workspace();
    let [x0, x1, y0, y1] = inst.shape_geometry(object).extents(p.theta);
    let c = |v: f64, lo: f64, hi: f64| if lo > hi { (lo + hi) / 2.0 } else { v.clamp(lo, hi) };
    let (x, y) = if scene.reaches(&p) {
        (p.x, p.y)
    } else {
        inst.robot().nearest_reachable(p.x, p.y)
    };
    Pose::new(c(x, -x0, ws.width - x1), c(y, -y0, ws.height - y1), p.theta)
}
