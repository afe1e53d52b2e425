//! Where the robot reaches and what it can grasp (ours, issue 29): the planar reach region of
//! the end effector around the robot's base, and the top-down gripper. Plain data with the
//! point tests the planners, the validator and the generator share: a pose is reachable when
//! its reference point (the grasp point) lies in the region within the instance's tolerance.
//!
//! One region per arm: a robot model with several arms (issue 30) is a list of
//! `(base, Reach)` pairs, each tested with the same functions.

/// Draws per reachable sample at most (buffer sampling, the baselines, the generator): the
/// samplers draw inside the reach's bounding box, where a disc reach covers about 79 % of
/// the draws and a quarter disc at a corner as many.
pub(crate) const REACH_TRIES: usize = 16;

/// The end effector's planar reach: the points `(x, y)` at which it can grasp or release.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Reach {
    /// Every point (the default: the robot reaches the whole table).
    #[default]
    Table,
    /// The ring `min <= |p - base| <= max` around the robot's base (`min = 0`: a disc).
    Radius {
        /// Smallest reachable distance from the base (0 or more).
        min: f64,
        /// Largest reachable distance from the base (positive, at least `min`).
        max: f64,
    },
    /// A simple polygon in table coordinates (convex or concave, at least 3 vertices in
    /// order, either orientation), boundary included. It does not move with the base.
    Polygon {
        /// The vertices.
        points: Vec<[f64; 2]>,
    },
}

impl Reach {
    /// True for [`Reach::Table`]: nothing is out of reach.
    pub fn is_table(&self) -> bool {
        matches!(self, Reach::Table)
    }

    /// How far `(x, y)` lies outside the region (0 inside or on its boundary), for a base at
    /// `base`.
    ///
    /// ```
    /// use trlb::execution::Reach;
    /// let ring = Reach::Radius { min: 1.0, max: 3.0 };
    /// assert_eq!(ring.out_by((0.0, 0.0), 2.0, 0.0), 0.0);
    /// assert_eq!(ring.out_by((0.0, 0.0), 0.0, 5.0), 2.0);
    /// assert_eq!(ring.out_by((0.0, 0.0), 0.5, 0.0), 0.5);
    /// let square = Reach::Polygon { points: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]] };
    /// assert_eq!(square.out_by((9.0, 9.0), 1.0, 1.0), 0.0);
    /// assert_eq!(square.out_by((9.0, 9.0), 3.0, 1.0), 1.0);
    /// ```
    pub fn out_by(&self, base: (f64, f64), x: f64, y: f64) -> f64 {
        match self {
            Reach::Table => 0.0,
            Reach::Radius { min, max } => {
                let d = (x - base.0).hypot(y - base.1);
                (min - d).max(d - max).max(0.0)
            }
            Reach::Polygon { points } => {
                if contains(points, x, y) {
                    0.0
                } else {
                    nearest_on_boundary(points, x, y).1
                }
            }
        }
    }

    /// The reachable point nearest to `(x, y)` (the point itself when reachable).
    pub fn project(&self, base: (f64, f64), x: f64, y: f64) -> (f64, f64) {
        match self {
            Reach::Table => (x, y),
            Reach::Radius { min, max } => {
                let (dx, dy) = (x - base.0, y - base.1);
                let d = dx.hypot(dy);
                if d >= *min && d <= *max {
                    return (x, y);
                }
                // At the base itself any direction is nearest: +x.
                let (ux, uy) = if d > 0.0 { (dx / d, dy / d) } else { (1.0, 0.0) };
                let r = d.clamp(*min, *max);
                (base.0 + r * ux, base.1 + r * uy)
            }
            Reach::Polygon { points } => {
                if contains(points, x, y) {
                    (x, y)
                } else {
                    nearest_on_boundary(points, x, y).0
                }
            }
        }
    }

    /// The region's bounding box `[x_lo, x_hi, y_lo, y_hi]`, `None` for [`Reach::Table`].
    pub fn bounds(&self, base: (f64, f64)) -> Option<[f64; 4]> {
        match self {
            Reach::Table => None,
            Reach::Radius { max, .. } => Some([base.0 - max, base.0 + max, base.1 - max, base.1 + max]),
            Reach::Polygon { points } => Some(points.iter().fold(
                [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY],
                |b, p| [b[0].min(p[0]), b[1].max(p[0]), b[2].min(p[1]), b[3].max(p[1])],
            )),
        }
    }
}

