//! Bad instance input: every error names the object, the field and the reason.

use trlb_io::{IoError, instance_from_json};

use crate::common::ALL_KINDS;

fn err(text: &str) -> IoError {
    match instance_from_json(text) {
        Ok(_) => panic!("accepted bad input:\n{text}"),
        Err(e) => e,
    }
}

fn assert_msg(text: &str, want: &[&str]) {
    let e = err(text).to_string();
    for w in want {
        assert!(e.contains(w), "message {e:?} lacks {w:?}");
    }
}

#[test]
fn malformed_json_reports_line_and_column() {
    let text = ALL_KINDS.replace("\"radius\": 126.2 }", "\"radius\": 126.2 ]");
    match err(&text) {
        IoError::Json {
            line, column, msg, ..
        } => {
            assert_eq!(line, 6, "{msg}");
            assert!(column > 1);
        }
        other => panic!("{other}"),
    }
    let e = err("{\"format\": \"trlb-instance/1\",, }").to_string();
    assert!(e.starts_with("malformed JSON at line 1, column 30"), "{e}");
}

#[test]
fn truncated_json_is_an_eof_error() {
    for cut in [1, 50, ALL_KINDS.len() / 2, ALL_KINDS.len() - 1] {
        let e = err(&ALL_KINDS[..cut]);
        let IoError::Json { msg, .. } = &e else {
            panic!("cut {cut}: {e}")
        };
        assert!(msg.contains("EOF while parsing"), "cut {cut}: {e}");
    }
    assert_msg("", &["malformed JSON at line 1, column 0", "EOF"]);
}

#[test]
fn missing_fields_are_named() {
    assert_msg(
        &ALL_KINDS.replace("\"workspace\"", "\"work_space\""),
        &["missing field \"workspace\""],
    );
    assert_msg(
        &ALL_KINDS.replace("\"objects\"", "\"object\""),
        &["missing field \"objects\""],
    );
    assert_msg(
        &ALL_KINDS.replace("\"id\": 9,", ""),
        &["object 3: missing field \"id\""],
    );
    assert_msg(
        &ALL_KINDS.replace("\"width\": 94.9", "\"wide\": 94.9"),
        &["object 1 (id 1): shape: missing field \"width\""],
    );
    assert_msg(
        &ALL_KINDS.replace("\"start\": [300.0, 300.0, 0.0], ", ""),
        &["object 2 (id 2): missing field \"start\""],
    );
    assert_msg(
        &ALL_KINDS.replace("\"kind\": \"polygon\", ", ""),
        &["object 2 (id 2): shape: missing field \"kind\""],
    );
}

#[test]
fn wrong_types_are_named() {
    assert_msg(
        &ALL_KINDS.replace("\"id\": 9", "\"id\": \"9\""),
        &["object 3: \"id\" must be a non-negative integer, got the string \"9\""],
    );
    assert_msg(
        &ALL_KINDS.replace("\"id\": 9", "\"id\": 9.5"),
        &["object 3: \"id\" must be a non-negative integer, got the number 9.5"],
    );
    assert_msg(
        &ALL_KINDS.replace("\"id\": 9", "\"id\": -1"),
        &["object 3: \"id\" must be a non-negative integer, got the number -1"],
    );
    assert_msg(
        &ALL_KINDS.replace("\"goal\": [700.0, 650.0, 1.57]", "\"goal\": {\"x\": 700}"),
        &["object 2 (id 2): \"goal\" must be [x, y, theta], got an object"],
    );
    assert_msg(
        &ALL_KINDS.replace("[600.8, 755.9, 1.149]", "[600.8, 755.9]"),
        &["object 1 (id 1): \"start\" must be [x, y, theta], got an array of 2 element(s)"],
    );
    assert_msg(
        &ALL_KINDS.replace("\"width\": 1000.0", "\"width\": [1000.0]"),
        &["workspace: \"width\" must be a number, got an array"],
    );
    assert_msg(
        &ALL_KINDS.replace("\"name\": \"every kind\"", "\"name\": 5"),
        &["\"name\" must be a string, got the number 5"],
    );
    assert_msg(
        &ALL_KINDS
            .replace("\"objects\": [", "\"objects\": {\"a\": [")
            .replace("}\n  ]\n}", "}]}\n}"),
        &["\"objects\" must be an array, got an object"],
    );
    assert_msg("[]", &["must be a JSON object, got an array of 0 element(s)"]);
}

