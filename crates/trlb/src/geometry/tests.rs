//! Geometry tests: small data-driven cases, then property tests against parry2d as oracle.

use std::f64::consts::{FRAC_PI_4, PI, TAU};

use proptest::prelude::*;

use super::*;

const TOL: f64 = 1e-7;

fn geo(s: Shape) -> ShapeGeometry {
    ShapeGeometry::new(&s).expect("valid shape")
}
fn fp(s: &Shape, x: f64, y: f64, t: f64) -> Footprint {
    Footprint::new(&geo(s.clone()), Pose::new(x, y, t))
}
fn disc(r: f64) -> Shape {
    Shape::Disc { radius: r }
}
fn rect(l: f64, w: f64) -> Shape {
    Shape::Rectangle { length: l, width: w }
}
fn ellipse(l: f64, w: f64) -> Shape {
    Shape::Ellipse { length: l, width: w }
}
fn poly(p: &[[f64; 2]]) -> Shape {
    Shape::Polygon { points: p.to_vec() }
}
/// U shape, 6 wide and 6 tall, notch 2 wide from x=-1..1, y=-1..3 (opening at the top).
fn u_shape() -> Shape {
    poly(&[
        [-3.0, -3.0],
        [3.0, -3.0],
        [3.0, 3.0],
        [1.0, 3.0],
        [1.0, -1.0],
        [-1.0, -1.0],
        [-1.0, 3.0],
        [-3.0, 3.0],
    ])
}
fn err(s: Shape) -> String {
    ShapeGeometry::new(&s).expect_err("must be rejected").to_string()
}

// ---------------------------------------------------------------- small cases

#[test]
fn touching_discs_do_not_overlap() {
    let a = fp(&disc(1.0), 0.0, 0.0, 0.0);
    let b = fp(&disc(1.0), 2.0, 0.0, 0.0);
    assert!(overlap_depth(&a, &b).abs() < 1e-15);
    assert!(!overlaps(&a, &b, TOL));
    assert!(push_out(&a, &b).is_none());
}

#[test]
fn discs_overlapping_by_multiples_of_tol() {
    let a = fp(&disc(1.0), 0.0, 0.0, 0.0);
    let b = fp(&disc(1.0), 2.0 - 2.0 * TOL, 0.0, 0.0);
    assert!(overlaps(&a, &b, TOL));
    assert!((overlap_depth(&a, &b) - 2.0 * TOL).abs() < 1e-14);
    let c = fp(&disc(1.0), 2.0 - 0.5 * TOL, 0.0, 0.0);
    assert!(!overlaps(&a, &c, TOL));
    let (d, u) = push_out(&a, &b).unwrap();
    assert!((d - 2.0 * TOL).abs() < 1e-14 && (u[0] - 1.0).abs() < 1e-12);
}

#[test]
fn rectangles_rotated_45() {
    // A unit square turned 45 deg has half-diagonal sqrt(2)/2 along x.
    let h = 0.5f64.sqrt();
    let a = fp(&rect(1.0, 1.0), 0.0, 0.0, FRAC_PI_4);
    let b = fp(&rect(1.0, 1.0), 2.0 * h + 1e-6, 0.0, FRAC_PI_4);
    assert!(!overlaps(&a, &b, TOL));
    let c = fp(&rect(1.0, 1.0), 2.0 * h - 0.01, 0.0, FRAC_PI_4);
    assert!(overlaps(&a, &c, TOL));
    // Shortest way out is along the diagonal edge normal: 0.01 * cos 45.
    assert!((overlap_depth(&a, &c) - 0.01 * h).abs() < 1e-12);
    // Axis-aligned square against the diamond: tip at h+0.5 from centre.
    let d = fp(&rect(1.0, 1.0), 0.5 + h + 1e-6, 0.0, 0.0);
    assert!(!overlaps(&a, &d, TOL));
    let e = fp(&rect(1.0, 1.0), 0.5 + h - 1e-3, 0.0, 0.0);
    assert!((overlap_depth(&a, &e) - 1e-3).abs() < 1e-12);
    let (dd, u) = push_out(&a, &e).unwrap();
    assert!((dd - 1e-3).abs() < 1e-12 && (u[0] - 1.0).abs() < 1e-12);
}

#[test]
fn u_shape_notch_and_arm() {
    let g = geo(u_shape());
    assert!(g.num_parts() >= 3, "U needs at least 3 convex parts");
    assert!((g.area() - (36.0 - 8.0)).abs() < 1e-12);
    let u = Footprint::new(&g, Pose::new(10.0, 10.0, 0.0));
    // Disc of radius 0.5 in the notch centre: 0.5 clear of both arms, 1.5 above the floor.
    let inside = fp(&disc(0.5), 10.0, 11.0, 0.0);
    assert!(!overlaps(&u, &inside, TOL));
    assert!(!overlaps(&inside, &u, TOL));
    assert!(overlap_depth(&u, &inside) < -0.4);
    // "1 unit clear": radius 0.0 impossible; use a thin disc radius 0.5 and a 4-wide notch.
    let wide = poly(&[
        [-5.0, -3.0],
        [5.0, -3.0],
        [5.0, 3.0],
        [2.0, 3.0],
        [2.0, -1.0],
        [-2.0, -1.0],
        [-2.0, 3.0],
        [-5.0, 3.0],
    ]);
    let w = fp(&wide, 0.0, 0.0, 0.0);
    let d = fp(&disc(1.0), 0.0, 1.0, 0.0); // 1 unit clear of both arms and the floor
    assert!(!overlaps(&w, &d, TOL));
    assert!((overlap_depth(&w, &d) + 1.0).abs() < 1e-12);
    // Pushed into the right arm by 0.25.
    let d2 = fp(&disc(1.0), 1.25, 1.0, 0.0);
    assert!(overlaps(&w, &d2, TOL));
    assert!((overlap_depth(&w, &d2) - 0.25).abs() < 1e-12);
    let (dd, dir) = push_out(&w, &d2).unwrap();
    assert!((dd - 0.25).abs() < 1e-12 && (dir[0] + 1.0).abs() < 1e-12);
}

