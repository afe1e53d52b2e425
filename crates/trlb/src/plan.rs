//! The result of planning: pick-n-place actions, statistics and a status.

use crate::model::Pose;

/// Whether an action places an object at its goal or somewhere temporary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ActionKind {
    /// A temporary pose inside the workspace.
    Buffer,
    /// The object's goal pose.
    Goal,
}

impl ActionKind {
    /// The name used in plan files (`buffer` or `goal`).
    pub fn as_str(&self) -> &'static str {
        match self {
            ActionKind::Buffer => "buffer",
            ActionKind::Goal => "goal",
        }
    }
}

/// One overhand pick-n-place: pick object `object` (an index into the instance's objects)
/// wherever it is and place it at `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Action {
    /// Object index (not id).
    pub object: usize,
    /// Pose the object is placed at.
    pub to: Pose,
    /// `Goal` exactly when `to` is the object's goal pose.
    pub kind: ActionKind,
}

/// What planning measured.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Stats {
    /// Planner name in the paper's notation, e.g. `RBM-SP-BST`.
    pub planner: String,
    /// Seed used.
    pub seed: u64,
    /// Wall time of planning, seconds.
    pub time_s: f64,
    /// Number of actions.
    pub actions: usize,
    /// Number of actions of kind buffer.
    pub buffers: usize,
    /// Number of narrow-phase pairwise collision tests made while planning.
    pub collision_checks: u64,
    /// Lower bound on the number of actions of any plan.
    pub lower_bound: usize,
    /// True when `lower_bound` is the exact value of its formula (objects off goal + minimum
    /// feedback vertex set), false when a weaker bound was used within the budget.
    pub lower_bound_exact: bool,
    /// Largest number of objects in buffers at once in the plan.
    pub running_buffer: usize,
    /// Nodes in the search tree(s) (1 for one-shot planners).
    pub tree_nodes: usize,
    /// Local-planner calls (tree expansions or one-shot attempts).
    pub expansions: u64,
}

/// A validated plan and its statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Actions, executed in order.
    pub actions: Vec<Action>,
    /// Measurements of the planning run.
    pub stats: Stats,
}
