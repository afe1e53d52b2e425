//! The run's one limit check and the statuses it maps limits to.

use std::collections::HashSet;
use std::time::Duration;

use super::*;
use crate::budget::TREE_POSE_BUDGET;
use crate::model::{Instance, ObjectSpec, Pose, Shape, Workspace};
use crate::rng::rng_from_seed;

#[test]
fn statuses_parse_back_from_their_names() {
    for st in Status::ALL {
        assert_eq!(st.as_str().parse::<Status>(), Ok(st));
    }
    assert_eq!("Solved".parse::<Status>(), Err(UnknownStatus("Solved".into())));
}

fn instance(n: usize) -> Instance {
    let objs = (0..n)
        .map(|i| {
            let p = Pose::new(1.0 + 2.5 * i as f64, 1.0, 0.0);
            ObjectSpec {
                id: i as u64,
                shape: Shape::Disc { radius: 1.0 },
                start: p,
                goal: p,
                weight: 1.0,
            }
        })
        .collect();
    let ws = Workspace {
        width: 2.5 * n as f64,
        height: 2.0,
    };
    Instance::new(None, ws, objs).unwrap()
}

#[test]
fn each_limit_maps_to_its_status_and_names_are_distinct() {
    assert_eq!(Status::from(Limit::Time), Status::TimeLimit);
    assert_eq!(Status::from(Limit::Expansions), Status::ExpansionLimit);
    assert_eq!(Status::from(Limit::Nodes), Status::NodeLimit);
    assert_eq!(Status::from(Limit::Iterations), Status::AttemptsExhausted);
    let names: HashSet<&str> = Status::ALL.iter().map(Status::as_str).collect();
    let sentences: HashSet<&str> = Status::ALL.iter().map(Status::describe).collect();
    assert_eq!((names.len(), sentences.len()), (9, 9));
    assert_eq!(Status::from(Limit::Checks), Status::CheckLimit);
    assert_eq!(Status::from(Limit::States), Status::StateLimit);
    assert_eq!(Status::from(Limit::Cancelled), Status::Cancelled);
}

#[test]
fn run_limit_checks_the_work_done_against_the_instance_size() {
    let inst = instance(4);
    let budget = Budget::unlimited().with_max_expansions(10).with_max_iterations(2);
    let scene = Scene::new(&inst);
    let mut run = Run::new(&scene, &budget, rng_from_seed(0));
    assert_eq!(run.limit(), None);
    let meter = run.budget.meter().clone();
    meter.iteration();
    meter.iteration();
    assert_eq!(run.limit(), Some(Status::AttemptsExhausted));
    run.set_nodes(TREE_POSE_BUDGET / 4);
    assert_eq!(
        run.limit(),
        Some(Status::NodeLimit),
        "the pose budget of 4 objects"
    );
    (0..10).for_each(|_| run.expansion());
    assert_eq!(run.limit(), Some(Status::ExpansionLimit));
    run.budget = Budget::with_time_limit(Duration::ZERO);
    assert_eq!(run.limit(), Some(Status::TimeLimit));
    // Picks stay in range and follow the seed.
    let mut other = Run::new(&scene, &Budget::unlimited(), rng_from_seed(0));
    let a: Vec<usize> = (0..20).map(|_| run.pick(3)).collect();
    let b: Vec<usize> = (0..20).map(|_| other.pick(3)).collect();
    assert_eq!(a, b);
    assert!(a.iter().all(|&k| k < 3));
}

#[test]
fn a_phase_draws_on_as_the_run_would_and_counts_on_its_meter() {
    let inst = instance(4);
    let scene = Scene::new(&inst);
    let budget = Budget::unlimited().with_max_expansions(10);
    let mut run = Run::new(&scene, &budget, rng_from_seed(3));
    let mut alone = Run::new(&scene, &budget, rng_from_seed(3));
    let mut phase = run.phase(run.budget.child().with_max_expansions(2));
    phase.components = (2, 1);
    let drawn: Vec<usize> = (0..10).map(|_| phase.pick(1000)).collect();
    phase.expansion();
    phase.expansion();
    assert_eq!(phase.limit(), Some(Status::ExpansionLimit), "the phase's own cap");
    assert_eq!(run.limit(), None, "the run's cap is not reached");
    run.absorb(phase);
    // The run goes on from the phase's draws: the stream of a run without a phase.
    let after: Vec<usize> = (0..10).map(|_| run.pick(1000)).collect();
    let whole: Vec<usize> = (0..20).map(|_| alone.pick(1000)).collect();
    assert_eq!([drawn, after].concat(), whole);
    assert_eq!(run.components, (2, 1));
    assert_eq!(run.budget.spent().expansions, 2, "one meter");
}