/// Found by the `geometry_overlap` fuzz target: a footprint narrower than `tol` deep inside a
/// large one was rejected by the box test, which used the boxes' intersection length (here
/// the small box's own width) instead of their penetration along the axes.
#[test]
fn narrow_footprint_deep_inside_a_large_one() {
    let big = fp(&rect(12274.56, 12274.56), 0.0, 0.0, 0.0);
    let w = 2.0e-5;
    let tiny = fp(&poly(&[[w, 0.0], [0.0, w], [-w, 0.0], [0.0, -w]]), 0.0, 0.0, 0.0);
    let tol = 1e-3;
    assert!(overlap_depth(&big, &tiny) > 6000.0);
    assert!(overlaps(&big, &tiny, tol) && overlaps(&tiny, &big, tol));
    assert_eq!(all_pairs(&[big.clone(), tiny.clone()], tol).0, vec![(0, 1)]);
    assert_eq!(
        cross_pairs(std::slice::from_ref(&tiny), std::slice::from_ref(&big), tol).0,
        vec![(0, 0)]
    );
    // A concave footprint (several parts) around it, and a part narrower than `tol`.
    let ring = fp(&u_shape(), 0.0, 0.0, 0.0);
    let inside_arm = fp(&poly(&[[w, 0.0], [0.0, w], [-w, 0.0], [0.0, -w]]), -2.0, 1.0, 0.0);
    assert!((overlap_depth(&ring, &inside_arm) - (1.0 + w)).abs() < 1e-12);
    assert!(overlaps(&ring, &inside_arm, tol));
    // Part pairs skipped by their box bound: a T whose thin stem (1 wide, its own part) is
    // 45 deep in a square while its head enters only 5; the depth is the stem's.
    let square = fp(&rect(100.0, 100.0), 50.0, 50.0, 0.0);
    let tee = poly(&[
        [40.0, 110.0],
        [40.0, 95.0],
        [49.5, 95.0],
        [49.5, 50.0],
        [50.5, 50.0],
        [50.5, 95.0],
        [60.0, 95.0],
        [60.0, 110.0],
    ]);
    let t = fp(&tee, 0.0, 0.0, 0.0);
    let d = overlap_depth(&square, &t);
    assert!(d >= 49.5 - 1e-9, "depth {d}");
    assert!((overlap_depth(&t, &square) - d).abs() < 1e-9);
}

/// Found by the `geometry_overlap` fuzz target: the calipers walk of the separating-axis test
/// stopped at a tiny edge whose two vertices had collapsed into one when placed far from the
/// origin (rounding), and reported a gap 0.7 % too large (and would under-report depths alike).
#[test]
fn calipers_walk_through_collapsed_tiny_edges() {
    let s = 1.0017231074678117e-3;
    let mut points: Vec<[f64; 2]> = (0..71)
        .map(|i| {
            let t = TAU * i as f64 / 71.0;
            [s * t.cos(), 4.4586e-6 * t.sin()]
        })
        .collect();
    // A vertex 1e-13 of an edge after vertex 25, slightly off the edge (kept: not collinear).
    let (a, b) = (points[25], points[26]);
    let e = [1e-13 * (b[0] - a[0]), 1e-13 * (b[1] - a[1])];
    let (sn, cs) = 0.5f64.sin_cos();
    points.insert(26, [a[0] + cs * e[0] - sn * e[1], a[1] + sn * e[0] + cs * e[1]]);
    let shape = poly(&points);
    let (ta, tb) = (-12.212015645329863, 0.0);
    let (dx, dy) = (5.22528487e-4, 1.22981e-3);
    for (x, y) in [(0.0, 0.0), (-5502.555886167696, -7834.1344319829095)] {
        let fa = fp(&shape, x, y, ta);
        let fb = fp(&shape, x + dx, y + dy, tb);
        for d in [overlap_depth(&fa, &fb), overlap_depth(&fb, &fa)] {
            // Exact gap (segment distances) 8.7817e-4; a lower bound may be smaller.
            assert!(d < 0.0 && -d <= 8.7818e-4, "claimed gap {} at ({x}, {y})", -d);
        }
        // Overlapping: b moved onto a; the depth must not depend on where the pair is.
        let fc = fp(&shape, x + 1e-5, y + 2e-7, ta + 0.01);
        let near = overlap_depth(&fp(&shape, 0.0, 0.0, ta), &fp(&shape, 1e-5, 2e-7, ta + 0.01));
        let here = overlap_depth(&fa, &fc);
        assert!(
            (here - near).abs() < 1e-12,
            "depth {here} at ({x}, {y}), {near} near the origin"
        );
    }
}

/// Found by the `geometry_overlap` fuzz target: a disc centred (after rounding) exactly on the
/// boundary of a polygon part got the direction 0/0 = NaN from `push_out`.
#[test]
fn disc_centred_on_a_polygon_boundary_has_a_direction() {
    let star = poly(&[
        [-0.0022985982288331996, 0.0013298157033401013],
        [-0.0004157970018967789, 0.0007216587943966361],
        [2.3550670274000202e-6, 0.0026555523109335175],
        [0.00041707634786354765, 0.0007209201636583355],
        [0.0023009532958605996, 0.001325736607593414],
        [0.0015669133228104683, 0.0006624989884275516],
        [0.0008328733497603274, -7.386307383005727e-7],
        [0.0022985982288331983, -0.001329815703340103],
        [0.0004157970018967796, -0.0007216587943966357],
        [-2.355067027399695e-6, -0.0026555523109335175],
        [-0.00041707634786354906, -0.0007209201636583347],
        [-0.0023009532958605996, -0.0013257366075934138],
        [-0.05169771087471406, 4.584792917534624e-5],
    ]);
    let (x, y) = (-1631.6472114137487, 8576.333257038223);
    let a = fp(&star, x, y, std::f64::consts::FRAC_PI_2);
    let r = 0.0091096681342228;
    let b = fp(&disc(r), x, y, 0.0);
    let (d, u) = push_out(&a, &b).expect("overlap");
    assert!(u[0].is_finite() && u[1].is_finite(), "direction {u:?}");
    assert!((u[0].hypot(u[1]) - 1.0).abs() < 1e-12, "direction {u:?}");
    assert!((d - overlap_depth(&a, &b)).abs() < 1e-15);
}

