//! The TRLB paper's benchmark arrangement files (`disks/...`, `cuboids/...`): one arrangement a
//! file; an instance is a (start file, goal file) pair of the same folder.

use serde_json::Value;
use trlb::display_number;
use trlb::{InstanceError, ObjectSpec, Pose, Shape, Side, Workspace};

use crate::IoError;
use crate::instance::Parts;
use crate::json::{self, as_object, describe, field, number_field, numbers};

/// One arrangement file.
#[derive(Debug, Clone, PartialEq)]
struct Arrangement {
    shape: Shape,
    workspace: Workspace,
    poses: Vec<Pose>,
}

/// Builds the instance whose start is the arrangement `start` and goal the arrangement `goal`
/// (texts of two TRLB arrangement files, disc or cuboid). Object `k` is the `k`-th entry of
/// both `point_list`s and gets id `k`.
///
/// Discs use the file's `Object_Radius`. (The paper's code recomputes
/// `r = sqrt(D*W*H/(pi*n))` and ignores the field; over all published files the two agree.)
/// Cuboids become `Shape::Rectangle { length: Object_Length, width: Object_Width }` with the
/// long side along theta. The two files must agree on the object count, the shape and the
/// workspace. Errors say which file (`start` or `goal`) they are about.
pub fn trlb_pair_from_json(start: &str, goal: &str, name: Option<String>) -> Result<trlb::Instance, IoError> {
    let s = json::parse(start).map_err(|e| e.in_file("start"))?;
    let g = json::parse(goal).map_err(|e| e.in_file("goal"))?;
    trlb_pair_from_values(&s, &g, name, "start", "goal")
}

/// [`trlb_pair_from_json`] on parsed values; `start_file` and `goal_file` label the errors.
pub(crate) fn trlb_pair_from_values(
    start: &Value,
    goal: &Value,
    name: Option<String>,
    start_file: &str,
    goal_file: &str,
) -> Result<trlb::Instance, IoError> {
    let s = parse_arrangement(start).map_err(|m| IoError::format(m).in_file(start_file))?;
    let g = parse_arrangement(goal).map_err(|m| IoError::format(m).in_file(goal_file))?;
    let both = format!("{start_file}+{goal_file}");
    let mismatch = |what: &str, a: String, b: String| {
        IoError::format(format!(
            "start and goal files disagree on {what}: start has {a}, goal has {b}"
        ))
        .in_file(&both)
    };
    if s.poses.len() != g.poses.len() {
        return Err(mismatch(
            "the number of objects",
            s.poses.len().to_string(),
            g.poses.len().to_string(),
        ));
    }
    if s.shape != g.shape {
        return Err(mismatch(
            "the object shape",
            describe_shape(&s.shape),
            describe_shape(&g.shape),
        ));
    }
    if s.workspace != g.workspace {
        let ws = |w: Workspace| format!("{} x {}", display_number(w.width), display_number(w.height));
        return Err(mismatch("the workspace", ws(s.workspace), ws(g.workspace)));
    }
    let objects = s
        .poses
        .iter()
        .zip(&g.poses)
        .enumerate()
        .map(|(k, (&start, &goal))| ObjectSpec {
            id: k as u64,
            shape: s.shape.clone(),
            start,
            goal,
            weight: 1.0,
        })
        .collect();
    let parts = Parts {
        name,
        workspace: s.workspace,
        objects,
    };
    parts.build().map_err(|e| {
        // Name the file of the arrangement that is at fault.
        let file = match &e {
            IoError::Instance {
                source:
                    InstanceError::Overlap { side, .. }
                    | InstanceError::Outside { side, .. }
                    | InstanceError::NonFinitePose { side, .. },
                ..
            } => match side {
                Side::Start => start_file,
                Side::Goal => goal_file,
            },
            _ => &both,
        };
        e.in_file(file)
    })
}

/// The shape of an arrangement's objects in words, e.g. `discs of radius 5`.
fn describe_shape(shape: &Shape) -> String {
    match shape {
        Shape::Disc { radius } => format!("discs of radius {}", display_number(*radius)),
        Shape::Rectangle { length, width } => format!(
            "cuboids of length {} and width {}",
            display_number(*length),
            display_number(*width)
        ),
        other => format!("{} objects", other.kind()),
    }
}

