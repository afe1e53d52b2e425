//! Minimum-*weight* feedback vertex sets (ours, for the `weighted` objective).
//!
//! In a primitive plan every object off its goal moves at least once and every object sent to
//! a buffer moves once more, so the weighted action count of a TBM-style plan is the weight of
//! the moving objects plus the weight of the set buffered: a minimum-weight feedback vertex set
//! makes it smallest. The search is the kernel's (`kernel.rs`, the one shared with the
//! unweighted sets) with `Weighted` weights: per strongly connected component a greedy set
//! (largest `in * out` degree per unit of weight, redundant vertices dropped heaviest first),
//! improved by branch and bound on components of at most [`WEIGHTED_EXACT_MAX_VERTICES`]
//! vertices within a node budget; the lower bound is a fractional packing of cycles (local
//! ratio: a cycle's lightest residual weight is charged to every vertex of the cycle), which
//! is what proves the set minimum when the search ends early. Equal weights give the sets of
//! [`super::minimum_feedback_vertex_set`].

use super::Digraph;
use super::kernel::{Effort, Weighted, per_component};
use crate::budget::Budget;

/// A feedback vertex set chosen by weight (see [`minimum_weight_feedback_vertex_set`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WeightedFeedbackVertexSet {
    /// The vertices of the set, sorted.
    pub vertices: Vec<usize>,
    /// The sum of their weights.
    pub weight: f64,
    /// True when `weight` is proven minimum.
    pub exact: bool,
    /// A proven lower bound on the minimum weight (`== weight` when `exact`).
    pub lower_bound: f64,
}

/// Why [`minimum_weight_feedback_vertex_set`] refused its weights.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WeightsError {
    /// Not one weight per vertex.
    #[error("{given} weights for a graph of {vertices} vertices")]
    Count {
        /// Weights given.
        given: usize,
        /// Vertices of the graph.
        vertices: usize,
    },
    /// A weight that is not positive and finite.
    #[error("vertex {vertex}: weight {weight} must be positive and finite")]
    NotPositive {
        /// The vertex.
        vertex: usize,
        /// Its weight.
        weight: f64,
    },
}

/// Components up to this size get the branch and bound (larger ones the greedy set and the
/// cycle-packing bound): a weighted node's packing deletes one vertex a cycle where the unit
/// one deletes the whole cycle, so it costs up to a cycle's length more.
pub const WEIGHTED_EXACT_MAX_VERTICES: usize = 64;
/// Branch-and-bound nodes per component of [`minimum_weight_feedback_vertex_set`].
pub(crate) const DEFAULT_WEIGHTED_FVS_NODES: u64 = 200_000;

/// A feedback vertex set of `g` of least total `weights` (one positive weight per vertex),
/// solved per strongly connected component; exact unless the budget or the internal node
/// budget runs out (then the best set found, with the cycle-packing lower bound).
///
/// ```
/// use trlb::{Budget, graph::{Digraph, minimum_weight_feedback_vertex_set}};
/// // A 2-cycle of a heavy (10) and a light (1) object: the light one breaks it.
/// let g = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
/// let f = minimum_weight_feedback_vertex_set(&g, &[10.0, 1.0], &Budget::unlimited()).unwrap();
/// assert_eq!((f.vertices, f.weight, f.exact), (vec![1], 1.0, true));
/// assert!(minimum_weight_feedback_vertex_set(&g, &[1.0, 0.0], &Budget::unlimited()).is_err());
/// ```
pub fn minimum_weight_feedback_vertex_set(
    g: &Digraph,
    weights: &[f64],
    budget: &Budget,
) -> Result<WeightedFeedbackVertexSet, WeightsError> {
    if weights.len() != g.len() {
        return Err(WeightsError::Count {
            given: weights.len(),
            vertices: g.len(),
        });
    }
    if let Some((vertex, &weight)) = weights
        .iter()
        .enumerate()
        .find(|(_, w)| !(w.is_finite() && **w > 0.0))
    {
        return Err(WeightsError::NotPositive { vertex, weight });
    }
    Ok(weighted_fvs_with_limit(
        g,
        weights,
        budget,
        DEFAULT_WEIGHTED_FVS_NODES,
    ))
}

