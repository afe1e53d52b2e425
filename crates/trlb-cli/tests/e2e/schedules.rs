//! Plans scheduled over several arms (issue 30) through the binary: `trlb check` validating a
//! plan file's schedule, `trlb render --gantt` and the player's Gantt chart, on the hand-made
//! two-arm schedule of `tests/support/two_arms.rs`, and the refusals that need neither the
//! schedule validator nor an instance file with arms.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};
use trlb::Plan;

use crate::common::two_arms::{two_arm_actions, two_arm_instance, two_arm_schedule};
use crate::common::{demo_path, stderr, trlb};
use crate::render::{chromium, demo_plan, element_text, run_chromium, scratch};

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The two-arm instance and its scheduled plan written into `dir`, with `edit` applied to
/// the plan file's JSON: (instance file, plan file).
fn two_arm_files(dir: &Path, edit: impl FnOnce(&mut Value)) -> (PathBuf, PathBuf) {
    let inst = two_arm_instance();
    let plan = Plan {
        actions: two_arm_actions(&inst),
        stats: trlb::Stats::default(),
        schedule: Some(two_arm_schedule()),
    };
    let (inst_path, plan_path) = (dir.join("two-arms.json"), dir.join("two-arms-plan.json"));
    std::fs::write(&inst_path, trlb_io::instance_to_json(&inst)).unwrap();
    let mut v: Value = serde_json::from_str(&trlb_io::plan_to_json(&inst, &plan, None)).unwrap();
    edit(&mut v);
    std::fs::write(&plan_path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    (inst_path, plan_path)
}

#[test]
fn check_validates_the_schedule_and_prints_the_makespan_and_each_arm() {
    let dir = scratch("check-schedule");
    let (inst, plan) = two_arm_files(&dir, |_| {});
    let o = trlb(&["check", p(&inst), p(&plan)]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    let s = two_arm_schedule();
    assert!(out.starts_with("valid: 4 actions, 1 to buffers"), "{out}");
    assert!(
        out.contains(&format!(
            "\nschedule (list): makespan {} s over 2 arms, 1 handoff\narm 0: 2 actions, busy ",
            trlb::display_number(s.makespan)
        )),
        "{out}"
    );
    assert!(out.contains("\narm 1: 2 actions, busy "), "{out}");
    // Arm 1 waits 1.4 s before taking object 1 on and is home 6.77 s before the makespan.
    let idle1: f64 = out
        .lines()
        .find_map(|l| l.strip_prefix("arm 1: 2 actions, busy "))
        .and_then(|l| l.split("idle ").nth(1))
        .and_then(|l| l.strip_suffix(" s"))
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (idle1 - (1.4 + s.makespan - (s.timing[3].end + 2.0))).abs() < 1e-9,
        "{out}"
    );

    // Object 1 taken on before arm 0 has put it down (the end shifted with the start, so only
    // the order is wrong): invalid, exit 1, naming an action.
    let (inst, plan) = two_arm_files(&dir, |v| {
        let (s3, e3) = (s.timing[3].start, s.timing[3].end);
        v["actions"][3]["start"] = json!(10.0);
        v["actions"][3]["end"] = json!(e3 - (s3 - 10.0));
    });
    let o = trlb(&["check", p(&inst), p(&plan)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).starts_with("trlb: invalid schedule: action "),
        "{}",
        stderr(&o)
    );
    // A makespan the schedule does not have.
    let (inst, plan) = two_arm_files(&dir, |v| v["schedule"]["makespan"] = json!(30.0));
    let o = trlb(&["check", p(&inst), p(&plan)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).starts_with("trlb: invalid schedule: ") && stderr(&o).contains("makespan 30"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A change made to a plan file's JSON value.
type Edit = Box<dyn FnOnce(&mut Value)>;

/// The committed demo plan with a schedule for the demo's single arm, `edit` applied.
fn demo_with_schedule(dir: &Path, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(demo_plan()).unwrap()).unwrap();
    let n = v["actions"].as_array().unwrap().len();
    for k in 0..n {
        let a = &mut v["actions"][k];
        a["arm"] = json!(0);
        a["start"] = json!(k as f64);
        a["end"] = json!(k as f64 + 1.0);
    }
    v["schedule"] = json!({ "scheduler": "naive", "makespan": n as f64, "handoffs": 0, "arms": 1 });
    edit(&mut v);
    let path = dir.join("scheduled.json");
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    path
}

#[test]
fn check_and_render_refuse_malformed_schedule_fields_naming_the_action_and_the_field() {
    let dir = scratch("bad-schedule");
    let demo = demo_path();
    for (edit, want) in [
        (
            Box::new(|v: &mut Value| v["actions"][2]["arm"] = json!(1)) as Edit,
            "action 2: \"arm\" is 1 but the robot has 1 arm(s) (0..=0)",
        ),
        (
            Box::new(|v: &mut Value| v["actions"][1]["end"] = json!(null)),
            "action 1: \"end\" must be a number, got null",
        ),
        (
            Box::new(|v: &mut Value| v["schedule"]["arms"] = json!(2)),
            "\"schedule\": \"arms\" is 2 but the instance's robot has 1 arm(s)",
        ),
    ] {
        let plan = demo_with_schedule(&dir, edit);
        let want = format!("trlb: {}: {want}\n", plan.display());
        let o = trlb(&["check", p(&demo), p(&plan)]);
        assert_eq!((o.status.code(), stderr(&o)), (Some(2), want.clone()));
        let o = trlb(&["render", p(&demo), p(&plan), "-o", p(&dir.join("x.html"))]);
        assert_eq!((o.status.code(), stderr(&o)), (Some(2), want));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn render_gantt_refuses_what_it_cannot_draw() {
    let dir = scratch("gantt-refusals");
    let demo = demo_path();
    let plan = demo_plan();
    let (g_svg, g_html) = (dir.join("g.svg"), dir.join("g.html"));
    let cases: [(Vec<&str>, String); 4] = [
        (vec![p(&demo), "--gantt"], "trlb: --gantt needs a PLAN file\n".into()),
        (
            vec![p(&demo), p(&plan), "--gantt", "--step", "1"],
            "trlb: --gantt and --step draw different pictures: give one\n".into(),
        ),
        (
            vec![p(&demo), p(&plan), "--gantt", "-o", p(&g_html)],
            "trlb: --gantt applies to .svg and .png output only (the .html player shows the chart by itself)\n".into(),
        ),
        (
            vec![p(&demo), p(&plan), "--gantt"],
            format!(
                "trlb: {}: --gantt needs a plan with a schedule, and this plan file has none (plans for a robot with several arms have one: docs/formats.md, \"Plan\")\n",
                plan.display()
            ),
        ),
    ];
    for (mut args, want) in cases {
        if !args.contains(&"-o") {
            args.extend(["-o", p(&g_svg)]);
        }
        let mut all = vec!["render"];
        all.extend(args);
        let o = trlb(&all);
        assert_eq!((o.status.code(), stderr(&o)), (Some(2), want), "{all:?}");
        assert!(!g_svg.exists() && !g_html.exists());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The player `html` opened at `#HASH` in Chromium for `budget_ms` of virtual time: its
/// self-test log, after asserting no script error; `None` without Chromium (test `test`).
fn player_log(test: &str, dir: &Path, html: &Path, hash: &str, budget_ms: u32) -> Option<Value> {
    let browser = chromium(test)?;
    let url = format!("file://{}#{hash}", html.display());
    let budget = format!("--virtual-time-budget={budget_ms}");
    let dom = run_chromium(&browser, dir, &url, &[&budget, "--dump-dom"]);
    assert_eq!(element_text(&dom, "pre", "errors").unwrap().trim(), "");
    Some(serde_json::from_str(&element_text(&dom, "pre", "test-log").unwrap()).unwrap())
}

#[test]
fn render_draws_the_gantt_chart_and_the_player_colours_actions_by_arm_in_chromium() {
    let dir = scratch("gantt");
    let (inst, plan) = two_arm_files(&dir, |_| {});
    let svg = dir.join("gantt.svg");
    let o = trlb(&["render", p(&inst), p(&plan), "--gantt", "-o", p(&svg)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout),
        format!(
            "wrote {} (Gantt chart of 4 actions over 2 arms, makespan 44 s)\n",
            svg.display()
        )
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    let a = two_arm_instance();
    // The CLI's picture is the library's.
    assert_eq!(
        text,
        trlb_render::gantt_svg(
            &a,
            &two_arm_actions(&a),
            &two_arm_schedule(),
            800,
            trlb_render::Labels::Text
        )
    );
    let png = dir.join("gantt.png");
    let o = trlb(&["render", p(&inst), p(&plan), "--gantt", "-o", p(&png)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));

    let html = dir.join("player.html");
    let o = trlb(&["render", p(&inst), p(&plan), "-o", p(&html)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("HTML player, 4 actions, a Gantt chart"));
    let test = "render_draws_the_gantt_chart_and_the_player_colours_actions_by_arm_in_chromium";
    let Some(log) = player_log(test, &dir, &html, "selftest", 30_000) else {
        return;
    };
    assert_eq!(log["ganttBars"], 4);
    assert_eq!(log["armLegend"], "arm 0 arm 1");
    // After the slider to the end, the last action's bar is the current one.
    assert_eq!(log["currentBars"], json!([3]));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_player_takes_an_arm_home_after_a_retreat_in_chromium() {
    // A retreat after arm 1's last action (valid: it only goes home earlier, as it would):
    // played through, the arm's ring travels home (frames drawn on the way) and ends there,
    // while arm 0 stays at its last place point (3, 1).
    let dir = scratch("retreat-player");
    let (inst, plan) = two_arm_files(&dir, |v| v["actions"][3]["retreat"] = json!(true));
    let html = dir.join("player.html");
    let o = trlb(&["render", p(&inst), p(&plan), "-o", p(&html)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let test = "the_player_takes_an_arm_home_after_a_retreat_in_chromium";
    let Some(log) = player_log(test, &dir, &html, "selftest;play=4", 60_000) else {
        return;
    };
    assert!(log["retreatFrames"].as_u64().unwrap() > 0, "{log}");
    assert_eq!(log["armMarks"], json!([[3, 1], [12, 3]]));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bench_records_the_makespan_and_both_naive_baselines_of_two_arm_runs() {
    // What `docs/experiments/run.sh arms` reads: generated two-sided instances, benched for
    // the makespan; every solved record has its makespan and the same plan's under both
    // baselines, the strict naive the longest (it keeps the plan's order).
    let dir = scratch("bench-arms");
    let set = dir.join("o=0.5");
    let o = trlb(&[
        "generate",
        "discs:n=12:density=0.3:height=1000",
        "--arms",
        "two-sided:o=0.5",
        "--count",
        "2",
        "-o",
        p(&set),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.join("arms.jsonl");
    let o = trlb(&[
        "bench",
        p(&set),
        "--planners",
        "auto",
        "--objective",
        "makespan",
        "--seeds",
        "7",
        "--unit",
        "mm",
        "--time-limit",
        "5",
        "-q",
        "-o",
        p(&out),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let records: Vec<Value> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(records.len(), 2);
    for r in &records {
        assert_eq!(r["planner"], "auto@makespan", "{r}");
        assert_eq!(r["scheduler"], "list", "{r}");
        let (list, naive, parallel) = (
            r["makespan_s"].as_f64().unwrap(),
            r["naive_makespan_s"].as_f64().unwrap(),
            r["naive_parallel_makespan_s"].as_f64().unwrap(),
        );
        assert!(list <= parallel && parallel < naive, "{list} {parallel} {naive}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn check_validates_a_direct_transfer_and_names_a_late_taker() {
    let dir = scratch("check-transfer");
    let inst = two_arm_instance();
    let actions = crate::common::two_arms::two_arm_transfer_actions(&inst);
    let (actions, schedule) = trlb::arms::schedule(&inst, &actions, trlb::arms::Scheduler::List).unwrap();
    let plan = Plan {
        actions,
        stats: trlb::Stats::default(),
        schedule: Some(schedule.clone()),
    };
    let (inst_path, plan_path) = (dir.join("two-arms.json"), dir.join("transfer-plan.json"));
    std::fs::write(&inst_path, trlb_io::instance_to_json(&inst)).unwrap();
    let text = trlb_io::plan_to_json(&inst, &plan, None);
    assert!(text.contains("\"kind\": \"handover\""), "{text}");
    std::fs::write(&plan_path, &text).unwrap();
    let o = trlb(&["check", p(&inst_path), p(&plan_path)]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    assert!(out.contains(" over 2 arms, 1 handoff\n"), "{out}");
    // The taker leaves 5 s later: invalid, exit 1, with the reason.
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["actions"][1]["start"] = json!(schedule.timing[1].start + 5.0);
    std::fs::write(&plan_path, v.to_string()).unwrap();
    let o = trlb(&["check", p(&inst_path), p(&plan_path)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).starts_with(
            "trlb: invalid schedule: action 0 (object 1): its taker, action 1 on arm 1, reaches the transfer point at "
        ),
        "{}",
        stderr(&o)
    );
    // A longer exchange than the schedule's (the robot flag): the giver leaves too early.
    std::fs::write(&plan_path, &text).unwrap();
    let o = trlb(&["check", p(&inst_path), p(&plan_path), "--handover-time", "10"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("the handover time 10 s"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).unwrap();
}
