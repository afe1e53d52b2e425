//! The paper's planners on tiny instances, checked against a breadth-first search over a
//! discrete pose set, and every one of them stopped by each limit of the budget.

use std::collections::{HashMap, VecDeque};
use std::time::Duration;

use super::*;
use crate::budget::Budget;
use crate::config::{DEFAULT_PLANNER, FIXED_PIPELINE_PLANNER};
use crate::fixtures::{cycle3, disc, on_slots, packed, slots, solve_with};
use crate::model::{Instance, ObjectSpec, Pose, Shape, Side, Workspace};
use crate::rng::rng_from_seed;
use crate::scene::Scene;
use crate::solve;

/// Two swaps, two slots free: optimum 6 actions.
fn two_swaps() -> Instance {
    on_slots(&[(0, 1), (1, 0), (2, 3), (3, 2)])
}

/// Fewest pick-n-places from start to goal when every object stands on one of `slots`
/// (breadth-first over slot assignments), `None` when the goal is unreachable on them.
fn bfs_optimum(inst: &Instance, slots: &[(f64, f64)]) -> Option<usize> {
    let scene = Scene::new(inst);
    let slot_of = |p: Pose| {
        slots
            .iter()
            .position(|&(x, y)| (p.x - x).abs() + (p.y - y).abs() < 1e-9)
    };
    let objs = inst.objects();
    let start: Vec<usize> = objs
        .iter()
        .map(|o| slot_of(o.start).expect("start on a slot"))
        .collect();
    let goal: Vec<usize> = objs
        .iter()
        .map(|o| slot_of(o.goal).expect("goal on a slot"))
        .collect();
    let at = |i: usize, s: usize| scene.footprint(i, Pose::new(slots[s].0, slots[s].1, 0.0));
    let mut dist: HashMap<Vec<usize>, usize> = HashMap::from([(start.clone(), 0)]);
    let mut queue = VecDeque::from([start]);
    while let Some(s) = queue.pop_front() {
        let d = dist[&s];
        if s == goal {
            return Some(d);
        }
        for i in 0..s.len() {
            for t in 0..slots.len() {
                let f = at(i, t);
                let free = (0..s.len()).all(|j| j == i || !scene.overlap(&f, &at(j, s[j])));
                if t == s[i] || !free || !scene.inside(&f) {
                    continue;
                }
                let mut next = s.clone();
                next[i] = t;
                if !dist.contains_key(&next) {
                    dist.insert(next.clone(), d + 1);
                    queue.push_back(next);
                }
            }
        }
    }
    None
}

const TRLB: [&str; 7] = [
    "RBM-SP-OS",
    "RBM-OPT-OS",
    "RBM-SP-ST",
    "RBM-SP-BST",
    "RBM-SP-BST-PP",
    "TBM-OPT-BST+presample",
    DEFAULT_PLANNER,
];

#[test]
fn the_brute_force_reference_is_right_on_the_test_instances() {
    assert_eq!(bfs_optimum(&cycle3(), &slots()), Some(4));
    assert_eq!(bfs_optimum(&two_swaps(), &slots()), Some(6));
    assert_eq!(bfs_optimum(&packed(), &[(1.0, 1.0), (3.2, 1.0)]), None);
}

#[test]
fn every_trlb_planner_solves_what_brute_force_solves_and_never_beats_it() {
    for (inst, opt) in [(cycle3(), 4), (two_swaps(), 6)] {
        for planner in TRLB {
            for seed in 0..3 {
                let out = solve_with(
                    &inst,
                    planner,
                    seed,
                    &Budget::unlimited().with_max_expansions(5000),
                );
                assert_eq!(out.status, Status::Solved, "{planner} seed {seed}");
                let plan = out.plan.unwrap();
                // The optimum on the slots meets the lower bound, so it is the true optimum.
                assert_eq!(plan.stats.lower_bound, opt, "{planner}");
                assert!(plan.actions.len() >= opt, "{planner}: {:?}", plan.actions);
                assert!(crate::validate(&inst, &plan.actions).is_ok());
            }
        }
    }
}

