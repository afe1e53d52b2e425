//! Reach and gripper through the binary (issue 29; docs/formats.md "Reach"): generated
//! instances inside a reach, plans of every kind of planner inside it, out-of-reach inputs
//! and edited plans refused by name.

use std::path::{Path, PathBuf};

use crate::common::{stderr, trlb};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-reach-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// `text` written to the scratch file `name`.
fn file(name: &str, text: &str) -> PathBuf {
    let path = scratch(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn xy(v: &serde_json::Value) -> (f64, f64) {
    (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

/// The robot at the corner (0, 0) of the 1000 x 1000 table, reaching 0.7 of its diagonal.
const REACH: f64 = 989.9;

#[test]
fn generated_tables_get_plans_inside_the_reach_from_every_kind_of_planner() {
    let inst = scratch("corner.json");
    let o = trlb(&[
        "generate",
        "mixed:n=8:density=0.15:seed=4",
        "--base",
        "0,0",
        "--home",
        "0,0",
        "--reach",
        &REACH.to_string(),
        "-o",
        inst.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let file = json(&inst);
    assert_eq!(file["robot"]["reach"]["max"].as_f64(), Some(REACH), "{file}");
    let within = |p: (f64, f64)| p.0.hypot(p.1) <= REACH + 1e-6;
    for ob in file["objects"].as_array().unwrap() {
        assert!(within(xy(&ob["start"])) && within(xy(&ob["goal"])), "{ob}");
    }
    for planner in ["auto", "RBM-SP-BST", "TBM-OPT-ST-PP", "fmRS-BiRRT", "MCTS"] {
        let plan = scratch(&format!("plan-{planner}.json"));
        let o = trlb(&[
            "solve",
            inst.to_str().unwrap(),
            "--planner",
            planner,
            "--max-expansions",
            "300",
            "-o",
            plan.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{planner}: {}", stderr(&o));
        for a in json(&plan)["actions"].as_array().unwrap() {
            assert!(within(xy(&a["to"])), "{planner}: {a}");
        }
        let o = trlb(&["check", inst.to_str().unwrap(), plan.to_str().unwrap()]);
        assert!(o.status.success(), "{planner}: {}", stderr(&o));
    }
}

#[test]
fn an_out_of_reach_goal_is_exit_2_and_an_edited_plan_out_of_reach_is_invalid() {
    let inst = file(
        "two.json",
        r#"{"format": "trlb-instance/1", "workspace": {"width": 10, "height": 10},
        "robot": {"base": [0, 0], "reach": {"max": 7}},
        "objects": [
          {"id": 4, "shape": {"kind": "disc", "radius": 1}, "start": [2, 2], "goal": [4, 4]},
          {"id": 8, "shape": {"kind": "disc", "radius": 1}, "start": [4, 4], "goal": [2, 2]}]}"#,
    );
    let plan = scratch("two-plan.json");
    let o = trlb(&["solve", inst.to_str().unwrap(), "-o", plan.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The goal of 8 beyond the reach: refused before planning, naming the object.
    let far = scratch("far.json");
    let text = std::fs::read_to_string(&inst)
        .unwrap()
        .replace("\"goal\": [2, 2]", "\"goal\": [8, 8]");
    std::fs::write(&far, text).unwrap();
    let o = trlb(&["solve", far.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("object 8: goal pose (8, 8) is out of the robot's reach by 4.313708"),
        "{e}"
    );
    // The flag replaces the file's reach (a file is checked as written first): a smaller
    // one leaves the start of 8 out.
    let o = trlb(&["solve", inst.to_str().unwrap(), "--reach", "5"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("object 8: start pose (4, 4) is out of the robot's reach by 0.656854"),
        "{}",
        stderr(&o)
    );
    // An edited plan: the first action moved to (8.5, 8.5), inside the table, out of reach.
    let mut p = json(&plan);
    p["actions"][0]["to"] = serde_json::json!([8.5, 8.5, 0.0]);
    p["actions"][0]["kind"] = serde_json::json!("buffer");
    let edited = scratch("edited.json");
    std::fs::write(&edited, p.to_string()).unwrap();
    let o = trlb(&["check", inst.to_str().unwrap(), edited.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("invalid plan: action 0 (object ")
            && e.contains("): pose (8.5, 8.5) is out of the robot's reach by 5.020815"),
        "{e}"
    );
    // With the reach of the whole table the edit is only a detour (the plan stays invalid
    // for another reason or none: not for reach).
    let o = trlb(&[
        "check",
        inst.to_str().unwrap(),
        edited.to_str().unwrap(),
        "--reach",
        "table",
    ]);
    assert!(!stderr(&o).contains("reach"), "{}", stderr(&o));
}

#[test]
fn a_parallel_gripper_refuses_an_object_too_wide_and_bad_flags_are_exit_2() {
    let inst = file(
        "wide.json",
        r#"{"format": "trlb-instance/1", "workspace": {"width": 10, "height": 10},
        "robot": {"gripper": {"kind": "parallel", "opening": 2}},
        "objects": [
          {"id": 3, "shape": {"kind": "rectangle", "length": 3, "width": 1}, "start": [2, 2, 0.3], "goal": [6, 6, 0]},
          {"id": 5, "shape": {"kind": "polygon", "points": [[0, 0], [2, 0], [2, 2], [0, 2]]}, "start": [6, 1, 0], "goal": [1, 6, 0]}]}"#,
    );
    let o = trlb(&["solve", inst.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The square of side 2 is 2 wide, the rectangle 1: jaws opening 1.5 take only the bar.
    let o = trlb(&["solve", inst.to_str().unwrap(), "--gripper", "parallel:1.5"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "object 5: polygon 2 wide at its narrowest is too wide for the parallel gripper's opening 1.5"
        ),
        "{}",
        stderr(&o)
    );
    let o = trlb(&["solve", inst.to_str().unwrap(), "--gripper", "suction"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (flag, value, says) in [
        ("--reach", "5,1", "robot: reach radii 5 to 1 are invalid"),
        (
            "--reach",
            "polygon:0,0,1",
            "--reach \"polygon:0,0,1\": expected table, MAX",
        ),
        (
            "--gripper",
            "jaws",
            "--gripper \"jaws\": expected suction or parallel:OPENING",
        ),
        ("--base", "1", "--base \"1\": expected X,Y"),
    ] {
        let o = trlb(&["solve", inst.to_str().unwrap(), flag, value]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{flag} {value}: {}", stderr(&o));
    }
}
