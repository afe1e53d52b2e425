//! The schedule validator: every rule of the `arms` module's documentation, checked on the
//! schedule's own numbers against the motion model, after the sequential plan has passed
//! [`crate::validate`].
//!
//! Times are compared with a relative tolerance [`TIME_TOLERANCE`] (1e-9 of the larger of
//! the two times compared): a schedule's `end` and `makespan` must equal the recomputed ones
//! within it, and an action may start that much before what it waits for ends. Lengths use the
//! instance's tolerance, as [`crate::validate`] does.
//!
//! Cost: O(actions x objects) overlap tests for the table sweep (each placement against the
//! objects standing then, bounding boxes first) and O(arms^2 x actions) for the separation.

use super::Schedule;
use super::{StepTimes, Timing, arm_models, arm_paths, closest_approach, motion};
use crate::geometry::{self, Footprint};
use crate::model::{Instance, Pose, display_length, display_number};
use crate::plan::{Action, ActionKind};
use crate::validate::Violation;

/// Relative tolerance of the schedule's times: two times `a` and `b` are equal when
/// `|a - b| <= 1e-9 x max(|a|, |b|)`.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// Facts about a valid schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleSummary {
    /// When the last arm is back home, seconds (recomputed).
    pub makespan: f64,
    /// Number of handoffs (transfers included).
    pub handoffs: usize,
    /// Of them, the direct transfers ([`ActionKind::Handover`]).
    pub transfers: usize,
    /// Per arm, in arm order: the number of its actions.
    pub actions_per_arm: Vec<usize>,
    /// Per arm: the time it is busy (travelling, picking or placing; retreats and the
    /// return home included), seconds.
    pub busy_s: Vec<f64>,
}

/// Which point of an action a reach violation is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Point {
    /// Where the object stands when the action picks it.
    Pick,
    /// The action's pose.
    Place,
}

impl std::fmt::Display for Point {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Point::Pick => "pick",
            Point::Place => "place",
        })
    }
}

