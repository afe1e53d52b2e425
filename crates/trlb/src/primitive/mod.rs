//! Primitive plans (paper §IV-A.1): orders of the dependency graph with external buffers.
//!
//! A primitive plan assumes unlimited free space outside the objects' poses: every object is
//! moved to its goal exactly once, either straight from its start or after one visit to a
//! buffer. Three planners compute them per strongly connected component, in dependency order:
//! [`PrimitiveKind::Rbm`] (minimum running buffer), [`PrimitiveKind::Tbm`] (minimum total
//! buffer, i.e. minimum feedback vertex set) and [`PrimitiveKind::Ro`] (random order).
//!
//! ```
//! use trlb::{Budget, rng_from_seed};
//! use trlb::graph::Digraph;
//! use trlb::primitive::{PrimitiveKind, PrimitiveOptions, PrimitivePlanner, check_primitive_plan};
//! // Objects 0 and 1 swap places: one of them must wait in a buffer.
//! let g = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
//! let mut planner = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default());
//! let plan = planner.plan(&g, &mut rng_from_seed(7), &Budget::unlimited());
//! assert_eq!((plan.running_buffer, plan.total_buffers, plan.actions.len()), (1, 1, 3));
//! assert!(plan.optimal);
//! check_primitive_plan(&g, &plan.actions).unwrap();
//! ```

mod bits;
mod rbm;
#[cfg(test)]
mod tests;

use crate::budget::Budget;
use crate::graph::{
    Digraph, WeightsError, feedback_vertex_set_near_greedy, feedback_vertex_set_with_limit,
    strongly_connected_components, weighted_fvs_set,
};
use crate::rng::Rng;
use rand::RngExt;
use rand::seq::SliceRandom;
use std::fmt;
use std::str::FromStr;

/// Which primitive planner to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PrimitiveKind {
    /// Running-buffer minimisation: fewest objects in buffers at the same time (exact on
    /// components of up to [`EXACT_MAX_VERTICES`] objects within the state cap; larger ones
    /// see [`PrimitivePlanner::plan`]).
    Rbm,
    /// Total-buffer minimisation: fewest buffer visits (minimum feedback vertex set); with
    /// weights ([`PrimitivePlanner::with_weights`]), the least weight of objects buffered.
    Tbm,
    /// A uniformly random order of all objects.
    Ro,
}

impl fmt::Display for PrimitiveKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PrimitiveKind::Rbm => "RBM",
            PrimitiveKind::Tbm => "TBM",
            PrimitiveKind::Ro => "RO",
        })
    }
}

/// Error of parsing a [`PrimitiveKind`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown primitive planner {0:?} (expected RBM, TBM or RO)")]
pub struct ParsePrimitiveKindError(pub String);

impl FromStr for PrimitiveKind {
    type Err = ParsePrimitiveKindError;

    /// Parses `RBM`, `TBM` or `RO`, ignoring case.
    ///
    /// ```
    /// use trlb::primitive::PrimitiveKind;
    /// assert_eq!("tbm".parse::<PrimitiveKind>().unwrap(), PrimitiveKind::Tbm);
    /// assert_eq!(PrimitiveKind::Rbm.to_string(), "RBM");
    /// assert!("x".parse::<PrimitiveKind>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_uppercase().as_str() {
            "RBM" => Ok(PrimitiveKind::Rbm),
            "TBM" => Ok(PrimitiveKind::Tbm),
            "RO" => Ok(PrimitiveKind::Ro),
            _ => Err(ParsePrimitiveKindError(s.to_string())),
        }
    }
}

/// One primitive move of an object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PrimitiveMove {
    /// From the start pose to a buffer (`s -> b`).
    StartToBuffer,
    /// From its buffer to the goal pose (`b -> g`).
    BufferToGoal,
    /// From the start pose straight to the goal pose (`s -> g`).
    StartToGoal,
}

/// A primitive action: `vertex` (an object of the dependency graph) makes `movement`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PrimitiveAction {
    /// The object (vertex of the dependency graph).
    pub vertex: usize,
    /// Its move.
    pub movement: PrimitiveMove,
}

