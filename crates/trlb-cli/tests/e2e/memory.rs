//! Memory stays bounded (issue 10): the search trees of every tree planner stop at their node
//! cap (and grow by at most one node an expansion, so an expansion cap bounds them too), and
//! every run reports the process's peak resident memory, solved or not.

use std::time::Duration;

use trlb::{Budget, Outcome, PlannerConfig, Status, solve};

use crate::common::{Source, sources, stderr, trlb};

/// Tree planners of every family, each with a dense pair it does not solve quickly (D=0.5
/// n=5 pair 0+1 needs hundreds of expansions or more; MCTS needs 20 moves or more).
const TREE_PLANNERS: [(&str, usize); 7] = [
    ("RBM-SP-ST", 5),
    ("RBM-SP-BST", 5),
    // The trees stop at the cap, then the discrete fallback does (its states are the nodes).
    ("RBM-SP-BST+fallback", 5),
    ("RBM-SP-BST-PP", 5),
    ("TBM-SP-BST", 5),
    ("fmRS-BiRRT", 5),
    ("MCTS", 20),
];

/// Far above what these runs use (tens of MiB), far below what an unbounded tree would take.
const GENEROUS: u64 = 4 << 30;

/// The pair of the D=0.5 n=5 cell that no tree planner solves in a few expansions: 0+1 of the
/// published files, 1+0 of the corpus (its 0+1 is solved by TBM-SP-BST in 18 expansions).
fn hard_pair(src: &Source, n: usize) -> (usize, usize) {
    if src.name == "corpus" && n == 5 {
        (1, 0)
    } else {
        (0, 1)
    }
}

fn run(src: &Source, name: &str, n: usize, nodes: usize, expansions: u64) -> Outcome {
    let (a, b) = hard_pair(src, n);
    let inst = src.pair("disks", 0.5, n, a, b);
    let config: PlannerConfig = name.parse().unwrap();
    // The caps, not the clock, must end these runs.
    let budget = Budget::with_time_limit(Duration::from_secs(120))
        .with_max_nodes(nodes)
        .with_max_expansions(expansions);
    solve(&inst, &config, 0, &budget).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn assert_peak_reported(name: &str, out: &Outcome) {
    let peak = out.stats.peak_rss_bytes;
    if cfg!(target_os = "linux") {
        let peak = peak.unwrap_or_else(|| panic!("{name}: no peak memory on Linux"));
        assert!(peak > 1 << 20 && peak < GENEROUS, "{name}: peak {peak} bytes");
    }
    if let Some(plan) = &out.plan {
        assert_eq!(plan.stats, out.stats, "{name}");
    }
}

#[test]
fn search_trees_stop_at_their_node_cap() {
    const CAP: usize = 40;
    let srcs = sources("search_trees_stop_at_their_node_cap");
    for (src, (name, n)) in srcs.iter().flat_map(|s| TREE_PLANNERS.map(|p| (s, p))) {
        let out = run(src, name, n, CAP, u64::MAX);
        assert_eq!(out.status, Status::NodeLimit, "{name}: {:?}", out.stats);
        assert!(out.plan.is_none(), "{name}");
        assert!(out.stats.tree_nodes <= CAP, "{name}: {:?}", out.stats);
        assert!(out.stats.expansions > 0, "{name}: {:?}", out.stats);
        assert_peak_reported(name, &out);
    }
}

#[test]
fn an_expansion_cap_bounds_the_trees_too() {
    const EXPANSIONS: u64 = 25;
    let srcs = sources("an_expansion_cap_bounds_the_trees_too");
    for (src, (name, n)) in srcs.iter().flat_map(|s| TREE_PLANNERS.map(|p| (s, p))) {
        let out = run(src, name, n, usize::MAX, EXPANSIONS);
        assert_eq!(out.status, Status::ExpansionLimit, "{name}: {:?}", out.stats);
        assert!(out.stats.expansions <= EXPANSIONS, "{name}: {:?}", out.stats);
        // At most one node an expansion, beyond the roots (two for bidirectional trees).
        assert!(
            out.stats.tree_nodes as u64 <= out.stats.expansions + 2,
            "{name}: {:?}",
            out.stats
        );
        assert_peak_reported(name, &out);
    }
}

#[test]
fn trlb_solve_reports_the_cap_reached_and_the_peak_memory() {
    let test = "trlb_solve_reports_the_cap_reached_and_the_peak_memory";
    for src in sources(test) {
        let (a, b) = hard_pair(&src, 5);
        let hard = src.pair_arg("disks", 0.5, 5, a, b);
        caps_and_peak_memory(&hard, &src.pair_arg("disks", 0.3, 10, 0, 1));
    }
}

fn caps_and_peak_memory(hard: &str, easy: &str) {
    let o = trlb(&[
        "solve",
        hard,
        "--planner",
        "RBM-SP-BST",
        "--max-tree-nodes",
        "30",
        "--time-limit",
        "120",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let nodes: usize = err
        .split(" tree nodes")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no tree node count in {err:?}"));
    assert!(err.contains("node limit") && nodes <= 30, "{err}");
    if cfg!(target_os = "linux") {
        let mib: f64 = err
            .split("peak memory ")
            .nth(1)
            .and_then(|s| s.split(" MiB").next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no peak memory in {err:?}"));
        assert!(mib > 1.0 && mib < (GENEROUS >> 20) as f64, "{err}");
    }

    // Solved: the summary on standard error has it; the plan file does not (it is a
    // process-wide measurement, and same-seed plan files must stay comparable).
    let dir = std::env::temp_dir().join(format!("trlb-e2e-memory-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan = dir.join("plan.json");
    let o = trlb(&["solve", easy, "-o", plan.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains(" actions (") && err.contains("tree nodes"), "{err}");
    assert_eq!(err.contains("peak memory"), cfg!(target_os = "linux"), "{err}");
    let text = std::fs::read_to_string(&plan).unwrap();
    assert!(
        text.contains("\"time_s\"") && !text.contains("peak_rss"),
        "{text}"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|f| f != "plan.json")
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
