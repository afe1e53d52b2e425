//! `trlb-instance/1`: the project's own instance format (see `docs/formats.md`).

use std::collections::HashMap;

use serde_json::{Map, Value};
use trlb::{Instance, ObjectSpec, Pose, RobotModel, Shape, Unit, Workspace};

use crate::IoError;
use crate::json::{self, as_object, describe, field, number_field, numbers, uint};
use crate::shape::{JsonShape, shape_from_fields};

/// The `format` tag of instance files.
pub const INSTANCE_FORMAT: &str = "trlb-instance/1";

/// An instance as read from a file, before validation by [`Instance::new`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Parts {
    /// Optional name.
    pub name: Option<String>,
    /// The workspace.
    pub workspace: Workspace,
    /// The objects in file order.
    pub objects: Vec<ObjectSpec>,
}

impl Parts {
    /// Validates the parts into an instance; the model's reason is kept.
    pub(crate) fn build(self) -> Result<Instance, IoError> {
        Instance::new(self.name, self.workspace, self.objects).map_err(IoError::instance)
    }
}

/// Reads a `trlb-instance/1` text and validates it.
///
/// A disc's pose may omit theta (`[x, y]`, read as theta = 0). Unknown fields are ignored.
/// Errors name the object (index, and id when known) and the field; malformed JSON carries
/// line and column; an infeasible instance (overlap, outside, bad shape) keeps the model's
/// [`trlb::InstanceError`].
///
/// ```
/// let text = r#"{"format": "trlb-instance/1", "objects": [
///     {"id": 5, "shape": {"kind": "disc", "radius": 1}, "start": [2, 2], "goal": [8, 2]}],
///     "workspace": {"width": 10, "height": 4}}"#;
/// let inst = trlb_io::instance_from_json(text).unwrap();
/// assert_eq!(inst.objects()[0].id, 5);
/// assert_eq!(inst.objects()[0].start, trlb::Pose::new(2.0, 2.0, 0.0));
/// let bad = text.replace("radius", "radios");
/// let err = trlb_io::instance_from_json(&bad).unwrap_err().to_string();
/// assert!(err.contains("object 0 (id 5)") && err.contains("\"radius\""), "{err}");
/// ```
pub fn instance_from_json(text: &str) -> Result<Instance, IoError> {
    instance_from_value(&json::parse(text)?)
}

/// [`instance_from_json`] on an already parsed value.
pub(crate) fn instance_from_value(v: &Value) -> Result<Instance, IoError> {
    let inst = parse_instance_value(v)?.build()?;
    let top = as_object(v, "an instance file").map_err(IoError::format)?;
    // The unit first: the robot's default speed is converted into it.
    let inst = match top.get("unit") {
        None | Some(Value::Null) => inst,
        Some(u) => inst.with_unit(Some(parse_unit(u).map_err(IoError::format)?)),
    };
    let heights = parse_heights(top)?;
    let inst = if heights.iter().any(Option::is_some) {
        inst.with_heights(heights).map_err(IoError::instance)?
    } else {
        inst
    };
    match top.get("robot") {
        None | Some(Value::Null) => Ok(inst),
        Some(r) => {
            let robot =
                parse_robot(r, inst.robot().clone()).map_err(|m| IoError::format(format!("robot: {m}")))?;
            inst.with_robot(robot).map_err(IoError::instance)
        }
    }
}

/// The optional `unit`: `"m"`, `"cm"`, `"mm"`, `"in"` or a number of metres per unit.
pub(crate) fn parse_unit(v: &Value) -> Result<Unit, String> {
    match v {
        Value::String(s) => s.parse::<Unit>().map_err(|m| format!("\"unit\": {m}")),
        Value::Number(n) => {
            Unit::from_metres(n.as_f64().unwrap_or(f64::NAN)).map_err(|m| format!("\"unit\": {m}"))
        }
        other => Err(format!(
            "\"unit\" must be \"m\", \"cm\", \"mm\", \"in\" or a number of metres per unit, got {}",
            describe(other)
        )),
    }
}

/// Every object's optional `height` (a number; its range is the model's check, which names
/// the object), in object order. Called after the objects parsed, so the list is an array of
/// objects with ids.
fn parse_heights(top: &Map<String, Value>) -> Result<Vec<Option<f64>>, IoError> {
    let Some(list) = top.get("objects").and_then(Value::as_array) else {
        return Ok(Vec::new());
    };
    list.iter()
        .enumerate()
        .map(|(k, o)| match o.as_object() {
            Some(obj) if obj.contains_key("height") => number_field(obj, "height").map(Some).map_err(|m| {
                let id = obj.get("id").map(|v| v.to_string()).unwrap_or_default();
                IoError::format(format!("object {k} (id {id}): {m}"))
            }),
            _ => Ok(None),
        })
        .collect()
}

