//! Limits that hold (issue 10): every planner family returns within its time limit plus a
//! generous margin on hard shared instances (the tight figures are measured by
//! `examples/limits.rs`, not asserted: machines are noisy).

use std::time::{Duration, Instant};

use trlb::{Budget, Status, solve};

use crate::common::trlb_pair;

/// One planner of each family.
pub const FAMILIES: [&str; 8] = [
    "RBM-SP-OS",
    "RBM-OPT-OS",
    "RBM-SP-ST",
    "RBM-SP-BST",
    "RBM-SP-BST-PP",
    "RBM-SP-BST-FB",
    "fmRS-BiRRT",
    "MCTS",
];

const MARGIN: Duration = Duration::from_millis(500);

#[test]
fn every_planner_family_returns_within_its_time_limit() {
    let instances = [
        (trlb_pair("disks", 0.5, 100, 0, 1), "disks D=0.5 n=100 0+1"),
        (trlb_pair("disks", 0.5, 5, 0, 1), "disks D=0.5 n=5 0+1"),
    ];
    for (inst, what) in &instances {
        for planner in FAMILIES {
            let config: trlb::PlannerConfig = planner.parse().unwrap();
            for t in [0.05, 0.3] {
                let limit = Duration::from_secs_f64(t);
                let t0 = Instant::now();
                let out = solve(inst, &config, 0, &Budget::with_time_limit(limit))
                    .unwrap_or_else(|e| panic!("{planner} on {what}: {e}"));
                let took = t0.elapsed();
                assert!(
                    took <= limit + MARGIN,
                    "{planner} on {what} with a limit of {t} s took {took:?}"
                );
                // Either a (validated) plan, or a status saying why not.
                match out.status {
                    Status::Solved => assert!(out.plan.is_some(), "{planner} on {what}"),
                    other => assert!(
                        out.plan.is_none() && !other.describe().is_empty(),
                        "{planner} on {what}: {other:?} with a plan"
                    ),
                }
            }
        }
    }
}
