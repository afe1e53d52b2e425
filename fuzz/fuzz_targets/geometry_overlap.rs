//! The geometry kernels against a second, independent implementation written here.
//!
//! The fuzz bytes are decoded (with `Unstructured`, every float bounded and built from
//! integers, so no NaN) into 2..=5 shapes — discs, rectangles, ellipses, convex, star-shaped,
//! star and random polygons, with nasty variants: near-collinear vertices, tiny edges, spikes,
//! large aspect ratios, reference points outside the shape, sizes from 1e-3 to 1e4 — and poses
//! close to each other. Every accepted shape is placed with `Footprint::new`; the oracle sees
//! each footprint as two simple polygons in the world frame, `inner` inside the true region
//! and `outer` containing it (equal for polygons and rectangles; for discs and ellipses the
//! inscribed 128-gon and the same scaled by 1/cos(pi/128), an affine image of the circle's
//! inscribed and circumscribed regular 128-gons). Checks, `eps` as in [`Tol`]:
//!
//! - shapes: an accepted polygon is simple (no two non-adjacent edges cross or touch, checked
//!   here again), its area is the shoelace area; a clearly valid polygon is accepted; boxes,
//!   extents and bounding radii contain the inner and lie inside the outer polygon's;
//! - pairs: a positive depth is below the upper bound `min_u h_outerA(u) + h_outerB(-u)`
//!   (any `u`) and, for convex pairs, above the inner polygons' exact separating-axis depth; depth > eps
//!   means the outer polygons meet; depth < -eps means the inner polygons are apart by at
//!   least -depth; a witness point deep inside both inner polygons forces a depth (and
//!   `overlaps`); outer polygons apart means no overlap; a positive depth is symmetric; `overlaps`
//!   agrees with the depth; `push_out` has the depth and (single parts) separates;
//! - sets: `all_pairs` and `cross_pairs` equal the brute-force loops over `overlaps`.
#![no_main]

use std::f64::consts::{PI, TAU};
use std::sync::Once;

use libfuzzer_sys::arbitrary::{Result as AResult, Unstructured};
use libfuzzer_sys::fuzz_target;
use trlb::geometry::{self, Footprint, ShapeGeometry};
use trlb::{Pose, Shape};

type P = [f64; 2];

// ------------------------------------------------------------------ decoding the bytes

/// A float in [0, 1] from 16 bits.
fn unit(u: &mut Unstructured) -> AResult<f64> {
    Ok(f64::from(u.arbitrary::<u16>()?) / 65535.0)
}

fn range(u: &mut Unstructured, lo: f64, hi: f64) -> AResult<f64> {
    Ok(lo + (hi - lo) * unit(u)?)
}

/// `10^e` for `e` uniform in `[lo, hi]`.
fn log_range(u: &mut Unstructured, lo: f64, hi: f64) -> AResult<f64> {
    Ok(10f64.powf(range(u, lo, hi)?))
}

/// Angles in `[phase, phase + 2 pi)`, increasing, from positive integer weights.
fn angles(u: &mut Unstructured, k: usize, wmin: u8) -> AResult<Vec<f64>> {
    let w: Vec<f64> = (0..k)
        .map(|_| Ok(f64::from(u.arbitrary::<u8>()?.max(wmin))))
        .collect::<AResult<_>>()?;
    let total: f64 = w.iter().sum();
    let phase = range(u, 0.0, TAU)?;
    let mut acc = 0.0;
    Ok(w.iter()
        .map(|x| {
            let a = phase + TAU * acc / total;
            acc += x;
            a
        })
        .collect())
}

fn polar(r: f64, a: f64) -> P {
    [r * a.cos(), r * a.sin()]
}

