//! The robot model's reach and gripper fields in the instance format's terms (`base`,
//! `reach`, `gripper`; docs/formats.md, "Reach"), read once for every source: instance files
//! and Python dicts (which hand their value over as JSON text) go through [`reach_field`].

use serde_json::Value;
use trlb::{Gripper, Reach, RobotModel, Workspace};

use crate::json::{self, as_object, describe, number_field, numbers};
use crate::shape::json_points;

/// The field names this module reads, in the order they are written.
pub const REACH_FIELDS: [&str; 3] = ["base", "reach", "gripper"];

/// Sets the reach field `key` of `robot` from its JSON value; `Ok(false)` when `key` is not
/// one of [`REACH_FIELDS`] (the caller handles it). Messages name the field.
///
/// ```
/// let mut r = trlb::RobotModel::default_for(&trlb::Workspace { width: 10.0, height: 4.0 });
/// let v = serde_json::json!({"min": 1, "max": 6});
/// assert_eq!(trlb_io::robot::reach_field(&mut r, "reach", &v), Ok(true));
/// assert_eq!(r.reach, trlb::Reach::Radius { min: 1.0, max: 6.0 });
/// let e = trlb_io::robot::reach_field(&mut r, "gripper", &serde_json::json!({"kind": "hand"}));
/// assert!(e.unwrap_err().contains("\"suction\" or \"parallel\""));
/// ```
pub fn reach_field(robot: &mut RobotModel, key: &str, v: &Value) -> Result<bool, String> {
    match key {
        "base" => {
            let p = numbers(v, "base", &[2], "[x, y]")?;
            robot.base = (p[0], p[1]);
        }
        "reach" => robot.reach = parse_reach(v)?,
        "gripper" => robot.gripper = parse_gripper(v)?,
        _ => return Ok(false),
    }
    Ok(true)
}

/// [`reach_field`] on a JSON text (the Python binding's path: `json.dumps` of the value).
pub fn reach_field_text(robot: &mut RobotModel, key: &str, text: &str) -> Result<bool, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("\"{key}\": {e}"))?;
    reach_field(robot, key, &v)
}

/// `"table"`, `{"max": R}`, `{"min": r, "max": R}` or `{"polygon": [[x, y], ...]}`.
fn parse_reach(v: &Value) -> Result<Reach, String> {
    if v.as_str() == Some("table") {
        return Ok(Reach::Table);
    }
    let shape = "\"table\", {\"min\": r, \"max\": R} or {\"polygon\": [[x, y], ...]}";
    let r =
        as_object(v, "\"reach\"").map_err(|_| format!("\"reach\" must be {shape}, got {}", describe(v)))?;
    if let Some(p) = r.get("polygon") {
        if let Some(k) = r.keys().find(|k| *k != "polygon") {
            return Err(format!("\"reach\": {k:?} cannot go with \"polygon\""));
        }
        return Ok(Reach::Polygon {
            points: json_points(p).map_err(|m| format!("\"reach\": polygon: {m}"))?,
        });
    }
    if let Some(k) = r.keys().find(|k| !["min", "max"].contains(&k.as_str())) {
        return Err(format!(
            "\"reach\": unknown field {k:?} (expected min and max, or polygon)"
        ));
    }
    let max = number_field(r, "max").map_err(|m| format!("\"reach\": {m}"))?;
    let min = match r.get("min") {
        None => 0.0,
        Some(_) => number_field(r, "min").map_err(|m| format!("\"reach\": {m}"))?,
    };
    Ok(Reach::Radius { min, max })
}

/// `"suction"`, `{"kind": "suction"}` or `{"kind": "parallel", "opening": W}`.
fn parse_gripper(v: &Value) -> Result<Gripper, String> {
    let kind_of = |k: &str, g: Option<&serde_json::Map<String, Value>>| match (k, g) {
        ("suction", _) => Ok(Gripper::Suction),
        ("parallel", Some(g)) => Ok(Gripper::Parallel {
            opening: number_field(g, "opening").map_err(|m| format!("\"gripper\": {m}"))?,
        }),
        ("parallel", None) => {
            Err("\"gripper\": a parallel gripper needs {\"kind\": \"parallel\", \"opening\": W}".to_string())
        }
        (other, _) => Err(format!(
            "\"gripper\": unknown kind {other:?} (expected \"suction\" or \"parallel\")"
        )),
    };
    if let Some(k) = v.as_str() {
        return kind_of(k, None);
    }
    let g = as_object(v, "\"gripper\"")?;
    let kind = json::string_field(g, "kind").map_err(|m| format!("\"gripper\": {m}"))?;
    kind_of(kind, Some(g))
}

