use super::improve::{polished, remove_buffer_visits};
use super::*;
use crate::fixtures::{cycle3, disc, on_slots, packed, slots, solve_with};
use crate::model::{Instance, Workspace};
use crate::plan::ActionKind;
use crate::scene::Scene;
use crate::{Pose, validate};

/// Runs `f` with an `Auto` over `inst` and an unlimited budget.
fn with_auto<T>(inst: &Instance, f: impl FnOnce(&mut Auto) -> T) -> T {
    let mut run = Run::new(Scene::new(inst), Budget::unlimited(), rng_from_seed(0));
    let config = PlannerConfig::auto();
    let mut auto = Auto {
        run: &mut run,
        base: Budget::unlimited(),
        config: &config,
        total: Work::default(),
    };
    f(&mut auto)
}

fn goal(o: usize, inst: &Instance) -> Action {
    Action {
        object: o,
        to: inst.objects()[o].goal,
        kind: ActionKind::Goal,
    }
}

fn buffer(o: usize, (x, y): (f64, f64)) -> Action {
    Action {
        object: o,
        to: Pose::new(x, y, 0.0),
        kind: ActionKind::Buffer,
    }
}

#[test]
fn a_needless_buffer_visit_goes_and_a_needed_one_stays() {
    let s = slots();
    // One disc, slot 0 -> slot 1, detoured through slot 4: the detour goes.
    let one = on_slots(&[(0, 1)]);
    let detour = vec![buffer(0, s[4]), goal(0, &one)];
    let out = with_auto(&one, |a| remove_buffer_visits(a, &detour)).unwrap();
    assert_eq!(out, vec![goal(0, &one)]);
    // The 3-cycle's optimal plan needs its one buffer visit: nothing to remove.
    let c = cycle3();
    let optimal = vec![buffer(0, s[4]), goal(2, &c), goal(1, &c), goal(0, &c)];
    assert!(validate(&c, &optimal).is_ok());
    assert_eq!(with_auto(&c, |a| remove_buffer_visits(a, &optimal)), None);
    // Two visits where one suffices: polishing leaves a valid plan of the optimal length.
    let twice = vec![
        buffer(0, s[4]),
        buffer(1, s[5]),
        goal(2, &c),
        goal(1, &c),
        goal(0, &c),
    ];
    assert!(validate(&c, &twice).is_ok());
    let p = with_auto(&c, |a| polished(a, twice.clone()));
    assert_eq!(p.len(), 4, "{p:?}");
    assert!(validate(&c, &p).is_ok());
}

#[test]
fn a_buffer_visit_becomes_a_direct_move_when_staying_put_would_collide() {
    // Disc 0 must leave slot 1 before disc 1 lands there; going straight from its buffer
    // to its goal (slot 2) early would be fine, staying put would not.
    let inst = on_slots(&[(1, 2), (0, 1)]);
    let s = slots();
    let plan = vec![buffer(0, s[4]), goal(1, &inst), goal(0, &inst)];
    assert!(validate(&inst, &plan).is_ok());
    let out = with_auto(&inst, |a| remove_buffer_visits(a, &plan)).unwrap();
    assert_eq!(out, vec![goal(0, &inst), goal(1, &inst)]);
    assert!(validate(&inst, &out).is_ok());
}

#[test]
fn the_trace_decreases_ends_at_the_plan_and_starts_at_the_first_plan() {
    let inst = two_cycles();
    for seed in 0..4 {
        let full = solve_with(&inst, "auto", seed, &Budget::unlimited());
        let plan = full.plan.expect("solved");
        let trace = &plan.stats.improvements;
        assert!(!trace.is_empty());
        assert!(
            trace
                .windows(2)
                .all(|w| w[1].actions < w[0].actions && w[1].time_s >= w[0].time_s)
        );
        assert_eq!(trace.last().unwrap().actions, plan.actions.len());
        assert_eq!(
            plan.stats.proven_optimal,
            plan.stats.actions == plan.stats.lower_bound
        );
        let first = solve_with(&inst, "auto", seed, &Budget::unlimited().with_first_plan_only());
        let first = first.plan.expect("solved");
        assert_eq!(first.stats.improvements.len(), 1);
        assert_eq!(first.actions.len(), trace[0].actions, "seed {seed}");
        assert!(plan.actions.len() <= first.actions.len());
    }
}

