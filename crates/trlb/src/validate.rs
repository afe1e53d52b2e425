//! The independent plan checker: replays a plan on an instance, the way an outside checker
//! would, sharing nothing with the planners but the overlap and containment kernels.
//!
//! It is deliberately brute force (every placement tested against every other object) so that
//! a bug in the planners' broad phase or bookkeeping cannot hide here.

use crate::geometry::{self, Footprint};
use crate::model::{Instance, Pose};
use crate::plan::{Action, ActionKind};

/// What is wrong with a plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ViolationReason {
    /// The action names an object index outside the instance.
    #[error("unknown object index {0}")]
    UnknownObject(usize),
    /// The target pose holds NaN or an infinity.
    #[error("target pose is not finite")]
    NonFinite,
    /// The placed footprint leaves the workspace.
    #[error("placed footprint sticks out of the workspace by {by:.6}")]
    Outside {
        /// Excursion in length units.
        by: f64,
    },
    /// The placed footprint overlaps another object.
    #[error("placed footprint overlaps object {other} by {depth:.6}")]
    Overlap {
        /// Id of the object hit.
        other: u64,
        /// Penetration depth.
        depth: f64,
    },
    /// `kind` says goal but the pose is not the goal, or the reverse.
    #[error("kind is {kind} but the pose {is} the object's goal")]
    WrongKind {
        /// The kind written in the plan.
        kind: &'static str,
        /// "is" or "is not".
        is: &'static str,
    },
    /// Objects not at their goal after the last action.
    #[error("after the last action, objects {0:?} are not at their goal")]
    NotAtGoal(Vec<u64>),
}

/// The first violation of a plan: where and what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", match (.action, .object) {
    (Some(a), Some(o)) => format!("action {a} (object {o}): {}", .reason),
    (Some(a), None) => format!("action {a}: {}", .reason),
    _ => format!("{}", .reason),
})]
pub struct Violation {
    /// Index of the offending action (`None` for a final-state violation).
    pub action: Option<usize>,
    /// Id of the moved object, when known.
    pub object: Option<u64>,
    /// What went wrong.
    pub reason: ViolationReason,
}

/// Facts about a valid plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Number of actions.
    pub actions: usize,
    /// Actions of kind buffer.
    pub buffers: usize,
    /// Ids of objects picked more than once.
    pub moved_more_than_once: Vec<u64>,
    /// Largest number of objects at neither their start nor their goal at once.
    pub running_buffer: usize,
}

/// Replays `actions` from the start arrangement and returns the first violation, or a
/// summary when every intermediate arrangement is feasible and the last one is the goal.
///
/// Complexity: O(actions x objects) narrow-phase tests (bounding boxes reject most).
pub fn validate(instance: &Instance, actions: &[Action]) -> Result<Summary, Violation> {
    let ws = instance.workspace();
    let tol = ws.tolerance();
    let objs = instance.objects();
    let n = objs.len();
    let mut poses: Vec<Pose> = objs.iter().map(|o| o.start).collect();
    let mut fps: Vec<Footprint> = (0..n).map(|i| instance.footprint(i, poses[i])).collect();
    let mut picks = vec![0usize; n];
    let mut buffers = 0;
    let mut running = 0;
    let off = |i: usize, p: &Pose| !p.approx_eq(&objs[i].start, tol) && !p.approx_eq(&objs[i].goal, tol);
    let mut in_buffer = 0usize;
    for (k, a) in actions.iter().enumerate() {
        let fail = |object: Option<u64>, reason| Violation {
            action: Some(k),
            object,
            reason,
        };
        let i = a.object;
        if i >= n {
            return Err(fail(None, ViolationReason::UnknownObject(i)));
        }
        let id = objs[i].id;
        if !a.to.is_finite() {
            return Err(fail(Some(id), ViolationReason::NonFinite));
        }
        let at_goal = a.to.approx_eq(&objs[i].goal, tol);
        match (a.kind, at_goal) {
            (ActionKind::Goal, false) => {
                return Err(fail(
                    Some(id),
                    ViolationReason::WrongKind {
                        kind: "goal",
                        is: "is not",
                    },
                ));
            }
            (ActionKind::Buffer, true) => {
                return Err(fail(
                    Some(id),
                    ViolationReason::WrongKind {
                        kind: "buffer",
                        is: "is",
                    },
                ));
            }
            _ => {}
        }
        let f = instance.footprint(i, a.to);
        let by = geometry::outside_by(&f, &ws);
        if by > tol {
            return Err(fail(Some(id), ViolationReason::Outside { by }));
        }
        for (j, g) in fps.iter().enumerate() {
            if j != i && geometry::overlaps(&f, g, tol) {
                let depth = geometry::overlap_depth(&f, g);
                return Err(fail(
                    Some(id),
                    ViolationReason::Overlap {
                        other: objs[j].id,
                        depth,
                    },
                ));
            }
        }
        if a.kind == ActionKind::Buffer {
            buffers += 1;
        }
        if off(i, &poses[i]) {
            in_buffer -= 1;
        }
        if off(i, &a.to) {
            in_buffer += 1;
        }
        running = running.max(in_buffer);
        picks[i] += 1;
        poses[i] = a.to;
        fps[i] = f;
    }
    let missing: Vec<u64> = (0..n)
        .filter(|&i| !poses[i].approx_eq(&objs[i].goal, tol))
        .map(|i| objs[i].id)
        .collect();
    if !missing.is_empty() {
        return Err(Violation {
            action: None,
            object: None,
            reason: ViolationReason::NotAtGoal(missing),
        });
    }
    Ok(Summary {
        actions: actions.len(),
        buffers,
        moved_more_than_once: (0..n).filter(|&i| picks[i] > 1).map(|i| objs[i].id).collect(),
        running_buffer: running,
    })
}
