//! Numerical safety (issue 10): the same instance in millimetres (the published 1000 x 1000
//! workspace) and in metres (every length scaled by 1e-3) gives the same plan up to scale,
//! for several planners and seeds. Tolerances are relative to the workspace
//! (`Workspace::tolerance()`), so nothing should depend on the unit.

use trlb::{Budget, Instance, ObjectSpec, Pose, Shape, Workspace, solve};

use crate::common::sources;

fn scaled(inst: &Instance, s: f64) -> Instance {
    let ws = inst.workspace();
    let pose = |p: Pose| Pose::new(p.x * s, p.y * s, p.theta);
    let objects = inst
        .objects()
        .iter()
        .map(|o| ObjectSpec {
            id: o.id,
            shape: match &o.shape {
                Shape::Disc { radius } => Shape::Disc { radius: radius * s },
                Shape::Rectangle { length, width } => Shape::Rectangle {
                    length: length * s,
                    width: width * s,
                },
                Shape::Ellipse { length, width } => Shape::Ellipse {
                    length: length * s,
                    width: width * s,
                },
                Shape::Polygon { points } => Shape::Polygon {
                    points: points.iter().map(|p| [p[0] * s, p[1] * s]).collect(),
                },
            },
            start: pose(o.start),
            goal: pose(o.goal),
            weight: 1.0,
        })
        .collect();
    let ws = Workspace {
        width: ws.width * s,
        height: ws.height * s,
    };
    Instance::new(inst.name().map(str::to_string), ws, objects).expect("a scaled valid instance is valid")
}

/// Plans `inst` and `inst` scaled by `s`; asserts the same actions up to scale.
fn assert_same_up_to_scale(inst: &Instance, s: f64, planner: &str, seed: u64, what: &str) {
    let small = scaled(inst, s);
    let config: trlb::PlannerConfig = planner.parse().unwrap();
    // Deterministic: an expansion cap, no time limit.
    let budget = || Budget::unlimited().with_max_expansions(2_000);
    let a = solve(inst, &config, seed, &budget()).unwrap_or_else(|e| panic!("{planner}: {e}"));
    let b = solve(&small, &config, seed, &budget()).unwrap_or_else(|e| panic!("{planner}: {e}"));
    let what = format!("{planner} seed {seed} on {what}");
    assert_eq!(a.status, b.status, "{what}: status in mm vs m");
    let (Some(pa), Some(pb)) = (&a.plan, &b.plan) else {
        panic!("{what}: no plan ({:?})", a.status);
    };
    assert_eq!(pa.actions.len(), pb.actions.len(), "{what}: number of actions");
    let tol = 1e-6 * inst.workspace().width.max(inst.workspace().height);
    for (k, (x, y)) in pa.actions.iter().zip(&pb.actions).enumerate() {
        assert_eq!((x.object, x.kind), (y.object, y.kind), "{what}: action {k}");
        let back = Pose::new(y.to.x / s, y.to.y / s, y.to.theta);
        assert!(
            (x.to.x - back.x).abs() <= tol
                && (x.to.y - back.y).abs() <= tol
                && trlb::angle_distance(x.to.theta, back.theta) <= 1e-9,
            "{what}: action {k}: {:?} in mm vs {:?} in m (scaled back {back:?})",
            x.to,
            y.to
        );
    }
    assert_eq!(pa.stats.buffers, pb.stats.buffers, "{what}");
    assert_eq!(pa.stats.lower_bound, pb.stats.lower_bound, "{what}");
}

#[test]
fn millimetres_and_metres_give_the_same_plans() {
    // A 900 x 600 mm table of mixed shapes (concave polygons and ellipses among them): the
    // same table in metres is 0.9 x 0.6.
    let table: trlb::generate::GeneratorSpec = "mixed:n=10:density=0.35:seed=4:width=900:height=600"
        .parse()
        .unwrap();
    let mut cases = Vec::new();
    for src in sources("millimetres_and_metres_give_the_same_plans") {
        for (family, d) in [("disks", 0.4), ("cuboids", 0.3)] {
            let what = format!("{} {family} D={d} n=10", src.name);
            cases.push((src.pair(family, d, 10, 0, 1), what));
        }
    }
    cases.push((
        trlb::generate::generate(&table).unwrap(),
        "mixed shapes on 900 x 600 mm".to_string(),
    ));
    for (inst, what) in &cases {
        for planner in [
            "RBM-SP-OS",
            "RBM-OPT-OS",
            "RBM-SP-BST",
            "RBM-SP-BST-PP",
            "fmRS-BiRRT",
        ] {
            for seed in [0, 1] {
                assert_same_up_to_scale(inst, 1e-3, planner, seed, what);
            }
        }
    }
}

#[test]
fn a_table_in_metres_is_planned_and_checked() {
    // 0.6 x 0.9 m table from the millimetre benchmark: scaled, planned, and the plan passes
    // the validator in metres.
    for src in sources("a_table_in_metres_is_planned_and_checked") {
        planned_in_metres(&src.pair("disks", 0.3, 10, 0, 1));
    }
}

fn planned_in_metres(inst: &Instance) {
    let s = 0.6e-3;
    let small = scaled(inst, s);
    assert!((small.workspace().tolerance() - 0.6e-7).abs() < 1e-15);
    let out = solve(
        &small,
        &"RBM-SP-BST".parse().unwrap(),
        0,
        &Budget::unlimited().with_max_expansions(2_000),
    )
    .unwrap();
    let plan = out.plan.expect("solved in metres");
    trlb::validate(&small, &plan.actions).expect("valid in metres");
    let text = trlb_io::plan_to_json(&small, &plan, None);
    let back = trlb_io::plan_from_json(&small, &text).unwrap();
    assert_eq!(back.len(), plan.actions.len());
}
