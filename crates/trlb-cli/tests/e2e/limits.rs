//! Limits that hold (issue 10): every planner family returns within its time limit plus a
//! generous margin on hard shared instances (the tight figures are measured by
//! `examples/limits.rs`, not asserted: machines are noisy).

use std::time::{Duration, Instant};

use trlb::PLANNER_FAMILIES;
use trlb::{Budget, Status, solve};

use crate::common::{pair_args, sources, stderr, trlb};

const MARGIN: Duration = Duration::from_millis(500);

#[test]
fn every_planner_family_returns_within_its_time_limit() {
    let mut instances = Vec::new();
    for src in sources("every_planner_family_returns_within_its_time_limit") {
        for n in [100, 5] {
            let what = format!("{} disks D=0.5 n={n} 0+1", src.name);
            instances.push((src.pair("disks", 0.5, n, 0, 1), what));
        }
    }
    for (inst, what) in &instances {
        for planner in PLANNER_FAMILIES {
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

#[test]
fn the_cli_keeps_its_time_limit_and_says_why_there_is_no_plan() {
    // The whole command (start-up, reading, planning, validation, writing) within the limit
    // plus the margin; exit 0 with a plan, or exit 1 with a one-line reason.
    let test = "the_cli_keeps_its_time_limit_and_says_why_there_is_no_plan";
    let args = pair_args(test, "disks", 0.5, 100, 0, 1);
    let out_file = std::env::temp_dir().join(format!("trlb-limits-{}.json", std::process::id()));
    let limit = 0.3;
    for (arg, planner) in args.iter().flat_map(|a| PLANNER_FAMILIES.map(|p| (a, p))) {
        let t0 = Instant::now();
        let out = trlb(&[
            "solve",
            arg,
            "--planner",
            planner,
            "--time-limit",
            &limit.to_string(),
            "-o",
            out_file.to_str().unwrap(),
        ]);
        let took = t0.elapsed();
        assert!(
            took <= Duration::from_secs_f64(limit) + MARGIN,
            "trlb solve --planner {planner} --time-limit {limit} took {took:?}"
        );
        let err = stderr(&out);
        match out.status.code() {
            Some(0) => assert!(out_file.exists(), "{planner}: exit 0 without a plan file"),
            Some(1) => assert!(
                err.starts_with("trlb: no plan: ")
                    && err.contains(planner)
                    && err.trim_end().lines().count() == 1,
                "{planner}: {err}"
            ),
            other => panic!("{planner}: exit {other:?}: {err}"),
        }
        std::fs::remove_file(&out_file).ok();
    }
}

/// One budget: an expansion cap holds for every family, the `+fallback` phase of the default
/// included (it counts on from the tree phase's expansions), and a node cap likewise.
#[test]
fn every_planner_family_stops_at_its_expansion_and_node_caps() {
    for src in sources("every_planner_family_stops_at_its_expansion_and_node_caps") {
        // Hard for every family within these caps (see memory.rs for the corpus's pair).
        let (a, b) = if src.name == "corpus" { (1, 0) } else { (0, 1) };
        let inst = src.pair("disks", 0.5, 5, a, b);
        for planner in PLANNER_FAMILIES {
            let config: trlb::PlannerConfig = planner.parse().unwrap();
            let out = solve(&inst, &config, 0, &Budget::unlimited().with_max_expansions(25)).unwrap();
            // MCTS may find every action impossible first (its own end, not a limit).
            let ended = [Status::Solved, Status::ExpansionLimit, Status::AttemptsExhausted];
            assert!(ended.contains(&out.status), "{planner}: {:?}", out.stats);
            assert!(out.stats.expansions <= 25, "{planner}: {:?}", out.stats);
            let out = solve(&inst, &config, 0, &Budget::unlimited().with_max_nodes(30)).unwrap();
            // One-shot planners hold one node: they end on their attempts instead.
            let ended = [Status::Solved, Status::NodeLimit, Status::AttemptsExhausted];
            assert!(ended.contains(&out.status), "{planner}: {:?}", out.stats);
            assert!(out.stats.tree_nodes <= 30, "{planner}: {:?}", out.stats);
        }
    }
}

/// Without a deadline the lower bound is bounded by its own effort cap only: the same on
/// every machine, and the same as inspect's.
#[test]
fn the_lower_bound_of_an_unlimited_run_does_not_depend_on_the_clock() {
    for (inst, what) in crate::common::pairs(
        "lower_bound_does_not_depend_on_the_clock",
        "disks",
        0.5,
        100,
        0,
        1,
    ) {
        let config: trlb::PlannerConfig = "RBM-SP-BST-PP".parse().unwrap();
        let a = solve(&inst, &config, 0, &Budget::unlimited().with_max_expansions(1)).unwrap();
        let b = solve(&inst, &config, 0, &Budget::unlimited().with_max_expansions(1)).unwrap();
        assert_eq!(
            (a.stats.lower_bound, a.stats.lower_bound_exact),
            (b.stats.lower_bound, b.stats.lower_bound_exact),
            "{what}"
        );
        let facts = trlb::inspect(&inst, &Budget::unlimited());
        assert_eq!(a.stats.lower_bound, facts.lower_bound.value, "{what}");
    }
}

/// SIGINT stops `trlb solve` long before its time limit: exit 130, saying so (`auto` on a
/// dense 60-disc table improves for its whole limit otherwise).
#[test]
fn sigint_stops_a_solve_with_exit_130() {
    use std::process::{Command, Stdio};
    let dir = std::env::temp_dir().join(format!("trlb-sigint-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (inst, plan) = (dir.join("dense.json"), dir.join("plan.json"));
    let made = trlb(&["generate", "discs:n=60:density=0.6", "-o", inst.to_str().unwrap()]);
    assert!(made.status.success(), "{}", stderr(&made));
    let child = Command::new(env!("CARGO_BIN_EXE_trlb"))
        .args(["solve", inst.to_str().unwrap(), "--time-limit", "60", "-o"])
        .arg(&plan)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let t0 = Instant::now();
    let sent = Command::new("kill")
        .args(["-s", "INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    // Far below the 60 s limit (a generous bound: the stop itself takes milliseconds).
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted (SIGINT or SIGTERM)") || err.contains("cancelled"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `--max-checks` caps the run's collision tests: below what a plan needs it is the status
/// `check_limit` (exit 1, said so), above it the same plan as without the cap.
#[test]
fn the_collision_test_cap_of_the_cli_is_its_own_limit() {
    let demo = crate::common::demo_path();
    let demo = demo.to_str().unwrap();
    let capped = trlb(&["solve", demo, "--planner", "RBM-SP-BST", "--max-checks", "5"]);
    assert_eq!(capped.status.code(), Some(1), "{}", stderr(&capped));
    assert!(
        stderr(&capped).starts_with("trlb: no plan: no plan found within the collision-test limit"),
        "{}",
        stderr(&capped)
    );
    let plan = |extra: &[&str]| {
        let mut args = vec!["solve", demo, "--planner", "RBM-SP-BST"];
        args.extend_from_slice(extra);
        let out = trlb(&args);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["actions"].clone()
    };
    assert_eq!(plan(&["--max-checks", "1000000"]), plan(&[]));
}

/// `--max-states` caps the states of the searches inside local-planner calls (RBM's
/// running-buffer search here): a cap of one ends RBM-SP-BST on a dense table with
/// `state_limit` (exit 1, said so), a cap far above what it needs gives the plan of no cap.
#[test]
fn the_search_state_cap_of_the_cli_is_its_own_limit() {
    let dir = std::env::temp_dir().join(format!("trlb-states-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let table = dir.join("dense.json");
    let table = table.to_str().unwrap();
    let made = trlb(&["generate", "discs:n=20:density=0.6", "--seed", "3", "-o", table]);
    assert_eq!(made.status.code(), Some(0), "{}", stderr(&made));
    let capped = trlb(&["solve", table, "--planner", "RBM-SP-BST", "--max-states", "1"]);
    assert_eq!(capped.status.code(), Some(1), "{}", stderr(&capped));
    assert!(
        stderr(&capped).starts_with("trlb: no plan: no plan found within the search-state limit"),
        "{}",
        stderr(&capped)
    );
    let plan = |extra: &[&str]| {
        let mut args = vec![
            "solve",
            table,
            "--planner",
            "RBM-SP-BST",
            "--max-expansions",
            "50",
        ];
        args.extend_from_slice(extra);
        let out = trlb(&args);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_default();
        (out.status.code(), v["actions"].clone())
    };
    assert_eq!(plan(&["--max-states", "1000000000"]), plan(&[]));
    std::fs::remove_dir_all(&dir).ok();
}
