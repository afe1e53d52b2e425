//! Narrow-phase kernels on single convex parts, in the world frame.
//!
//! Every kernel returns `(value, u)`: `value = h_A(u) + h_B(-u)` for the unit direction `u`
//! (pointing from part A to part B) at which it stopped, `h` being the support function. Because
//! every direction gives a value `>=` the true minimum, the value never under-estimates the
//! penetration depth. The exact kernels (disc, polygon) return the true minimum unless they
//! stop early; `stop` allows a kernel to return as soon as it has proved `value <= stop`
//! (callers that only ask "deeper than tol?" pass `stop = tol`; pass `-inf` for the exact value).

use super::vec::{dot, neg, norm, sub};

/// An ellipse in the world frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ell {
    /// Centre.
    pub c: [f64; 2],
    /// Semi-axes along the ellipse's own x and y.
    pub a: f64,
    pub b: f64,
    /// Direction of the ellipse's own x axis.
    pub ax: [f64; 2],
    /// `M = R diag(a^2, b^2) R^T` as `[m11, m12, m22]`: `h(u) = c.u + sqrt(u^T M u)`.
    pub m: [f64; 3],
}

impl Ell {
    pub(crate) fn new(c: [f64; 2], a: f64, b: f64, cos: f64, sin: f64) -> Ell {
        let (a2, b2) = (a * a, b * b);
        Ell {
            c,
            a,
            b,
            ax: [cos, sin],
            m: [
                a2 * cos * cos + b2 * sin * sin,
                (a2 - b2) * cos * sin,
                a2 * sin * sin + b2 * cos * cos,
            ],
        }
    }
    /// Half widths of the bounding box (exact).
    pub(crate) fn half_extents(&self) -> [f64; 2] {
        [self.m[0].sqrt(), self.m[2].sqrt()]
    }
    #[inline(always)]
    fn support(&self, u: [f64; 2]) -> f64 {
        let q = self.m[0] * u[0] * u[0] + 2.0 * self.m[1] * u[0] * u[1] + self.m[2] * u[1] * u[1];
        dot(self.c, u) + q.max(0.0).sqrt()
    }
}

/// A rectangle in the world frame, with its vertices and normals for the polygon kernels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RectW {
    pub c: [f64; 2],
    /// Unit direction of the rectangle's own x axis (its y axis is `[-ax[1], ax[0]]`).
    pub ax: [f64; 2],
    pub hx: f64,
    pub hy: f64,
    /// CCW vertices and outward normals (`n[i]` of edge `v[i] -> v[i+1]`).
    pub v: [[f64; 2]; 4],
    pub n: [[f64; 2]; 4],
}

impl RectW {
    pub(crate) fn new(c: [f64; 2], hx: f64, hy: f64, cos: f64, sin: f64) -> RectW {
        let ax = [cos, sin];
        let ay = [-sin, cos];
        let corner = |sx: f64, sy: f64| {
            [
                c[0] + sx * hx * ax[0] + sy * hy * ay[0],
                c[1] + sx * hx * ax[1] + sy * hy * ay[1],
            ]
        };
        RectW {
            c,
            ax,
            hx,
            hy,
            v: [
                corner(-1.0, -1.0),
                corner(1.0, -1.0),
                corner(1.0, 1.0),
                corner(-1.0, 1.0),
            ],
            n: [neg(ay), ax, ay, neg(ax)],
        }
    }
    /// Half widths of the bounding box (exact).
    pub(crate) fn half_extents(&self) -> [f64; 2] {
        let (c, s) = (self.ax[0].abs(), self.ax[1].abs());
        [self.hx * c + self.hy * s, self.hx * s + self.hy * c]
    }
    #[inline(always)]
    fn radius_along(&self, u: [f64; 2]) -> f64 {
        let ay = [-self.ax[1], self.ax[0]];
        self.hx * dot(u, self.ax).abs() + self.hy * dot(u, ay).abs()
    }
}