/// The optional `robot` object: `home` `[x, y]`, `speed`, `pick_time`, `place_time`,
/// `handover_time` (a direct transfer between two arms), `table_top`, `clearance`, and the reach and arm fields of [`crate::robot::reach_field`],
/// each optional (the default's value when missing); `arms` with `base` or `reach` is
/// refused.
fn parse_robot(v: &Value, default: RobotModel) -> Result<RobotModel, String> {
    let r = as_object(v, "\"robot\"")?;
    crate::robot::check_arms_exclusive(r.keys().map(String::as_str))?;
    let mut reach = default.clone();
    for key in crate::robot::REACH_FIELDS {
        if let Some(x) = r.get(key) {
            crate::robot::reach_field(&mut reach, key, x)?;
        }
    }
    let opt = |key: &str, d: f64| match r.get(key) {
        None => Ok(d),
        Some(_) => number_field(r, key),
    };
    let home = match r.get("home") {
        None => default.home,
        Some(h) => {
            let p = numbers(h, "home", &[2], "[x, y]")?;
            (p[0], p[1])
        }
    };
    Ok(RobotModel {
        home,
        speed: opt("speed", default.speed)?,
        pick_s: opt("pick_time", default.pick_s)?,
        place_s: opt("place_time", default.place_s)?,
        handover_s: opt("handover_time", default.handover_s)?,
        table_top: opt("table_top", default.table_top)?,
        clearance: opt("clearance", default.clearance)?,
        // A speed in the file is in the instance's unit per second, as given.
        speed_given: default.speed_given || r.contains_key("speed"),
        ..reach
    })
}

/// Checks the `format` tag of a top-level object.
pub(crate) fn check_format(obj: &Map<String, Value>, expected: &str) -> Result<(), IoError> {
    match obj.get("format") {
        None => Err(IoError::format(format!(
            "missing field \"format\" (expected \"{expected}\")"
        ))),
        Some(Value::String(s)) if s == expected => Ok(()),
        Some(other) => Err(IoError::format(format!(
            "\"format\" is {}, expected \"{expected}\"",
            describe(other)
        ))),
    }
}

/// Parses without validating the geometry.
pub(crate) fn parse_instance_value(v: &Value) -> Result<Parts, IoError> {
    let top = as_object(v, "an instance file").map_err(IoError::format)?;
    check_format(top, INSTANCE_FORMAT)?;
    let name = match top.get("name") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(other) => {
            return Err(IoError::format(format!(
                "\"name\" must be a string, got {}",
                describe(other)
            )));
        }
    };
    let workspace = (|| {
        let ws = as_object(field(top, "workspace")?, "\"workspace\"")?;
        Ok::<_, String>(Workspace {
            width: number_field(ws, "width")?,
            height: number_field(ws, "height")?,
        })
    })()
    .map_err(|m| IoError::format(format!("workspace: {m}")))?;
    let list = field(top, "objects").map_err(IoError::format)?;
    let list = list
        .as_array()
        .ok_or_else(|| IoError::format(format!("\"objects\" must be an array, got {}", describe(list))))?;
    let mut objects = Vec::with_capacity(list.len().min(trlb::MAX_OBJECTS));
    let mut seen: HashMap<u64, usize> = HashMap::new();
    for (k, o) in list.iter().enumerate() {
        let spec = parse_object(k, o)?;
        if let Some(first) = seen.insert(spec.id, k) {
            return Err(IoError::format(format!(
                "objects {first} and {k} both have id {}: ids must be unique",
                spec.id
            )));
        }
        objects.push(spec);
    }
    Ok(Parts {
        name,
        workspace,
        objects,
    })
}

