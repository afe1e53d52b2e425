//! The schedule validator (see the module's motion model and validity rules in `arms`).
//! SKELETON: to be implemented (issue 30).

use super::Schedule;
use crate::model::Instance;
use crate::plan::Action;

/// Facts about a valid schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleSummary {
    /// When the last arm is back home, seconds (recomputed).
    pub makespan: f64,
    /// Number of handoffs.
    pub handoffs: usize,
    /// Per arm, in arm order: the number of its actions.
    pub actions_per_arm: Vec<usize>,
    /// Per arm: the time it is busy (travelling, picking or placing), seconds.
    pub busy_s: Vec<f64>,
}

/// Why a schedule is invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScheduleViolationReason {
    /// Placeholder while the validator is written.
    #[error("{0}")]
    Other(String),
}

/// A schedule's first violation: the action (plan index) and object (id) when it concerns one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", match (.action, .object) {
    (Some(a), Some(o)) => format!("action {a} (object {o}): {}", .reason),
    (Some(a), None) => format!("action {a}: {}", .reason),
    _ => format!("{}", .reason),
})]
pub struct ScheduleViolation {
    /// Index of the offending action in the plan, when one.
    pub action: Option<usize>,
    /// Id of its object, when known.
    pub object: Option<u64>,
    /// What went wrong.
    pub reason: ScheduleViolationReason,
}

/// Checks `schedule` for the valid sequential plan `actions` on `instance` (every rule of the
/// `arms` module's documentation) and returns its summary or the first violation.
pub fn validate_schedule(
    instance: &Instance,
    actions: &[Action],
    schedule: &Schedule,
) -> Result<ScheduleSummary, ScheduleViolation> {
    let _ = (instance, actions, schedule);
    unimplemented!("skeleton: the schedule validator")
}
