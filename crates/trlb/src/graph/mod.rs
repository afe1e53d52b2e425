//! Dependency graphs: who blocks whom between a current and a target arrangement, its strongly
//! connected components, minimum feedback vertex sets and the lower bound on actions.

mod digraph;
pub use digraph::Digraph;
