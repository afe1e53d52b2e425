//! SP: buffer generation by sampling.
//!
//! As the paper describes it, candidates are drawn uniformly over the poses that keep the
//! footprint inside the workspace (any orientation) and the first free one is taken. Buffers
//! are placed one by one in a shuffled order, earlier ones being obstacles for later ones; a
//! still-valid earlier choice is kept. Effort: `rounds` shuffled rounds x `samples_per_buffer`
//! fresh samples per buffer. Before those rounds, a step first tries [`sample_needy`]: the
//! still-valid buffers adopted as they are, only the others sampled (the round whose order
//! puts the adopted ones first).
//!
//! With `+near` (ours; uniform samples collapse in dense scenes): half of the candidates are
//! drawn near the object's current pose and its target (where vacated space tends to be),
//! orientation kept, taken from the target, or uniform; among free samples the one that
//! obstructs the fewest goals filled while the buffer stands is taken (one obstructing none
//! at once). When none of them is free and obstructs nothing, fresh samples *slide*: each
//! moves by its minimum translations out of what it overlaps for a few steps
//! ([`SLIDES`], [`SLIDE_STEPS`]), which finds the small gaps of a crowded table that a
//! random pose almost never hits.

use std::f64::consts::TAU;

use rand::RngExt;
use rand::seq::SliceRandom;

use super::index::{LiveIndex, Occupied, Placed};
use super::optimization::clamp_inside;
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
        // The poses new in this round: a kept pose need only be tested against these, the
        // kept ones avoid each other already (see `all_kept`).
        let mut fresh = Placed::new(scene, cons.cell, 8);
        let mut chosen: Vec<(usize, Pose, Footprint)> = Vec::new();
        let mut ok = true;
        for &k in &order {
            // Checking a kept pose costs the placements added since it was last checked.
            if budget.expired_precise() {
                return false;
            }
            let kept = cons.clear(scene, &mut live[k])
                && !fresh.any_overlap(scene, live[k].cached_footprint().expect("just recorded"));
            if kept {
                placed.push(live[k].cached_footprint().expect("recorded").clone());
                continue;
            }
            match sample_free(scene, cons, &live[k], opts, rng, budget, &mut placed) {
                Some((p, f)) => {
                    placed.push(f.clone());
                    fresh.push(f.clone());
                    chosen.push((k, p, f));
                }
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if ok {
            for (k, p, f) in chosen {
                live[k].pose = Some(p);
                cons.record(&mut live[k], f);
            }
            return true;
        }
    }
    false
}

/// Old buffers satisfying the new constraints are adopted (paper §IV-A.2): only the buffers in
/// `needy` (new ones, and those a goal just filled overlaps) are sampled, in a shuffled order,
/// each against its constraints, the adopted buffers and the ones sampled before it. This is
/// the placement round whose order puts the adopted buffers first; it costs the needy buffers'
/// samples, not a pass over every live buffer. On success the needy buffers have their new
/// poses, in `live` and in `index`; on failure both are as they were (the caller then runs
/// the shuffled rounds of [`generate`]). `index` holds every live buffer's pose.
#[allow(clippy::too_many_arguments)]
pub(super) fn sample_needy(
    scene: &Scene,
    cons: &Constraints,
    live: &mut [LiveBuffer],
    needy: &mut [usize],
    index: &mut LiveIndex,
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
) -> bool {
    needy.shuffle(rng);
    let old: Vec<_> = needy.iter().map(|&k| index.take(live[k].object)).collect();
    let mut chosen: Vec<(usize, Pose, Footprint)> = Vec::with_capacity(needy.len());
    for &k in needy.iter() {
        match sample_free(scene, cons, &live[k], opts, rng, budget, index) {
            Some((p, f)) => {
                index.put(live[k].object, p, f.clone());
                chosen.push((k, p, f));
            }
            None => {
                for (&k, e) in needy.iter().zip(old) {
                    index.take(live[k].object);
                    if let Some((p, f)) = e {
                        index.put(live[k].object, p, f);
                    }
                }
                return false;
            }
        }
    }
    for (k, p, f) in chosen {
        live[k].pose = Some(p);
        cons.record(&mut live[k], f);
    }
    true
}