/// One entry of `objects`.
fn parse_object(k: usize, v: &Value) -> Result<ObjectSpec, IoError> {
    let obj = as_object(v, &format!("object {k}")).map_err(IoError::format)?;
    let id = field(obj, "id")
        .and_then(|v| uint(v, "id"))
        .map_err(|m| IoError::format(format!("object {k}: {m}")))?;
    let label = format!("object {k} (id {id})");
    let err = |m: String| IoError::format(format!("{label}: {m}"));
    let shape_v = field(obj, "shape").map_err(err)?;
    let shape = parse_shape(shape_v).map_err(|m| err(format!("shape: {m}")))?;
    // A disc's orientation is irrelevant, so its pose may be written [x, y].
    let lens: &[usize] = if matches!(shape, Shape::Disc { .. }) {
        &[2, 3]
    } else {
        &[3]
    };
    let pose = |key: &str| {
        let v = field(obj, key)?;
        let p = numbers(v, key, lens, "[x, y, theta]")?;
        Ok::<_, String>(Pose::new(p[0], p[1], p.get(2).copied().unwrap_or(0.0)))
    };
    let start = pose("start").map_err(err)?;
    let goal = pose("goal").map_err(err)?;
    // The range (positive, finite) is the model's check, which names the object.
    let weight = match obj.get("weight") {
        None => 1.0,
        Some(_) => number_field(obj, "weight").map_err(err)?,
    };
    Ok(ObjectSpec {
        id,
        shape,
        start,
        goal,
        weight,
    })
}

/// A `shape` object.
fn parse_shape(v: &Value) -> Result<Shape, String> {
    let s = as_object(v, "\"shape\"")?;
    shape_from_fields(&JsonShape(s))
}

/// Writes an instance as `trlb-instance/1`.
///
/// The layout is fixed (one object a line, keys in the documented order) and every number is
/// written in the shortest form that reads back as the same f64, so
/// `instance_to_json(instance_from_json(instance_to_json(i)))` is byte-identical to
/// `instance_to_json(i)`. Every pose is written with its theta.
pub fn instance_to_json(inst: &Instance) -> String {
    let heights: Vec<Option<f64>> = (0..inst.len()).map(|i| inst.given_height(i)).collect();
    let mut text = write_instance(inst.name(), inst.workspace(), inst.objects(), &heights);
    if let Some(unit) = inst.unit() {
        // The unit goes before the workspace, whose numbers it qualifies.
        let value = match unit.symbol() {
            Some(s) => json::string(s),
            None => json::num(unit.metres()),
        };
        let at = text
            .find("  \"workspace\"")
            .expect("the writer writes the workspace");
        text.insert_str(at, &format!("  \"unit\": {value},\n"));
    }
    let robot = inst.robot();
    let default = RobotModel::default_for(&inst.workspace());
    let defaults_but_speed = RobotModel {
        speed: default.speed,
        ..robot.clone()
    } == default;
    if defaults_but_speed {
        return text;
    }
    // The handover time, the table top and the clearance are written only when not the
    // default, so files written before they existed are written back unchanged.
    let mut heights = String::new();
    if robot.handover_s != default.handover_s {
        heights.push_str(&format!(", \"handover_time\": {}", json::num(robot.handover_s)));
    }
    if robot.table_top != default.table_top {
        heights.push_str(&format!(", \"table_top\": {}", json::num(robot.table_top)));
    }
    if robot.clearance != default.clearance {
        heights.push_str(&format!(", \"clearance\": {}", json::num(robot.clearance)));
    }
    // The robot goes after the workspace: a line of its own, only when not the default; its
    // speed only when given (a default speed follows the unit).
    let speed = if robot.speed_given {
        format!(", \"speed\": {}", json::num(robot.speed))
    } else {
        String::new()
    };
    let line = format!(
        "  \"robot\": {{ \"home\": {}{speed}, \"pick_time\": {}, \"place_time\": {}{heights}{} }},\n",
        json::num_array(&[robot.home.0, robot.home.1]),
        json::num(robot.pick_s),
        json::num(robot.place_s),
        crate::robot::reach_fields_json(robot, &inst.workspace())
    );
    let at = text.find("  \"objects\"").expect("the writer writes objects");
    format!("{}{line}{}", &text[..at], &text[at..])
}