#[test]
fn unknown_shape_kind_is_named() {
    assert_msg(
        &ALL_KINDS.replace("\"kind\": \"ellipse\"", "\"kind\": \"oval\""),
        &[
            "object 3 (id 9): shape: unknown shape kind \"oval\"",
            "\"disc\", \"rectangle\", \"ellipse\" or \"polygon\"",
        ],
    );
}

#[test]
fn format_tag_must_be_right() {
    assert_msg(
        &ALL_KINDS.replace("\"format\": \"trlb-instance/1\",", ""),
        &["missing field \"format\" (expected \"trlb-instance/1\")"],
    );
    assert_msg(
        &ALL_KINDS.replace("trlb-instance/1", "trlb-plan/1"),
        &["\"format\" is the string \"trlb-plan/1\", expected \"trlb-instance/1\""],
    );
}

#[test]
fn unknown_top_level_fields_are_ignored() {
    let text = ALL_KINDS.replace("\"name\"", "\"comment\": {\"any\": [1, 2]}, \"name\"");
    assert!(instance_from_json(&text).is_ok());
}

#[test]
fn nan_infinity_and_huge_numbers() {
    // JSON cannot hold NaN or infinities: the bare words are syntax errors...
    for word in ["NaN", "Infinity", "-Infinity", "inf"] {
        let e = err(&ALL_KINDS.replace("126.2", word));
        assert!(matches!(e, IoError::Json { line: 6, .. }), "{word}: {e}");
    }
    // ...a literal too large for an f64 is refused by the parser, not read as infinity...
    let e = err(&ALL_KINDS.replace("869.8", "1e999")).to_string();
    assert!(
        e.contains("malformed JSON at line 7") && e.contains("number out of range"),
        "{e}"
    );
    let e = err(&ALL_KINDS.replace("869.8", "-1e400")).to_string();
    assert!(e.contains("number out of range"), "{e}");
    // ...and a string is a wrong type.
    assert_msg(
        &ALL_KINDS.replace("869.8", "\"NaN\""),
        &["object 0 (id 0): \"start[0]\" must be a number, got the string \"NaN\""],
    );
    // A finite but huge pose is read, then rejected by the model as outside the workspace.
    let e = err(&ALL_KINDS.replace("869.8", "1e300"));
    assert!(
        matches!(
            e,
            IoError::Instance {
                source: trlb::InstanceError::Outside { id: 0, .. },
                ..
            }
        ),
        "{e}"
    );
    assert!(
        e.to_string().contains("object 0: start footprint sticks out"),
        "{e}"
    );
}

#[test]
fn duplicate_ids_name_both_objects() {
    assert_msg(
        &ALL_KINDS.replace("\"id\": 9", "\"id\": 1"),
        &["objects 1 and 3 both have id 1"],
    );
}

#[test]
fn deeply_nested_input_is_refused() {
    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    let e = err(&deep).to_string();
    assert!(e.contains("recursion limit exceeded"), "{e}");
    let text = ALL_KINDS.replace(
        "\"name\"",
        &format!("\"junk\": {}1{}, \"name\"", "[".repeat(200), "]".repeat(200)),
    );
    assert!(err(&text).to_string().contains("recursion limit exceeded"));
}

#[test]
fn model_errors_are_kept() {
    // Negative radius: the model's BadShape, naming the object.
    let e = err(&ALL_KINDS.replace("126.2", "-1"));
    assert!(
        matches!(
            e,
            IoError::Instance {
                source: trlb::InstanceError::BadShape { id: 0, .. },
                ..
            }
        ),
        "{e}"
    );
    // Two discs on top of each other in the goal.
    let text = ALL_KINDS.replace("[132.2, 398.7, 0.0]", "[543.6, 352.3, 0.0]");
    let e = err(&text);
    let IoError::Instance {
        source: trlb::InstanceError::Overlap { a, b, side, depth },
        ..
    } = e
    else {
        panic!("{e}")
    };
    assert_eq!((a, b, side), (0, 1, trlb::Side::Goal));
    assert!(depth > 0.0);
    let empty = r#"{"format": "trlb-instance/1", "workspace": {"width": 1, "height": 1}, "objects": []}"#;
    assert_msg(empty, &["invalid instance: instance has no objects"]);
}
