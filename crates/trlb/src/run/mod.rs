//! What every planning run shares, TRLB's searches and the baselines alike: the run's
//! [`Run`] state (scene, budget, random numbers, work done), the [`Status`] it ends with, and
//! search trees of arrangements ([`Tree`]), and what a planner ends with: the best plan and
//! its trace ([`Best`]) or why there is none ([`Stop`]).
//!
//! `search` (the paper's planners) and `baselines` sit side by side over this module; `solve`
//! sits over all three.

#[cfg(test)]
mod tests;
mod tree;

pub(crate) use tree::Tree;

use rand::RngExt;

use crate::budget::{Budget, Limit};
use crate::plan::{Action, Improvement};
use crate::rng::{Rng, rng_from_seed};
use crate::scene::Scene;
use crate::validate::{Summary, Violation};

/// The best plan of a run and how it was found.
pub(crate) struct Best {
    pub actions: Vec<Action>,
    pub summary: Summary,
    /// Every plan that became the incumbent, first to last (each better for the run's
    /// objective than the one before).
    pub trace: Vec<Improvement>,
    /// What the discrete search proved about a plan of this length (`optimal`, and `auto`
    /// when its optimal-search step proved its plan shortest among candidates); `None`: nothing.
    pub claim: Option<Claim>,
}

/// What the discrete search (`search/discrete.rs`) proved about a plan, over the candidate
/// poses of one refinement level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Claim {
    /// The refinement level (index into the levels) the claim is about.
    pub level: usize,
    /// No plan over that level's candidates has fewer actions than the plan.
    pub optimal: bool,
    /// No plan over that level's candidates has fewer actions than this (the plan's length
    /// when `optimal`; otherwise the least `g + h` of the A* frontier when the search ended).
    pub lower_bound: usize,
}

/// Why a planner (a search, a baseline, `auto`) ends without a plan.
pub(crate) enum Stop {
    /// No plan within the budget, or none exists for any member.
    NoPlan(Status),
    /// A planner (named: a member, an operator, a pass) produced a plan the validator
    /// rejects: a bug, reported as a `SolveError`, never returned.
    Invalid(Violation, String),
}

/// Why a planning run ended without a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// A plan was found (and validated).
    Solved,
    /// The time limit was reached.
    TimeLimit,
    /// The expansion cap was reached.
    ExpansionLimit,
    /// The search reached its node cap (memory bound).
    NodeLimit,
    /// The collision-test cap (`Budget::max_checks`) was reached.
    CheckLimit,
    /// The cap on states of the searches inside local-planner calls (`Budget::max_states`:
    /// RBM's running-buffer search, PP's unlabeled search) was reached.
    StateLimit,
    /// The run was cancelled (`Budget::with_cancel`: Ctrl-C in Python, SIGINT or SIGTERM in
    /// the CLI).
    Cancelled,
    /// The one-shot planner used all its attempts, MCTS its iterations, or MCTS found every
    /// action impossible.
    AttemptsExhausted,
    /// The discrete search (`+fallback`, `optimal`) proved that no plan exists among the
    /// candidate poses of its finest resolution (not a proof that the instance has no plan).
    NoPlanAtResolution,
}

impl Status {
    /// Every status, in documentation order.
    pub const ALL: [Status; 9] = [
        Status::Solved,
        Status::TimeLimit,
        Status::ExpansionLimit,
        Status::NodeLimit,
        Status::CheckLimit,
        Status::StateLimit,
        Status::Cancelled,
        Status::AttemptsExhausted,
        Status::NoPlanAtResolution,
    ];

    /// Short machine-readable name (`solved`, `time_limit`, ...).
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::TimeLimit => "time_limit",
            Status::ExpansionLimit => "expansion_limit",
            Status::NodeLimit => "node_limit",
            Status::CheckLimit => "check_limit",
            Status::StateLimit => "state_limit",
            Status::Cancelled => "cancelled",
            Status::AttemptsExhausted => "attempts_exhausted",
            Status::NoPlanAtResolution => "no_plan_at_resolution",
        }
    }

    /// A sentence for users.
    pub fn describe(&self) -> &'static str {
        match self {
            Status::Solved => "a plan was found",
            Status::TimeLimit => "no plan found within the time limit",
            Status::ExpansionLimit => "no plan found within the expansion limit",
            Status::NodeLimit => "no plan found before the search trees reached their node limit",
            Status::CheckLimit => "no plan found within the collision-test limit",
            Status::StateLimit => "no plan found within the search-state limit",
            Status::Cancelled => "cancelled before a plan was found",
            Status::AttemptsExhausted => "no plan found in the allowed attempts (one-shot, MCTS iterations)",
            Status::NoPlanAtResolution => {
                "no plan exists among the candidate poses tried (finest resolution)"
            }
        }
    }
}

impl From<Limit> for Status {
    fn from(l: Limit) -> Status {
        match l {
            Limit::Cancelled => Status::Cancelled,
            Limit::Time => Status::TimeLimit,
            Limit::Expansions => Status::ExpansionLimit,
            Limit::Nodes => Status::NodeLimit,
            Limit::Iterations => Status::AttemptsExhausted,
            Limit::Checks => Status::CheckLimit,
            Limit::States => Status::StateLimit,
        }
    }
}

