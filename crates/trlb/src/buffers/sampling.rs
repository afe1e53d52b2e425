//! SP: buffer generation by sampling.
//!
//! As the paper describes it, candidates are drawn uniformly over the poses that keep the
//! footprint inside the workspace (any orientation) and the first free one is taken. Buffers
//! are placed one by one in a shuffled order, earlier ones being obstacles for later ones; a
//! still-valid earlier choice is kept. Effort: `rounds` shuffled rounds x `samples_per_buffer`
//! fresh samples per buffer.
//!
//! With `+near` (ours; uniform samples collapse in dense scenes): half of the candidates are
//! drawn near the object's current pose and its target (where vacated space tends to be),
//! orientation kept, taken from the target, or uniform; among free samples the one that
//! obstructs the fewest upcoming placements is taken (one obstructing none at once).

use std::f64::consts::TAU;

use rand::RngExt;
use rand::seq::SliceRandom;

use super::index::Placed;
use super::{Constraints, GenerationOptions, LiveBuffer, is_free};
use crate::budget::Budget;
use crate::geometry::Footprint;
use crate::model::{Pose, Shape};
use crate::rng::Rng;
use crate::scene::Scene;

pub(super) fn generate(
    scene: &Scene,
    cons: &Constraints,
    live: &mut [LiveBuffer],
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
) -> bool {
    let mut order: Vec<usize> = (0..live.len()).collect();
    for _ in 0..opts.rounds.max(1) {
        order.shuffle(rng);
        let mut placed = Placed::new(scene, cons.cell, live.len());
        let mut chosen: Vec<(usize, Pose)> = Vec::with_capacity(live.len());
        let mut ok = true;
        for &k in &order {
            // Checking a kept pose costs the footprints near it: read the clock per buffer.
            if budget.expired_precise() {
                return false;
            }
            let b = &live[k];
            let kept = b
                .pose
                .map(|p| (p, scene.footprint(b.object, p)))
                .filter(|(_, f)| is_free(scene, cons, b, f, &mut placed));
            let found = kept.or_else(|| {
                let mut best: Option<(usize, Pose, Footprint)> = None;
                for _ in 0..opts.samples_per_buffer {
                    // A sample costs the footprints and goals near it: read the clock each time.
                    if budget.expired_precise() {
                        break;
                    }
                    let p = sample_pose(scene, b, opts.near, rng);
                    let f = scene.footprint(b.object, p);
                    if !is_free(scene, cons, b, &f, &mut placed) {
                        continue;
                    }
                    let score = if opts.near {
                        cons.obstruction(scene, b, &f)
                    } else {
                        0
                    };
                    if best.as_ref().is_none_or(|(s, _, _)| score < *s) {
                        best = Some((score, p, f));
                    }
                    if score == 0 {
                        break;
                    }
                }
                best.map(|(_, p, f)| (p, f))
            });
            match found {
                Some((p, f)) => {
                    placed.push(f);
                    chosen.push((k, p));
                }
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if ok {
            for (k, p) in chosen {
                live[k].pose = Some(p);
            }
            return true;
        }
    }
    false
}

/// One candidate buffer pose whose footprint is inside the workspace by construction: with
/// `near`, half of the time close to the buffer's hints, else uniform.
pub(super) fn sample_pose(scene: &Scene, b: &LiveBuffer, near: bool, rng: &mut Rng) -> Pose {
    let inst = scene.instance;
    let ws = inst.workspace();
    let geom = inst.shape_geometry(b.object);
    let is_disc = matches!(inst.objects()[b.object].shape, Shape::Disc { .. });
    let theta = if is_disc {
        b.hints[0].theta
    } else if !near {
        rng.random_range(0.0..TAU)
    } else {
        match rng.random_range(0..3) {
            0 => b.hints[0].theta,
            1 => b.hints[1].theta,
            _ => rng.random_range(0.0..TAU),
        }
    };
    let [x0, x1, y0, y1] = geom.extents(theta);
    let (lo_x, hi_x) = (-x0, ws.width - x1);
    let (lo_y, hi_y) = (-y0, ws.height - y1);
    let clamp = |v: f64, lo: f64, hi: f64| if lo > hi { (lo + hi) / 2.0 } else { v.clamp(lo, hi) };
    let (x, y) = if near && rng.random_bool(0.5) {
        let h = b.hints[rng.random_range(0..2)];
        let s = 1.5 * geom.bounding_radius();
        let (gx, gy) = gaussian_pair(rng);
        (clamp(h.x + s * gx, lo_x, hi_x), clamp(h.y + s * gy, lo_y, hi_y))
    } else {
        let u = |rng: &mut Rng, lo: f64, hi: f64| {
            if lo >= hi {
                (lo + hi) / 2.0
            } else {
                rng.random_range(lo..hi)
            }
        };
        (u(rng, lo_x, hi_x), u(rng, lo_y, hi_y))
    };
    Pose::new(x, y, theta)
}

/// Two independent standard normal samples (Box–Muller).
fn gaussian_pair(rng: &mut Rng) -> (f64, f64) {
    let u1: f64 = 1.0 - rng.random_range(0.0..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    let r = (-2.0 * u1.ln()).sqrt();
    (r * (TAU * u2).cos(), r * (TAU * u2).sin())
}
