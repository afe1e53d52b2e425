//! High-level planners (paper §IV-B): one-shot (OS), forward search tree (ST) and
//! bidirectional search tree (BST, Algorithm 2), all over the same local planner, with
//! optional preprocessing (PP, §IV-C); plus plan clean-up and the `solve` entry point.

mod cleanup;
mod discrete;
mod local;
mod preprocess;
mod trees;

use std::collections::HashMap;

use rand::RngExt;

use crate::budget::Budget;
use crate::buffers::{GenerationOptions, Move};
use crate::config::{HighLevel, PlannerConfig};
use crate::graph;
use crate::model::{Arrangement, Instance, Side};
use crate::plan::{Action, ActionKind, Plan, Stats};
use crate::primitive::{PrimitiveOptions, PrimitivePlanner};
use crate::rng::{Rng, rng_from_seed};
use crate::scene::Scene;
use crate::validate::{Violation, validate_within};

/// Why a planning run ended without a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// A plan was found (and validated).
    Solved,
    /// The time limit was reached.
    TimeLimit,
    /// The expansion cap (ST/BST) was reached.
    ExpansionLimit,
    /// The search trees reached their node cap (memory bound).
    NodeLimit,
    /// The one-shot planner used all its attempts.
    AttemptsExhausted,
}

impl Status {
    /// Short machine-readable name (`solved`, `time_limit`, ...).
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::TimeLimit => "time_limit",
            Status::ExpansionLimit => "expansion_limit",
            Status::NodeLimit => "node_limit",
            Status::AttemptsExhausted => "attempts_exhausted",
        }
    }

    /// A sentence for users.
    pub fn describe(&self) -> &'static str {
        match self {
            Status::Solved => "a plan was found",
            Status::TimeLimit => "no plan found within the time limit",
            Status::ExpansionLimit => "no plan found within the expansion limit",
            Status::NodeLimit => "no plan found before the search trees reached their node limit",
            Status::AttemptsExhausted => "no plan found in the allowed attempts (one-shot, MCTS iterations)",
        }
    }
}

/// What a planning run produced: a validated plan, or a status saying why there is none.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Solved, or why not.
    pub status: Status,
    /// The plan when solved (always validated).
    pub plan: Option<Plan>,
    /// Statistics of the run (also inside `plan`).
    pub stats: Stats,
}

/// A failure that is a bug in trlb, never a property of the input: the planner produced a
/// plan that the independent validator rejects. It is reported, never returned as a plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("internal error: planner {planner} produced an invalid plan (seed {seed}): {violation}")]
pub struct SolveError {
    /// Planner name.
    pub planner: String,
    /// Seed.
    pub seed: u64,
    /// What the validator found.
    pub violation: Violation,
}

/// With `PlannerConfig::fallback`, small instances switch to the discrete best-first search
/// after this many local-planner calls without a plan.
pub const FALLBACK_AFTER_EXPANSIONS: u64 = 2000;

