//! Primitive-plan speed on the real dependency graphs of the shared TRLB disc instances.
//!
//! `cargo run --release -p trlb-cli --example primitive_real [DENSITY] [PAIRS]`
//!
//! For each object count of the density's folder and the pairs (0,1), (2,3), ...: builds the
//! start-to-goal dependency graph and times one RBM call (fresh planner, no cache), one TBM
//! call and the exact lower bound, each with a 10 s budget. Prints per n the largest
//! component, median and maximum times, the minimum running buffer found and how many results
//! were exact.

use std::time::{Duration, Instant};

use trlb::graph::{Digraph, action_lower_bound, strongly_connected_components};
use trlb::primitive::{PrimitiveKind, PrimitiveOptions, PrimitivePlanner};
use trlb::{Budget, Side, dependency_graph, rng_from_seed};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let density = args.next().unwrap_or_else(|| "0.5".into());
    let pairs: usize = args.next().map_or(10, |p| p.parse().expect("PAIRS is a number"));
    // The published files ($TRLB_BENCHMARKS, else ../shared/benchmarks beside the checkout);
    // TRLB_BENCHMARKS=tests/corpus runs it on the project's own corpus.
    let root = std::env::var_os("TRLB_BENCHMARKS")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/benchmarks").into())
        .join(format!("trlb/disks/D={density}"));
    let ns = object_counts(&root);
    println!(
        "| n | largest SCC | RBM median ms | RBM max ms | MRB | RBM exact | TBM median ms | TBM max ms | TBM exact | LB median ms | LB exact |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for n in ns {
        let (mut rbm_t, mut tbm_t, mut lb_t) = (Vec::new(), Vec::new(), Vec::new());
        let (mut mrb, mut scc, mut rbm_exact, mut tbm_exact, mut lb_exact) = (Vec::new(), 0, 0, 0, 0);
        for k in 0..pairs {
            let dir = root.join(format!("n={n}"));
            let arg = format!(
                "{}+{}",
                dir.join(format!("{}_{n}_{density}.json", 2 * k)).display(),
                dir.join(format!("{}_{n}_{density}.json", 2 * k + 1)).display()
            );
            let inst = trlb_io::load_instance(&arg, None).unwrap_or_else(|e| panic!("{e}"));
            let (_, g) = dependency_graph(
                &inst,
                &inst.arrangement(Side::Start),
                &inst.arrangement(Side::Goal),
            );
            scc = scc.max(
                strongly_connected_components(&g)
                    .iter()
                    .map(Vec::len)
                    .max()
                    .unwrap_or(0),
            );
            let m = measure(&g, k as u64);
            rbm_t.push(m.rbm_ms);
            mrb.push(m.running_buffer);
            rbm_exact += usize::from(m.rbm_exact);
            tbm_t.push(m.tbm_ms);
            tbm_exact += usize::from(m.tbm_exact);
            lb_t.push(m.lb_ms);
            lb_exact += usize::from(m.lb_exact);
        }
        let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        println!(
            "| {n} | {scc} | {:.3} | {:.3} | {}–{} | {rbm_exact}/{pairs} | {:.3} | {:.3} | {tbm_exact}/{pairs} | {:.3} | {lb_exact}/{pairs} |",
            median(&mut rbm_t.clone()),
            max(&rbm_t),
            mrb.iter().min().unwrap(),
            mrb.iter().max().unwrap(),
            median(&mut tbm_t.clone()),
            max(&tbm_t),
            median(&mut lb_t.clone()),
        );
    }
}

/// The `n=` folders under `root`, by object count.
fn object_counts(root: &std::path::Path) -> Vec<usize> {
    let mut ns: Vec<usize> = std::fs::read_dir(root)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (set TRLB_BENCHMARKS to a folder with trlb/disks/)",
                root.display()
            )
        })
        .filter_map(|e| e.ok()?.file_name().to_str()?.strip_prefix("n=")?.parse().ok())
        .collect();
    ns.sort_unstable();
    ns
}

/// One graph's timings (milliseconds) and results.
struct Measured {
    rbm_ms: f64,
    running_buffer: usize,
    rbm_exact: bool,
    tbm_ms: f64,
    tbm_exact: bool,
    lb_ms: f64,
    lb_exact: bool,
}

/// Times one RBM call, one TBM call (fresh planners, seed `seed`, no state cap) and the
/// exact lower bound on `g`, each with a 10 s budget.
fn measure(g: &Digraph, seed: u64) -> Measured {
    let budget = || Budget::with_time_limit(Duration::from_secs(10));
    let options = PrimitiveOptions {
        max_states: usize::MAX,
    };
    let ms = |t: Instant| t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let rbm = PrimitivePlanner::new(PrimitiveKind::Rbm, options).plan(g, &mut rng_from_seed(seed), &budget());
    let rbm_ms = ms(t);
    let t = Instant::now();
    let tbm = PrimitivePlanner::new(PrimitiveKind::Tbm, options).plan(g, &mut rng_from_seed(seed), &budget());
    let tbm_ms = ms(t);
    let t = Instant::now();
    let lb = action_lower_bound(g, &budget());
    Measured {
        rbm_ms,
        running_buffer: rbm.running_buffer,
        rbm_exact: rbm.optimal,
        tbm_ms,
        tbm_exact: tbm.optimal,
        lb_ms: ms(t),
        lb_exact: lb.exact,
    }
}
