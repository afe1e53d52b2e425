//! `trlb-plan/1`: plans as files (see `docs/formats.md`).

use std::path::Path;

use serde_json::{Map, Value};
use trlb::arms::{Schedule, Scheduler, Timing};
use trlb::{Action, ActionKind, Instance, Plan, Pose};

use crate::IoError;
use crate::instance::{check_format, pose_array};
use crate::json::{self, as_object, describe, field};
use crate::stats::PlanStats;

/// The `format` tag of plan files.
pub const PLAN_FORMAT: &str = "trlb-plan/1";

/// Writes a plan as `trlb-plan/1`: actions name objects by id, `instance` is written when
/// `instance_label` is given, `stats` is [`PlanStats`] (`planner`, `seed`,
/// `time_s`, `actions`, `buffers`, `collision_checks`, `lower_bound`, `lower_bound_exact`,
/// `running_buffer`, `tree_nodes`, `expansions`, and the certificate: `gap`, `proven_optimal`,
/// `improvements`). One action a line; deterministic: the same plan and stats give the same
/// text, and two runs with the same seed and no time cut give files that differ only in the
/// times (`time_s`, and the `time_s` of each improvement).
///
/// With a schedule ([`Plan::schedule`], a robot with several arms) each action also carries
/// `arm`, `start` and `end` (and `"handoff": true` on the first half of a handoff, a direct
/// transfer's `"kind": "handover"` included,
/// `"retreat": true` on an action after which the arm returns home), and a
/// top-level `schedule` object after the actions gives `scheduler`, `makespan`, `handoffs` and
/// `arms` (the robot's arm count). Without one the file is exactly what it was before
/// schedules existed.
///
/// [`trlb::Stats::peak_rss_bytes`] is not written: it is a high-water mark of the whole
/// process (in a sweep or a Python session it counts other work too), not a property of the
/// plan, and it would make same-seed plan files differ on a second line. It is reported by
/// `trlb solve` on standard error, in `trlb bench` records and in the Python stats dict.
///
/// # Panics
/// When an action's object index is not an object of `inst`, or a schedule does not have
/// one timing per action.
pub fn plan_to_json(inst: &Instance, plan: &Plan, instance_label: Option<&str>) -> String {
    let mut out = String::new();
    out.push_str("{\n");
    out.push_str(&format!("  \"format\": {},\n", json::string(PLAN_FORMAT)));
    if let Some(label) = instance_label {
        out.push_str(&format!("  \"instance\": {},\n", json::string(label)));
    }
    if let Some(s) = &plan.schedule {
        assert_eq!(s.timing.len(), plan.actions.len(), "one timing per action");
    }
    if plan.actions.is_empty() {
        out.push_str("  \"actions\": [],\n");
    } else {
        out.push_str("  \"actions\": [\n");
        for (k, a) in plan.actions.iter().enumerate() {
            let sep = if k + 1 < plan.actions.len() { "," } else { "" };
            let timing = plan.schedule.as_ref().map_or(String::new(), |s| {
                let t = s.timing[k];
                format!(
                    ", \"arm\": {}, \"start\": {}, \"end\": {}{}{}",
                    t.arm,
                    json::num(t.start),
                    json::num(t.end),
                    if t.handoff { ", \"handoff\": true" } else { "" },
                    if t.retreat { ", \"retreat\": true" } else { "" }
                )
            });
            out.push_str(&format!(
                "    {{ \"object\": {}, \"to\": {}, \"kind\": {}{timing} }}{sep}\n",
                inst.objects()[a.object].id,
                pose_array(a.to),
                json::string(a.kind.as_str())
            ));
        }
        out.push_str("  ],\n");
    }
    if let Some(s) = &plan.schedule {
        out.push_str(&format!(
            "  \"schedule\": {{ \"scheduler\": {}, \"makespan\": {}, \"handoffs\": {}, \"arms\": {} }},\n",
            json::string(s.scheduler.as_str()),
            json::num(s.makespan),
            s.handoffs(),
            inst.robot().arm_list().len()
        ));
    }
    // The stats object as serde_json's pretty printer lays it out, indented one level.
    let stats = serde_json::to_string_pretty(&PlanStats::from(&plan.stats)).expect("statistics serialise");
    out.push_str("  \"stats\": ");
    out.push_str(&stats.replace('\n', "\n  "));
    out.push_str("\n}\n");
    out
}