/// A name that is not the [`Status::as_str`] of any status.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown status {0:?} (expected solved, time_limit, expansion_limit, node_limit, check_limit, state_limit, cancelled, attempts_exhausted or no_plan_at_resolution)"
)]
pub struct UnknownStatus(pub String);

/// Parses the names written by [`Status::as_str`] (files hold statuses by these names).
impl std::str::FromStr for Status {
    type Err = UnknownStatus;

    fn from_str(s: &str) -> Result<Status, UnknownStatus> {
        Status::ALL
            .into_iter()
            .find(|x| x.as_str() == s)
            .ok_or_else(|| UnknownStatus(s.to_string()))
    }
}

/// The state of one planning run (or of one attempt within it) that every search shares.
pub(crate) struct Run<'a> {
    pub scene: &'a Scene<'a>,
    /// The limits in force, counted on the scene's meter (the work done: `budget.spent()`).
    pub budget: Budget,
    pub rng: Rng,
    /// Strongly connected components of two or more objects the primitive planner solved,
    /// over all its calls, and how many of them exactly (see `Stats::components`).
    pub components: (usize, usize),
}

impl<'a> Run<'a> {
    /// A run on `scene` within `budget`'s limits, counted on the scene's meter from now.
    pub(crate) fn new(scene: &'a Scene<'a>, budget: &Budget, rng: Rng) -> Self {
        Run {
            scene,
            budget: budget.metered(scene.meter()),
            rng,
            components: (0, 0),
        }
    }

    /// A run for one attempt within this one: the same scene, `budget` (a child of this
    /// run's), a generator seeded from this run's. Its work is counted on the same meter.
    pub(crate) fn attempt(&mut self, budget: Budget) -> Run<'a> {
        let rng = rng_from_seed(self.rng.random());
        Run {
            scene: self.scene,
            budget,
            rng,
            components: (0, 0),
        }
    }

    /// A run for one attempt within this one with its own `seed` (not a draw from this run's
    /// generator): `auto`'s seed line ([`crate::config::AutoConfig::seed_line`]), the attempt
    /// a member run alone with that seed would make. [`Run::absorb_work`] takes it back and
    /// leaves this run's generator where it was.
    pub(crate) fn attempt_with_seed(&self, budget: Budget, seed: u64) -> Run<'a> {
        Run {
            scene: self.scene,
            budget,
            rng: rng_from_seed(seed),
            components: (0, 0),
        }
    }

    /// Takes back an attempt of [`Run::attempt_with_seed`]: its components, not its generator
    /// (the run's own draws go on as if it had not been made, so the planner seed keeps
    /// deciding every other attempt).
    pub(crate) fn absorb_work(&mut self, attempt: Run<'a>) {
        self.components.0 += attempt.components.0;
        self.components.1 += attempt.components.1;
    }

    /// A run for one phase of this one: the same scene, `budget` (a child of this run's),
    /// and this run's generator going on where it is (unlike [`Run::attempt`], no fresh
    /// seed: the draws are those the phase would make in this run). [`Run::absorb`] takes it
    /// back, generator included.
    pub(crate) fn phase(&self, budget: Budget) -> Run<'a> {
        Run {
            scene: self.scene,
            budget,
            rng: self.rng.clone(),
            components: (0, 0),
        }
    }

    /// Takes back an `attempt` made by [`Run::attempt`] (or a [`Run::phase`]) once it ended: its components are
    /// added to this run's, and this run's generator goes on from the attempt's (so the next
    /// attempt's seed depends on this one's draws, as it always did: same seed, same plans).
    pub(crate) fn absorb(&mut self, attempt: Run<'a>) {
        self.rng = attempt.rng;
        self.components.0 += attempt.components.0;
        self.components.1 += attempt.components.1;
    }

    /// The one limit check of every search: `Some(status)` when the run must stop now.
    pub(crate) fn limit(&self) -> Option<Status> {
        self.budget.check(self.scene.instance.len()).map(Status::from)
    }

    /// The nodes the search holds now.
    pub(crate) fn set_nodes(&self, n: usize) {
        self.budget.meter().set_nodes(n);
    }

    /// One local-planner call (or a state expanded, a baseline's expansion).
    pub(crate) fn expansion(&self) {
        self.budget.meter().expansion();
    }

    /// For a bidirectional search, before it makes its two roots: `NodeLimit` when the node
    /// cap cannot hold them (a cap of 1), so no search ever holds more nodes than its cap.
    pub(crate) fn room_for_two_roots(&self) -> Result<(), Status> {
        if let Some(s) = self.limit() {
            return Err(s);
        }
        if self.budget.node_cap(self.scene.instance.len()) < 2 {
            return Err(Status::NodeLimit);
        }
        Ok(())
    }

    /// A uniformly random index below `n`.
    pub(crate) fn pick(&mut self, n: usize) -> usize {
        self.rng.random_range(0..n)
    }
}