/// Found by the `geometry_overlap` fuzz target: a valid sliver (0.047 long, ~2e-9 thick, away
/// from its reference point) was rejected as "could not be triangulated": the shoelace area
/// on absolute coordinates was off by 3e-9 of itself, more than the check allowed.
#[test]
fn thin_sliver_away_from_the_origin_is_accepted() {
    let points = [
        [-0.04767846263943458, -0.09531723606665818],
        [-0.047659082210030845, -0.09531723723163503],
        [-0.0476636459122573, -0.09531723772314524],
        [-0.047668186312434406, -0.09531723839673749],
        [-0.000244881379330264, -0.09531723934712955],
    ];
    let g = ShapeGeometry::new(&poly(&points)).expect("a valid sliver");
    assert!(g.num_parts() >= 2);
    // Exact area (rational arithmetic): 5.522897563317208e-11.
    assert!(
        (g.area() - 5.522897563317208e-11).abs() < 1e-24,
        "area {}",
        g.area()
    );
}

/// Found by the `geometry_overlap` fuzz target: a disc centred within rounding of a polygon
/// edge (here: on it, the polygon turned by -2 pi) got its `push_out` direction from the
/// rounding noise of centre minus nearest point, 45 degrees off the edge normal: moving by the
/// depth along it left the pair 2.8 deep.
#[test]
fn disc_centred_within_rounding_of_an_edge_is_pushed_along_its_normal() {
    let tri = poly(&[
        [2.0, 2.0],
        [-2.0, -2.0],
        [-3.990524629937759, -3.990524629937759],
        [-8.0, 2.0],
    ]);
    for theta in [-TAU, 0.0, TAU, 1e-15] {
        let a = fp(&disc(2914.3765422596002), 0.0, 0.0, 0.0);
        let b = fp(&tri, 0.0, 0.0, theta);
        let (d, u) = push_out(&a, &b).expect("overlap");
        let s = d + 1e-9;
        let after = overlap_depth(&a, &b.translated(s * u[0], s * u[1]));
        assert!(
            after <= 0.0,
            "theta {theta}: push_out ({d}, {u:?}) leaves depth {after}"
        );
    }
}

/// Found by the `geometry_overlap` fuzz target: a thin ellipse (62:1) on a rectangle's centre.
/// Near its minor-axis direction an ellipse's support changes on a scale of b/a radians, finer
/// than the 64 uniform samples; the minimum (8.9 degrees from the rectangle's normal) was
/// missed and the depth over-estimated by 0.024.
#[test]
fn thin_ellipse_minimum_between_uniform_samples() {
    let (x, y) = (-4287.02220187686, -8115.815976195926);
    let r = fp(
        &rect(658.6839094601916, 152.79719085266385),
        x,
        y,
        0.20574831264526416,
    );
    let e = fp(&ellipse(658.5219284608737, 10.54634977519686), x, y, -TAU);
    // min over directions of h_R(u) + h_E(-u), golden-section search: 143.83940014224822.
    for d in [overlap_depth(&r, &e), overlap_depth(&e, &r)] {
        assert!(d >= 143.83940014224822 - 1e-9, "below the true depth: {d}");
        assert!(d <= 143.83940014224822 + 1e-9, "over-estimated: {d}");
    }
}

/// Found by the `geometry_overlap` fuzz target: a convex hexagon with a 5e-11 edge next to a
/// 391 edge was judged concave (the turn at the tiny edge, 1e-12, was computed as the cross
/// product of two long vectors, with rounding 3e-11) and split in two; two coincident copies
/// then overlapped by 293.8 (the deepest part pair) instead of the hexagon's width 399.8.
#[test]
fn convex_polygon_with_a_tiny_edge_stays_convex() {
    let hexagon = poly(&[
        [249.67922749067046, 24.785012060094342],
        [249.67922749070817, 24.785012060131304],
        [238.9590283134393, 76.50226304269637],
        [-127.98185054672858, 215.8116294220305],
        [-220.32150629371398, -120.05185266219733],
        [-29.842967295754928, -249.1252913016691],
    ]);
    assert_eq!(geo(hexagon.clone()).num_parts(), 1);
    let a = fp(&hexagon, 0.0, 0.0, -TAU);
    // Minimum width, along the normal of edge 2-3.
    assert!((overlap_depth(&a, &a.clone()) - 399.8331227746379).abs() < 1e-9);
}

#[test]
fn coincident_footprints_overlap() {
    for s in [
        disc(1.0),
        rect(2.0, 1.0),
        ellipse(3.0, 1.0),
        u_shape(),
        poly(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
    ] {
        let a = fp(&s, 5.0, 5.0, 0.3);
        assert!(overlaps(&a, &a.clone(), TOL), "{s:?}");
        assert!(overlap_depth(&a, &a) > 0.5, "{s:?}");
    }
}

#[test]
fn orientation_does_not_matter() {
    let ccw = u_shape();
    let Shape::Polygon { points } = &ccw else {
        unreachable!()
    };
    let mut rev = points.clone();
    rev.reverse();
    let cw = poly(&rev);
    let ga = geo(ccw.clone());
    let gb = geo(cw);
    assert_eq!(ga.area(), gb.area());
    let other = fp(&rect(1.0, 3.0), 0.7, 0.9, 0.4);
    for t in [0.0, 0.5, 2.0] {
        let a = Footprint::new(&ga, Pose::new(0.0, 0.0, t));
        let b = Footprint::new(&gb, Pose::new(0.0, 0.0, t));
        assert_eq!(overlaps(&a, &other, TOL), overlaps(&b, &other, TOL));
        assert!((overlap_depth(&a, &other) - overlap_depth(&b, &other)).abs() < 1e-12);
    }
}

#[test]
fn invalid_shapes_are_rejected_with_reasons() {
    assert_eq!(err(disc(-1.0)), "radius must be positive and finite, got -1");
    assert!(err(disc(f64::NAN)).contains("radius must be positive and finite"));
    assert!(err(disc(1e-12)).contains("below the smallest supported size"));
    assert!(err(rect(1.0, 0.0)).starts_with("width must be positive"));
    assert!(err(ellipse(f64::INFINITY, 1.0)).starts_with("length must be positive"));
    assert!(err(poly(&[[0.0, 0.0], [1.0, 0.0]])).contains("at least 3 vertices, got 2"));
    // Bow tie: edges 0-1 and 2-3 cross.
    let bow = poly(&[[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]]);
    assert_eq!(err(bow), "polygon edges 0-1 and 2-3 cross");
    let rep = poly(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
    assert!(err(rep).contains("vertices 1 and 2 are equal"));
    let closed = poly(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]);
    assert!(err(closed).contains("do not repeat the first vertex"));
    let line = poly(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]);
    let m = err(line);
    assert!(m.contains("collinear"), "{m}");
    let fold = poly(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]]);
    assert!(err(fold).contains("folds back"));
    // A vertex touching another edge.
    let touch = poly(&[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 0.0], [0.0, 4.0]]);
    assert!(err(touch).contains("touch"));
    assert!(err(poly(&[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]])).contains("vertex 1"));
}

