//! Dependency graphs: who blocks whom between a current and a target arrangement, its strongly
//! connected components, minimum feedback vertex sets and the lower bound on actions (with
//! its one proven tightening in `parking`); minimum-weight feedback vertex sets for the
//! `weighted` objective (`weighted`), both by the one kernel generic over weights (`kernel`);
//! exact ones of graphs of at most 16 vertices as bit masks for the discrete search's
//! heuristic (`small`).

mod digraph;
mod fvs;
mod kernel;
mod parking;
mod scc;
mod small;
#[cfg(test)]
pub(crate) mod tests;
mod weighted;

pub use digraph::Digraph;
pub use fvs::{FeedbackVertexSet, LowerBound, action_lower_bound, minimum_feedback_vertex_set};
pub(crate) use fvs::{feedback_vertex_set_near_greedy, feedback_vertex_set_with_limit};
pub(crate) use kernel::acyclic_without;
pub(crate) use parking::tightened;
pub use scc::{is_monotone, strongly_connected_components};
pub(crate) use small::small_mfvs_size;
pub(crate) use weighted::{weighted_fvs_set, weighted_fvs_with_limit};

/// The share of the time left that a lower bound (the action bound of `solve`, the weighted
/// one of `auto@weighted`) may take; without a deadline it is bounded by its own effort cap
/// only, so it does not depend on the machine's speed.
pub(crate) const BOUND_TIME_SHARE: f64 = 0.125;
pub use weighted::{
    WEIGHTED_EXACT_MAX_VERTICES, WeightedFeedbackVertexSet, WeightsError, minimum_weight_feedback_vertex_set,
};