/// Plans a rearrangement of `instance` with `config`, reproducibly from `seed`, within
/// `budget`. Every returned plan has passed [`validate`].
///
/// ```
/// use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace, Budget, PlannerConfig, solve};
/// // Two discs swapping places in a roomy workspace: one of them must use a buffer.
/// let disc = |id, sx: f64, gx: f64| ObjectSpec { id, shape: Shape::Disc { radius: 1.0 },
///     start: Pose::new(sx, 5.0, 0.0), goal: Pose::new(gx, 5.0, 0.0) };
/// let ws = Workspace { width: 10.0, height: 10.0 };
/// let inst = Instance::new(None, ws, vec![disc(0, 3.0, 6.0), disc(1, 6.0, 3.0)]).unwrap();
/// let config: PlannerConfig = "RBM-SP-BST".parse().unwrap();
/// let out = solve(&inst, &config, 7, &Budget::unlimited()).unwrap();
/// let plan = out.plan.unwrap();
/// assert_eq!(plan.actions.len(), 3);
/// assert_eq!(plan.stats.buffers, 1);
/// ```
pub fn solve(
    instance: &Instance,
    config: &PlannerConfig,
    seed: u64,
    budget: &Budget,
) -> Result<Outcome, SolveError> {
    // The set-up below costs O(n log n) on large instances: not begun once time is up.
    let out_of_time = |lower: graph::LowerBound, checks: u64| Outcome {
        status: Status::TimeLimit,
        plan: None,
        stats: Stats {
            planner: config.name(),
            seed,
            time_s: budget.elapsed().as_secs_f64(),
            actions: 0,
            buffers: 0,
            collision_checks: checks,
            lower_bound: lower.value,
            lower_bound_exact: lower.exact,
            running_buffer: 0,
            tree_nodes: 0,
            expansions: 0,
            peak_rss_bytes: crate::plan::peak_rss_bytes(),
        },
    };
    let weak = |value| graph::LowerBound { value, exact: false };
    if budget.expired_precise() {
        return Ok(out_of_time(weak(0), 0));
    }
    let scene = Scene::new(instance);
    let start = instance.arrangement(Side::Start);
    let goal = instance.arrangement(Side::Goal);
    let lower = {
        let moving = scene.moving(&start, &goal);
        let g = scene.dependency_graph(&start, &goal, &moving);
        if budget.expired_precise() {
            return Ok(out_of_time(weak(moving.len()), scene.collision_checks()));
        }
        // The exact bound may be expensive: give it a slice of the time, never the whole.
        let slice = std::time::Duration::from_millis(200);
        let lb_budget = Budget::with_time_limit(budget.remaining().map_or(slice, |r| slice.min(r / 8)));
        graph::action_lower_bound(&g, &lb_budget)
    };
    let mut cx = Context {
        scene,
        config,
        budget,
        rng: rng_from_seed(seed),
        primitive: PrimitivePlanner::new(
            config.primitive,
            PrimitiveOptions {
                max_states: config.primitive_max_states,
            },
        ),
        generation: GenerationOptions {
            method: config.buffers,
            samples_per_buffer: config.samples_per_buffer,
            rounds: config.sampling_rounds,
            optimization_starts: config.optimization_starts,
            repair: config.buffer_repair,
        },
        expansions: 0,
        tree_nodes: 0,
        expansion_cap: u64::MAX,
    };
    let fallback = config.fallback && instance.len() <= discrete::FALLBACK_MAX_OBJECTS;
    if fallback {
        cx.expansion_cap = FALLBACK_AFTER_EXPANSIONS;
    }
    let mut result = match config.search {
        HighLevel::OneShot => cx.one_shot(&start, &goal),
        HighLevel::ForwardTree => trees::forward(&mut cx, &start, &goal),
        HighLevel::BidirectionalTree => trees::bidirectional(&mut cx, &start, &goal),
        HighLevel::FmrsBirrt => crate::baselines::fmrs_birrt(&mut cx, &start, &goal),
        HighLevel::Mcts => crate::baselines::mcts(&mut cx, &start, &goal),
    };
    if fallback && cx.expansions < config.max_expansions && matches!(result, Err(s) if s != Status::TimeLimit)
    {
        cx.expansion_cap = u64::MAX;
        result = discrete::search(&mut cx, &start, &goal);
    }
    let mut stats = Stats {
        planner: config.name(),
        seed,
        time_s: 0.0,
        actions: 0,
        buffers: 0,
        collision_checks: cx.scene.collision_checks(),
        lower_bound: lower.value,
        lower_bound_exact: lower.exact,
        running_buffer: 0,
        tree_nodes: cx.tree_nodes,
        expansions: cx.expansions,
        peak_rss_bytes: None,
    };
    let moves = match result {
        Ok(moves) => moves,
        Err(status) => {
            stats.time_s = budget.elapsed().as_secs_f64();
            stats.peak_rss_bytes = crate::plan::peak_rss_bytes();
            return Ok(Outcome {
                status,
                plan: None,
                stats,
            });
        }
    };
    let actions = to_actions(
        instance,
        cleanup::clean_up(moves, |o, a, b| instance.same_pose(o, a, b)),
    );
    // The check is part of the run: a plan it cannot finish checking in time is not returned.
    let Ok(checked) = validate_within(instance, &actions, budget) else {
        stats.time_s = budget.elapsed().as_secs_f64();
        stats.peak_rss_bytes = crate::plan::peak_rss_bytes();
        return Ok(Outcome {
            status: Status::TimeLimit,
            plan: None,
            stats,
        });
    };
    let summary = checked.map_err(|violation| SolveError {
        planner: config.name(),
        seed,
        violation,
    })?;
    stats.actions = summary.actions;
    stats.buffers = summary.buffers;
    stats.running_buffer = summary.running_buffer;
    stats.time_s = budget.elapsed().as_secs_f64();
    stats.peak_rss_bytes = crate::plan::peak_rss_bytes();
    Ok(Outcome {
        status: Status::Solved,
        plan: Some(Plan {
            actions,
            stats: stats.clone(),
        }),
        stats,
    })
}

