//! How closely every planner family keeps its time limit (issues 10 and 15: T + 50 ms).
//!
//!     cargo run --release -p trlb-cli --example limits [BENCHMARKS_DIR]
//!
//! Part 1 (when the shared benchmarks exist): each family with limits T in {0.05, 0.1, 0.3,
//! 1, 2} s on the dense shared instances (discs D=0.5 with n = 5, 30, 70, 100; cuboids D=0.3
//! with n = 5 and 30). Part 2 (always, generated with `trlb::generate`): large instances
//! (discs at density 0.5 with n = 1000, 2000, 3000 and 20,000) with T in {0.2, 1, 2} s, and
//! the small-instance fallback (`+fallback`, in the default) on 10 dense discs. Prints, per planner, the worst
//! overrun `elapsed - T` of the `solve` call (negative: it always finished early), the worst
//! overrun for each T, how many runs were solved and the largest peak memory.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use trlb::PLANNER_FAMILIES;
use trlb::generate::{GeneratorSpec, generate};
use trlb::{Budget, Instance, PlannerConfig, Status, solve};

fn main() {
    shared_instances();
    let make = |spec: &str, seed: u64| {
        let spec: GeneratorSpec = spec.parse().unwrap();
        generate(&spec.with_seed(seed)).unwrap_or_else(|e| panic!("{e}"))
    };
    let t0 = Instant::now();
    let large: Vec<Instance> = [1000, 2000, 3000, 20_000]
        .iter()
        .map(|n| make(&format!("discs:n={n}:density=0.5"), 2))
        .collect();
    println!(
        "\nlarge: discs at density 0.5, n = 1000, 2000, 3000, 20000 (seed 2, generated in {:.1} s)",
        t0.elapsed().as_secs_f64()
    );
    let names: Vec<&str> = PLANNER_FAMILIES
        .iter()
        .copied()
        .chain(["RO-OPT-BST", "TBM-SP-BST"])
        .collect();
    table(&large, &names, &[0.2, 1.0, 2.0]);
    let small: Vec<Instance> = (0..3).map(|s| make("discs:n=10:density=0.5", s)).collect();
    println!("\nfallback: 10 discs at density 0.5 (seeds 0, 1, 2)");
    table(&small, &[trlb::DEFAULT_PLANNER], &[0.3, 1.0, 2.0, 4.0]);
}

/// Worst overrun per planner and limit over `instances`.
fn table(instances: &[Instance], names: &[&str], limits: &[f64]) {
    print!("{:<15} {:>5} {:>7}", "planner", "runs", "solved");
    for t in limits {
        print!(" {:>9}", format!("T={t}"));
    }
    println!(" {:>9} {:>9}", "all", "peak MiB");
    let mut worst_all = f64::NEG_INFINITY;
    for name in names {
        let config: PlannerConfig = name.parse().unwrap();
        let mut worst = vec![f64::NEG_INFINITY; limits.len()];
        let (mut runs, mut solved, mut peak) = (0, 0, 0u64);
        for inst in instances {
            for (k, &t) in limits.iter().enumerate() {
                let t0 = Instant::now();
                let out = solve(
                    inst,
                    &config,
                    0,
                    &Budget::with_time_limit(Duration::from_secs_f64(t)),
                )
                .unwrap_or_else(|e| panic!("{name}: {e}"));
                worst[k] = worst[k].max(t0.elapsed().as_secs_f64() - t);
                runs += 1;
                solved += usize::from(out.status == Status::Solved);
                peak = peak.max(out.stats.peak_rss_bytes.unwrap_or(0));
            }
        }
        let overall = worst.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        worst_all = worst_all.max(overall);
        print!("{name:<15} {runs:>5} {solved:>7}");
        for w in &worst {
            print!(" {:>9.1}", w * 1e3);
        }
        println!(
            " {:>9.1} {:>9.0}",
            overall * 1e3,
            peak as f64 / f64::from(1u32 << 20)
        );
    }
    println!("worst overrun of all: {:.1} ms", worst_all * 1e3);
}

/// Part 1: the shared dense instances, when present.
fn shared_instances() {
    let root = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/benchmarks")));
    let pair = |kind: &str, d: &str, n: usize, a: usize, b: usize| {
        let dir = root.join(format!("trlb/{kind}/D={d}/n={n}"));
        format!(
            "{}+{}",
            dir.join(format!("{a}_{n}_{d}.json")).display(),
            dir.join(format!("{b}_{n}_{d}.json")).display()
        )
    };
    let args = [
        pair("disks", "0.5", 5, 0, 1),
        pair("disks", "0.5", 5, 2, 3),
        pair("disks", "0.5", 30, 0, 1),
        pair("disks", "0.5", 70, 0, 1),
        pair("disks", "0.5", 100, 0, 1),
        pair("cuboids", "0.3", 5, 0, 1),
        pair("cuboids", "0.3", 30, 0, 1),
    ];
    if !root.exists() {
        println!("(no shared benchmarks at {}: part 1 skipped)", root.display());
        return;
    }
    let instances: Vec<_> = args
        .iter()
        .map(|a| trlb_io::load_instance(a, None).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    let limits = [0.05, 0.1, 0.3, 1.0, 2.0];
    println!(
        "worst overrun (elapsed - T) in ms over {} instances, per limit T and overall",
        instances.len()
    );
    table(&instances, &PLANNER_FAMILIES, &limits);
}
