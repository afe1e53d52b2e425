//! `trlb export`: the trajectory's last time is the plan's execution time (the robot flags
//! applied), its waypoints follow the documented phases in metres, the MJCF names every
//! object, and bad input is exit 2, an invalid plan exit 1.

use serde_json::Value;

use crate::common::{demo_path, stderr, trlb};

#[test]
fn the_trajectory_ends_at_the_plans_execution_time_and_the_scene_names_every_object() {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let demo = demo_path();
    let demo = demo.to_str().unwrap();
    let p = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let robot = ["--speed", "0.7", "--pick-time", "0.3", "--place-time", "0.9"];
    let mut solve = vec!["solve", demo, "-o"];
    let plan_path = p("plan.json");
    solve.push(&plan_path);
    solve.extend(robot);
    assert!(trlb(&solve).status.success());
    let (traj, xml) = (p("motion.json"), p("scene.xml"));
    let mut export = vec![
        "export",
        demo,
        &plan_path,
        "--trajectory",
        &traj,
        "--mjcf",
        &xml,
        "--unit-m",
        "0.01",
    ];
    export.extend(robot);
    let out = trlb(&export);
    assert!(out.status.success(), "{}", stderr(&out));
    let plan: Value = serde_json::from_str(&std::fs::read_to_string(&plan_path).unwrap()).unwrap();
    let tr: Value = serde_json::from_str(&std::fs::read_to_string(&traj).unwrap()).unwrap();
    // Bit for bit: the same robot model, the same sums.
    assert_eq!(tr["execution_time_s"], plan["stats"]["execution_time_s"]);
    assert_eq!(tr["end"]["t"], plan["stats"]["execution_time_s"]);
    let actions = tr["actions"].as_array().unwrap();
    assert_eq!(actions.len(), plan["actions"].as_array().unwrap().len());
    let mut last = 0.0;
    for (a, p) in actions.iter().zip(plan["actions"].as_array().unwrap()) {
        assert_eq!(a["object"], p["object"]);
        let phases: Vec<&str> = a["waypoints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w["phase"].as_str().unwrap())
            .collect();
        assert_eq!(
            phases,
            [
                "approach", "descend", "grasp", "lift", "transfer", "descend", "release", "retreat"
            ]
        );
        for w in a["waypoints"].as_array().unwrap() {
            let t = w["t"].as_f64().unwrap();
            assert!(t >= last);
            last = t;
        }
        // The transfer ends above the place, in metres.
        let to = p["to"].as_array().unwrap();
        let at = &a["waypoints"][4]["position"];
        assert!((at[0].as_f64().unwrap() - 0.01 * to[0].as_f64().unwrap()).abs() < 1e-12);
    }
    let scene = std::fs::read_to_string(&xml).unwrap();
    for id in [0, 1, 2, 3, 4] {
        assert!(scene.contains(&format!("<body name=\"object_{id}\"")), "{id}");
        assert!(scene.contains(&format!("<weld name=\"grasp_{id}\"")), "{id}");
    }
    // Bad input: nothing to write, a trajectory without a plan, a bad unit; an invalid plan.
    for (args, code, says) in [
        (vec!["export", demo], 2, "nothing to write"),
        (
            vec!["export", demo, "--trajectory", &traj],
            2,
            "--trajectory needs a PLAN",
        ),
        (
            vec!["export", demo, "--mjcf", &xml, "--unit-m", "0"],
            2,
            "unit 0 m is invalid",
        ),
        // No scale is guessed: the demo has no unit.
        (
            vec!["export", demo, "--mjcf", &xml],
            2,
            "the instance has no unit: give --unit U (m, cm, mm, in or metres per unit) or --unit-m M",
        ),
        // --unit-m scales lengths but gives no speed: no time is invented.
        (
            vec![
                "export",
                demo,
                &plan_path,
                "--trajectory",
                &traj,
                "--unit-m",
                "0.01",
            ],
            2,
            "neither a unit nor a speed: give --unit U (the default speed is then 0.5 m/s) or --speed V",
        ),
    ] {
        let o = trlb(&args);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{}", stderr(&o));
    }
    let bad = p("bad.json");
    std::fs::write(
        &bad,
        r#"{"format": "trlb-plan/1", "actions": [{"object": 1, "to": [6.4, 3.0, 0.0]}]}"#,
    )
    .unwrap();
    let o = trlb(&["export", demo, &bad, "--trajectory", &traj, "--unit", "cm"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("invalid plan: "), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_instances_unit_is_the_default_scale_and_its_default_speed_times_the_motion() {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-export-unit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let demo = demo_path();
    let demo = demo.to_str().unwrap();
    let p = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let (plan_path, traj) = (p("plan.json"), p("motion.json"));
    assert!(
        trlb(&["solve", demo, "--unit", "cm", "-o", &plan_path])
            .status
            .success()
    );
    let read =
        |path: &str| -> Value { serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap() };
    let export = |extra: &[&str]| {
        let mut args = vec!["export", demo, &plan_path, "--trajectory", &traj, "--unit", "cm"];
        args.extend(extra);
        let o = trlb(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        read(&traj)
    };
    let plan = read(&plan_path);
    let tr = export(&[]);
    assert_eq!(tr["unit_m"], 0.01);
    // 0.5 m/s in centimetres, as the plan was solved: the same time bit for bit.
    assert!(plan["stats"]["execution_time_s"].is_f64());
    assert_eq!(tr["execution_time_s"], plan["stats"]["execution_time_s"]);
    // --unit-m overrides the scale only: positions scale, the times stay.
    let tr_mm = export(&["--unit-m", "0.001"]);
    assert_eq!(tr_mm["unit_m"], 0.001);
    assert_eq!(tr_mm["execution_time_s"], tr["execution_time_s"]);
    let x = |t: &Value| t["start"]["position"][0].as_f64().unwrap();
    assert!((x(&tr) - 10.0 * x(&tr_mm)).abs() < 1e-12);
    std::fs::remove_dir_all(&dir).ok();
}
