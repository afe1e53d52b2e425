//! Minimum feedback vertex sets and the action lower bound: the unit-weight case of the
//! kernel (`kernel`, shared with the weighted sets).

use super::Digraph;
use super::kernel::{DENSE_LIMIT, Effort, Unit, per_component};
use crate::budget::Budget;

/// A feedback vertex set: removing `vertices` leaves the graph acyclic.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FeedbackVertexSet {
    /// The vertices of the set, sorted.
    pub vertices: Vec<usize>,
    /// True when `vertices` is proven minimum.
    pub exact: bool,
    /// A proven lower bound on the minimum size (`== vertices.len()` when `exact`).
    pub lower_bound: usize,
}

/// A lower bound on the number of actions of any rearrangement with the dependency graph `g`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LowerBound {
    /// The bound: objects off target plus (a lower bound on) the minimum feedback vertex set.
    pub value: usize,
    /// True when the feedback vertex set part is exact (the bound is the TORO-E optimum).
    pub exact: bool,
}

/// Branch-and-bound nodes per strongly connected component before giving up on exactness.
pub(crate) const DEFAULT_FVS_NODES: u64 = 1_000_000;

/// Minimum feedback vertex set of `g`, solved per strongly connected component by the
/// kernel with unit weights.
///
/// Each component is reduced (vertices of in- or out-degree 0 dropped, self-loops forced into
/// the set, vertices of in- or out-degree 1 bypassed), split again into components and solved by
/// branch and bound: a vertex of maximum `in * out` degree is either deleted or kept (bypassed:
/// its in-neighbours get edges to its out-neighbours), with a greedy upper bound and a packing of
/// vertex-disjoint cycles as lower bound at every node. When the budget or the internal node
/// budget runs out, the best set found is returned with `exact = false` and `lower_bound` from
/// the cycle packing.
///
/// ```
/// use trlb::{Budget, graph::{Digraph, minimum_feedback_vertex_set}};
/// // Two 2-cycles sharing vertex 0: deleting 0 breaks both.
/// let g = Digraph::from_edges(3, &[(0, 1), (1, 0), (0, 2), (2, 0)]);
/// let f = minimum_feedback_vertex_set(&g, &Budget::unlimited());
/// assert_eq!(f.vertices, vec![0]);
/// assert!(f.exact && f.lower_bound == 1);
/// ```
pub fn minimum_feedback_vertex_set(g: &Digraph, budget: &Budget) -> FeedbackVertexSet {
    feedback_vertex_set_with_limit(g, budget, DEFAULT_FVS_NODES)
}

/// [`minimum_feedback_vertex_set`] with an explicit node budget per component.
pub(crate) fn feedback_vertex_set_with_limit(
    g: &Digraph,
    budget: &Budget,
    node_limit: u64,
) -> FeedbackVertexSet {
    unit(g, budget, node_limit, None)
}

/// The lower bound's and TBM's branch and bound on large components run only when the greedy
/// set is at most this many vertices above the component's cycle packing. Measured on every component of the
/// shared pairs at density 0.4 and 0.5 (n = 60..100) and generated discs at density 0.5
/// (n = 150..500): all with a difference of 5 or less were solved within 800 nodes, none of 7
/// or more within the bound's share of a 10 s limit. An aborted search leaves the bound at the
/// packing, so that share was spent for nothing; the plan's search starts sooner instead.
const BRANCH_MAX_GAP: usize = 6;

/// [`feedback_vertex_set_with_limit`], but a component whose greedy set is more than
/// [`BRANCH_MAX_GAP`] above its cycle packing keeps the greedy set (not exact), without
/// branch and bound: TBM's sets on large components.
pub(crate) fn feedback_vertex_set_near_greedy(
    g: &Digraph,
    budget: &Budget,
    node_limit: u64,
) -> FeedbackVertexSet {
    unit(g, budget, node_limit, Some(BRANCH_MAX_GAP))
}

/// Solves `g` component by component with unit weights; branch and bound only where the
/// greedy set exceeds the cycle packing by at most `max_gap` (else the packing is the
/// component's bound).
fn unit(g: &Digraph, budget: &Budget, nodes: u64, max_gap: Option<usize>) -> FeedbackVertexSet {
    let effort = Effort {
        nodes,
        max_gap,
        branch_max_vertices: DENSE_LIMIT,
        bound_unbranched: true,
    };
    let found = per_component(g, &Unit, budget, effort);
    FeedbackVertexSet {
        lower_bound: found.lower,
        vertices: found.vertices,
        exact: found.exact,
    }
}

/// Lower bound on the number of actions: every vertex (object off its target) needs one action
/// and every vertex of a minimum feedback vertex set a second one (through a buffer). A
/// component whose greedy set exceeds its packing of disjoint cycles by more than
/// `BRANCH_MAX_GAP` (6) vertices contributes the packing, without branch and bound.
///
/// ```
/// use trlb::{Budget, graph::{Digraph, action_lower_bound}};
/// let g = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
/// let lb = action_lower_bound(&g, &Budget::unlimited());
/// assert_eq!((lb.value, lb.exact), (3, true));
/// ```
pub fn action_lower_bound(g: &Digraph, budget: &Budget) -> LowerBound {
    let f = unit(g, budget, DEFAULT_FVS_NODES, Some(BRANCH_MAX_GAP));
    LowerBound {
        value: g.len() + if f.exact { f.vertices.len() } else { f.lower_bound },
        exact: f.exact,
    }
}
