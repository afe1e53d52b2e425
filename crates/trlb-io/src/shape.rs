//! Shapes in the instance format's terms (`{"kind": "disc", "radius": r}`, ...), parsed once
//! for every source: JSON files (`trlb-instance/1`, heteTORO outlines) and Python dicts. Each
//! source reads its own fields (and words its own type errors); the kinds, their fields and
//! the shape-level messages are here.

use serde_json::{Map, Value};
use trlb::Shape;

use crate::json::{self, describe, field, number_field, numbers};

/// The fields of one shape as a source holds them. Errors are messages for users.
pub trait ShapeFields {
    /// The `kind` field.
    fn kind(&self) -> Result<String, String>;
    /// A number field (`radius`, `length`, `width`).
    fn number(&self, key: &str) -> Result<f64, String>;
    /// The `points` field: each `[x, y]`; their count is checked with [`check_point_count`]
    /// (before reading the points, when the source can count them first).
    fn points(&self) -> Result<Vec<[f64; 2]>, String>;
}

/// A shape from its fields: `kind` then the fields of that kind.
pub fn shape_from_fields(f: &dyn ShapeFields) -> Result<Shape, String> {
    Ok(match f.kind()?.as_str() {
        "disc" => Shape::Disc {
            radius: f.number("radius")?,
        },
        "rectangle" => Shape::Rectangle {
            length: f.number("length")?,
            width: f.number("width")?,
        },
        "ellipse" => Shape::Ellipse {
            length: f.number("length")?,
            width: f.number("width")?,
        },
        "polygon" => Shape::Polygon { points: f.points()? },
        other => {
            return Err(format!(
                "unknown shape kind {other:?} (expected \"disc\", \"rectangle\", \"ellipse\" or \"polygon\")"
            ));
        }
    })
}

/// A polygon's `points` must be at least 3.
pub fn check_point_count(n: usize) -> Result<(), String> {
    if n < 3 {
        return Err(format!("\"points\" must have at least 3 vertices, got {n}"));
    }
    Ok(())
}

/// `points` of a JSON object: an array of at least 3 `[x, y]` (counted before any is read).
pub(crate) fn json_points(v: &Value) -> Result<Vec<[f64; 2]>, String> {
    let arr = v
        .as_array()
        .ok_or_else(|| format!("\"points\" must be an array of [x, y], got {}", describe(v)))?;
    check_point_count(arr.len())?;
    arr.iter()
        .enumerate()
        .map(|(i, p)| {
            let xy = numbers(p, &format!("points[{i}]"), &[2], "[x, y]")?;
            Ok([xy[0], xy[1]])
        })
        .collect()
}

/// A `shape` object of a JSON file.
pub(crate) struct JsonShape<'a>(pub &'a Map<String, Value>);

impl ShapeFields for JsonShape<'_> {
    fn kind(&self) -> Result<String, String> {
        json::string_field(self.0, "kind").map(str::to_string)
    }

    fn number(&self, key: &str) -> Result<f64, String> {
        number_field(self.0, key)
    }

    fn points(&self) -> Result<Vec<[f64; 2]>, String> {
        json_points(field(self.0, "points")?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Shape, String> {
        let v: Value = serde_json::from_str(text).unwrap();
        shape_from_fields(&JsonShape(v.as_object().unwrap()))
    }

    #[test]
    fn kinds_fields_and_messages() {
        assert_eq!(
            parse(r#"{"kind": "disc", "radius": 2}"#),
            Ok(Shape::Disc { radius: 2.0 })
        );
        assert_eq!(
            parse(r#"{"kind": "ellipse", "length": 2, "width": 1}"#),
            Ok(Shape::Ellipse {
                length: 2.0,
                width: 1.0
            })
        );
        assert_eq!(
            parse(r#"{"kind": "rectangle", "length": 2}"#),
            Err("missing field \"width\"".into())
        );
        assert_eq!(
            parse(r#"{"kind": "star"}"#),
            Err(
                "unknown shape kind \"star\" (expected \"disc\", \"rectangle\", \"ellipse\" or \"polygon\")"
                    .into()
            )
        );
        // The count is checked before the points are read.
        assert_eq!(
            parse(r#"{"kind": "polygon", "points": [[0, 0], "x"]}"#),
            Err("\"points\" must have at least 3 vertices, got 2".into())
        );
        assert_eq!(
            parse(r#"{"kind": "polygon", "points": [[0, 0], [1, 0], [1]]}"#),
            Err("\"points[2]\" must be [x, y], got an array of 1 element(s)".into())
        );
    }
}
