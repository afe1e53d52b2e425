//! Writing and reading instances is exact.

use trlb::{ObjectSpec, Pose, Shape};
use trlb_io::{instance_from_json, instance_to_json};

use crate::common::ALL_KINDS;

#[test]
fn every_shape_kind_round_trips_byte_identical() {
    let inst = instance_from_json(ALL_KINDS).unwrap();
    assert_eq!(inst.name(), Some("every kind"));
    assert_eq!(inst.len(), 4);
    let kinds: Vec<&str> = inst.objects().iter().map(|o| o.shape.kind()).collect();
    assert_eq!(kinds, ["disc", "rectangle", "polygon", "ellipse"]);
    // A disc pose without theta reads as theta = 0.
    assert_eq!(inst.objects()[0].start, Pose::new(869.8, 401.1, 0.0));
    let once = instance_to_json(&inst);
    let back = instance_from_json(&once).unwrap();
    assert_eq!(back.objects(), inst.objects());
    assert_eq!(back.workspace(), inst.workspace());
    assert_eq!(back.name(), inst.name());
    assert_eq!(instance_to_json(&back), once);
    assert!(
        once.starts_with("{\n  \"format\": \"trlb-instance/1\",\n"),
        "{once}"
    );
}

#[test]
fn awkward_numbers_survive_exactly() {
    let xs = [
        0.1 + 0.2,
        1.0 / 3.0,
        500.000_000_000_000_1,
        std::f64::consts::PI * 100.0,
        123.456_789_012_345_68,
    ];
    let objects: Vec<ObjectSpec> = xs
        .iter()
        .enumerate()
        .map(|(k, &x)| ObjectSpec {
            id: 10 * k as u64 + 3,
            shape: Shape::Rectangle {
                length: 10.0 + x / 1000.0,
                width: 1e-3 * x,
            },
            start: Pose::new(50.0 + 150.0 * k as f64 + x / 100.0, 100.0, x - 1e-17),
            goal: Pose::new(50.0 + 150.0 * k as f64, 900.0 - x / 10.0, -x),
            weight: 1.0,
        })
        .collect();
    let ws = trlb::Workspace {
        width: 1000.0,
        height: 1000.0,
    };
    let inst = trlb::Instance::new(None, ws, objects).unwrap();
    let text = instance_to_json(&inst);
    let back = instance_from_json(&text).unwrap();
    for (a, b) in inst.objects().iter().zip(back.objects()) {
        assert_eq!(a, b);
        assert_eq!(a.start.theta.to_bits(), b.start.theta.to_bits());
    }
    assert_eq!(instance_to_json(&back), text);
    assert!(
        !text.contains("\"name\""),
        "no name is written when there is none"
    );
}

#[test]
fn output_is_deterministic_and_documented_order() {
    let inst = instance_from_json(ALL_KINDS).unwrap();
    let text = instance_to_json(&inst);
    assert_eq!(text, instance_to_json(&inst));
    let pos = |k: &str| text.find(k).unwrap();
    assert!(pos("\"format\"") < pos("\"name\""));
    assert!(pos("\"name\"") < pos("\"workspace\""));
    assert!(pos("\"workspace\"") < pos("\"objects\""));
    assert!(text.contains(
        "{ \"id\": 0, \"shape\": { \"kind\": \"disc\", \"radius\": 126.2 }, \"start\": [869.8, 401.1, 0.0], \"goal\": [132.2, 398.7, 0.0] },"
    ), "{text}");
    // Valid JSON for any other reader.
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["objects"][3]["id"], 9);
}
