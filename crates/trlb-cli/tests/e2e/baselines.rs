//! The baselines of paper §V-B (`fmRS-BiRRT`, `MCTS`) through the same interface as TRLB:
//! valid plans on hand-made monotone and non-monotone instances of every shape kind and on
//! benchmark pairs, determinism by seed, every limit honoured, and the CLI.

use std::process::Command;
use std::time::{Duration, Instant};

use trlb::{Budget, Instance, ObjectSpec, Outcome, PlannerConfig, Pose, Shape, Status, Workspace, solve};

use crate::common::sources;

/// Every baseline name, as users type it.
const BASELINES: [&str; 2] = ["fmRS-BiRRT", "MCTS"];

fn config(name: &str) -> PlannerConfig {
    name.parse().unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn run_with(inst: &Instance, config: &PlannerConfig, seed: u64, budget: &Budget) -> Outcome {
    solve(inst, config, seed, budget).unwrap_or_else(|e| panic!("{}: {e}", config.name()))
}

fn run(inst: &Instance, name: &str, seed: u64, secs: f64) -> Outcome {
    let budget = Budget::with_time_limit(Duration::from_secs_f64(secs));
    run_with(inst, &config(name), seed, &budget)
}

/// Solved; the plan survives a file round trip and an independent re-check; the statistics
/// are filled like the TRLB planners' (name, counted collision checks, search effort).
fn assert_solved(inst: &Instance, out: &Outcome, name: &str, what: &str) {
    assert_eq!(out.status, Status::Solved, "{name} on {what}: {:?}", out.stats);
    let plan = out.plan.as_ref().unwrap();
    let text = trlb_io::plan_to_json(inst, plan, None);
    let actions = trlb_io::plan_from_json(inst, &text).unwrap();
    let summary = trlb::validate(inst, &actions).unwrap_or_else(|v| panic!("{name} on {what}: {v}"));
    assert_eq!(summary.actions, plan.stats.actions, "{name} on {what}");
    assert!(
        plan.stats.actions >= plan.stats.lower_bound,
        "{name} on {what}: below the lower bound"
    );
    assert_eq!(plan.stats.planner, name, "{what}");
    assert!(
        plan.stats.collision_checks > 0,
        "{name} on {what}: no collision checks counted"
    );
    assert!(plan.stats.tree_nodes >= 1, "{name} on {what}: {:?}", plan.stats);
    assert!(plan.stats.expansions >= 1, "{name} on {what}: {:?}", plan.stats);
}

fn object(id: u64, shape: Shape, start: (f64, f64, f64), goal: (f64, f64, f64)) -> ObjectSpec {
    ObjectSpec {
        id,
        shape,
        start: Pose::new(start.0, start.1, start.2),
        goal: Pose::new(goal.0, goal.1, goal.2),
        weight: 1.0,
    }
}

fn disc(r: f64) -> Shape {
    Shape::Disc { radius: r }
}

fn instance(w: f64, h: f64, objects: Vec<ObjectSpec>) -> Instance {
    Instance::new(None, Workspace { width: w, height: h }, objects).unwrap()
}

/// An L-shaped (concave) polygon about 2 x 2.
fn ell() -> Shape {
    Shape::Polygon {
        points: vec![
            [-1.0, -1.0],
            [1.0, -1.0],
            [1.0, 0.0],
            [0.0, 0.0],
            [0.0, 1.0],
            [-1.0, 1.0],
        ],
    }
}

/// Hand-made instances: (name, instance, monotone?). In the monotone ones an order of direct
/// moves exists; in the others some object must visit an intermediate pose.
fn hand_made() -> Vec<(&'static str, Instance, bool)> {
    let rect = Shape::Rectangle {
        length: 3.0,
        width: 1.0,
    };
    let ellipse = Shape::Ellipse {
        length: 3.0,
        width: 1.5,
    };
    vec![
        (
            // 0's goal is 1's start, 1's goal is 2's start, 2's goal is free: a chain.
            "disc chain",
            instance(
                20.0,
                20.0,
                vec![
                    object(0, disc(1.0), (3.0, 3.0, 0.0), (6.0, 3.0, 0.0)),
                    object(1, disc(1.0), (6.0, 3.0, 0.0), (9.0, 3.0, 0.0)),
                    object(2, disc(1.0), (9.0, 3.0, 0.0), (15.0, 15.0, 0.0)),
                ],
            ),
            true,
        ),
        (
            // A rectangle turning in place is blocked by a disc that must leave first.
            "rectangle turns after an ellipse leaves",
            instance(
                20.0,
                20.0,
                vec![
                    object(
                        0,
                        rect.clone(),
                        (10.0, 10.0, 0.0),
                        (10.0, 10.0, std::f64::consts::FRAC_PI_2),
                    ),
                    object(1, ellipse.clone(), (10.0, 12.0, 0.0), (4.0, 4.0, 0.7)),
                    object(2, ell(), (15.0, 15.0, 0.0), (16.0, 4.0, 3.0)),
                ],
            ),
            true,
        ),
        (
            "two discs swap",
            instance(
                10.0,
                10.0,
                vec![
                    object(0, disc(1.0), (3.0, 5.0, 0.0), (6.0, 5.0, 0.0)),
                    object(1, disc(1.0), (6.0, 5.0, 0.0), (3.0, 5.0, 0.0)),
                ],
            ),
            false,
        ),
        (
            // Three objects of three kinds rotate through each other's places.
            "ellipse, rectangle and L-polygon cycle",
            instance(
                14.0,
                14.0,
                vec![
                    object(0, ellipse, (3.0, 7.0, 0.0), (7.0, 7.0, 0.3)),
                    object(1, rect, (7.0, 7.0, 0.0), (11.0, 7.0, 2.0)),
                    object(2, ell(), (11.0, 7.0, 0.0), (3.0, 7.0, 1.0)),
                ],
            ),
            false,
        ),
    ]
}

#[test]
fn each_baseline_solves_hand_made_monotone_and_non_monotone_instances() {
    for name in BASELINES {
        for (what, inst, monotone) in hand_made() {
            for seed in 0..3 {
                let out = run(&inst, name, seed, 10.0);
                assert_solved(&inst, &out, name, what);
                let actions = out.stats.actions;
                if !monotone {
                    assert!(
                        actions > inst.len(),
                        "{name} on {what}: {actions} actions without a buffer?"
                    );
                }
            }
        }
    }
}

#[test]
fn fmrs_solves_a_monotone_instance_in_one_local_planner_call_with_direct_moves() {
    for (what, inst, monotone) in hand_made() {
        if monotone {
            let out = run(&inst, "fmRS-BiRRT", 0, 10.0);
            assert_solved(&inst, &out, "fmRS-BiRRT", what);
            assert_eq!(out.stats.actions, inst.len(), "{what}");
            assert_eq!(out.stats.expansions, 1, "{what}");
        }
    }
}

#[test]
fn baselines_solve_benchmark_pairs_of_discs_and_cuboids() {
    // fmRS-BiRRT needs random complete arrangements, which sequential sampling almost never
    // finds at density 0.5 beyond a few objects (as in the authors' code); MCTS moves one
    // object at a time and handles dense discs.
    let common = [
        ("disks", 0.3, 20),
        ("disks", 0.3, 40),
        ("disks", 0.4, 10),
        ("cuboids", 0.3, 10),
    ];
    let own = [("fmRS-BiRRT", ("disks", 0.4, 20)), ("MCTS", ("disks", 0.5, 20))];
    for src in sources("baselines_solve_benchmark_pairs_of_discs_and_cuboids") {
        for name in BASELINES {
            let extra = own.iter().filter(|(p, _)| *p == name).map(|(_, c)| *c);
            for (family, d, n) in common.into_iter().chain(extra) {
                for pair in [(0, 1), (2, 3)] {
                    let inst = src.pair(family, d, n, pair.0, pair.1);
                    let out = run(&inst, name, 1, 30.0);
                    let what = format!("{} {family} D={d} n={n} {pair:?}", src.name);
                    assert_solved(&inst, &out, name, &what);
                }
            }
        }
    }
}

#[test]
fn same_seed_same_plan() {
    let cases: Vec<Instance> = sources("baselines::same_seed_same_plan")
        .iter()
        .flat_map(|src| {
            [
                src.pair("disks", 0.3, 20, 2, 3),
                src.pair("cuboids", 0.3, 10, 0, 1),
            ]
        })
        .collect();
    for name in BASELINES {
        for inst in &cases {
            let plans: Vec<String> = (0..2)
                .map(|_| {
                    let out = run(inst, name, 5, 30.0);
                    assert_solved(inst, &out, name, "determinism case");
                    trlb_io::plan_to_json(inst, out.plan.as_ref().unwrap(), None)
                })
                .collect();
            // Times differ between runs; everything else must be identical.
            let strip = |s: &str| {
                s.lines()
                    .filter(|l| !l.contains("time_s"))
                    .collect::<Vec<_>>()
                    .join("\n")
            };
            assert_eq!(strip(&plans[0]), strip(&plans[1]), "{name}");
        }
    }
}

/// Two unit discs swapping places in a corridor with no room for a buffer: infeasible.
fn infeasible_swap() -> Instance {
    instance(
        4.1,
        2.0,
        vec![
            object(0, disc(1.0), (1.0, 1.0, 0.0), (3.05, 1.0, 0.0)),
            object(1, disc(1.0), (3.05, 1.0, 0.0), (1.0, 1.0, 0.0)),
        ],
    )
}

#[test]
fn time_limit_is_honoured() {
    let limit = 0.3;
    // fmRS-BiRRT never gives up on an infeasible instance; MCTS (no iteration cap unless the
    // budget sets one) cannot finish a large dense pair in time.
    let mcts = config("MCTS");
    let mut cases = vec![(infeasible_swap(), config("fmRS-BiRRT"))];
    for src in sources("baselines::time_limit_is_honoured") {
        cases.push((src.pair("disks", 0.5, 90, 0, 1), mcts.clone()));
    }
    for (inst, cfg) in &cases {
        let t = Instant::now();
        let budget = Budget::with_time_limit(Duration::from_secs_f64(limit));
        let out = run_with(inst, cfg, 0, &budget);
        let took = t.elapsed().as_secs_f64();
        assert_eq!(out.status, Status::TimeLimit, "{}: {:?}", cfg.name(), out.stats);
        assert!(out.plan.is_none());
        // Generous margin for a loaded machine; the planners poll within milliseconds.
        assert!(
            took < limit + 0.5,
            "{}: took {took} s for a {limit} s limit",
            cfg.name()
        );
    }
}

#[test]
fn expansion_node_and_iteration_limits_are_honoured() {
    // Instances neither planner solves within these limits (MCTS needs at least 20 moves).
    for src in sources("expansion_node_and_iteration_limits_are_honoured") {
        limits_are_honoured(&src);
    }
}

fn limits_are_honoured(src: &crate::common::Source) {
    let hard_for = |name: &str| match name {
        "MCTS" => src.pair("disks", 0.5, 20, 0, 1),
        _ => src.pair("disks", 0.5, 5, 0, 1),
    };
    for name in BASELINES {
        let hard = hard_for(name);
        let cfg = config(name);
        let out = run_with(&hard, &cfg, 0, &Budget::unlimited().with_max_expansions(3));
        assert_eq!(out.status, Status::ExpansionLimit, "{name}: {:?}", out.stats);
        assert!(out.stats.expansions <= 3, "{name}: {:?}", out.stats);

        let out = run_with(&hard, &cfg, 0, &Budget::unlimited().with_max_nodes(4));
        assert_eq!(out.status, Status::NodeLimit, "{name}: {:?}", out.stats);
        assert!(out.stats.tree_nodes <= 4, "{name}: {:?}", out.stats);
    }
    let few = Budget::unlimited().with_max_iterations(3);
    let out = run_with(&hard_for("MCTS"), &config("MCTS"), 0, &few);
    assert_eq!(out.status, Status::AttemptsExhausted, "{:?}", out.stats);
}

#[test]
fn an_infeasible_instance_is_reported_not_solved() {
    // MCTS finds every action impossible and stops; fmRS-BiRRT stops on its expansion cap.
    let inst = infeasible_swap();
    let out = run_with(&inst, &config("MCTS"), 0, &Budget::unlimited());
    assert_eq!(out.status, Status::AttemptsExhausted, "{:?}", out.stats);
    let out = run_with(
        &inst,
        &config("fmRS-BiRRT"),
        0,
        &Budget::unlimited().with_max_expansions(50),
    );
    assert_eq!(out.status, Status::ExpansionLimit, "{:?}", out.stats);
}

#[test]
fn cli_solves_and_checks_with_each_baseline() {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-baselines-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pairs: Vec<String> = sources("cli_solves_and_checks_with_each_baseline")
        .iter()
        .map(|src| src.pair_arg("disks", 0.3, 20, 2, 3))
        .collect();
    for (pair, name) in pairs.iter().flat_map(|p| BASELINES.map(|b| (p, b))) {
        let out = dir.join(format!("{name}.json"));
        let o = Command::new(env!("CARGO_BIN_EXE_trlb"))
            .args([
                "solve",
                pair,
                "--planner",
                name,
                "--seed",
                "4",
                "--time-limit",
                "20",
                "-o",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.contains(&format!("\"planner\": \"{name}\"")), "{text}");
        let o = Command::new(env!("CARGO_BIN_EXE_trlb"))
            .args(["check", pair])
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