/// Vertices and outward unit normals of a convex CCW polygon.
type PolyRef<'a> = (&'a [[f64; 2]], &'a [[f64; 2]]);

/// One convex part of a footprint.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Part<'a> {
    Disc {
        c: [f64; 2],
        r: f64,
    },
    Ellipse(&'a Ell),
    Rect(&'a RectW),
    /// Convex CCW polygon with outward unit normals.
    Poly {
        v: &'a [[f64; 2]],
        n: &'a [[f64; 2]],
    },
}

impl<'a> Part<'a> {
    /// True for an ellipse (the numerically searched kind).
    #[inline(always)]
    pub(crate) fn is_ellipse(&self) -> bool {
        matches!(self, Part::Ellipse(_))
    }
    #[inline(always)]
    fn as_poly(&self) -> Option<PolyRef<'a>> {
        match *self {
            Part::Rect(r) => Some((&r.v, &r.n)),
            Part::Poly { v, n } => Some((v, n)),
            _ => None,
        }
    }
    fn support(&self, u: [f64; 2]) -> f64 {
        match *self {
            Part::Disc { c, r } => dot(c, u) + r,
            Part::Ellipse(e) => e.support(u),
            Part::Rect(r) => dot(r.c, u) + r.radius_along(u),
            Part::Poly { v, .. } => v.iter().map(|&p| dot(p, u)).fold(f64::MIN, f64::max),
        }
    }
    fn centre(&self) -> [f64; 2] {
        match *self {
            Part::Disc { c, .. } => c,
            Part::Ellipse(e) => e.c,
            Part::Rect(r) => r.c,
            Part::Poly { v, .. } => {
                let s = v.iter().fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
                [s[0] / v.len() as f64, s[1] / v.len() as f64]
            }
        }
    }
}

/// Dispatches to the kernel for the pair of part kinds. `u` points from `a` to `b`.
pub(crate) fn depth_parts(a: Part, b: Part, stop: f64) -> (f64, [f64; 2]) {
    match (a, b) {
        (Part::Disc { c: ca, r: ra }, Part::Disc { c: cb, r: rb }) => depth_disc_disc(ca, ra, cb, rb),
        (Part::Rect(ra), Part::Rect(rb)) => depth_rect_rect(ra, rb, stop),
        (Part::Disc { c, r }, Part::Rect(rb)) => {
            let (d, u) = depth_disc_rect(c, r, rb);
            (d, neg(u))
        }
        (Part::Rect(ra), Part::Disc { c, r }) => depth_disc_rect(c, r, ra),
        (Part::Disc { c, r }, _) if b.as_poly().is_some() => {
            let (v, n) = b.as_poly().expect("checked");
            let (d, u) = depth_disc_polygon(c, r, v, n, stop);
            (d, neg(u))
        }
        (_, Part::Disc { c, r }) if a.as_poly().is_some() => {
            let (v, n) = a.as_poly().expect("checked");
            depth_disc_polygon(c, r, v, n, stop)
        }
        _ => match (a.as_poly(), b.as_poly()) {
            (Some((pv, pn)), Some((qv, qn))) => depth_polygon_polygon(pv, pn, qv, qn, stop),
            _ => depth_ellipse(a, b, stop),
        },
    }
}

/// Disc/disc, exact: `ra + rb - |cb - ca|`.
#[inline(always)]
pub(crate) fn depth_disc_disc(ca: [f64; 2], ra: f64, cb: [f64; 2], rb: f64) -> (f64, [f64; 2]) {
    let d = sub(cb, ca);
    let l = norm(d);
    let u = if l > 0.0 { [d[0] / l, d[1] / l] } else { [1.0, 0.0] };
    (ra + rb - l, u)
}