#[test]
fn collinear_vertices_are_removed() {
    // Square with a midpoint on each of two sides: same as the square.
    let s = geo(poly(&[
        [0.0, 0.0],
        [1.0, 0.0],
        [2.0, 0.0],
        [2.0, 2.0],
        [0.0, 2.0],
        [0.0, 1.0],
    ]));
    assert_eq!(s.num_parts(), 1);
    assert!((s.area() - 4.0).abs() < 1e-15);
    let Local::Convex { v, .. } = &s.local else {
        panic!("convex")
    };
    assert_eq!(v.len(), 4);
}

#[test]
fn ellipse_vs_disc_near_tangent() {
    // Ellipse semi-axes 2 (x) and 1 (y); disc of radius 0.5 above it.
    let e = fp(&ellipse(4.0, 2.0), 0.0, 0.0, 0.0);
    for (gap, over) in [(1e-6, false), (-1e-6, true), (0.0, false), (-2e-7, true)] {
        let d = fp(&disc(0.5), 0.0, 1.5 + gap, 0.0);
        assert_eq!(overlaps(&e, &d, TOL), over, "gap {gap}");
        assert!((overlap_depth(&e, &d) + gap).abs() < 1e-10, "gap {gap}");
        let d = fp(&disc(0.5), 2.5 + gap, 0.0, 0.0);
        assert_eq!(overlaps(&d, &e, TOL), over, "x gap {gap}");
    }
    // Rotated ellipse: long axis along y now.
    let e = fp(&ellipse(4.0, 2.0), 0.0, 0.0, PI / 2.0);
    assert!(!overlaps(&e, &fp(&disc(0.5), 0.0, 2.5 + 1e-6, 0.0), TOL));
    assert!(overlaps(&e, &fp(&disc(0.5), 0.0, 2.5 - 1e-6, 0.0), TOL));
    // Circle-like ellipse is a disc.
    assert_eq!(geo(ellipse(2.0, 2.0)).num_parts(), 1);
    assert!(matches!(geo(ellipse(2.0, 2.0)).local, Local::Disc { .. }));
    // Oblique tangent: disc centre along the normal at the ellipse point (2cos t, sin t).
    let t = 0.7f64;
    let p = [2.0 * t.cos(), t.sin()];
    let nrm = [t.cos() / 2.0, t.sin()];
    let l = nrm[0].hypot(nrm[1]);
    let nrm = [nrm[0] / l, nrm[1] / l];
    let e = fp(&ellipse(4.0, 2.0), 0.0, 0.0, 0.0);
    for (gap, over) in [(1e-6, false), (-1e-6, true)] {
        let c = [p[0] + (0.5 + gap) * nrm[0], p[1] + (0.5 + gap) * nrm[1]];
        let d = fp(&disc(0.5), c[0], c[1], 0.0);
        assert_eq!(overlaps(&e, &d, TOL), over);
        assert!((overlap_depth(&e, &d) + gap).abs() < 1e-9);
    }
}

#[test]
fn outside_by_simple_cases() {
    let ws = Workspace {
        width: 10.0,
        height: 5.0,
    };
    assert!((outside_by(&fp(&disc(1.0), 1.0, 2.0, 0.0), &ws) - 0.0).abs() < 1e-15);
    assert!((outside_by(&fp(&disc(1.0), 9.5, 2.0, 0.0), &ws) - 0.5).abs() < 1e-15);
    assert!((outside_by(&fp(&disc(1.0), 5.0, 2.5, 0.0), &ws) + 1.5).abs() < 1e-15);
    // Unit square at 45 deg: corner at sqrt(1/2) from centre.
    let h = 0.5f64.sqrt();
    let r = fp(&rect(1.0, 1.0), 0.5, 2.0, FRAC_PI_4);
    assert!((outside_by(&r, &ws) - (h - 0.5)).abs() < 1e-15);
    // Ellipse semi-axes 2, 1 turned by 30 deg: half-width sqrt(4 cos^2 + sin^2).
    let t = PI / 6.0;
    let hw = (4.0 * t.cos().powi(2) + t.sin().powi(2)).sqrt();
    let hh = (4.0 * t.sin().powi(2) + t.cos().powi(2)).sqrt();
    let e = fp(&ellipse(4.0, 2.0), 10.0, 2.5, t);
    assert!((outside_by(&e, &ws) - hw).abs() < 1e-14);
    let e = fp(&ellipse(4.0, 2.0), 5.0, 0.0, t);
    assert!((outside_by(&e, &ws) - hh).abs() < 1e-14);
    // extents agree with the footprint box
    let g = geo(u_shape());
    let ex = g.extents(0.3);
    let b = Footprint::new(&g, Pose::new(1.0, 2.0, 0.3)).aabb();
    assert!((b.min[0] - 1.0 - ex[0]).abs() < 1e-14 && (b.max[1] - 2.0 - ex[3]).abs() < 1e-14);
}

