//! trlb-plan/1: writing, reading back, and bad plan files.

use trlb::{Action, ActionKind, Instance, Plan, Pose, Stats};
use trlb_io::{
    IoError, instance_from_json, plan_and_schedule_from_json, plan_from_json, plan_to_json,
    read_plan_and_schedule, read_plan_file, schedule_from_json,
};

use crate::common::two_arms::{two_arm_actions, two_arm_instance, two_arm_schedule};
use crate::common::{ALL_KINDS, scratch};

fn instance() -> Instance {
    instance_from_json(ALL_KINDS).unwrap()
}

fn plan(inst: &Instance) -> Plan {
    let o = inst.objects();
    let actions = vec![
        Action {
            object: 3,
            to: Pose::new(512.0, 77.5, 0.1 + 0.2),
            kind: ActionKind::Buffer,
        },
        Action {
            object: 0,
            to: o[0].goal,
            kind: ActionKind::Goal,
        },
        Action {
            object: 3,
            to: o[3].goal,
            kind: ActionKind::Goal,
        },
    ];
    Plan {
        stats: Stats {
            planner: "RBM-SP-BST".into(),
            seed: 7,
            time_s: 0.012,
            actions: 3,
            buffers: 1,
            collision_checks: 5301,
            lower_bound: 2,
            lower_bound_exact: true,
            running_buffer: 1,
            tree_nodes: 4,
            expansions: 3,
            components: 1,
            components_exact: 1,
            peak_rss_bytes: Some(50 << 20),
            proven_optimal: false,
            optimal_among_candidates: false,
            candidate_level: None,
            candidate_lower_bound: None,
            travel: 0.0,
            execution_time_s: None,
            weighted_actions: 3.0,
            improvements: vec![trlb::Improvement {
                time_s: 0.012,
                actions: 3,
                by: "RBM-SP-BST".into(),
            }],
            makespan_s: None,
            handoffs: 0,
            scheduler: None,
            naive_makespan_s: None,
            naive_parallel_makespan_s: None,
        },
        actions,
        schedule: None,
    }
}

#[test]
fn plan_round_trips() {
    let inst = instance();
    let p = plan(&inst);
    let text = plan_to_json(&inst, &p, Some("every kind"));
    // Objects are written by id: index 3 is id 9.
    assert!(
        text.contains("{ \"object\": 9, \"to\": [512.0, 77.5, 0.30000000000000004], \"kind\": \"buffer\" },"),
        "{text}"
    );
    let back = plan_from_json(&inst, &text).unwrap();
    assert_eq!(back, p.actions);
    let again = Plan {
        actions: back,
        stats: p.stats.clone(),
        schedule: None,
    };
    assert_eq!(plan_to_json(&inst, &again, Some("every kind")), text);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], "trlb-plan/1");
    assert_eq!(v["instance"], "every kind");
    for key in [
        "planner",
        "seed",
        "time_s",
        "actions",
        "buffers",
        "collision_checks",
        "lower_bound",
        "lower_bound_exact",
        "running_buffer",
        "tree_nodes",
        "expansions",
        "gap",
        "proven_optimal",
        "improvements",
    ] {
        assert!(v["stats"].get(key).is_some(), "stats lacks {key}");
    }
    assert_eq!(v["stats"]["collision_checks"], 5301);
    assert_eq!(v["stats"]["lower_bound_exact"], true);
    // A process-wide measurement, not part of the plan: same-seed files stay comparable.
    assert!(v["stats"].get("peak_rss_bytes").is_none(), "{text}");
}

#[test]
fn empty_plan_and_no_label() {
    let inst = instance();
    let p = Plan {
        actions: vec![],
        stats: Stats::default(),
        schedule: None,
    };
    let text = plan_to_json(&inst, &p, None);
    assert!(!text.contains("\"instance\""));
    assert!(plan_from_json(&inst, &text).unwrap().is_empty());
}

#[test]
fn stats_are_free_form_and_kind_may_be_inferred() {
    let inst = instance();
    let text = r#"{"format": "trlb-plan/1", "instance": 3,
        "actions": [{"object": 0, "to": [132.2, 398.7]}, {"object": 2, "to": [1, 2, 3]}],
        "stats": "whatever"}"#;
    let a = plan_from_json(&inst, text).unwrap();
    assert_eq!(a[0].kind, ActionKind::Goal);
    assert_eq!(a[0].to, Pose::new(132.2, 398.7, 0.0));
    assert_eq!(a[1].kind, ActionKind::Buffer);
    assert_eq!(a[1].object, 2);
}

fn plan_err(actions: &str) -> IoError {
    let inst = instance();
    let text = format!("{{\"format\": \"trlb-plan/1\", \"actions\": [{actions}]}}");
    plan_from_json(&inst, &text).expect_err(&text)
}