/// A shape of about size `s` (half-extent).
fn gen_shape(u: &mut Unstructured) -> AResult<Shape> {
    let s = log_range(u, -3.0, 4.0)?;
    let aspect = if u.ratio(1, 3)? {
        log_range(u, -3.0, 0.0)?
    } else {
        1.0
    };
    let kind = u.int_in_range(0u8..=9)?;
    let mut pts: Vec<P> = match kind {
        0 => return Ok(Shape::Disc { radius: s }),
        1 => {
            return Ok(Shape::Rectangle {
                length: 2.0 * s,
                width: 2.0 * s * aspect,
            });
        }
        2 => {
            return Ok(Shape::Ellipse {
                length: 2.0 * s,
                width: 2.0 * s * aspect,
            });
        }
        // Convex: points of an ellipse in angular order.
        3 => {
            let k = u.int_in_range(3usize..=12)?;
            angles(u, k, 1)?
                .into_iter()
                .map(|a| [s * a.cos(), s * aspect * a.sin()])
                .collect()
        }
        // Star with k spikes.
        4 => {
            let k = u.int_in_range(3usize..=12)?;
            let inner = range(u, 0.05, 0.95)?;
            let phase = range(u, 0.0, TAU)?;
            (0..2 * k)
                .map(|i| {
                    let r = if i % 2 == 0 { s } else { s * inner };
                    polar(r, phase + PI * i as f64 / k as f64)
                })
                .collect()
        }
        // Star-shaped about the origin: random radii in angular order.
        5 => {
            let k = u.int_in_range(4usize..=24)?;
            let a = angles(u, k, 24)?;
            a.into_iter()
                .map(|a| Ok(polar(s * range(u, 0.02, 1.0)?, a)))
                .collect::<AResult<_>>()?
        }
        // Many vertices on a circle: near-collinear everywhere.
        6 => {
            let k = u.int_in_range(32usize..=200)?;
            (0..k).map(|i| polar(s, TAU * i as f64 / k as f64)).collect()
        }
        // Raw points: often self-intersecting (the validator's business).
        7 => {
            let k = u.int_in_range(3usize..=10)?;
            (0..k)
                .map(|_| Ok([range(u, -s, s)?, range(u, -s, s)?]))
                .collect::<AResult<_>>()?
        }
        // Points on a coarse grid, exact in binary (s a power of two): exact collinearities,
        // touching edges, repeated vertices.
        8 => {
            let k = u.int_in_range(3usize..=10)?;
            let q = 2f64.powi(s.log2().round() as i32 - 2);
            (0..k)
                .map(|_| {
                    Ok([
                        f64::from(u.int_in_range(-4i8..=4)?) * q,
                        f64::from(u.int_in_range(-4i8..=4)?) * q,
                    ])
                })
                .collect::<AResult<_>>()?
        }
        // Comb: concave, thin teeth.
        _ => {
            let teeth = u.int_in_range(1usize..=8)?;
            let depth = range(u, 0.05, 1.0)?;
            let w = 2.0 * s / (2 * teeth + 1) as f64;
            let mut p = vec![[-s, -s * aspect]];
            p.push([s, -s * aspect]);
            for t in (0..teeth).rev() {
                let x0 = -s + w * (2 * t + 1) as f64;
                p.push([x0 + w, s * aspect]);
                p.push([x0 + w, s * aspect * (1.0 - 2.0 * depth)]);
                p.push([x0, s * aspect * (1.0 - 2.0 * depth)]);
                p.push([x0, s * aspect]);
            }
            p.push([-s, s * aspect]);
            p.insert(2, [s, s * aspect]);
            p
        }
    };
    // Nasty variants.
    let flags = u.arbitrary::<u8>()?;
    let k = pts.len();
    if flags & 1 != 0 {
        // Near-collinear vertex: an edge's midpoint moved off the edge by a tiny fraction.
        let i = u.int_in_range(0..=k - 1)?;
        let (a, b) = (pts[i], pts[(i + 1) % k]);
        let off = log_range(u, -15.0, -2.0)? * if u.arbitrary::<bool>()? { 1.0 } else { -1.0 };
        let m = [
            0.5 * (a[0] + b[0]) - off * (b[1] - a[1]),
            0.5 * (a[1] + b[1]) + off * (b[0] - a[0]),
        ];
        pts.insert(i + 1, m);
    }
    let k = pts.len();
    if flags & 2 != 0 {
        // Tiny edge: a vertex just after another one, a little off the edge (on it, trlb
        // would drop it as collinear).
        let i = u.int_in_range(0..=k - 1)?;
        let (a, b) = (pts[i], pts[(i + 1) % k]);
        let t = log_range(u, -12.0, -3.0)?;
        let (sn, cs) = range(u, -1.0, 1.0)?.sin_cos();
        let e = [t * (b[0] - a[0]), t * (b[1] - a[1])];
        pts.insert(
            i + 1,
            [a[0] + cs * e[0] - sn * e[1], a[1] + sn * e[0] + cs * e[1]],
        );
    }
    let k = pts.len();
    if flags & 4 != 0 {
        // Spike: one vertex moved far out radially.
        let i = u.int_in_range(0..=k - 1)?;
        let f = log_range(u, 0.3, 2.0)?;
        pts[i] = [pts[i][0] * f, pts[i][1] * f];
    }
    if flags & 8 != 0 {
        pts.reverse();
    }
    if flags & 16 != 0 {
        let r = u.int_in_range(0..=pts.len() - 1)?;
        pts.rotate_left(r);
    }
    if flags & 32 != 0 && kind != 8 {
        // Large aspect ratio.
        let f = log_range(u, -3.0, 0.0)?;
        for p in &mut pts {
            p[1] *= f;
        }
    }
    if flags & 64 != 0 && kind != 8 {
        // Reference point away from the shape.
        let (dx, dy) = (range(u, -2.0 * s, 2.0 * s)?, range(u, -2.0 * s, 2.0 * s)?);
        for p in &mut pts {
            *p = [p[0] + dx, p[1] + dy];
        }
    }
    Ok(Shape::Polygon { points: pts })
}

fn gen_theta(u: &mut Unstructured) -> AResult<f64> {
    Ok(if u.ratio(1, 4)? {
        f64::from(u.int_in_range(-8i8..=8)?) * PI / 4.0
    } else {
        range(u, -4.0 * PI, 4.0 * PI)?
    })
}

