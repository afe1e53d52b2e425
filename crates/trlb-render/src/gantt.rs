//! The Gantt chart of a schedule over several arms (issue 30): one row per arm, a bar per
//! action from its start to its end in the arm's colour, handoffs marked, the return home
//! drawn thin, the makespan as a dashed line over a time axis in seconds.
//!
//! Elements carry a `class` (`row`, `bar`, `handoff`, `handoff-link`, `return`, `makespan`,
//! `tick`) and `data-arm` / `data-action` / `data-id`, so tests (and the player's script,
//! which highlights the current action's bar) can find them.

use std::fmt::Write;

use trlb::arms::Schedule;
use trlb::{Action, Instance};

use crate::digits;
use crate::number::num;
use crate::state::action_label;
use crate::svg::{Labels, open, xml_escape};

/// Colours of the arms, `#rrggbb`, in arm order (repeated beyond eight arms): distinct from
/// one another and dark enough for white text.
const ARM_COLOURS: [&str; 8] = [
    "#1f77b4", "#d95f02", "#1b9e77", "#7570b3", "#e7298a", "#66a61e", "#b8860b", "#a6761d",
];

/// The colour of arm `arm` in every picture (the Gantt chart, the player's actions).
pub fn arm_colour(arm: usize) -> &'static str {
    ARM_COLOURS[arm % ARM_COLOURS.len()]
}

/// The rows of `schedule`'s Gantt chart: the robot's arms, more when the schedule names an
/// arm beyond the robot's list (a picture shows what a file says, valid or not).
pub fn arm_rows(inst: &Instance, schedule: &Schedule) -> usize {
    schedule
        .timing
        .iter()
        .map(|t| t.arm + 1)
        .fold(inst.robot().arm_list().len(), usize::max)
}

/// A time step for about `target` ticks over `0..=end` seconds: 1, 2 or 5 times a power of
/// ten.
fn tick_step(end: f64, target: f64) -> f64 {
    let raw = (end / target).max(1e-9);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p)
}

/// Text (or, for rasterising, its digits as strokes) at `(x, y)`, the baseline's middle
/// when `anchor` is `middle`, its start when `start`, its end when `end`.
#[allow(clippy::too_many_arguments)] // one call shape for every text of the chart
fn text(
    out: &mut String,
    labels: Labels,
    s: &str,
    (x, y): (f64, f64),
    size: f64,
    anchor: &str,
    colour: &str,
    class: &str,
) {
    match labels {
        Labels::Text => {
            let _ = writeln!(
                out,
                r#"<text class="{class}" x="{}" y="{}" font-size="{}" font-family="DejaVu Sans, Arial, sans-serif" text-anchor="{anchor}" fill="{colour}">{}</text>"#,
                num(x),
                num(y),
                num(size),
                xml_escape(s)
            );
        }
        Labels::Strokes => {
            let digits: String = s.chars().filter(|c| c.is_ascii_digit() || *c == '.').collect();
            let h = 0.75 * size;
            let w = digits::width(&digits, h);
            let x0 = match anchor {
                "middle" => x - w / 2.0,
                "end" => x - w,
                _ => x,
            };
            let _ = writeln!(
                out,
                r#"<path class="{class}" d="{}" fill="none" stroke="{colour}" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round"/>"#,
                digits::path_data(&digits, x0, y - h, h),
                num(h * 0.14)
            );
        }
    }
}

/// Each way home: `(arm, from, home time)` after every arm's last action and after every
/// retreat ([`trlb::arms::Timing::retreat`]). The motion model of `trlb::arms` (the straight
/// line home at the arm's speed), recomputed here because the picture shows what a schedule
/// says, valid or not.
fn returns(inst: &Instance, actions: &[Action], schedule: &Schedule) -> Vec<(usize, f64, f64)> {
    let robot = inst.robot();
    let arms = robot.arm_list();
    let back = |k: usize, end: f64, at: (f64, f64)| {
        let arm = &arms[k];
        let speed = arm.speed.unwrap_or(robot.speed);
        let d = ((at.0 - arm.home.0).powi(2) + (at.1 - arm.home.1).powi(2)).sqrt();
        (k, end, end + d / speed)
    };
    let mut last: Vec<Option<(f64, (f64, f64))>> = vec![None; arms.len()];
    let mut out = Vec::new();
    for (a, t) in actions.iter().zip(&schedule.timing) {
        if let Some(slot) = last.get_mut(t.arm) {
            if slot.is_none_or(|(end, _)| t.end >= end) {
                *slot = Some((t.end, (a.to.x, a.to.y)));
            }
            if t.retreat {
                out.push(back(t.arm, t.end, (a.to.x, a.to.y)));
            }
        }
    }
    for (k, l) in last.iter().enumerate() {
        if let Some((end, at)) = *l {
            out.push(back(k, end, at));
        }
    }
    // A retreat after an arm's last action is that arm's way home: drawn once.
    out.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    out.dedup();
    out
}