#[test]
fn the_fallback_search_finds_the_optimum_of_small_instances() {
    for (inst, opt) in [(cycle3(), 4), (two_swaps(), 6)] {
        let scene = Scene::new(&inst);
        let mut run = Run::new(&scene, &Budget::unlimited(), rng_from_seed(0));
        let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
        let moves = fallback(&mut run, &start, &goal).expect("solvable");
        let moves = cleanup::clean_up(moves, |o, a, b| inst.at_target(o, a, b));
        assert_eq!(moves.len(), opt, "{moves:?}");
        assert!(run.budget.spent().expansions > 0 && run.budget.spent().nodes > 1);
    }
    // Infeasible: the whole discrete space of every level is searched and found wanting.
    let inst = packed();
    let scene = Scene::new(&inst);
    let mut run = Run::new(&scene, &Budget::unlimited(), rng_from_seed(0));
    let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    assert_eq!(fallback(&mut run, &start, &goal), Err(Status::NoPlanAtResolution));
}

#[test]
fn the_fallback_search_stops_on_each_limit() {
    let inst = cycle3();
    let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    let go = |budget: Budget| {
        let scene = Scene::new(&inst);
        let mut run = Run::new(&scene, &budget, rng_from_seed(0));
        let r = fallback(&mut run, &start, &goal).map(|_| ());
        (r, run.budget.spent())
    };
    let (r, work) = go(Budget::unlimited().with_max_expansions(3));
    assert_eq!(r, Err(Status::ExpansionLimit));
    assert!(work.expansions <= 3, "{work:?}");
    let (r, work) = go(Budget::unlimited().with_max_nodes(50));
    assert_eq!(r, Err(Status::NodeLimit));
    assert!(work.nodes <= 50, "{work:?}");
    let (r, work) = go(Budget::with_time_limit(Duration::ZERO));
    assert_eq!(r, Err(Status::TimeLimit));
    assert_eq!(work.expansions, 0);
}

#[test]
fn one_shot_makes_its_attempts_then_gives_up() {
    let inst = packed();
    let mut config: crate::PlannerConfig = "RBM-SP-OS".parse().unwrap();
    let out = solve(&inst, &config, 0, &Budget::unlimited()).unwrap();
    assert_eq!(out.status, Status::AttemptsExhausted);
    assert_eq!(out.stats.expansions, 30 * 2);
    if let crate::PlannerConfig::Trlb(c) = &mut config {
        c.effort.one_shot_attempts_per_object = 4;
    }
    let out = solve(&inst, &config, 0, &Budget::unlimited()).unwrap();
    assert_eq!((out.status, out.stats.expansions), (Status::AttemptsExhausted, 8));
    // A cap below the attempts wins, and is named.
    let out = solve(&inst, &config, 0, &Budget::unlimited().with_max_expansions(5)).unwrap();
    assert_eq!((out.status, out.stats.expansions), (Status::ExpansionLimit, 5));
    assert_eq!(out.stats.tree_nodes, 1);
}

#[test]
fn every_trlb_planner_stops_at_the_expansion_cap() {
    // Infeasible, so only the cap can end the trees; the default planner must stop at 25
    // too, not hand the rest of the run to the fallback search.
    let inst = packed();
    for planner in TRLB {
        let out = solve_with(&inst, planner, 0, &Budget::unlimited().with_max_expansions(25));
        assert_eq!(out.status, Status::ExpansionLimit, "{planner}");
        assert!(
            out.stats.expansions <= 25 && out.stats.expansions > 0,
            "{planner}: {:?}",
            out.stats
        );
    }
}

#[test]
fn the_fallback_phase_counts_on_from_the_first_phase_and_keeps_the_run_cap() {
    // OS gives up after its 60 attempts, far below the phase's 2000; the fallback search then
    // runs within the run's cap, its expansions added to the first phase's.
    let inst = packed();
    let full = solve_with(&inst, "RBM-SP-OS+fallback", 0, &Budget::unlimited());
    assert_eq!(full.status, Status::NoPlanAtResolution);
    let total = full.stats.expansions;
    assert!(total > 60, "the fallback search ran after OS: {:?}", full.stats);
    let capped = solve_with(
        &inst,
        "RBM-SP-OS+fallback",
        0,
        &Budget::unlimited().with_max_expansions(total - 1),
    );
    assert_eq!(capped.status, Status::ExpansionLimit, "{:?}", capped.stats);
    assert!(capped.stats.expansions < total, "{:?}", capped.stats);
}

