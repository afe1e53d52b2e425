//! `trlb-plan/1`: plans as files (see `docs/formats.md`).

use std::path::Path;

use serde_json::Value;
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
/// [`trlb::Stats::peak_rss_bytes`] is not written: it is a high-water mark of the whole
/// process (in a sweep or a Python session it counts other work too), not a property of the
/// plan, and it would make same-seed plan files differ on a second line. It is reported by
/// `trlb solve` on standard error, in `trlb bench` records and in the Python stats dict.
///
/// # Panics
/// When an action's object index is not an object of `inst`.
pub fn plan_to_json(inst: &Instance, plan: &Plan, instance_label: Option<&str>) -> String {
    let mut out = String::new();
    out.push_str("{\n");
    out.push_str(&format!("  \"format\": {},\n", json::string(PLAN_FORMAT)));
    if let Some(label) = instance_label {
        out.push_str(&format!("  \"instance\": {},\n", json::string(label)));
    }
    if plan.actions.is_empty() {
        out.push_str("  \"actions\": [],\n");
    } else {
        out.push_str("  \"actions\": [\n");
        for (k, a) in plan.actions.iter().enumerate() {
            let sep = if k + 1 < plan.actions.len() { "," } else { "" };
            out.push_str(&format!(
                "    {{ \"object\": {}, \"to\": {}, \"kind\": {} }}{sep}\n",
                inst.objects()[a.object].id,
                pose_array(a.to),
                json::string(a.kind.as_str())
            ));
        }
        out.push_str("  ],\n");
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
/// accepted for a disc). When `kind` is missing it is inferred (`goal` when `to` equals the
/// object's goal pose within the workspace tolerance). Nothing is replayed: whether the plan
/// is valid is the checker's business. Errors name the action index: an unknown id
/// ([`IoError::UnknownObject`]), a pose that is not finite numbers ([`IoError::NonFinite`]),
/// or a bad `kind` / missing field ([`IoError::Format`]).
pub fn plan_from_json(inst: &Instance, text: &str) -> Result<Vec<Action>, IoError> {
    let v = json::parse(text)?;
    let top = as_object(&v, "a plan file").map_err(IoError::format)?;
    check_format(top, PLAN_FORMAT)?;
    let list = field(top, "actions").map_err(IoError::format)?;
    let list = list
        .as_array()
        .ok_or_else(|| IoError::format(format!("\"actions\" must be an array, got {}", describe(list))))?;
    let tol = inst.workspace().tolerance();
    let mut actions = Vec::with_capacity(list.len());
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
            Some(other) => {
                return Err(err(format!(
                    "\"kind\" must be \"goal\" or \"buffer\", got {}",
                    describe(other)
                )));
            }
        };
        actions.push(Action { object, to, kind });
    }
    Ok(actions)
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
    let text = crate::load::read_text(path)?;
    plan_from_json(inst, &text).map_err(|e| e.in_path(path))
}