/// The Gantt chart of `schedule` (one timing per action of `actions`, the plan on `inst`),
/// `width` pixels wide: one row per arm of the robot (more when the schedule names an arm
/// beyond the robot's list), a bar per action from its start to its end in the arm's colour
/// ([`arm_colour`]) labelled with the object's id, a handoff's bar outlined in black with a
/// dashed link to the action that takes its object on, the way home after an arm's last
/// action and after each retreat thin, the idle time as the row's grey between bars, and the makespan dashed over a
/// time axis in seconds. Byte-stable like every picture of this crate.
///
/// # Panics
/// When `schedule` does not have one timing per action.
pub fn gantt_svg(
    inst: &Instance,
    actions: &[Action],
    schedule: &Schedule,
    width: u32,
    labels: Labels,
) -> String {
    assert_eq!(schedule.timing.len(), actions.len(), "one timing per action");
    let arms = arm_rows(inst, schedule);
    let returns = returns(inst, actions, schedule);
    let end = schedule
        .timing
        .iter()
        .map(|t| t.end)
        .chain(returns.iter().map(|r| r.2))
        .fold(schedule.makespan, f64::max)
        .max(1e-9);
    let w = f64::from(width);
    let u = w / 800.0;
    let (left, right) = ((70.0 * u).round(), (20.0 * u).round());
    let (top, row_h, gap) = ((34.0 * u).round(), (30.0 * u).round(), (8.0 * u).round());
    let axis_y = top + arms as f64 * (row_h + gap);
    let height = (axis_y + 34.0 * u).ceil();
    let plot = w - left - right;
    let x = |t: f64| left + plot * t / end;
    let row_y = |arm: usize| top + arm as f64 * (row_h + gap);
    let font = (13.0 * u).max(8.0);
    let mut out = String::new();
    let name = inst.name().unwrap_or("trlb instance");
    open(&mut out, w, height, &format!("{name}: schedule over {arms} arms"));
    let handoffs = schedule.handoffs();
    let caption = format!(
        "makespan {} s · {} actions over {arms} arms · {handoffs} handoff{} · {} scheduler",
        num(schedule.makespan),
        actions.len(),
        if handoffs == 1 { "" } else { "s" },
        schedule.scheduler.as_str()
    );
    text(
        &mut out,
        labels,
        &caption,
        (left, 0.62 * top),
        font,
        "start",
        "#222222",
        "caption",
    );
    for arm in 0..arms {
        let y = row_y(arm);
        let _ = writeln!(
            out,
            r##"<rect class="row" data-arm="{arm}" x="{}" y="{}" width="{}" height="{}" fill="#ecece6"/>"##,
            num(left),
            num(y),
            num(plot),
            num(row_h)
        );
        text(
            &mut out,
            labels,
            &format!("arm {arm}"),
            (left - 8.0 * u, y + 0.5 * row_h + 0.35 * font),
            font,
            "end",
            arm_colour(arm),
            "arm-label",
        );
    }
    // The axis: ticks every 1, 2 or 5 x 10^k seconds.
    let step = tick_step(end, (plot / (70.0 * u)).max(2.0));
    let _ = writeln!(
        out,
        r##"<line class="axis" x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="#444444" stroke-width="{3}"/>"##,
        num(left),
        num(axis_y),
        num(left + plot),
        num(u.max(0.7))
    );
    let mut k = 0u32;
    while f64::from(k) * step <= end * (1.0 + 1e-9) {
        let t = f64::from(k) * step;
        let _ = writeln!(
            out,
            r##"<line class="tick" x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="#444444" stroke-width="{3}"/>"##,
            num(x(t)),
            num(axis_y),
            num(axis_y + 5.0 * u),
            num(u.max(0.7))
        );
        text(
            &mut out,
            labels,
            &num(t),
            (x(t), axis_y + 5.0 * u + font),
            0.9 * font,
            "middle",
            "#444444",
            "tick-label",
        );
        k += 1;
    }
    text(
        &mut out,
        labels,
        "s",
        (left + plot, axis_y + 5.0 * u + 2.1 * font),
        0.9 * font,
        "end",
        "#444444",
        "axis-label",
    );
    // Each arm's way home after its last action.
    for &(arm, from, to) in &returns {
        let (y, x0, x1) = (num(row_y(arm) + 0.5 * row_h), num(x(from)), num(x(to)));
        let (colour, sw, home) = (arm_colour(arm), num(3.0 * u), num(to));
        let _ = writeln!(
            out,
            r#"<line class="return" data-arm="{arm}" x1="{x0}" y1="{y}" x2="{x1}" y2="{y}" stroke="{colour}" stroke-width="{sw}" stroke-opacity="0.6"><title>arm {arm} back home at {home} s</title></line>"#
        );
    }
    // Bars, then the handoffs' links on top.
    for (k, (a, t)) in actions.iter().zip(&schedule.timing).enumerate() {
        let id = inst.objects()[a.object].id;
        let (x0, x1) = (x(t.start), x(t.end.max(t.start)));
        let y = row_y(t.arm) + 0.12 * row_h;
        let h = 0.76 * row_h;
        let (class, outline) = if t.handoff {
            (
                "bar handoff",
                format!(
                    r##" stroke="#111111" stroke-width="{}" stroke-dasharray="{} {}""##,
                    num(2.0 * u),
                    num(4.0 * u),
                    num(2.0 * u)
                ),
            )
        } else {
            (
                "bar",
                format!(r##" stroke="#ffffff" stroke-width="{}""##, num(u.max(0.5))),
            )
        };
        let _ = writeln!(
            out,
            r#"<rect class="{class}" data-action="{k}" data-arm="{}" data-id="{id}" x="{}" y="{}" width="{}" height="{}" fill="{}"{outline}><title>{}: arm {}, {} s to {} s{}</title></rect>"#,
            t.arm,
            num(x0),
            num(y),
            num(x1 - x0),
            num(h),
            arm_colour(t.arm),
            xml_escape(&action_label(inst, actions, k + 1)),
            t.arm,
            num(t.start),
            num(t.end),
            if t.handoff { " (handoff)" } else { "" }
        );
        let label = id.to_string();
        if x1 - x0 >= 0.7 * font * (label.len() as f64 + 0.6) {
            text(
                &mut out,
                labels,
                &label,
                ((x0 + x1) / 2.0, y + 0.5 * h + 0.35 * font),
                font,
                "middle",
                "#ffffff",
                "bar-label",
            );
        }
    }
    for (k, (a, t)) in actions.iter().zip(&schedule.timing).enumerate() {
        if !t.handoff {
            continue;
        }
        // The next action of the same object takes it on.
        let Some((j, next)) = actions
            .iter()
            .zip(&schedule.timing)
            .enumerate()
            .skip(k + 1)
            .find(|(_, (b, _))| b.object == a.object)
            .map(|(j, (_, n))| (j, n))
        else {
            continue;
        };
        let (ya, yb) = (row_y(t.arm) + 0.5 * row_h, row_y(next.arm) + 0.5 * row_h);
        let _ = writeln!(
            out,
            r##"<path class="handoff-link" data-action="{k}" data-to="{j}" d="M{} {}L{} {}" fill="none" stroke="#111111" stroke-width="{}" stroke-dasharray="{} {}"/>"##,
            num(x(t.end)),
            num(ya),
            num(x(next.start)),
            num(yb),
            num(1.5 * u),
            num(3.0 * u),
            num(2.0 * u)
        );
    }
    let xm = x(schedule.makespan);
    let _ = writeln!(
        out,
        r##"<line class="makespan" x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="#b00020" stroke-width="{3}" stroke-dasharray="{4} {5}"/>"##,
        num(xm),
        num(top - 4.0 * u),
        num(axis_y),
        num(1.5 * u),
        num(5.0 * u),
        num(3.0 * u)
    );
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_one_two_or_five_times_a_power_of_ten() {
        assert_eq!(tick_step(43.5, 8.0), 10.0);
        assert_eq!(tick_step(10.0, 10.0), 1.0);
        assert_eq!(tick_step(0.7, 6.0), 0.2);
        assert_eq!(tick_step(3000.0, 8.0), 500.0);
    }

    #[test]
    fn arm_colours_differ_and_repeat_after_eight() {
        for a in 0..8 {
            for b in 0..a {
                assert_ne!(arm_colour(a), arm_colour(b));
            }
        }
        assert_eq!(arm_colour(9), arm_colour(1));
    }
}