/// The writer behind [`instance_to_json`], usable on unvalidated parts; `heights[k]` (when
/// present) is object k's given height.
pub(crate) fn write_instance(
    name: Option<&str>,
    workspace: Workspace,
    objects: &[ObjectSpec],
    heights: &[Option<f64>],
) -> String {
    let mut out = String::new();
    out.push_str("{\n");
    out.push_str(&format!("  \"format\": {},\n", json::string(INSTANCE_FORMAT)));
    if let Some(name) = name {
        out.push_str(&format!("  \"name\": {},\n", json::string(name)));
    }
    out.push_str(&format!(
        "  \"workspace\": {{ \"width\": {}, \"height\": {} }},\n",
        json::num(workspace.width),
        json::num(workspace.height)
    ));
    if objects.is_empty() {
        out.push_str("  \"objects\": []\n");
    } else {
        out.push_str("  \"objects\": [\n");
        for (k, o) in objects.iter().enumerate() {
            let sep = if k + 1 < objects.len() { "," } else { "" };
            // A weight is written only when it is not the default 1.
            let weight = if o.weight == 1.0 {
                String::new()
            } else {
                format!(", \"weight\": {}", json::num(o.weight))
            };
            // A height only when given (the default depends on the shape: see the model).
            let height = match heights.get(k).copied().flatten() {
                Some(h) => format!(", \"height\": {}", json::num(h)),
                None => String::new(),
            };
            out.push_str(&format!(
                "    {{ \"id\": {}, \"shape\": {}, \"start\": {}, \"goal\": {}{weight}{height} }}{sep}\n",
                o.id,
                write_shape(&o.shape),
                pose_array(o.start),
                pose_array(o.goal)
            ));
        }
        out.push_str("  ]\n");
    }
    out.push_str("}\n");
    out
}

/// `[x, y, theta]`.
pub(crate) fn pose_array(p: Pose) -> String {
    json::num_array(&[p.x, p.y, p.theta])
}

