//! Minimum-*weight* feedback vertex sets (ours, for the `weighted` objective).
//!
//! In a primitive plan every object off its goal moves at least once and every object sent to
//! a buffer moves once more, so the weighted action count of a TBM-style plan is the weight of
//! the moving objects plus the weight of the set buffered: a minimum-weight feedback vertex set
//! makes it smallest. Per strongly connected component: a greedy set (remove a vertex of largest
//! `in * out` degree per unit of weight, then drop redundant vertices heaviest first), improved
//! by branch and bound on components of at most [`WEIGHTED_EXACT_MAX_VERTICES`] vertices within
//! a node budget. The lower bound is a fractional packing of cycles (local ratio: a cycle's
//! lightest residual weight is charged to every vertex of the cycle), which is what proves
//! the set minimum when the search ends early.

use super::{Digraph, acyclic_without, strongly_connected_components};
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

/// Components up to this size get the branch and bound (bit masks of one word).
pub const WEIGHTED_EXACT_MAX_VERTICES: usize = 64;
/// Branch-and-bound nodes per component of [`minimum_weight_feedback_vertex_set`].
pub(crate) const DEFAULT_WEIGHTED_FVS_NODES: u64 = 200_000;
/// Relative slack of weight comparisons (sums of floats).
const EPS: f64 = 1e-9;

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
/// per component.
pub(crate) fn weighted_fvs_with_limit(
    g: &Digraph,
    weights: &[f64],
    budget: &Budget,
    node_limit: u64,
) -> WeightedFeedbackVertexSet {
    let mut out = WeightedFeedbackVertexSet {
        exact: true,
        ..Default::default()
    };
    for comp in strongly_connected_components(g) {
        if comp.len() < 2 && !g.successors(comp[0]).contains(&comp[0]) {
            continue;
        }
        let local = g.induced(&comp);
        let w: Vec<f64> = comp.iter().map(|&v| weights[v]).collect();
        let (set, lower, exact) = component(&local, &w, budget, node_limit);
        out.exact &= exact;
        out.lower_bound += lower;
        out.vertices.extend(set.iter().map(|&v| comp[v]));
    }
    out.vertices.sort_unstable();
    out.weight = out.vertices.iter().map(|&v| weights[v]).sum();
    if out.exact {
        out.lower_bound = out.weight;
    }
    out
}

/// One strongly connected component (local labels): (set, lower bound, exact).
fn component(g: &Digraph, w: &[f64], budget: &Budget, node_limit: u64) -> (Vec<usize>, f64, bool) {
    let greedy = prune_heaviest_first(g, w, greedy(g, w));
    let greedy_weight: f64 = greedy.iter().map(|&v| w[v]).sum();
    if g.len() > WEIGHTED_EXACT_MAX_VERTICES {
        // A strongly connected graph of 2+ vertices has a cycle: its lightest vertex at least.
        let lightest = w.iter().copied().fold(f64::INFINITY, f64::min);
        let exact = greedy_weight <= lightest * (1.0 + EPS);
        return (greedy, if exact { greedy_weight } else { lightest }, exact);
    }
    let masks = Masks::of(g);
    let root_lower = masks.lower_bound(w);
    if greedy_weight <= root_lower * (1.0 + EPS) {
        return (greedy, greedy_weight, true);
    }
    let mut bnb = Search {
        w,
        nodes: 0,
        limit: node_limit,
        budget,
        aborted: false,
        best: greedy_weight,
        best_set: greedy,
    };
    bnb.node(masks, Vec::new(), 0.0);
    let exact = !bnb.aborted;
    let lower = if exact { bnb.best } else { root_lower };
    (bnb.best_set, lower, exact)
}

/// Greedy weighted set: peel vertices of in- or out-degree 0, then delete a vertex of largest
/// `in * out / weight`, until nothing is left. `O(V^2 + E)`.
fn greedy(g: &Digraph, w: &[f64]) -> Vec<usize> {
    let n = g.len();
    let pred = g.predecessors();
    let mut outd: Vec<usize> = (0..n).map(|v| g.successors(v).len()).collect();
    let mut ind: Vec<usize> = pred.iter().map(Vec::len).collect();
    let mut alive = vec![true; n];
    let mut set = Vec::new();
    let remove = |v: usize, alive: &mut [bool], ind: &mut [usize], outd: &mut [usize]| {
        alive[v] = false;
        for &s in g.successors(v) {
            ind[s] -= 1;
        }
        for &p in &pred[v] {
            outd[p] -= 1;
        }
    };
    loop {
        let mut peel: Vec<usize> = (0..n)
            .filter(|&v| alive[v] && (ind[v] == 0 || outd[v] == 0))
            .collect();
        while let Some(v) = peel.pop() {
            if !alive[v] {
                continue;
            }
            remove(v, &mut alive, &mut ind, &mut outd);
            let near = g.successors(v).iter().chain(&pred[v]);
            peel.extend(
                near.copied()
                    .filter(|&u| alive[u] && (ind[u] == 0 || outd[u] == 0)),
            );
        }
        let pick = (0..n)
            .filter(|&v| alive[v])
            .map(|v| ((ind[v] * outd[v]) as f64 / w[v], v))
            .fold(None, |b: Option<(f64, usize)>, c| match b {
                Some(b) if b.0 >= c.0 => Some(b),
                _ => Some(c),
            });
        match pick {
            Some((_, v)) => {
                set.push(v);
                remove(v, &mut alive, &mut ind, &mut outd);
            }
            None => return set,
        }
    }
}

