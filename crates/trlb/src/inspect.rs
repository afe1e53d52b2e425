//! Facts about an instance before planning: its dependency graph, components, monotonicity
//! and the lower bound on actions.

use crate::budget::Budget;
use crate::graph::{self, LowerBound};
use crate::model::{Instance, Side};
use crate::scene::Scene;

/// What `trlb inspect` reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Inspection {
    /// Number of objects.
    pub objects: usize,
    /// Objects not at their goal.
    pub moving: usize,
    /// Dependency-graph edges `(a, b)` by object id: a's goal overlaps b's start.
    pub edges: Vec<(u64, u64)>,
    /// Strongly connected components in dependency order, by object id.
    pub components: Vec<Vec<u64>>,
    /// True when the dependency graph is acyclic (one action per moving object suffices).
    pub monotone: bool,
    /// Lower bound on the number of actions of any plan.
    pub lower_bound: LowerBound,
    /// Narrow-phase collision tests made to build the graph.
    pub collision_checks: u64,
}

impl Inspection {
    /// Component sizes, in dependency order.
    pub fn scc_sizes(&self) -> Vec<usize> {
        self.components.iter().map(Vec::len).collect()
    }
}

/// Builds the start-to-goal dependency graph and its facts; the lower bound is exact unless
/// `budget` runs out first (then it is flagged).
pub fn inspect(instance: &Instance, budget: &Budget) -> Inspection {
    let scene = Scene::new(instance);
    let start = instance.arrangement(Side::Start);
    let goal = instance.arrangement(Side::Goal);
    let moving = scene.moving(&start, &goal);
    let g = scene.dependency_graph(&start, &goal, &moving);
    let id = |v: usize| instance.objects()[moving[v]].id;
    Inspection {
        objects: instance.len(),
        moving: moving.len(),
        edges: g.edges().map(|(a, b)| (id(a), id(b))).collect(),
        components: graph::strongly_connected_components(&g)
            .into_iter()
            .map(|c| c.into_iter().map(id).collect())
            .collect(),
        monotone: graph::is_monotone(&g),
        lower_bound: graph::tightened(
            graph::action_lower_bound(&g, budget),
            instance,
            &start,
            &goal,
            &moving,
            &g,
        ),
        collision_checks: scene.collision_checks(),
    }
}