/// A primitive plan with its costs.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PrimitivePlan {
    /// The actions in execution order.
    pub actions: Vec<PrimitiveAction>,
    /// Largest number of objects in buffers at the same time (see [`running_buffer`]).
    pub running_buffer: usize,
    /// Number of buffer visits (`StartToBuffer` actions).
    pub total_buffers: usize,
    /// True when the planner proved its objective optimal (RBM: running buffer; TBM: total
    /// buffers, or with weights the weight of the buffered objects). Always false for RO and
    /// for [`plan_from_order`].
    pub optimal: bool,
}

/// Effort limits of a [`PrimitivePlanner`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PrimitiveOptions {
    /// Per-call effort cap: search states (RBM) or branch-and-bound nodes (TBM).
    pub max_states: usize,
}

impl Default for PrimitiveOptions {
    fn default() -> Self {
        PrimitiveOptions { max_states: 200_000 }
    }
}

/// A primitive planner; keeps memory (solved components) across calls.
pub struct PrimitivePlanner {
    kind: PrimitiveKind,
    options: PrimitiveOptions,
    cache: rbm::RbmCache,
    components: usize,
    components_exact: usize,
    /// Per-object weights (the `weighted` objective): TBM buffers a minimum-weight set.
    weights: Option<Vec<f64>>,
}

impl fmt::Debug for PrimitivePlanner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PrimitivePlanner")
            .field("kind", &self.kind)
            .field("options", &self.options)
            .field("cached_components", &self.cache.len())
            .finish()
    }
}

impl PrimitivePlanner {
    /// A planner of the given kind.
    pub fn new(kind: PrimitiveKind, options: PrimitiveOptions) -> Self {
        PrimitivePlanner {
            kind,
            options,
            cache: rbm::RbmCache::default(),
            components: 0,
            components_exact: 0,
            weights: None,
        }
    }

    /// The planner with per-object `weights` (positive and finite; object `k` is vertex `k`
    /// of the graphs given to [`plan`](Self::plan), vertices beyond them weigh 1): TBM then
    /// sends a feedback vertex set of least weight to buffers (the weighted action count of
    /// its plans is the moving objects' weight plus that set's). RBM and RO ignore weights.
    ///
    /// ```
    /// use trlb::{Budget, rng_from_seed};
    /// use trlb::graph::Digraph;
    /// use trlb::primitive::{PrimitiveKind, PrimitiveMove, PrimitiveOptions, PrimitivePlanner};
    /// let g = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
    /// let mut planner = PrimitivePlanner::new(PrimitiveKind::Tbm, PrimitiveOptions::default())
    ///     .with_weights(vec![1.0, 10.0])
    ///     .unwrap();
    /// let plan = planner.plan(&g, &mut rng_from_seed(7), &Budget::unlimited());
    /// // The light object 0 waits in the buffer.
    /// assert_eq!((plan.actions[0].vertex, plan.actions[0].movement), (0, PrimitiveMove::StartToBuffer));
    /// ```
    pub fn with_weights(mut self, weights: Vec<f64>) -> Result<Self, WeightsError> {
        if let Some((vertex, &weight)) = weights
            .iter()
            .enumerate()
            .find(|(_, w)| !(w.is_finite() && **w > 0.0))
        {
            return Err(WeightsError::NotPositive { vertex, weight });
        }
        self.weights = Some(weights);
        Ok(self)
    }

    /// The planner's kind.
    pub fn kind(&self) -> PrimitiveKind {
        self.kind
    }

    /// A primitive plan for the dependency graph `g` (never fails).
    ///
    /// Components are solved in dependency order (sinks first) and concatenated; buffers are
    /// empty between components. The plan is exact (`optimal`) when every component was solved
    /// within `max_states` and the budget; otherwise the best plan found is returned. RBM
    /// components of more than [`EXACT_MAX_VERTICES`] objects get a short exact search and then
    /// a heuristic order (`large_component`: the greedy order or one around a feedback vertex
    /// set, whichever needs fewer buffer visits at a similar running buffer). RBM and TBM
    /// break ties randomly from `rng` (the same seed gives the same plan); RO is a uniformly
    /// random order.
    pub fn plan(&mut self, g: &Digraph, rng: &mut Rng, budget: &Budget) -> PrimitivePlan {
        let identity: Vec<usize> = if self.weights.is_some() {
            (0..g.len()).collect()
        } else {
            Vec::new()
        };
        self.plan_for(g, &identity, rng, budget)
    }

