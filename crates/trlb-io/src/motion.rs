//! `trlb-trajectory/1`: a plan's gripper waypoints ([`trlb::motion::Trajectory`]) as a file
//! (see `docs/formats.md`, "Trajectory").

use trlb::Instance;
use trlb::motion::{Trajectory, Waypoint};

use crate::json;

/// The `format` tag of trajectory files.
pub const TRAJECTORY_FORMAT: &str = "trlb-trajectory/1";

/// Writes a trajectory of `inst` as `trlb-trajectory/1`: objects by id, one waypoint a line,
/// every number in its shortest exact form; `instance_label` and `plan_label` (the
/// arguments the command was given) are written when known.
///
/// # Panics
/// When an action's object index is not an object of `inst`.
pub fn trajectory_to_json(
    inst: &Instance,
    tr: &Trajectory,
    instance_label: Option<&str>,
    plan_label: Option<&str>,
) -> String {
    let mut out = String::new();
    out.push_str("{\n");
    out.push_str(&format!("  \"format\": {},\n", json::string(TRAJECTORY_FORMAT)));
    for (key, label) in [("instance", instance_label), ("plan", plan_label)] {
        if let Some(l) = label {
            out.push_str(&format!("  \"{key}\": {},\n", json::string(l)));
        }
    }
    out.push_str(&format!(
        "  \"frame\": \"table\",\n  \"unit_m\": {},\n  \"table_top_m\": {},\n  \"travel_height_m\": {},\n  \"execution_time_s\": {},\n",
        json::num(tr.unit_m),
        json::num(tr.table_top_m),
        json::num(tr.travel_height_m),
        json::num(tr.duration_s())
    ));
    out.push_str(&format!("  \"start\": {},\n", waypoint(&tr.start)));
    if tr.actions.is_empty() {
        out.push_str("  \"actions\": [],\n");
    } else {
        out.push_str("  \"actions\": [\n");
        for (k, a) in tr.actions.iter().enumerate() {
            out.push_str(&format!(
                "    {{ \"object\": {}, \"kind\": {}, \"from\": {}, \"to\": {}, \"height_m\": {},\n      \"waypoints\": [\n",
                inst.objects()[a.object].id,
                json::string(a.kind.as_str()),
                json::num_array(&a.from),
                json::num_array(&a.to),
                json::num(a.height_m)
            ));
            let lines: Vec<String> = a
                .waypoints
                .iter()
                .map(|w| format!("        {}", waypoint(w)))
                .collect();
            out.push_str(&lines.join(",\n"));
            let sep = if k + 1 < tr.actions.len() { "," } else { "" };
            out.push_str(&format!("\n      ] }}{sep}\n"));
        }
        out.push_str("  ],\n");
    }
    out.push_str(&format!("  \"end\": {}\n}}\n", waypoint(&tr.end)));
    out
}

/// `{ "phase": ..., "t": ..., "position": [...], "orientation": [...], "gripper": ... }`.
fn waypoint(w: &Waypoint) -> String {
    format!(
        "{{ \"phase\": {}, \"t\": {}, \"position\": {}, \"orientation\": {}, \"gripper\": {} }}",
        json::string(w.phase.as_str()),
        json::num(w.t),
        json::num_array(&w.position),
        json::num_array(&w.orientation),
        json::string(if w.closed { "closed" } else { "open" })
    )
}
