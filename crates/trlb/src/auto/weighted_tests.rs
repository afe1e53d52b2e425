//! The `weighted` objective changes the plan where it should, and only there.

use crate::budget::Budget;
use crate::fixtures::solve_with;
use crate::model::{Instance, ObjectSpec, Pose, Shape, Workspace};
use crate::plan::{ActionKind, Plan};

fn disc(id: u64, radius: f64, start: (f64, f64), goal: (f64, f64), weight: f64) -> ObjectSpec {
    ObjectSpec {
        id,
        shape: Shape::Disc { radius },
        start: Pose::new(start.0, start.1, 0.0),
        goal: Pose::new(goal.0, goal.1, 0.0),
        weight,
    }
}

fn instance(objects: Vec<ObjectSpec>) -> Instance {
    let ws = Workspace {
        width: 10.0,
        height: 6.0,
    };
    Instance::new(None, ws, objects).unwrap()
}

/// Two unit discs swapping places (a 2-cycle): object 0 weighs `heavy`, object 1 weighs 1.
fn swap(heavy: f64) -> Instance {
    instance(vec![
        disc(0, 1.0, (3.0, 3.0), (7.0, 3.0), heavy),
        disc(1, 1.0, (7.0, 3.0), (3.0, 3.0), 1.0),
    ])
}

/// A heavy disc (0, weight 10) in two 2-cycles with light ones (1 and 2, weight 1): moving
/// the heavy one twice takes 4 actions (weight 22), the two light ones twice 5 (weight 14).
fn star() -> Instance {
    instance(vec![
        disc(0, 1.2, (5.0, 1.5), (5.0, 4.5), 10.0),
        disc(1, 0.5, (3.5, 4.5), (4.2, 1.8), 1.0),
        disc(2, 0.5, (6.5, 4.5), (5.8, 1.8), 1.0),
    ])
}

fn plan(inst: &Instance, planner: &str, seed: u64) -> Plan {
    let out = solve_with(inst, planner, seed, &Budget::unlimited().with_max_expansions(400));
    out.plan.unwrap_or_else(|| panic!("{planner}: no plan"))
}

fn buffered(p: &Plan) -> Vec<usize> {
    p.actions
        .iter()
        .filter(|a| a.kind == ActionKind::Buffer)
        .map(|a| a.object)
        .collect()
}

#[test]
fn a_swap_sends_the_light_object_to_the_buffer() {
    let inst = swap(10.0);
    for seed in 0..4 {
        for planner in ["auto@weighted", "TBM-SP-BST@weighted"] {
            let p = plan(&inst, planner, seed);
            assert_eq!(buffered(&p), vec![1], "{planner} seed {seed}");
            assert_eq!(
                (p.actions.len(), p.stats.weighted_actions),
                (3, 12.0),
                "{planner}"
            );
        }
    }
    // With the weights exchanged the other object waits: that plan costs 21 here.
    let exchanged = instance(vec![
        disc(0, 1.0, (3.0, 3.0), (7.0, 3.0), 1.0),
        disc(1, 1.0, (7.0, 3.0), (3.0, 3.0), 10.0),
    ]);
    let p = plan(&exchanged, "auto@weighted", 0);
    assert_eq!(buffered(&p), vec![0]);
    assert_eq!(crate::execution::weighted_actions(&inst, &p.actions), 21.0);
}

#[test]
fn weighted_and_action_counts_choose_different_plans() {
    let inst = star();
    for seed in 0..3 {
        let a = plan(&inst, "auto", seed);
        assert_eq!(
            (a.actions.len(), a.stats.weighted_actions),
            (4, 22.0),
            "auto seed {seed}"
        );
        assert!(a.stats.proven_optimal);
        let w = plan(&inst, "auto@weighted", seed);
        assert_eq!(
            (w.actions.len(), w.stats.weighted_actions),
            (5, 14.0),
            "weighted seed {seed}"
        );
        let mut b = buffered(&w);
        b.sort_unstable();
        assert_eq!(b, vec![1, 2]);
    }
}

#[test]
fn weights_do_not_change_plans_of_the_default_objective() {
    // The same instances with unit weights and with the weights above: same plans.
    let unit = |inst: &Instance| {
        let objects = inst
            .objects()
            .iter()
            .map(|o| ObjectSpec {
                weight: 1.0,
                ..o.clone()
            })
            .collect();
        Instance::new(None, inst.workspace(), objects).unwrap()
    };
    for inst in [star(), swap(10.0), crate::fixtures::cycle3()] {
        for planner in ["auto", "RBM-SP-BST", "TBM-SP-BST"] {
            for seed in 0..2 {
                let weighted = plan(&inst, planner, seed);
                let plain = plan(&unit(&inst), planner, seed);
                assert_eq!(weighted.actions, plain.actions, "{planner} seed {seed}");
            }
        }
    }
}
