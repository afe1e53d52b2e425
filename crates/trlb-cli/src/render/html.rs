//! The self-contained HTML player: one file, inline CSS and JavaScript, the instance and
//! the plan embedded as JSON. It needs no network and no server (it opens from `file://`).
//!
//! The page's state is in the DOM for people and tests: `#current-action` (the text of
//! [`trlb_render::action_label`] for the current step), `#step-label`, the slider `#slider`,
//! `body[data-step]` and `body[data-playing]`, and `#errors` (every script error caught).
//! Opened with `#selftest` in the address it plays, pauses and steps by itself and writes
//! what it saw as JSON into `#test-log`.
//!
//! With a schedule over several arms (issue 30) each action is coloured by its arm
//! ([`trlb_render::arm_colour`]: the action list, the object in flight, a legend `arm 0`,
//! `arm 1`, ...) and `#gantt-figure` holds the schedule's Gantt chart
//! ([`trlb_render::gantt_svg`], the picture of `trlb render --gantt`), the current action's
//! bar highlighted, and each arm's end effector is a ring in its colour: at home, carrying
//! the object in flight, at its last place point, and on its way home after a retreat (at the
//! arm's speed relative to the action's own time); without one the page looks as it always did.

use serde_json::{Value, json};
use trlb::arms::Schedule;
use trlb::{Action, Instance, Shape};

use trlb_render::{Labels, Look, action_label, arm_colour, arm_rows, gantt_svg};

const TEMPLATE: &str = include_str!("player.html");
const SCRIPT: &str = include_str!("player.js");
const STYLE: &str = include_str!("player.css");

