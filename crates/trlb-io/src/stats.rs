//! The statistics of a planning run in file form: the one mapping of [`trlb::Stats`] to keys,
//! used by plan files (`stats`), `trlb bench` records and the Python `SolveResult.stats` dict.

use serde::{Deserialize, Serialize};
use trlb::Stats;

/// The `stats` object of a `trlb-plan/1` file: every field of [`trlb::Stats`] but the
/// process's peak memory (see `plan_to_json` for why), keys in this order.
///
/// `actions`, `buffers` and `running_buffer` describe a plan: plan files always have them;
/// a `trlb bench` record of a run without a plan has `null`. Reading is lenient like the
/// bench reader always was: the counters default to 0 when missing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanStats {
    /// Planner name in the paper's notation.
    pub planner: String,
    /// Planner seed.
    pub seed: u64,
    /// Wall seconds of planning (`null` when not finite).
    #[serde(deserialize_with = "f64_or_nan")]
    pub time_s: f64,
    /// Actions of the plan.
    pub actions: Option<usize>,
    /// Buffer actions of the plan.
    pub buffers: Option<usize>,
    /// Narrow-phase collision tests.
    #[serde(default)]
    pub collision_checks: u64,
    /// Lower bound on actions.
    #[serde(default)]
    pub lower_bound: usize,
    /// Whether the lower bound is the exact value of its formula.
    #[serde(default)]
    pub lower_bound_exact: bool,
    /// Running buffer of the plan.
    pub running_buffer: Option<usize>,
    /// Search-tree nodes.
    #[serde(default)]
    pub tree_nodes: usize,
    /// Local-planner calls.
    #[serde(default)]
    pub expansions: u64,
    /// Strongly connected components the primitive planner solved (summed over its calls).
    #[serde(default)]
    pub components: usize,
    /// Of those, the ones solved exactly.
    #[serde(default)]
    pub components_exact: usize,
    /// The certificate's gap, `(actions - lower_bound) / lower_bound`; `null` without a plan.
    #[serde(default)]
    pub gap: Option<f64>,
    /// Whether the plan has as many actions as the lower bound (no plan has fewer).
    #[serde(default)]
    pub proven_optimal: bool,
    /// `optimal`, and `auto` when its optimal-search step proved it (absent otherwise): no
    /// plan over the candidate poses of `candidate_level` has fewer actions
    /// ([`trlb::Stats::optimal_among_candidates`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub optimal_among_candidates: bool,
    /// `optimal` (and `auto` with the claim above): the refinement level the candidate
    /// claims are about.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub candidate_level: Option<usize>,
    /// `optimal` (and `auto` with the claim above): no plan over that level's candidate
    /// poses has fewer actions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub candidate_lower_bound: Option<usize>,
    /// End-effector travel of the plan (length units, docs/formats.md "Execution figures");
    /// `null` without a plan or in files written before it was recorded.
    #[serde(default)]
    pub travel: Option<f64>,
    /// Execution time of the plan, seconds (same definition); `null` when the robot's speed
    /// is not known (an instance without a unit and without a speed given: no time is
    /// invented), without a plan, or in files written before it was recorded.
    #[serde(default)]
    pub execution_time_s: Option<f64>,
    /// Sum of the moved objects' weights over the plan's actions.
    #[serde(default)]
    pub weighted_actions: Option<f64>,
    /// Every plan that became the run's best, first to last (the anytime curve).
    #[serde(default)]
    pub improvements: Vec<ImprovementStat>,
    /// The makespan over the robot's arms, seconds (absent for one arm without `@makespan`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makespan_s: Option<f64>,
    /// Handoffs the schedule inserted (absent when 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub handoffs: usize,
    /// The scheduler of the plan's schedule (`list`; absent without a schedule).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scheduler: Option<String>,
    /// The same plan's makespan under the naive baseline (`naive`), seconds (absent without
    /// a schedule, or when that baseline cannot schedule the plan).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub naive_makespan_s: Option<f64>,
    /// The same under the `naive-parallel` baseline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub naive_parallel_makespan_s: Option<f64>,
}

/// One entry of the improvement trace: `{"time_s":..., "actions":..., "by":"..."}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImprovementStat {
    /// Seconds since the run began.
    #[serde(deserialize_with = "f64_or_nan")]
    pub time_s: f64,
    /// Actions of the plan.
    pub actions: usize,
    /// The method that found it.
    pub by: String,
}

/// [`PlanStats`] and the process's peak resident set size when the run ended
/// ([`trlb::Stats::peak_rss_bytes`], `null` where not reported or in bench lines written
/// before it was recorded): the measurements of `trlb bench` records and the Python stats
/// dict, keys in this order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    /// The plan file's statistics.
    #[serde(flatten)]
    pub plan: PlanStats,
    /// Peak resident set size of the whole process, bytes.
    #[serde(default)]
    pub peak_rss_bytes: Option<u64>,
}

