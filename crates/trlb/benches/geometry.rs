//! Narrow-phase `overlaps` per shape pair kind (overlapping and separated poses) and the
//! `all_pairs` broad phase on random discs. Quick settings: `sample_size(20)`, short windows.

use std::f64::consts::FRAC_1_SQRT_2;
use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use trlb::geometry::{Footprint, ShapeGeometry, all_pairs, overlaps};
use trlb::{Pose, Shape};

fn fp(s: &Shape, x: f64, y: f64, t: f64) -> Footprint {
    Footprint::new(&ShapeGeometry::new(s).expect("valid"), Pose::new(x, y, t))
}

/// A regular hexagon of circumradius 1.
fn hexagon() -> Shape {
    Shape::Polygon {
        points: (0..6)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / 6.0;
                [t.cos(), t.sin()]
            })
            .collect(),
    }
}

/// A concave U, 3 x 3.
fn u_shape() -> Shape {
    Shape::Polygon {
        points: vec![
            [-1.5, -1.5],
            [1.5, -1.5],
            [1.5, 1.5],
            [0.5, 1.5],
            [0.5, -0.5],
            [-0.5, -0.5],
            [-0.5, 1.5],
            [-1.5, 1.5],
        ],
    }
}

/// `b` placed diagonally off `fa` so that the boxes overlap but the shapes do not.
fn separated(fa: &Footprint, b: &Shape, tol: f64) -> Footprint {
    [2.2, 2.6, 3.0, 3.4, 3.8]
        .into_iter()
        .flat_map(|d| [0.0, 0.5, 1.0, 1.5, 2.0].map(|t| (d, t)))
        .map(|(d, t)| fp(b, d * FRAC_1_SQRT_2, d * FRAC_1_SQRT_2, t))
        .find(|f| {
            !overlaps(fa, f, tol) && {
                let (x, y) = (f.aabb(), fa.aabb());
                x.min[0] < y.max[0] && x.min[1] < y.max[1]
            }
        })
        .unwrap_or_else(|| fp(b, 2.6, 2.6, 0.0))
}

/// Worst case for ellipses: a disc 1e-4 off the ellipse along an oblique normal, where
/// neither the bounding nor the inscribed shapes decide and the full search runs.
fn ellipse_tangent(g: &mut BenchmarkGroup<'_, WallTime>, ell: &Shape, disc: &Shape, tol: f64) {
    let e = fp(ell, 0.0, 0.0, 0.0);
    let t = 0.7f64;
    let (ea, eb) = (1.5, 0.6);
    let p = [ea * t.cos(), eb * t.sin()];
    let n = [t.cos() / ea, t.sin() / eb];
    let l = n[0].hypot(n[1]);
    for (name, gap) in [
        ("ellipse_disc/tangent_apart", 1e-4),
        ("ellipse_disc/tangent_overlapping", -1e-4),
    ] {
        let d = 1.0 + gap;
        let f = fp(disc, p[0] + d * n[0] / l, p[1] + d * n[1] / l, 0.0);
        assert_eq!(overlaps(&e, &f, tol), gap < 0.0, "{name}");
        g.bench_function(name, |bch| {
            bch.iter(|| overlaps(black_box(&e), black_box(&f), tol))
        });
    }
}

fn narrow(c: &mut Criterion) {
    let disc = Shape::Disc { radius: 1.0 };
    let rect = Shape::Rectangle {
        length: 2.0,
        width: 1.0,
    };
    let (hexagon, u) = (hexagon(), u_shape());
    let ell = Shape::Ellipse {
        length: 3.0,
        width: 1.2,
    };
    let tol = 1e-7;
    let kinds: [(&str, &Shape, &Shape); 7] = [
        ("disc_disc", &disc, &disc),
        ("disc_rect", &disc, &rect),
        ("rect_rect", &rect, &rect),
        ("rect_convex", &rect, &hexagon),
        ("concave_concave", &u, &u),
        ("ellipse_ellipse", &ell, &ell),
        ("ellipse_disc", &ell, &disc),
    ];
    let mut g = c.benchmark_group("overlaps");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(800));
    for (name, a, b) in kinds {
        let fa = fp(a, 0.0, 0.0, 0.3);
        // Overlapping: centres 1.2 apart. Separated: boxes overlap, shapes do not (the
        // interesting case; a box reject would take about 1 ns).
        let over = fp(b, 1.2, 0.4, 1.1);
        let apart = separated(&fa, b, tol);
        assert!(overlaps(&fa, &over, tol), "{name}");
        g.bench_function(format!("{name}/overlapping"), |bch| {
            bch.iter(|| overlaps(black_box(&fa), black_box(&over), tol))
        });
        g.bench_function(format!("{name}/separated"), |bch| {
            bch.iter(|| overlaps(black_box(&fa), black_box(&apart), tol))
        });
    }
    ellipse_tangent(&mut g, &ell, &disc, tol);
    g.finish();
}

fn broad(c: &mut Criterion) {
    let mut g = c.benchmark_group("all_pairs");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(1);
    for n in [100usize, 1000] {
        // Discs covering about 40% of a 1000 x 1000 workspace, some overlapping.
        let r = (0.4 * 1e6 / (n as f64 * std::f64::consts::PI)).sqrt();
        let g0 = ShapeGeometry::new(&Shape::Disc { radius: r }).expect("valid");
        let fs: Vec<Footprint> = (0..n)
            .map(|_| {
                let p = Pose::new(
                    rng.random_range(r..1000.0 - r),
                    rng.random_range(r..1000.0 - r),
                    0.0,
                );
                Footprint::new(&g0, p)
            })
            .collect();
        g.bench_function(format!("discs_{n}"), |bch| {
            bch.iter(|| all_pairs(black_box(&fs), 1e-4))
        });
    }
    g.finish();
}

criterion_group!(benches, narrow, broad);
criterion_main!(benches);
