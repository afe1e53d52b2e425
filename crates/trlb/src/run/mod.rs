//! What every planning run shares, TRLB's searches and the baselines alike: the run's
//! [`Run`] state (scene, budget, random numbers, work done), the [`Status`] it ends with, and
//! search trees of arrangements ([`Tree`]).
//!
//! `search` (the paper's planners) and `baselines` sit side by side over this module; `solve`
//! sits over all three.

#[cfg(test)]
mod tests;
mod tree;

pub(crate) use tree::Tree;

use rand::RngExt;

use crate::budget::{Budget, Limit, Work};
use crate::rng::Rng;
use crate::scene::Scene;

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
    /// The discrete search (`+fallback`, `optimal`) proved that no plan exists among the
    /// candidate poses of its finest resolution (not a proof that the instance has no plan).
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