/// Drops vertices of the feedback vertex set `set` that are not needed, heaviest first (the
/// heavy ones are worth the most to lose).
fn prune_heaviest_first(g: &Digraph, w: &[f64], mut set: Vec<usize>) -> Vec<usize> {
    set.sort_by(|&a, &b| w[b].total_cmp(&w[a]).then(a.cmp(&b)));
    let mut inset = vec![false; g.len()];
    for &v in &set {
        inset[v] = true;
    }
    set.retain(|&v| {
        inset[v] = false;
        let redundant = acyclic_without(g, &inset);
        inset[v] = !redundant;
        !redundant
    });
    set
}

/// The vertices of a mask.
fn ones(m: u64) -> impl Iterator<Item = usize> {
    super::fvs::word_ones(m, 0)
}

/// A graph of at most 64 vertices as bit masks (alive vertices, out- and in-neighbours).
#[derive(Clone)]
struct Masks {
    alive: u64,
    out: Vec<u64>,
    inn: Vec<u64>,
}

impl Masks {
    fn of(g: &Digraph) -> Masks {
        let n = g.len();
        let mut m = Masks {
            alive: if n == 64 { u64::MAX } else { (1u64 << n) - 1 },
            out: vec![0; n],
            inn: vec![0; n],
        };
        for (i, j) in g.edges() {
            m.out[i] |= 1 << j;
            m.inn[j] |= 1 << i;
        }
        m
    }

    fn remove(&mut self, v: usize) {
        self.alive &= !(1 << v);
        for u in ones(self.out[v]) {
            self.inn[u] &= !(1 << v);
        }
        for u in ones(self.inn[v]) {
            self.out[u] &= !(1 << v);
        }
        self.out[v] = 0;
        self.inn[v] = 0;
    }

    /// Keeps `v` out of the set: its in-neighbours get edges to its out-neighbours.
    fn bypass(&mut self, v: usize) {
        let (pred, succ) = (self.inn[v] & !(1 << v), self.out[v] & !(1 << v));
        for p in ones(pred) {
            self.out[p] |= succ;
        }
        for s in ones(succ) {
            self.inn[s] |= pred;
        }
        self.remove(v);
    }

    /// Safe reductions until none applies: self-loops join the set, vertices of in- or
    /// out-degree 0 go, a vertex whose one in- (out-) neighbour is no heavier is bypassed
    /// (every cycle through it passes that neighbour, which may replace it in any set).
    fn reduce(&mut self, w: &[f64], chosen: &mut Vec<usize>, cost: &mut f64) {
        let mut changed = true;
        while changed {
            changed = false;
            for v in ones(self.alive) {
                if self.alive >> v & 1 == 0 {
                    continue;
                }
                let (i, o) = (self.inn[v], self.out[v]);
                if o >> v & 1 == 1 {
                    chosen.push(v);
                    *cost += w[v];
                    self.remove(v);
                } else if i == 0 || o == 0 {
                    self.remove(v);
                } else if (i.count_ones() == 1 && w[i.trailing_zeros() as usize] <= w[v])
                    || (o.count_ones() == 1 && w[o.trailing_zeros() as usize] <= w[v])
                {
                    self.bypass(v);
                } else {
                    continue;
                }
                changed = true;
            }
        }
    }

    /// A shortest cycle through `s` (BFS), as vertices from the last back to `s`.
    fn cycle_through(&self, s: usize) -> Option<Vec<usize>> {
        let mut parent = [usize::MAX; 64];
        let (mut seen, mut frontier) = (1u64 << s, 1u64 << s);
        while frontier != 0 {
            let mut next = 0;
            for u in ones(frontier) {
                if self.out[u] >> s & 1 == 1 {
                    let mut cycle = vec![u];
                    while cycle[cycle.len() - 1] != s {
                        cycle.push(parent[cycle[cycle.len() - 1]]);
                    }
                    return Some(cycle);
                }
                for x in ones(self.out[u] & !seen) {
                    parent[x] = u;
                    next |= 1 << x;
                    seen |= 1 << x;
                }
            }
            frontier = next;
        }
        None
    }

    /// A shortest cycle among the alive vertices, if any (a 1- or 2-cycle ends the look).
    fn short_cycle(&self) -> Option<Vec<usize>> {
        let mut best: Option<Vec<usize>> = None;
        for s in ones(self.alive) {
            if let Some(c) = self.cycle_through(s) {
                if best.as_ref().is_none_or(|b| c.len() < b.len()) {
                    best = Some(c);
                }
                if best.as_ref().is_some_and(|b| b.len() <= 2) {
                    break;
                }
            }
        }
        best
    }