/// Why a schedule is invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScheduleViolationReason {
    /// The actions are not a valid sequential plan ([`crate::validate`]'s violation).
    #[error("the sequential plan is invalid: {0}")]
    Plan(Violation),
    /// Not one timing per action.
    #[error("{given} timings for {actions} actions")]
    TimingCount {
        /// Timings given.
        given: usize,
        /// Actions of the plan.
        actions: usize,
    },
    /// The action's arm is not one of the robot's.
    #[error("arm {arm} does not exist: the robot has {arms} arm(s)")]
    UnknownArm {
        /// The arm given.
        arm: usize,
        /// How many the robot has.
        arms: usize,
    },
    /// A start that is negative or not finite.
    #[error("start {} must be finite and at least 0", display_number(*.start))]
    BadStart {
        /// The start given.
        start: f64,
    },
    /// The pick or place point lies outside the action's arm's reach.
    #[error(
        "{point} point ({}, {}) is out of arm {arm}'s reach by {}",
        display_number(*.x), display_number(*.y), display_length(*.by)
    )]
    OutOfArmReach {
        /// The action's arm.
        arm: usize,
        /// Which point.
        point: Point,
        /// The point.
        x: f64,
        /// The point.
        y: f64,
        /// Distance to the arm's reach region, length units.
        by: f64,
    },
    /// A handoff mark on an action that is not a buffer placement.
    #[error("is marked as a handoff but places its object at its goal")]
    HandoffToGoal,
    /// A handoff mark on an object's last action.
    #[error("is marked as a handoff but no later action picks its object")]
    HandoffWithoutPick,
    /// A handoff mark whose object's next action is on the same arm.
    #[error("is marked as a handoff but action {next}, its object's next, is on the same arm {arm}")]
    HandoffToSameArm {
        /// The object's next action.
        next: usize,
        /// The arm of both.
        arm: usize,
    },
    /// A direct transfer ([`ActionKind::Handover`]) not marked as a handoff.
    #[error("is a direct transfer (kind handover) but is not marked as a handoff")]
    TransferNotMarked,
    /// A transfer's giver is not at its exchange point for the whole exchange: it arrives
    /// less than the handover time before it lets go.
    #[error(
        "the giver (arm {arm}) reaches the transfer point at {} s but lets go at {} s: it must hold the object there with the taker for the handover time {} s",
        display_number(*.arrives), display_number(*.leaves), display_number(*.handover)
    )]
    GiverLeavesEarly {
        /// The giver's arm.
        arm: usize,
        /// When it reaches its exchange point.
        arrives: f64,
        /// When it lets go (its `end`).
        leaves: f64,
        /// The robot's handover time.
        handover: f64,
    },
    /// A transfer's taker (action `taker`) arrives less than the handover time before the
    /// giver lets go: the giver would leave before the taker holds the object.
    #[error(
        "its taker, action {taker} on arm {arm}, reaches the transfer point at {} s, less than the handover time {} s before the giver lets go at {} s",
        display_number(*.arrives), display_number(*.handover), display_number(*.leaves)
    )]
    TakerLate {
        /// The taker's action.
        taker: usize,
        /// The taker's arm.
        arm: usize,
        /// When the taker reaches its exchange point.
        arrives: f64,
        /// When the giver lets go.
        leaves: f64,
        /// The robot's handover time.
        handover: f64,
    },
    /// The schedule's `end` is not the motion model's.
    #[error(
        "end {} s differs from the motion model's {} s (relative tolerance 1e-9)",
        display_number(*.given), display_number(*.computed)
    )]
    WrongEnd {
        /// The end given.
        given: f64,
        /// The end recomputed.
        computed: f64,
    },
    /// The action starts while its arm is busy with another one.
    #[error(
        "starts at {} s on arm {arm}, which is busy with action {other} until {} s",
        display_number(*.start), display_number(*.until)
    )]
    ArmBusy {
        /// The arm.
        arm: usize,
        /// The action it is busy with.
        other: usize,
        /// When that action ends.
        until: f64,
        /// When this one starts.
        start: f64,
    },
    /// The action starts while its arm is still on its way home after a retreat.
    #[error(
        "starts at {} s on arm {arm}, which retreats home after action {other} until {} s",
        display_number(*.start), display_number(*.home_at)
    )]
    BeforeHome {
        /// The arm.
        arm: usize,
        /// The action after which it retreats.
        other: usize,
        /// When it is back home.
        home_at: f64,
        /// When this one starts.
        start: f64,
    },
    /// The action starts before the object's previous action (in the plan's order) ends.
    #[error(
        "starts at {} s, before action {previous} on the same object ends at {} s",
        display_number(*.start), display_number(*.previous_end)
    )]
    ObjectOrder {
        /// The object's previous action.
        previous: usize,
        /// When it ends.
        previous_end: f64,
        /// When this one starts.
        start: f64,
    },
    /// The action places its object on an object standing on the table then.
    #[error(
        "places its object at {} s on object {other}, which stands there then (penetration depth {})",
        display_number(*.time), display_length(*.depth)
    )]
    PlaceOnStanding {
        /// Id of the object standing there.
        other: u64,
        /// When the place happens (the end effector reaches the place point).
        time: f64,
        /// Penetration depth, length units.
        depth: f64,
    },
    /// Two arms' end effectors come closer than the arm separation.
    #[error(
        "arms {a} and {b} come {} apart at {} s, closer than the arm separation {}",
        display_length(*.distance), display_number(*.time), display_length(*.separation)
    )]
    ArmsTooClose {
        /// One arm.
        a: usize,
        /// The other arm.
        b: usize,
        /// When they are closest (the first such time).
        time: f64,
        /// Their distance then.
        distance: f64,
        /// The robot's arm separation.
        separation: f64,
    },
    /// The schedule's makespan is not the motion model's.
    #[error(
        "makespan {} s differs from the motion model's {} s (relative tolerance 1e-9)",
        display_number(*.given), display_number(*.computed)
    )]
    WrongMakespan {
        /// The makespan given.
        given: f64,
        /// The makespan recomputed.
        computed: f64,
    },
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

/// `a` and `b` equal within [`TIME_TOLERANCE`].
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs())
}

/// `a` not after `b` within [`TIME_TOLERANCE`].
fn not_after(a: f64, b: f64) -> bool {
    a <= b || same_time(a, b)
}

/// Where each action picks its object: the pose the object stands at when the action comes
/// in the plan's order (its start, or the pose of its previous action).
fn pick_poses(instance: &Instance, actions: &[Action]) -> Vec<Pose> {
    let mut at: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
    actions
        .iter()
        .map(|a| std::mem::replace(&mut at[a.object], a.to))
        .collect()
}

