//! The robot model's reach, gripper and arm fields in the instance format's terms (`base`,
//! `reach`, `gripper`, `arms`, `arm_separation`; docs/formats.md, "Reach" and "Several
//! arms"), read once for every source: instance files and Python dicts (which hand their
//! value over as JSON text) go through [`reach_field`].

use serde_json::Value;
use trlb::{Arm, Gripper, Reach, RobotModel, Workspace};

use crate::json::{self, as_object, describe, number, number_field, numbers};
use crate::shape::json_points;

/// The field names this module reads, in the order they are written.
pub const REACH_FIELDS: [&str; 5] = ["base", "reach", "gripper", "arms", "arm_separation"];

/// The single arm's fields that a robot with `arms` must not give (they would be unused).
const SINGLE_ARM_FIELDS: [&str; 2] = ["base", "reach"];

/// Refuses a robot object (its keys) giving both `arms` and a single arm's `base` or
/// `reach`, naming the field.
pub fn check_arms_exclusive<'a>(keys: impl IntoIterator<Item = &'a str> + Clone) -> Result<(), String> {
    if !keys.clone().into_iter().any(|k| k == "arms") {
        return Ok(());
    }
    match keys.into_iter().find(|k| SINGLE_ARM_FIELDS.contains(k)) {
        Some(k) => Err(format!(
            "\"{k}\" cannot go with \"arms\": with several arms each arm gives its own base and reach"
        )),
        None => Ok(()),
    }
}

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
        "arms" => robot.arms = parse_arms(v)?,
        "arm_separation" => robot.arm_separation = number(v, "arm_separation")?,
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

/// The fields of one arm, in the order they are written.
const ARM_FIELDS: [&str; 6] = ["base", "home", "reach", "speed", "pick_time", "place_time"];

/// `[{"base": [x, y], "home": [x, y], "reach": ..., "speed": v, "pick_time": s,
/// "place_time": s}, ...]`: `base` required, `home` by default the base, `reach` by default
/// `"table"`, the others by default the robot's. Messages start with `arms: arm K: `.
fn parse_arms(v: &Value) -> Result<Vec<Arm>, String> {
    let list = v.as_array().ok_or_else(|| {
        format!(
            "\"arms\" must be a list of arms ({{\"base\": [x, y], \"reach\": ...}}), got {}",
            describe(v)
        )
    })?;
    list.iter()
        .enumerate()
        .map(|(k, a)| parse_arm(a).map_err(|m| format!("arm {k}: {m}")))
        .collect()
}

/// One arm of [`parse_arms`].
fn parse_arm(v: &Value) -> Result<Arm, String> {
    let a = as_object(v, "an arm")?;
    if let Some(k) = a.keys().find(|k| !ARM_FIELDS.contains(&k.as_str())) {
        return Err(format!(
            "unknown field {k:?} (expected {})",
            ARM_FIELDS.join(", ")
        ));
    }
    let point = |key: &str| -> Result<Option<(f64, f64)>, String> {
        a.get(key)
            .map(|p| numbers(p, key, &[2], "[x, y]").map(|p| (p[0], p[1])))
            .transpose()
    };
    let base = point("base")?.ok_or("missing field \"base\" (where the arm stands, [x, y])")?;
    let opt = |key: &str| a.get(key).map(|x| number(x, key)).transpose();
    Ok(Arm {
        base,
        home: point("home")?.unwrap_or(base),
        reach: a
            .get("reach")
            .map(parse_reach)
            .transpose()?
            .unwrap_or(Reach::Table),
        speed: opt("speed")?,
        pick_s: opt("pick_time")?,
        place_s: opt("place_time")?,
    })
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
    // With several arms the single arm's base and reach are unused (and refused on reading).
    let single = robot.arms.is_empty();
    if single && (robot.base != d.base || matches!(robot.reach, Reach::Radius { .. })) {
        out.push_str(&format!(
            ", \"base\": {}",
            json::num_array(&[robot.base.0, robot.base.1])
        ));
    }
    if single && robot.reach != d.reach {
        out.push_str(&format!(", \"reach\": {}", reach_value(&robot.reach)));
    }
    if robot.gripper != d.gripper {
        out.push_str(&format!(", \"gripper\": {}", gripper_value(&robot.gripper)));
    }
    if !single {
        out.push_str(&format!(", \"arms\": {}", arms_value(&robot.arms)));
    }
    if robot.arm_separation != d.arm_separation {
        out.push_str(&format!(
            ", \"arm_separation\": {}",
            json::num(robot.arm_separation)
        ));
    }
    out
}

/// The reach fields as one JSON object text `{"base": ..., "reach": ..., "gripper": ...,
/// "arm_separation": ...}`, every field written, with `"arms": [...]` instead of `base` and
/// `reach` when the robot has several arms (the Python binding's `Instance.robot` reads it
/// with `json.loads`, so the dict goes back into `with_robot` as it is).
pub fn reach_json(robot: &RobotModel) -> String {
    let arm = if robot.arms.is_empty() {
        format!(
            "\"base\": {}, \"reach\": {}",
            json::num_array(&[robot.base.0, robot.base.1]),
            reach_value(&robot.reach)
        )
    } else {
        format!("\"arms\": {}", arms_value(&robot.arms))
    };
    format!(
        "{{ {arm}, \"gripper\": {}, \"arm_separation\": {} }}",
        gripper_value(&robot.gripper),
        json::num(robot.arm_separation)
    )
}

