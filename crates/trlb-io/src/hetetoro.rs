//! The heteTORO (IROS 2023) instance files: a whole instance a file, named shapes resolved
//! from a shape library (`shapes/<name>.json`).

use std::collections::HashMap;

use serde_json::Value;
use trlb::{ObjectSpec, Pose, Shape, Workspace};

use crate::IoError;
use crate::instance::Parts;
use crate::json::{self, as_object, describe, field, number_field, numbers};
use crate::shape::json_points;

/// Builds an instance from the text of a heteTORO instance file.
///
/// Object `k` of `object_list` gets id `k`. `Object_Shape`:
/// - `"cuboid"`: `Shape::Rectangle { length: Object_Length, width: Object_Width }`;
/// - `"disc"`: `Shape::Ellipse { length, width }`, or `Shape::Disc { radius: length / 2 }`
///   when the two are equal;
/// - any other name: the polygon `points` of the shape file `<name>.json`, whose text
///   `shapes(name)` returns, scaled by `max(Object_Length, Object_Width)` in the object's frame
///   (relative to the outline's `center`, which is `[0, 0]` in the published library).
///
/// Poses are `initial_pose` and `goal_pose`, `[x, y, theta]`. The instance is validated: the
/// published files with overlapping or out-of-workspace objects, or self-intersecting
/// outlines, are rejected with the model's reason ([`IoError::Instance`]).
pub fn hetetoro_from_json(
    text: &str,
    shapes: &dyn Fn(&str) -> Result<String, IoError>,
    name: Option<String>,
) -> Result<trlb::Instance, IoError> {
    hetetoro_from_value(&json::parse(text)?, shapes, name)
}

/// [`hetetoro_from_json`] on a parsed value.
pub(crate) fn hetetoro_from_value(
    v: &Value,
    shapes: &dyn Fn(&str) -> Result<String, IoError>,
    name: Option<String>,
) -> Result<trlb::Instance, IoError> {
    let top = as_object(v, "a heteTORO instance file").map_err(IoError::format)?;
    let workspace = (|| {
        Ok::<_, String>(Workspace {
            width: number_field(top, "Workspace_Width")?,
            height: number_field(top, "Workspace_Height")?,
        })
    })()
    .map_err(IoError::format)?;
    let list = field(top, "object_list").map_err(IoError::format)?;
    let list = list.as_array().ok_or_else(|| {
        IoError::format(format!(
            "\"object_list\" must be an array, got {}",
            describe(list)
        ))
    })?;
    // Outlines in the shape's own units, parsed once per name.
    let mut library: HashMap<String, Vec<[f64; 2]>> = HashMap::new();
    let mut objects = Vec::with_capacity(list.len().min(trlb::MAX_OBJECTS));
    for (k, o) in list.iter().enumerate() {
        let err = |m: String| IoError::format(format!("object {k}: {m}"));
        let obj = as_object(o, "an object").map_err(err)?;
        let kind = json::string_field(obj, "Object_Shape").map_err(err)?;
        let length = number_field(obj, "Object_Length").map_err(err)?;
        let width = number_field(obj, "Object_Width").map_err(err)?;
        let shape = match kind {
            "cuboid" => Shape::Rectangle { length, width },
            "disc" if length == width => Shape::Disc { radius: length / 2.0 },
            "disc" => Shape::Ellipse { length, width },
            named => {
                named_scale_check(k, named, length, width)?;
                if !library.contains_key(named) {
                    let outline = load_outline(named, shapes).map_err(|msg| IoError::Shapes {
                        file: None,
                        object: k,
                        shape: named.to_string(),
                        msg,
                    })?;
                    library.insert(named.to_string(), outline);
                }
                let scale = length.max(width);
                Shape::Polygon {
                    points: library[named]
                        .iter()
                        .map(|&[x, y]| [x * scale, y * scale])
                        .collect(),
                }
            }
        };
        let pose = |key: &str| {
            let p = numbers(field(obj, key)?, key, &[3], "[x, y, theta]")?;
            Ok::<_, String>(Pose::new(p[0], p[1], p[2]))
        };
        let start = pose("initial_pose").map_err(err)?;
        let goal = pose("goal_pose").map_err(err)?;
        objects.push(ObjectSpec {
            id: k as u64,
            shape,
            start,
            goal,
            weight: 1.0,
        });
    }
    Parts {
        name,
        workspace,
        objects,
    }
    .build()
}

/// A named outline is scaled by `max(Object_Length, Object_Width)`: both must be positive and
/// finite, as for cuboids and discs (a negative scale would point-reflect the outline, a zero
/// one collapse it to equal vertices). Checked before the outline is looked up.
fn named_scale_check(k: usize, named: &str, length: f64, width: f64) -> Result<(), IoError> {
    for (field, value) in [("Object_Length", length), ("Object_Width", width)] {
        if !(value.is_finite() && value > 0.0) {
            let reason = trlb::geometry::ShapeError::NotPositive { field, value };
            return Err(IoError::instance(trlb::InstanceError::BadShape {
                id: k as u64,
                kind: "polygon",
                reason: format!("{reason} (the named shape \"{named}\" is scaled by it)"),
            }));
        }
    }
    Ok(())
}