/// Disc (c, r) against a convex polygon, exact: `r - signed_distance(c, polygon)`.
/// `u` points from the polygon to the disc. O(m).
pub(crate) fn depth_disc_polygon(
    c: [f64; 2],
    r: f64,
    v: &[[f64; 2]],
    n: &[[f64; 2]],
    stop: f64,
) -> (f64, [f64; 2]) {
    let mut smax = f64::NEG_INFINITY;
    let mut im = 0;
    for i in 0..v.len() {
        let s = dot(n[i], sub(c, v[i]));
        if s > smax {
            smax = s;
            im = i;
        }
    }
    // Inside: the nearest edge line is the nearest boundary point. Outside: the distance is at
    // least `smax`, so `r - smax` bounds the depth from above and suffices to reject.
    if smax <= 0.0 || r - smax <= stop {
        return (r - smax, n[im]);
    }
    let mut best = f64::INFINITY;
    let mut q = v[0];
    // `Some(i)` when the nearest point lies inside edge i (not at a vertex).
    let mut inside_edge = None;
    let k = v.len();
    for i in 0..k {
        if dot(n[i], sub(c, v[i])) <= 0.0 {
            continue; // the closest point lies on an edge facing c
        }
        let p0 = v[i];
        let e = sub(v[(i + 1) % k], p0);
        let t = (dot(sub(c, p0), e) / dot(e, e)).clamp(0.0, 1.0);
        let p = [p0[0] + t * e[0], p0[1] + t * e[1]];
        let w = sub(c, p);
        let d2 = dot(w, w);
        if d2 < best {
            best = d2;
            q = p;
            inside_edge = (t > 0.0 && t < 1.0).then_some(i);
        }
    }
    let d = best.sqrt();
    // Nearest point inside an edge: c - q is along that edge's normal, which is exact, whereas
    // c - q itself is rounding noise when c lies within rounding of the edge. At a vertex: the
    // unit c - q, or (c on the vertex) the normal of the edge whose line c is farthest beyond.
    let u = match inside_edge {
        Some(i) => n[i],
        None if d > 0.0 => {
            let w = sub(c, q);
            [w[0] / d, w[1] / d]
        }
        None => n[im],
    };
    (r - d, u)
}

/// Disc (c, r) against a rectangle, exact, in the rectangle's frame (no loop over edges).
/// `u` points from the rectangle to the disc.
#[inline(always)]
pub(crate) fn depth_disc_rect(c: [f64; 2], r: f64, rect: &RectW) -> (f64, [f64; 2]) {
    let ax = rect.ax;
    let ay = [-ax[1], ax[0]];
    let p = sub(c, rect.c);
    let (px, py) = (dot(p, ax), dot(p, ay));
    let (sx, sy) = (
        if px < 0.0 { -1.0 } else { 1.0 },
        if py < 0.0 { -1.0 } else { 1.0 },
    );
    let (qx, qy) = (px.abs() - rect.hx, py.abs() - rect.hy);
    if qx > 0.0 && qy > 0.0 {
        // nearest point is a corner
        let d = (qx * qx + qy * qy).sqrt();
        let (wx, wy) = (sx * qx / d, sy * qy / d);
        return (r - d, [wx * ax[0] + wy * ay[0], wx * ax[1] + wy * ay[1]]);
    }
    // inside, or beside an edge: the larger of qx, qy is the signed distance
    if qx > qy {
        (r - qx, [sx * ax[0], sx * ax[1]])
    } else {
        (r - qy, [sy * ay[0], sy * ay[1]])
    }
}

