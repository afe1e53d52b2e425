//! Geometry: the only module that knows shapes. Everything above asks "do these footprints
//! overlap?", "how deep?", "is it inside the workspace?".
//!
//! What it offers:
//! - [`ShapeGeometry::new`] validates a shape and precomputes its convex parts (exact convex
//!   partition for concave polygons), area and bounding radius, once per shape.
//! - [`Footprint::new`] places it at a pose (world frame) with its axis-aligned bounding box.
//! - [`overlap_depth`]: penetration depth (> 0 when interiors intersect; <= 0 otherwise).
//! - [`overlaps`]: bounding-box reject, then `overlap_depth > tol` (one narrow-phase test).
//! - [`push_out`]: minimum translation that moves `b` out of `a` (depth and unit direction).
//! - [`outside_by`]: how far a footprint sticks out of the workspace (<= 0 when inside).
//! - [`all_pairs`], [`cross_pairs`]: broad phase (sort and sweep) + narrow phase, returning the
//!   overlapping pairs and the number of narrow-phase tests made.
//!
//! ## Conventions
//!
//! - Lengths are in the user's unit; the *object frame* has the shape's reference point at the
//!   origin, the *world frame* is the workspace's. A pose places the reference point at `(x, y)`
//!   and turns the shape counter-clockwise by `theta`.
//! - Every footprint is a union of convex *parts* (one for discs, rectangles, ellipses and
//!   convex polygons; an exact convex partition for concave polygons). The depth of two
//!   footprints is the **largest depth over pairs of parts**, where the depth of two convex
//!   parts P, Q is `min over unit u of h_P(u) + h_Q(-u)` (`h` = support function): the length of
//!   the shortest translation separating them. "Overlap" therefore means *some pair of convex
//!   parts overlaps by more than `tol`*.
//! - Exactness: disc/disc, disc/polygon, polygon/polygon depths are exact (up to rounding) when
//!   positive. Pairs involving an ellipse minimise over directions numerically; as every
//!   evaluated direction gives an upper bound, the result can only *over*-estimate the depth
//!   (it may report a touching pair as overlapping by a hair, never miss an overlap). Measured
//!   margin: see [`overlap_depth`].
//! - Negative depths: `-g` means the footprints are at least `g` apart (exact gap for pairs
//!   involving a disc; a lower bound of the gap otherwise).

use std::sync::Arc;

use crate::types::{Pose, Shape, Workspace, display_number};

pub(crate) mod grid;
mod kernels;
mod shape;
mod sweep;
#[cfg(test)]
mod tests;
mod vec;

use kernels::{Ell, Part, RectW, depth_disc_disc, depth_parts};
use shape::Local;
use vec::rot;

pub use crate::tolerance::MIN_SIZE;

/// Convex polygons with at most this many vertices are stored inline in a [`Footprint`]
/// (no heap allocation when placing them).
const SMALL: usize = 8;

/// Axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Lower-left corner.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
}

impl Aabb {
    /// Penetration depth of two boxes along the axes: over `u = +-x, +-y`, the least
    /// `h_self(u) + h_o(-u)`, i.e. `min(self.max - o.min, o.max - self.min)` per axis, the
    /// smaller of the two axes. An upper bound of the depth of anything inside the boxes
    /// (negative = separated by at least that much along an axis).
    ///
    /// Not the length of the intervals' intersection: a narrow box inside a wide one
    /// intersects it over its own width only, yet may be arbitrarily deep inside (a small
    /// object in the middle of a large one).
    #[inline(always)]
    fn overlap(&self, o: &Aabb) -> f64 {
        // Plain comparisons: `f64::min` carries NaN handling we do not need here (every box
        // is finite), and this runs on every test.
        let lt = |a: f64, b: f64| if a < b { a } else { b };
        let x = lt(self.max[0] - o.min[0], o.max[0] - self.min[0]);
        let y = lt(self.max[1] - o.min[1], o.max[1] - self.min[1]);
        lt(x, y)
    }

    fn of_points(v: &[[f64; 2]]) -> Aabb {
        let mut b = Aabb {
            min: [f64::INFINITY; 2],
            max: [f64::NEG_INFINITY; 2],
        };
        for p in v {
            b.min = [b.min[0].min(p[0]), b.min[1].min(p[1])];
            b.max = [b.max[0].max(p[0]), b.max[1].max(p[1])];
        }
        b
    }

