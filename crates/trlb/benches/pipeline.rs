//! The planning pipeline's hot paths on generated instances: pair tests over a whole
//! arrangement, the dependency graph (goal x start pair tests + graph), inspection (SCCs and
//! the lower bound), RBM on a real dependency graph, whole solves (one-shot RBM-SP-OS is
//! dominated by buffer sampling), and the generator's packing itself.
//!
//! Run: `cargo bench -p trlb --bench pipeline` (quick settings: 10 samples, 2 s a case).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use trlb::generate::{GeneratorSpec, generate};
use trlb::geometry::all_pairs;
use trlb::graph::Digraph;
use trlb::primitive::{PrimitiveKind, PrimitiveOptions, PrimitivePlanner};
use trlb::{Budget, Instance, PlannerConfig, Side, inspect, rng_from_seed, solve};

fn inst(spec: &str) -> Instance {
    let s: GeneratorSpec = spec.parse().expect("valid spec");
    generate(&s).expect("generates")
}

/// The start-to-goal dependency graph, as the planners build it.
fn dependency_graph(i: &Instance) -> Digraph {
    trlb::dependency_graph(i, &i.arrangement(Side::Start), &i.arrangement(Side::Goal)).1
}

fn budget() -> Budget {
    Budget::with_time_limit(Duration::from_secs(5))
}

const SPECS: [&str; 6] = [
    "discs:n=50:density=0.5:seed=1",
    "discs:n=100:density=0.5:seed=1",
    "discs:n=1000:density=0.5:seed=1",
    "discs:n=200:density=0.6:seed=1",
    "mixed:n=50:density=0.4:seed=1",
    "polygons:n=50:density=0.4:seed=1",
];

fn geometry(c: &mut Criterion) {
    let mut group = c.benchmark_group("pipeline");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(300));
    group.measurement_time(Duration::from_secs(2));
    for spec in SPECS {
        let i = inst(spec);
        let tol = i.tolerance();
        let fps = i.footprints(Side::Start);
        group.bench_with_input(BenchmarkId::new("all_pairs", spec), &fps, |b, f| {
            b.iter(|| black_box(all_pairs(f, tol)))
        });
        group.bench_with_input(BenchmarkId::new("dependency_graph", spec), &i, |b, i| {
            b.iter(|| black_box(dependency_graph(i)))
        });
        group.bench_with_input(BenchmarkId::new("inspect", spec), &i, |b, i| {
            b.iter(|| black_box(inspect(i, &budget())))
        });
    }
    for spec in ["discs:n=40:density=0.5:seed=2", "discs:n=100:density=0.3:seed=2"] {
        let g = dependency_graph(&inst(spec));
        group.bench_with_input(BenchmarkId::new("rbm", spec), &g, |b, g| {
            let mut rng = rng_from_seed(0);
            b.iter(|| {
                let mut p = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default());
                black_box(p.plan(g, &mut rng, &budget()))
            })
        });
    }
    group.finish();
}

fn solving(c: &mut Criterion) {
    let mut group = c.benchmark_group("pipeline_solve");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(300));
    group.measurement_time(Duration::from_secs(3));
    for (spec, planner) in [
        ("discs:n=20:density=0.4:seed=3", "RBM-SP-OS"),
        ("discs:n=40:density=0.5:seed=3", "RBM-SP-BST"),
        ("discs:n=100:density=0.3:seed=3", "RBM-SP-BST"),
        ("mixed:n=30:density=0.4:seed=3", "RBM-SP-BST"),
    ] {
        let i = inst(spec);
        let config: PlannerConfig = planner.parse().expect("planner name");
        group.bench_with_input(BenchmarkId::new(planner, spec), &i, |b, i| {
            b.iter(|| black_box(solve(i, &config, 0, &budget()).expect("no internal error")))
        });
    }
    for spec in ["discs:n=100:density=0.6:seed=4", "mixed:n=40:density=0.4:seed=4"] {
        let s: GeneratorSpec = spec.parse().expect("valid spec");
        group.bench_with_input(BenchmarkId::new("generate", spec), &s, |b, s| {
            b.iter(|| black_box(generate(s).expect("generates")))
        });
    }
    group.finish();
}

criterion_group!(benches, geometry, solving);
criterion_main!(benches);