#[test]
fn trees_stop_at_the_node_cap() {
    // Caps at the size the trees start with: the search must stop before it expands.
    for (planner, k) in [
        ("RBM-SP-ST", 1),
        ("RBM-SP-BST", 2),
        ("RBM-SP-BST-PP", 2),
        (FIXED_PIPELINE_PLANNER, 2),
    ] {
        let out = solve_with(&cycle3(), planner, 0, &Budget::unlimited().with_max_nodes(k));
        assert_eq!(out.status, Status::NodeLimit, "{planner}");
        assert!(out.stats.tree_nodes <= k, "{planner}: {:?}", out.stats);
        // The trees stop before expanding; the default planner's fallback search then gets
        // its own nodes (the trees are gone): each of its levels fills its cap after one
        // expansion and hands over to the next, the last ends on the cap.
        let expansions = if planner == FIXED_PIPELINE_PLANNER { 4 } else { 0 };
        assert_eq!(out.stats.expansions, expansions, "{planner}");
    }
}

#[test]
fn growing_trees_stop_at_the_node_cap() {
    // On the packed swap every failed call still moves a disc aside within its own start's
    // slack, a new node each time: the trees grow until the node cap stops them.
    for planner in ["RBM-SP-ST", "RBM-SP-BST", "RBM-SP-BST-PP", "RBM-OPT-BST"] {
        let budget = Budget::unlimited().with_max_nodes(6).with_max_expansions(500);
        let out = solve_with(&packed(), planner, 0, &budget);
        assert_eq!(out.status, Status::NodeLimit, "{planner}: {:?}", out.stats);
        assert!(out.stats.tree_nodes <= 6, "{planner}: {:?}", out.stats);
        assert!(
            out.stats.expansions >= 3,
            "{planner}: the trees grew: {:?}",
            out.stats
        );
    }
}

#[test]
fn bidirectional_trees_respect_a_node_cap_of_one() {
    for planner in ["RBM-SP-BST", "fmRS-BiRRT"] {
        let out = solve_with(&cycle3(), planner, 0, &Budget::unlimited().with_max_nodes(1));
        assert_eq!(out.status, Status::NodeLimit, "{planner}");
        assert!(out.stats.tree_nodes <= 1, "{planner}: {:?}", out.stats);
    }
}

#[test]
fn every_search_stops_at_once_on_an_expired_time_budget() {
    let inst = cycle3();
    let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    for planner in TRLB {
        // `auto` is not a search of this module (its own test covers the expired budget).
        let Ok(crate::PlannerConfig::Trlb(config)) = planner.parse() else {
            continue;
        };
        let gone = Budget::with_time_limit(Duration::ZERO);
        let scene = Scene::new(&inst);
        let mut run = Run::new(&scene, &gone, rng_from_seed(0));
        assert_eq!(
            plan(&mut run, &config, &start, &goal),
            Err(Status::TimeLimit),
            "{planner}"
        );
        assert_eq!(run.budget.spent().expansions, 0, "{planner}");
        // Through `solve` too.
        let out = solve_with(&inst, planner, 0, &Budget::with_time_limit(Duration::ZERO));
        assert_eq!(out.status, Status::TimeLimit, "{planner}");
    }
}

#[test]
fn plans_are_reproducible_by_seed() {
    for planner in ["RBM-SP-ST", "RBM-SP-BST-PP", DEFAULT_PLANNER] {
        let a = solve_with(&two_swaps(), planner, 11, &Budget::unlimited());
        let b = solve_with(&two_swaps(), planner, 11, &Budget::unlimited());
        assert_eq!(a.plan.unwrap().actions, b.plan.unwrap().actions, "{planner}");
    }
}

#[test]
fn cleanup_drops_a_disc_turned_in_place_but_keeps_a_rectangle_turned() {
    let mut objs = vec![disc(0, (2.0, 2.0), (6.0, 2.0))];
    objs.push(ObjectSpec {
        id: 1,
        shape: Shape::Rectangle {
            length: 2.0,
            width: 1.0,
        },
        start: Pose::new(4.0, 4.0, 0.0),
        goal: Pose::new(4.0, 4.0, 1.0),
        weight: 1.0,
    });
    let inst = Instance::new(
        None,
        Workspace {
            width: 8.0,
            height: 6.0,
        },
        objs,
    )
    .unwrap();
    let m = |object, from: Pose, to: Pose| Move { object, from, to };
    let turned = Pose::new(2.0, 2.0, 2.0);
    let moves = vec![
        m(0, Pose::new(2.0, 2.0, 0.0), turned),
        m(1, Pose::new(4.0, 4.0, 0.0), Pose::new(4.0, 4.0, 1.0)),
        m(0, turned, Pose::new(3.0, 2.0, 0.0)),
        m(0, Pose::new(3.0, 2.0, 0.0), Pose::new(6.0, 2.0, 0.0)),
    ];
    let out = cleanup::clean_up(moves, |o, a, b| inst.at_target(o, a, b));
    assert_eq!(out.len(), 2, "{out:?}");
    assert_eq!(out[0].object, 1);
    assert_eq!((out[1].object, out[1].to), (0, Pose::new(6.0, 2.0, 0.0)));
    assert_eq!(
        out[1].from, turned,
        "the merged move starts where the object stood"
    );
}

