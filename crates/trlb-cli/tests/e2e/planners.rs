//! Every planner on real instances: plans validate, seeds reproduce, limits hold.

use std::time::{Duration, Instant};

use trlb::{Budget, Instance, ObjectSpec, PlannerConfig, Pose, Shape, Status, Workspace, solve};

use crate::common::{Source, corpus, demo_path, pairs, published, sources};

fn run(inst: &Instance, name: &str, seed: u64, secs: f64) -> trlb::Outcome {
    let config: PlannerConfig = name.parse().unwrap();
    solve(
        inst,
        &config,
        seed,
        &Budget::with_time_limit(Duration::from_secs_f64(secs)),
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Solved, and the plan survives a file round trip and an independent re-check.
fn assert_solved(inst: &Instance, out: &trlb::Outcome, what: &str) {
    assert_eq!(out.status, Status::Solved, "{what}: {:?}", out.stats);
    let plan = out.plan.as_ref().unwrap();
    let text = trlb_io::plan_to_json(inst, plan, None);
    let actions = trlb_io::plan_from_json(inst, &text).unwrap();
    let summary = trlb::validate(inst, &actions).unwrap_or_else(|v| panic!("{what}: {v}"));
    assert_eq!(summary.actions, plan.stats.actions);
    assert!(
        plan.stats.actions >= plan.stats.lower_bound,
        "{what}: below the lower bound"
    );
}

/// Every paper name: `{RBM,TBM,RO}-{SP,OPT}-{OS,ST,BST}[-PP]`.
pub fn all_names() -> Vec<String> {
    let mut v = Vec::new();
    for p in ["RBM", "TBM", "RO"] {
        for b in ["SP", "OPT"] {
            for s in ["OS", "ST", "BST"] {
                for pp in ["", "-PP"] {
                    v.push(format!("{p}-{b}-{s}{pp}"));
                }
            }
        }
    }
    v
}

#[test]
fn every_combination_solves_the_demo_and_a_benchmark_pair() {
    let demo = trlb_io::load_instance(demo_path().to_str().unwrap(), None).unwrap();
    let mut cases = vec![(demo, "demo".to_string())];
    cases.extend(pairs(
        "every_combination_solves_the_demo_and_a_benchmark_pair",
        "disks",
        0.3,
        10,
        0,
        1,
    ));
    for name in all_names() {
        for (inst, what) in &cases {
            let out = run(inst, &name, 3, 10.0);
            assert_solved(inst, &out, &format!("{name} on {what}"));
        }
    }
}

#[test]
fn default_planner_solves_every_disc_density_and_cuboids() {
    let cells = [
        ("disks", 0.2, 20),
        ("disks", 0.3, 40),
        ("disks", 0.4, 30),
        ("disks", 0.5, 10),
        ("disks", 0.5, 30),
        ("cuboids", 0.2, 20),
        ("cuboids", 0.3, 15),
    ];
    let srcs = sources("default_planner_solves_every_disc_density_and_cuboids");
    for (src, (family, d, n)) in srcs.iter().flat_map(|s| cells.map(|c| (s, c))) {
        for pair in [(0, 1), (2, 3)] {
            let inst = src.pair(family, d, n, pair.0, pair.1);
            let out = run(&inst, trlb::DEFAULT_PLANNER, 1, 20.0);
            let what = format!("{} {family} D={d} n={n} {pair:?}", src.name);
            assert_solved(&inst, &out, &what);
        }
    }
}

#[test]
fn clean_hetetoro_classes_solve() {
    if let Some(src) = published("clean_hetetoro_classes_solve") {
        hetetoro_classes_solve(
            &src,
            &["Klotski_blocks", "various_sticks", "thin_sticks", "Tetris0"],
        );
    }
}

#[test]
fn every_hetetoro_class_of_the_corpus_solves() {
    let src = corpus();
    let classes: Vec<String> = std::fs::read_dir(src.hetetoro())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(classes.len() >= 4, "{classes:?}");
    hetetoro_classes_solve(&src, &classes.iter().map(String::as_str).collect::<Vec<_>>());
}

fn hetetoro_classes_solve(src: &Source, classes: &[&str]) {
    let root = src.hetetoro();
    for class in classes {
        let mut files: Vec<_> = walk(&root.join(class));
        files.sort();
        let mut solved = 0;
        for f in files.iter().take(4) {
            let Ok(inst) = trlb_io::load_instance(f.to_str().unwrap(), None) else {
                continue;
            };
            let out = run(&inst, trlb::DEFAULT_PLANNER, 0, 10.0);
            assert_solved(&inst, &out, &format!("{}", f.display()));
            solved += 1;
        }
        assert!(solved > 0, "{class}: no instance imported");
    }
}

fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else if p.extension().is_some_and(|x| x == "json") {
            out.push(p);
        }
    }
    out
}

#[test]
fn same_seed_same_plan() {
    for (inst, what) in pairs("planners::same_seed_same_plan", "disks", 0.5, 20, 0, 1) {
        same_plan_twice(&inst, &what);
    }
}