fn shape_json(shape: &Shape) -> Value {
    match shape {
        Shape::Disc { radius } => json!({ "kind": "disc", "radius": radius }),
        Shape::Rectangle { length, width } => {
            json!({ "kind": "rectangle", "length": length, "width": width })
        }
        Shape::Ellipse { length, width } => json!({ "kind": "ellipse", "length": length, "width": width }),
        Shape::Polygon { points } => json!({ "kind": "polygon", "points": points }),
    }
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The data the player draws: workspace, objects (shape, poses, colours, label anchor),
/// actions with their labels, the plan's `stats` object, and the schedule (`arms`: the arms'
/// colours, homes and speeds, per action `[arm, start, end, handoff, retreat]`; `null`
/// without a schedule: the page then draws no arm).
fn player_data(
    inst: &Instance,
    actions: &[Action],
    stats: Option<&Value>,
    schedule: Option<&Schedule>,
) -> Value {
    let look = Look::new(inst);
    let ws = inst.workspace();
    let pose = |p: trlb::Pose| [p.x, p.y, p.theta];
    let objects: Vec<Value> = inst
        .objects()
        .iter()
        .enumerate()
        .map(|(i, o)| {
            json!({
                "id": o.id,
                "shape": shape_json(&o.shape),
                "start": pose(o.start),
                "goal": pose(o.goal),
                "fill": look.fill[i],
                "stroke": look.stroke[i],
                "anchor": look.anchor[i],
            })
        })
        .collect();
    let acts: Vec<Value> = actions
        .iter()
        .map(|a| json!({ "object": a.object, "to": pose(a.to), "kind": a.kind.as_str() }))
        .collect();
    let labels: Vec<String> = (0..=actions.len())
        .map(|k| action_label(inst, actions, k))
        .collect();
    let buffers = actions
        .iter()
        .filter(|a| a.kind == trlb::ActionKind::Buffer)
        .count();
    json!({
        "name": inst.name(),
        "report": report(inst, actions, stats, schedule),
        "workspace": { "width": ws.width, "height": ws.height, "tolerance": inst.tolerance() },
        "labelSize": (0.75 * look.median_radius).min(0.04 * ws.width.max(ws.height)),
        "objects": objects,
        "actions": acts,
        "labels": labels,
        "counted": { "actions": actions.len(), "buffers": buffers },
        "stats": stats.cloned().unwrap_or(Value::Null),
        "arms": schedule.map_or(Value::Null, |s| {
            let robot = inst.robot();
            let arms = robot.arm_list();
            json!({
                "colours": (0..arm_rows(inst, s)).map(arm_colour).collect::<Vec<_>>(),
                "homes": arms.iter().map(|a| [a.home.0, a.home.1]).collect::<Vec<_>>(),
                "speeds": arms.iter().map(|a| a.speed.unwrap_or(robot.speed)).collect::<Vec<_>>(),
                "timing": s.timing.iter().map(|t| json!([t.arm, t.start, t.end, t.handoff, t.retreat])).collect::<Vec<_>>(),
                "makespan": s.makespan,
            })
        }),
    })
}

/// The panel's report, every number already written by `trlb_io::figures` (the rounding of
/// `trlb solve`'s report line): the headline, a line on the planning run, and the anytime
/// chart's points (improvements: seconds, actions) with their labels and the lower bound.
/// The figures are measured on `actions` with the instance's unit and robot model, so a
/// plan file's old `execution_time_s` of an instance without a unit is never shown.
fn report(inst: &Instance, actions: &[Action], stats: Option<&Value>, schedule: Option<&Schedule>) -> Value {
    use trlb_io::figures::{Headline, duration};
    let stat = |k: &str| stats.and_then(|s| s.get(k));
    let lower_bound = stat("lower_bound").and_then(Value::as_u64).map(|b| b as usize);
    let headline = if actions.is_empty() && stats.is_none() {
        format!("no plan: the instance alone ({} objects)", inst.len())
    } else {
        Headline::of(inst, actions, lower_bound).line()
    };
    let run_time = stat("time_s").and_then(Value::as_f64).filter(|t| t.is_finite());
    let mut planning = Vec::new();
    if let Some(p) = stat("planner").and_then(Value::as_str) {
        let seed = stat("seed").and_then(Value::as_u64).unwrap_or(0);
        planning.push(format!("{p}, seed {seed}"));
    }
    if let Some(t) = run_time {
        planning.push(format!("planned in {}", duration(t)));
    }
    if let Some(lb) = lower_bound {
        planning.push(format!("lower bound {lb}"));
    }
    let trace: Vec<(f64, u64, String)> = stat("improvements")
        .and_then(Value::as_array)
        .map(|list| {
            list.iter()
                .filter_map(|i| {
                    let t = i.get("time_s")?.as_f64()?;
                    let a = i.get("actions")?.as_u64()?;
                    let by = i.get("by").and_then(Value::as_str).unwrap_or("");
                    Some((t, a, by.to_string()))
                })
                .collect()
        })
        .unwrap_or_default();
    let chart = if trace.is_empty() {
        Value::Null
    } else {
        let end = run_time
            .unwrap_or(0.0)
            .max(trace.iter().map(|p| p.0).fold(0.0, f64::max));
        json!({
            "points": trace.iter().map(|(t, a, _)| json!([t, a])).collect::<Vec<_>>(),
            "labels": trace
                .iter()
                .map(|(t, a, by)| format!("{a} actions at {} by {by}", duration(*t)))
                .collect::<Vec<_>>(),
            "end": end,
            "endLabel": duration(end),
            "lowerBound": lower_bound,
        })
    };
    // A schedule's times need a speed; without a unit or a speed given they come from the
    // placeholder speed, and the line says so rather than pass them off as the robot's.
    let schedule_line = schedule.map(|s| {
        let handoffs = s.handoffs();
        format!(
            "schedule: makespan {} over {} arms · {handoffs} handoff{} · {} scheduler{}",
            duration(s.makespan),
            arm_rows(inst, s),
            if handoffs == 1 { "" } else { "s" },
            s.scheduler.as_str(),
            if inst.execution_time_known() {
                ""
            } else {
                " (at the placeholder speed: no unit or speed given)"
            }
        )
    });
    json!({
        "headline": headline,
        "schedule": schedule_line,
        "planning": planning.join(" · "),
        "unit": inst.unit().map(|u| u.to_string()),
        "timeKnown": inst.execution_time_known(),
        "chart": chart,
    })
}

/// JSON text that is safe inside a `<script>` element: `<`, `>` and `&` (which could end the
/// element, open a comment or a `<script>` of their own in the HTML tokenizer) are written as
/// `\u003c`, `\u003e`, `\u0026`. They can occur only inside JSON strings, where the escape is
/// the same string, so `JSON.parse` reads back exactly the data.
fn script_safe_json(data: &Value) -> String {
    let text = serde_json::to_string(data).expect("JSON values serialise");
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '<' => out.push_str("\\u003c"),
            '>' => out.push_str("\\u003e"),
            '&' => out.push_str("\\u0026"),
            c => out.push(c),
        }
    }
    out
}

/// `template` with each `{{KEY}}` replaced by its value, in one pass: text put in (a title
/// or data holding `{{SCRIPT}}`) is never read as a placeholder.
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out = String::with_capacity(template.len() + values.iter().map(|(_, v)| v.len()).sum::<usize>());
    let mut rest = template;
    while let Some(at) = rest.find("{{") {
        out.push_str(&rest[..at]);
        let after = &rest[at + 2..];
        let end = after.find("}}").expect("the template's placeholders are closed");
        let key = &after[..end];
        let (_, value) = values
            .iter()
            .find(|(k, _)| *k == key)
            .unwrap_or_else(|| panic!("no value for the template's {{{{{key}}}}}"));
        out.push_str(value);
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    out
}