/// Whole runs through `solve` on corner cases of poses and tolerances.
mod solve_level {
    use crate::model::{Instance, ObjectSpec, Pose, Shape, Workspace};
    use crate::{Budget, PlannerConfig, Status, solve};

    #[test]
    fn a_disc_turned_at_its_goal_costs_no_action() {
        // Disc 0 only differs in angle between start and goal; disc 1 really moves.
        let disc = |id, s: Pose, g: Pose| ObjectSpec {
            id,
            shape: Shape::Disc { radius: 1.0 },
            start: s,
            goal: g,
            weight: 1.0,
        };
        let ws = Workspace {
            width: 10.0,
            height: 4.0,
        };
        let inst = Instance::new(
            None,
            ws,
            vec![
                disc(0, Pose::new(2.0, 2.0, 0.0), Pose::new(2.0, 2.0, 1.3)),
                disc(1, Pose::new(5.0, 2.0, 0.2), Pose::new(8.0, 2.0, 0.9)),
            ],
        )
        .unwrap();
        for planner in ["RBM-SP-BST", "RO-SP-OS", "RBM-SP-BST+fallback"] {
            let config: PlannerConfig = planner.parse().unwrap();
            let out = solve(&inst, &config, 0, &Budget::unlimited()).unwrap();
            let plan = out.plan.expect("solved");
            assert_eq!(plan.actions.len(), 1, "{planner}: {:?}", plan.actions);
            assert_eq!(plan.actions[0].object, 1);
            assert_eq!(plan.stats.lower_bound, 1, "{planner}");
        }
    }

    #[test]
    fn the_tolerance_stays_far_below_the_objects_in_a_very_tall_workspace() {
        // Objects of size ~100 in a 1000 x 1e9 workspace: 1e-7 x 1e9 would be 100.
        let o = |id, x: f64, gx: f64| ObjectSpec {
            id,
            shape: Shape::Rectangle {
                length: 100.0,
                width: 80.0,
            },
            start: Pose::new(x, 100.0, 0.0),
            goal: Pose::new(gx, 100.0, 0.0),
            weight: 1.0,
        };
        let ws = Workspace {
            width: 1000.0,
            height: 1e9,
        };
        let inst = Instance::new(None, ws, vec![o(0, 100.0, 300.0), o(1, 300.0, 100.0)]).unwrap();
        assert!(inst.tolerance() <= 1e-5 * 80.0 + 1e-15);
        // Two rectangles overlapping by 1 (far above the tolerance) are rejected.
        assert!(Instance::new(None, ws, vec![o(0, 100.0, 300.0), o(1, 199.0, 500.0)]).is_err());
        let config: PlannerConfig = "RO-SP-ST".parse().unwrap();
        let out = solve(
            &inst,
            &config,
            1,
            &Budget::with_time_limit(std::time::Duration::from_secs(5)),
        )
        .unwrap();
        assert_eq!(out.status, Status::Solved);
    }
}

/// `+small`: TBM buffers the feedback vertex set of least footprint area. A large disc and a
/// small one swap places: plain TBM's reductions buffer the large one (the last vertex), with
/// `+small` the small one goes to a buffer.
#[test]
fn small_buffers_the_smaller_object() {
    let ws = Workspace {
        width: 20.0,
        height: 10.0,
    };
    let small = crate::fixtures::disc_of(1.0, 0, (5.0, 5.0), (9.0, 5.0));
    let large = crate::fixtures::disc_of(2.0, 1, (9.0, 5.0), (5.0, 5.0));
    let inst = Instance::new(None, ws, vec![small, large]).unwrap();
    let buffered = |planner: &str| {
        let out = solve_with(&inst, planner, 0, &Budget::unlimited());
        let plan = out.plan.expect("a plan");
        assert_eq!(plan.actions.len(), 3, "{planner}");
        plan.actions[0].object
    };
    assert_eq!(buffered("TBM-SP-BST"), 1);
    assert_eq!(buffered("TBM-SP-BST+small"), 0);
    assert_eq!(buffered("TBM-SP-BST+near+repair+small"), 0);
}