#[test]
fn translated_matches_new() {
    for s in [disc(1.0), rect(2.0, 1.0), ellipse(3.0, 1.0), u_shape()] {
        let a = fp(&s, 1.0, 2.0, 0.4).translated(0.5, -0.25);
        let b = fp(&s, 1.5, 1.75, 0.4);
        let o = fp(&rect(1.0, 1.0), 2.0, 2.0, 0.1);
        assert!((overlap_depth(&a, &o) - overlap_depth(&b, &o)).abs() < 1e-12);
        assert!((a.aabb().min[0] - b.aabb().min[0]).abs() < 1e-12);
    }
}

// ---------------------------------------------------------------- oracle

mod oracle {
    use super::*;
    use parry2d_f64::math::{Pose as PPose, Vector};
    use parry2d_f64::query;
    use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Shape as PShape};

    fn ppose(p: Pose) -> PPose {
        PPose::new(Vector::new(p.x, p.y), p.theta)
    }

    /// Convex pieces of a shape for parry: itself, or the fan triangles of a star polygon
    /// around the origin (independent of our partition).
    pub fn pieces(s: &Shape) -> Vec<Box<dyn PShape>> {
        match s {
            Shape::Disc { radius } => vec![Box::new(Ball::new(*radius))],
            Shape::Rectangle { length, width } => {
                vec![Box::new(Cuboid::new(Vector::new(length / 2.0, width / 2.0)))]
            }
            Shape::Polygon { points } => {
                let mut p = points.clone();
                if shape::signed_area2(&p) < 0.0 {
                    p.reverse();
                }
                let convex = (0..p.len()).all(|i| {
                    let (a, b, c) = (p[i], p[(i + 1) % p.len()], p[(i + 2) % p.len()]);
                    vec::cross(vec::sub(b, a), vec::sub(c, b)) > 0.0
                });
                let mk = |q: &[[f64; 2]]| -> Box<dyn PShape> {
                    Box::new(
                        ConvexPolygon::from_convex_polyline(
                            q.iter().map(|v| Vector::new(v[0], v[1])).collect(),
                        )
                        .expect("convex"),
                    )
                };
                if convex {
                    vec![mk(&p)]
                } else {
                    (0..p.len())
                        .map(|i| mk(&[[0.0, 0.0], p[i], p[(i + 1) % p.len()]]))
                        .collect()
                }
            }
            Shape::Ellipse { .. } => unreachable!("no ellipse oracle in parry"),
        }
    }

    /// Signed oracle depth over pairs of pieces: max of (penetration or -distance).
    pub fn depth(a: &Shape, pa: Pose, b: &Shape, pb: Pose) -> f64 {
        let (p1, p2) = (ppose(pa), ppose(pb));
        let mut best = f64::NEG_INFINITY;
        for s1 in pieces(a) {
            for s2 in pieces(b) {
                let d = query::distance(&p1, &*s1, &p2, &*s2).unwrap().distance;
                let v = if d > 0.0 {
                    -d
                } else {
                    match query::contact(&p1, &*s1, &p2, &*s2, 0.0).unwrap() {
                        Some(c) => -c.dist,
                        None => 0.0,
                    }
                };
                best = best.max(v);
            }
        }
        best
    }
}

/// Random convex polygon: sorted random angles on a circle (points in convex position).
fn convex_poly_strategy() -> impl Strategy<Value = Shape> {
    (3usize..12, 0.3f64..3.0, prop::collection::vec(0.0f64..1.0, 12)).prop_map(|(k, r, w)| {
        let mut ang: Vec<f64> = w[..k].iter().map(|x| x * TAU).collect();
        ang.sort_by(f64::total_cmp);
        ang.dedup_by(|a, b| (*a - *b).abs() < 0.05);
        if ang.len() < 3 || (ang[0] + TAU - ang[ang.len() - 1]) < 0.05 {
            ang = vec![0.0, 2.0, 4.0];
        }
        // keep the origin inside: no gap of pi or more between consecutive angles
        let gaps_ok = ang
            .windows(2)
            .map(|p| p[1] - p[0])
            .chain([ang[0] + TAU - ang[ang.len() - 1]])
            .all(|g| g < PI - 0.05);
        if !gaps_ok {
            ang = vec![0.0, 2.0, 4.0];
        }
        poly(&ang.iter().map(|t| [r * t.cos(), r * t.sin()]).collect::<Vec<_>>())
    })
}

/// Random star polygon around the origin (usually concave).
fn star_strategy() -> impl Strategy<Value = Shape> {
    (5usize..12, prop::collection::vec(0.3f64..2.5, 12)).prop_map(|(k, rs)| {
        poly(
            &(0..k)
                .map(|i| {
                    let t = TAU * i as f64 / k as f64;
                    [rs[i] * t.cos(), rs[i] * t.sin()]
                })
                .collect::<Vec<_>>(),
        )
    })
}

fn convex_shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.2f64..3.0).prop_map(disc),
        (0.2f64..4.0, 0.2f64..4.0).prop_map(|(l, w)| rect(l, w)),
        convex_poly_strategy(),
    ]
}

fn any_shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.2f64..3.0).prop_map(disc),
        (0.2f64..4.0, 0.2f64..4.0).prop_map(|(l, w)| rect(l, w)),
        convex_poly_strategy(),
        star_strategy(),
        (0.2f64..4.0, 0.2f64..4.0).prop_map(|(l, w)| ellipse(l, w)),
    ]
}

fn pose_strategy() -> impl Strategy<Value = Pose> {
    (-3.0f64..3.0, -3.0f64..3.0, -PI..PI).prop_map(|(x, y, t)| Pose::new(x, y, t))
}

/// Inscribed 512-gon of an ellipse in our own polygon representation.
fn ellipse_polygon(l: f64, w: f64, k: usize) -> Shape {
    poly(
        &(0..k)
            .map(|i| {
                let t = TAU * i as f64 / k as f64;
                [l / 2.0 * t.cos(), w / 2.0 * t.sin()]
            })
            .collect::<Vec<_>>(),
    )
}