// ------------------------------------------------------------------ the oracle: polygons

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1]]
}
fn dot(a: P, b: P) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn cross(a: P, b: P) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn len(a: P) -> f64 {
    a[0].hypot(a[1])
}
fn orient(a: P, b: P, c: P) -> f64 {
    cross(sub(b, a), sub(c, a))
}
fn edges(v: &[P]) -> impl Iterator<Item = (P, P)> + '_ {
    (0..v.len()).map(move |i| (v[i], v[(i + 1) % v.len()]))
}

/// Do the closed segments `ab` and `cd` share a point?
fn segments_intersect(a: P, b: P, c: P, d: P) -> bool {
    let within = |p: P, q: P, r: P| {
        r[0] >= p[0].min(q[0]) && r[0] <= p[0].max(q[0]) && r[1] >= p[1].min(q[1]) && r[1] <= p[1].max(q[1])
    };
    let (d1, d2, d3, d4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    (d1 == 0.0 && within(a, b, c))
        || (d2 == 0.0 && within(a, b, d))
        || (d3 == 0.0 && within(c, d, a))
        || (d4 == 0.0 && within(c, d, b))
}

/// Squared distance from `p` to the segment `ab`.
fn point_segment_distance2(p: P, a: P, b: P) -> f64 {
    let e = sub(b, a);
    let l2 = dot(e, e);
    let t = if l2 > 0.0 {
        (dot(sub(p, a), e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let w = sub(p, [a[0] + t * e[0], a[1] + t * e[1]]);
    dot(w, w)
}

/// Squared distance between the closed segments `ab` and `cd`: 0 when they meet, else the
/// closest pair involves an endpoint.
fn segment_distance2(a: P, b: P, c: P, d: P) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance2(a, c, d)
        .min(point_segment_distance2(b, c, d))
        .min(point_segment_distance2(c, a, b))
        .min(point_segment_distance2(d, a, b))
}

/// Even-odd ray test (points on the boundary may go either way; callers do not care).
fn inside(p: P, v: &[P]) -> bool {
    let mut c = false;
    for (a, b) in edges(v) {
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                c = !c;
            }
        }
    }
    c
}

fn boundary_distance(p: P, v: &[P]) -> f64 {
    edges(v)
        .map(|(a, b)| point_segment_distance2(p, a, b))
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

#[derive(Clone, Copy)]
struct BBox {
    lo: P,
    hi: P,
}

fn bbox(v: &[P]) -> BBox {
    let mut b = BBox {
        lo: [f64::INFINITY; 2],
        hi: [f64::NEG_INFINITY; 2],
    };
    for p in v {
        b.lo = [b.lo[0].min(p[0]), b.lo[1].min(p[1])];
        b.hi = [b.hi[0].max(p[0]), b.hi[1].max(p[1])];
    }
    b
}

/// Squared distance between two boxes: a lower bound for anything inside them (only used to
/// skip segment pairs, never to decide).
fn box_distance2(a: &BBox, b: &BBox) -> f64 {
    let gx = (a.lo[0] - b.hi[0]).max(b.lo[0] - a.hi[0]).max(0.0);
    let gy = (a.lo[1] - b.hi[1]).max(b.lo[1] - a.hi[1]).max(0.0);
    gx * gx + gy * gy
}

fn edge_boxes(v: &[P]) -> Vec<BBox> {
    edges(v).map(|(a, b)| bbox(&[a, b])).collect()
}

/// Do two simple polygons (closed regions) intersect? Touching counts. If no two edges meet,
/// the boundaries are disjoint, so either one region holds the other or they are apart: test
/// every vertex each way (one would do in exact arithmetic, but a vertex may sit on the other
/// boundary up to rounding, where the ray test can go either way).
fn polygons_intersect(a: &[P], b: &[P]) -> bool {
    let eb = edge_boxes(b);
    for (p, q) in edges(a) {
        let ba = bbox(&[p, q]);
        for (k, (r, s)) in edges(b).enumerate() {
            if box_distance2(&ba, &eb[k]) == 0.0 && segments_intersect(p, q, r, s) {
                return true;
            }
        }
    }
    a.iter().any(|&p| inside(p, b)) || b.iter().any(|&p| inside(p, a))
}

/// Distance between two disjoint simple polygons: the closest points lie on the boundaries,
/// so it is the least segment-segment distance (pairs whose boxes are farther apart than the
/// best so far are skipped).
fn polygon_distance(a: &[P], b: &[P]) -> f64 {
    let eb = edge_boxes(b);
    let mut d2 = f64::INFINITY;
    for (p, q) in edges(a) {
        let ba = bbox(&[p, q]);
        for (k, (r, s)) in edges(b).enumerate() {
            if box_distance2(&ba, &eb[k]) < d2 {
                d2 = d2.min(segment_distance2(p, q, r, s));
            }
        }
    }
    d2.sqrt()
}

fn support(v: &[P], u: P) -> f64 {
    v.iter().map(|&p| dot(p, u)).fold(f64::NEG_INFINITY, f64::max)
}

/// Outward unit normals of the edges (either orientation).
fn normals(v: &[P]) -> Vec<P> {
    let sign = if area2(v) >= 0.0 { 1.0 } else { -1.0 };
    edges(v)
        .filter_map(|(a, b)| {
            let e = sub(b, a);
            let l = len(e);
            (l > 0.0).then(|| [sign * e[1] / l, -sign * e[0] / l])
        })
        .collect()
}

/// Twice the signed area, relative to the first vertex: on absolute coordinates the shoelace
/// sum of a thin polygon far from the origin loses even its sign.
fn area2(v: &[P]) -> f64 {
    edges(v).map(|(a, b)| cross(sub(a, v[0]), sub(b, v[0]))).sum()
}

/// `min_u h_A(u) + h_B(-u)` over the edge normals of both and 64 more directions: for any
/// regions containing A's and B's convex parts, every `u` bounds the depth of every part pair
/// from above, so this bounds trlb's depth (a maximum over part pairs) from above.
fn depth_upper_bound(a: &[P], b: &[P]) -> f64 {
    let f = |u: P| support(a, u) + support(b, [-u[0], -u[1]]);
    let mut best = f64::INFINITY;
    for n in normals(a) {
        best = best.min(f(n));
    }
    for n in normals(b) {
        best = best.min(f([-n[0], -n[1]]));
    }
    for i in 0..64 {
        best = best.min(f(polar(1.0, TAU * i as f64 / 64.0)));
    }
    best
}

/// Exact penetration depth of two convex polygons when they overlap: the Minkowski difference
/// `A - B` is convex with its edge normals among A's and B's, and the shortest way out of it
/// from the origin leaves through one of its edges.
fn convex_depth(a: &[P], b: &[P]) -> f64 {
    let f = |u: P| support(a, u) + support(b, [-u[0], -u[1]]);
    let na = normals(a).into_iter().map(f);
    let nb = normals(b).into_iter().map(|n| f([-n[0], -n[1]]));
    na.chain(nb).fold(f64::INFINITY, f64::min)
}

/// Convex, judged on the exact input (object frame): placed far from the origin, a tiny
/// notch can round away, but trlb partitions the shape it was given. A turn the wrong way by
/// |sin| <= 1e-13 counts as straight (trlb drops vertices up to 1e-12 as collinear; the
/// region changes by ~1e-13 of an edge).
fn is_convex(v: &[P]) -> bool {
    let k = v.len();
    let s = area2(v).signum();
    (0..k).all(|i| {
        let (e1, e2) = (sub(v[i], v[(i + k - 1) % k]), sub(v[(i + 1) % k], v[i]));
        s * cross(e1, e2) >= -1e-13 * len(e1) * len(e2)
    })
}

/// |sin| of the turn at vertex `i`.
fn turn_sin(v: &[P], i: usize) -> f64 {
    let k = v.len();
    let (e1, e2) = (sub(v[i], v[(i + k - 1) % k]), sub(v[(i + 1) % k], v[i]));
    (cross(e1, e2) / (len(e1) * len(e2))).abs()
}

fn non_adjacent(k: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..k).flat_map(move |i| {
        (i + 2..k)
            .filter(move |&j| !(i == 0 && j == k - 1))
            .map(move |j| (i, j))
    })
}

/// The validator's rule, again: an accepted polygon has no two non-adjacent edges meeting.
/// trlb first drops vertices whose edges continue straight (|sin| <= 1e-12), so an edge here
/// may be part of a longer edge there, off by ~1e-12 of its length; only breaches that no such
/// merge explains are reported: a proper crossing by a clear margin, or an exact contact
/// between edges whose four ends are clear corners (|sin| > 1e-9, never dropped).
fn simplicity_violation(v: &[P]) -> Option<String> {
    let k = v.len();
    let b = bbox(v);
    let extent = (b.hi[0] - b.lo[0]).max(b.hi[1] - b.lo[1]);
    let firm: Vec<bool> = (0..k).map(|i| turn_sin(v, i) > 1e-9).collect();
    let lens: Vec<f64> = edges(v).map(|(a, b)| len(sub(b, a))).collect();
    let eb = edge_boxes(v);
    let m = 1e-9 * extent;
    for (i, j) in non_adjacent(k) {
        if box_distance2(&eb[i], &eb[j]) > 0.0 {
            continue;
        }
        let (a, bb) = (v[i], v[(i + 1) % k]);
        let (c, d) = (v[j], v[(j + 1) % k]);
        let (o1, o2, o3, o4) = (
            orient(a, bb, c),
            orient(a, bb, d),
            orient(c, d, a),
            orient(c, d, bb),
        );
        let (l1, l2) = (lens[i], lens[j]);
        let clear = o1.abs() > m * l1 && o2.abs() > m * l1 && o3.abs() > m * l2 && o4.abs() > m * l2;
        if clear && o1 * o2 < 0.0 && o3 * o4 < 0.0 {
            return Some(format!("edges {i} and {j} cross"));
        }
        let corners = [i, (i + 1) % k, j, (j + 1) % k].into_iter().all(|t| firm[t]);
        if corners && segments_intersect(a, bb, c, d) {
            return Some(format!("edges {i} and {j} touch"));
        }
    }
    None
}

/// Is the polygon valid by a clear margin (so trlb must accept it)? Every corner clearly
/// turns, non-adjacent edges are clearly apart, the area is clearly positive.
fn clearly_valid(v: &[P]) -> bool {
    let k = v.len();
    let b = bbox(v);
    let extent = (b.hi[0] - b.lo[0]).max(b.hi[1] - b.lo[1]);
    if k < 3 || extent < 1e-8 || area2(v).abs() < 1e-9 * extent * extent {
        return false;
    }
    if (0..k).any(|i| v[i] == v[(i + 1) % k] || turn_sin(v, i) <= 1e-9) {
        return false;
    }
    let eb = edge_boxes(v);
    let m2 = (1e-9 * extent).powi(2);
    non_adjacent(k).all(|(i, j)| {
        box_distance2(&eb[i], &eb[j]) > m2
            || segment_distance2(v[i], v[(i + 1) % k], v[j], v[(j + 1) % k]) > m2
    })
}

// ------------------------------------------------------------------ placed objects

/// Vertices of the inscribed polygon of discs and ellipses.
const K: usize = 128;

struct Obj {
    shape: Shape,
    geo: ShapeGeometry,
    pose: Pose,
    fp: Footprint,
    inner: Vec<P>,
    outer: Vec<P>,
    /// Convex shape (by the oracle's own test, on the object-frame polygon).
    convex: bool,
    /// Upper bound on the number of convex parts: 1 when convex, else m - 2 (a triangulation).
    parts: usize,
    /// Half-extent of the shape (bounding radius about its own points).
    size: f64,
    /// Largest coordinate magnitude in the world frame.
    mag: f64,
}

fn place(p: &[P], pose: Pose) -> Vec<P> {
    let (s, c) = pose.theta.sin_cos();
    p.iter()
        .map(|q| [c * q[0] - s * q[1] + pose.x, s * q[0] + c * q[1] + pose.y])
        .collect()
}

/// Object-frame (inner, outer) polygons.
fn local_polygons(shape: &Shape) -> (Vec<P>, Vec<P>) {
    let ellipse = |a: f64, b: f64| {
        let inner: Vec<P> = (0..K)
            .map(|i| {
                let t = TAU * i as f64 / K as f64;
                [a * t.cos(), b * t.sin()]
            })
            .collect();
        let f = 1.0 / (PI / K as f64).cos();
        // Rounding the scaled vertices may cut the true curve by ~1e-16 x size; the factor's
        // extra 1e-12 keeps the outer polygon strictly outside.
        let f = f * (1.0 + 1e-12);
        let outer = inner.iter().map(|p| [p[0] * f, p[1] * f]).collect();
        (inner, outer)
    };
    match *shape {
        Shape::Disc { radius } => ellipse(radius, radius),
        Shape::Ellipse { length, width } => ellipse(length / 2.0, width / 2.0),
        Shape::Rectangle { length, width } => {
            let (x, y) = (length / 2.0, width / 2.0);
            let v = vec![[-x, -y], [x, -y], [x, y], [-x, y]];
            (v.clone(), v)
        }
        Shape::Polygon { ref points } => (points.clone(), points.clone()),
    }
}

/// Tolerances for one pair. Every check compares with the true region (the oracle's
/// polygons are inside/outside it by construction), so `eps` only has to cover rounding and
/// trlb's documented ellipse over-estimate (<= 4e-16 x size): relative rounding of the world
/// coordinates (`1e-12 x magnitude`), of the larger shape (`1e-9 x size`, leaves room for
/// ill-conditioned tiny edges and 1000:1 shapes), and `1e-6 x size` of the smaller one (the
/// resolution asked of the checks).
struct Tol {
    eps: f64,
    /// Rounding only: for comparisons of two trlb results that should agree exactly.
    fine: f64,
}

fn tol_of(a: &Obj, b: &Obj) -> Tol {
    let (big, small) = (a.size.max(b.size), a.size.min(b.size));
    let mag = a.mag.max(b.mag);
    Tol {
        eps: 1e-6 * small + 1e-9 * big + 1e-12 * mag,
        fine: 1e-11 * big + 1e-12 * mag,
    }
}

fn build(shape: &Shape, pose: Pose) -> Option<Obj> {
    let geo = match ShapeGeometry::new(shape) {
        Ok(g) => g,
        Err(e) => {
            if let Shape::Polygon { points } = shape {
                assert!(
                    !clearly_valid(points),
                    "a clearly valid polygon was rejected ({e}): {points:?}"
                );
            }
            return None;
        }
    };
    let (li, lo) = local_polygons(shape);
    let size = li.iter().map(|&p| len(p)).fold(0.0, f64::max);
    if let Shape::Polygon { points } = shape {
        if let Some(why) = simplicity_violation(points) {
            panic!("accepted a polygon that is not simple ({why}): {points:?}");
        }
        let area = area2(points).abs() / 2.0;
        assert!(
            (geo.area() - area).abs() <= 1e-9 * area + 1e-12 * size * size,
            "polygon area {} but shoelace {area}",
            geo.area()
        );
        assert!(
            (geo.bounding_radius() - size).abs() <= 1e-12 * size,
            "bounding radius {} but farthest vertex {size}",
            geo.bounding_radius()
        );
    }
    let fp = Footprint::new(&geo, pose);
    let inner = place(&li, pose);
    let outer = place(&lo, pose);
    let mag = pose.x.abs().max(pose.y.abs()) + size;
    // The box is tight: it contains the inner polygon's and lies in the outer one's.
    let (bi, bo, bx) = (bbox(&inner), bbox(&outer), fp.aabb());
    let r = 1e-12 * mag;
    for k in 0..2 {
        assert!(
            bx.min[k] <= bi.lo[k] + r && bx.max[k] >= bi.hi[k] - r,
            "box {bx:?} misses the inner polygon {:?}..{:?}",
            bi.lo,
            bi.hi
        );
        assert!(
            bx.min[k] >= bo.lo[k] - r && bx.max[k] <= bo.hi[k] + r,
            "box {bx:?} exceeds the outer polygon {:?}..{:?}",
            bo.lo,
            bo.hi
        );
    }
    let e = geo.extents(pose.theta);
    let ext = [e[0] + pose.x, e[1] + pose.x, e[2] + pose.y, e[3] + pose.y];
    let got = [bx.min[0], bx.max[0], bx.min[1], bx.max[1]];
    for k in 0..4 {
        assert!(
            (ext[k] - got[k]).abs() <= 1e-12 * mag,
            "extents {e:?} at {pose:?} vs box {bx:?}"
        );
    }
    let convex = is_convex(&li);
    let parts = if convex { 1 } else { inner.len() - 2 };
    Some(Obj {
        shape: shape.clone(),
        geo,
        pose,
        fp,
        inner,
        outer,
        convex,
        parts,
        size,
        mag,
    })
}

// ------------------------------------------------------------------ pair checks

/// Largest clearance (distance to both boundaries) of a point inside both inner polygons, over
/// candidates: vertices and edge crossings, midpoints of pairs of those, the centroids and a
/// 9 x 9 grid over the intersection of the boxes.
fn witness_clearance(a: &[P], b: &[P]) -> f64 {
    let (ba, bb) = (bbox(a), bbox(b));
    let lo = [ba.lo[0].max(bb.lo[0]), ba.lo[1].max(bb.lo[1])];
    let hi = [ba.hi[0].min(bb.hi[0]), ba.hi[1].min(bb.hi[1])];
    if lo[0] > hi[0] || lo[1] > hi[1] {
        return 0.0;
    }
    let mut pts: Vec<P> = Vec::new();
    pts.extend(a.iter().filter(|&&p| inside(p, b)));
    pts.extend(b.iter().filter(|&&p| inside(p, a)));
    let eb = edge_boxes(b);
    for (p, q) in edges(a) {
        let ba = bbox(&[p, q]);
        for (k, (r, s)) in edges(b).enumerate() {
            if box_distance2(&ba, &eb[k]) > 0.0 {
                continue;
            }
            let (d1, d2) = (orient(r, s, p), orient(r, s, q));
            let (d3, d4) = (orient(p, q, r), orient(p, q, s));
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                let t = d1 / (d1 - d2);
                pts.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
    }
    pts.truncate(16);
    let mut cands = pts.clone();
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            cands.push([0.5 * (pts[i][0] + pts[j][0]), 0.5 * (pts[i][1] + pts[j][1])]);
        }
    }
    let centroid = |v: &[P]| {
        let s = v.iter().fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        [s[0] / v.len() as f64, s[1] / v.len() as f64]
    };
    cands.push(centroid(a));
    cands.push(centroid(b));
    const G: usize = 9;
    for i in 0..G {
        for j in 0..G {
            let (fx, fy) = (i as f64 / (G - 1) as f64, j as f64 / (G - 1) as f64);
            cands.push([lo[0] + fx * (hi[0] - lo[0]), lo[1] + fy * (hi[1] - lo[1])]);
        }
    }
    let mut best = 0.0f64;
    for p in cands {
        if inside(p, a) && inside(p, b) {
            best = best.max(boundary_distance(p, a).min(boundary_distance(p, b)));
        }
    }
    best
}

