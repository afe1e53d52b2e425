//! The baselines on tiny instances: fmRS's monotone local planner, MCTS on non-monotone
//! cycles, determinism, and every limit of the budget.

use std::time::Duration;

use super::*;
use crate::ActionKind;
use crate::budget::Budget;
use crate::fixtures::{cycle3, on_slots, packed, solve_with};
use crate::model::{Arrangement, Instance, Side};
use crate::rng::rng_from_seed;
use crate::run::{Run, Status};

/// A chain into the free corner, one disc staying put: monotone, order 2, 1, 0.
fn chain() -> Instance {
    on_slots(&[(0, 1), (1, 2), (2, 5), (3, 3)])
}

/// Runs a baseline directly on a fresh run; returns the result and the work counted.
fn direct(
    inst: &Instance,
    budget: Budget,
    go: impl FnOnce(&mut Run, &Arrangement, &Arrangement) -> Result<Vec<crate::plan::Move>, Status>,
) -> (Result<usize, Status>, crate::budget::Work) {
    let scene = Scene::new(inst);
    let mut run = Run::new(&scene, &budget, rng_from_seed(3));
    let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    let r = go(&mut run, &start, &goal).map(|m| m.len());
    (r, run.budget.spent())
}

const BASELINES: [&str; 2] = ["fmRS-BiRRT", "MCTS"];

#[test]
fn fmrs_solves_a_monotone_instance_moving_each_object_once_straight_to_its_goal() {
    let inst = chain();
    for seed in 0..4 {
        let out = solve_with(&inst, "fmRS-BiRRT", seed, &Budget::unlimited());
        assert_eq!(out.status, Status::Solved);
        let plan = out.plan.unwrap();
        let objects: Vec<usize> = plan.actions.iter().map(|a| a.object).collect();
        // Dependency order, disc 3 untouched, no buffer: the first fmRS call solves it.
        assert_eq!(objects, [2, 1, 0], "seed {seed}");
        assert!(plan.actions.iter().all(|a| a.kind == ActionKind::Goal));
        assert_eq!(out.stats.expansions, 1, "seed {seed}");
    }
}

#[test]
fn fmrs_birrt_needs_samples_for_a_cycle_and_its_plan_is_valid() {
    let inst = cycle3();
    let out = solve_with(
        &inst,
        "fmRS-BiRRT",
        0,
        &Budget::unlimited().with_max_expansions(20_000),
    );
    assert_eq!(out.status, Status::Solved);
    let plan = out.plan.unwrap();
    assert!(
        plan.actions.len() >= 4 && plan.stats.buffers >= 1,
        "{:?}",
        plan.actions
    );
    assert!(out.stats.expansions > 1, "a cycle is not monotone");
    assert!(crate::validate(&inst, &plan.actions).is_ok());
}

#[test]
fn mcts_solves_small_non_monotone_instances() {
    let swap = on_slots(&[(0, 1), (1, 0)]);
    for inst in [swap, cycle3()] {
        for seed in 0..3 {
            let out = solve_with(
                &inst,
                "MCTS",
                seed,
                &Budget::unlimited().with_max_iterations(20_000),
            );
            assert_eq!(out.status, Status::Solved, "seed {seed}");
            let plan = out.plan.unwrap();
            assert!(plan.stats.buffers >= 1 && plan.actions.len() > inst.len());
            assert!(crate::validate(&inst, &plan.actions).is_ok());
        }
    }
}

#[test]
fn mcts_gives_up_on_an_infeasible_instance_before_its_budget() {
    // Every action is impossible (no free pose for a blocker): the tree dies at once.
    let out = solve_with(&packed(), "MCTS", 0, &Budget::unlimited());
    assert_eq!(out.status, Status::AttemptsExhausted);
    assert!(out.stats.expansions <= 2, "{:?}", out.stats);
}

#[test]
fn baselines_are_reproducible_by_seed() {
    for planner in BASELINES {
        let plans: Vec<_> = (0..2)
            .map(|_| {
                solve_with(
                    &cycle3(),
                    planner,
                    5,
                    &Budget::unlimited().with_max_expansions(20_000),
                )
            })
            .map(|o| o.plan.expect("solved").actions)
            .collect();
        assert_eq!(plans[0], plans[1], "{planner}");
    }
}

#[test]
fn baselines_stop_at_the_expansion_and_node_caps() {
    for planner in BASELINES {
        let out = solve_with(&cycle3(), planner, 0, &Budget::unlimited().with_max_expansions(2));
        assert_eq!(out.status, Status::ExpansionLimit, "{planner}");
        assert!(out.stats.expansions <= 2, "{planner}: {:?}", out.stats);
        let out = solve_with(&cycle3(), planner, 0, &Budget::unlimited().with_max_nodes(3));
        assert_eq!(out.status, Status::NodeLimit, "{planner}");
        assert!(out.stats.tree_nodes <= 3, "{planner}: {:?}", out.stats);
    }
}

#[test]
fn mcts_stops_after_its_iterations() {
    let inst = cycle3();
    let budget = Budget::unlimited().with_max_iterations(3);
    let (r, work) = direct(&inst, budget, |run, s, g| mcts(run, 1.0, s, g));
    assert_eq!(r, Err(Status::AttemptsExhausted));
    assert_eq!(work.iterations, 3);
    // Through `solve` the iteration cap reads as attempts exhausted too.
    let out = solve_with(&inst, "MCTS", 0, &Budget::unlimited().with_max_iterations(3));
    assert_eq!(out.status, Status::AttemptsExhausted);
}

#[test]
fn baselines_stop_at_once_on_an_expired_time_budget() {
    let inst = cycle3();
    let gone = || Budget::with_time_limit(Duration::ZERO);
    let (r, work) = direct(&inst, gone(), |run, s, g| mcts(run, 1.0, s, g));
    assert_eq!((r, work.expansions), (Err(Status::TimeLimit), 0));
    let (r, work) = direct(&inst, gone(), fmrs_birrt);
    assert_eq!((r, work.expansions), (Err(Status::TimeLimit), 0));
}