/// Reference minimum of `h_A(u) + h_B(-u)` by brute force over 2^18 directions, refined.
fn reference_depth(a: &Footprint, b: &Footprint) -> f64 {
    let (Some(pa), Some(pb)) = (a.single(), b.single()) else {
        panic!("single parts only")
    };
    let n = 1 << 18;
    let f = |t: f64| {
        let u = [t.cos(), t.sin()];
        kernels::tests_support(&pa, u) + kernels::tests_support(&pb, [-u[0], -u[1]])
    };
    let (mut best, mut bt) = (f64::INFINITY, 0.0);
    for k in 0..n {
        let t = TAU * k as f64 / n as f64;
        let v = f(t);
        if v < best {
            best = v;
            bt = t;
        }
    }
    // ternary refinement around the best sample
    let (mut lo, mut hi) = (bt - TAU / n as f64, bt + TAU / n as f64);
    for _ in 0..100 {
        let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if f(m1) < f(m2) { hi = m2 } else { lo = m1 }
    }
    best.min(f((lo + hi) / 2.0))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn convex_pairs_agree_with_parry(a in convex_shape(), b in convex_shape(),
                                     pa in pose_strategy(), pb in pose_strategy()) {
        let (fa, fb) = (fp(&a, pa.x, pa.y, pa.theta), fp(&b, pb.x, pb.y, pb.theta));
        let o = oracle::depth(&a, pa, &b, pb);
        let m = overlap_depth(&fa, &fb);
        if o > 1e-6 {
            prop_assert!(overlaps(&fa, &fb, 0.0));
            prop_assert!((m - o).abs() <= 1e-6 * o.max(1.0), "mine {m} oracle {o}");
            let (d, u) = push_out(&fa, &fb).unwrap();
            prop_assert!((d - m).abs() < 1e-12);
            // moving b by depth (plus a hair) along u separates the pair
            let moved = fb.translated(u[0] * (d + 1e-7), u[1] * (d + 1e-7));
            prop_assert!(overlap_depth(&fa, &moved) <= 1e-9, "after push {}", overlap_depth(&fa, &moved));
        } else if o < -1e-6 {
            prop_assert!(!overlaps(&fa, &fb, 0.0), "mine {m} oracle {o}");
            prop_assert!(m >= o - 1e-9, "gap bound: mine {m} oracle {o}");
            if matches!(a, Shape::Disc { .. }) || matches!(b, Shape::Disc { .. }) {
                prop_assert!((m - o).abs() <= 1e-6, "disc gap exact: mine {m} oracle {o}");
            }
        }
        // symmetry
        prop_assert!((overlap_depth(&fb, &fa) - m).abs() <= 1e-9 * m.abs().max(1.0));
    }

    #[test]
    fn concave_pairs_agree_with_parry(a in star_strategy(), b in prop_oneof![star_strategy(), convex_shape()],
                                      pa in pose_strategy(), pb in pose_strategy()) {
        let (fa, fb) = (fp(&a, pa.x, pa.y, pa.theta), fp(&b, pb.x, pb.y, pb.theta));
        let o = oracle::depth(&a, pa, &b, pb);
        if o > 1e-6 {
            prop_assert!(overlaps(&fa, &fb, 0.0) && overlaps(&fb, &fa, 0.0), "oracle {o}");
        } else if o < -1e-6 {
            prop_assert!(!overlaps(&fa, &fb, 0.0) && !overlaps(&fb, &fa, 0.0), "oracle {o}");
        }
    }

    #[test]
    fn calipers_equal_brute_force_sat(a in convex_poly_strategy(), b in prop_oneof![convex_poly_strategy(), star_strategy()],
                                      pa in pose_strategy(), pb in pose_strategy()) {
        let (fa, fb) = (fp(&a, pa.x, pa.y, pa.theta), fp(&b, pb.x, pb.y, pb.theta));
        let Some(kernels::Part::Poly { v: pv, n: pn }) = fa.single() else { panic!("convex") };
        for j in 0..fb.num_parts() {
            let (kernels::Part::Poly { v: qv, n: qn }, _) = fb.part(j) else { panic!("poly part") };
            let fast = kernels::depth_polygon_polygon(pv, pn, qv, qn, f64::NEG_INFINITY).0;
            let slow = kernels::depth_polygon_polygon_brute(pv, pn, qv, qn);
            prop_assert!((fast - slow).abs() <= 1e-12 * slow.abs().max(1.0), "{fast} vs {slow}");
        }
        // Large pairs take the rotating-calipers path.
        let big = fp(&ellipse_polygon(3.0, 1.0, 40), pb.x, pb.y, pb.theta);
        let Some(kernels::Part::Poly { v: qv, n: qn }) = big.single() else { panic!("convex") };
        let fast = kernels::depth_polygon_polygon(pv, pn, qv, qn, f64::NEG_INFINITY).0;
        let slow = kernels::depth_polygon_polygon_brute(pv, pn, qv, qn);
        prop_assert!((fast - slow).abs() <= 1e-12 * slow.abs().max(1.0), "{fast} vs {slow}");
        let fast = kernels::depth_polygon_polygon(qv, qn, pv, pn, f64::NEG_INFINITY).0;
        prop_assert!((fast - slow).abs() <= 1e-12 * slow.abs().max(1.0), "{fast} vs {slow}");
    }

    #[test]
    fn partition_is_exact(s in star_strategy()) {
        let g = geo(s.clone());
        let Local::Concave { v, n, parts } = &g.local else { return Ok(()) };
        let mut sum = 0.0;
        for &(a, b) in parts.iter() {
            let p = &v[a as usize..b as usize];
            let k = p.len();
            sum += shape::signed_area2(p) / 2.0;
            for i in 0..k {
                // strictly convex and CCW, normals outward unit
                let t = vec::cross(vec::sub(p[(i + 1) % k], p[i]), vec::sub(p[(i + 2) % k], p[(i + 1) % k]));
                prop_assert!(t > 0.0);
                prop_assert!((vec::norm(n[a as usize + i]) - 1.0).abs() < 1e-12);
            }
        }
        prop_assert!((sum - g.area()).abs() < 1e-9 * g.area());
    }

    #[test]
    fn ellipse_is_conservative(l in 0.2f64..4.0, w in 0.2f64..4.0, b in any_shape(),
                               pa in pose_strategy(), pb in pose_strategy()) {
        let e = ellipse(l, w);
        let fe = fp(&e, pa.x, pa.y, pa.theta);
        let fb = fp(&b, pb.x, pb.y, pb.theta);
        let gon = fp(&ellipse_polygon(l, w, 512), pa.x, pa.y, pa.theta);
        let m = overlap_depth(&fe, &fb);
        let inner = overlap_depth(&gon, &fb);
        // The inscribed polygon is inside the ellipse: its depth is a lower bound.
        if inner > 1e-9 {
            prop_assert!(overlaps(&fe, &fb, 0.0) && overlaps(&fb, &fe, 0.0), "inner {inner} mine {m}");
            prop_assert!(m >= inner - 1e-9, "inner {inner} mine {m}");
        }
        // Circumscribed polygon contains the ellipse: if it is apart, so is the ellipse.
        let k = 512.0;
        let sc = 1.0 / (PI / k).cos();
        let outer = fp(&ellipse_polygon(l * sc, w * sc, 512), pa.x, pa.y, pa.theta);
        if overlap_depth(&outer, &fb) < -1e-9 {
            prop_assert!(!overlaps(&fe, &fb, 0.0));
        }
        prop_assert!((overlap_depth(&fb, &fe) - m).abs() < 1e-7, "symmetry");
        // The inclusion shortcuts of `overlaps` agree with the full search.
        for tol in [0.0, 1e-7, 0.05] {
            if (m - tol).abs() > 1e-9 {
                prop_assert_eq!(overlaps(&fe, &fb, tol), m > tol, "tol {} depth {}", tol, m);
                prop_assert_eq!(overlaps(&fb, &fe, tol), m > tol, "tol {} depth {}", tol, m);
            }
        }
    }

    #[test]
    fn broad_phase_equals_brute_force(
        shapes in prop::collection::vec((any_shape(), (0.0f64..30.0, 0.0f64..30.0, -PI..PI)), 0..40),
        others in prop::collection::vec((any_shape(), (0.0f64..30.0, 0.0f64..30.0, -PI..PI)), 0..20),
    ) {
        let mk = |v: &[(Shape, (f64, f64, f64))]| -> Vec<Footprint> {
            v.iter().map(|(s, (x, y, t))| fp(s, *x, *y, *t)).collect()
        };
        let fa = mk(&shapes);
        let fb = mk(&others);
        let (pairs, tests) = all_pairs(&fa, TOL);
        let n = fa.len() as u64;
        prop_assert!(tests <= n * n.saturating_sub(1) / 2);
        let mut brute = Vec::new();
        for i in 0..fa.len() {
            for j in i + 1..fa.len() {
                if overlaps(&fa[i], &fa[j], TOL) { brute.push((i, j)); }
            }
        }
        prop_assert_eq!(pairs, brute);
        let (cp, ct) = cross_pairs(&fa, &fb, TOL);
        prop_assert!(ct <= (fa.len() * fb.len()) as u64);
        let mut brute = Vec::new();
        for (i, x) in fa.iter().enumerate() {
            for (j, y) in fb.iter().enumerate() {
                if overlaps(x, y, TOL) { brute.push((i, j)); }
            }
        }
        prop_assert_eq!(cp, brute);
    }
}

