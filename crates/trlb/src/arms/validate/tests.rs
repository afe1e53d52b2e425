//! Hand-built schedules on a small two-sided table (H = 10, o = 0.5: W = 13.33, arm 0 reaches
//! x <= 10, arm 1 x >= 3.33): a valid one passes, each edit is refused with its reason.

use super::*;
use crate::arms::{Scheduler, two_sided};
use crate::fixtures::disc;
use crate::model::Instance;
use crate::plan::ActionKind::{Buffer, Goal};
use crate::types::{Arm, Reach};

/// Discs of radius 1: A (id 1) and B (2) only arm 0 resp. arm 1 reaches; C (3) from (5, 5) to
/// E's start (8, 5); E (4) from there to (11.5, 5), only arm 1's; D (5) across the strip.
fn table(extra_arm: bool) -> Instance {
    let (ws, mut arms) = two_sided(10.0, 0.5).unwrap();
    if extra_arm {
        // A third arm above the middle of the table reaching the strip.
        arms.push(Arm::at(
            (ws.width / 2.0, 10.0),
            Reach::Polygon {
                points: vec![[10.0 / 3.0, 0.0], [10.0, 0.0], [10.0, 10.0], [10.0 / 3.0, 10.0]],
            },
        ));
    }
    let objects = vec![
        disc(1, (2.0, 2.0), (2.0, 8.0)),
        disc(2, (11.5, 2.0), (11.5, 8.0)),
        disc(3, (5.0, 5.0), (8.0, 5.0)),
        disc(4, (8.0, 5.0), (11.5, 5.0)),
        disc(5, (6.5, 8.5), (6.5, 1.5)),
    ];
    let inst = Instance::new(None, ws, objects).unwrap();
    let mut robot = inst.robot().clone();
    (robot.speed, robot.speed_given, robot.pick_s, robot.place_s) = (1.0, true, 1.0, 1.0);
    (robot.arms, robot.arm_separation) = (arms, 1.0);
    inst.with_robot(robot).unwrap()
}

fn to(inst: &Instance, id: u64, x: f64, y: f64) -> Action {
    let object = inst.index_of(id).unwrap();
    let goal = inst.objects()[object].goal;
    let kind = if (goal.x, goal.y) == (x, y) { Goal } else { Buffer };
    Action {
        object,
        to: Pose::new(x, y, 0.0),
        kind,
    }
}

fn goal(inst: &Instance, id: u64) -> Action {
    let g = inst.objects()[inst.index_of(id).unwrap()].goal;
    to(inst, id, g.x, g.y)
}

/// When an action starts: at a time, or when its arm's previous action (in the plan's order)
/// ends.
#[derive(Clone, Copy)]
enum Start {
    At(f64),
    AfterArm,
}

/// The schedule of `actions` with `(arm, start, handoff)` per action, ends and makespan by
/// the motion model (the validator's own `step_times` and `arm_paths`).
fn timed(inst: &Instance, actions: &[Action], plan: &[(usize, Start, bool)]) -> Schedule {
    let mut timing: Vec<Timing> = Vec::new();
    for (k, &(arm, start, handoff)) in plan.iter().enumerate() {
        let start = match start {
            Start::At(t) => t,
            Start::AfterArm => timing
                .iter()
                .filter(|t| t.arm == arm)
                .map(|t| t.end)
                .fold(0.0, f64::max),
        };
        timing.push(Timing {
            arm,
            start,
            end: 0.0,
            handoff,
            retreat: false,
        });
        let steps = step_times(inst, &actions[..=k], &timing);
        for (t, s) in timing.iter_mut().zip(&steps) {
            t.end = s.end;
        }
    }
    let mut s = Schedule {
        timing,
        makespan: 0.0,
        scheduler: Scheduler::List,
    };
    s.makespan = arm_paths(inst, actions, &s).1;
    s
}

/// The plan E, C, A, B, D (every object straight to its goal).
fn plan(inst: &Instance) -> Vec<Action> {
    [4, 3, 1, 2, 5].iter().map(|&id| goal(inst, id)).collect()
}

/// Arm 1: E, then B; arm 0: A, then C (E lifted long before), then D.
fn valid(inst: &Instance, actions: &[Action]) -> Schedule {
    use Start::AfterArm as Next;
    timed(
        inst,
        actions,
        &[
            (1, Start::At(0.0), false),
            (0, Start::At(11.606), false),
            (0, Start::At(0.0), false),
            (1, Next, false),
            (0, Next, false),
        ],
    )
}

fn refused(inst: &Instance, actions: &[Action], s: &Schedule) -> ScheduleViolation {
    validate_schedule(inst, actions, s).expect_err("the edited schedule must be refused")
}

