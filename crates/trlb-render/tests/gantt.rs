//! The Gantt chart of a schedule (issue 30) on the hand-made two-arm schedule.

#[path = "../../../tests/support/two_arms.rs"]
mod two_arms;

use trlb_render::{Labels, arm_colour, gantt_svg};
use two_arms::{two_arm_actions, two_arm_instance, two_arm_schedule};

/// The elements of `svg` whose `class` attribute is exactly `class` (one a line).
fn elements<'a>(svg: &'a str, class: &str) -> Vec<&'a str> {
    let needle = format!(" class=\"{class}\"");
    svg.lines().filter(|l| l.contains(&needle)).collect()
}

/// The value of attribute `name` in element line `line`.
fn attr<'a>(line: &'a str, name: &str) -> &'a str {
    let key = format!(" {name}=\"");
    let at = line.find(&key).unwrap_or_else(|| panic!("no {name} in {line}")) + key.len();
    &line[at..at + line[at..].find('"').unwrap()]
}

#[test]
fn one_row_per_arm_and_one_bar_per_action_in_its_arms_colour() {
    let inst = two_arm_instance();
    let actions = two_arm_actions(&inst);
    let schedule = two_arm_schedule();
    let svg = gantt_svg(&inst, &actions, &schedule, 800, Labels::Text);
    assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
    let rows = elements(&svg, "row");
    assert_eq!(rows.len(), 2, "{svg}");
    let mut bars = elements(&svg, "bar");
    bars.extend(elements(&svg, "bar handoff"));
    assert_eq!(bars.len(), actions.len(), "{svg}");
    let scale = (800.0 - 70.0 - 20.0) / schedule.makespan;
    for bar in &bars {
        let k: usize = attr(bar, "data-action").parse().unwrap();
        let t = schedule.timing[k];
        assert_eq!(attr(bar, "data-arm"), t.arm.to_string());
        assert_eq!(attr(bar, "fill"), arm_colour(t.arm), "{bar}");
        assert_eq!(
            attr(bar, "data-id"),
            inst.objects()[actions[k].object].id.to_string()
        );
        // From start to end on the time axis, in its arm's row.
        let x: f64 = attr(bar, "x").parse().unwrap();
        let w: f64 = attr(bar, "width").parse().unwrap();
        assert!((x - (70.0 + scale * t.start)).abs() < 2e-3, "{bar}");
        assert!((w - scale * (t.end - t.start)).abs() < 2e-3, "{bar}");
        let y: f64 = attr(bar, "y").parse().unwrap();
        let row_y: f64 = attr(rows[t.arm], "y").parse().unwrap();
        assert!(y > row_y && y < row_y + 30.0, "{bar}");
    }
    // The handoff: its bar outlined and a link to the action taking object 1 on.
    let handoff = elements(&svg, "bar handoff");
    assert_eq!(handoff.len(), 1);
    assert_eq!(attr(handoff[0], "data-action"), "0");
    let links = elements(&svg, "handoff-link");
    assert_eq!(links.len(), 1);
    assert_eq!(
        (attr(links[0], "data-action"), attr(links[0], "data-to")),
        ("0", "3")
    );
    // Arm 1's idle gap: between its two bars the row shows.
    let arm1: Vec<&&str> = bars.iter().filter(|b| attr(b, "data-arm") == "1").collect();
    let end0: f64 =
        attr(arm1[0], "x").parse::<f64>().unwrap() + attr(arm1[0], "width").parse::<f64>().unwrap();
    let start1: f64 = attr(arm1[1], "x").parse().unwrap();
    assert!((start1 - end0 - 1.4 * scale).abs() < 2e-3, "{end0} {start1}");
    // Each arm's way home, the makespan at the right end of the axis, in seconds.
    assert_eq!(elements(&svg, "return").len(), 2);
    let makespan = elements(&svg, "makespan");
    assert_eq!(attr(makespan[0], "x1"), "780");
    assert!(
        svg.contains(">makespan 43.541 s · 4 actions over 2 arms · 1 handoff · list scheduler</text>"),
        "{svg}"
    );
    assert!(svg.contains(">arm 0</text>") && svg.contains(">arm 1</text>"));
    assert!(
        elements(&svg, "tick-label")
            .iter()
            .any(|l| l.ends_with(">40</text>")),
        "{svg}"
    );
    // Byte-stable.
    assert_eq!(svg, gantt_svg(&inst, &actions, &schedule, 800, Labels::Text));
}