    /// [`plan`](Self::plan) where vertex `k` of `g` is object `objects[k]` (for the weights;
    /// `objects` is not read without them).
    pub(crate) fn plan_for(
        &mut self,
        g: &Digraph,
        objects: &[usize],
        rng: &mut Rng,
        budget: &Budget,
    ) -> PrimitivePlan {
        let weights: Option<Vec<f64>> = self.weights.as_ref().map(|w| {
            let of = |v: usize| objects.get(v).and_then(|&o| w.get(o)).copied().unwrap_or(1.0);
            (0..g.len()).map(of).collect()
        });
        let n = g.len();
        let mut order = Vec::with_capacity(n);
        let mut optimal = true;
        let mut rb = 0;
        let mut states_left = self.options.max_states;
        match self.kind {
            PrimitiveKind::Ro => {
                order.extend(0..n);
                order.shuffle(rng);
                optimal = false;
            }
            PrimitiveKind::Rbm => {
                for comp in strongly_connected_components(g) {
                    if comp.len() == 1 {
                        order.push(comp[0]);
                        continue;
                    }
                    let local = g.induced(&comp);
                    let (local_order, value, exact) = if comp.len() <= EXACT_MAX_VERTICES {
                        let r = rbm::solve_scc(&local, rng, budget, states_left, &mut self.cache);
                        states_left = states_left.saturating_sub(r.states);
                        (r.order, r.value, r.optimal)
                    } else {
                        self.large_component(&local, rng, budget, &mut states_left)
                    };
                    self.components += 1;
                    self.components_exact += usize::from(exact);
                    optimal &= exact;
                    rb = rb.max(value);
                    order.extend(local_order.iter().map(|&v| comp[v]));
                }
            }
            PrimitiveKind::Tbm => {
                for comp in strongly_connected_components(g) {
                    if comp.len() == 1 {
                        order.push(comp[0]);
                        continue;
                    }
                    let local = g.induced(&comp);
                    // Like RBM: the whole cap on small components; on large ones the branch
                    // and bound gets a bounded amount of work, and none when the greedy set is
                    // far above the cycle packing (a node costs about quadratic time in the
                    // component's size: 1,000,000 nodes over a component of 1800 made 10,000
                    // discs at density 0.3 wait seconds for their first plan).
                    let large = comp.len() > EXACT_MAX_VERTICES;
                    let nodes = if large {
                        large_fvs_nodes(comp.len()).min(states_left as u64)
                    } else {
                        states_left as u64
                    };
                    let (fvs, exact) = tbm_set(&local, &comp, weights.as_deref(), budget, nodes, large);
                    self.components += 1;
                    self.components_exact += usize::from(exact);
                    optimal &= exact;
                    let local_order = order_around_fvs(&local, &fvs, rng);
                    order.extend(local_order.iter().map(|&v| comp[v]));
                }
            }
        }
        let mut plan = plan_from_order(g, &order);
        plan.optimal = optimal;
        debug_assert!(self.kind != PrimitiveKind::Rbm || plan.running_buffer == rb);
        plan
    }

    /// RBM on a component of more than [`EXACT_MAX_VERTICES`] vertices: the exact search gets
    /// [`LARGE_EXACT_STATES`] states (it either proves a level quickly or not for a long
    /// time); without a proof, the better of the greedy order and an order around a
    /// feedback vertex set found within [`LARGE_FVS_WORK`], by running buffer (within
    /// a slack of half, at least 2) and then total buffers: on large components the greedy order
    /// buys its running buffer with many more buffer visits, i.e. actions. Returns (order,
    /// running buffer, proven optimal).
    fn large_component(
        &mut self,
        local: &Digraph,
        rng: &mut Rng,
        budget: &Budget,
        states_left: &mut usize,
    ) -> (Vec<usize>, usize, bool) {
        let cap = (*states_left).min(LARGE_EXACT_STATES);
        let r = rbm::solve_scc(local, rng, budget, cap, &mut self.cache);
        *states_left = states_left.saturating_sub(r.states);
        if r.optimal {
            return (r.order, r.value, true);
        }
        let f = feedback_vertex_set_with_limit(local, budget, large_fvs_nodes(local.len()));
        let around = order_around_fvs(local, &f.vertices, rng);
        let p = plan_from_order(local, &around);
        let greedy_total = plan_from_order(local, &r.order).total_buffers;
        let slack = (r.value / 2).max(2);
        if p.running_buffer <= r.value + slack && p.total_buffers < greedy_total {
            (around, p.running_buffer, p.running_buffer <= r.lower)
        } else {
            (r.order, r.value, false)
        }
    }