    fn around(c: [f64; 2], h: [f64; 2]) -> Aabb {
        Aabb {
            min: [c[0] - h[0], c[1] - h[1]],
            max: [c[0] + h[0], c[1] + h[1]],
        }
    }

    fn shifted(&self, dx: f64, dy: f64) -> Aabb {
        Aabb {
            min: [self.min[0] + dx, self.min[1] + dy],
            max: [self.max[0] + dx, self.max[1] + dy],
        }
    }
}

/// Why a shape is unusable. Vertex and edge numbers count from 0, as the vertices were given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    /// A size (`field`: radius, length, width) is not a positive finite number.
    #[error("{field} must be positive and finite, got {}", display_number(*value))]
    NotPositive {
        /// The size's name.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A size is below [`MIN_SIZE`].
    #[error("{field} {} is below the smallest supported size {}", display_number(*value), display_number(MIN_SIZE))]
    BelowMinSize {
        /// The size's name.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A polygon with fewer than 3 vertices.
    #[error("polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
    /// A polygon vertex with a non-finite coordinate.
    #[error("polygon vertex {index} is not finite: [{}, {}]", point[0], point[1])]
    NonFiniteVertex {
        /// The vertex.
        index: usize,
        /// Its coordinates.
        point: [f64; 2],
    },
    /// A vertex too far from the origin for the kernels' arithmetic (`limit`: the largest
    /// magnitude accepted).
    #[error(
        "coordinates too large to compute with: vertex {index} is [{:e}, {:e}] (at most {limit:e} in magnitude)",
        point[0],
        point[1]
    )]
    CoordinateTooLarge {
        /// The vertex.
        index: usize,
        /// Its coordinates.
        point: [f64; 2],
        /// The largest magnitude accepted.
        limit: f64,
    },
    /// Two consecutive vertices are equal (`j == 0`: the first vertex repeated at the end).
    #[error(
        "polygon vertices {i} and {j} are equal ([{}, {}]){}",
        display_number(point[0]),
        display_number(point[1]),
        if *j == 0 { " (do not repeat the first vertex at the end)" } else { "" }
    )]
    EqualVertices {
        /// The first vertex.
        i: usize,
        /// The next one.
        j: usize,
        /// Their coordinates.
        point: [f64; 2],
    },
    /// The polygon's bounding box is smaller than [`MIN_SIZE`] both ways.
    #[error("polygon extent {} is below the smallest supported size {}", display_number(*.0), display_number(MIN_SIZE))]
    ExtentBelowMinSize(f64),
    /// Every vertex is on one line.
    #[error("polygon has zero area: all vertices are collinear")]
    Collinear,
    /// The outline turns back along itself at `vertex` (its neighbours are `before`, `after`).
    #[error(
        "polygon folds back on itself at vertex {vertex} (edges {before}-{vertex} and {vertex}-{after} overlap)"
    )]
    FoldsBack {
        /// The vertex where it turns back.
        vertex: usize,
        /// The vertex before it.
        before: usize,
        /// The vertex after it.
        after: usize,
    },
    /// Two non-adjacent edges share a point (`how`: they cross, touch, ...).
    #[error("polygon edges {}-{} and {}-{} {how}", edges[0][0], edges[0][1], edges[1][0], edges[1][1])]
    EdgesMeet {
        /// The two edges, as vertex pairs.
        edges: [[usize; 2]; 2],
        /// How they meet.
        how: &'static str,
    },
    /// The (simple) polygon's area is too small to be trusted.
    #[error("polygon has (almost) zero area {0}")]
    TinyArea(f64),
    /// Triangulation lost area (an internal limit of the partition).
    #[error("polygon could not be triangulated ({triangles} triangles of total area {sum} for area {area})")]
    NotTriangulated {
        /// Triangles found.
        triangles: usize,
        /// Their total area.
        sum: f64,
        /// The polygon's area.
        area: f64,
    },
}

/// A shape with its precomputed convex parts, area and bounding radius (object frame).
///
/// Validation rules (see [`ShapeGeometry::new`]) make every accepted shape safe for the
/// kernels: finite, sizes at least [`MIN_SIZE`], polygons simple with positive area.
#[derive(Debug, Clone)]
pub struct ShapeGeometry {
    local: Local,
    /// Polygon outline, CCW, collinear vertices removed; empty for other kinds.
    outline: Vec<[f64; 2]>,
    area: f64,
    radius: f64,
}

