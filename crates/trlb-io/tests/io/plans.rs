//! trlb-plan/1: writing, reading back, and bad plan files.

use trlb::{Action, ActionKind, Instance, Plan, Pose, Stats};
use trlb_io::{IoError, instance_from_json, plan_from_json, plan_to_json, read_plan_file};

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
        e.contains("action 0: \"kind\" must be \"goal\" or \"buffer\", got the string \"teleport\""),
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
