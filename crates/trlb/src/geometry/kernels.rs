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
        }
    }
    let d = best.sqrt();
    let w = sub(c, q);
    (r - d, [w[0] / d, w[1] / d])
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
/// bound on the gap (negative) otherwise. O(m1 m2).
pub(crate) fn depth_polygon_polygon(
    pv: &[[f64; 2]],
    pn: &[[f64; 2]],
    qv: &[[f64; 2]],
    qn: &[[f64; 2]],
    stop: f64,
) -> (f64, [f64; 2]) {
    let mut best = f64::INFINITY;
    let mut u = [1.0, 0.0];
    for i in 0..pv.len() {
        let n = pn[i];
        let lo = min_projection(qv, n);
        let val = dot(n, pv[i]) - lo;
        if val < best {
            best = val;
            u = n;
            if best <= stop {
                return (best, u);
            }
        }
    }
    for j in 0..qv.len() {
        let m = qn[j];
        let lo = min_projection(pv, m);
        let val = dot(m, qv[j]) - lo;
        if val < best {
            best = val;
            u = neg(m);
            if best <= stop {
                return (best, u);
            }
        }
    }
    (best, u)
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
/// Lowest sampled local minima refined by golden-section search.
const REFINED: usize = 6;
/// Golden-section iterations (bracket shrinks by 0.618 each: 2 x 5.6 deg -> ~1e-9 rad).
const GOLDEN_ITERS: usize = 44;

/// Any pair involving an ellipse: minimises `f(u) = h_A(u) + h_B(-u)` numerically over the
/// circle. Candidates first (centre line, axes of the bounding boxes, polygon edge normals,
/// ellipse axes), then `SAMPLES` equally spaced directions, then golden-section refinement
/// of the lowest sampled local minima. Every evaluated `f` is an upper bound of the true depth,
/// so the result can only over-estimate it (conservative). About 64 + 6 x 44 evaluations.
pub(crate) fn depth_ellipse(a: Part, b: Part, stop: f64) -> (f64, [f64; 2]) {
    let f = |u: [f64; 2]| a.support(u) + b.support(neg(u));
    let mut best = (f64::INFINITY, [1.0, 0.0]);
    let consider = |u: [f64; 2], best: &mut (f64, [f64; 2])| {
        let val = f(u);
        if val < best.0 {
            *best = (val, u);
        }
    };
    let d = sub(b.centre(), a.centre());
    let l = norm(d);
    if l > 0.0 {
        consider([d[0] / l, d[1] / l], &mut best);
        if best.0 <= stop {
            return best;
        }
    }
    for u in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
        consider(u, &mut best);
    }
    if let Some((_, n)) = a.as_poly() {
        for &u in n {
            consider(u, &mut best);
        }
    }
    if let Some((_, n)) = b.as_poly() {
        for &u in n {
            consider(neg(u), &mut best);
        }
    }
    for p in [a, b] {
        if let Part::Ellipse(e) = p {
            let ay = [-e.ax[1], e.ax[0]];
            for u in [e.ax, neg(e.ax), ay, neg(ay)] {
                consider(u, &mut best);
            }
        }
    }
    if best.0 <= stop {
        return best;
    }
    // Dense sampling by exact rotation recurrence (no trig per sample).
    let step = std::f64::consts::TAU / SAMPLES as f64;
    let (cs, sn) = (step.cos(), step.sin());
    let mut us = [[0.0; 2]; SAMPLES];
    let mut vals = [0.0; SAMPLES];
    let mut u = [1.0, 0.0];
    for k in 0..SAMPLES {
        if k % 16 == 0 {
            // re-anchor to avoid drift of the recurrence
            let t = k as f64 * step;
            u = [t.cos(), t.sin()];
        }
        us[k] = u;
        vals[k] = f(u);
        if vals[k] < best.0 {
            best = (vals[k], u);
            if best.0 <= stop {
                return best;
            }
        }
        u = [cs * u[0] - sn * u[1], sn * u[0] + cs * u[1]];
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
        let r = golden(&f, u0, u1);
        if r.0 < best.0 {
            best = r;
            if best.0 <= stop {
                return best;
            }
        }
    }
    best
}

/// Golden-section search of `f` on the arc between unit vectors `u0` and `u1` (less than
/// half a turn apart), parametrised by the normalised chord.
fn golden(f: &impl Fn([f64; 2]) -> f64, u0: [f64; 2], u1: [f64; 2]) -> (f64, [f64; 2]) {
    const G: f64 = 0.618_033_988_749_894_8;
    let at = |t: f64| {
        let p = [u0[0] + t * (u1[0] - u0[0]), u0[1] + t * (u1[1] - u0[1])];
        let l = norm(p);
        [p[0] / l, p[1] / l]
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut x1 = hi - G * (hi - lo);
    let mut x2 = lo + G * (hi - lo);
    let (mut u1v, mut u2v) = (at(x1), at(x2));
    let (mut f1, mut f2) = (f(u1v), f(u2v));
    for _ in 0..GOLDEN_ITERS {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            u2v = u1v;
            x1 = hi - G * (hi - lo);
            u1v = at(x1);
            f1 = f(u1v);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            u1v = u2v;
            x2 = lo + G * (hi - lo);
            u2v = at(x2);
            f2 = f(u2v);
        }
    }
    if f1 <= f2 { (f1, u1v) } else { (f2, u2v) }
}

/// Support function of a part, for reference computations in tests.
#[cfg(test)]
pub(crate) fn tests_support(p: &Part, u: [f64; 2]) -> f64 {
    p.support(u)
}
