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
    #[error("placed footprint sticks out of the workspace by {}", crate::model::display_length(*.by))]
    Outside {
        /// Excursion in length units.
        by: f64,
    },
    /// The placed footprint overlaps another object.
    #[error("placed footprint overlaps object {other} by {}", crate::model::display_length(*.depth))]
    Overlap {
        /// Id of the object hit.
        other: u64,
        /// Penetration depth.
        depth: f64,
    },
    /// `kind` says goal but the pose is not the goal, or the reverse.
    #[error(
        "kind is {} but the pose {} the object's goal",
        kind.as_str(),
        if *kind == ActionKind::Goal { "is not" } else { "is" }
    )]
    WrongKind {
        /// The kind written in the plan (the pose is the goal exactly when it is `Buffer`).
        kind: ActionKind,
    },
    /// Objects not at their goal after the last action.
    #[error("after the last action, objects {} are not at their goal", id_list(.0))]
    NotAtGoal(Vec<u64>),
}

/// Ids for a message: `[1, 2, 3]`, the first ten and a count when there are more, so a
/// plan that leaves 2,000 objects off goal gives one short line.
fn id_list(ids: &[u64]) -> String {
    const SHOWN: usize = 10;
    let head: Vec<String> = ids.iter().take(SHOWN).map(u64::to_string).collect();
    if ids.len() > SHOWN {
        format!("[{}, ... and {} more]", head.join(", "), ids.len() - SHOWN)
    } else {
        format!("[{}]", head.join(", "))
    }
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
        if (a.kind == ActionKind::Goal) != at_goal {
            return Err(fail(Some(id), ViolationReason::WrongKind { kind: a.kind }));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_id_lists_are_cut_in_messages() {
        assert_eq!(id_list(&[1]), "[1]");
        let many: Vec<u64> = (0..2000).collect();
        assert_eq!(
            id_list(&many),
            "[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, ... and 1990 more]"
        );
    }
    use crate::model::{ObjectSpec, Shape, Workspace};

    /// Two unit discs that swap places in a 10 x 4 workspace.
    fn swap() -> Instance {
        let disc = |id, sx, gx| ObjectSpec {
            id,
            shape: Shape::Disc { radius: 1.0 },
            start: Pose::new(sx, 2.0, 0.0),
            goal: Pose::new(gx, 2.0, 0.0),
        };
        Instance::new(
            None,
            Workspace {
                width: 10.0,
                height: 4.0,
            },
            vec![disc(7, 2.0, 5.0), disc(9, 5.0, 2.0)],
        )
        .unwrap()
    }

    fn act(object: usize, x: f64, y: f64, kind: ActionKind) -> Action {
        Action {
            object,
            to: Pose::new(x, y, 0.0),
            kind,
        }
    }

    use ActionKind::{Buffer, Goal};

    fn check(actions: &[Action]) -> Result<Summary, Violation> {
        validate(&swap(), actions)
    }

    #[test]
    fn valid_swap_through_a_buffer() {
        let s = check(&[
            act(0, 8.5, 2.0, Buffer),
            act(1, 2.0, 2.0, Goal),
            act(0, 5.0, 2.0, Goal),
        ])
        .unwrap();
        assert_eq!((s.actions, s.buffers, s.running_buffer), (3, 1, 1));
        assert_eq!(s.moved_more_than_once, vec![7]);
    }

    #[test]
    fn each_violation_is_reported_with_its_action_and_object() {
        let cases: Vec<(Vec<Action>, Option<usize>, ViolationReason)> = vec![
            // Object 9 placed on object 7's start while 7 is still there.
            (
                vec![act(1, 2.5, 2.0, Buffer)],
                Some(0),
                ViolationReason::Overlap { other: 7, depth: 1.5 },
            ),
            // Outside the workspace by 0.5.
            (
                vec![act(0, 9.5, 2.0, Buffer)],
                Some(0),
                ViolationReason::Outside { by: 0.5 },
            ),
            // Left off its goal.
            (
                vec![act(0, 8.5, 2.0, Buffer), act(1, 2.0, 2.0, Goal)],
                None,
                ViolationReason::NotAtGoal(vec![7]),
            ),
            (
                vec![act(5, 8.5, 2.0, Buffer)],
                Some(0),
                ViolationReason::UnknownObject(5),
            ),
            (
                vec![act(0, f64::NAN, 2.0, Buffer)],
                Some(0),
                ViolationReason::NonFinite,
            ),
            (
                vec![act(0, 8.5, 2.0, Goal)],
                Some(0),
                ViolationReason::WrongKind { kind: Goal },
            ),
        ];
        for (plan, action, reason) in cases {
            let v = check(&plan).unwrap_err();
            assert_eq!(v.action, action, "{v}");
            match (&v.reason, &reason) {
                (
                    ViolationReason::Overlap { other: a, depth: d },
                    ViolationReason::Overlap { other: b, depth: e },
                ) => {
                    assert_eq!(a, b);
                    assert!((d - e).abs() < 1e-9, "{d} vs {e}");
                }
                (ViolationReason::Outside { by: a }, ViolationReason::Outside { by: b }) => {
                    assert!((a - b).abs() < 1e-9)
                }
                (got, want) => assert_eq!(got, want),
            }
        }
    }

    #[test]
    fn touching_is_allowed_and_messages_name_the_object() {
        // Disc 7 touching disc 9's start exactly (centres 2 apart) is not an overlap.
        let ok = check(&[act(0, 7.0, 2.0, Buffer)]).unwrap_err();
        assert!(matches!(ok.reason, ViolationReason::NotAtGoal(_)));
        let v = check(&[act(1, 2.5, 2.0, Buffer)]).unwrap_err();
        assert_eq!(
            v.to_string(),
            "action 0 (object 9): placed footprint overlaps object 7 by 1.500000"
        );
    }
}