fn write_shape(s: &Shape) -> String {
    let kind = json::string(s.kind());
    match s {
        Shape::Disc { radius } => {
            format!("{{ \"kind\": {kind}, \"radius\": {} }}", json::num(*radius))
        }
        Shape::Rectangle { length, width } | Shape::Ellipse { length, width } => format!(
            "{{ \"kind\": {kind}, \"length\": {}, \"width\": {} }}",
            json::num(*length),
            json::num(*width)
        ),
        Shape::Polygon { points } => {
            let pts: Vec<String> = points.iter().map(|p| json::num_array(p)).collect();
            format!("{{ \"kind\": {kind}, \"points\": [{}] }}", pts.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WEIGHTED: &str = r#"{"format": "trlb-instance/1", "workspace": {"width": 10, "height": 4},
      "robot": {"home": [0, -1], "speed": 0.25},
      "objects": [
        {"id": 5, "shape": {"kind": "disc", "radius": 1}, "start": [2, 2], "goal": [8, 2], "weight": 2.5},
        {"id": 6, "shape": {"kind": "disc", "radius": 1}, "start": [5, 2], "goal": [5, 2]}]}"#;

    #[test]
    fn weights_and_the_robot_are_read_written_and_checked() {
        let inst = instance_from_json(WEIGHTED).unwrap();
        assert_eq!(inst.objects()[0].weight, 2.5);
        assert_eq!(inst.objects()[1].weight, 1.0);
        let r = inst.robot();
        assert_eq!(
            (r.home, r.speed, r.pick_s, r.place_s, r.speed_given),
            ((0.0, -1.0), 0.25, 1.0, 1.0, true)
        );
        let text = instance_to_json(&inst);
        assert!(
            text.contains("\"weight\": 2.5") && text.contains("\"robot\": {"),
            "{text}"
        );
        let again = instance_from_json(&text).unwrap();
        assert_eq!(instance_to_json(&again), text);
        assert_eq!(again.robot(), inst.robot());
        for (bad, says) in [
            (
                "\"weight\": 2.5",
                "object 5: weight 0 is invalid: it must be positive and finite",
            ),
            ("\"weight\": 2.5", "object 0 (id 5): \"weight\" must be a number"),
            ("\"speed\": 0.25", "robot: speed -1 must be positive and finite"),
            ("\"home\": [0, -1]", "robot: \"home\" must be [x, y]"),
        ] {
            let with = match says {
                s if s.contains("weight 0") => "\"weight\": 0",
                s if s.contains("a number") => "\"weight\": \"heavy\"",
                s if s.contains("speed") => "\"speed\": -1",
                _ => "\"home\": [0]",
            };
            let e = instance_from_json(&WEIGHTED.replace(bad, with))
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{e}");
        }
    }

    #[test]
    fn the_unit_is_read_written_and_converts_the_default_speed_only() {
        let plain = WEIGHTED.replace("\"robot\": {\"home\": [0, -1], \"speed\": 0.25},", "");
        let inst = instance_from_json(&plain).unwrap();
        assert_eq!(inst.unit(), None);
        assert!(!inst.execution_time_known());
        assert!(!instance_to_json(&inst).contains("unit"));
        let mm = plain.replace("\"workspace\"", "\"unit\": \"mm\", \"workspace\"");
        let inst = instance_from_json(&mm).unwrap();
        assert_eq!(inst.unit(), Some(Unit::MILLIMETRE));
        assert_eq!(inst.robot().speed, 500.0);
        assert!(inst.execution_time_known());
        let text = instance_to_json(&inst);
        assert!(text.contains("  \"unit\": \"mm\",\n  \"workspace\""), "{text}");
        assert!(!text.contains("robot"), "{text}");
        assert_eq!(instance_to_json(&instance_from_json(&text).unwrap()), text);
        // A speed given stays as given (mm per second); a number is metres per unit.
        let given = WEIGHTED.replace("\"workspace\"", "\"unit\": 0.0005, \"workspace\"");
        let inst = instance_from_json(&given).unwrap();
        assert_eq!(
            (inst.unit().unwrap().metres(), inst.robot().speed),
            (0.0005, 0.25)
        );
        let text = instance_to_json(&inst);
        assert!(
            text.contains("\"unit\": 0.0005") && text.contains("\"speed\": 0.25"),
            "{text}"
        );
        assert_eq!(instance_to_json(&instance_from_json(&text).unwrap()), text);
        for (unit, says) in [
            (
                "\"furlong\"",
                "\"unit\": unknown unit \"furlong\" (expected m, cm, mm, in or a number of metres per unit)",
            ),
            (
                "-1",
                "\"unit\": unit -1 must be a number of metres per unit between 1e-12 and 1e12",
            ),
            (
                "true",
                "\"unit\" must be \"m\", \"cm\", \"mm\", \"in\" or a number of metres per unit, got the boolean true",
            ),
        ] {
            let bad = plain.replace("\"workspace\"", &format!("\"unit\": {unit}, \"workspace\""));
            let e = instance_from_json(&bad).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
    }

    #[test]
    fn heights_and_the_table_are_read_written_and_checked() {
        let text = WEIGHTED
            .replace("\"weight\": 2.5", "\"weight\": 2.5, \"height\": 0.75")
            .replace(
                "\"speed\": 0.25",
                "\"speed\": 0.25, \"table_top\": 0.7, \"clearance\": 0.2",
            );
        let inst = instance_from_json(&text).unwrap();
        assert_eq!((inst.height(0), inst.height(1)), (0.75, 1.0));
        assert_eq!((inst.given_height(0), inst.given_height(1)), (Some(0.75), None));
        assert_eq!((inst.robot().table_top, inst.robot().clearance), (0.7, 0.2));
        let written = instance_to_json(&inst);
        assert!(
            written.contains("\"weight\": 2.5, \"height\": 0.75 }")
                && written.contains("\"table_top\": 0.7, \"clearance\": 0.2 }"),
            "{written}"
        );
        assert_eq!(instance_to_json(&instance_from_json(&written).unwrap()), written);
        // Without them nothing new is written: old files are written back unchanged.
        let plain = instance_to_json(&instance_from_json(WEIGHTED).unwrap());
        assert!(
            !plain.contains("2.5, \"height\"")
                && !plain.contains("clearance")
                && !plain.contains("table_top"),
            "{plain}"
        );
        for (with, says) in [
            (
                "\"height\": -1",
                "object 5: height -1 is invalid: it must be positive and finite",
            ),
            (
                "\"height\": \"tall\"",
                "object 0 (id 5): \"height\" must be a number",
            ),
            ("\"height\": 1e60", "object 5: height 1e60 is too large"),
        ] {
            let e = instance_from_json(&text.replace("\"height\": 0.75", with))
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{e}");
        }
        let e = instance_from_json(&text.replace("\"clearance\": 0.2", "\"clearance\": 0"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("robot: clearance 0 must be positive"), "{e}");
    }

    fn parts(text: &str) -> Result<Parts, IoError> {
        parse_instance_value(&json::parse(text)?)
    }

    const ALL_KINDS: &str = r#"{
      "format": "trlb-instance/1", "name": "all \"kinds\"", "extra": [1, 2],
      "workspace": { "width": 1000.0, "height": 1000 },
      "objects": [
        { "id": 0, "shape": { "kind": "disc", "radius": 126.2 }, "start": [869.8, 401.1], "goal": [132.2, 398.7, 0.0] },
        { "id": 1, "shape": { "kind": "rectangle", "length": 316.2, "width": 94.9 }, "start": [718.8, 755.9, 1.149], "goal": [543.6, 352.3, 0.700] },
        { "id": 7, "shape": { "kind": "ellipse", "length": 80, "width": 40.5 }, "start": [100, 900, -0.5], "goal": [900, 100, 1e-3] },
        { "id": 2, "shape": { "kind": "polygon", "points": [[-40, -30], [40, -30], [40, 30], [0, 0], [-40, 30]] }, "start": [300.0, 300.0, 0.0], "goal": [700.0, 650.0, 1.57] }
      ]
    }"#;

    #[test]
    fn parses_every_kind_and_round_trips() {
        let p = parts(ALL_KINDS).unwrap();
        assert_eq!(p.name.as_deref(), Some("all \"kinds\""));
        assert_eq!(p.objects.len(), 4);
        assert_eq!(p.objects[0].start, Pose::new(869.8, 401.1, 0.0));
        assert_eq!(p.objects[2].id, 7);
        assert!(matches!(p.objects[3].shape, Shape::Polygon { ref points } if points.len() == 5));
        let once = write_instance(p.name.as_deref(), p.workspace, &p.objects, &[]);
        let again = parts(&once).unwrap();
        assert_eq!(again, p);
        assert_eq!(
            write_instance(again.name.as_deref(), again.workspace, &again.objects, &[]),
            once
        );
    }

    #[test]
    fn format_tag_is_required() {
        let e = parts(&ALL_KINDS.replace("trlb-instance/1", "trlb-instance/2")).unwrap_err();
        assert!(
            e.to_string()
                .contains("\"format\" is the string \"trlb-instance/2\", expected \"trlb-instance/1\""),
            "{e}"
        );
        let e = parts(r#"{"workspace": {"width": 1, "height": 1}, "objects": []}"#).unwrap_err();
        assert!(e.to_string().contains("missing field \"format\""), "{e}");
        let e = parts("[1, 2]").unwrap_err();
        assert!(
            e.to_string().contains("must be a JSON object, got an array"),
            "{e}"
        );
    }

    #[test]
    fn object_errors_name_index_id_and_field() {
        let cases = [
            (
                ALL_KINDS.replace("\"radius\": 126.2", "\"radius\": \"126.2\""),
                "object 0 (id 0): shape: \"radius\" must be a number, got the string \"126.2\"",
            ),
            (
                ALL_KINDS.replace("\"kind\": \"ellipse\"", "\"kind\": \"star\""),
                "object 2 (id 7): shape: unknown shape kind \"star\"",
            ),
            (
                ALL_KINDS.replace("\"id\": 7", "\"id\": -7"),
                "object 2: \"id\" must be a non-negative integer, got the number -7",
            ),
            (
                ALL_KINDS.replace("\"id\": 7", "\"id\": 2"),
                "objects 2 and 3 both have id 2",
            ),
            (
                ALL_KINDS.replace("[718.8, 755.9, 1.149]", "[718.8, 755.9]"),
                "object 1 (id 1): \"start\" must be [x, y, theta], got an array of 2",
            ),
            (
                ALL_KINDS.replace("\"goal\": [900, 100, 1e-3]", "\"gaol\": [900, 100, 1e-3]"),
                "object 2 (id 7): missing field \"goal\"",
            ),
            (
                ALL_KINDS.replace("[0, 0], ", "[0, null], "),
                "object 3 (id 2): shape: \"points[3][1]\" must be a number, got null",
            ),
            (
                ALL_KINDS.replace("\"height\": 1000", "\"height\": true"),
                "workspace: \"height\" must be a number, got the boolean true",
            ),
        ];
        for (text, want) in cases {
            let e = parts(&text).unwrap_err().to_string();
            assert!(e.contains(want), "got {e:?}, want {want:?}");
        }
    }

    #[test]
    fn malformed_json_has_line_and_column() {
        let e = parts(&ALL_KINDS[..200]).unwrap_err();
        match &e {
            IoError::Json { line, msg, .. } => {
                assert!(*line >= 2);
                assert!(msg.contains("EOF"), "{msg}");
            }
            other => panic!("{other:?}"),
        }
        let e = parts(&ALL_KINDS.replace("126.2", "1e999")).unwrap_err();
        assert!(e.to_string().contains("number out of range"), "{e}");
    }
}
