//! The planner `optimal` (issue 28) through the binary: its claims in the plan file, and the
//! typed refusal of a table larger than it takes.

use crate::common::{stderr, trlb};

#[test]
fn optimal_solves_a_small_table_with_its_claims_and_refuses_a_large_one() {
    let dir = std::env::temp_dir().join(format!("trlb-optimal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (inst, plan) = (dir.join("six.json"), dir.join("plan.json"));
    let (inst, plan) = (inst.to_str().unwrap(), plan.to_str().unwrap());
    let out = trlb(&["generate", "discs:n=6:density=0.3", "--seed", "2", "-o", inst]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let out = trlb(&[
        "solve",
        inst,
        "--planner",
        "optimal",
        "--time-limit",
        "60",
        "-o",
        plan,
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(plan).unwrap()).unwrap();
    let st = &v["stats"];
    assert_eq!(st["planner"], "optimal");
    // A sparse table of six: closed at weight 1, and its length is the candidates' bound.
    assert_eq!(st["optimal_among_candidates"], true, "{st}");
    assert_eq!(st["candidate_lower_bound"], st["actions"]);
    assert!(st["candidate_level"].as_u64().is_some());
    assert!(st["lower_bound"].as_u64() <= st["actions"].as_u64());
    let out = trlb(&["check", inst, plan]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // Other planners' plan files carry none of the candidate claims.
    let out = trlb(&["solve", inst, "--planner", "RBM-SP-BST", "-o", plan]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(plan).unwrap()).unwrap();
    assert!(
        v["stats"].get("candidate_lower_bound").is_none(),
        "{}",
        v["stats"]
    );
    // Seventeen objects: bad input (exit 2) naming the planner and the sizes.
    let big = dir.join("big.json");
    let big = big.to_str().unwrap();
    let out = trlb(&["generate", "discs:n=17:density=0.3", "-o", big]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let out = trlb(&["solve", big, "--planner", "optimal"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("planner optimal takes tables of at most 16 objects; the instance has 17"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `auto`'s optimal-search step (issue 28): on 5 discs at density 0.5 (seed 7) it proves
/// `auto`'s 7-action plan shortest among the candidates (lower bound 6), and the plan file
/// and the bench record carry the claim; cut by an expansion cap, the plan file carries none.
/// `optimal@weighted` is refused as a planner name (exit 2).
#[test]
fn auto_plan_files_and_records_carry_the_optimal_search_claim() {
    let dir = std::env::temp_dir().join(format!("trlb-auto-claim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = |f: &str| dir.join(f).to_str().unwrap().to_string();
    let (inst, plan, runs) = (path("five.json"), path("plan.json"), path("runs.jsonl"));
    let out = trlb(&["generate", "discs:n=5:density=0.5", "--seed", "7", "-o", &inst]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let stats = |args: &[&str]| {
        let out = trlb(&[&["solve", inst.as_str(), "-o", plan.as_str()], args].concat());
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
        v["stats"].clone()
    };
    let st = stats(&["--time-limit", "60"]);
    assert_eq!(
        (st["planner"].as_str(), st["actions"].as_u64()),
        (Some("auto"), Some(7)),
        "{st}"
    );
    assert_eq!(st["proven_optimal"], false, "{st}");
    assert_eq!(st["optimal_among_candidates"], true, "{st}");
    assert_eq!(st["candidate_lower_bound"], st["actions"]);
    assert_eq!(st["candidate_level"], 3);
    let st = stats(&["--max-expansions", "100"]);
    assert_eq!(st["actions"], 7, "{st}");
    assert!(st.get("optimal_among_candidates").is_none(), "{st}");
    assert!(st.get("candidate_lower_bound").is_none(), "{st}");
    let out = trlb(&[
        "bench",
        "discs:n=5:density=0.5:seed=7",
        "--time-limit",
        "60",
        "--jobs",
        "1",
        "-q",
        "-o",
        &runs,
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let r: serde_json::Value = serde_json::from_str(std::fs::read_to_string(&runs).unwrap().trim()).unwrap();
    assert_eq!(
        (
            r["optimal_among_candidates"].as_bool(),
            r["candidate_level"].as_u64()
        ),
        (Some(true), Some(3)),
        "{r}"
    );
    let out = trlb(&["solve", &inst, "--planner", "optimal@weighted"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("optimal minimises actions, not weighted actions"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).ok();
}
