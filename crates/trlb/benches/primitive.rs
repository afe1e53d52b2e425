//! Primitive planners on disc-like random dependency graphs: RBM (fresh planner and a planner
//! that has seen the graph), TBM and the action lower bound. Quick settings: `sample_size(10)`.
//!
//! Graph model: `n` random start points and `n` random goal points in the unit square, edge
//! `i -> j` when goal point `i` is within `2r` of start point `j`, with `n * pi * r^2 = 0.5`
//! (`--packed` style collision-free arrangements are in the ignored `measure` test).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use trlb::graph::{Digraph, action_lower_bound};
use trlb::primitive::{PrimitiveKind, PrimitiveOptions, PrimitivePlanner};
use trlb::{Budget, Rng};

fn disc_graph(n: usize, seed: u64) -> Digraph {
    let mut rng = Rng::seed_from_u64(seed);
    let r = (0.5 / (n as f64 * std::f64::consts::PI)).sqrt();
    let mut pts = || -> Vec<(f64, f64)> { (0..n).map(|_| (rng.random(), rng.random())).collect() };
    let (start, goal) = (pts(), pts());
    let mut g = Digraph::new(n);
    for (i, a) in goal.iter().enumerate() {
        for (j, b) in start.iter().enumerate() {
            if (a.0 - b.0).hypot(a.1 - b.1) <= 2.0 * r {
                g.add_edge(i, j);
            }
        }
    }
    g
}

const SIZES: [usize; 4] = [20, 40, 60, 100];
const GRAPHS: u64 = 8;

fn budget() -> Budget {
    Budget::with_time_limit(Duration::from_secs(1))
}

fn planners(c: &mut Criterion) {
    let mut group = c.benchmark_group("primitive");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(300));
    group.measurement_time(Duration::from_secs(2));
    for n in SIZES {
        let graphs: Vec<Digraph> = (0..GRAPHS).map(|s| disc_graph(n, s)).collect();
        let mut rng = Rng::seed_from_u64(1);
        group.bench_with_input(BenchmarkId::new("rbm_fresh", n), &graphs, |b, gs| {
            b.iter(|| {
                for g in gs {
                    let mut p = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default());
                    black_box(p.plan(g, &mut rng, &budget()));
                }
            })
        });
        let mut warm = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default());
        group.bench_with_input(BenchmarkId::new("rbm_cached", n), &graphs, |b, gs| {
            b.iter(|| {
                for g in gs {
                    black_box(warm.plan(g, &mut rng, &budget()));
                }
            })
        });
        group.bench_with_input(BenchmarkId::new("tbm", n), &graphs, |b, gs| {
            b.iter(|| {
                for g in gs {
                    let mut p = PrimitivePlanner::new(PrimitiveKind::Tbm, PrimitiveOptions::default());
                    black_box(p.plan(g, &mut rng, &budget()));
                }
            })
        });
        group.bench_with_input(BenchmarkId::new("lower_bound", n), &graphs, |b, gs| {
            b.iter(|| {
                for g in gs {
                    black_box(action_lower_bound(g, &budget()));
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, planners);
criterion_main!(benches);