fn check_pair(a: &Obj, b: &Obj, tol: f64) {
    let t = tol_of(a, b);
    let d = geometry::overlap_depth(&a.fp, &b.fp);
    assert!(d.is_finite(), "depth {d}");
    let ctx = || {
        format!(
            "depth {d}, tol {tol}, eps {}\n  a = {:?} at {:?}\n  b = {:?} at {:?}",
            t.eps, a.shape, a.pose, b.shape, b.pose
        )
    };

    // (e) symmetry, of overlaps: a positive depth is exact (the deepest part pair), but a
    // negative one is only a lower bound of the gap whose tightness depends on the order in
    // which part pairs are visited (pairs whose boxes are farther apart than the best value so
    // far are skipped, and a box bound can be below a pair's separating-axis value).
    let d2 = geometry::overlap_depth(&b.fp, &a.fp);
    if d.max(d2) > 0.0 {
        assert!((d - d2).abs() <= t.eps, "asymmetric: {} vs {d2}; {}", d, ctx());
    }

    // Upper bound from the outer polygons (any direction bounds every part pair). Only for
    // overlaps: a negative value is a lower bound of the gap, by contract (separating axes
    // over edge normals), so it may lie above a better separating direction found here.
    let ub = depth_upper_bound(&a.outer, &b.outer);
    assert!(
        d <= ub.max(0.0) + t.eps,
        "depth above the outer bound {ub}; {}",
        ctx()
    );

    // Lower bound for convex pairs: the inner polygons' exact depth.
    if a.convex && b.convex {
        let lb = convex_depth(&a.inner, &b.inner);
        if lb > 0.0 {
            assert!(
                d >= lb - t.eps,
                "depth below the inner polygons' depth {lb}; {}",
                ctx()
            );
        }
    }

    let outer_meet = polygons_intersect(&a.outer, &b.outer);
    // (a) deep means the outer polygons meet.
    if d > t.eps {
        assert!(
            outer_meet,
            "depth > eps but the outer polygons are apart; {}",
            ctx()
        );
    }
    // (b) apart means the inner polygons are at least that far apart (a lower bound only).
    if d < -t.eps {
        assert!(
            !polygons_intersect(&a.inner, &b.inner),
            "depth < -eps but the inner polygons meet; {}",
            ctx()
        );
        let gap = polygon_distance(&a.inner, &b.inner);
        assert!(
            -d <= gap + t.eps,
            "claims a gap of {} but the inner gap is {gap}; {}",
            -d,
            ctx()
        );
    }
    // (d) outer polygons clearly apart: no overlap.
    if !outer_meet && polygon_distance(&a.outer, &b.outer) > t.eps {
        assert!(d <= t.fine, "outer polygons apart but depth {d}; {}", ctx());
        assert!(
            !geometry::overlaps(&a.fp, &b.fp, tol),
            "outer polygons apart but overlaps; {}",
            ctx()
        );
    }
    // (c) a point with clearance c inside both: a disc of radius c lies in both regions.
    // Convex pair: depth >= depth(disc, disc) = 2c. Concave: the disc is covered by the
    // na x nb intersections of parts, so one of them, a convex set K inside the disc, has
    // area >= pi c^2 / (na nb); a convex set's area is at most its minimum width times its
    // diameter (<= 2c), so K's width, and with it the depth of the two parts holding K (both
    // contain K), is at least pi c / (2 na nb), with na, nb at most m - 2 parts each.
    // Checked for concave pairs (convex ones have the exact lower bound above).
    if !(a.convex && b.convex) && outer_meet {
        let c = witness_clearance(&a.inner, &b.inner) - t.eps;
        if c > 0.0 {
            let lb = PI * c / (2.0 * (a.parts * b.parts) as f64);
            assert!(
                d >= lb - t.eps,
                "witness clearance {c} needs depth >= {lb}; {}",
                ctx()
            );
            if lb > tol + t.eps {
                assert!(
                    geometry::overlaps(&a.fp, &b.fp, tol),
                    "witness clearance {c} but no overlap; {}",
                    ctx()
                );
            }
        }
    }
    // (h) `overlaps` is the depth against tol (up to rounding).
    let o = geometry::overlaps(&a.fp, &b.fp, tol);
    if d > tol + t.fine {
        assert!(o, "depth {d} > tol {tol} but overlaps is false; {}", ctx());
    }
    if d <= tol - t.fine {
        assert!(!o, "depth {d} <= tol {tol} but overlaps is true; {}", ctx());
    }
    // (f) push_out: the depth, and (single parts) moving b by it separates the pair.
    match geometry::push_out(&a.fp, &b.fp) {
        None => assert!(d <= t.fine, "no push_out but depth {d}; {}", ctx()),
        Some((pd, u)) => {
            assert!(
                pd > 0.0 && (pd - d).abs() <= t.fine,
                "push_out depth {pd}; {}",
                ctx()
            );
            assert!(
                (len(u) - 1.0).abs() <= 1e-9,
                "push_out direction {u:?}; {}",
                ctx()
            );
            if a.geo.num_parts() == 1 && b.geo.num_parts() == 1 {
                let step = pd + t.eps;
                let (dx, dy) = (step * u[0], step * u[1]);
                let moved = b.fp.translated(dx, dy);
                let placed = Footprint::new(&b.geo, Pose::new(b.pose.x + dx, b.pose.y + dy, b.pose.theta));
                for f in [&moved, &placed] {
                    let after = geometry::overlap_depth(&a.fp, f);
                    // Along u the value dropped by exactly `step`: at most -eps now.
                    assert!(
                        after <= -t.eps + t.fine,
                        "push_out ({pd}, {u:?}) leaves depth {after}; {}",
                        ctx()
                    );
                }
            }
        }
    }
}

