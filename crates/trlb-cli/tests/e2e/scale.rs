//! Scale (issue 18): a 20,000-object instance planned by the default planner, its plan checked
//! again by the independent validator, and the statistics consistent. A smoke test with a
//! generous limit (the speed figures are `trlb bench` sweeps in docs/RESULTS.md).

use std::time::Duration;

use trlb::generate::{GeneratorSpec, generate};
use trlb::{Budget, PlannerConfig, Status, solve, validate};

#[test]
fn twenty_thousand_discs_are_planned_and_the_plan_checks() {
    let spec: GeneratorSpec = "discs:n=20000:density=0.3".parse().unwrap();
    let inst = generate(&spec.with_seed(1)).unwrap();
    let config: PlannerConfig = trlb::DEFAULT_PLANNER.parse().unwrap();
    let out = solve(
        &inst,
        &config,
        0,
        &Budget::with_time_limit(Duration::from_secs(120)),
    )
    .unwrap();
    assert_eq!(out.status, Status::Solved, "{:?}", out.stats);
    let plan = out.plan.expect("solved");
    let summary = validate(&inst, &plan.actions).expect("the returned plan is valid");
    let st = &plan.stats;
    assert_eq!((summary.actions, summary.buffers), (st.actions, st.buffers));
    assert!(st.lower_bound <= st.actions && st.lower_bound >= inst.len() - 1000);
    // Density 0.3: the plan stays within 5 % of the lower bound.
    assert!(
        st.actions as f64 <= 1.05 * st.lower_bound as f64,
        "{} actions, lower bound {}",
        st.actions,
        st.lower_bound
    );
    assert!(st.components_exact <= st.components && st.components > 0);
}
