//! Schedulers: a valid sequential plan over the robot's arms (handoffs inserted where no arm
//! makes a move alone). SKELETON: to be implemented (issue 30).

use super::{Schedule, Scheduler};
use crate::model::Instance;
use crate::plan::Action;

/// Why a plan cannot be scheduled over the robot's arms.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScheduleError {
    /// Placeholder while the schedulers are written.
    #[error("{0}")]
    Other(String),
}

/// `actions` (a valid sequential plan of `instance`) over the robot's arms by `scheduler`:
/// the plan with handoffs inserted where needed (still a valid sequential plan) and its
/// schedule, which has passed [`super::validate_schedule`].
pub fn schedule(
    instance: &Instance,
    actions: &[Action],
    scheduler: Scheduler,
) -> Result<(Vec<Action>, Schedule), ScheduleError> {
    let _ = (instance, actions, scheduler);
    unimplemented!("skeleton: the schedulers")
}