/// Sanity of the oracle itself, once.
fn self_test() {
    let sq = |x: f64, y: f64| vec![[x, y], [x + 1.0, y], [x + 1.0, y + 1.0], [x, y + 1.0]];
    assert!(
        polygons_intersect(&sq(0.0, 0.0), &sq(1.0, 0.0)),
        "touching squares meet"
    );
    assert!(!polygons_intersect(&sq(0.0, 0.0), &sq(1.5, 0.0)));
    assert!(polygons_intersect(
        &sq(0.0, 0.0),
        &[[0.2, 0.2], [0.4, 0.2], [0.3, 0.4]]
    ));
    assert_eq!(polygon_distance(&sq(0.0, 0.0), &sq(3.0, 0.0)), 2.0);
    assert!((convex_depth(&sq(0.0, 0.0), &sq(0.75, 0.5)) - 0.25).abs() < 1e-15);
    assert!((depth_upper_bound(&sq(0.0, 0.0), &sq(0.75, 0.5)) - 0.25).abs() < 1e-15);
    let star: Vec<P> = (0..10)
        .map(|i| polar(if i % 2 == 0 { 1.0 } else { 0.4 }, PI * i as f64 / 5.0))
        .collect();
    assert!(!is_convex(&star) && simplicity_violation(&star).is_none() && clearly_valid(&star));
    let bow = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
    assert!(simplicity_violation(&bow).is_some() && !clearly_valid(&bow));
    let c = witness_clearance(&sq(0.0, 0.0), &sq(0.5, 0.0));
    assert!((c - 0.25).abs() < 1e-12, "clearance {c}");
}