/// Rectangle/rectangle by separating axes on the 4 distinct edge normals, exact for
/// overlapping pairs (a lower bound on the gap otherwise). Uses central symmetry:
/// `h_A(u) + h_B(-u) = r_A(u) + r_B(u) - u.(c_B - c_A)`.
#[inline(always)]
pub(crate) fn depth_rect_rect(a: &RectW, b: &RectW, stop: f64) -> (f64, [f64; 2]) {
    let d = sub(b.c, a.c);
    let axes = [
        (a.ax, a.hx + b.radius_along(a.ax)),
        ([-a.ax[1], a.ax[0]], a.hy + b.radius_along([-a.ax[1], a.ax[0]])),
        (b.ax, b.hx + a.radius_along(b.ax)),
        ([-b.ax[1], b.ax[0]], b.hy + a.radius_along([-b.ax[1], b.ax[0]])),
    ];
    let mut best = f64::INFINITY;
    let mut u = [1.0, 0.0];
    for (n, rsum) in axes {
        let dn = dot(n, d);
        let val = rsum - dn.abs();
        if val < best {
            best = val;
            u = if dn < 0.0 { neg(n) } else { n };
            if best <= stop {
                break;
            }
        }
    }
    (best, u)
}

/// Convex polygon/polygon by separating axes over the edge normals of both: exact penetration
/// depth when they overlap (the Minkowski difference's edge normals are exactly these), a lower
/// bound on the gap (negative) otherwise. O(m1 m2) for small pairs, else O(m1 + m2) by rotating calipers: as the normals of
/// one polygon turn counter-clockwise, the other polygon's minimising vertex only moves forward.
pub(crate) fn depth_polygon_polygon(
    pv: &[[f64; 2]],
    pn: &[[f64; 2]],
    qv: &[[f64; 2]],
    qn: &[[f64; 2]],
    stop: f64,
) -> (f64, [f64; 2]) {
    let mut best = (f64::INFINITY, [1.0, 0.0]);
    if pv.len() * qv.len() <= 64 {
        // Small pairs: the plain double loop has fewer branches than walking.
        for (i, &n) in pn.iter().enumerate() {
            let val = dot(n, pv[i]) - min_projection(qv, n);
            if val < best.0 {
                best = (val, n);
                if val <= stop {
                    return best;
                }
            }
        }
        for (j, &m) in qn.iter().enumerate() {
            let val = dot(m, qv[j]) - min_projection(pv, m);
            if val < best.0 {
                best = (val, neg(m));
                if val <= stop {
                    return best;
                }
            }
        }
        return best;
    }
    if sat_half(pv, pn, qv, false, stop, &mut best) {
        return best;
    }
    sat_half(qv, qn, pv, true, stop, &mut best);
    best
}

/// One half of the separating-axis test: for every edge normal `n` of P, the value
/// `h_P(n) + h_Q(-n) = n.p_i - min_j n.q_j`. Returns true when it stopped early (`<= stop`).
/// `flip`: P is the second footprint, so the direction from first to second is `-n`.
#[inline(always)]
fn sat_half(
    pv: &[[f64; 2]],
    pn: &[[f64; 2]],
    qv: &[[f64; 2]],
    flip: bool,
    stop: f64,
    best: &mut (f64, [f64; 2]),
) -> bool {
    let k = qv.len();
    // Full scan for the first normal (and the magnitude of the coordinates), then walk forward.
    let mut j = 0;
    let mut cur = dot(pn[0], qv[0]);
    let mut mag = 0.0f64;
    for (t, &q) in qv.iter().enumerate() {
        let x = dot(pn[0], q);
        if x < cur {
            cur = x;
            j = t;
        }
        mag = mag.max(q[0].abs() + q[1].abs());
    }
    // The placed vertices are rounded: far from the origin a tiny edge may collapse into a
    // repeated vertex or turn back by an ulp, so n.q_j can stay level or rise by rounding and
    // then descend further. The walk goes on through steps rising at most `slack` above the
    // lowest value seen and keeps the lowest vertex; only a real rise (the minimum) stops it.
    let slack = 1e-12 * mag;
    for i in 0..pv.len() {
        let n = pn[i];
        cur = dot(n, qv[j]);
        // n.q_j is unimodal around a strictly convex polygon: descend to the minimum.
        let mut t = j;
        for _ in 0..k {
            t = if t + 1 == k { 0 } else { t + 1 };
            let x = dot(n, qv[t]);
            if x < cur {
                cur = x;
                j = t;
            } else if x > cur + slack {
                break;
            }
        }
        let val = dot(n, pv[i]) - cur;
        if val < best.0 {
            *best = (val, if flip { neg(n) } else { n });
            if best.0 <= stop {
                return true;
            }
        }
    }
    false
}