#[test]
fn stroked_labels_keep_only_numbers() {
    let inst = two_arm_instance();
    let actions = two_arm_actions(&inst);
    let svg = gantt_svg(&inst, &actions, &two_arm_schedule(), 400, Labels::Strokes);
    assert!(!svg.contains("<text"), "{svg}");
    assert_eq!(elements(&svg, "row").len(), 2);
    assert_eq!(
        elements(&svg, "bar").len() + elements(&svg, "bar handoff").len(),
        4
    );
}

#[test]
fn a_schedule_naming_an_arm_beyond_the_robots_gets_its_row() {
    let inst = two_arm_instance();
    let actions = two_arm_actions(&inst);
    let mut schedule = two_arm_schedule();
    schedule.timing[2].arm = 2;
    let svg = gantt_svg(&inst, &actions, &schedule, 800, Labels::Text);
    assert_eq!(elements(&svg, "row").len(), 3);
    assert!(
        elements(&svg, "bar")
            .iter()
            .any(|b| attr(b, "fill") == arm_colour(2))
    );
}

/// docs/two-arm-gantt.svg (shown in docs/cli.md) is this chart of the fixture, current:
/// `TRLB_UPDATE_SNAPSHOTS=1 cargo test -p trlb-render --test gantt` rewrites it.
#[test]
fn the_docs_picture_is_current() {
    let inst = two_arm_instance();
    let svg = gantt_svg(
        &inst,
        &two_arm_actions(&inst),
        &two_arm_schedule(),
        800,
        Labels::Text,
    );
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/two-arm-gantt.svg");
    if std::env::var_os("TRLB_UPDATE_SNAPSHOTS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &svg).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == svg,
        "{} is not the chart of tests/support/two_arms.rs: rewrite it with TRLB_UPDATE_SNAPSHOTS=1 cargo test -p trlb-render --test gantt",
        path.display()
    );
}

#[test]
fn a_retreat_draws_its_way_home() {
    let inst = two_arm_instance();
    let actions = two_arm_actions(&inst);
    let mut schedule = two_arm_schedule();
    // Arm 0 retreats after the handoff (placed at (6, 1), home (0, 3), speed 0.5).
    schedule.timing[0].retreat = true;
    let svg = gantt_svg(&inst, &actions, &schedule, 800, Labels::Text);
    let returns = elements(&svg, "return");
    assert_eq!(returns.len(), 3, "{svg}");
    let arm0: Vec<&&str> = returns.iter().filter(|l| attr(l, "data-arm") == "0").collect();
    assert_eq!(arm0.len(), 2, "{svg}");
    let scale = (800.0 - 70.0 - 20.0) / schedule.makespan;
    let (x1, x2): (f64, f64) = (
        attr(arm0[0], "x1").parse().unwrap(),
        attr(arm0[0], "x2").parse().unwrap(),
    );
    let back = 40f64.sqrt() / 0.5;
    assert!(
        (x1 - (70.0 + scale * schedule.timing[0].end)).abs() < 2e-3,
        "{}",
        arm0[0]
    );
    assert!((x2 - x1 - scale * back).abs() < 2e-3, "{}", arm0[0]);
    // A retreat after the arm's last action is its way home: drawn once.
    let mut last = two_arm_schedule();
    last.timing[2].retreat = true;
    let svg = gantt_svg(&inst, &actions, &last, 800, Labels::Text);
    assert_eq!(elements(&svg, "return").len(), 2, "{svg}");
}