/// Moves -> actions, the kind decided by whether the pose is the object's goal.
fn to_actions(instance: &Instance, moves: Vec<Move>) -> Vec<Action> {
    moves
        .into_iter()
        .map(|m| {
            let goal = instance.objects()[m.object].goal;
            let at_goal = instance.same_pose(m.object, &m.to, &goal);
            Action {
                object: m.object,
                // Snap to the exact goal so that files carry the goal pose bit for bit.
                to: if at_goal { goal } else { m.to },
                kind: if at_goal {
                    ActionKind::Goal
                } else {
                    ActionKind::Buffer
                },
            }
        })
        .collect()
}

/// Everything one planning run carries around.
pub(crate) struct Context<'a> {
    pub scene: Scene<'a>,
    pub config: &'a PlannerConfig,
    pub budget: &'a Budget,
    pub rng: Rng,
    pub primitive: PrimitivePlanner,
    pub generation: GenerationOptions,
    pub expansions: u64,
    pub tree_nodes: usize,
    /// Local-planner calls after which the current phase stops (the fallback takes over).
    pub expansion_cap: u64,
}

impl Context<'_> {
    /// OS: whole attempts from the start until one completes; partial progress is discarded.
    fn one_shot(&mut self, start: &Arrangement, goal: &Arrangement) -> Result<Vec<Move>, Status> {
        self.tree_nodes = 1;
        let attempts = self.config.one_shot_attempts_per_object.max(1) * start.len();
        for _ in 0..attempts.min(self.expansion_cap.min(self.config.max_expansions) as usize) {
            if self.budget.expired_precise() {
                return Err(Status::TimeLimit);
            }
            let a = self.local_plan(start, goal);
            if a.complete {
                return Ok(a.moves);
            }
        }
        if self.budget.expired_precise() {
            Err(Status::TimeLimit)
        } else {
            Err(Status::AttemptsExhausted)
        }
    }

    /// A uniformly random index below `n`.
    pub(crate) fn pick(&mut self, n: usize) -> usize {
        self.rng.random_range(0..n)
    }
}

/// Exact-bits key of an arrangement (tree nodes hold copies of start, goal and buffer
/// poses, so equal arrangements have equal bits).
pub(crate) fn key(arr: &Arrangement) -> Vec<u64> {
    arr.0
        .iter()
        .flat_map(|p| [p.x.to_bits(), p.y.to_bits(), p.theta.to_bits()])
        .collect()
}

/// A tree of arrangements; node 0 is the root; each node's edge leads from its parent.
pub(crate) struct Tree {
    pub nodes: Vec<Arrangement>,
    pub parent: Vec<usize>,
    pub edge: Vec<Vec<Move>>,
    index: HashMap<Vec<u64>, usize>,
}

impl Tree {
    pub(crate) fn new(root: Arrangement) -> Self {
        let mut index = HashMap::new();
        index.insert(key(&root), 0);
        Tree {
            nodes: vec![root],
            parent: vec![0],
            edge: vec![Vec::new()],
            index,
        }
    }

    pub(crate) fn find(&self, arr: &Arrangement) -> Option<usize> {
        self.index.get(&key(arr)).copied()
    }