/// Reads the actions of a `trlb-plan/1` text, resolving object ids to indices of `inst`.
///
/// `stats` and `instance` are ignored (free-form). `to` is `[x, y, theta]` (`[x, y]` is
/// accepted for a disc). `kind` is `goal`, `buffer` or `handover` (a direct transfer between
/// two arms: the object held at `to`, taken over by the next action). When `kind` is missing it is inferred (`goal` when `to` equals the
/// object's goal pose within the workspace tolerance). Nothing is replayed: whether the plan
/// is valid is the checker's business. Errors name the action index: an unknown id
/// ([`IoError::UnknownObject`]), a pose that is not finite numbers ([`IoError::NonFinite`]),
/// or a bad `kind` / missing field ([`IoError::Format`]). The schedule's fields, when the file
/// has them, are read as [`plan_and_schedule_from_json`] reads them (and refused the same way).
pub fn plan_from_json(inst: &Instance, text: &str) -> Result<Vec<Action>, IoError> {
    plan_and_schedule_from_json(inst, text).map(|(actions, _)| actions)
}

/// The schedule of a `trlb-plan/1` text ([`plan_and_schedule_from_json`]): `None` when the
/// file has none.
pub fn schedule_from_json(inst: &Instance, text: &str) -> Result<Option<Schedule>, IoError> {
    plan_and_schedule_from_json(inst, text).map(|(_, schedule)| schedule)
}

/// The actions of a `trlb-plan/1` text ([`plan_from_json`]) and its schedule: `None` when the
/// file has no top-level `schedule` object (and then no action may carry `arm`, `start`,
/// `end`, `handoff` or `retreat`). With one, every action needs `arm` (an index of the robot's
/// arm list, [`trlb::RobotModel::arm_list`]), `start` and `end` (numbers, seconds); `handoff`
/// and `retreat` are optional (`false`). The `schedule` object needs `scheduler` (`"naive"` or `"list"`),
/// `makespan` (a number of seconds), `handoffs` (the number of actions marked `handoff`) and
/// `arms` (the robot's arm count). Errors ([`IoError::Format`]) name the action and the
/// field, or the `schedule` object's field. Whether the schedule is valid is
/// [`trlb::arms::validate_schedule`]'s business.
pub fn plan_and_schedule_from_json(
    inst: &Instance,
    text: &str,
) -> Result<(Vec<Action>, Option<Schedule>), IoError> {
    let v = json::parse(text)?;
    let top = as_object(&v, "a plan file").map_err(IoError::format)?;
    check_format(top, PLAN_FORMAT)?;
    let list = field(top, "actions").map_err(IoError::format)?;
    let list = list
        .as_array()
        .ok_or_else(|| IoError::format(format!("\"actions\" must be an array, got {}", describe(list))))?;
    let header = match top.get("schedule") {
        None => None,
        Some(s) => Some(schedule_header(inst, s).map_err(|m| IoError::format(format!("\"schedule\": {m}")))?),
    };
    let tol = inst.workspace().tolerance();
    let mut actions = Vec::with_capacity(list.len());
    let mut timing = Vec::new();
    for (k, a) in list.iter().enumerate() {
        let err = |m: String| IoError::format(format!("action {k}: {m}"));
        let obj = as_object(a, "an action").map_err(err)?;
        let id = field(obj, "object")
            .and_then(|v| json::uint(v, "object"))
            .map_err(err)?;
        let object = inst.index_of(id).ok_or(IoError::UnknownObject {
            file: None,
            action: k,
            id,
        })?;
        let disc = matches!(inst.objects()[object].shape, trlb::Shape::Disc { .. });
        let to_v = field(obj, "to").map_err(err)?;
        let to = pose(to_v, disc).map_err(|msg| IoError::NonFinite {
            file: None,
            action: k,
            msg,
        })?;
        let kind = match obj.get("kind") {
            None => {
                if to.approx_eq(&inst.objects()[object].goal, tol) {
                    ActionKind::Goal
                } else {
                    ActionKind::Buffer
                }
            }
            Some(Value::String(s)) if s == "goal" => ActionKind::Goal,
            Some(Value::String(s)) if s == "buffer" => ActionKind::Buffer,
            Some(Value::String(s)) if s == "handover" => ActionKind::Handover,
            Some(other) => {
                return Err(err(format!(
                    "\"kind\" must be \"goal\", \"buffer\" or \"handover\", got {}",
                    describe(other)
                )));
            }
        };
        actions.push(Action { object, to, kind });
        match &header {
            Some(h) => timing.push(action_timing(obj, h.arms).map_err(err)?),
            None => {
                if let Some(key) = TIMING_KEYS.iter().find(|key| obj.contains_key(**key)) {
                    return Err(err(format!(
                        "\"{key}\" is given but the file has no \"schedule\" object"
                    )));
                }
            }
        }
    }
    let Some(h) = header else {
        return Ok((actions, None));
    };
    let marked = timing.iter().filter(|t| t.handoff).count();
    if marked != h.handoffs {
        return Err(IoError::format(format!(
            "\"schedule\": \"handoffs\" is {} but {marked} action(s) are marked \"handoff\"",
            h.handoffs
        )));
    }
    let schedule = Schedule {
        timing,
        makespan: h.makespan,
        scheduler: h.scheduler,
    };
    Ok((actions, Some(schedule)))
}

