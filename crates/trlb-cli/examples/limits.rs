//! How closely every planner family keeps its time limit (issue 10: T + 50 ms).
//!
//!     cargo run --release -p trlb-cli --example limits [BENCHMARKS_DIR]
//!
//! Runs each family with limits T in {0.05, 0.1, 0.3, 1.0} s on hard shared instances (discs
//! D=0.5 n=100, the dense n=5 pairs) and prints, per planner, the worst overrun
//! `elapsed - T` of the `solve` call (negative: it always finished early) and how many runs
//! were solved.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use trlb::{Budget, PlannerConfig, Status, solve};

const FAMILIES: [&str; 8] = [
    "RBM-SP-OS",
    "RBM-OPT-OS",
    "RBM-SP-ST",
    "RBM-SP-BST",
    "RBM-SP-BST-PP",
    "RBM-SP-BST-FB",
    "fmRS-BiRRT",
    "MCTS",
];

fn main() {
    let root = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/benchmarks")));
    let pair = |n: usize, a: usize, b: usize| {
        let dir = root.join(format!("trlb/disks/D=0.5/n={n}"));
        format!(
            "{}+{}",
            dir.join(format!("{a}_{n}_0.5.json")).display(),
            dir.join(format!("{b}_{n}_0.5.json")).display()
        )
    };
    let args = [pair(100, 0, 1), pair(5, 0, 1), pair(5, 2, 3)];
    let instances: Vec<_> = args
        .iter()
        .map(|a| trlb_io::load_instance(a, None).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    let limits = [0.05, 0.1, 0.3, 1.0];
    println!(
        "{:<15} {:>6} {:>17} {:>8}   (over {} instances x limits {:?} s)",
        "planner",
        "runs",
        "worst overrun ms",
        "solved",
        instances.len(),
        limits
    );
    let mut worst_all = f64::NEG_INFINITY;
    for name in FAMILIES {
        let config: PlannerConfig = name.parse().unwrap();
        let (mut worst, mut runs, mut solved) = (f64::NEG_INFINITY, 0, 0);
        for inst in &instances {
            for &t in &limits {
                let t0 = Instant::now();
                let out = solve(
                    inst,
                    &config,
                    0,
                    &Budget::with_time_limit(Duration::from_secs_f64(t)),
                )
                .unwrap_or_else(|e| panic!("{name}: {e}"));
                let over = t0.elapsed().as_secs_f64() - t;
                worst = worst.max(over);
                runs += 1;
                solved += usize::from(out.status == Status::Solved);
            }
        }
        worst_all = worst_all.max(worst);
        println!("{name:<15} {runs:>6} {:>17.1} {solved:>8}", worst * 1e3);
    }
    println!("worst overrun of all: {:.1} ms", worst_all * 1e3);
}