#[test]
fn the_tiny_optimum_is_reached_and_proven() {
    let out = solve_with(&cycle3(), "auto", 3, &Budget::unlimited());
    let st = out.plan.unwrap().stats;
    assert_eq!((st.actions, st.lower_bound), (4, 4));
    assert!(st.proven_optimal && st.gap() == 0.0);
}

#[test]
fn same_seed_and_expansion_budget_same_plan() {
    let inst = two_cycles();
    for budget in [Budget::unlimited(), Budget::unlimited().with_max_expansions(40)] {
        let a = solve_with(&inst, "auto", 5, &budget);
        let b = solve_with(&inst, "auto", 5, &budget);
        assert_eq!(a.status, b.status);
        assert_eq!(a.plan.map(|p| p.actions), b.plan.map(|p| p.actions));
        assert_eq!(a.stats.expansions, b.stats.expansions);
    }
}

#[test]
fn every_limit_ends_auto_with_its_status() {
    let inst = two_cycles();
    let none = solve_with(&inst, "auto", 0, &Budget::unlimited().with_max_expansions(0));
    assert_eq!(none.status, Status::ExpansionLimit);
    let out = solve_with(
        &inst,
        "auto",
        0,
        &Budget::with_time_limit(std::time::Duration::ZERO),
    );
    assert_eq!(out.status, Status::TimeLimit);
    // The user's expansion cap holds over all attempts together.
    for cap in [1, 3, 10, 30] {
        let out = solve_with(&inst, "auto", 0, &Budget::unlimited().with_max_expansions(cap));
        assert!(out.stats.expansions <= cap, "{cap}: {:?}", out.stats);
    }
    // A tree node cap of 1 leaves no member able to start: the run ends, not loops.
    let out = solve_with(&inst, "auto", 0, &Budget::unlimited().with_max_nodes(1));
    assert_ne!(out.status, Status::Solved);
}

#[test]
fn an_infeasible_instance_ends_without_a_plan() {
    let out = solve_with(
        &packed(),
        "auto",
        0,
        &Budget::unlimited().with_max_expansions(20_000),
    );
    assert_ne!(out.status, Status::Solved);
    assert!(out.plan.is_none());
}

#[test]
fn the_portfolio_follows_the_facts() {
    let base = PlannerConfig::auto();
    let names = |f: Facts| members(&f, &base).iter().map(Member::label).collect::<Vec<_>>();
    let sparse = Facts {
        objects: 100,
        density: 0.3,
        largest_component: 3,
    };
    assert_eq!(
        names(sparse),
        [
            "TBM-SP-BST+near+repair",
            "RBM-SP-BST-PP+near+repair",
            "RBM-SP-BST+near+repair"
        ]
    );
    let dense = Facts {
        density: 0.5,
        ..sparse
    };
    assert_eq!(
        names(dense),
        ["RBM-SP-BST-PP+near+repair", "RBM-SP-BST+near+repair"]
    );
    let dense_small = Facts {
        objects: 6,
        density: 0.6,
        ..sparse
    };
    assert_eq!(
        names(dense_small),
        ["RBM-SP-BST-PP+near+repair", "RBM-SP-BST+near+repair", "fallback"]
    );
    let big_component = Facts {
        largest_component: 50,
        ..dense
    };
    assert_eq!(names(big_component).last().unwrap(), "TBM-SP-BST+near+repair");
    // The improvers always include TBM, once.
    for f in [sparse, dense, dense_small, big_component] {
        let m = improvers(&members(&f, &base), &base);
        let tbm = m.iter().filter(|m| m.label().starts_with("TBM")).count();
        assert_eq!(tbm, 1);
    }
}

/// Two 3-cycles side by side in a roomy workspace: optimum 8 actions (two buffers).
fn two_cycles() -> Instance {
    let ws = Workspace {
        width: 16.0,
        height: 8.0,
    };
    let mut objs = Vec::new();
    for (k, x0) in [1.5, 9.5].into_iter().enumerate() {
        let xs = [x0, x0 + 2.2, x0 + 4.4];
        for i in 0..3 {
            objs.push(disc((3 * k + i) as u64, (xs[i], 2.0), (xs[(i + 1) % 3], 2.0)));
        }
    }
    Instance::new(None, ws, objs).unwrap()
}