/// The reach fields of `robot` that differ from the default for `workspace`, as `, "key":
/// value` parts of the `robot` object in [`REACH_FIELDS`] order (empty for the default). A
/// radius reach always has its base written: the ring is around it.
pub(crate) fn reach_fields_json(robot: &RobotModel, workspace: &Workspace) -> String {
    let d = RobotModel::default_for(workspace);
    let mut out = String::new();
    if robot.base != d.base || matches!(robot.reach, Reach::Radius { .. }) {
        out.push_str(&format!(
            ", \"base\": {}",
            json::num_array(&[robot.base.0, robot.base.1])
        ));
    }
    if robot.reach != d.reach {
        out.push_str(&format!(", \"reach\": {}", reach_value(&robot.reach)));
    }
    if robot.gripper != d.gripper {
        out.push_str(&format!(", \"gripper\": {}", gripper_value(&robot.gripper)));
    }
    out
}

/// The reach fields as one JSON object text `{"base": ..., "reach": ..., "gripper": ...}`,
/// every field written (the Python binding's `Instance.robot` reads it with `json.loads`).
pub fn reach_json(robot: &RobotModel) -> String {
    format!(
        "{{ \"base\": {}, \"reach\": {}, \"gripper\": {} }}",
        json::num_array(&[robot.base.0, robot.base.1]),
        reach_value(&robot.reach),
        gripper_value(&robot.gripper)
    )
}

/// A reach as its JSON value.
fn reach_value(reach: &Reach) -> String {
    match reach {
        Reach::Table => json::string("table"),
        Reach::Radius { min, max } => {
            format!("{{ \"min\": {}, \"max\": {} }}", json::num(*min), json::num(*max))
        }
        Reach::Polygon { points } => {
            let pts: Vec<String> = points.iter().map(|p| json::num_array(p)).collect();
            format!("{{ \"polygon\": [{}] }}", pts.join(", "))
        }
    }
}

/// A gripper as its JSON value.
fn gripper_value(gripper: &Gripper) -> String {
    match gripper {
        Gripper::Suction => "{ \"kind\": \"suction\" }".to_string(),
        Gripper::Parallel { opening } => {
            format!(
                "{{ \"kind\": \"parallel\", \"opening\": {} }}",
                json::num(*opening)
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{instance_from_json, instance_to_json};

    const CORNER: &str = r#"{"format": "trlb-instance/1", "workspace": {"width": 10, "height": 4},
      "robot": {"reach": {"polygon": [[0, 0], [7, 0], [7, 4], [0, 4]]}, "gripper": {"kind": "parallel", "opening": 2}},
      "objects": [{"id": 5, "shape": {"kind": "disc", "radius": 1}, "start": [2, 2], "goal": [5, 2]}]}"#;

    #[test]
    fn reach_fields_round_trip_and_name_what_is_wrong() {
        let inst = instance_from_json(CORNER).unwrap();
        let text = instance_to_json(&inst);
        assert!(
            text.contains(r#""reach": { "polygon": [[0.0, 0.0], [7.0, 0.0], [7.0, 4.0], [0.0, 4.0]] }, "gripper": { "kind": "parallel", "opening": 2.0 }"#),
            "{text}"
        );
        assert_eq!(instance_from_json(&text).unwrap().robot(), inst.robot());
        let radius = CORNER.replace(
            r#"{"polygon": [[0, 0], [7, 0], [7, 4], [0, 4]]}"#,
            r#"{"min": 1, "max": 6}"#,
        );
        let text = instance_to_json(
            &instance_from_json(&radius.replace("\"reach\"", "\"base\": [0, 0], \"reach\"")).unwrap(),
        );
        assert!(
            text.contains(r#""base": [0.0, 0.0], "reach": { "min": 1.0, "max": 6.0 }"#),
            "{text}"
        );
        for (from, to, says) in [
            (
                "[5, 2]",
                "[8, 2]",
                "object 5: goal pose (8, 2) is out of the robot's reach by 1.000000",
            ),
            (
                "\"opening\": 2",
                "\"opening\": 1",
                "object 5: disc 2 wide at its narrowest is too wide",
            ),
            (
                "\"opening\": 2",
                "\"opening\": -1",
                "robot: gripper opening -1 must be positive",
            ),
            (
                "\"kind\": \"parallel\"",
                "\"kind\": \"claw\"",
                "robot: \"gripper\": unknown kind \"claw\"",
            ),
            (
                "\"polygon\"",
                "\"polygone\"",
                "robot: \"reach\": unknown field \"polygone\"",
            ),
            (
                "[7, 4], [0, 4]",
                "[0, 4], [7, 4]",
                "robot: invalid reach polygon: ",
            ),
        ] {
            let e = instance_from_json(&CORNER.replace(from, to))
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{to}: {e}");
        }
    }
}