    /// Strongly connected components of two or more vertices planned so far, over every
    /// call (`(planned, solved exactly)`): exact means a proven minimum running buffer (RBM)
    /// or minimum feedback vertex set (TBM).
    pub fn components(&self) -> (usize, usize) {
        (self.components, self.components_exact)
    }
}

/// Components up to this size get the exact RBM search with the planner's whole state cap.
pub const EXACT_MAX_VERTICES: usize = 64;
/// State cap of the exact RBM search on a larger component.
pub const LARGE_EXACT_STATES: usize = 5_000;
/// Branch-and-bound work (nodes x vertices; at least 16, at most 2,000 nodes) of the feedback
/// vertex set of a component of more than [`EXACT_MAX_VERTICES`] vertices: TBM's set, and the
/// one behind the order RBM tries when its exact search ran out.
pub const LARGE_FVS_WORK: u64 = 200_000;

/// Branch-and-bound nodes of a large component's feedback vertex set (see [`LARGE_FVS_WORK`]).
fn large_fvs_nodes(vertices: usize) -> u64 {
    (LARGE_FVS_WORK / vertices.max(1) as u64).clamp(16, 2_000)
}

/// Branch-and-bound nodes of a weighted TBM component at most (each node's cycle-packing
/// bound costs up to cubic time in the component's size, far more than an unweighted node).
pub const WEIGHTED_TBM_NODES: u64 = 5_000;

/// The set TBM buffers in the component `comp` of a graph (`local`: its induced graph): a
/// minimum feedback vertex set, or with `weights` (by vertex of the whole graph) one of least
/// weight; with whether it is proven. A `large` component's unweighted set is the greedy one
/// where that is far above the cycle packing ([`feedback_vertex_set_near_greedy`]).
fn tbm_set(
    local: &Digraph,
    comp: &[usize],
    weights: Option<&[f64]>,
    budget: &Budget,
    nodes: u64,
    large: bool,
) -> (Vec<usize>, bool) {
    match weights {
        Some(w) => {
            let lw: Vec<f64> = comp.iter().map(|&v| w[v]).collect();
            let f = weighted_fvs_set(local, &lw, budget, nodes.min(WEIGHTED_TBM_NODES));
            (f.vertices, f.exact)
        }
        None => {
            let f = if large {
                feedback_vertex_set_near_greedy(local, budget, nodes)
            } else {
                feedback_vertex_set_with_limit(local, budget, nodes)
            };
            (f.vertices, f.exact)
        }
    }
}