/// Reference O(m1 m2) separating-axis test, for tests of the calipers version.
#[cfg(test)]
pub(crate) fn depth_polygon_polygon_brute(
    pv: &[[f64; 2]],
    pn: &[[f64; 2]],
    qv: &[[f64; 2]],
    qn: &[[f64; 2]],
) -> f64 {
    let a = (0..pv.len()).map(|i| dot(pn[i], pv[i]) - min_projection(qv, pn[i]));
    let b = (0..qv.len()).map(|j| dot(qn[j], qv[j]) - min_projection(pv, qn[j]));
    a.chain(b).fold(f64::INFINITY, f64::min)
}

/// `min over i of v[i] . n` (plain loop: no NaN handling needed, all inputs finite).
#[inline(always)]
fn min_projection(v: &[[f64; 2]], n: [f64; 2]) -> f64 {
    let mut lo = f64::INFINITY;
    for &p in v {
        let x = dot(n, p);
        if x < lo {
            lo = x;
        }
    }
    lo
}

/// Directions sampled on the circle before refinement.
const SAMPLES: usize = 64;
/// Lowest sampled local minima refined by Brent's method.
const REFINED: usize = 6;
/// Brent's bracket tolerance on the chord parameter (the bracket spans 2 x 5.6 degrees).
const BRENT_TOL: f64 = 1e-8;
/// Safety cap on Brent iterations (typically 10-20 are used).
const BRENT_MAX_ITERS: usize = 60;

/// Any pair involving an ellipse: minimises `f(u) = h_A(u) + h_B(-u)` numerically over the
/// circle. Candidates first (centre line, axes of the bounding boxes, polygon edge normals,
/// ellipse axes), then `SAMPLES` equally spaced directions, then Brent refinement
/// of the lowest sampled local minima; for an ellipse longer than `THIN`:1, the same again over
/// `SAMPLES` directions spaced evenly in the ellipse's own parameter (dense around its
/// minor-axis direction, where its support varies fastest). Every evaluated `f` is an upper
/// bound of the true depth, so the result can only over-estimate it (conservative). About
/// 64 + (10-20 per refined minimum) evaluations, twice that with a thin ellipse.
pub(crate) fn depth_ellipse(a: Part, b: Part, stop: f64) -> (f64, [f64; 2]) {
    let f = |u: [f64; 2]| a.support(u) + b.support(neg(u));
    let mut best = (f64::INFINITY, [1.0, 0.0]);
    if try_candidates(a, b, &f, stop, &mut best) {
        return best;
    }
    let mut us = uniform_directions();
    if search_samples(&f, &us, stop, &mut best) {
        return best;
    }
    // A thin ellipse's support changes on a scale of b/a radians around its minor-axis
    // direction, finer than the uniform samples there: sample again, densely there.
    for p in [a, b] {
        if let Part::Ellipse(e) = p
            && e.a.max(e.b) > THIN * e.a.min(e.b)
        {
            ellipse_directions(e, &mut us);
            if search_samples(&f, &us, stop, &mut best) {
                return best;
            }
        }
    }
    best
}