impl ShapeGeometry {
    /// Validates `shape` and precomputes its geometry. Once per shape: O(m^2) for an
    /// m-vertex polygon (simplicity check, triangulation and merging).
    ///
    /// Rules: sizes finite, positive and at least [`MIN_SIZE`]; a polygon has at least 3
    /// finite vertices, no two consecutive vertices equal (a closing vertex repeating the first
    /// is rejected too), no edge folding back onto the previous one, positive area, and no two
    /// non-adjacent edges meeting (crossing or touching). Vertices whose edges continue in a
    /// straight line (|sin angle| <= 1e-12) are **removed** silently: they do not change the
    /// region. An ellipse with `length == width` becomes a disc. The error message names the
    /// offending field, vertices or edges (vertex numbers from 0, as given).
    pub fn new(shape: &Shape) -> Result<Self, ShapeError> {
        use shape::check_size;
        let (local, outline, area, radius) = match *shape {
            Shape::Disc { radius } => {
                let r = check_size("radius", radius)?;
                (Local::Disc { r }, Vec::new(), std::f64::consts::PI * r * r, r)
            }
            Shape::Rectangle { length, width } => {
                let (l, w) = (check_size("length", length)?, check_size("width", width)?);
                let (hx, hy) = (l / 2.0, w / 2.0);
                (Local::Rect { hx, hy }, Vec::new(), l * w, hx.hypot(hy))
            }
            Shape::Ellipse { length, width } => {
                let (l, w) = (check_size("length", length)?, check_size("width", width)?);
                let (a, b) = (l / 2.0, w / 2.0);
                let local = if a == b {
                    Local::Disc { r: a }
                } else {
                    Local::Ellipse { a, b }
                };
                (local, Vec::new(), std::f64::consts::PI * a * b, a.max(b))
            }
            Shape::Polygon { ref points } => {
                let g = shape::polygon(points)?;
                let radius = g.outline.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
                (g.local, g.outline, g.area, radius)
            }
        };
        Ok(ShapeGeometry {
            local,
            outline,
            area,
            radius,
        })
    }

    /// Footprint area (exact: `pi r^2`, `l w`, `pi a b`, shoelace).
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Largest distance from the reference point to the footprint.
    pub fn bounding_radius(&self) -> f64 {
        self.radius
    }