#[test]
fn a_valid_two_arm_schedule_passes_with_its_summary() {
    let inst = table(false);
    let actions = plan(&inst);
    let s = valid(&inst, &actions);
    let sum = validate_schedule(&inst, &actions, &s).unwrap();
    assert_eq!(sum.actions_per_arm, vec![3, 2]);
    assert_eq!(sum.handoffs, 0);
    assert_eq!(sum.makespan, s.makespan);
    // Arm 1 works without waiting from 0 to its return home: busy all along.
    let arm1_home = s.timing[3].end + (11.5f64 - 40.0 / 3.0).hypot(3.0);
    assert!((sum.busy_s[1] - arm1_home).abs() < 1e-9, "{:?}", sum.busy_s);
    assert!(sum.busy_s[0] < sum.makespan);
}

#[test]
fn arms_that_cross_are_refused_naming_them_and_the_time() {
    let inst = table(false);
    let actions = plan(&inst);
    use Start::AfterArm as Next;
    // Arm 1 takes C from (5, 5) to (8, 5) while arm 0 carries D down x = 6.5.
    let s = timed(
        &inst,
        &actions,
        &[
            (1, Start::At(0.0), false),
            (1, Next, false),
            (0, Start::At(0.0), false),
            (1, Next, false),
            (0, Next, false),
        ],
    );
    let v = refused(&inst, &actions, &s);
    match v.reason {
        ScheduleViolationReason::ArmsTooClose {
            a: 0,
            b: 1,
            distance,
            time,
            ..
        } => assert!(distance < 1.0 && time > 17.0, "{v}"),
        _ => panic!("{v}"),
    }
    assert_eq!(
        v.to_string(),
        "arms 0 and 1 come 0.565622 apart at 20.233288588933018 s, closer than the arm separation 1.000000"
    );
    // The same schedule passes when the arms may come that close.
    let mut robot = inst.robot().clone();
    robot.arm_separation = 0.0;
    let loose = inst.clone().with_robot(robot).unwrap();
    assert!(validate_schedule(&loose, &actions, &s).is_ok());
}

#[test]
fn a_place_on_a_spot_not_yet_freed_is_refused_naming_both_objects_and_the_time() {
    let inst = table(false);
    let actions = plan(&inst);
    use Start::AfterArm as Next;
    // C placed on E's start at t = 9 (0 + 5 travel + 1 pick + 3 carry); E lifted at 11.33.
    let s = timed(
        &inst,
        &actions,
        &[
            (1, Start::At(5.0), false),
            (0, Start::At(0.0), false),
            (0, Next, false),
            (1, Next, false),
            (0, Next, false),
        ],
    );
    let v = refused(&inst, &actions, &s);
    assert_eq!((v.action, v.object), (Some(1), Some(3)), "{v}");
    assert!(
        matches!(v.reason, ScheduleViolationReason::PlaceOnStanding { other: 4, time, .. } if (time - 9.0).abs() < 1e-12),
        "{v}"
    );
    assert_eq!(
        v.to_string(),
        "action 1 (object 3): places its object at 9 s on object 4, which stands there then (penetration depth 2.000000)"
    );
}

#[test]
fn an_arm_that_does_not_reach_is_refused() {
    let inst = table(false);
    let actions = plan(&inst);
    let mut plan = [(1, Start::At(0.0), false); 5];
    plan[2] = (1, Start::At(100.0), false); // A, at x = 2, on the right arm
    plan[1] = (1, Start::At(50.0), false);
    plan[3] = (1, Start::At(200.0), false);
    plan[4] = (1, Start::At(300.0), false);
    let v = refused(&inst, &actions, &timed(&inst, &actions, &plan));
    assert_eq!(v.action, Some(2), "{v}");
    assert_eq!(
        v.to_string(),
        "action 2 (object 1): pick point (2, 2) is out of arm 1's reach by 1.333333"
    );
    let mut s = valid(&inst, &actions);
    s.timing[0].arm = 2;
    let v = refused(&inst, &actions, &s);
    assert_eq!(v.reason, ScheduleViolationReason::UnknownArm { arm: 2, arms: 2 });
}

#[test]
fn overlapping_actions_of_one_arm_are_refused() {
    let inst = table(false);
    let actions = plan(&inst);
    let mut s = valid(&inst, &actions);
    // C on arm 0 starts at 5, while A (0 to 11.6) is under way.
    s.timing[1].start = 5.0;
    let s = timed(
        &inst,
        &actions,
        &s.timing
            .iter()
            .map(|t| (t.arm, Start::At(t.start), t.handoff))
            .collect::<Vec<_>>(),
    );
    let v = refused(&inst, &actions, &s);
    assert_eq!(v.action, Some(1), "{v}");
    assert!(
        matches!(
            v.reason,
            ScheduleViolationReason::ArmBusy { arm: 0, other: 2, .. }
        ),
        "{v}"
    );
}