/// The candidate directions of [`depth_ellipse`]: the centre line (alone first, the usual
/// separating direction), the coordinate axes, the polygons' edge normals and the ellipses'
/// axes. Updates `best`; true when it reached `stop`.
fn try_candidates(
    a: Part,
    b: Part,
    f: &impl Fn([f64; 2]) -> f64,
    stop: f64,
    best: &mut (f64, [f64; 2]),
) -> bool {
    let consider = |u: [f64; 2], best: &mut (f64, [f64; 2])| {
        let val = f(u);
        if val < best.0 {
            *best = (val, u);
        }
    };
    let d = sub(b.centre(), a.centre());
    let l = norm(d);
    if l > 0.0 {
        consider([d[0] / l, d[1] / l], best);
        if best.0 <= stop {
            return true;
        }
    }
    for u in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
        consider(u, best);
    }
    if let Some((_, n)) = a.as_poly() {
        for &u in n {
            consider(u, best);
        }
    }
    if let Some((_, n)) = b.as_poly() {
        for &u in n {
            consider(neg(u), best);
        }
    }
    for p in [a, b] {
        if let Part::Ellipse(e) = p {
            let ay = [-e.ax[1], e.ax[0]];
            for u in [e.ax, neg(e.ax), ay, neg(ay)] {
                consider(u, best);
            }
        }
    }
    best.0 <= stop
}

/// `SAMPLES` equally spaced unit directions, by exact rotation recurrence (no trig per
/// sample, re-anchored every 16 against drift).
fn uniform_directions() -> [[f64; 2]; SAMPLES] {
    let step = std::f64::consts::TAU / SAMPLES as f64;
    let (cs, sn) = (step.cos(), step.sin());
    let mut us = [[0.0; 2]; SAMPLES];
    let mut u = [1.0, 0.0];
    for (k, slot) in us.iter_mut().enumerate() {
        if k % 16 == 0 {
            let t = k as f64 * step;
            u = [t.cos(), t.sin()];
        }
        *slot = u;
        u = [cs * u[0] - sn * u[1], sn * u[0] + cs * u[1]];
    }
    us
}

/// `SAMPLES` directions uniform in the ellipse's own parameter s, u(s) ∝ ax cos(s) / a +
/// ay sin(s) / b (the directions normal to the points at parameter s): dense around the
/// minor-axis direction, where the support varies fastest.
fn ellipse_directions(e: &Ell, us: &mut [[f64; 2]; SAMPLES]) {
    let step = std::f64::consts::TAU / SAMPLES as f64;
    let ay = [-e.ax[1], e.ax[0]];
    for (k, slot) in us.iter_mut().enumerate() {
        let (sk, ck) = (k as f64 * step).sin_cos();
        let w = [
            e.ax[0] * ck / e.a + ay[0] * sk / e.b,
            e.ax[1] * ck / e.a + ay[1] * sk / e.b,
        ];
        let l = norm(w);
        *slot = [w[0] / l, w[1] / l];
    }
}

/// Ellipses more elongated than this get a second, ellipse-adapted sampling.
const THIN: f64 = 4.0;

/// Evaluates `f` at the directions `us` (a closed loop turning one way, neighbours less than
/// half a turn apart), then refines the `REFINED` lowest local minima by Brent's method on the
/// arc between their neighbours. Updates `best`; true when it reached `stop`.
fn search_samples(
    f: &impl Fn([f64; 2]) -> f64,
    us: &[[f64; 2]; SAMPLES],
    stop: f64,
    best: &mut (f64, [f64; 2]),
) -> bool {
    let mut vals = [0.0; SAMPLES];
    for (k, &u) in us.iter().enumerate() {
        vals[k] = f(u);
        if vals[k] < best.0 {
            *best = (vals[k], u);
            if best.0 <= stop {
                return true;
            }
        }
    }
    let mut minima: [(f64, usize); SAMPLES] = [(f64::INFINITY, 0); SAMPLES];
    let mut nm = 0;
    for k in 0..SAMPLES {
        let (p, q) = ((k + SAMPLES - 1) % SAMPLES, (k + 1) % SAMPLES);
        if vals[k] <= vals[p] && vals[k] <= vals[q] {
            minima[nm] = (vals[k], k);
            nm += 1;
        }
    }
    let minima = &mut minima[..nm];
    minima.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
    for &(_, k) in minima.iter().take(REFINED) {
        let u0 = us[(k + SAMPLES - 1) % SAMPLES];
        let u1 = us[(k + 1) % SAMPLES];
        if dot(u0, u1) < -0.5 {
            // A bracket of over 120 degrees (the sparse side of an adapted sampling): the
            // chord parametrisation degenerates; the uniform samples cover that region.
            continue;
        }
        let r = brent(f, u0, u1, vals[k]);
        if r.0 < best.0 {
            *best = r;
            if best.0 <= stop {
                return true;
            }
        }
    }
    false
}