/// The event times of every action (plan order) under `timing` by the motion model
/// ([`motion`]). `timing` must name existing arms, one per action.
#[cfg(test)]
pub(crate) fn step_times(instance: &Instance, actions: &[Action], timing: &[Timing]) -> Vec<StepTimes> {
    motion(instance, actions, timing).steps
}

/// Checks `schedule` for the valid sequential plan `actions` on `instance` (every rule of the
/// `arms` module's documentation) and returns its summary or the first violation.
///
/// In this order: the plan passes [`crate::validate`]; one timing per action; per action (in
/// the plan's order) an existing arm, a finite start at least 0, pick and place points in that
/// arm's reach, a handoff mark only on a buffer placement or a direct transfer (which must
/// have one) whose object's next action is on another arm; every transfer's giver and taker
/// at the transfer point for the whole exchange ([`crate::RobotModel::handover_s`] before the
/// giver's `end`: [`ScheduleViolationReason::GiverLeavesEarly`],
/// [`ScheduleViolationReason::TakerLate`]); every other `end` is the motion model's; an arm's
/// actions do not overlap in time (nor an action its arm's retreat before it);
/// an object's actions follow the plan's order without overlapping (a transfer's taker
/// excepted); the objects standing on
/// the table never overlap (a sweep over the lift and place events: an object stands at its
/// old pose until its lift, at its new pose from its place, lifts first at equal times; a
/// transfer stands nowhere); the arms' end effectors stay [`crate::RobotModel::arm_separation`] apart (exactly, on their
/// straight-line paths); the makespan is the motion model's.
pub fn validate_schedule(
    instance: &Instance,
    actions: &[Action],
    schedule: &Schedule,
) -> Result<ScheduleSummary, ScheduleViolation> {
    crate::validate::validate(instance, actions).map_err(|v| ScheduleViolation {
        action: None,
        object: None,
        reason: ScheduleViolationReason::Plan(v),
    })?;
    let timing = &schedule.timing;
    if timing.len() != actions.len() {
        return Err(ScheduleViolation {
            action: None,
            object: None,
            reason: ScheduleViolationReason::TimingCount {
                given: timing.len(),
                actions: actions.len(),
            },
        });
    }
    let objs = instance.objects();
    let fail = |k: usize, reason| ScheduleViolation {
        action: Some(k),
        object: Some(objs[actions[k].object].id),
        reason,
    };
    let arms = instance.robot().arm_list();
    let tol = instance.tolerance();
    let picks = pick_poses(instance, actions);
    // Each action's object's next action in the plan's order.
    let mut next = vec![None; actions.len()];
    let mut last_of = vec![None; objs.len()];
    for (k, a) in actions.iter().enumerate().rev() {
        next[k] = last_of[a.object].replace(k);
    }
    for (k, t) in timing.iter().enumerate() {
        let Some(arm) = arms.get(t.arm) else {
            return Err(fail(
                k,
                ScheduleViolationReason::UnknownArm {
                    arm: t.arm,
                    arms: arms.len(),
                },
            ));
        };
        if !(t.start.is_finite() && t.start >= 0.0) {
            return Err(fail(k, ScheduleViolationReason::BadStart { start: t.start }));
        }
        for (point, p) in [(Point::Pick, picks[k]), (Point::Place, actions[k].to)] {
            let by = arm.reach.out_by(arm.base, p.x, p.y);
            if by > tol {
                return Err(fail(
                    k,
                    ScheduleViolationReason::OutOfArmReach {
                        arm: t.arm,
                        point,
                        x: p.x,
                        y: p.y,
                        by,
                    },
                ));
            }
        }
        if actions[k].kind == ActionKind::Handover && !t.handoff {
            return Err(fail(k, ScheduleViolationReason::TransferNotMarked));
        }
        if t.handoff {
            if actions[k].kind == ActionKind::Goal {
                return Err(fail(k, ScheduleViolationReason::HandoffToGoal));
            }
            match next[k] {
                None => return Err(fail(k, ScheduleViolationReason::HandoffWithoutPick)),
                Some(j) if timing[j].arm == t.arm => {
                    return Err(fail(
                        k,
                        ScheduleViolationReason::HandoffToSameArm { next: j, arm: t.arm },
                    ));
                }
                Some(_) => {}
            }
        }
    }
    let mo = motion(instance, actions, timing);
    let steps: &[StepTimes] = &mo.steps;
    // A transfer's giver k (its end given) and its taker k + 1 (the sequential plan's rule).
    let held = |k: usize| actions[k].kind == ActionKind::Handover;
    let handover = instance.robot().handover_s;
    for k in (0..actions.len()).filter(|&k| held(k)) {
        let (end, j) = (timing[k].end, k + 1);
        let (giver, taker) = (steps[k].t_place, steps[j].t_pick);
        if !(end.is_finite() && not_after(giver + handover, end)) {
            return Err(fail(
                k,
                ScheduleViolationReason::GiverLeavesEarly {
                    arm: timing[k].arm,
                    arrives: giver,
                    leaves: end,
                    handover,
                },
            ));
        }
        if !not_after(taker + handover, end) {
            return Err(fail(
                k,
                ScheduleViolationReason::TakerLate {
                    taker: j,
                    arm: timing[j].arm,
                    arrives: taker,
                    leaves: end,
                    handover,
                },
            ));
        }
    }
    for (k, (t, s)) in timing.iter().zip(steps).enumerate() {
        if !held(k) && !same_time(t.end, s.end) {
            return Err(fail(
                k,
                ScheduleViolationReason::WrongEnd {
                    given: t.end,
                    computed: s.end,
                },
            ));
        }
    }
    let models = arm_models(instance);
    // When each action's arm is free again: its end, or back home after a retreat.
    let free: Vec<f64> = (0..timing.len())
        .map(|k| {
            let t = timing[k];
            steps[k].end
                + if t.retreat {
                    models[t.arm].home_from(mo.place[k])
                } else {
                    0.0
                }
        })
        .collect();
    check_arms_one_at_a_time(timing, steps, &free, arms.len()).map_err(|(k, r)| fail(k, r))?;
    // An object's actions in the plan's order, each after the previous one ends (a
    // transfer's taker excepted: the exchange rules above order it).
    for k in 0..timing.len() {
        if let Some(j) = next[k]
            && !held(k)
            && !not_after(steps[k].end, timing[j].start)
        {
            return Err(fail(
                j,
                ScheduleViolationReason::ObjectOrder {
                    previous: k,
                    previous_end: steps[k].end,
                    start: timing[j].start,
                },
            ));
        }
    }
    sweep_table(instance, actions, steps, &next).map_err(|(k, r)| fail(k, r))?;
    let (paths, makespan) = arm_paths(instance, actions, schedule);
    let separation = instance.robot().arm_separation;
    for a in 0..paths.len() {
        for b in a + 1..paths.len() {
            let (distance, time) = closest_approach(&paths[a], &paths[b]);
            if distance < separation - tol {
                return Err(ScheduleViolation {
                    action: None,
                    object: None,
                    reason: ScheduleViolationReason::ArmsTooClose {
                        a,
                        b,
                        time,
                        distance,
                        separation,
                    },
                });
            }
        }
    }
    if !same_time(schedule.makespan, makespan) {
        return Err(ScheduleViolation {
            action: None,
            object: None,
            reason: ScheduleViolationReason::WrongMakespan {
                given: schedule.makespan,
                computed: makespan,
            },
        });
    }
    let mut actions_per_arm = vec![0; arms.len()];
    let mut busy_s = vec![0.0; arms.len()];
    // Each arm's last action (in start order, ties in the plan's order, as the paths).
    let mut last: Vec<Option<usize>> = vec![None; arms.len()];
    for (k, t) in timing.iter().enumerate() {
        actions_per_arm[t.arm] += 1;
        // The action and the retreat after it, if any.
        busy_s[t.arm] += free[k] - t.start;
        if last[t.arm].is_none_or(|j| timing[j].start <= t.start) {
            last[t.arm] = Some(k);
        }
    }
    // The return home after the last action (nothing left after a retreat).
    for (a, l) in last.iter().enumerate() {
        if let Some(k) = *l
            && !timing[k].retreat
        {
            busy_s[a] += models[a].home_from(mo.place[k]);
        }
    }
    Ok(ScheduleSummary {
        makespan,
        handoffs: schedule.handoffs(),
        transfers: actions.iter().filter(|a| a.kind == ActionKind::Handover).count(),
        actions_per_arm,
        busy_s,
    })
}

