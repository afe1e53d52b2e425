//! Time limits on large generated instances (issue 15): the whole `trlb solve` command returns
//! within the limit plus a generous margin, whether it plans, gives up, or cannot even read
//! the instance in time; absurd limits are refused, not a panic. Needs no shared files (the
//! tight figures come from `examples/limits.rs`).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use trlb::generate::{GeneratorSpec, generate};
use trlb::{Budget, PlannerConfig, Status, solve};

use crate::common::{demo_path, stderr, trlb};

/// Generous: debug builds on a shared machine.
const MARGIN: Duration = Duration::from_millis(1000);

fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("trlb-large-limits-{}-{name}", std::process::id()))
}

/// (instance, file) for 2000 dense discs and a 20,000-disc lattice; the files are the
/// calling test's own (tests run in parallel and remove them).
fn large(test: &str) -> Vec<(trlb::Instance, PathBuf)> {
    ["discs:n=2000:density=0.5", "lattice:n=20000:density=0.5"]
        .iter()
        .enumerate()
        .map(|(k, spec)| {
            let spec: GeneratorSpec = spec.parse().unwrap();
            let inst = generate(&spec.with_seed(2)).unwrap();
            let path = scratch(&format!("{test}-{k}.json"));
            std::fs::write(&path, trlb_io::instance_to_json(&inst)).unwrap();
            (inst, path)
        })
        .collect()
}

#[test]
fn solve_on_large_instances_keeps_the_time_limit_end_to_end() {
    let limit = 0.3;
    let out_file = scratch("plan.json");
    for (inst, path) in large("end-to-end") {
        for planner in [trlb::DEFAULT_PLANNER, "RBM-SP-ST", "TBM-SP-BST", "RO-OPT-BST"] {
            // The library alone.
            let config: PlannerConfig = planner.parse().unwrap();
            let t0 = Instant::now();
            let out = solve(
                &inst,
                &config,
                0,
                &Budget::with_time_limit(Duration::from_secs_f64(limit)),
            )
            .unwrap();
            let took = t0.elapsed();
            assert!(
                took <= Duration::from_secs_f64(limit) + MARGIN,
                "{planner} on {} objects: solve took {took:?}",
                inst.len()
            );
            if out.status == Status::Solved {
                trlb::validate(&inst, &out.plan.unwrap().actions).unwrap();
            }
            // The whole command, reading and writing included.
            let t0 = Instant::now();
            let o = trlb(&[
                "solve",
                path.to_str().unwrap(),
                "--planner",
                planner,
                "--time-limit",
                &limit.to_string(),
                "-o",
                out_file.to_str().unwrap(),
            ]);
            let took = t0.elapsed();
            let err = stderr(&o);
            assert!(
                took <= Duration::from_secs_f64(limit) + MARGIN,
                "trlb solve --planner {planner} on {} objects took {took:?}: {err}",
                inst.len()
            );
            match o.status.code() {
                Some(0) => assert!(out_file.exists(), "{planner}: exit 0 without a plan"),
                Some(1) => assert!(
                    err.starts_with("trlb: no plan: ") && err.trim_end().lines().count() == 1,
                    "{planner}: {err}"
                ),
                other => panic!("{planner}: exit {other:?}: {err}"),
            }
            std::fs::remove_file(&out_file).ok();
        }
        std::fs::remove_file(&path).ok();
    }
}

#[test]
fn a_limit_shorter_than_reading_ends_with_a_reason_not_a_late_plan() {
    let (_, path) = large("reading").pop().unwrap();
    let o = trlb(&["solve", path.to_str().unwrap(), "--time-limit", "0.001"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(o.stdout.is_empty(), "no plan on standard output");
    assert!(
        err.contains("time limit hit while reading and validating the instance"),
        "{err}"
    );
    std::fs::remove_file(&path).ok();
}

#[test]
fn absurd_time_limits_are_refused_without_a_panic_or_an_empty_file() {
    let demo = demo_path();
    let demo = demo.to_str().unwrap();
    for t in ["1e300", "18446744073709551616"] {
        let o = trlb(&["solve", demo, "--time-limit", t]);
        assert_eq!(o.status.code(), Some(2), "solve {t}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("--time-limit must be at most 1e9 seconds"),
            "{}",
            stderr(&o)
        );
        let out = scratch("bench.jsonl");
        let o = trlb(&[
            "bench",
            "discs:n=5",
            "--time-limit",
            t,
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "bench {t}: {}", stderr(&o));
        assert!(!out.exists(), "bench {t} left an output file");
    }
}