/// An order in which only vertices of the feedback vertex set `fvs` get buffered: the rest in
/// a random topological order of `g - fvs` with sinks first; a vertex of `fvs` is placed as soon
/// as none of its successors is still at its start, the remaining ones at the end.
fn order_around_fvs(g: &Digraph, fvs: &[usize], rng: &mut Rng) -> Vec<usize> {
    let n = g.len();
    let mut in_f = vec![false; n];
    for &v in fvs {
        in_f[v] = true;
    }
    let pred = g.predecessors();
    // Successors still at their start, and (outside the FVS) successors outside it not placed.
    let mut at_start_succ: Vec<usize> = (0..n).map(|v| g.successors(v).len()).collect();
    let mut unplaced_succ: Vec<usize> = (0..n)
        .map(|v| g.successors(v).iter().filter(|&&w| !in_f[w]).count())
        .collect();
    let mut at_start = vec![true; n];
    let mut placed = vec![false; n];
    let mut ready: Vec<usize> = (0..n).filter(|&v| !in_f[v] && unplaced_succ[v] == 0).collect();
    let mut free_f: Vec<usize> = (0..n).filter(|&v| in_f[v] && at_start_succ[v] == 0).collect();
    let mut order = Vec::with_capacity(n);
    let mut rest: Vec<usize> = fvs.to_vec();
    rest.shuffle(rng);
    let mut rest = rest.into_iter();
    loop {
        let v = if let Some(f) = free_f.pop() {
            if placed[f] {
                continue;
            }
            f
        } else if !ready.is_empty() {
            let i = rng.random_range(0..ready.len());
            ready.swap_remove(i)
        } else {
            match rest.by_ref().find(|&f| !placed[f]) {
                Some(f) => f,
                None => break,
            }
        };
        order.push(v);
        placed[v] = true;
        let mut leaving: Vec<usize> = g.successors(v).iter().copied().filter(|&w| at_start[w]).collect();
        if at_start[v] {
            leaving.push(v);
        }
        for y in leaving {
            at_start[y] = false;
            for &p in &pred[y] {
                at_start_succ[p] -= 1;
                if in_f[p] && !placed[p] && at_start_succ[p] == 0 {
                    free_f.push(p);
                }
            }
        }
        if !in_f[v] {
            for &p in &pred[v] {
                if !in_f[p] {
                    unplaced_succ[p] -= 1;
                    if unplaced_succ[p] == 0 {
                        ready.push(p);
                    }
                }
            }
        }
    }
    debug_assert_eq!(order.len(), n);
    order
}

/// The primitive plan of an order of all vertices, with the fewest buffer visits it allows: when
/// `x` is next, every successor of `x` still at its start goes to a buffer, then `x` goes to its
/// goal. `optimal` is false. Panics unless `order` is a permutation of `0..g.len()`.
///
/// ```
/// use trlb::graph::Digraph;
/// use trlb::primitive::{PrimitiveAction, PrimitiveMove, plan_from_order};
/// let g = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
/// let p = plan_from_order(&g, &[0, 1]);
/// assert_eq!(p.actions[0], PrimitiveAction { vertex: 1, movement: PrimitiveMove::StartToBuffer });
/// assert_eq!((p.running_buffer, p.total_buffers), (1, 1));
/// ```
pub fn plan_from_order(g: &Digraph, order: &[usize]) -> PrimitivePlan {
    let n = g.len();
    assert_eq!(order.len(), n, "order must list every vertex once");
    let mut seen = vec![false; n];
    let mut buffered = vec![false; n];
    let mut actions = Vec::with_capacity(2 * n);
    let mut total = 0;
    for &x in order {
        assert!(x < n && !seen[x], "order must list every vertex once");
        for &y in g.successors(x) {
            if !seen[y] && !buffered[y] {
                buffered[y] = true;
                total += 1;
                actions.push(PrimitiveAction {
                    vertex: y,
                    movement: PrimitiveMove::StartToBuffer,
                });
            }
        }
        seen[x] = true;
        actions.push(PrimitiveAction {
            vertex: x,
            movement: if buffered[x] {
                PrimitiveMove::BufferToGoal
            } else {
                PrimitiveMove::StartToGoal
            },
        });
    }
    PrimitivePlan {
        running_buffer: running_buffer(g, &actions),
        total_buffers: total,
        actions,
        optimal: false,
    }
}

/// Why a sequence of primitive actions is not a valid primitive plan (see
/// [`check_primitive_plan`]); `action` is the action's index, `vertex` a vertex of the graph.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PrimitivePlanError {
    /// The action names a vertex the graph does not have.
    #[error("action {action}: vertex {vertex} out of range (n = {n})")]
    OutOfRange {
        /// The action.
        action: usize,
        /// The vertex named.
        vertex: usize,
        /// Vertices of the graph.
        n: usize,
    },
    /// `StartToBuffer` of a vertex that already left its start.
    #[error("action {action}: vertex {vertex} is not at its start")]
    NotAtStart {
        /// The action.
        action: usize,
        /// The vertex.
        vertex: usize,
    },
    /// A vertex goes to its goal while a successor is still at its start.
    #[error("action {action}: vertex {vertex} goes to its goal while {blocker} still blocks it")]
    Blocked {
        /// The action.
        action: usize,
        /// The vertex.
        vertex: usize,
        /// The successor still at its start.
        blocker: usize,
    },
    /// A move from where the vertex is not (`StartToGoal` from a buffer, a second goal move, ...).
    #[error("action {action}: {movement:?} of vertex {vertex} from the wrong place")]
    WrongPlace {
        /// The action.
        action: usize,
        /// The move.
        movement: PrimitiveMove,
        /// The vertex.
        vertex: usize,
    },
    /// After the last action the vertex is not at its goal.
    #[error("vertex {0} never reaches its goal")]
    NeverAtGoal(usize),
}