/// Each arm's actions in start order, each starting once the previous one ended (and, after
/// a retreat, once the arm is back home: `free`): the first action that starts too early,
/// with the reason.
fn check_arms_one_at_a_time(
    timing: &[Timing],
    steps: &[StepTimes],
    free: &[f64],
    arms: usize,
) -> Result<(), (usize, ScheduleViolationReason)> {
    let mut order: Vec<usize> = (0..timing.len()).collect();
    order.sort_by(|&i, &j| timing[i].start.total_cmp(&timing[j].start));
    let mut last: Vec<Option<usize>> = vec![None; arms];
    for &k in &order {
        let arm = timing[k].arm;
        if let Some(j) = last[arm]
            && !not_after(steps[j].end, timing[k].start)
        {
            return Err((
                k,
                ScheduleViolationReason::ArmBusy {
                    arm,
                    other: j,
                    until: steps[j].end,
                    start: timing[k].start,
                },
            ));
        }
        if let Some(j) = last[arm]
            && !not_after(free[j], timing[k].start)
        {
            return Err((
                k,
                ScheduleViolationReason::BeforeHome {
                    arm,
                    other: j,
                    home_at: free[j],
                    start: timing[k].start,
                },
            ));
        }
        last[arm] = Some(k);
    }
    Ok(())
}