/// Measures the ellipse over-estimate against a 2^18-direction reference. Run with
/// `--nocapture` to see the worst margin.
#[test]
fn ellipse_margin_measured() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let e = ellipse(rng.random_range(0.2..4.0), rng.random_range(0.2..4.0));
        let b = match rng.random_range(0..4) {
            0 => disc(rng.random_range(0.2..3.0)),
            1 => rect(rng.random_range(0.2..4.0), rng.random_range(0.2..4.0)),
            2 => ellipse(rng.random_range(0.2..4.0), rng.random_range(0.2..4.0)),
            _ => ellipse(rng.random_range(0.05..0.2), rng.random_range(3.0..6.0)),
        };
        let mut p = || {
            Pose::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
                rng.random_range(-PI..PI),
            )
        };
        let (pa, pb) = (p(), p());
        let fe = fp(&e, pa.x, pa.y, pa.theta);
        let fb = fp(&b, pb.x, pb.y, pb.theta);
        let m = overlap_depth(&fe, &fb);
        let r = reference_depth(&fe, &fb);
        let size = 6.0;
        worst = worst.max((m - r) / size);
    }
    println!("ellipse worst over-estimate / size: {worst:e}");
    assert!(worst <= 1e-9, "worst {worst}");
}

#[test]
fn a_polygon_of_30000_vertices_is_validated_quickly_and_a_crossing_is_still_found() {
    // A concave star: the simplicity test is not all pairs of edges any more.
    let m = 30_000;
    let star: Vec<[f64; 2]> = (0..m)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / m as f64;
            let r = if k % 2 == 0 { 100.0 } else { 80.0 };
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let t0 = std::time::Instant::now();
    let g = ShapeGeometry::new(&Shape::Polygon { points: star.clone() }).unwrap();
    assert!(g.area() > 0.0);
    // Generous (debug builds, shared machines): all pairs took seconds in release.
    assert!(
        t0.elapsed() < std::time::Duration::from_secs(20),
        "{:?}",
        t0.elapsed()
    );
    // Swapping two far-apart vertices makes edges cross.
    let mut bad = star;
    bad.swap(10, 20_000);
    let e = ShapeGeometry::new(&Shape::Polygon { points: bad })
        .unwrap_err()
        .to_string();
    assert!(e.contains("polygon edges ") && e.ends_with(" cross"), "{e}");
}