#[test]
fn a_wrong_end_or_makespan_is_refused() {
    let inst = table(false);
    let actions = plan(&inst);
    let mut s = valid(&inst, &actions);
    s.timing[3].end += 1e-6;
    let v = refused(&inst, &actions, &s);
    assert_eq!(v.action, Some(3));
    assert!(
        matches!(v.reason, ScheduleViolationReason::WrongEnd { .. }),
        "{v}"
    );
    assert!(v.to_string().contains("relative tolerance 1e-9"), "{v}");
    // Within the tolerance it passes.
    let mut s = valid(&inst, &actions);
    s.timing[3].end *= 1.0 + 1e-12;
    assert!(validate_schedule(&inst, &actions, &s).is_ok());
    s.makespan += 0.5;
    let v = refused(&inst, &actions, &s);
    assert!(
        matches!(v.reason, ScheduleViolationReason::WrongMakespan { .. }),
        "{v}"
    );
}

#[test]
fn an_objects_actions_must_not_overlap_and_follow_the_plan() {
    let inst = table(false);
    // C to a buffer at (5, 2), E away, C to its goal.
    let actions = vec![
        to(&inst, 3, 5.0, 2.0),
        goal(&inst, 4),
        goal(&inst, 3),
        goal(&inst, 1),
        goal(&inst, 2),
        goal(&inst, 5),
    ];
    let s = timed(
        &inst,
        &actions,
        &[
            (0, Start::At(0.0), false),
            (1, Start::At(30.0), false),
            (1, Start::At(2.0), false),
            (0, Start::AfterArm, false),
            (1, Start::AfterArm, false),
            (0, Start::AfterArm, false),
        ],
    );
    let v = refused(&inst, &actions, &s);
    assert_eq!((v.action, v.object), (Some(2), Some(3)), "{v}");
    assert!(
        matches!(v.reason, ScheduleViolationReason::ObjectOrder { previous: 0, .. }),
        "{v}"
    );
}

#[test]
fn the_sequential_plan_and_the_timing_count_come_first() {
    let inst = table(false);
    let actions = plan(&inst);
    let s = valid(&inst, &actions);
    // C before E: C lands on E's start in the plan itself.
    let swapped = vec![actions[1], actions[0], actions[2], actions[3], actions[4]];
    let v = refused(&inst, &swapped, &s);
    assert!(matches!(v.reason, ScheduleViolationReason::Plan(_)), "{v}");
    assert!(
        v.to_string()
            .starts_with("the sequential plan is invalid: action 0 (object 3)"),
        "{v}"
    );
    let mut short = s.clone();
    short.timing.pop();
    let v = refused(&inst, &actions, &short);
    assert_eq!(
        v.reason,
        ScheduleViolationReason::TimingCount { given: 4, actions: 5 }
    );
}

#[test]
fn handoff_marks_must_be_a_buffer_placement_picked_by_another_arm() {
    // One disc from arm 0's side to arm 1's: through a buffer in the strip.
    let (ws, arms) = two_sided(10.0, 0.5).unwrap();
    let inst = Instance::new(None, ws, vec![disc(1, (2.0, 5.0), (11.5, 5.0))]).unwrap();
    let mut robot = inst.robot().clone();
    robot.arms = arms;
    let inst = inst.with_robot(robot).unwrap();
    let actions = vec![to(&inst, 1, 6.5, 5.0), goal(&inst, 1)];
    let s = timed(
        &inst,
        &actions,
        &[(0, Start::At(0.0), true), (1, Start::At(20.0), false)],
    );
    let sum = validate_schedule(&inst, &actions, &s).unwrap();
    assert_eq!((sum.handoffs, sum.actions_per_arm.clone()), (1, vec![1, 1]));
    let mut bad = s.clone();
    bad.timing[1].handoff = true;
    let v = refused(&inst, &actions, &bad);
    assert_eq!(v.reason, ScheduleViolationReason::HandoffToGoal, "{v}");
    // The right arm picks from the strip: placing it back there on the same arm is no handoff.
    let actions = vec![to(&inst, 1, 6.5, 5.0), to(&inst, 1, 6.5, 2.0), goal(&inst, 1)];
    let s = timed(
        &inst,
        &actions,
        &[
            (0, Start::At(0.0), false),
            (1, Start::At(20.0), true),
            (1, Start::AfterArm, false),
        ],
    );
    let v = refused(&inst, &actions, &s);
    assert_eq!(
        v.reason,
        ScheduleViolationReason::HandoffToSameArm { next: 2, arm: 1 },
        "{v}"
    );
}