/// The table over time: every object at its start at time 0; at each action's lift its
/// object leaves the table, at its place it stands at the action's pose, where it must not
/// overlap an object standing then (the validator's overlap test and tolerance). Events in
/// time order, a lift before a place at the same time (within [`TIME_TOLERANCE`]), ties
/// between places in the plan's order. `next[k]` is the next action on action k's object.
/// A lift that ties with the place of its object's previous action (zero durations) waits
/// for that place: the object stands at the pose it is picked from.
fn sweep_table(
    instance: &Instance,
    actions: &[Action],
    steps: &[StepTimes],
    next: &[Option<usize>],
) -> Result<(), (usize, ScheduleViolationReason)> {
    let tol = instance.tolerance();
    let mut standing: Vec<Option<Footprint>> = (0..instance.len())
        .map(|i| Some(instance.footprint(i, instance.objects()[i].start)))
        .collect();
    let by_time = |key: fn(&StepTimes) -> f64| {
        let mut v: Vec<usize> = (0..actions.len()).collect();
        v.sort_by(|&i, &j| key(&steps[i]).total_cmp(&key(&steps[j])));
        v
    };
    let lifts = by_time(|s| s.t_lift);
    let places = by_time(|s| s.t_place);
    // Per action, whether its pick pose is occupied now: true for an object's first action
    // (it stands at its start), set by the place of the previous one.
    let mut placed = vec![true; actions.len()];
    for &j in next.iter().flatten() {
        placed[j] = false;
    }
    // Per action: its lift came before the place it picks from.
    let mut early = vec![false; actions.len()];
    let mut l = 0;
    for &k in &places {
        let t = steps[k].t_place;
        while l < lifts.len() && not_after(steps[lifts[l]].t_lift, t) {
            let m = lifts[l];
            if placed[m] {
                standing[actions[m].object] = None;
            } else {
                early[m] = true;
            }
            l += 1;
        }
        let i = actions[k].object;
        if actions[k].kind == ActionKind::Handover {
            // Held in the air: the object stands nowhere until its taker places it.
            if let Some(j) = next[k] {
                placed[j] = true;
            }
            continue;
        }
        let f = instance.footprint(i, actions[k].to);
        let hit = standing
            .iter()
            .enumerate()
            .find(|(j, g)| *j != i && g.as_ref().is_some_and(|g| geometry::overlaps(&f, g, tol)));
        if let Some((j, Some(g))) = hit {
            return Err((
                k,
                ScheduleViolationReason::PlaceOnStanding {
                    other: instance.objects()[j].id,
                    time: t,
                    depth: geometry::overlap_depth(&f, g),
                },
            ));
        }
        standing[i] = Some(f);
        if let Some(j) = next[k] {
            placed[j] = true;
            if early[j] {
                standing[i] = None;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
