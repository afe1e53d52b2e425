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

use crate::budget::{Budget, Limit, Work};
use crate::plan::{Action, Improvement};
use crate::rng::Rng;
use crate::scene::Scene;
use crate::validate::{Summary, Violation};

/// The best plan of a run and how it was found.
pub(crate) struct Best {
    pub actions: Vec<Action>,
    pub summary: Summary,
    /// Every plan that became the incumbent, first to last (each better for the run's
    /// objective than the one before).
    pub trace: Vec<Improvement>,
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
    /// The one-shot planner used all its attempts, MCTS its iterations, or MCTS found every
    /// action impossible.
    AttemptsExhausted,
    /// The `+fallback` search proved that no plan exists among the candidate poses of its
    /// finest resolution (not a proof that the instance has no plan).
    NoPlanAtResolution,
}

impl Status {
    /// Every status, in documentation order.
    pub const ALL: [Status; 6] = [
        Status::Solved,
        Status::TimeLimit,
        Status::ExpansionLimit,
        Status::NodeLimit,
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
            Limit::Time => Status::TimeLimit,
            Limit::Expansions => Status::ExpansionLimit,
            Limit::Nodes => Status::NodeLimit,
            Limit::Iterations => Status::AttemptsExhausted,
        }
    }
}

/// A name that is not the [`Status::as_str`] of any status.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown status {0:?} (expected solved, time_limit, expansion_limit, node_limit, attempts_exhausted or no_plan_at_resolution)"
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

/// The state of one planning run that every search shares.
pub(crate) struct Run<'a> {
    pub scene: Scene<'a>,
    /// The limits in force (a phase of the run may narrow them).
    pub budget: Budget,
    pub rng: Rng,
    /// Work done so far, as the budget counts it.
    pub work: Work,
    /// Strongly connected components of two or more objects the primitive planner solved,
    /// over all its calls, and how many of them exactly (see `Stats::components`).
    pub components: (usize, usize),
}

impl<'a> Run<'a> {
    pub(crate) fn new(scene: Scene<'a>, budget: Budget, rng: Rng) -> Self {
        Run {
            scene,
            budget,
            rng,
            work: Work::default(),
            components: (0, 0),
        }
    }

    /// The one limit check of every search: `Some(status)` when the run must stop now. The
    /// scene's collision-check cap ([`Scene::set_check_cap`]) reads as
    /// [`Status::ExpansionLimit`] (a work cap of the phase).
    pub(crate) fn limit(&self) -> Option<Status> {
        let over_checks = self.scene.over_check_cap();
        self.budget
            .check(&self.work, self.scene.instance.len())
            .map(Status::from)
            .or(over_checks.then_some(Status::ExpansionLimit))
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