/// Up to `samples_per_buffer` candidates for `b`: the first free one, or with `+near` the free
/// one obstructing the fewest upcoming placements (one obstructing none at once).
fn sample_free(
    scene: &Scene,
    cons: &Constraints,
    b: &LiveBuffer,
    opts: &GenerationOptions,
    rng: &mut Rng,
    budget: &Budget,
    placed: &mut impl Occupied,
) -> Option<(Pose, Footprint)> {
    let mut best: Option<(usize, Pose, Footprint)> = None;
    for _ in 0..opts.samples_per_buffer {
        // A sample costs the footprints and goals near it (about a microsecond): the
        // clock every 64 of them.
        if budget.expired() {
            break;
        }
        let p = sample_pose(scene, b, opts.near, rng);
        let f = scene.footprint(b.object, p);
        if !is_free(scene, cons, b, (&p, &f), placed) {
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
    // `+near` on a crowded table: a free pose is rare among uniform samples (at density 0.5
    // most draws overlap something), so fresh samples slide out of what they overlap.
    if opts.near && best.as_ref().is_none_or(|(s, _, _)| *s > 0) {
        for _ in 0..SLIDES {
            if budget.expired() {
                break;
            }
            let p = sample_pose(scene, b, opts.near, rng);
            let Some((p, f)) = slide(scene, cons, b, p, placed) else {
                continue;
            };
            let score = cons.obstruction(scene, b, &f);
            if best.as_ref().is_none_or(|(s, _, _)| score < *s) {
                best = Some((score, p, f));
            }
            if score == 0 {
                break;
            }
        }
    }
    best.map(|(_, p, f)| (p, f))
}

/// Slides `+near` tries for a buffer after its samples found no free pose obstructing no
/// goal of its lifetime (32: on `rectangles:n=1000:density=0.5` and
/// `mixed:n=1000:density=0.5`, instance seeds 0..4, TBM's first plans were 23-71 % above the
/// lower bound without slides, mean 10.1 % with 16, 8.4-9.0 % with 32, 8.3-8.6 % with 64, at
/// about the same CPU time: each allocation that succeeds saves a local-planner call).
const SLIDES: usize = 32;

/// Steps of a slide (8; not tuned).
const SLIDE_STEPS: usize = 8;

/// Clearance a slide keeps from what it slides out of, as a fraction of the buffer object's
/// narrower bounding-box side (0.01: slid poses at contact made MuJoCo executions of the
/// corpus's `polygons-0.4-n12` touch a neighbour 0.125 mm deep, beyond the simulator check's
/// 0.1 mm contact tolerance).
const SLIDE_CLEARANCE: f64 = 0.01;

/// A pose for `b` reached from `p` by sliding out of what it overlaps: each step moves it by
/// the sum of its minimum translations out of the footprints it must avoid (its constraints
/// and `placed`), kept inside the workspace and the reach as OPT keeps its buffers; the first free pose, or `None` after
/// [`SLIDE_STEPS`] steps.
fn slide(
    scene: &Scene,
    cons: &Constraints,
    b: &LiveBuffer,
    mut p: Pose,
    placed: &mut impl Occupied,
) -> Option<(Pose, Footprint)> {
    // A pose slid to contact is valid but leaves a real gripper no room as it lowers the
    // object: keep a clearance of a fraction of the object's size.
    let a = scene.footprint(b.object, p).aabb();
    let size = (a.max[0] - a.min[0]).min(a.max[1] - a.min[1]);
    let margin = (crate::tolerance::OPT_MARGIN * scene.tol).max(SLIDE_CLEARANCE * size);
    for _ in 0..SLIDE_STEPS {
        let f = scene.footprint(b.object, p);
        let mut push = [0.0f64; 2];
        let mut hit = false;
        let mut add = |a: &Footprint| {
            if scene.overlap(a, &f) {
                if let Some((d, u)) = crate::geometry::push_estimate(a, &f) {
                    push[0] += (d + margin) * u[0];
                    push[1] += (d + margin) * u[1];
                }
                hit = true;
            }
        };
        cons.obstacles.any_near(scene, b.object, b.born, &f, |a| {
            add(a);
            false
        });
        placed.each_near(scene, &f, &mut add);
        if !hit {
            return (scene.inside(&f) && scene.reaches(&p)).then_some((p, f));
        }
        p = clamp_inside(scene, b.object, Pose::new(p.x + push[0], p.y + push[1], p.theta));
    }
    None
}

/// One candidate buffer pose whose footprint is inside the workspace by construction, and
/// whose reference point is inside the reach's bounding box: with `near`, half of the time
/// close to the buffer's hints, else uniform; reachable unless [`Scene::reachable_draw`] found none.
pub(super) fn sample_pose(scene: &Scene, b: &LiveBuffer, near: bool, rng: &mut Rng) -> Pose {
    scene.reachable_draw(|| draw_pose(scene, b, near, rng))
}

/// One draw of [`sample_pose`].
fn draw_pose(scene: &Scene, b: &LiveBuffer, near: bool, rng: &mut Rng) -> Pose {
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
    let [lo_x, hi_x, lo_y, hi_y] = inst.reach_box([-x0, ws.width - x1, -y0, ws.height - y1]);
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
