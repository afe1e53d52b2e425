//! Objectives, the robot model and the execution figures through the binary (docs/cli.md,
//! docs/formats.md "Execution figures").

use std::collections::HashMap;
use std::path::PathBuf;

use crate::common::{demo_path, stderr, trlb};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Travel recomputed from the files alone, as docs/formats.md defines it.
fn travel_from_files(instance: &serde_json::Value, plan: &serde_json::Value, home: (f64, f64)) -> f64 {
    let mut at: HashMap<u64, (f64, f64)> = instance["objects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            let s = &o["start"];
            (
                o["id"].as_u64().unwrap(),
                (s[0].as_f64().unwrap(), s[1].as_f64().unwrap()),
            )
        })
        .collect();
    let d = |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
    let (mut here, mut sum) = (home, 0.0);
    for a in plan["actions"].as_array().unwrap() {
        let id = a["object"].as_u64().unwrap();
        let to = (a["to"][0].as_f64().unwrap(), a["to"][1].as_f64().unwrap());
        sum += d(here, at[&id]) + d(at[&id], to);
        at.insert(id, to);
        here = to;
    }
    sum + d(here, home)
}

fn figure(line: &str, key: &str) -> f64 {
    let rest = &line[line.find(key).unwrap_or_else(|| panic!("{key} in {line}")) + key.len()..];
    rest.trim_start()
        .split([',', ' ', '\n'])
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn check_prints_the_travel_anyone_can_recompute() {
    let demo = demo_path();
    let inst = json(&demo);
    for (objective, flags) in [
        ("actions", vec![]),
        ("travel", vec!["--home", "-1,2", "--speed", "2"]),
    ] {
        let plan_path = scratch(&format!("plan-{objective}.json"));
        let mut args = vec![
            "solve",
            demo.to_str().unwrap(),
            "--objective",
            objective,
            "-o",
            plan_path.to_str().unwrap(),
        ];
        args.extend(&flags);
        let o = trlb(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let plan = json(&plan_path);
        let mut check = vec!["check", demo.to_str().unwrap(), plan_path.to_str().unwrap()];
        check.extend(&flags);
        let o = trlb(&check);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        let home = if flags.is_empty() { (5.0, 0.0) } else { (-1.0, 2.0) };
        let speed = 2.0;
        let want = travel_from_files(&inst, &plan, home);
        let printed = figure(&out, "travel ");
        assert!(
            (printed - want).abs() <= 1e-9 * want,
            "{printed} vs {want}: {out}"
        );
        let stats = &plan["stats"];
        assert!((stats["travel"].as_f64().unwrap() - want).abs() <= 1e-9 * want);
        let actions = plan["actions"].as_array().unwrap().len() as f64;
        if flags.is_empty() {
            // The demo has no unit: without a speed given no time is invented (issue 32).
            assert!(out.contains("execution time unknown (no unit or speed)"), "{out}");
            assert_eq!(stats["execution_time_s"], serde_json::Value::Null);
        } else {
            let time = figure(&out, "execution time ");
            assert!(
                (time - (want / speed + 2.0 * actions)).abs() <= 1e-9 * time,
                "{out}"
            );
        }
        assert_eq!(figure(&out, "weighted actions "), actions);
        let name = stats["planner"].as_str().unwrap();
        assert_eq!(
            name,
            if objective == "travel" {
                "auto@travel"
            } else {
                "auto"
            }
        );
    }
}

#[test]
fn the_travel_objective_shortens_the_tour_reproducibly() {
    let demo = demo_path();
    let plans: Vec<serde_json::Value> = ["actions", "travel", "travel"]
        .iter()
        .enumerate()
        .map(|(k, objective)| {
            let path = scratch(&format!("repro-{k}.json"));
            let o = trlb(&[
                "solve",
                demo.to_str().unwrap(),
                "--objective",
                objective,
                "--max-expansions",
                "2000",
                "-o",
                path.to_str().unwrap(),
            ]);
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            let plan = json(&path);
            // The report line gives the plan's travel, rounded (trlb_io::figures), from
            // the plan's own stats.
            let said = stderr(&o);
            let travel = plan["stats"]["travel"].as_f64().unwrap();
            let rounded = trlb_io::figures::length(travel, None);
            assert!(said.contains(&format!(", travel {rounded} with ")), "{said}");
            plan
        })
        .collect();
    assert_eq!(plans[1]["actions"], plans[2]["actions"], "same seed, same plan");
    let (a, t) = (&plans[0]["stats"], &plans[1]["stats"]);
    let count = |s: &serde_json::Value| s["actions"].as_u64().unwrap();
    assert!(count(t) * 100 <= count(a) * 110, "{a} vs {t}");
    assert!(t["travel"].as_f64().unwrap() <= a["travel"].as_f64().unwrap());
}

#[test]
fn bad_objectives_and_robots_are_bad_input() {
    let demo = demo_path();
    let d = demo.to_str().unwrap();
    for (args, says) in [
        (
            vec!["solve", d, "--objective", "speed"],
            "unknown objective \"speed\"",
        ),
        (
            vec!["solve", d, "--planner", "auto@time", "--objective", "travel"],
            "contradicts",
        ),
        (
            vec!["solve", d, "--speed", "-1"],
            "robot: speed -1 must be positive and finite",
        ),
        (vec!["solve", d, "--home", "3"], "--home \"3\": expected X,Y"),
        (
            vec!["solve", d, "--pick-time", "-2"],
            "robot: pick time -2 must be finite and at least 0",
        ),
    ] {
        let o = trlb(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
}

/// A heavy disc (id 0, weight 10) in two 2-cycles with two light ones (ids 1 and 2, weight
/// 1), as a `trlb-instance/1` file.
const STAR: &str = r#"{
  "format": "trlb-instance/1",
  "workspace": { "width": 10.0, "height": 6.0 },
  "objects": [
    { "id": 0, "shape": { "kind": "disc", "radius": 1.2 }, "start": [5.0, 1.5, 0.0], "goal": [5.0, 4.5, 0.0], "weight": 10 },
    { "id": 1, "shape": { "kind": "disc", "radius": 0.5 }, "start": [3.5, 4.5, 0.0], "goal": [4.2, 1.8, 0.0] },
    { "id": 2, "shape": { "kind": "disc", "radius": 0.5 }, "start": [6.5, 4.5, 0.0], "goal": [5.8, 1.8, 0.0] }
  ]
}"#;

#[test]
fn the_weighted_objective_buffers_the_light_objects() {
    let inst = scratch("star.json");
    std::fs::write(&inst, STAR).unwrap();
    let solve = |objective: &str| {
        let path = scratch(&format!("star-{objective}.json"));
        let o = trlb(&[
            "solve",
            inst.to_str().unwrap(),
            "--objective",
            objective,
            "--max-expansions",
            "400",
            "-o",
            path.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        json(&path)
    };
    let (plain, weighted) = (solve("actions"), solve("weighted"));
    let count = |p: &serde_json::Value| p["actions"].as_array().unwrap().len();
    let buffered = |p: &serde_json::Value| -> Vec<u64> {
        let mut ids: Vec<u64> = p["actions"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|a| a["kind"] == "buffer")
            .map(|a| a["object"].as_u64().unwrap())
            .collect();
        ids.sort_unstable();
        ids
    };
    // Fewest actions: the heavy disc twice; fewest weight: the two light ones twice.
    assert_eq!((count(&plain), buffered(&plain)), (4, vec![0]), "{plain}");
    assert_eq!(
        (count(&weighted), buffered(&weighted)),
        (5, vec![1, 2]),
        "{weighted}"
    );
    assert_eq!(plain["stats"]["weighted_actions"].as_f64(), Some(22.0));
    assert_eq!(weighted["stats"]["weighted_actions"].as_f64(), Some(14.0));
    assert_eq!(weighted["stats"]["planner"], "auto@weighted");
    // A paper name with @weighted buffers by weight too.
    let path = scratch("star-tbm.json");
    let o = trlb(&[
        "solve",
        inst.to_str().unwrap(),
        "--planner",
        "TBM-SP-BST@weighted",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(buffered(&json(&path)), vec![1, 2]);
}

#[test]
fn the_makespan_objective_on_one_arm_is_the_execution_time() {
    let demo = demo_path();
    let path = scratch("makespan.json");
    let o = trlb(&[
        "solve",
        demo.to_str().unwrap(),
        "--objective",
        "makespan",
        "--speed",
        "5",
        "--max-expansions",
        "2000",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let stats = &json(&path)["stats"];
    assert_eq!(stats["planner"], "auto@makespan", "{stats}");
    let makespan = stats["makespan_s"].as_f64().expect("a makespan");
    assert_eq!(Some(makespan), stats["execution_time_s"].as_f64(), "{stats}");
    assert!(stats.get("scheduler").is_none(), "one arm: no schedule, {stats}");
}