/// Reads one arrangement file's fields.
fn parse_arrangement(v: &Value) -> Result<Arrangement, String> {
    let top = as_object(v, "a TRLB arrangement file")?;
    if !top.contains_key("Object_Shape") && !top.contains_key("point_list") {
        // Say what the file is not, rather than name the first missing field.
        let what = if top.get("format").and_then(Value::as_str) == Some(crate::INSTANCE_FORMAT) {
            format!("a {} instance", crate::INSTANCE_FORMAT)
        } else if top.contains_key("object_list") {
            "a heteTORO instance".to_string()
        } else {
            "JSON without the arrangement fields".to_string()
        };
        return Err(format!(
            "not a TRLB arrangement file: it is {what}; each side of START.json+GOAL.json must hold \"Object_Shape\", \"Workspace_Width\", \"Workspace_Height\" and \"point_list\""
        ));
    }
    let kind = json::string_field(top, "Object_Shape")?;
    let (shape, lens): (Shape, &[usize]) = match kind {
        // The file's radius; see trlb_pair_from_json for the paper's recomputation.
        "disc" => (
            Shape::Disc {
                radius: number_field(top, "Object_Radius")?,
            },
            &[2, 3],
        ),
        "cuboid" => (
            Shape::Rectangle {
                length: number_field(top, "Object_Length")?,
                width: number_field(top, "Object_Width")?,
            },
            &[3],
        ),
        other => {
            return Err(format!(
                "\"Object_Shape\" {other:?} is not a TRLB arrangement shape (expected \"disc\" or \"cuboid\")"
            ));
        }
    };
    let workspace = Workspace {
        width: number_field(top, "Workspace_Width")?,
        height: number_field(top, "Workspace_Height")?,
    };
    let list = field(top, "point_list")?;
    let list = list
        .as_array()
        .ok_or_else(|| format!("\"point_list\" must be an array, got {}", describe(list)))?;
    let shape_txt = if lens.contains(&2) {
        "[x, y]"
    } else {
        "[x, y, theta]"
    };
    let poses = list
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let xs = numbers(p, &format!("point_list[{k}]"), lens, shape_txt)
                .map_err(|m| format!("object {k}: {m}"))?;
            Ok(Pose::new(xs[0], xs[1], xs.get(2).copied().unwrap_or(0.0)))
        })
        .collect::<Result<Vec<_>, String>>()?;
    if let Some(n) = top.get("number_of_objects") {
        let n = json::uint(n, "number_of_objects")?;
        if n != poses.len() as u64 {
            return Err(format!(
                "\"number_of_objects\" is {n} but \"point_list\" has {} entries",
                poses.len()
            ));
        }
    }
    Ok(Arrangement {
        shape,
        workspace,
        poses,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const DISC: &str = r#"{"Object_Radius": 10.5, "Object_Shape": "disc", "Workspace_Density": 0.1,
        "Workspace_Height": 100, "Workspace_Width": 200, "number_of_objects": 2,
        "point_list": [[20, 20], [60.25, 20]]}"#;
    const CUBOID: &str = r#"{"Object_Length": 30, "Object_Width": 9, "Object_Shape": "cuboid",
        "Workspace_Height": 100, "Workspace_Width": 100, "number_of_objects": 2,
        "point_list": [[20, 20, 0.5], [60, 20, 3.0]]}"#;

    fn arr(t: &str) -> Result<Arrangement, String> {
        parse_arrangement(&json::parse(t).unwrap())
    }

    #[test]
    fn reads_disc_and_cuboid_files() {
        let d = arr(DISC).unwrap();
        assert_eq!(d.shape, Shape::Disc { radius: 10.5 });
        assert_eq!(
            d.workspace,
            Workspace {
                width: 200.0,
                height: 100.0
            }
        );
        assert_eq!(d.poses[1], Pose::new(60.25, 20.0, 0.0));
        let c = arr(CUBOID).unwrap();
        assert_eq!(
            c.shape,
            Shape::Rectangle {
                length: 30.0,
                width: 9.0
            }
        );
        assert_eq!(c.poses[1], Pose::new(60.0, 20.0, 3.0));
    }

    #[test]
    fn bad_files_are_explained() {
        let e = arr(&CUBOID.replace("[60, 20, 3.0]", "[60, 20]")).unwrap_err();
        assert!(
            e.contains("object 1: \"point_list[1]\" must be [x, y, theta]"),
            "{e}"
        );
        let e = arr(&DISC.replace("\"number_of_objects\": 2", "\"number_of_objects\": 3")).unwrap_err();
        assert!(
            e.contains("\"number_of_objects\" is 3 but \"point_list\" has 2"),
            "{e}"
        );
        let e = arr(&DISC.replace("\"disc\"", "\"star\"")).unwrap_err();
        assert!(e.contains("\"star\" is not a TRLB arrangement shape"), "{e}");
        let e = arr(&DISC.replace("\"Object_Radius\"", "\"Radius\"")).unwrap_err();
        assert!(e.contains("missing field \"Object_Radius\""), "{e}");
        let e = arr(r#"{"a": 1}"#).unwrap_err();
        assert!(
            e.starts_with("not a TRLB arrangement file: it is JSON without"),
            "{e}"
        );
    }

    #[test]
    fn files_must_agree() {
        let e = trlb_pair_from_json(DISC, CUBOID, None).unwrap_err().to_string();
        assert!(
            e.starts_with("start+goal: start and goal files disagree on the object shape: start has discs of radius 10.5, goal has cuboids of length 30 and width 9"),
            "{e}"
        );
        let three = DISC
            .replace("[60.25, 20]]", "[60.25, 20], [100, 50]]")
            .replace("\"number_of_objects\": 2", "\"number_of_objects\": 3");
        let e = trlb_pair_from_json(DISC, &three, None).unwrap_err().to_string();
        assert!(e.contains("number of objects: start has 2, goal has 3"), "{e}");
        let e = trlb_pair_from_json(DISC, "{", None).unwrap_err().to_string();
        assert!(e.starts_with("goal: malformed JSON at line 1, column 1"), "{e}");
    }
}
