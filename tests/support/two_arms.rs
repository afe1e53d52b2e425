//! A small two-arm instance and a hand-made schedule of a plan for it (issue 30), shared by
//! the tests of the plan file (trlb-io), the Gantt chart (trlb-render), the player and
//! `trlb check` (trlb-cli): built by hand, so those tests need no scheduler.
//!
//! Included with `#[path]`, like `sources.rs`. A 12 x 6 table, no unit (the placeholder
//! speed 0.5 units/s, picks and places of 1 s), arm 0 standing at the middle of the left
//! edge and arm 1 at the middle of the right edge, each reaching 7.5 units around its base.
//! Object 1 goes from the left end to the right end through a handoff in the overlap (arm 0
//! places it at (6, 1), arm 1 takes it on), object 3 is arm 0's, object 2 arm 1's; arm 1 waits
//! 1.4 s before taking object 1 on, so its row has an idle gap.

#![allow(dead_code)] // each test crate uses part of it

use trlb::arms::{Schedule, Scheduler, Timing};
use trlb::{Action, ActionKind, Arm, Instance, ObjectSpec, Pose, Reach, Shape, Workspace};

/// The two-arm instance (see the module's documentation).
pub fn two_arm_instance() -> Instance {
    let disc = |id: u64, start: (f64, f64), goal: (f64, f64)| ObjectSpec {
        id,
        shape: Shape::Disc { radius: 0.5 },
        start: Pose::new(start.0, start.1, 0.0),
        goal: Pose::new(goal.0, goal.1, 0.0),
        weight: 1.0,
    };
    let objects = vec![
        disc(1, (1.0, 3.0), (11.0, 3.0)),
        disc(2, (10.0, 5.0), (8.0, 1.0)),
        disc(3, (2.0, 5.0), (3.0, 1.0)),
    ];
    let inst = Instance::new(
        Some("two arms, one handoff".into()),
        Workspace {
            width: 12.0,
            height: 6.0,
        },
        objects,
    )
    .expect("a valid instance");
    let arm = |at: (f64, f64)| Arm {
        base: at,
        home: at,
        reach: Reach::Radius { min: 0.0, max: 7.5 },
        speed: None,
        pick_s: None,
        place_s: None,
    };
    let mut robot = inst.robot().clone();
    robot.arms = vec![arm((0.0, 3.0)), arm((12.0, 3.0))];
    inst.with_robot(robot).expect("both arms fit")
}

/// The plan's four actions: object 1 to the handoff buffer (6, 1), object 2 to its goal,
/// object 3 to its goal, object 1 from the buffer to its goal.
pub fn two_arm_actions(inst: &Instance) -> Vec<Action> {
    let goal = |i: usize| goal_action(inst, i);
    vec![
        Action {
            object: 0,
            to: Pose::new(6.0, 1.0, 0.0),
            kind: ActionKind::Buffer,
        },
        goal(1),
        goal(2),
        goal(0),
    ]
}

/// The plan's schedule: arm 0 makes actions 0 (the handoff) and 2, arm 1 actions 1 and 3
/// (after a 1.4 s wait); the times follow the motion model of `trlb::arms`.
pub fn two_arm_schedule() -> Schedule {
    let d = |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
    // Leave `from` at `start`, pick at `pick`, place at `place`: the end of the place.
    let end = |start: f64, from, pick, place| start + d(from, pick) / 0.5 + 1.0 + d(pick, place) / 0.5 + 1.0;
    let (home0, home1) = ((0.0, 3.0), (12.0, 3.0));
    let e0 = end(0.0, home0, (1.0, 3.0), (6.0, 1.0));
    let e1 = end(0.0, home1, (10.0, 5.0), (8.0, 1.0));
    let e2 = end(e0, (6.0, 1.0), (2.0, 5.0), (3.0, 1.0));
    let s3 = e1 + 1.4;
    let e3 = end(s3, (8.0, 1.0), (6.0, 1.0), (11.0, 3.0));
    let timing = |arm: usize, start: f64, end: f64, handoff: bool| Timing {
        arm,
        start,
        end,
        handoff,
        retreat: false,
    };
    Schedule {
        timing: vec![
            timing(0, 0.0, e0, true),
            timing(1, 0.0, e1, false),
            timing(0, e0, e2, false),
            timing(1, s3, e3, false),
        ],
        // Arm 0 is home last, from object 3's goal (3, 1).
        makespan: (e2 + d((3.0, 1.0), home0) / 0.5).max(e3 + d((11.0, 3.0), home1) / 0.5),
        scheduler: Scheduler::List,
    }
}

/// The same objects with object 1 handed over directly (ours, issue 30): held by arm 0 at
/// the transfer point (6, 3), taken over by arm 1 and placed at its goal, then objects 2 and
/// 3 to their goals. Its schedule comes from the scheduler (`trlb::arms::schedule`).
pub fn two_arm_transfer_actions(inst: &Instance) -> Vec<Action> {
    let goal = |i: usize| goal_action(inst, i);
    vec![
        Action {
            object: 0,
            to: Pose::new(6.0, 3.0, 0.0),
            kind: ActionKind::Handover,
        },
        goal(0),
        goal(1),
        goal(2),
    ]
}

/// Object `i` (an index) to its goal.
fn goal_action(inst: &Instance, i: usize) -> Action {
    Action {
        object: i,
        to: inst.objects()[i].goal,
        kind: ActionKind::Goal,
    }
}