/// The arms as their JSON list: every arm's base and reach, its home when not its base, its
/// speed and durations when it gives them.
fn arms_value(arms: &[Arm]) -> String {
    let one = |a: &Arm| {
        let mut s = format!("{{ \"base\": {}", json::num_array(&[a.base.0, a.base.1]));
        if a.home != a.base {
            s.push_str(&format!(", \"home\": {}", json::num_array(&[a.home.0, a.home.1])));
        }
        s.push_str(&format!(", \"reach\": {}", reach_value(&a.reach)));
        for (key, v) in [
            ("speed", a.speed),
            ("pick_time", a.pick_s),
            ("place_time", a.place_s),
        ] {
            if let Some(v) = v {
                s.push_str(&format!(", \"{key}\": {}", json::num(v)));
            }
        }
        s + " }"
    };
    format!("[{}]", arms.iter().map(one).collect::<Vec<_>>().join(", "))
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

    /// The two-sided table of H = 4, o = 0.5 (W = 16 / 3 rounded to 5.333), the right arm
    /// slower, with a home of its own and a lower reach (up to y = 3.5).
    const TWO_ARMS: &str = r#"{"format": "trlb-instance/1", "workspace": {"width": 5.333, "height": 4},
      "robot": {"arms": [
          {"base": [0, 2], "reach": {"polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]}},
          {"base": [5.333, 2], "home": [5.333, 3], "reach": {"polygon": [[1.333, 0], [5.333, 0], [5.333, 3.5], [1.333, 3.5]]}, "speed": 0.25, "pick_time": 2}],
        "arm_separation": 0.5},
      "objects": [{"id": 5, "shape": {"kind": "disc", "radius": 0.25}, "start": [1, 1], "goal": [4.5, 3]}]}"#;

    #[test]
    fn arms_round_trip_and_name_what_is_wrong() {
        let inst = instance_from_json(TWO_ARMS).unwrap();
        let r = inst.robot();
        assert_eq!(r.arms.len(), 2);
        assert_eq!((r.arms[0].home, r.arms[1].home), ((0.0, 2.0), (5.333, 3.0)));
        assert_eq!(
            (r.arms[1].speed, r.arms[1].pick_s, r.arms[1].place_s),
            (Some(0.25), Some(2.0), None)
        );
        assert_eq!(r.arm_separation, 0.5);
        let text = instance_to_json(&inst);
        assert!(
            text.contains(r#""arms": [{ "base": [0.0, 2.0], "reach": { "polygon": [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]] } }, { "base": [5.333, 2.0], "home": [5.333, 3.0], "#),
            "{text}"
        );
        assert!(
            text.contains(r#""speed": 0.25, "pick_time": 2.0 }], "arm_separation": 0.5 }"#),
            "{text}"
        );
        assert!(!text.contains(r#""reach": "table""#), "{text}");
        assert_eq!(instance_from_json(&text).unwrap().robot(), inst.robot());
        for (from, to, says) in [
            (
                "[4.5, 3]",
                "[4.8, 3.6]",
                "object 5: goal pose (4.8, 3.6) is out of the robot's reach by 0.100000",
            ),
            (
                r#""arms""#,
                r#""reach": "table", "arms""#,
                r#"robot: "reach" cannot go with "arms""#,
            ),
            (
                r#""arms""#,
                r#""base": [0, 0], "arms""#,
                r#"robot: "base" cannot go with "arms""#,
            ),
            (
                r#"{"base": [5.333, 2], "#,
                "{",
                r#"robot: arm 1: missing field "base""#,
            ),
            (
                r#""speed": 0.25"#,
                r#""speed": -1"#,
                "robot: arm 1: speed -1 must be positive and finite",
            ),
            (
                r#""speed": 0.25"#,
                r#""sped": 1"#,
                r#"robot: arm 1: unknown field "sped""#,
            ),
            (
                r#""arm_separation": 0.5"#,
                r#""arm_separation": -0.5"#,
                "robot: arm separation -0.5 must be finite, at least 0",
            ),
            (
                r#"[0, 2], "reach""#,
                r#"[0], "reach""#,
                r#"robot: arm 0: "base" must be [x, y]"#,
            ),
            (
                "[[0, 0], [4, 0], [4, 4], [0, 4]]",
                "[[0, 0], [4, 4], [4, 0], [0, 4]]",
                "robot: arm 0: invalid reach polygon: ",
            ),
        ] {
            let e = instance_from_json(&TWO_ARMS.replace(from, to))
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{to}: {e}");
        }
        // The Python dict's form: every field, the arms instead of base and reach.
        let d = super::reach_json(inst.robot());
        assert!(d.starts_with(r#"{ "arms": [{ "base": [0.0, 2.0]"#), "{d}");
        assert!(
            d.ends_with(r#""gripper": { "kind": "suction" }, "arm_separation": 0.5 }"#),
            "{d}"
        );
    }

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