/// Checks that `actions` is a valid primitive plan for `g`: every vertex has exactly one goal
/// action, at most one earlier `StartToBuffer` (and `BufferToGoal` exactly when it has one), and
/// when a vertex goes to its goal every successor has left its start.
///
/// ```
/// use trlb::graph::Digraph;
/// use trlb::primitive::{PrimitiveAction, PrimitiveMove, check_primitive_plan};
/// let g = Digraph::from_edges(2, &[(0, 1)]);
/// let go = |v| PrimitiveAction { vertex: v, movement: PrimitiveMove::StartToGoal };
/// assert!(check_primitive_plan(&g, &[go(1), go(0)]).is_ok());
/// assert!(check_primitive_plan(&g, &[go(0), go(1)]).is_err());
/// ```
pub fn check_primitive_plan(g: &Digraph, actions: &[PrimitiveAction]) -> Result<(), PrimitivePlanError> {
    #[derive(Clone, Copy, PartialEq)]
    enum At {
        Start,
        Buffer,
        Goal,
    }
    let n = g.len();
    let mut at = vec![At::Start; n];
    for (t, a) in actions.iter().enumerate() {
        let v = a.vertex;
        if v >= n {
            return Err(PrimitivePlanError::OutOfRange {
                action: t,
                vertex: v,
                n,
            });
        }
        match (a.movement, at[v]) {
            (PrimitiveMove::StartToBuffer, At::Start) => at[v] = At::Buffer,
            (PrimitiveMove::StartToBuffer, _) => {
                return Err(PrimitivePlanError::NotAtStart { action: t, vertex: v });
            }
            (PrimitiveMove::StartToGoal, At::Start) | (PrimitiveMove::BufferToGoal, At::Buffer) => {
                if let Some(&w) = g.successors(v).iter().find(|&&w| at[w] == At::Start) {
                    return Err(PrimitivePlanError::Blocked {
                        action: t,
                        vertex: v,
                        blocker: w,
                    });
                }
                at[v] = At::Goal;
            }
            (movement, _) => {
                return Err(PrimitivePlanError::WrongPlace {
                    action: t,
                    movement,
                    vertex: v,
                });
            }
        }
    }
    match at.iter().position(|&p| p != At::Goal) {
        Some(v) => Err(PrimitivePlanError::NeverAtGoal(v)),
        None => Ok(()),
    }
}

/// Largest number of objects in buffers at the same time while executing `actions` (an object
/// moving from a buffer to its goal counts until that move, so it still counts while its
/// blockers move out).
///
/// ```
/// use trlb::graph::Digraph;
/// use trlb::primitive::{plan_from_order, running_buffer};
/// // Complete digraph on 3 vertices: the first object placed needs both others out.
/// let g = Digraph::from_edges(3, &[(0, 1), (1, 0), (0, 2), (2, 0), (1, 2), (2, 1)]);
/// assert_eq!(running_buffer(&g, &plan_from_order(&g, &[0, 1, 2]).actions), 2);
/// ```
pub fn running_buffer(g: &Digraph, actions: &[PrimitiveAction]) -> usize {
    let mut now = 0usize;
    let mut peak = 0;
    for a in actions {
        debug_assert!(a.vertex < g.len());
        match a.movement {
            PrimitiveMove::StartToBuffer => {
                now += 1;
                peak = peak.max(now);
            }
            PrimitiveMove::BufferToGoal => now = now.saturating_sub(1),
            PrimitiveMove::StartToGoal => {}
        }
    }
    peak
}