/// Whether a shape name can safely be used as a file name inside the shape folder.
pub(crate) fn is_plain_name(name: &str) -> bool {
    !name.is_empty() && !name.starts_with('.') && !name.contains(['/', '\\', ':', '\0'])
}

/// Looks a named outline up and reads its `points`, relative to its `center`.
fn load_outline(
    name: &str,
    shapes: &dyn Fn(&str) -> Result<String, IoError>,
) -> Result<Vec<[f64; 2]>, String> {
    if !is_plain_name(name) {
        return Err("not a shape name (it must be a plain file name)".to_string());
    }
    let text = shapes(name).map_err(|e| format!("cannot load the outline: {e}"))?;
    let v = json::parse(&text).map_err(|e| format!("bad shape file: {e}"))?;
    let outline = (|| -> Result<Vec<[f64; 2]>, String> {
        let top = as_object(&v, "a shape file")?;
        let center = match top.get("center") {
            None => [0.0, 0.0],
            Some(c) => {
                let c = numbers(c, "center", &[2], "[x, y]")?;
                [c[0], c[1]]
            }
        };
        let points = json_points(field(top, "points")?)?;
        Ok(points
            .into_iter()
            .map(|[x, y]| [x - center[0], y - center[1]])
            .collect())
    })();
    outline.map_err(|m| format!("bad shape file: {m}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_names_are_plain() {
        assert!(is_plain_name("YcbBanana"));
        assert!(is_plain_name("tetris_T"));
        assert!(!is_plain_name("../etc/passwd"));
        assert!(!is_plain_name(".hidden"));
        assert!(!is_plain_name("a/b"));
        assert!(!is_plain_name(""));
    }

    #[test]
    fn outline_errors() {
        let none = |_: &str| -> Result<String, IoError> { Err(IoError::format("no such shape")) };
        let e = load_outline("tetris_T", &none).unwrap_err();
        assert!(e.contains("cannot load the outline: no such shape"), "{e}");
        let two = |_: &str| Ok(r#"{"points": [[0, 0], [1, 0]]}"#.to_string());
        let e = load_outline("x", &two).unwrap_err();
        assert!(e.contains("at least 3 vertices, got 2"), "{e}");
        let shifted = |_: &str| Ok(r#"{"center": [1, 1], "points": [[0, 0], [2, 0], [2, 2]]}"#.to_string());
        assert_eq!(
            load_outline("x", &shifted).unwrap(),
            vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0]]
        );
    }

    #[test]
    fn unknown_shape_names_the_object_before_any_geometry() {
        let text = r#"{"Workspace_Width": 100, "Workspace_Height": 100, "object_list": [
            {"Object_Shape": "cuboid", "Object_Length": 10, "Object_Width": 5, "initial_pose": [10, 10, 0], "goal_pose": [50, 50, 0]},
            {"Object_Shape": "Teapot", "Object_Length": 10, "Object_Width": 5, "initial_pose": [30, 10, 0], "goal_pose": [70, 50, 0]}]}"#;
        let none = |n: &str| -> Result<String, IoError> {
            Err(IoError::format(format!("shapes/{n}.json does not exist")))
        };
        let e = hetetoro_from_json(text, &none, None).unwrap_err().to_string();
        assert!(
            e.contains(
                "object 1: shape \"Teapot\": cannot load the outline: shapes/Teapot.json does not exist"
            ),
            "{e}"
        );
        let e = hetetoro_from_json(&text.replace("[70, 50, 0]", "[70, 50]"), &none, None);
        assert!(e.is_err());
        let bad = text.replace(
            "\"Object_Width\": 5, \"initial_pose\": [10",
            "\"Object_Width\": \"5\", \"initial_pose\": [10",
        );
        let e = hetetoro_from_json(&bad, &none, None).unwrap_err().to_string();
        assert!(
            e.contains("object 0: \"Object_Width\" must be a number, got the string \"5\""),
            "{e}"
        );
    }

    #[test]
    fn named_shapes_with_sizes_that_are_not_positive_are_refused_like_cuboids() {
        let square =
            |_: &str| Ok(r#"{"points": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]}"#.to_string());
        let file = |length: &str, width: &str| {
            format!(
                r#"{{"Workspace_Width": 100, "Workspace_Height": 100, "object_list": [
                {{"Object_Shape": "Box", "Object_Length": {length}, "Object_Width": {width}, "initial_pose": [30, 30, 0], "goal_pose": [70, 70, 0]}}]}}"#
            )
        };
        assert!(hetetoro_from_json(&file("10", "10"), &square, None).is_ok());
        for (length, width, field, value) in [
            ("-50", "-50", "Object_Length", "-50"),
            ("-50", "30", "Object_Length", "-50"),
            ("30", "-5", "Object_Width", "-5"),
            ("0", "0", "Object_Length", "0"),
        ] {
            let e = hetetoro_from_json(&file(length, width), &square, None)
                .unwrap_err()
                .to_string();
            assert_eq!(
                e,
                format!(
                    "invalid instance: object 0: invalid polygon: {field} must be positive and finite, got {value} (the named shape \"Box\" is scaled by it)"
                ),
            );
        }
    }
}
