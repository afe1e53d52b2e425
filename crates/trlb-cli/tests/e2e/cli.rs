//! The `trlb` binary: command forms of docs/cli.md, exit codes and messages.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::common::{demo_path, pair_args, stderr, trlb};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn demo_plans_and_checks() {
    let out = scratch("demo-plan.json");
    let o = trlb(&["demo", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("checked valid"), "{text}");
    let o = trlb(&["check", demo_path().to_str().unwrap(), out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn inspect_json_has_the_documented_keys() {
    for arg in pair_args("inspect_json_has_the_documented_keys", "disks", 0.5, 20, 0, 1) {
        inspect_json_keys(&arg);
    }
}

fn inspect_json_keys(arg: &str) {
    let o = trlb(&["inspect", arg, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["objects", "edges", "scc_sizes", "monotone", "lower_bound"] {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    assert_eq!(v["objects"], 20);
    let sizes: usize = v["scc_sizes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .sum();
    assert_eq!(sizes as u64, v["moving"].as_u64().unwrap());
}

#[test]
fn solve_writes_a_plan_that_check_accepts_and_a_tampered_one_it_rejects() {
    let test = "solve_writes_a_plan_that_check_accepts_and_a_tampered_one_it_rejects";
    for inst in pair_args(test, "disks", 0.4, 20, 2, 3) {
        solve_check_tamper(&inst);
    }
}

fn solve_check_tamper(inst: &str) {
    let plan = scratch("p.json");
    let o = trlb(&[
        "solve",
        inst,
        "--planner",
        "RBM-SP-BST",
        "--seed",
        "4",
        "-o",
        plan.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = trlb(&["check", inst, plan.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Drop the last action: some object is left off its goal.
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    v["actions"].as_array_mut().unwrap().pop();
    let bad = scratch("bad.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    let o = trlb(&["check", inst, bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("not at their goal"), "{}", stderr(&o));
}

#[test]
fn bad_input_exits_2_with_a_reason() {
    let malformed = scratch("malformed.json");
    std::fs::write(&malformed, "{\"format\": \"trlb-instance/1\", \"workspace\": ").unwrap();
    let overlapping = scratch("overlap.json");
    std::fs::write(
        &overlapping,
        r#"{"format":"trlb-instance/1","workspace":{"width":10,"height":10},"objects":[
            {"id":3,"shape":{"kind":"disc","radius":1},"start":[2,2,0],"goal":[7,7,0]},
            {"id":8,"shape":{"kind":"disc","radius":1},"start":[3,2,0],"goal":[2,7,0]}]}"#,
    )
    .unwrap();
    let demo = demo_path();
    let cases: [(Vec<&str>, &str); 4] = [
        (vec!["inspect", malformed.to_str().unwrap()], "malformed"),
        (
            vec!["inspect", overlapping.to_str().unwrap()],
            "objects 3 and 8 overlap",
        ),
        (
            vec!["solve", demo.to_str().unwrap(), "--planner", "XYZ"],
            "unknown planner",
        ),
        (vec!["inspect", "/nonexistent/file.json"], "cannot read"),
    ];
    for (args, needle) in cases {
        let o = trlb(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn solve_respects_its_time_limit() {
    // A hard dense instance with a short limit: either a plan or exit 1, never an overrun.
    let insts = pair_args("solve_respects_its_time_limit", "disks", 0.5, 100, 0, 1);
    for (inst, planner) in insts
        .iter()
        .flat_map(|i| ["RBM-SP-BST", "RBM-OPT-OS", "TBM-SP-ST"].map(|p| (i, p)))
    {
        let t = Instant::now();
        let o = trlb(&[
            "solve",
            inst,
            "--planner",
            planner,
            "--time-limit",
            "0.3",
            "-o",
            scratch("t.json").to_str().unwrap(),
        ]);
        let took = t.elapsed();
        assert!(
            matches!(o.status.code(), Some(0) | Some(1)),
            "{planner}: {}",
            stderr(&o)
        );
        // Generous margin for process start-up, loading and a loaded machine.
        assert!(
            took < Duration::from_secs_f64(0.3 + 1.5),
            "{planner} took {took:?}"
        );
    }
}

#[test]
fn convert_round_trips_a_pair() {
    for arg in pair_args("convert_round_trips_a_pair", "cuboids", 0.3, 10, 0, 1) {
        convert_round_trip(&arg);
    }
}

fn convert_round_trip(arg: &str) {
    let out = scratch("conv.json");
    let o = trlb(&["convert", arg, "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let again = scratch("conv2.json");
    let o = trlb(&["convert", out.to_str().unwrap(), "-o", again.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(&out).unwrap(),
        std::fs::read(Path::new(&again)).unwrap()
    );
}

#[test]
fn solve_respects_its_expansion_cap() {
    // The dense 5-disc pair needs many expansions: with a cap of 3 there is no plan, and the
    // reason names the limit.
    for inst in pair_args("solve_respects_its_expansion_cap", "disks", 0.5, 5, 0, 1) {
        expansion_cap(&inst);
    }
}

fn expansion_cap(inst: &str) {
    let o = trlb(&[
        "solve",
        inst,
        "--planner",
        "RBM-SP-BST",
        "--max-expansions",
        "3",
        "-o",
        scratch("cap.json").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("expansion limit"), "{}", stderr(&o));
    assert!(stderr(&o).contains("3 expansions"), "{}", stderr(&o));
}