    /// Fractional cycle packing (local ratio): take a short cycle, charge its lightest
    /// residual weight to every vertex on it, drop the vertices left with none; the charges
    /// sum to a lower bound on any feedback vertex set's weight.
    fn lower_bound(&self, w: &[f64]) -> f64 {
        let mut g = self.clone();
        let mut residual = w.to_vec();
        let mut bound = 0.0;
        while let Some(cycle) = g.short_cycle() {
            let m = cycle.iter().map(|&v| residual[v]).fold(f64::INFINITY, f64::min);
            bound += m;
            for &v in &cycle {
                residual[v] -= m;
                if residual[v] <= EPS * w[v] {
                    g.remove(v);
                }
            }
        }
        bound
    }

    /// The vertex to branch on: largest `in * out` degree per unit of weight.
    fn branch_vertex(&self, w: &[f64]) -> usize {
        let score = |v: usize| (self.inn[v].count_ones() * self.out[v].count_ones()) as f64 / w[v];
        ones(self.alive)
            .fold(None, |b: Option<usize>, v| match b {
                Some(b) if score(b) >= score(v) => Some(b),
                _ => Some(v),
            })
            .expect("a reduced graph with a cycle has vertices")
    }
}

/// The branch and bound's state: the best set so far and the effort spent.
struct Search<'a> {
    w: &'a [f64],
    nodes: u64,
    limit: u64,
    budget: &'a Budget,
    aborted: bool,
    best: f64,
    best_set: Vec<usize>,
}

impl Search<'_> {
    /// Explores the graph `g` with `chosen` (of weight `cost`) already in the set: reduce,
    /// bound, then branch on a vertex (in the set, or bypassed).
    fn node(&mut self, mut g: Masks, mut chosen: Vec<usize>, mut cost: f64) {
        self.nodes += 1;
        if self.nodes > self.limit || (self.nodes.is_multiple_of(256) && self.budget.expired_precise()) {
            self.aborted = true;
            return;
        }
        g.reduce(self.w, &mut chosen, &mut cost);
        let margin = EPS * self.best.max(1.0);
        if g.alive == 0 {
            if cost < self.best - margin {
                self.best = cost;
                self.best_set = chosen;
            }
            return;
        }
        if cost + g.lower_bound(self.w) >= self.best - margin {
            return;
        }
        let v = g.branch_vertex(self.w);
        let mut deleted = g.clone();
        deleted.remove(v);
        let mut with_v = chosen.clone();
        with_v.push(v);
        self.node(deleted, with_v, cost + self.w[v]);
        if self.aborted {
            return;
        }
        g.bypass(v);
        self.node(g, chosen, cost);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::tests::is_fvs;
    use proptest::prelude::*;

    /// Least weight of a feedback vertex set by trying every subset (oracle, n <= ~10).
    fn brute(g: &Digraph, w: &[f64]) -> f64 {
        let n = g.len();
        (0u32..1 << n)
            .filter(|s| acyclic_without(g, &(0..n).map(|v| s >> v & 1 == 1).collect::<Vec<_>>()))
            .map(|s| (0..n).filter(|v| s >> v & 1 == 1).map(|v| w[v]).sum::<f64>())
            .fold(f64::INFINITY, f64::min)
    }

    fn graph_and_weights(max_n: usize) -> impl Strategy<Value = (Digraph, Vec<f64>)> {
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
            let set = prune_heaviest_first(&g, &w, greedy(&g, &w));
            prop_assert!(is_fvs(&g, &set));
            prop_assert!(set.iter().map(|&v| w[v]).sum::<f64>() >= best - 1e-9);
            // A tiny node budget: still a valid set with a valid bound.
            let f = weighted_fvs_with_limit(&g, &w, &Budget::unlimited(), 1);
            prop_assert!(is_fvs(&g, &f.vertices));
            prop_assert!(f.lower_bound <= best + 1e-9 && best <= f.weight + 1e-9);
            prop_assert!(Masks::of(&g).lower_bound(&w) <= best + 1e-9);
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
    fn large_components_get_a_valid_greedy_set() {
        // A bidirected ring of 100 vertices, vertex 7 light: every other vertex suffices.
        let n = 100;
        let edges: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| [(i, (i + 1) % n), ((i + 1) % n, i)])
            .collect();
        let g = Digraph::from_edges(n, &edges);
        let mut w = vec![2.0; n];
        w[7] = 1.0;
        let f = minimum_weight_feedback_vertex_set(&g, &w, &Budget::unlimited()).unwrap();
        assert!(is_fvs(&g, &f.vertices) && !f.exact);
        assert!(f.lower_bound <= f.weight && f.weight <= 2.0 * 51.0);
    }
}
