//! `auto`, the anytime default (issue 17): first plan, improvement, certificate, through the
//! binary and the library on real instances.

use trlb::{Budget, Status, solve};

use crate::common::{pair_args, pairs, stderr, trlb};

/// The plan file's stats of a `trlb solve` run.
fn solve_stats(arg: &str, extra: &[&str], file: &std::path::Path) -> (serde_json::Value, String) {
    let mut args = vec!["solve", arg, "--seed", "3", "-o", file.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = trlb(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    (v["stats"].clone(), stderr(&out))
}

#[test]
fn first_plan_then_better_plans_with_a_certificate() {
    let dir = std::env::temp_dir().join(format!("trlb-anytime-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (full, first) = (dir.join("full.json"), dir.join("first.json"));
    for arg in pair_args(
        "first_plan_then_better_plans_with_a_certificate",
        "disks",
        0.5,
        40,
        0,
        1,
    ) {
        let (f, report) = solve_stats(&arg, &[], &full);
        let (p, _) = solve_stats(&arg, &["--first-plan"], &first);
        assert_eq!(f["planner"], "auto");
        let trace = f["improvements"].as_array().unwrap();
        let actions: Vec<u64> = trace.iter().map(|i| i["actions"].as_u64().unwrap()).collect();
        assert!(actions.windows(2).all(|w| w[1] < w[0]), "{arg}: {actions:?}");
        assert_eq!(actions.last().copied(), f["actions"].as_u64());
        // --first-plan gives the trace's first plan, and the final one is never worse.
        assert_eq!(p["improvements"].as_array().unwrap().len(), 1);
        assert_eq!(p["actions"].as_u64(), Some(actions[0]), "{arg}");
        assert!(f["actions"].as_u64() <= p["actions"].as_u64());
        // The certificate, consistent in the file and on the report line.
        let (a, lb) = (f["actions"].as_f64().unwrap(), f["lower_bound"].as_f64().unwrap());
        assert!((f["gap"].as_f64().unwrap() - (a - lb) / lb).abs() < 1e-12);
        assert_eq!(f["proven_optimal"].as_bool(), Some(a == lb));
        let said = if a == lb {
            "proven optimal".to_string()
        } else {
            "gap ".to_string()
        };
        assert!(
            report.contains(&format!("lower bound {lb}")) && report.contains(&said),
            "{report}"
        );
        for plan in [&full, &first] {
            let out = trlb(&["check", &arg, plan.to_str().unwrap()]);
            assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn same_seed_and_expansion_cap_give_the_same_plan() {
    for (inst, what) in pairs(
        "same_seed_and_expansion_cap_give_the_same_plan",
        "disks",
        0.5,
        40,
        2,
        3,
    ) {
        let config = trlb::PlannerConfig::default();
        let budget = || Budget::unlimited().with_max_expansions(300);
        let a = solve(&inst, &config, 9, &budget()).unwrap();
        let b = solve(&inst, &config, 9, &budget()).unwrap();
        assert_eq!(a.status, b.status, "{what}");
        assert!(a.stats.expansions <= 300, "{what}: {:?}", a.stats);
        let actions = |o: &trlb::Outcome| o.plan.as_ref().map(|p| p.actions.clone());
        assert_eq!(actions(&a), actions(&b), "{what}");
        let by = |o: &trlb::Outcome| {
            o.stats
                .improvements
                .iter()
                .map(|i| (i.actions, i.by.clone()))
                .collect::<Vec<_>>()
        };
        assert_eq!(by(&a), by(&b), "{what}");
    }
}

#[test]
fn a_dense_table_gets_a_plan_that_auto_then_shortens() {
    // Density 0.6, where the fixed pipeline needs seconds: auto's first plan comes from PP.
    let spec: trlb::generate::GeneratorSpec = "discs:n=30:density=0.6:seed=2".parse().unwrap();
    let inst = trlb::generate::generate(&spec).unwrap();
    let out = solve(
        &inst,
        &trlb::PlannerConfig::default(),
        0,
        &Budget::with_time_limit_secs(20.0),
    )
    .unwrap();
    assert_eq!(out.status, Status::Solved);
    let st = &out.stats;
    assert!(st.improvements.len() >= 2, "{st:?}");
    assert!(st.improvements[0].by.contains("PP"), "{st:?}");
    assert!(st.actions < st.improvements[0].actions);
    assert!(trlb::validate(&inst, &out.plan.unwrap().actions).is_ok());
}

/// Issue 31 item 9: under `@travel` meeting the action bound does not end the improvement
/// phase (it used to stop at the first 6-action plan, travel 49.2, on the demo where MCTS@travel
/// finds 47.7 with as many actions); it goes on to the limit or its patience. Count caps
/// only, so the figures do not depend on the machine.
#[test]
fn auto_at_travel_improves_past_the_action_bound() {
    let inst = trlb_io::load_instance(crate::common::demo_path().to_str().unwrap(), None).unwrap();
    let budget = Budget::unlimited()
        .with_max_expansions(60)
        .with_max_iterations(4000);
    let run = |name: &str| {
        let out = solve(&inst, &name.parse().unwrap(), 0, &budget).unwrap();
        assert_eq!(out.status, Status::Solved, "{name}");
        out.stats
    };
    let (auto, mcts) = (run("auto@travel"), run("MCTS@travel"));
    assert_eq!(auto.actions, auto.lower_bound, "the action bound is met");
    assert!(
        auto.travel < mcts.travel - 0.5,
        "auto {} vs MCTS {}",
        auto.travel,
        mcts.travel
    );
    // Improvements after the first plan and its travel pass: the bound did not stop it.
    assert!(
        auto.improvements
            .iter()
            .any(|i| i.by.starts_with("re-plan") || i.by.starts_with("window")),
        "{:?}",
        auto.improvements
    );
}