/// [`minimum_weight_feedback_vertex_set`] on checked weights with an explicit node budget
/// per component: the kernel with `Weighted` weights, branch and bound on components of
/// at most [`WEIGHTED_EXACT_MAX_VERTICES`] vertices.
pub(crate) fn weighted_fvs_with_limit(
    g: &Digraph,
    weights: &[f64],
    budget: &Budget,
    node_limit: u64,
) -> WeightedFeedbackVertexSet {
    weighted(g, weights, budget, node_limit, true)
}

/// The set of [`weighted_fvs_with_limit`] (the same vertices) without the cycle packing on
/// components of more than [`WEIGHTED_EXACT_MAX_VERTICES`] vertices, where no branch and
/// bound runs: their bound is their lightest vertex, so the set is rarely `exact` there.
/// TBM's weighted sets (`@weighted`, `+small`), which use the vertices only: on a component
/// of 900 objects the packing took two thirds of the set's time.
pub(crate) fn weighted_fvs_set(
    g: &Digraph,
    weights: &[f64],
    budget: &Budget,
    node_limit: u64,
) -> WeightedFeedbackVertexSet {
    weighted(g, weights, budget, node_limit, false)
}

/// The kernel with `Weighted` weights, branch and bound on components of at most
/// [`WEIGHTED_EXACT_MAX_VERTICES`] vertices, the larger ones bounded by their cycle packing
/// when `bound_unbranched`.
fn weighted(
    g: &Digraph,
    weights: &[f64],
    budget: &Budget,
    node_limit: u64,
    bound_unbranched: bool,
) -> WeightedFeedbackVertexSet {
    let effort = Effort {
        nodes: node_limit,
        max_gap: None,
        branch_max_vertices: WEIGHTED_EXACT_MAX_VERTICES,
        bound_unbranched,
    };
    let found = per_component(g, &Weighted::new(weights), budget, effort);
    let weight = found.vertices.iter().map(|&v| weights[v]).sum();
    WeightedFeedbackVertexSet {
        vertices: found.vertices,
        weight,
        exact: found.exact,
        lower_bound: if found.exact { weight } else { found.lower },
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::graph::kernel::{BitGraph, Weighted};
    use crate::graph::tests::{brute_min_weight as brute, is_fvs};
    use proptest::prelude::*;

    pub(crate) fn graph_and_weights(max_n: usize) -> impl Strategy<Value = (Digraph, Vec<f64>)> {
        (1..=max_n, 0.05f64..0.6).prop_flat_map(|(n, p)| {
            (
                proptest::collection::vec(proptest::bool::weighted(p), n * n),
                proptest::collection::vec(1u32..=10, n),
            )
                .prop_map(move |(bits, ws)| {
                    let edges: Vec<(usize, usize)> =
                        (0..n * n).filter(|&k| bits[k]).map(|k| (k / n, k % n)).collect();
                    (
                        Digraph::from_edges(n, &edges),
                        ws.into_iter().map(f64::from).collect(),
                    )
                })
        })
    }

    proptest! {
        #[test]
        fn exact_weighted_fvs_matches_brute_force((g, w) in graph_and_weights(10)) {
            let f = minimum_weight_feedback_vertex_set(&g, &w, &Budget::unlimited()).unwrap();
            prop_assert!(is_fvs(&g, &f.vertices));
            prop_assert!(f.exact);
            let best = brute(&g, &w);
            prop_assert!((f.weight - best).abs() < 1e-9, "{} vs {}", f.weight, best);
            prop_assert_eq!(f.lower_bound, f.weight);
        }

        #[test]
        fn greedy_and_bound_bracket_the_minimum((g, w) in graph_and_weights(10)) {
            let best = brute(&g, &w);
            let set = BitGraph::from_digraph(&g).greedy(&Weighted::new(&w), &Budget::unlimited());
            prop_assert!(is_fvs(&g, &set));
            prop_assert!(set.iter().map(|&v| w[v]).sum::<f64>() >= best - 1e-9);
            // A tiny node budget: still a valid set with a valid bound.
            let f = weighted_fvs_with_limit(&g, &w, &Budget::unlimited(), 1);
            prop_assert!(is_fvs(&g, &f.vertices));
            prop_assert!(f.lower_bound <= best + 1e-9 && best <= f.weight + 1e-9);
            let packed = BitGraph::from_digraph(&g).packing_lower_bound(&Weighted::new(&w), &Budget::unlimited());
            prop_assert!(packed <= best + 1e-9);
        }
    }

    /// Graphs of 65 to 110 vertices with two to three edges a vertex: large components, where
    /// the set alone skips the cycle packing.
    fn large_graph_and_weights() -> impl Strategy<Value = (Digraph, Vec<f64>)> {
        (65usize..=110).prop_flat_map(|n| {
            (
                proptest::collection::vec((0..n, 0..n), 2 * n..3 * n),
                proptest::collection::vec(1u32..=10, n),
            )
                .prop_map(move |(pairs, ws)| {
                    let edges: Vec<(usize, usize)> = pairs.into_iter().filter(|(i, j)| i != j).collect();
                    (
                        Digraph::from_edges(n, &edges),
                        ws.into_iter().map(f64::from).collect(),
                    )
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

        /// TBM's weighted sets skip the packing on unbranched components: the same vertices,
        /// a bound that is still valid (at most the full one).
        #[test]
        fn the_set_alone_is_the_same_set((g, w) in large_graph_and_weights()) {
            let full = weighted_fvs_with_limit(&g, &w, &Budget::unlimited(), 100);
            let set = weighted_fvs_set(&g, &w, &Budget::unlimited(), 100);
            prop_assert_eq!(&set.vertices, &full.vertices);
            prop_assert!(is_fvs(&g, &set.vertices));
            prop_assert!(set.lower_bound <= full.lower_bound + 1e-9);
            prop_assert!(!set.exact || full.exact);
        }
    }

    #[test]
    fn unit_weights_give_a_minimum_feedback_vertex_set() {
        // Two 2-cycles through 0 and a 3-cycle 3 -> 4 -> 5 -> 3.
        let g = Digraph::from_edges(6, &[(0, 1), (1, 0), (0, 2), (2, 0), (3, 4), (4, 5), (5, 3)]);
        let f = minimum_weight_feedback_vertex_set(&g, &[1.0; 6], &Budget::unlimited()).unwrap();
        assert_eq!(f.vertices.len(), 2);
        assert!(f.vertices.contains(&0) && f.exact);
        // Vertex 0 heavier than 1 and 2 together: both light ones go instead.
        let w = [5.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        let f = minimum_weight_feedback_vertex_set(&g, &w, &Budget::unlimited()).unwrap();
        assert_eq!(f.weight, 3.0);
        assert!(f.vertices.starts_with(&[1, 2]));
    }

    #[test]
    fn bad_weights_are_refused_by_vertex() {
        let g = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
        let e = minimum_weight_feedback_vertex_set(&g, &[1.0, f64::NAN], &Budget::unlimited());
        assert_eq!(
            e.unwrap_err().to_string(),
            "vertex 1: weight NaN must be positive and finite"
        );
        let e = minimum_weight_feedback_vertex_set(&g, &[1.0], &Budget::unlimited());
        assert!(matches!(
            e,
            Err(WeightsError::Count {
                given: 1,
                vertices: 2
            })
        ));
    }

    #[test]
    fn large_components_get_the_greedy_set_and_the_packing_bound() {
        // A bidirected ring of 100 vertices, vertex 7 light: every other vertex suffices, the
        // odd ones (with 7) weigh 99, and the 50 disjoint 2-cycles charged by local ratio
        // prove it without branch and bound (beyond 64 vertices there is none).
        let n = 100;
        let edges: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| [(i, (i + 1) % n), ((i + 1) % n, i)])
            .collect();
        let g = Digraph::from_edges(n, &edges);
        let mut w = vec![2.0; n];
        w[7] = 1.0;
        let f = minimum_weight_feedback_vertex_set(&g, &w, &Budget::unlimited()).unwrap();
        assert!(is_fvs(&g, &f.vertices) && f.exact);
        assert_eq!((f.weight, f.lower_bound), (99.0, 99.0));
        assert!(f.vertices.iter().all(|v| v % 2 == 1));
    }
}