impl From<&Stats> for PlanStats {
    fn from(s: &Stats) -> PlanStats {
        PlanStats {
            planner: s.planner.clone(),
            seed: s.seed,
            time_s: s.time_s,
            actions: Some(s.actions),
            buffers: Some(s.buffers),
            collision_checks: s.collision_checks,
            lower_bound: s.lower_bound,
            lower_bound_exact: s.lower_bound_exact,
            running_buffer: Some(s.running_buffer),
            tree_nodes: s.tree_nodes,
            expansions: s.expansions,
            components: s.components,
            components_exact: s.components_exact,
            gap: Some(s.gap()).filter(|g| g.is_finite()),
            proven_optimal: s.proven_optimal,
            optimal_among_candidates: s.optimal_among_candidates,
            candidate_level: s.candidate_level,
            candidate_lower_bound: s.candidate_lower_bound,
            travel: Some(s.travel),
            execution_time_s: s.execution_time_s,
            weighted_actions: Some(s.weighted_actions),
            improvements: s
                .improvements
                .iter()
                .map(|i| ImprovementStat {
                    time_s: i.time_s,
                    actions: i.actions,
                    by: i.by.clone(),
                })
                .collect(),
            makespan_s: s.makespan_s,
            handoffs: s.handoffs,
            scheduler: s.scheduler.clone(),
            naive_makespan_s: s.naive_makespan_s,
            naive_parallel_makespan_s: s.naive_parallel_makespan_s,
        }
    }
}

/// For `skip_serializing_if`: a zero count is left out.
fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl PlanStats {
    /// These statistics for a run that returned no plan: no `actions`, `buffers` or
    /// `running_buffer`.
    pub fn without_plan(self) -> PlanStats {
        PlanStats {
            actions: None,
            buffers: None,
            running_buffer: None,
            gap: None,
            proven_optimal: false,
            optimal_among_candidates: false,
            candidate_level: None,
            candidate_lower_bound: None,
            travel: None,
            execution_time_s: None,
            weighted_actions: None,
            improvements: Vec::new(),
            makespan_s: None,
            handoffs: 0,
            scheduler: None,
            naive_makespan_s: None,
            naive_parallel_makespan_s: None,
            ..self
        }
    }
}

impl From<&Stats> for RunStats {
    fn from(s: &Stats) -> RunStats {
        RunStats {
            plan: PlanStats::from(s),
            peak_rss_bytes: s.peak_rss_bytes,
        }
    }
}

impl From<&trlb::Outcome> for RunStats {
    /// The statistics of a run's outcome: without a plan, [`PlanStats::without_plan`] (no
    /// actions, gap or execution figures: `null`, not zeros). The one mapping for bench
    /// records and the Python stats dict.
    fn from(out: &trlb::Outcome) -> RunStats {
        let mut stats = RunStats::from(&out.stats);
        if out.plan.is_none() {
            stats.plan = stats.plan.without_plan();
        }
        stats
    }
}

impl RunStats {
    /// The JSON object text, keys in field order (one line).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("statistics serialise")
    }
}

/// Reads a number or `null` as an `f64` (`null` is NaN): serde_json writes a non-finite
/// `f64` as `null`, since JSON has no NaN. For `#[serde(deserialize_with)]`.
pub(crate) fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats() -> Stats {
        Stats {
            planner: "RBM-SP-BST".into(),
            seed: 3,
            time_s: 0.125,
            actions: 7,
            buffers: 2,
            collision_checks: 99,
            lower_bound: 6,
            lower_bound_exact: true,
            running_buffer: 1,
            tree_nodes: 4,
            expansions: 5,
            components: 3,
            components_exact: 2,
            peak_rss_bytes: Some(1 << 20),
            proven_optimal: false,
            optimal_among_candidates: false,
            candidate_level: None,
            candidate_lower_bound: None,
            travel: 12.5,
            execution_time_s: Some(39.0),
            weighted_actions: 7.0,
            improvements: vec![trlb::Improvement {
                time_s: 0.125,
                actions: 7,
                by: "RBM-SP-BST".into(),
            }],
            makespan_s: None,
            handoffs: 0,
            scheduler: None,
            naive_makespan_s: None,
            naive_parallel_makespan_s: None,
        }
    }

    #[test]
    fn keys_come_in_the_documented_order_and_read_back() {
        let r = RunStats::from(&stats());
        assert_eq!(
            r.to_json(),
            "{\"planner\":\"RBM-SP-BST\",\"seed\":3,\"time_s\":0.125,\"actions\":7,\"buffers\":2,\
             \"collision_checks\":99,\"lower_bound\":6,\"lower_bound_exact\":true,\"running_buffer\":1,\
             \"tree_nodes\":4,\"expansions\":5,\"components\":3,\"components_exact\":2,\
             \"gap\":0.16666666666666666,\"proven_optimal\":false,\
             \"travel\":12.5,\"execution_time_s\":39.0,\"weighted_actions\":7.0,\
             \"improvements\":[{\"time_s\":0.125,\"actions\":7,\"by\":\"RBM-SP-BST\"}],\"peak_rss_bytes\":1048576}"
        );
        assert_eq!(serde_json::from_str::<RunStats>(&r.to_json()).unwrap(), r);
    }

    #[test]
    fn missing_counters_default_and_null_time_is_nan() {
        let r: RunStats = serde_json::from_str(r#"{"planner":"OS","seed":0,"time_s":null}"#).unwrap();
        assert!(r.plan.time_s.is_nan());
        assert_eq!(
            (r.plan.actions, r.plan.collision_checks, r.peak_rss_bytes),
            (None, 0, None)
        );
        assert!(serde_json::from_str::<RunStats>(r#"{"seed":0,"time_s":1}"#).is_err());
    }
}