fn same_plan_twice(inst: &Instance, what: &str) {
    for name in [
        "RBM-SP-BST",
        "RBM-OPT-OS",
        "TBM-SP-ST",
        "RO-SP-BST-PP",
        "RBM-SP-BST-PP",
    ] {
        let a = run(inst, name, 11, 30.0).plan.unwrap();
        let b = run(inst, name, 11, 30.0).plan.unwrap();
        assert_eq!(a.actions, b.actions, "{name} on {what}");
        let strip = |p: &trlb::Plan| {
            let mut p = p.clone();
            p.stats.time_s = 0.0;
            for i in &mut p.stats.improvements {
                i.time_s = 0.0;
            }
            trlb_io::plan_to_json(inst, &p, None)
        };
        assert_eq!(strip(&a), strip(&b), "{name} on {what}: plan files differ");
    }
}

/// A workspace packed so tight that nothing can move aside: every planner gives up in time.
#[test]
fn hopeless_instance_returns_no_plan_within_the_limit() {
    // Two 1x1 squares filling a 2x1 workspace must swap: no buffer pose exists.
    let sq = |id, sx: f64, gx: f64| ObjectSpec {
        id,
        shape: Shape::Rectangle {
            length: 1.0,
            width: 1.0,
        },
        start: Pose::new(sx, 0.5, 0.0),
        goal: Pose::new(gx, 0.5, 0.0),
        weight: 1.0,
    };
    let inst = Instance::new(
        None,
        Workspace {
            width: 2.0,
            height: 1.0,
        },
        vec![sq(0, 0.5, 1.5), sq(1, 1.5, 0.5)],
    )
    .unwrap();
    for name in ["RBM-SP-BST", "RBM-OPT-ST", "RBM-SP-OS", "RBM-SP-BST-PP"] {
        let t = Instant::now();
        let out = run(&inst, name, 0, 0.3);
        assert!(out.plan.is_none(), "{name}");
        assert_ne!(out.status, Status::Solved);
        assert!(
            t.elapsed() < Duration::from_secs(3),
            "{name} overran its limit: {:?}",
            t.elapsed()
        );
    }
}

/// A buffer fits only in a gap barely wider than the object: OPT finds it.
#[test]
fn optimisation_finds_a_buffer_in_a_tight_gap() {
    // Workspace 7 x 2; discs of radius 0.5. Objects 0 and 1 swap (a 2-cycle) at the left;
    // the only free spot is a pocket between two fixed discs at x = 3.5 and x = 5.504.
    let disc = |id, s: (f64, f64), g: (f64, f64)| ObjectSpec {
        id,
        shape: Shape::Disc { radius: 0.5 },
        start: Pose::new(s.0, s.1, 0.0),
        goal: Pose::new(g.0, g.1, 0.0),
        weight: 1.0,
    };
    let mut objects = vec![disc(0, (0.5, 0.5), (1.5, 0.5)), disc(1, (1.5, 0.5), (0.5, 0.5))];
    // Fill everything except a pocket of width 1.004 at x = 4.5, y = 1.5.
    let mut id = 2;
    for x in [0.5, 1.5, 2.5, 3.5, 5.504] {
        objects.push(disc(id, (x, 1.5), (x, 1.5)));
        id += 1;
    }
    for x in [2.5, 3.5, 4.5, 5.5, 6.5] {
        objects.push(disc(id, (x, 0.5), (x, 0.5)));
        id += 1;
    }
    let inst = Instance::new(
        None,
        Workspace {
            width: 7.0,
            height: 2.0,
        },
        objects,
    )
    .unwrap();
    let out = run(&inst, "RBM-OPT-OS", 0, 20.0);
    assert_solved(&inst, &out, "tight gap");
    assert_eq!(out.plan.unwrap().stats.actions, 3);
    // Sampling alone practically never hits the pocket.
    let out = run(&inst, "RBM-SP-OS", 0, 5.0);
    assert!(
        out.plan.is_none(),
        "sampling found the pocket: the test no longer shows what OPT adds"
    );
}

/// Dense mixed shapes (ellipses, rectangles) make buffer generation expensive: the limit
/// must hold there too, for every buffer method and with PP.
#[test]
fn time_limits_hold_on_dense_mixed_shapes() {
    let mut paths = vec![corpus().root.join("instances/mixed-0.5-n20.json")];
    if let Some(src) = published("time_limits_hold_on_dense_mixed_shapes") {
        paths.push(
            src.hetetoro()
                .join("random_general/Density=0.60/numObjs=60/7_60_0.60.json"),
        );
    }
    for path in paths {
        let inst = trlb_io::load_instance(path.to_str().unwrap(), None).unwrap_or_else(|e| panic!("{e}"));
        limits_hold(&inst);
    }
}

fn limits_hold(inst: &Instance) {
    for name in ["RBM-OPT-BST-PP", "RBM-OPT-OS", trlb::DEFAULT_PLANNER, "TBM-SP-ST"] {
        let t = Instant::now();
        let out = run(inst, name, 0, 0.4);
        let took = t.elapsed();
        assert!(
            took < Duration::from_secs_f64(0.4 + 0.6),
            "{name} took {took:?} ({:?})",
            out.status
        );
    }
}