/// `depth > tol` for a pair involving an ellipse, deciding most pairs without the numerical
/// search by inclusion (`P' in P` implies `h_P' <= h_P`, so depth is monotone): the ellipse's
/// oriented bounding rectangle contains it (apart there means apart), its inscribed disc
/// (radius = minor semi-axis) and inscribed rectangle (half sides a/sqrt2, b/sqrt2) lie inside
/// it (deeper than `tol` there means deeper here). Only the rest run [`depth_ellipse`].
pub(crate) fn ellipse_overlaps(a: Part, b: Part, tol: f64) -> bool {
    let outer = |p: Part| match p {
        Part::Ellipse(e) => Some(RectW::new(e.c, e.a, e.b, e.ax[0], e.ax[1])),
        _ => None,
    };
    let (oa, ob) = (outer(a), outer(b));
    let pa = oa.as_ref().map_or(a, Part::Rect);
    let pb = ob.as_ref().map_or(b, Part::Rect);
    if depth_parts(pa, pb, tol).0 <= tol {
        return false;
    }
    let (da, ra) = inner_shapes(a);
    let (db, rb) = inner_shapes(b);
    let xa = [Some(da), ra.as_ref().map(Part::Rect)];
    let xb = [Some(db), rb.as_ref().map(Part::Rect)];
    for qa in xa.iter().flatten() {
        for qb in xb.iter().flatten() {
            if depth_parts(*qa, *qb, tol).0 > tol {
                return true;
            }
        }
    }
    // The inscribed polygons hold the ellipses shrunk by cos(pi / 16) (98 %) about their
    // centres: nearly every pair deeper than a sliver is decided here by the exact polygon
    // kernels. The margin covers the rounding of the polygon's vertices, so a pair decided
    // here is one the search below would also find deeper than `tol` (it never under-estimates).
    let (ia, ib) = (inscribed(a), inscribed(b));
    if ia.is_some() || ib.is_some() {
        let pa = ia.as_ref().map_or(a, Inscribed::part);
        let pb = ib.as_ref().map_or(b, Inscribed::part);
        let margin =
            INSCRIBED_MARGIN * (ia.as_ref().map_or(0.0, |p| p.size) + ib.as_ref().map_or(0.0, |p| p.size));
        if depth_parts(pa, pb, tol + margin).0 > tol + margin {
            return true;
        }
    }
    depth_ellipse(a, b, tol).0 > tol
}

/// Vertices of [`Inscribed`] polygons.
const INSCRIBED_VERTICES: usize = 16;

/// `cos(pi / 8)` and `sin(pi / 8)`.
const C8: f64 = 0.923_879_532_511_286_7;
const S8: f64 = 0.382_683_432_365_089_8;
/// `1 / sqrt(2)`.
const H8: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// `(cos, sin)` of `2 pi k / 16`, `k = 0..16` (symmetric by construction).
const UNIT_16: [[f64; 2]; INSCRIBED_VERTICES] = [
    [1.0, 0.0],
    [C8, S8],
    [H8, H8],
    [S8, C8],
    [0.0, 1.0],
    [-S8, C8],
    [-H8, H8],
    [-C8, S8],
    [-1.0, 0.0],
    [-C8, -S8],
    [-H8, -H8],
    [-S8, -C8],
    [0.0, -1.0],
    [S8, -C8],
    [H8, -H8],
    [C8, -S8],
];