#[test]
fn unknown_object_id_names_the_action() {
    let e = plan_err(
        r#"{"object": 0, "to": [1, 2, 0], "kind": "buffer"}, {"object": 3, "to": [1, 2, 0], "kind": "buffer"}"#,
    );
    assert!(
        matches!(e, IoError::UnknownObject { action: 1, id: 3, .. }),
        "{e}"
    );
    assert_eq!(e.to_string(), "action 1: unknown object id 3");
}

#[test]
fn garbage_poses_name_the_action() {
    let cases = [
        (
            r#"{"object": 1, "to": ["NaN", 2, 0], "kind": "buffer"}"#,
            "element 0 is the string \"NaN\"",
        ),
        (r#"{"object": 1, "to": null, "kind": "buffer"}"#, "got null"),
        (
            r#"{"object": 1, "to": [1, 2], "kind": "buffer"}"#,
            "got an array of 2 element(s)",
        ),
        (
            r#"{"object": 1, "to": [1, 2, 3, 4], "kind": "buffer"}"#,
            "got an array of 4 element(s)",
        ),
        (
            r#"{"object": 1, "to": [1, {}, 3], "kind": "buffer"}"#,
            "element 1 is an object",
        ),
    ];
    for (action, want) in cases {
        let e = plan_err(&format!(
            r#"{{"object": 0, "to": [1, 2], "kind": "buffer"}}, {action}"#
        ));
        assert!(matches!(e, IoError::NonFinite { action: 1, .. }), "{e}");
        let m = e.to_string();
        assert!(
            m.starts_with("action 1: `to` must be [x, y, theta] of finite numbers"),
            "{m}"
        );
        assert!(m.contains(want), "{m:?} lacks {want:?}");
    }
    // Infinity cannot even be written in JSON.
    let e = plan_err(r#"{"object": 1, "to": [1e999, 2, 3], "kind": "buffer"}"#);
    assert!(e.to_string().contains("number out of range"), "{e}");
}

#[test]
fn bad_plan_structure() {
    let e = plan_err(r#"{"object": 1, "to": [1, 2, 3], "kind": "teleport"}"#).to_string();
    assert!(
        e.contains(
            "action 0: \"kind\" must be \"goal\", \"buffer\" or \"handover\", got the string \"teleport\""
        ),
        "{e}"
    );
    let e = plan_err(r#"{"object": -1, "to": [1, 2, 3], "kind": "goal"}"#).to_string();
    assert!(
        e.contains("action 0: \"object\" must be a non-negative integer"),
        "{e}"
    );
    let e = plan_err(r#"{"to": [1, 2, 3], "kind": "goal"}"#).to_string();
    assert!(e.contains("action 0: missing field \"object\""), "{e}");
    let e = plan_err(r#"[1, 2, 3]"#).to_string();
    assert!(e.contains("action 0: an action must be a JSON object"), "{e}");
    let inst = instance();
    let e = plan_from_json(&inst, ALL_KINDS).unwrap_err().to_string();
    assert!(
        e.contains("\"format\" is the string \"trlb-instance/1\", expected \"trlb-plan/1\""),
        "{e}"
    );
    let e = plan_from_json(&inst, r#"{"format": "trlb-plan/1"}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing field \"actions\""), "{e}");
    let e = plan_from_json(&inst, r#"{"format": "trlb-plan/1", "actions": ["#).unwrap_err();
    assert!(matches!(e, IoError::Json { line: 1, .. }), "{e}");
}

#[test]
fn plan_files_name_the_file() {
    let inst = instance();
    let dir = scratch("plan-file");
    let good = dir.join("plan.json");
    std::fs::write(&good, plan_to_json(&inst, &plan(&inst), None)).unwrap();
    assert_eq!(read_plan_file(&inst, &good).unwrap(), plan(&inst).actions);
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"format": "trlb-plan/1", "actions": [{"object": 77, "to": [0, 0, 0]}]}"#,
    )
    .unwrap();
    let e = read_plan_file(&inst, &bad).unwrap_err().to_string();
    assert_eq!(e, format!("{}: action 0: unknown object id 77", bad.display()));
    let missing = dir.join("missing.json");
    let e = read_plan_file(&inst, &missing).unwrap_err();
    assert!(matches!(e, IoError::Read { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("{}: cannot read:", missing.display())),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The two-arm fixture's plan with its schedule.
fn scheduled_plan(inst: &Instance) -> Plan {
    Plan {
        actions: two_arm_actions(inst),
        stats: Stats::default(),
        schedule: Some(two_arm_schedule()),
    }
}

#[test]
fn a_schedule_round_trips_through_the_plan_file() {
    let inst = two_arm_instance();
    let p = scheduled_plan(&inst);
    let text = plan_to_json(&inst, &p, Some("two arms"));
    let s = p.schedule.as_ref().unwrap();
    // Per action arm, start and end, the handoff marked; the header after the actions.
    let first = format!(
        "{{ \"object\": 1, \"to\": [6.0, 1.0, 0.0], \"kind\": \"buffer\", \"arm\": 0, \"start\": 0.0, \"end\": {}, \"handoff\": true }},",
        s.timing[0].end
    );
    assert!(text.contains(&first), "{text}");
    let second = format!(
        "{{ \"object\": 2, \"to\": [8.0, 1.0, 0.0], \"kind\": \"goal\", \"arm\": 1, \"start\": 0.0, \"end\": {} }},",
        s.timing[1].end
    );
    assert!(text.contains(&second), "{text}");
    let header = format!(
        "  ],\n  \"schedule\": {{ \"scheduler\": \"list\", \"makespan\": {}, \"handoffs\": 1, \"arms\": 2 }},\n  \"stats\": {{",
        s.makespan
    );
    assert!(text.contains(&header), "{text}");
    let (actions, back) = plan_and_schedule_from_json(&inst, &text).unwrap();
    assert_eq!(actions, p.actions);
    assert_eq!(back.as_ref(), Some(s), "bit for bit");
    assert_eq!(schedule_from_json(&inst, &text).unwrap().as_ref(), Some(s));
    assert_eq!(plan_from_json(&inst, &text).unwrap(), p.actions);
    let again = Plan {
        actions,
        stats: Stats::default(),
        schedule: back,
    };
    assert_eq!(plan_to_json(&inst, &again, Some("two arms")), text);
    // From a file, read once.
    let dir = scratch("scheduled-plan");
    let path = dir.join("plan.json");
    std::fs::write(&path, &text).unwrap();
    assert_eq!(
        read_plan_and_schedule(&inst, &path).unwrap(),
        (p.actions.clone(), p.schedule.clone())
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_scheduler_name_round_trips_through_the_plan_file() {
    let inst = two_arm_instance();
    for scheduler in trlb::arms::Scheduler::ALL {
        let mut p = scheduled_plan(&inst);
        p.schedule.as_mut().unwrap().scheduler = scheduler;
        let text = plan_to_json(&inst, &p, None);
        let name = format!("\"scheduler\": \"{}\"", scheduler.as_str());
        assert!(text.contains(&name), "{text}");
        assert_eq!(schedule_from_json(&inst, &text).unwrap(), p.schedule);
    }
}

#[test]
fn a_retreat_is_written_only_where_marked_and_read_back() {
    let inst = two_arm_instance();
    let plain = plan_to_json(&inst, &scheduled_plan(&inst), None);
    assert!(!plain.contains("\"retreat\""), "{plain}");
    let mut p = scheduled_plan(&inst);
    p.schedule.as_mut().unwrap().timing[0].retreat = true;
    let text = plan_to_json(&inst, &p, None);
    assert!(text.contains("\"handoff\": true, \"retreat\": true }"), "{text}");
    assert_eq!(text.matches("\"retreat\"").count(), 1, "{text}");
    let back = schedule_from_json(&inst, &text).unwrap();
    assert_eq!(back, p.schedule, "bit for bit");
    // `false` written by hand reads as absent.
    let mut v: serde_json::Value = serde_json::from_str(&plain).unwrap();
    v["actions"][1]["retreat"] = serde_json::json!(false);
    let s = schedule_from_json(&inst, &v.to_string()).unwrap().unwrap();
    assert!(s.timing.iter().all(|t| !t.retreat));
    // Without a schedule the key is refused like the other timing keys.
    let mut v: serde_json::Value = serde_json::from_str(&plain).unwrap();
    let top = v.as_object_mut().unwrap();
    top.remove("schedule");
    for a in top["actions"].as_array_mut().unwrap() {
        let a = a.as_object_mut().unwrap();
        for key in ["arm", "start", "end", "handoff"] {
            a.remove(key);
        }
    }
    v["actions"][2]["retreat"] = serde_json::json!(true);
    let e = schedule_from_json(&inst, &v.to_string()).unwrap_err().to_string();
    assert!(
        e.contains("action 2: \"retreat\" is given but the file has no \"schedule\" object"),
        "{e}"
    );
}

#[test]
fn a_plan_without_a_schedule_is_written_as_before_and_reads_none() {
    let inst = instance();
    let text = plan_to_json(&inst, &plan(&inst), None);
    for key in [
        "\"schedule\"",
        "\"arm\"",
        "\"start\"",
        "\"end\"",
        "\"handoff\"",
        "\"retreat\"",
    ] {
        assert!(!text.contains(key), "{key} in {text}");
    }
    assert_eq!(schedule_from_json(&inst, &text).unwrap(), None);
    // The two-arm instance's plan without its schedule reads none either.
    let two = two_arm_instance();
    let p = Plan {
        schedule: None,
        ..scheduled_plan(&two)
    };
    assert_eq!(
        schedule_from_json(&two, &plan_to_json(&two, &p, None)).unwrap(),
        None
    );
}

/// A change made to a plan file's JSON value.
type Edit = Box<dyn FnOnce(&mut serde_json::Value)>;

/// The two-arm plan file with `edit` applied to its JSON value, read back: the error.
fn schedule_err(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let inst = two_arm_instance();
    let mut v: serde_json::Value =
        serde_json::from_str(&plan_to_json(&inst, &scheduled_plan(&inst), None)).unwrap();
    edit(&mut v);
    let text = v.to_string();
    let e = plan_and_schedule_from_json(&inst, &text).expect_err(&text);
    assert!(matches!(e, IoError::Format { .. }), "{e:?}");
    // Every reader refuses it alike.
    assert_eq!(
        plan_from_json(&inst, &text).unwrap_err().to_string(),
        e.to_string()
    );
    e.to_string()
}

#[test]
fn malformed_schedule_fields_are_refused_naming_the_action_and_the_field() {
    use serde_json::json;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|v| v["actions"][2]["arm"] = json!(2)),
            "action 2: \"arm\" is 2 but the robot has 2 arm(s) (0..=1)",
        ),
        (
            Box::new(|v| v["actions"][1]["arm"] = json!(-1)),
            "action 1: \"arm\" must be a non-negative integer, got the number -1",
        ),
        (
            Box::new(|v| v["actions"][3]["start"] = json!("soon")),
            "action 3: \"start\" must be a number, got the string \"soon\"",
        ),
        (
            Box::new(|v| {
                v["actions"][0].as_object_mut().unwrap().remove("end");
            }),
            "action 0: missing field \"end\"",
        ),
        (
            Box::new(|v| v["actions"][0]["handoff"] = json!(1)),
            "action 0: \"handoff\" must be true or false, got the number 1",
        ),
        (
            Box::new(|v| v["actions"][0]["retreat"] = json!("yes")),
            "action 0: \"retreat\" must be true or false, got the string \"yes\"",
        ),
        (
            Box::new(|v| v["schedule"]["scheduler"] = json!("magic")),
            "\"schedule\": \"scheduler\" must be \"naive\", \"naive-parallel\" or \"list\", got the string \"magic\"",
        ),
        (
            Box::new(|v| v["schedule"]["makespan"] = json!(-3)),
            "\"schedule\": \"makespan\" must be 0 or more, got -3",
        ),
        (
            Box::new(|v| v["schedule"]["arms"] = json!(3)),
            "\"schedule\": \"arms\" is 3 but the instance's robot has 2 arm(s)",
        ),
        (
            Box::new(|v| v["schedule"]["handoffs"] = json!(0)),
            "\"schedule\": \"handoffs\" is 0 but 1 action(s) are marked \"handoff\"",
        ),
        (
            Box::new(|v| v["schedule"] = json!([])),
            "\"schedule\": \"schedule\" must be a JSON object, got an array of 0 element(s)",
        ),
        (
            Box::new(|v| {
                v.as_object_mut().unwrap().remove("schedule");
            }),
            "action 0: \"arm\" is given but the file has no \"schedule\" object",
        ),
    ];
    for (edit, want) in cases {
        let e = schedule_err(edit);
        assert_eq!(e, want);
    }
}

#[test]
fn a_direct_transfer_round_trips_through_the_plan_file() {
    let inst = two_arm_instance();
    let actions = crate::common::two_arms::two_arm_transfer_actions(&inst);
    let (actions, schedule) = trlb::arms::schedule(&inst, &actions, trlb::arms::Scheduler::List).unwrap();
    assert_eq!(actions[0].kind, ActionKind::Handover);
    assert!(schedule.timing[0].handoff && schedule.timing[0].arm != schedule.timing[1].arm);
    let p = Plan {
        actions,
        stats: Stats::default(),
        schedule: Some(schedule),
    };
    let text = plan_to_json(&inst, &p, None);
    assert!(
        text.contains(
            "{ \"object\": 1, \"to\": [6.0, 3.0, 0.0], \"kind\": \"handover\", \"arm\": 0, \"start\": 0.0, "
        ),
        "{text}"
    );
    let (back, s) = plan_and_schedule_from_json(&inst, &text).unwrap();
    assert_eq!((&back, &s), (&p.actions, &p.schedule), "bit for bit");
    trlb::arms::validate_schedule(&inst, &back, s.as_ref().unwrap()).unwrap();
}