/// The player page for `actions` on `inst` (no actions: the instance alone), with the
/// plan's `stats` shown in a table and, with a `schedule` (one timing per action), each
/// action in its arm's colour and the schedule's Gantt chart.
///
/// # Panics
/// When `schedule` does not have one timing per action.
pub fn player_html(
    inst: &Instance,
    actions: &[Action],
    stats: Option<&Value>,
    schedule: Option<&Schedule>,
    title: &str,
) -> String {
    let data = script_safe_json(&player_data(inst, actions, stats, schedule));
    // The chart's text is XML-escaped by gantt_svg, so inline in the page it stays text.
    let gantt = schedule.map_or(String::new(), |s| gantt_svg(inst, actions, s, 760, Labels::Text));
    fill(
        TEMPLATE,
        &[
            ("TITLE", &html_escape(title)),
            ("STYLE", STYLE),
            ("GANTT_HIDDEN", if schedule.is_some() { "" } else { " hidden" }),
            ("GANTT", &gantt),
            ("SCRIPT", SCRIPT),
            ("DATA", &data),
        ],
    )
}

/// The two-arm fixture of the tests (a directory beside this file would be read for an
/// inline module's `#[path]`, so it is declared here).
#[cfg(test)]
#[path = "../../../../tests/support/two_arms.rs"]
mod two_arms;

#[cfg(test)]
mod tests {
    use super::*;

