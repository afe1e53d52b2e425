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

// ---- issue 32: a unit in the file gives the robot's time; without one none is invented ----

/// Two discs (radius 100) swapping places on a 1000 x 1000 table in millimetres.
pub(crate) const SWAP_MM: &str = r#"{"format": "trlb-instance/1", "name": "swap in mm", "unit": "mm",
  "workspace": {"width": 1000, "height": 1000},
  "objects": [
    {"id": 1, "shape": {"kind": "disc", "radius": 100}, "start": [300, 500], "goal": [700, 500]},
    {"id": 2, "shape": {"kind": "disc", "radius": 100}, "start": [700, 500], "goal": [300, 500]}]}"#;

/// A known plan of [`SWAP_MM`]: object 1 to a buffer at (300, 800), object 2 to its goal,
/// object 1 to its goal; with the statistics of a run (lower bound 3, two improvements).
pub(crate) const SWAP_PLAN: &str = r#"{"format": "trlb-plan/1", "actions": [
    {"object": 1, "to": [300, 800, 0], "kind": "buffer"},
    {"object": 2, "to": [300, 500, 0], "kind": "goal"},
    {"object": 1, "to": [700, 500, 0], "kind": "goal"}],
  "stats": {"planner": "auto", "seed": 0, "time_s": 0.5, "actions": 3, "buffers": 1, "lower_bound": 3,
    "travel": 3077.03, "execution_time_s": 99999.0,
    "improvements": [{"time_s": 0.1, "actions": 4, "by": "RBM-SP-BST"}, {"time_s": 0.4, "actions": 3, "by": "re-plan (TBM)"}]}}"#;

/// The plan's travel by hand, mm: home (500, 0) -> (300, 500) -> (300, 800) -> (700, 500)
/// -> (300, 500) -> (300, 800) -> (700, 500) -> home.
pub(crate) fn swap_travel_by_hand() -> f64 {
    let diagonal = (200f64 * 200.0 + 500.0 * 500.0).sqrt();
    2.0 * diagonal + 300.0 + 500.0 + 400.0 + 300.0 + 500.0
}

/// The number after `key` in `trlb check`'s output.
fn exact_figure(out: &str, key: &str) -> f64 {
    let at = out.find(key).unwrap_or_else(|| panic!("{key} in {out}")) + key.len();
    out[at..].split([',', ' ']).next().unwrap().parse().unwrap()
}

/// Writes `text` into a fresh file of the system's temporary folder.
fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-units-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn an_instance_in_millimetres_gives_the_robot_time_of_the_hand_computation() {
    use crate::common::{stderr, trlb};
    let inst = temp_file("swap-mm.json", SWAP_MM);
    let plan = temp_file("swap-plan.json", SWAP_PLAN);
    let (i, p) = (inst.to_str().unwrap(), plan.to_str().unwrap());
    // 0.5 m/s is 500 mm/s; a pick and a place of 1 s per action.
    let travel = swap_travel_by_hand();
    let time = travel / 500.0 + 3.0 * 2.0;
    let o = trlb(&["check", i, p]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!((exact_figure(&out, "travel ") - travel).abs() < 1e-9, "{out}");
    assert!(
        (exact_figure(&out, "execution time ") - time).abs() < 1e-9,
        "{out}"
    );
    assert!(
        out.contains("3 actions (1 to buffers) · robot ≈ 12 s · travel 3.08 m"),
        "{out}"
    );
    // Planned: the plan file's figure is the same formula on its own plan.
    let planned = temp_file("planned.json", "");
    let o = trlb(&["solve", i, "-o", planned.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&planned).unwrap()).unwrap();
    let st = &v["stats"];
    let (t, a) = (st["travel"].as_f64().unwrap(), st["actions"].as_f64().unwrap());
    let want = t / 500.0 + 2.0 * a;
    assert!(
        (st["execution_time_s"].as_f64().unwrap() - want).abs() < 1e-9,
        "{st}"
    );
    let line = stderr(&o);
    let rounded = trlb_io::figures::duration(want);
    assert!(
        line.contains(&format!("robot ≈ {rounded}, travel ")) && line.contains(" m with auto"),
        "{line}"
    );
    // --unit over the file: in cm the default speed is 50 cm/s.
    let o = trlb(&["check", i, p, "--unit", "cm"]);
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        (exact_figure(&out, "execution time ") - (travel / 50.0 + 6.0)).abs() < 1e-9,
        "{out}"
    );
    assert!(out.contains("robot ≈ 1 min 8 s · travel 30.8 m"), "{out}");
}

#[test]
fn an_instance_without_a_unit_reports_no_time_and_refuses_the_time_objective() {
    use crate::common::{stderr, trlb};
    let text = SWAP_MM.replace(r#""unit": "mm","#, "");
    let inst = temp_file("swap-none.json", &text);
    let plan = temp_file("swap-none-plan.json", SWAP_PLAN);
    let (i, p) = (inst.to_str().unwrap(), plan.to_str().unwrap());
    let o = trlb(&["check", i, p]);
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        out.contains("execution time unknown (no unit or speed)") && out.contains("travel 3077 units"),
        "{out}"
    );
    let planned = temp_file("planned-none.json", "");
    let o = trlb(&["solve", i, "-o", planned.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("robot time unknown (no unit or speed)"),
        "{}",
        stderr(&o)
    );
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&planned).unwrap()).unwrap();
    assert_eq!(v["stats"]["execution_time_s"], serde_json::Value::Null);
    // A speed given is a time known, in the instance's unit per second.
    let o = trlb(&["check", i, p, "--speed", "250"]);
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    let want = swap_travel_by_hand() / 250.0 + 6.0;
    assert!(
        (exact_figure(&out, "execution time ") - want).abs() < 1e-9,
        "{out}"
    );
    let o = trlb(&["solve", i, "--planner", "auto@time"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("planner auto@time optimises execution time, which needs the robot's speed"),
        "{}",
        stderr(&o)
    );
    let o = trlb(&[
        "solve",
        i,
        "--planner",
        "auto@time",
        "--unit",
        "mm",
        "--max-expansions",
        "50",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = trlb(&["inspect", i, "--unit", "furlong"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--unit: unknown unit \"furlong\""),
        "{}",
        stderr(&o)
    );
    // convert keeps a unit given on the command line.
    let out = temp_file("converted.json", "");
    let o = trlb(&["convert", i, "--unit", "0.0005", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let back = trlb_io::instance_from_json(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(back.unit().map(|u| u.metres()), Some(0.0005));
    assert_eq!(back.robot().speed, 1000.0);
}