/// Relative rounding allowance of the inscribed-polygon test (of the ellipse's larger
/// semi-axis; the vertices are exact to a few ulps).
const INSCRIBED_MARGIN: f64 = 1e-12;

/// The convex 16-gon with its vertices on an ellipse at evenly spaced parameter angles (the
/// affine image of the regular 16-gon inscribed in the unit circle, so it contains the
/// ellipse scaled by `cos(pi / 16)` about its centre), CCW with outward normals.
struct Inscribed {
    v: [[f64; 2]; INSCRIBED_VERTICES],
    n: [[f64; 2]; INSCRIBED_VERTICES],
    /// The ellipse's larger semi-axis.
    size: f64,
}

impl Inscribed {
    fn part(&self) -> Part<'_> {
        Part::Poly {
            v: &self.v,
            n: &self.n,
        }
    }
}

/// The inscribed polygon of an ellipse part, `None` for other parts.
fn inscribed(p: Part) -> Option<Inscribed> {
    let Part::Ellipse(e) = p else { return None };
    let ay = [-e.ax[1], e.ax[0]];
    let mut v = [[0.0; 2]; INSCRIBED_VERTICES];
    for (k, q) in UNIT_16.iter().enumerate() {
        let (x, y) = (e.a * q[0], e.b * q[1]);
        v[k] = [e.c[0] + x * e.ax[0] + y * ay[0], e.c[1] + x * e.ax[1] + y * ay[1]];
    }
    let mut n = [[0.0; 2]; INSCRIBED_VERTICES];
    for k in 0..INSCRIBED_VERTICES {
        let d = sub(v[(k + 1) % INSCRIBED_VERTICES], v[k]);
        let l = norm(d);
        n[k] = [d[1] / l, -d[0] / l];
    }
    Some(Inscribed {
        v,
        n,
        size: e.a.max(e.b),
    })
}

/// Shapes inside part `p`: an ellipse's inscribed disc and rectangle, else `p` itself.
fn inner_shapes<'a>(p: Part<'a>) -> (Part<'a>, Option<RectW>) {
    match p {
        Part::Ellipse(e) => (
            Part::Disc {
                c: e.c,
                r: e.a.min(e.b),
            },
            Some(RectW::new(
                e.c,
                e.a * std::f64::consts::FRAC_1_SQRT_2,
                e.b * std::f64::consts::FRAC_1_SQRT_2,
                e.ax[0],
                e.ax[1],
            )),
        ),
        _ => (p, None),
    }
}

/// Brent's minimisation (parabolic steps with golden-section fallback) of `f` on the arc
/// between unit vectors `u0` and `u1` (less than half a turn apart), parametrised by the
/// normalised chord `t in [0, 1]`; `t = 1/2` is the sample between them, with value `fmid`.
/// Stops when the bracket is below `BRENT_TOL` (about 1e-9 rad): near a smooth minimum the
/// value is then exact to rounding; at a kink (polygon edge normal) the candidates cover it.
fn brent(f: &impl Fn([f64; 2]) -> f64, u0: [f64; 2], u1: [f64; 2], fmid: f64) -> (f64, [f64; 2]) {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    let at = |t: f64| {
        let p = [u0[0] + t * (u1[0] - u0[0]), u0[1] + t * (u1[1] - u0[1])];
        let l = norm(p);
        [p[0] / l, p[1] / l]
    };
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let (mut x, mut w, mut v) = (0.5f64, 0.5f64, 0.5f64);
    let (mut fx, mut fw, mut fv) = (fmid, fmid, fmid);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..BRENT_MAX_ITERS {
        let xm = 0.5 * (a + b);
        let tol1 = BRENT_TOL;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // parabola through (v, fv), (w, fw), (x, fx)
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(at(u));
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (fx, at(x))
}

/// Support function of a part, for reference computations in tests.
#[cfg(test)]
pub(crate) fn tests_support(p: &Part, u: [f64; 2]) -> f64 {
    p.support(u)
}