/// Even-odd test of `(x, y)` against a simple polygon (boundary points may go either way;
/// callers measure the distance to the boundary for those).
fn contains(points: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    let mut j = points.len() - 1;
    for i in 0..points.len() {
        let (a, b) = (points[i], points[j]);
        if (a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0] {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// The point of the polygon's boundary nearest to `(x, y)`, and its distance.
fn nearest_on_boundary(points: &[[f64; 2]], x: f64, y: f64) -> ((f64, f64), f64) {
    let mut best = ((points[0][0], points[0][1]), f64::INFINITY);
    for (k, a) in points.iter().enumerate() {
        let b = points[(k + 1) % points.len()];
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let l2 = ex * ex + ey * ey;
        let t = if l2 > 0.0 {
            (((x - a[0]) * ex + (y - a[1]) * ey) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = (a[0] + t * ex, a[1] + t * ey);
        let d = (x - q.0).hypot(y - q.1);
        if d < best.1 {
            best = (q, d);
        }
    }
    best
}

/// The top-down gripper: what it can pick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Gripper {
    /// A suction cup: picks any object (the default).
    #[default]
    Suction,
    /// Parallel jaws opening to `opening` (length units): an object whose narrowest width
    /// across (`Shape::narrowest_width`) exceeds it cannot be grasped.
    Parallel {
        /// The largest distance between the jaws.
        opening: f64,
    },
}

impl Gripper {
    /// The kind's name as written in files: `suction` or `parallel`.
    pub fn kind(&self) -> &'static str {
        match self {
            Gripper::Suction => "suction",
            Gripper::Parallel { .. } => "parallel",
        }
    }
}

/// The width of the convex hull of `points` in its narrowest direction (rotating calipers:
/// the narrowest direction is perpendicular to a hull edge).
pub(crate) fn narrowest_width(points: &[[f64; 2]]) -> f64 {
    let hull = convex_hull(points);
    if hull.len() < 3 {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for (k, a) in hull.iter().enumerate() {
        let b = hull[(k + 1) % hull.len()];
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let l = ex.hypot(ey);
        if l == 0.0 {
            continue;
        }
        let far = hull
            .iter()
            .map(|p| ((p[0] - a[0]) * ey - (p[1] - a[1]) * ex).abs() / l)
            .fold(0.0, f64::max);
        best = best.min(far);
    }
    best
}

/// Andrew's monotone chain: the hull's vertices counter-clockwise, collinear ones dropped.
fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross =
        |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_narrowest_width_of_a_polygon_is_across_its_hull() {
        // A 4 x 1 rectangle turned by 30 degrees: width 1 whatever the turn.
        let (s, c) = 0.5f64.sin_cos();
        let rect: Vec<[f64; 2]> = [[-2.0, -0.5], [2.0, -0.5], [2.0, 0.5], [-2.0, 0.5]]
            .iter()
            .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1]])
            .collect();
        assert!((narrowest_width(&rect) - 1.0).abs() < 1e-12);
        // An L of arms 1 wide and 3 long: the gripper closes on its hull, 8 / sqrt(8) across
        // the diagonal, not on one arm.
        let l = [
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ];
        let w = narrowest_width(&l);
        assert!((w - 8.0 / 8f64.sqrt()).abs() < 1e-12, "{w}");
    }

    #[test]
    fn projections_land_in_the_region() {
        let base = (1.0, 1.0);
        let ring = Reach::Radius { min: 0.5, max: 2.0 };
        for &(x, y) in &[(1.0, 1.0), (10.0, -3.0), (1.2, 1.1), (2.0, 2.0)] {
            let (px, py) = ring.project(base, x, y);
            assert!(ring.out_by(base, px, py) < 1e-12, "{x} {y}");
        }
        // A concave U: a point in its notch goes to the nearest arm.
        let points = crate::generate::library_polygon("U").unwrap();
        let b = Reach::Polygon {
            points: points.clone(),
        }
        .bounds(base)
        .unwrap();
        // Moved so that its box starts at the origin and scaled to a 3 x 3 box.
        let k = 3.0 / (b[1] - b[0]);
        let points = points
            .iter()
            .map(|p| [k * (p[0] - b[0]), k * (p[1] - b[2])])
            .collect();
        let u = Reach::Polygon { points };
        assert!(u.out_by(base, 1.5, 2.0) > 0.4);
        let (px, py) = u.project(base, 1.5, 2.0);
        assert!(u.out_by(base, px, py) < 1e-12);
        let ub = u.bounds(base).unwrap();
        assert!(
            ub.iter()
                .zip([0.0, 3.0, 0.0, 3.0])
                .all(|(a, b)| (a - b).abs() < 1e-12),
            "{ub:?}"
        );
        assert!(Reach::Radius { min: 2.0, max: 1.0 }.check().is_err());
        assert!(Gripper::Parallel { opening: 0.0 }.check().is_err());
    }
}