    const INSTANCE: &str = r#"{"format": "trlb-instance/1", "name": "a </script> b",
        "workspace": {"width": 10, "height": 6},
        "objects": [{"id": 3, "shape": {"kind": "disc", "radius": 1}, "start": [2, 3, 0], "goal": [7, 3, 0]}]}"#;

    /// [`INSTANCE`] and its plan: the disc to its goal.
    fn one_disc_to_its_goal() -> (Instance, [Action; 1]) {
        let inst = trlb_io::instance_from_json(INSTANCE).unwrap();
        let actions = [Action {
            object: 0,
            to: trlb::Pose::new(7.0, 3.0, 0.0),
            kind: trlb::ActionKind::Goal,
        }];
        (inst, actions)
    }

    #[test]
    fn page_is_self_contained_and_data_cannot_close_the_script() {
        let (inst, actions) = one_disc_to_its_goal();
        let page = player_html(&inst, &actions, None, None, "t & <x>");
        assert!(page.contains("<title>t &amp; &lt;x&gt;</title>"));
        assert_eq!(page.matches("</script>").count(), page.matches("<script").count());
        assert!(!page.contains("{{"), "a placeholder was left");
        for external in ["src=\"http", "href=\"http", "@import", "url(http"] {
            assert!(!page.contains(external), "{external}");
        }
        assert!(page.contains("Action 1/1: object 3 to goal at (7, 3, 0)"));
    }

    #[test]
    fn the_report_is_measured_on_the_instance_and_its_unit() {
        let (inst, actions) = one_disc_to_its_goal();
        // An old plan file's time of an instance without a unit is not taken.
        let stats = json!({ "lower_bound": 1, "execution_time_s": 31.6, "time_s": 0.004,
            "improvements": [{ "time_s": 0.003, "actions": 1, "by": "auto" }] });
        let r = report(&inst, &actions, Some(&stats), None);
        // Travel: home (5, 0) -> (2, 3) -> (7, 3) -> home: sqrt(18) + 5 + sqrt(13).
        let travel = 18f64.sqrt() + 5.0 + 13f64.sqrt();
        assert_eq!(
            r["headline"],
            format!(
                "1 action (0 to buffers) · proven optimal · robot time unknown (no unit or speed) · travel {}",
                trlb_io::figures::length(travel, None)
            )
        );
        assert_eq!(r["timeKnown"], false);
        assert_eq!(r["chart"]["labels"][0], "1 actions at 0.003 s by auto");
        let cm = inst.with_unit(Some("cm".parse().unwrap()));
        let r = report(&cm, &actions, Some(&stats), None);
        let time = travel / 50.0 + 2.0;
        assert_eq!(
            r["headline"],
            format!(
                "1 action (0 to buffers) · proven optimal · robot ≈ {} · travel {}",
                trlb_io::figures::duration(time),
                trlb_io::figures::length(travel, Some("cm".parse().unwrap()))
            )
        );
        assert_eq!(
            report(&cm, &[], None, None)["headline"],
            "no plan: the instance alone (1 objects)"
        );
    }

    /// Names and free-form plan statistics that would break a page escaped only for `</`: an
    /// HTML comment opener with a script tag (the data script swallowed the player), a closing
    /// tag, an ampersand entity, and a template placeholder.
    const HOSTILE: [&str; 4] = [
        "<!--<script>",
        "</script><script>alert(1)</script>",
        "&lt; &amp; ]]> <![CDATA[",
        "{{SCRIPT}} {{DATA}}",
    ];

    #[test]
    fn hostile_names_and_stats_reach_the_player_as_exactly_the_json_and_leave_its_script_intact() {
        use scraper::{Html, Selector};
        for hostile in HOSTILE {
            let text = INSTANCE.replace(r#""a </script> b""#, &serde_json::to_string(hostile).unwrap());
            let inst = trlb_io::instance_from_json(&text).unwrap();
            let stats = json!({ "planner": hostile, hostile: [hostile] });
            let page = player_html(&inst, &[], Some(&stats), None, hostile);
            // An HTML5 parser (as a browser) finds the three scripts, the data whole.
            let doc = Html::parse_document(&page);
            let scripts: Vec<_> = doc.select(&Selector::parse("script").unwrap()).collect();
            assert_eq!(scripts.len(), 3, "{hostile}: {page}");
            let data = doc
                .select(&Selector::parse("script#trlb-data").unwrap())
                .next()
                .unwrap();
            let parsed: Value = serde_json::from_str(&data.text().collect::<String>()).unwrap();
            assert_eq!(parsed, player_data(&inst, &[], Some(&stats), None), "{hostile}");
            assert_eq!(
                scripts[2].text().collect::<String>(),
                format!("\n{SCRIPT}\n"),
                "{hostile}"
            );
            let title = doc.select(&Selector::parse("title").unwrap()).next().unwrap();
            assert_eq!(title.text().collect::<String>(), hostile);
            let h1 = doc.select(&Selector::parse("h1").unwrap()).next().unwrap();
            assert_eq!(h1.text().collect::<String>(), hostile);
        }
    }

    use super::two_arms;

    #[test]
    fn with_a_schedule_the_page_holds_the_gantt_chart_and_the_arms_colours_and_without_none() {
        use scraper::{Html, Selector};
        let inst = two_arms::two_arm_instance();
        let actions = two_arms::two_arm_actions(&inst);
        let schedule = two_arms::two_arm_schedule();
        let page = player_html(&inst, &actions, None, Some(&schedule), "two arms");
        let doc = Html::parse_document(&page);
        let figure = doc
            .select(&Selector::parse("figure#gantt-figure").unwrap())
            .next()
            .unwrap();
        assert_eq!(figure.value().attr("hidden"), None);
        let bars: Vec<_> = figure.select(&Selector::parse("svg rect.bar").unwrap()).collect();
        assert_eq!(bars.len(), actions.len());
        for bar in bars {
            let k: usize = bar.value().attr("data-action").unwrap().parse().unwrap();
            assert_eq!(bar.value().attr("fill"), Some(arm_colour(schedule.timing[k].arm)));
        }
        assert_eq!(
            figure.select(&Selector::parse("svg rect.row").unwrap()).count(),
            2
        );
        // The data: the arms' colours and every action's timing, the report's schedule line.
        let data = player_data(&inst, &actions, None, Some(&schedule));
        assert_eq!(data["arms"]["colours"], json!([arm_colour(0), arm_colour(1)]));
        assert_eq!(
            data["arms"]["timing"][3],
            json!([1, schedule.timing[3].start, schedule.timing[3].end, false, false])
        );
        assert_eq!(data["arms"]["timing"][0][3], json!(true));
        assert_eq!(
            data["report"]["schedule"],
            "schedule: makespan 44 s over 2 arms · 1 handoff · list scheduler (at the placeholder speed: no unit or speed given)"
        );
        let cm = inst.clone().with_unit(Some("cm".parse().unwrap()));
        assert_eq!(
            player_data(&cm, &actions, None, Some(&schedule))["report"]["schedule"],
            "schedule: makespan 44 s over 2 arms · 1 handoff · list scheduler"
        );
        // Without a schedule: no chart, no arms, the figure hidden.
        let page = player_html(&inst, &actions, None, None, "two arms");
        let doc = Html::parse_document(&page);
        let figure = doc
            .select(&Selector::parse("figure#gantt-figure").unwrap())
            .next()
            .unwrap();
        assert_eq!(figure.value().attr("hidden"), Some(""));
        assert_eq!(figure.select(&Selector::parse("svg").unwrap()).count(), 0);
        assert!(!page.contains("class=\"bar"), "a bar without a schedule");
        assert_eq!(player_data(&inst, &actions, None, None)["arms"], Value::Null);
        assert_eq!(
            player_data(&inst, &actions, None, None)["report"]["schedule"],
            Value::Null
        );
    }
}