    /// A polygon's convex parts in the object's frame, each counter-clockwise: the polygon
    /// itself when convex, the exact partition the kernels use when concave (their union is
    /// the polygon, their interiors disjoint). Empty for discs, rectangles and ellipses,
    /// which are not polygons. For exporters (the MuJoCo scene: one convex geom per part).
    pub fn convex_parts(&self) -> Vec<Vec<[f64; 2]>> {
        match &self.local {
            Local::Convex { v, .. } => vec![v.clone()],
            Local::Concave { v, parts, .. } => parts
                .iter()
                .map(|&(a, b)| v[a as usize..b as usize].to_vec())
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Number of convex parts (1 unless the shape is a concave polygon).
    pub fn num_parts(&self) -> usize {
        match &self.local {
            Local::Concave { parts, .. } => parts.len(),
            _ => 1,
        }
    }

    /// Exact extents `[min_x, max_x, min_y, max_y]` of the shape turned by `theta`, relative to
    /// the reference point: a pose `(x, y, theta)` is inside `[0, W] x [0, H]` iff
    /// `-min_x <= x <= W - max_x` and `-min_y <= y <= H - max_y`. O(1), O(m) for polygons.
    pub fn extents(&self, theta: f64) -> [f64; 4] {
        let (s, c) = theta.sin_cos();
        let sym = |h: [f64; 2]| [-h[0], h[0], -h[1], h[1]];
        match &self.local {
            Local::Disc { r } => [-r, *r, -r, *r],
            Local::Rect { hx, hy } => sym(RectW::new([0.0; 2], *hx, *hy, c, s).half_extents()),
            Local::Ellipse { a, b } => sym(Ell::new([0.0; 2], *a, *b, c, s).half_extents()),
            Local::Convex { .. } | Local::Concave { .. } => {
                let mut e = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
                for &p in &self.outline {
                    let q = rot(p, c, s);
                    e = [e[0].min(q[0]), e[1].max(q[0]), e[2].min(q[1]), e[3].max(q[1])];
                }
                e
            }
        }
    }
}

/// World-frame body of a footprint.
#[derive(Debug, Clone)]
enum Body {
    Disc {
        c: [f64; 2],
        r: f64,
    },
    Ellipse(Ell),
    Rect(RectW),
    /// Convex polygon with at most [`SMALL`] vertices, inline.
    Small {
        len: u8,
        v: [[f64; 2]; SMALL],
        n: [[f64; 2]; SMALL],
    },
    /// Larger convex polygon.
    Poly {
        v: Vec<[f64; 2]>,
        n: Vec<[f64; 2]>,
    },
    /// Concave polygon: convex parts (ranges into `v`/`n`) with their boxes.
    Multi {
        v: Vec<[f64; 2]>,
        n: Vec<[f64; 2]>,
        parts: Arc<[(u32, u32)]>,
        boxes: Vec<Aabb>,
    },
}

/// A shape placed at a pose, in the world frame: its convex parts and bounding box.
///
/// Cheap to build: no heap allocation for discs, ellipses, rectangles and convex polygons of
/// up to 8 vertices; concave polygons allocate three vectors.
#[derive(Debug, Clone)]
pub struct Footprint {
    aabb: Aabb,
    body: Body,
}

impl Footprint {
    /// Places `geometry` at `pose`. O(m) for m vertices, O(1) otherwise.
    pub fn new(geometry: &ShapeGeometry, pose: Pose) -> Self {
        let (s, c) = pose.theta.sin_cos();
        let t = [pose.x, pose.y];
        let place = |p: [f64; 2]| {
            let q = rot(p, c, s);
            [q[0] + t[0], q[1] + t[1]]
        };
        match &geometry.local {
            Local::Disc { r } => Footprint {
                aabb: Aabb::around(t, [*r, *r]),
                body: Body::Disc { c: t, r: *r },
            },
            Local::Ellipse { a, b } => {
                let e = Ell::new(t, *a, *b, c, s);
                Footprint {
                    aabb: Aabb::around(t, e.half_extents()),
                    body: Body::Ellipse(e),
                }
            }
            Local::Rect { hx, hy } => {
                let r = RectW::new(t, *hx, *hy, c, s);
                Footprint {
                    aabb: Aabb::around(t, r.half_extents()),
                    body: Body::Rect(r),
                }
            }
            Local::Convex { v, n } if v.len() <= SMALL => {
                let mut sv = [[0.0; 2]; SMALL];
                let mut sn = [[0.0; 2]; SMALL];
                for i in 0..v.len() {
                    sv[i] = place(v[i]);
                    sn[i] = rot(n[i], c, s);
                }
                Footprint {
                    aabb: Aabb::of_points(&sv[..v.len()]),
                    body: Body::Small {
                        len: v.len() as u8,
                        v: sv,
                        n: sn,
                    },
                }
            }
            Local::Convex { v, n } => {
                let v: Vec<_> = v.iter().map(|&p| place(p)).collect();
                Footprint {
                    aabb: Aabb::of_points(&v),
                    body: Body::Poly {
                        v,
                        n: n.iter().map(|&p| rot(p, c, s)).collect(),
                    },
                }
            }
            Local::Concave { v, n, parts } => {
                let v: Vec<_> = v.iter().map(|&p| place(p)).collect();
                let boxes: Vec<Aabb> = parts
                    .iter()
                    .map(|&(a, b)| Aabb::of_points(&v[a as usize..b as usize]))
                    .collect();
                let aabb = boxes.iter().fold(boxes[0], |acc, b| Aabb {
                    min: [acc.min[0].min(b.min[0]), acc.min[1].min(b.min[1])],
                    max: [acc.max[0].max(b.max[0]), acc.max[1].max(b.max[1])],
                });
                Footprint {
                    aabb,
                    body: Body::Multi {
                        v,
                        n: n.iter().map(|&p| rot(p, c, s)).collect(),
                        parts: parts.clone(),
                        boxes,
                    },
                }
            }
        }
    }

    /// Exact (tight) axis-aligned bounding box, world frame.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// The same footprint moved by `(dx, dy)`. No allocation except for concave polygons
    /// (which clone their vertex lists). O(m).
    pub fn translated(&self, dx: f64, dy: f64) -> Footprint {
        let sh = |p: [f64; 2]| [p[0] + dx, p[1] + dy];
        let body = match &self.body {
            Body::Disc { c, r } => Body::Disc { c: sh(*c), r: *r },
            Body::Ellipse(e) => Body::Ellipse(Ell { c: sh(e.c), ..*e }),
            Body::Rect(r) => Body::Rect(RectW {
                c: sh(r.c),
                v: r.v.map(sh),
                ..*r
            }),
            Body::Small { len, v, n } => Body::Small {
                len: *len,
                v: v.map(sh),
                n: *n,
            },
            Body::Poly { v, n } => Body::Poly {
                v: v.iter().map(|&p| sh(p)).collect(),
                n: n.clone(),
            },
            Body::Multi { v, n, parts, boxes } => Body::Multi {
                v: v.iter().map(|&p| sh(p)).collect(),
                n: n.clone(),
                parts: parts.clone(),
                boxes: boxes.iter().map(|b| b.shifted(dx, dy)).collect(),
            },
        };
        Footprint {
            aabb: self.aabb.shifted(dx, dy),
            body,
        }
    }

    /// The single convex part, or `None` for multi-part footprints.
    #[inline(always)]
    fn single(&self) -> Option<Part<'_>> {
        Some(match &self.body {
            Body::Disc { c, r } => Part::Disc { c: *c, r: *r },
            Body::Ellipse(e) => Part::Ellipse(e),
            Body::Rect(r) => Part::Rect(r),
            Body::Small { len, v, n } => Part::Poly {
                v: &v[..*len as usize],
                n: &n[..*len as usize],
            },
            Body::Poly { v, n } => Part::Poly { v, n },
            Body::Multi { .. } => return None,
        })
    }

    /// Number of parts and access to part `i` with its box.
    fn part(&self, i: usize) -> (Part<'_>, Aabb) {
        match &self.body {
            Body::Multi { v, n, parts, boxes } => {
                let (a, b) = (parts[i].0 as usize, parts[i].1 as usize);
                (
                    Part::Poly {
                        v: &v[a..b],
                        n: &n[a..b],
                    },
                    boxes[i],
                )
            }
            _ => (self.single().expect("single part"), self.aabb),
        }
    }

    fn num_parts(&self) -> usize {
        match &self.body {
            Body::Multi { parts, .. } => parts.len(),
            _ => 1,
        }
    }
}

/// Depth and direction (from `a` to `b`) of the deepest part pair. `stop`: the caller does not
/// care about values `<= stop` (allows early exits). Part pairs whose boxes prove them no
/// deeper than the current best are skipped; their box bound stands in for their value, which
/// keeps the result an upper bound of the true depth.
/// `enough`: return as soon as some pair is deeper than this (the caller only asks whether the
/// depth exceeds it).
fn depth_dir(a: &Footprint, b: &Footprint, stop: f64, enough: f64) -> (f64, [f64; 2]) {
    if let (Some(pa), Some(pb)) = (a.single(), b.single()) {
        return depth_parts(pa, pb, stop);
    }
    let mut best = (f64::NEG_INFINITY, [1.0, 0.0]);
    for i in 0..a.num_parts() {
        let (pa, ba) = a.part(i);
        for j in 0..b.num_parts() {
            let (pb, bb) = b.part(j);
            let bound = ba.overlap(&bb);
            if bound <= best.0.max(stop) {
                if bound > best.0 {
                    best.0 = bound;
                }
                continue;
            }
            let r = depth_parts(pa, pb, best.0.max(stop));
            if r.0 > best.0 {
                best = r;
                if best.0 > enough {
                    return best;
                }
            }
        }
    }
    best
}

/// Penetration depth of two footprints, in length units: the largest, over pairs of convex
/// parts, of the length of the shortest translation separating the pair (> 0 overlap,
/// <= 0 apart or touching; a negative value `-g` means they are at least `g` apart).
///
/// Exact for discs, rectangles and polygons. With an ellipse the minimising direction is found
/// numerically (64 sampled directions plus candidates, Brent refinement; 64 more adapted to
/// an ellipse longer than 4:1), so the value can only over-estimate the depth. Measured
/// over-estimate: at most 4e-16 x size on 300 random
/// pairs (ellipses up to 120:1, against discs, rectangles and ellipses) compared with a
/// 2^18-direction brute-force reference; the tests fail above 1e-9 x size. Cost (2-core VM):
/// ~6 ns discs, ~8-14 ns disc/rectangle and rectangle pairs, 50-200 ns small polygons and
/// concave pairs, ~1.7 us for an ellipse in near-tangent contact (the full search).
pub fn overlap_depth(a: &Footprint, b: &Footprint) -> f64 {
    depth_dir(a, b, f64::NEG_INFINITY, f64::INFINITY).0
}

/// True when the interiors of `a` and `b` intersect by more than `tol` (see [`overlap_depth`]).
///
/// The boxes are tested first: a depth above `tol` needs the boxes' penetration along both
/// axes above `tol` (the axis directions are among those minimised over), so this reject is
/// exact, not a heuristic.
/// Pairs with an ellipse are first decided by inclusion (its bounding rectangle contains it,
/// its inscribed disc and rectangle lie inside it); only undecided pairs run the numerical
/// search. One call = one narrow-phase test.
#[inline]
pub fn overlaps(a: &Footprint, b: &Footprint, tol: f64) -> bool {
    if a.aabb.overlap(&b.aabb) <= tol {
        return false;
    }
    // Fast paths for the common kinds, skipping the generic part dispatch.
    match (&a.body, &b.body) {
        (Body::Disc { c: ca, r: ra }, Body::Disc { c: cb, r: rb }) => {
            // r1 + r2 - d > tol  <=>  s > 0 and s^2 > d^2, without a square root.
            let s = ra + rb - tol;
            let (dx, dy) = (cb[0] - ca[0], cb[1] - ca[1]);
            s > 0.0 && s * s > dx * dx + dy * dy
        }
        (Body::Rect(ra), Body::Rect(rb)) => kernels::depth_rect_rect(ra, rb, tol).0 > tol,
        (Body::Disc { c, r }, Body::Rect(rr)) | (Body::Rect(rr), Body::Disc { c, r }) => {
            kernels::depth_disc_rect(*c, *r, rr).0 > tol
        }
        (Body::Multi { .. }, Body::Ellipse(_)) | (Body::Ellipse(_), Body::Multi { .. }) => {
            parts_overlap(a, b, tol)
        }
        _ => match (a.single(), b.single()) {
            (Some(pa), Some(pb)) if pa.is_ellipse() || pb.is_ellipse() => {
                kernels::ellipse_overlaps(pa, pb, tol)
            }
            _ => depth_dir(a, b, tol, tol).0 > tol,
        },
    }
}

/// [`overlaps`] of a concave polygon and an ellipse: some pair of convex parts whose boxes
/// allow a depth above `tol` overlaps by more than `tol`, each pair with the ellipse decided
/// by [`kernels::ellipse_overlaps`] (inclusion first) as a single part would be, instead of
/// the numerical search `depth_dir` runs for every such pair (the most expensive tests of
/// buffer sampling on mixed tables). The pairs skipped are those `depth_dir` skips.
fn parts_overlap(a: &Footprint, b: &Footprint, tol: f64) -> bool {
    (0..a.num_parts()).any(|i| {
        let (pa, ba) = a.part(i);
        (0..b.num_parts()).any(|j| {
            let (pb, bb) = b.part(j);
            ba.overlap(&bb) > tol && kernels::ellipse_overlaps(pa, pb, tol)
        })
    })
}

/// Minimum translation moving `b` out of `a`: `Some((depth, u))` when they overlap
/// (depth > 0), where `u` is the unit direction (from `a` towards `b`) along which translating
/// `b` by `depth` separates the pair of convex parts that overlap most. Other part pairs may
/// still overlap after the move (concave shapes): iterate.
pub fn push_out(a: &Footprint, b: &Footprint) -> Option<(f64, [f64; 2])> {
    let (d, u) = match (&a.body, &b.body) {
        (Body::Disc { c: ca, r: ra }, Body::Disc { c: cb, r: rb }) => depth_disc_disc(*ca, *ra, *cb, *rb),
        _ => depth_dir(a, b, 0.0, f64::INFINITY),
    };
    (d > 0.0).then_some((d, u))
}

/// A cheap stand-in for [`push_out`], for heuristics that re-test what they find with
/// [`overlaps`] (buffer sampling's slides): an ellipse stands in as its bounding rectangle,
/// so no numerical search runs (on mixed tables that search was nearly half of a slide's
/// time) and the push may overshoot contact by at most the gap between the two; other
/// shapes are pushed exactly as by [`push_out`]. `Some` whenever `a` and `b` overlap.
pub fn push_estimate(a: &Footprint, b: &Footprint) -> Option<(f64, [f64; 2])> {
    match (a.bounding_rect(), b.bounding_rect()) {
        (None, None) => push_out(a, b),
        (ra, rb) => push_out(ra.as_ref().unwrap_or(a), rb.as_ref().unwrap_or(b)),
    }
}

impl Footprint {
    /// An ellipse's bounding rectangle along its own axes, as a footprint; `None` for other
    /// shapes.
    fn bounding_rect(&self) -> Option<Footprint> {
        let Body::Ellipse(e) = &self.body else {
            return None;
        };
        let r = RectW::new(e.c, e.a, e.b, e.ax[0], e.ax[1]);
        Some(Footprint {
            aabb: Aabb::of_points(&r.v),
            body: Body::Rect(r),
        })
    }
}

/// How far `f` sticks out of the workspace `[0, W] x [0, H]`: the largest excursion of the
/// footprint beyond any of the four sides (<= 0 when inside; `-m` = margin `m` to the nearest
/// side). Exact for every shape (the bounding box is tight). O(1).
pub fn outside_by(f: &Footprint, ws: &Workspace) -> f64 {
    let b = &f.aabb;
    (-b.min[0])
        .max(-b.min[1])
        .max(b.max[0] - ws.width)
        .max(b.max[1] - ws.height)
}

/// All overlapping pairs `(i, j)`, `i < j`, sorted, and the number of narrow-phase tests made.
///
/// Sort and sweep on the boxes' x intervals: O(n log n + k) for k pairs whose boxes overlap by
/// more than `tol` along both x and y; only those k are tested narrowly (k <= n(n-1)/2).
pub fn all_pairs(fs: &[Footprint], tol: f64) -> (Vec<(usize, usize)>, u64) {
    // Compact copies of the boxes: the sweep then never touches the (large) footprints.
    let mut order: Vec<(Aabb, usize)> = fs.iter().enumerate().map(|(i, f)| (f.aabb, i)).collect();
    order.sort_unstable_by(|p, q| p.0.min[0].total_cmp(&q.0.min[0]));
    let mut out = Vec::new();
    let mut tests = 0u64;
    for (k, &(bi, i)) in order.iter().enumerate() {
        let reach = bi.max[0] - tol;
        for &(bj, j) in &order[k + 1..] {
            // Sorted by min x: once min x passes max_x(i) - tol, no later box overlaps enough.
            if bj.min[0] >= reach {
                break;
            }
            if bi.overlap(&bj) <= tol {
                continue;
            }
            tests += 1;
            if overlaps(&fs[i], &fs[j], tol) {
                out.push((i.min(j), i.max(j)));
            }
        }
    }
    out.sort_unstable();
    (out, tests)
}

/// All overlapping pairs `(i in a, j in b)`, sorted, and the number of narrow-phase tests made.
///
/// One sort and sweep over both lists together; only cross pairs whose boxes overlap by more
/// than `tol` are tested narrowly. O((n + m) log(n + m) + sweep candidates).
pub fn cross_pairs(a: &[Footprint], b: &[Footprint], tol: f64) -> (Vec<(usize, usize)>, u64) {
    // (box, from b?, index), sorted by min x.
    let mut order: Vec<(Aabb, bool, usize)> = a
        .iter()
        .enumerate()
        .map(|(i, f)| (f.aabb, false, i))
        .chain(b.iter().enumerate().map(|(j, f)| (f.aabb, true, j)))
        .collect();
    order.sort_unstable_by(|p, q| p.0.min[0].total_cmp(&q.0.min[0]));
    let mut out = Vec::new();
    let mut tests = 0u64;
    for (k, &(bi, s, i)) in order.iter().enumerate() {
        let reach = bi.max[0] - tol;
        for &(bj, t, j) in &order[k + 1..] {
            if bj.min[0] >= reach {
                break;
            }
            if s == t || bi.overlap(&bj) <= tol {
                continue;
            }
            tests += 1;
            let (ia, jb) = if s { (j, i) } else { (i, j) };
            if overlaps(&a[ia], &b[jb], tol) {
                out.push((ia, jb));
            }
        }
    }
    out.sort_unstable();
    (out, tests)
}