#[test]
fn a_three_arm_schedule_passes() {
    let inst = table(true);
    let actions = plan(&inst);
    use Start::AfterArm as Next;
    let s = timed(
        &inst,
        &actions,
        &[
            (1, Start::At(0.0), false),
            (0, Start::At(11.606), false),
            (0, Start::At(0.0), false),
            (1, Next, false),
            (2, Start::At(0.0), false),
        ],
    );
    let sum = validate_schedule(&inst, &actions, &s).unwrap();
    assert_eq!(sum.actions_per_arm, vec![2, 2, 1]);
    // Three arms finish sooner than two.
    assert!(
        sum.makespan
            < validate_schedule(&table(false), &actions, &valid(&inst, &actions))
                .unwrap()
                .makespan
    );
}

#[test]
fn one_arm_without_waits_takes_the_execution_time() {
    let inst = table(false);
    let mut robot = inst.robot().clone();
    robot.arms.clear();
    let one = inst.with_robot(robot).unwrap();
    let actions = plan(&one);
    let plan: Vec<_> = (0..actions.len())
        .map(|k| (0, if k == 0 { Start::At(0.0) } else { Start::AfterArm }, false))
        .collect();
    let s = timed(&one, &actions, &plan);
    let sum = validate_schedule(&one, &actions, &s).unwrap();
    let t = crate::execution::execution_time(&one, &actions, one.robot());
    assert!((sum.makespan - t).abs() <= 1e-9 * t, "{} vs {t}", sum.makespan);
    assert!((sum.busy_s[0] - t).abs() <= 1e-9 * t);
}

/// `s` with every `end` and the makespan recomputed from its starts and marks.
fn with_ends(inst: &Instance, actions: &[Action], mut s: Schedule) -> Schedule {
    let steps = step_times(inst, actions, &s.timing);
    for (t, st) in s.timing.iter_mut().zip(&steps) {
        t.end = st.end;
    }
    s.makespan = arm_paths(inst, actions, &s).1;
    s
}

#[test]
fn a_next_action_before_the_retreat_is_home_is_refused() {
    let inst = table(false);
    let actions = plan(&inst);
    // Arm 0 retreats after A (placed at (2, 8) at 11.606, home (0, 5) 3.606 later); C was
    // to start when A ends.
    let mut s = valid(&inst, &actions);
    s.timing[2].retreat = true;
    let s = with_ends(&inst, &actions, s);
    let home_at = s.timing[2].end + 13f64.sqrt();
    let v = refused(&inst, &actions, &s);
    assert_eq!((v.action, v.object), (Some(1), Some(3)), "{v}");
    match v.reason {
        ScheduleViolationReason::BeforeHome {
            arm: 0,
            other: 2,
            home_at: h,
            start,
        } => assert!((h - home_at).abs() < 1e-9 && start < h, "{v}"),
        _ => panic!("{v}"),
    }
    assert_eq!(
        v.to_string(),
        "action 1 (object 3): starts at 11.606 s on arm 0, which retreats home after action 2 until 15.21110255092798 s"
    );
    // Starting once home, C leaves from home: its end is the motion model's from there, the
    // schedule passes and the retreat counts as busy time.
    let mut later = s.clone();
    later.timing[1].start = home_at;
    let mut later = with_ends(&inst, &actions, later);
    later.timing[4].start = later.timing[1].end; // D after C, as before
    let later = with_ends(&inst, &actions, later);
    let from_home = home_at + 5.0 + 1.0 + 3.0 + 1.0; // (0, 5) -> (5, 5) -> (8, 5)
    assert!(
        (later.timing[1].end - from_home).abs() < 1e-9,
        "{:?}",
        later.timing[1]
    );
    let sum = validate_schedule(&inst, &actions, &later).unwrap();
    let plain = validate_schedule(
        &inst,
        &actions,
        &with_ends(&inst, &actions, valid(&inst, &actions)),
    )
    .unwrap();
    // Arm 0's work differs by the retreat and C's first leg: from home (0, 5) instead of
    // (2, 8) to (5, 5).
    let leg = 5.0 - 18f64.sqrt();
    assert!(
        (sum.busy_s[0] - plain.busy_s[0] - 13f64.sqrt() - leg).abs() < 1e-9,
        "{:?} vs {:?}",
        sum.busy_s,
        plain.busy_s
    );
    assert_eq!(sum.busy_s[1], plain.busy_s[1]);
}

#[test]
fn a_retreat_after_the_last_action_changes_nothing() {
    let inst = table(false);
    let actions = plan(&inst);
    let s = valid(&inst, &actions);
    let mut r = s.clone();
    r.timing[4].retreat = true; // D, arm 0's last
    let r = with_ends(&inst, &actions, r);
    let (a, b) = (
        validate_schedule(&inst, &actions, &s).unwrap(),
        validate_schedule(&inst, &actions, &r).unwrap(),
    );
    assert_eq!(r.makespan, s.makespan);
    assert!((a.busy_s[0] - b.busy_s[0]).abs() < 1e-9, "{a:?} {b:?}");
}
