//! Dependency graphs: who blocks whom between a current and a target arrangement, its strongly
//! connected components, minimum feedback vertex sets and the lower bound on actions.

mod digraph;
mod fvs;
mod scc;
#[cfg(test)]
pub(crate) mod tests;

pub use digraph::Digraph;
#[cfg(test)]
pub(crate) use fvs::acyclic_without;
pub(crate) use fvs::feedback_vertex_set_with_limit;
pub use fvs::{FeedbackVertexSet, LowerBound, action_lower_bound, minimum_feedback_vertex_set};
pub use scc::{is_monotone, strongly_connected_components};
