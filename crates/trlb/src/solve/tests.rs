//! `solve` on the tolerance seam (issue 31): an object whose start is its goal within the
//! tolerance, but whose start overlaps another object's goal by more than it, must move, under
//! every planner.

use proptest::prelude::*;

use crate::budget::Budget;
use crate::config::{PLANNER_FAMILIES, PlannerConfig};
use crate::model::{Instance, ObjectSpec, Workspace};
use crate::run::Status;

/// A disc of radius 10 (the reproduction).
fn disc(id: u64, start: (f64, f64), goal: (f64, f64)) -> ObjectSpec {
    crate::fixtures::disc_of(10.0, id, start, goal)
}

/// Every paper name, the families (our suffixes, `auto`) and the baselines.
fn every_planner() -> Vec<String> {
    let mut names: Vec<String> = PLANNER_FAMILIES.iter().map(|s| s.to_string()).collect();
    names.extend(crate::fixtures::paper_names());
    names
}

/// Solves `inst` with `name` under count caps (reproducible) and asserts a plan.
fn assert_solves(inst: &Instance, name: &str) -> usize {
    let config: PlannerConfig = name.parse().unwrap();
    let budget = Budget::with_time_limit_secs(20.0)
        .with_max_expansions(200)
        .with_max_iterations(2_000);
    let out = super::solve(inst, &config, 7, &budget).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(out.status, Status::Solved, "{name}: {:?}", out.stats);
    out.stats.actions
}

#[test]
fn an_object_at_its_goal_within_the_tolerance_that_is_in_the_way_moves_under_every_planner() {
    // Object 1's start is its goal within tol = 1e-5 but overlaps object 0's goal by 1.5e-5.
    let ws = Workspace {
        width: 100.0,
        height: 100.0,
    };
    let inst = Instance::new(
        None,
        ws,
        vec![
            disc(0, (20.0, 20.0), (69.999985, 50.0)),
            disc(1, (50.0, 50.0), (49.999991, 50.0)),
        ],
    )
    .unwrap();
    for name in every_planner() {
        assert!(assert_solves(&inst, &name) >= 2, "{name}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random near-goal starts: object 1's goal within the tolerance of its start, away from
    /// object 0's goal, which overlaps object 1's start by a random depth of up to twice the
    /// tolerance (the goals by at most the tolerance, so the table is valid). Every planner
    /// family returns a plan; before the fix every depth beyond the tolerance gave an invalid
    /// plan (exit 3).
    #[test]
    fn near_goal_perturbations_never_give_an_invalid_plan(
        depth in 0.0f64..2.0,
        off in 0.0f64..1.0,
        angle in 0.0f64..std::f64::consts::TAU,
        other in -1.0f64..1.0,
    ) {
        let tol = 1e-5; // 1e-7 x 100
        let ws = Workspace { width: 100.0, height: 100.0 };
        let c = (50.0, 50.0);
        let (u, v) = (angle.cos(), angle.sin());
        let d = 20.0 - depth * tol;
        // Goal depth = (depth - off) x tol: below the tolerance; off < 1: same pose.
        let lo = (depth - 0.99).max(0.0);
        let off = lo + off * (0.999 - lo);
        let objects = vec![
            disc(0, (15.0, 15.0), (c.0 + d * u, c.1 + d * v)),
            disc(1, c, (c.0 - off * tol * u, c.1 - off * tol * v)),
            // A second near-goal object, clear of everything: it may stay.
            disc(2, (85.0, 85.0), (85.0 + other * tol, 85.0)),
        ];
        let inst = Instance::new(None, ws, objects).unwrap();
        for name in PLANNER_FAMILIES {
            assert_solves(&inst, name);
        }
    }
}
