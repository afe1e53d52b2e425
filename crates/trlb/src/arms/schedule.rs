//! Schedulers: a valid sequential plan over the robot's arms (handoffs inserted where no arm
//! makes a move alone, [`super::handoff`]; the schedulers in [`super::list`]).

use super::handoff::{TRANSFERS, Transfers, insert_handoffs_with};
use super::list::{Job, list, naive, naive_parallel};
use super::{Schedule, ScheduleViolation, Scheduler};
use crate::execution::{self, Objective};
use crate::model::Instance;
use crate::plan::Action;
use crate::validate::Violation;

/// Why a plan cannot be scheduled over the robot's arms.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScheduleError {
    /// A pick or place point of the plan that no arm reaches.
    #[error("object {object}: no arm reaches the point ({x}, {y}) of its move")]
    Unreachable {
        /// Object id.
        object: u64,
        /// The point's x.
        x: f64,
        /// The point's y.
        y: f64,
    },
    /// A move that needs a handoff (no arm reaches both its pick and its place point) and
    /// has none: no chain of arms whose reach regions overlap joins its two ends
    /// (`overlap: false`), or (`overlap: true`, a move given no transfer either) no pose
    /// inside the overlap is free at that point of the plan.
    #[error(
        "object {object}: no single arm reaches both ends of its move and {}",
        if *.overlap { "no pose inside the overlap of the arms' reach is free for a handoff" } else { "the reach regions of the arms at its two ends do not overlap (no handoff possible)" }
    )]
    NoHandoffPose {
        /// Object id.
        object: u64,
        /// Whether some pair of arms' reach regions overlaps.
        overlap: bool,
    },
    /// An action (after the handoffs) that no arm makes alone: a bug of the handoff step.
    #[error("internal error: action {action} (object {object}) has no arm reaching both its points")]
    NoArm {
        /// Object id.
        object: u64,
        /// Index of the action in the plan with handoffs.
        action: usize,
    },
    /// No start of the next action keeps the arms `arm_separation` apart (an arm waiting
    /// where the other one must go, with nothing it may do first).
    #[error("object {object} (action {action}): no start keeps the arms at their separation")]
    NoSafeStart {
        /// Object id.
        object: u64,
        /// Index of the action in the plan with handoffs.
        action: usize,
    },
    /// The plan with handoffs was rejected by the validator: a bug.
    #[error("internal error: the plan with handoffs is invalid: {0}")]
    InvalidPlan(Violation),
    /// The schedule was rejected by the schedule validator: a bug.
    #[error("internal error: the schedule is invalid: {0}")]
    Invalid(ScheduleViolation),
}

impl ScheduleError {
    /// True when the plan or the robot is at fault (not trlb's bug).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            ScheduleError::Unreachable { .. }
                | ScheduleError::NoHandoffPose { .. }
                | ScheduleError::NoSafeStart { .. }
        )
    }
}

/// `actions` (a valid sequential plan of `instance`) over the robot's arms by `scheduler`:
/// the plan with handoffs inserted where needed (still a valid sequential plan) and its
/// schedule, which has passed [`super::validate_schedule`].
pub fn schedule(
    instance: &Instance,
    actions: &[Action],
    scheduler: Scheduler,
) -> Result<(Vec<Action>, Schedule), ScheduleError> {
    let (actions, schedule) = unchecked(instance, actions, scheduler, true)?;
    super::validate_schedule(instance, &actions, &schedule).map_err(ScheduleError::Invalid)?;
    Ok((actions, schedule))
}

/// [`schedule`] without the final validation (`search`: the list scheduler's local search).
pub(crate) fn unchecked(
    instance: &Instance,
    actions: &[Action],
    scheduler: Scheduler,
    search: bool,
) -> Result<(Vec<Action>, Schedule), ScheduleError> {
    unchecked_with(instance, actions, scheduler, search, TRANSFERS)
}

/// [`unchecked`] with the handoffs made by `transfers` (the measurement compares the
/// policies).
pub(crate) fn unchecked_with(
    instance: &Instance,
    actions: &[Action],
    scheduler: Scheduler,
    search: bool,
    transfers: Transfers,
) -> Result<(Vec<Action>, Schedule), ScheduleError> {
    let (actions, marks) = insert_handoffs_with(instance, actions, transfers)?;
    let job = Job::new(instance, &actions, &marks)?;
    let schedule = match scheduler {
        Scheduler::Naive => naive(&job)?,
        Scheduler::NaiveParallel => naive_parallel(&job)?,
        Scheduler::List => list(&job, search)?,
    };
    Ok((actions, schedule))
}

/// The makespan the list scheduler (without its local search) gives `actions`: what `auto`
/// and the travel pass compare under `@makespan`; infinite when the plan cannot be scheduled.
/// With one arm, the plan's execution time (the makespan of the plan's order without waits).
pub(crate) fn makespan_of(instance: &Instance, actions: &[Action]) -> f64 {
    if instance.robot().arm_list().len() < 2 {
        return crate::execution::execution_time(instance, actions, instance.robot());
    }
    unchecked(instance, actions, Scheduler::List, false).map_or(f64::INFINITY, |(_, s)| s.makespan)
}

// The objectives' cost lives here, above `execution` (which defines `Objective` and the
// single-arm figures) and beside the scheduler the makespan needs: `execution` must not
// depend on `arms`.
impl Objective {
    /// The plan's cost under this objective, lower is better: `(primary, actions)`, compared
    /// lexicographically (actions break ties).
    pub fn cost(&self, instance: &Instance, actions: &[Action]) -> (f64, usize) {
        let robot = instance.robot();
        let primary = match self {
            Objective::Actions => actions.len() as f64,
            Objective::Travel => execution::travel(instance, actions, robot),
            Objective::Time => execution::execution_time(instance, actions, robot),
            Objective::Weighted => execution::weighted_actions(instance, actions),
            Objective::Makespan => makespan_of(instance, actions),
        };
        (primary, actions.len())
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