/// The old simplicity test, kept as the oracle of the sweep: every pair of non-adjacent
/// edges with the same predicate, the first meeting pair in lexicographic order.
fn all_pairs_meeting(v: &[[f64; 2]]) -> Option<(usize, usize)> {
    let m = v.len();
    (0..m)
        .flat_map(|i| (i + 2..m).map(move |j| (i, j)))
        .filter(|&(i, j)| !(i == 0 && j == m - 1))
        .find(|&(i, j)| shape::segments_meet(v[i], v[(i + 1) % m], v[j], v[(j + 1) % m]).is_some())
}

/// The sweep's answer on `v`, checked against the oracle: the same decision, and a pair that
/// really meets.
fn assert_sweep_agrees(v: &[[f64; 2]]) {
    let m = v.len();
    let meet = |i: usize, j: usize| shape::segments_meet(v[i], v[(i + 1) % m], v[j], v[(j + 1) % m]);
    let got = sweep::meeting_pair(v, meet);
    let want = all_pairs_meeting(v);
    assert_eq!(
        got.is_some(),
        want.is_some(),
        "{v:?}: sweep {got:?}, all pairs {want:?}"
    );
    if let Some((i, j, _)) = got {
        assert!(i + 2 <= j && !(i == 0 && j == m - 1), "{v:?}: adjacent {i} {j}");
        assert!(meet(i, j).is_some(), "{v:?}: {i} {j} do not meet");
    }
}

/// [`assert_sweep_agrees`] on what polygon validation passes to the simplicity test (equal
/// consecutive vertices refused, collinear ones dropped).
fn assert_sweep_agrees_after_cleaning(points: &[[f64; 2]]) {
    if let Ok((_, idx)) = shape::cleaned(points) {
        let v: Vec<[f64; 2]> = idx.iter().map(|&i| points[i]).collect();
        assert_sweep_agrees(&v);
    }
}

#[test]
fn the_sweep_decides_like_a_test_of_all_pairs_on_stars_with_swaps() {
    let m = 400;
    for (x, y) in [
        (3, 200),
        (50, 51 + 150),
        (7, 390),
        (120, 121 + 2),
        (5, 6),
        (0, 399),
    ] {
        let mut p: Vec<[f64; 2]> = (0..m)
            .map(|k| {
                let a = TAU * k as f64 / m as f64;
                let r = if k % 2 == 0 { 100.0 } else { 80.0 };
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        p.swap(x, y);
        assert_sweep_agrees_after_cleaning(&p);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Random closed polylines on a small integer grid: many collinear overlaps, vertices on
    /// edges, repeated points and vertical edges, all computed exactly.
    #[test]
    fn the_sweep_decides_like_a_test_of_all_pairs_on_grid_polygons(
        pts in proptest::collection::vec((0i32..6, 0i32..6), 3..12),
    ) {
        let v: Vec<[f64; 2]> = pts.iter().map(|&(x, y)| [x as f64, y as f64]).collect();
        assert_sweep_agrees_after_cleaning(&v);
    }

    /// Random float polylines and random star polygons (mostly simple), and every polygon
    /// validation's verdict on them matches the oracle's.
    #[test]
    fn the_sweep_decides_like_a_test_of_all_pairs_on_random_polygons(
        pts in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 3..16),
        radii in proptest::collection::vec(0.2f64..1.0, 3..40),
    ) {
        let v: Vec<[f64; 2]> = pts.iter().map(|&(x, y)| [x, y]).collect();
        assert_sweep_agrees_after_cleaning(&v);
        let k = radii.len();
        let star: Vec<[f64; 2]> = radii
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let a = TAU * i as f64 / k as f64;
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        assert_sweep_agrees_after_cleaning(&star);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// The shortcuts of pairs with an ellipse (inscribed disc, rectangle and 16-gon; concave
    /// polygons part by part) decide `overlaps` as the numerical search's depth does.
    #[test]
    fn ellipse_shortcuts_decide_as_the_search(l in 0.2f64..4.0, w in 0.2f64..4.0,
                                              b in prop_oneof![star_strategy(), any_shape()],
                                              pa in pose_strategy(), pb in pose_strategy(),
                                              tol in prop_oneof![Just(0.0), Just(1e-3), Just(0.1)]) {
        let fe = fp(&ellipse(l, w), pa.x, pa.y, pa.theta);
        let fb = fp(&b, pb.x, pb.y, pb.theta);
        let m = overlap_depth(&fe, &fb);
        if (m - tol).abs() > 1e-9 {
            prop_assert_eq!(overlaps(&fe, &fb, tol), m > tol, "depth {} tol {}", m, tol);
            prop_assert_eq!(overlaps(&fb, &fe, tol), m > tol, "depth {} tol {}", m, tol);
        }
    }
}

/// [`push_estimate`] (the slides of buffer sampling): `Some` for every overlapping pair of
/// convex shapes, and the pair is apart after `b` moves along it (an ellipse's stand-in
/// contains it), exactly [`push_out`] without an ellipse.
#[test]
fn push_estimate_separates_pairs_with_ellipses() {
    let shapes = [disc(1.0), rect(2.5, 0.8), ellipse(3.0, 0.9), ellipse(1.2, 1.0)];
    let mut rng = crate::rng::rng_from_seed(3);
    use rand::RngExt;
    let mut tested = 0;
    for _ in 0..400 {
        let (i, j) = (rng.random_range(0..4), rng.random_range(0..4));
        let a = fp(&shapes[i], 0.0, 0.0, rng.random_range(0.0..TAU));
        let (x, y, t) = (
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(0.0..TAU),
        );
        let b = fp(&shapes[j], x, y, t);
        if !overlaps(&a, &b, 1e-9) {
            continue;
        }
        tested += 1;
        let (d, u) = push_estimate(&a, &b).expect("overlapping pairs get a push");
        let moved = fp(&shapes[j], x + (d + 1e-6) * u[0], y + (d + 1e-6) * u[1], t);
        assert!(!overlaps(&a, &moved, 1e-9), "{i} {j} at ({x}, {y}, {t})");
        if i < 2 && j < 2 {
            assert_eq!(push_out(&a, &b), Some((d, u)));
        }
    }
    assert!(tested > 100, "{tested} overlapping pairs");
}