fuzz_target!(|data: &[u8]| {
    static SELF_TEST: Once = Once::new();
    SELF_TEST.call_once(self_test);
    let mut u = Unstructured::new(data);
    let Ok(n) = u.int_in_range(2usize..=5) else {
        return;
    };
    let mut shapes: Vec<Shape> = Vec::new();
    for i in 0..n {
        let s = if i > 0 && u.ratio(1, 8).unwrap_or(false) {
            shapes[u.int_in_range(0..=i - 1).unwrap_or(0)].clone()
        } else {
            let Ok(s) = gen_shape(&mut u) else {
                return;
            };
            s
        };
        shapes.push(s);
    }
    // Poses: the first anywhere (up to 1e4 from the origin), each next one near an earlier
    // object, at a fraction of their summed sizes (or exactly on it).
    let radius = |s: &Shape| local_polygons(s).0.iter().map(|&p| len(p)).fold(0.0, f64::max);
    let mut objs: Vec<Obj> = Vec::new();
    let far = if u.arbitrary::<bool>().unwrap_or(false) {
        1e4
    } else {
        0.0
    };
    for s in &shapes {
        let pose = (|| -> AResult<Pose> {
            let theta = gen_theta(&mut u)?;
            if objs.is_empty() {
                return Ok(Pose::new(
                    range(&mut u, -far, far)?,
                    range(&mut u, -far, far)?,
                    theta,
                ));
            }
            let j = u.int_in_range(0..=objs.len() - 1)?;
            let o = &objs[j];
            if u.ratio(1, 8)? {
                return Ok(Pose::new(o.pose.x, o.pose.y, theta));
            }
            let reach = 1.5 * (o.size + radius(s));
            Ok(Pose::new(
                o.pose.x + range(&mut u, -reach, reach)?,
                o.pose.y + range(&mut u, -reach, reach)?,
                theta,
            ))
        })();
        let Ok(pose) = pose else {
            break;
        };
        if let Some(o) = build(s, pose) {
            objs.push(o);
        }
    }
    if objs.len() < 2 {
        return;
    }
    let scale = objs.iter().map(|o| o.size).fold(0.0, f64::max);
    let tol = scale * [1e-7, 1e-5, 1e-3, 0.0][u.int_in_range(0usize..=3).unwrap_or(0)];
    for i in 0..objs.len() {
        for j in i + 1..objs.len() {
            check_pair(&objs[i], &objs[j], tol);
        }
    }
    // (g) broad phase against brute force.
    let fs: Vec<Footprint> = objs.iter().map(|o| o.fp.clone()).collect();
    let mut brute = Vec::new();
    for i in 0..fs.len() {
        for j in i + 1..fs.len() {
            if geometry::overlaps(&fs[i], &fs[j], tol) {
                brute.push((i, j));
            }
        }
    }
    let (pairs, tests) = geometry::all_pairs(&fs, tol);
    assert_eq!(pairs, brute, "all_pairs");
    assert!(tests as usize <= fs.len() * (fs.len() - 1) / 2);
    let k = fs.len() / 2;
    let (fa, fb) = fs.split_at(k);
    let mut brute = Vec::new();
    for i in 0..fa.len() {
        for j in 0..fb.len() {
            if geometry::overlaps(&fa[i], &fb[j], tol) {
                brute.push((i, j));
            }
        }
    }
    assert_eq!(geometry::cross_pairs(fa, fb, tol).0, brute, "cross_pairs");
});