/// The per-action fields of a schedule.
const TIMING_KEYS: [&str; 5] = ["arm", "start", "end", "handoff", "retreat"];

/// The top-level `schedule` object's fields.
struct Header {
    scheduler: Scheduler,
    makespan: f64,
    handoffs: usize,
    arms: usize,
}

/// The top-level `schedule` object, its `arms` checked against `inst`'s robot.
fn schedule_header(inst: &Instance, v: &Value) -> Result<Header, String> {
    let obj = as_object(v, "\"schedule\"")?;
    let name = json::string_field(obj, "scheduler")?;
    let scheduler: Scheduler = name.parse().map_err(|_| {
        format!("\"scheduler\" must be \"naive\", \"naive-parallel\" or \"list\", got the string {name:?}")
    })?;
    let makespan = json::number_field(obj, "makespan")?;
    if makespan < 0.0 {
        return Err(format!("\"makespan\" must be 0 or more, got {makespan}"));
    }
    let handoffs = count(obj, "handoffs")?;
    let arms = count(obj, "arms")?;
    let robot_arms = inst.robot().arm_list().len();
    if arms != robot_arms {
        return Err(format!(
            "\"arms\" is {arms} but the instance's robot has {robot_arms} arm(s)"
        ));
    }
    Ok(Header {
        scheduler,
        makespan,
        handoffs,
        arms,
    })
}

/// A required non-negative integer field.
fn count(obj: &Map<String, Value>, key: &str) -> Result<usize, String> {
    let n = field(obj, key).and_then(|v| json::uint(v, key))?;
    usize::try_from(n).map_err(|_| format!("\"{key}\" is too large: {n}"))
}

/// One action's `arm`, `start`, `end`, `handoff` and `retreat`, the arm an index below `arms`.
fn action_timing(obj: &Map<String, Value>, arms: usize) -> Result<Timing, String> {
    let arm = count(obj, "arm")?;
    if arm >= arms {
        return Err(format!(
            "\"arm\" is {arm} but the robot has {arms} arm(s) (0..={})",
            arms - 1
        ));
    }
    let start = json::number_field(obj, "start")?;
    let end = json::number_field(obj, "end")?;
    let flag = |key: &str| match obj.get(key) {
        None => Ok(false),
        Some(Value::Bool(b)) => Ok(*b),
        Some(other) => Err(format!(
            "\"{key}\" must be true or false, got {}",
            describe(other)
        )),
    };
    Ok(Timing {
        arm,
        start,
        end,
        handoff: flag("handoff")?,
        retreat: flag("retreat")?,
    })
}

/// A `to` pose: `[x, y, theta]` (or `[x, y]` for a disc) of finite numbers.
fn pose(v: &Value, disc: bool) -> Result<Pose, String> {
    let arr = v.as_array().ok_or_else(|| format!("got {}", describe(v)))?;
    let ok_len = arr.len() == 3 || (disc && arr.len() == 2);
    if !ok_len {
        return Err(format!("got an array of {} element(s)", arr.len()));
    }
    let mut p = [0.0; 3];
    for (i, x) in arr.iter().enumerate() {
        p[i] = match x.as_f64() {
            Some(x) if x.is_finite() => x,
            _ => return Err(format!("element {i} is {}", describe(x))),
        };
    }
    Ok(Pose::new(p[0], p[1], p[2]))
}

/// Reads a plan file: [`plan_from_json`] on the file's text; errors name the file.
pub fn read_plan_file(inst: &Instance, path: &Path) -> Result<Vec<Action>, IoError> {
    read_plan_and_schedule(inst, path).map(|(actions, _)| actions)
}

/// Reads a plan file and its schedule: [`plan_and_schedule_from_json`] on the file's text
/// (read once); errors name the file.
pub fn read_plan_and_schedule(
    inst: &Instance,
    path: &Path,
) -> Result<(Vec<Action>, Option<Schedule>), IoError> {
    let text = crate::load::read_text(path)?;
    plan_and_schedule_from_json(inst, &text).map_err(|e| e.in_path(path))
}