    /// Adds a node unless an equal arrangement exists; returns (node, was new).
    pub(crate) fn add(&mut self, arr: Arrangement, parent: usize, moves: Vec<Move>) -> (usize, bool) {
        if let Some(k) = self.find(&arr) {
            return (k, false);
        }
        let k = self.nodes.len();
        self.index.insert(key(&arr), k);
        self.nodes.push(arr);
        self.parent.push(parent);
        self.edge.push(moves);
        (k, true)
    }

    /// Moves from the root to `node`.
    pub(crate) fn path_from_root(&self, mut node: usize) -> Vec<Move> {
        let mut edges = Vec::new();
        while node != 0 {
            edges.push(&self.edge[node]);
            node = self.parent[node];
        }
        edges.into_iter().rev().flatten().copied().collect()
    }

    /// Moves from `node` to the root: each edge replayed backwards.
    pub(crate) fn path_to_root(&self, node: usize) -> Vec<Move> {
        let mut out: Vec<Move> = self.path_from_root(node);
        out.reverse();
        for m in &mut out {
            std::mem::swap(&mut m.from, &mut m.to);
        }
        out
    }

    /// Node with the fewest objects at a different pose than `arr` (oldest on ties).
    pub(crate) fn nearest(&self, arr: &Arrangement) -> usize {
        let mut best = (usize::MAX, 0);
        for (k, a) in self.nodes.iter().enumerate() {
            let d = a.0.iter().zip(&arr.0).filter(|(p, q)| p != q).count();
            if d < best.0 {
                best = (d, k);
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ObjectSpec, Pose, Shape, Workspace};

    #[test]
    fn a_disc_turned_at_its_goal_costs_no_action() {
        // Disc 0 only differs in angle between start and goal; disc 1 really moves.
        let disc = |id, s: Pose, g: Pose| ObjectSpec {
            id,
            shape: Shape::Disc { radius: 1.0 },
            start: s,
            goal: g,
        };
        let ws = Workspace {
            width: 10.0,
            height: 4.0,
        };
        let inst = Instance::new(
            None,
            ws,
            vec![
                disc(0, Pose::new(2.0, 2.0, 0.0), Pose::new(2.0, 2.0, 1.3)),
                disc(1, Pose::new(5.0, 2.0, 0.2), Pose::new(8.0, 2.0, 0.9)),
            ],
        )
        .unwrap();
        for planner in ["RBM-SP-BST", "RO-SP-OS", "RBM-SP-BST-FB"] {
            let config: PlannerConfig = planner.parse().unwrap();
            let out = solve(&inst, &config, 0, &Budget::unlimited()).unwrap();
            let plan = out.plan.expect("solved");
            assert_eq!(plan.actions.len(), 1, "{planner}: {:?}", plan.actions);
            assert_eq!(plan.actions[0].object, 1);
            assert_eq!(plan.stats.lower_bound, 1, "{planner}");
        }
    }

    #[test]
    fn the_tolerance_stays_far_below_the_objects_in_a_very_tall_workspace() {
        // Objects of size ~100 in a 1000 x 1e9 workspace: 1e-7 x 1e9 would be 100.
        let o = |id, x: f64, gx: f64| ObjectSpec {
            id,
            shape: Shape::Rectangle {
                length: 100.0,
                width: 80.0,
            },
            start: Pose::new(x, 100.0, 0.0),
            goal: Pose::new(gx, 100.0, 0.0),
        };
        let ws = Workspace {
            width: 1000.0,
            height: 1e9,
        };
        let inst = Instance::new(None, ws, vec![o(0, 100.0, 300.0), o(1, 300.0, 100.0)]).unwrap();
        assert!(inst.tolerance() <= 1e-5 * 80.0 + 1e-15);
        // Two rectangles overlapping by 1 (far above the tolerance) are rejected.
        assert!(Instance::new(None, ws, vec![o(0, 100.0, 300.0), o(1, 199.0, 500.0)]).is_err());
        let config: PlannerConfig = "RO-SP-ST".parse().unwrap();
        let out = solve(
            &inst,
            &config,
            1,
            &Budget::with_time_limit(std::time::Duration::from_secs(5)),
        )
        .unwrap();
        assert_eq!(out.status, Status::Solved);
    }
}
