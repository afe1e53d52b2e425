//! From a search's moves to checked actions: the plan clean-up, moves turned into actions,
//! and the independent validator. Shared by `solve` (one plan) and `auto` (every candidate
//! plan, before it may replace the incumbent).

use crate::budget::Budget;
use crate::model::Instance;
use crate::plan::Move;
use crate::plan::{Action, ActionKind};
use crate::search;
use crate::validate::{Summary, Violation, validate_within};

/// What checking a candidate plan gave.
pub(crate) enum Checked {
    /// The plan is valid.
    Valid(Vec<Action>, Summary),
    /// The validator rejects the plan: a bug of the planner that made it.
    Invalid(Violation),
    /// The budget ran out before the check could finish.
    TimedOut,
}

/// Cleans `moves` up, turns them into actions and has the validator replay them.
pub(crate) fn check_moves(instance: &Instance, moves: Vec<Move>, budget: &Budget) -> Checked {
    check_actions(instance, cleaned_actions(instance, moves), budget)
}

/// The plan clean-up on `moves` (drop no-op moves, merge consecutive moves of one object),
/// as actions.
pub(crate) fn cleaned_actions(instance: &Instance, moves: Vec<Move>) -> Vec<Action> {
    to_actions(
        instance,
        search::cleanup::clean_up(moves, |o, a, b| instance.at_target(o, a, b)),
    )
}

/// Has the validator replay `actions` within `budget`.
pub(crate) fn check_actions(instance: &Instance, actions: Vec<Action>, budget: &Budget) -> Checked {
    match validate_within(instance, &actions, budget) {
        Err(_) => Checked::TimedOut,
        Ok(Err(v)) => Checked::Invalid(v),
        Ok(Ok(summary)) => Checked::Valid(actions, summary),
    }
}

/// Moves -> actions, the kind decided by whether the pose is the object's goal.
pub(crate) fn to_actions(instance: &Instance, moves: Vec<Move>) -> Vec<Action> {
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

/// Actions -> moves from `instance`'s start (the form the searches and the clean-up use).
pub(crate) fn to_moves(instance: &Instance, actions: &[Action]) -> Vec<Move> {
    let mut poses: Vec<_> = instance.objects().iter().map(|o| o.start).collect();
    actions
        .iter()
        .map(|a| {
            let from = std::mem::replace(&mut poses[a.object], a.to);
            Move {
                object: a.object,
                from,
                to: a.to,
            }
        })
        .collect()
}
