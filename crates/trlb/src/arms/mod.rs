//! Several arms (ours, issue 30): a plan's actions scheduled over the robot's arms
//! ([`RobotModel::arms`]), each with its own reach, speed and durations, and the schedule's
//! validator.
//!
//! A [`Schedule`] gives every action of a plan (in the plan's order) the arm that makes it and
//! its start and end time. The plan's actions stay a valid sequential plan (the validator of
//! single-arm plans accepts them, every pose within some arm's reach); the schedule says
//! which of them run at the same time.
//!
//! **The motion model** (docs/formats.md, "Several arms", repeats it so that anyone can
//! recompute a schedule). Every arm's end effector starts at its `home` at time 0. An action
//! on arm `a` starting at `start`:
//! 1. the end effector moves in a straight line at the arm's speed from where it is (its
//!    home, or the place point of its previous action) to the object's position (the pick
//!    point, the reference point of the pose where the object stands), arriving at `t_pick`;
//! 2. the pick takes the arm's `pick_s` there; the object stands on the table until
//!    `t_lift = t_pick + pick_s` and is held (off the table) from then;
//! 3. the end effector carries it in a straight line to the action's pose (the place
//!    point), arriving at `t_place`; the object stands at its new pose from `t_place`;
//! 4. the place takes `place_s`; the action ends at `end = t_place + place_s` (exactly: a
//!    schedule gives `end`, the validator recomputes it).
//!
//! Between two actions an arm waits at its last place point; its actions never overlap in
//! time. An action marked [`Timing::retreat`] is followed by a **retreat**: the arm returns to
//! its home in a straight line at its speed right after the place (back at `end` plus the
//! return time) and waits there; its next action leaves from home, no earlier than that.
//! (An arm waiting at a handoff's buffer would otherwise keep the other arm from taking the
//! object on.) After its last action an arm returns to its home; the **makespan** is the time
//! the last arm is back home (0 for an empty plan). With one arm and no waits the makespan is the
//! plan's execution time ([`crate::execution::execution_time`]).
//!
//! A **handoff** is an object's move that no single arm can make (one arm reaches its pick
//! point only, another its place point only). It goes through the overlap of the two reach
//! regions in one of two ways:
//! - **through the table**: a buffer pose inside the overlap, placed there by the first arm
//!   (that action is marked [`Timing::handoff`]) and picked from there by the second;
//! - **by a direct transfer** (hand to hand): the first arm (the *giver*) carries the object
//!   to a *transfer point* `x` both arms reach and holds it there, off the table (an action of
//!   kind [`crate::ActionKind::Handover`] whose pose is the transfer pose, always marked
//!   [`Timing::handoff`]); the plan's next action is the second arm's (the *taker*), which
//!   takes the object over there. Both end effectors hold the object at its own side of `x`:
//!   the giver's tool point at `x - d u`, the taker's at `x + d u`, where `u` is the unit
//!   vector from the giver's base to the taker's base (`(1, 0)` when the bases coincide) and
//!   `d` is half of [`RobotModel::arm_separation`] plus the instance's tolerance (so the two
//!   stay the separation apart, rounding included). The giver moves to the pick point, picks
//!   (`pick_s`) and carries the object to its exchange point, arriving at `t_place`; it holds
//!   it there until its action's `end`, which the schedule gives (it is not recomputed). The
//!   exchange is the interval `[end - handover_s, end]` ([`RobotModel::handover_s`]): the
//!   giver must be at its exchange point from its start (`t_place <= end - handover_s`) and
//!   the taker, which leaves at its own `start` for its exchange point (arriving at its
//!   `t_pick`), too (`t_pick <= end - handover_s`); the taker holds the object from the
//!   giver's `end` (its `t_lift`) and carries it on from its exchange point as any action
//!   does (to a pose on the table, or to the next transfer point). The object is off the
//!   table from the giver's lift to the taker's place, so a transfer needs no free pose.
//!   The taker's action is the only exception to "an object's actions do not overlap in
//!   time": it starts before the giver's ends.
//!
//! With three or more arms a move may need a **chain** of handoffs (the pick only arm 0
//! reaches, the place only arm 2, arm 1 between): the shortest path over the arms' overlap
//! graph, one handoff per edge (the crate's `arms::handoff` step).
//!
//! The schedule is **valid** ([`validate_schedule`]) when every pick and place point lies in
//! its arm's reach (a transfer point in both arms'); the objects standing on the table never
//! overlap at any time; an object's actions do not overlap in time and follow the plan's
//! order (but for a transfer's taker, see above); a transfer's giver and taker are two arms,
//! both at the transfer point for the whole exchange; an arm's actions do not overlap in
//! time; every `end` follows from the motion model (a giver's is given); and any two arms'
//! end effectors stay at least [`RobotModel::arm_separation`] apart at every time of the
//! schedule, transfers included (the straight-line motions checked exactly, segment pair by
//! segment pair).

mod handoff;
mod list;
mod schedule;
mod setting;
mod validate;

pub use schedule::{ScheduleError, schedule};
pub use setting::{two_sided, two_sided_overlap};
pub use validate::{
    Point, ScheduleSummary, ScheduleViolation, ScheduleViolationReason, TIME_TOLERANCE, validate_schedule,
};

// The schedule's data lives with the plan it belongs to (`plan` is below `arms`).
pub use crate::plan::{Schedule, Scheduler, Timing};

use crate::execution::dist;
use crate::model::Instance;
use crate::types::{Arm, RobotModel};

/// One arm's figures as used by a schedule: the arm with the robot's values filled in.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ArmModel {
    pub home: (f64, f64),
    pub speed: f64,
    pub pick_s: f64,
    pub place_s: f64,
}

impl ArmModel {
    /// Arm `arm` of `robot`'s arm list, defaults filled from the robot.
    pub(crate) fn of(robot: &RobotModel, arm: &Arm) -> ArmModel {
        ArmModel {
            home: arm.home,
            speed: arm.speed.unwrap_or(robot.speed),
            pick_s: arm.pick_s.unwrap_or(robot.pick_s),
            place_s: arm.place_s.unwrap_or(robot.place_s),
        }
    }

    /// The times of one action (the module's motion model) from the end effector at `from`,
    /// leaving at `start`, picking at `pick` and placing at `place`.
    pub(crate) fn step(
        &self,
        start: f64,
        from: (f64, f64),
        pick: (f64, f64),
        place: (f64, f64),
    ) -> StepTimes {
        self.step_held(start, from, pick, place, None, None)
    }

    /// [`ArmModel::step`] with the exceptions of a direct transfer: a taker holds the object
    /// from `release` (the giver's end) instead of after `pick_s`, and a giver lets go at
    /// `hold_until` instead of after `place_s`.
    pub(crate) fn step_held(
        &self,
        start: f64,
        from: (f64, f64),
        pick: (f64, f64),
        place: (f64, f64),
        release: Option<f64>,
        hold_until: Option<f64>,
    ) -> StepTimes {
        let t_pick = start + dist(from, pick) / self.speed;
        let t_lift = release.unwrap_or(t_pick + self.pick_s);
        let t_place = t_lift + dist(pick, place) / self.speed;
        StepTimes {
            t_pick,
            t_lift,
            t_place,
            end: hold_until.unwrap_or(t_place + self.place_s),
        }
    }

    /// Time to return home from `at`.
    pub(crate) fn home_from(&self, at: (f64, f64)) -> f64 {
        dist(at, self.home) / self.speed
    }
}

/// The event times of one action (see the module's motion model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepTimes {
    /// The end effector reaches the pick point.
    pub t_pick: f64,
    /// The pick ends: the object leaves the table.
    pub t_lift: f64,
    /// The end effector reaches the place point: the object stands at its new pose.
    pub t_place: f64,
    /// The place ends.
    pub end: f64,
}

impl RobotModel {
    /// The robot's arms: [`RobotModel::arms`], or today's single arm made of the robot's own
    /// `base`, `home` and `reach` when that list is empty.
    pub fn arm_list(&self) -> Vec<Arm> {
        if !self.arms.is_empty() {
            return self.arms.clone();
        }
        vec![Arm {
            home: self.home,
            ..Arm::at(self.base, self.reach.clone())
        }]
    }
}

/// How far each end effector holds a transferred object from the transfer point: half the
/// arm separation plus the instance's tolerance (the module's motion model).
pub(crate) fn exchange_offset(instance: &Instance) -> f64 {
    instance.robot().arm_separation / 2.0 + instance.tolerance()
}

/// The tool points of a direct transfer at `x` from the arm based at `giver` to the arm
/// based at `taker`, `d` from `x` ([`exchange_offset`]): `(giver's, taker's)`, each at its
/// own side of `x` along the line of the two bases (`(1, 0)` when they are closer than `tol`).
pub(crate) fn exchange_points(
    giver: (f64, f64),
    taker: (f64, f64),
    x: (f64, f64),
    d: f64,
    tol: f64,
) -> ((f64, f64), (f64, f64)) {
    let (dx, dy) = (taker.0 - giver.0, taker.1 - giver.1);
    let len = dx.hypot(dy);
    let u = if len > tol {
        (dx / len, dy / len)
    } else {
        (1.0, 0.0)
    };
    ((x.0 - d * u.0, x.1 - d * u.1), (x.0 + d * u.0, x.1 + d * u.1))
}

/// A schedule's motion by the module's model: per action (plan order) the end effector's pick
/// and place points (the object's positions, or a transfer's exchange points) and its event
/// times. Each arm's actions are taken in start order (ties in the plan's order), each from
/// the place point of the arm's previous one (its home for the first, or after a retreat); a
/// transfer's giver ends at its given `end`, and its taker lifts then. `timing` must name
/// existing arms, one per action.
pub(crate) struct Motion {
    /// Where each action's end effector picks.
    pub pick: Vec<(f64, f64)>,
    /// Where it places (or, for a transfer's giver, holds the object).
    pub place: Vec<(f64, f64)>,
    /// The event times.
    pub steps: Vec<StepTimes>,
}

/// The [`Motion`] of `actions` under `timing` on `instance`.
pub(crate) fn motion(instance: &Instance, actions: &[crate::plan::Action], timing: &[Timing]) -> Motion {
    let models = arm_models(instance);
    let arms = instance.robot().arm_list();
    let mut at: Vec<(f64, f64)> = instance
        .objects()
        .iter()
        .map(|o| (o.start.x, o.start.y))
        .collect();
    let n = actions.len();
    let (mut pick, mut place) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for a in actions {
        pick.push(at[a.object]);
        place.push((a.to.x, a.to.y));
        at[a.object] = (a.to.x, a.to.y);
    }
    // A transfer's giver k and its taker k + 1 (the same object's next action).
    let held = |k: usize| {
        actions[k].kind == crate::ActionKind::Handover
            && actions.get(k + 1).is_some_and(|n| n.object == actions[k].object)
    };
    let d = exchange_offset(instance);
    for k in 0..n {
        if held(k) {
            let (giver, taker) = (arms[timing[k].arm].base, arms[timing[k + 1].arm].base);
            let (g, t) = exchange_points(giver, taker, place[k], d, instance.tolerance());
            place[k] = g;
            pick[k + 1] = t;
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| timing[i].start.total_cmp(&timing[j].start));
    let mut from: Vec<(f64, f64)> = models.iter().map(|m| m.home).collect();
    let zero = StepTimes {
        t_pick: 0.0,
        t_lift: 0.0,
        t_place: 0.0,
        end: 0.0,
    };
    let mut steps = vec![zero; n];
    for &k in &order {
        let t = timing[k];
        let m = &models[t.arm];
        let release = (k > 0 && held(k - 1)).then(|| timing[k - 1].end);
        let hold = held(k).then_some(t.end);
        steps[k] = m.step_held(t.start, from[t.arm], pick[k], place[k], release, hold);
        from[t.arm] = if t.retreat { m.home } else { place[k] };
    }
    Motion { pick, place, steps }
}

/// The figures of every arm of `instance`'s robot, in arm order.
pub(crate) fn arm_models(instance: &Instance) -> Vec<ArmModel> {
    let robot = instance.robot();
    robot.arm_list().iter().map(|a| ArmModel::of(robot, a)).collect()
}

/// Where one arm's end effector is over time: the waypoints `(t, (x, y))` of its
/// straight-line, constant-speed motions in time order, from `(0, home)` to its return home;
/// between two waypoints it moves linearly (or waits, when they share a position).
pub type ArmPath = Vec<(f64, (f64, f64))>;

/// The end-effector paths of every arm under `schedule` for `actions` (the module's motion
/// model, [`motion`]; the schedule's `end`s are not trusted but a transfer giver's, each path
/// is recomputed from the starts; a
/// retreat adds the home waypoint right after its action's place, and the arm's next action
/// leaves from there), and
/// the time the last arm is home. Positions are the pick and place points of the actions,
/// where each object stands when its action starts in the plan's order (a transfer's exchange
/// points). A schedule naming an arm the robot lacks, or not one timing per action, gives
/// the arms waiting at home (the validator refuses it first).
pub(crate) fn arm_paths(
    instance: &Instance,
    actions: &[crate::plan::Action],
    schedule: &Schedule,
) -> (Vec<ArmPath>, f64) {
    let models = arm_models(instance);
    let mut paths: Vec<ArmPath> = models.iter().map(|m| vec![(0.0, m.home)]).collect();
    let timing = &schedule.timing;
    if timing.len() != actions.len() || timing.iter().any(|t| t.arm >= models.len()) {
        return (paths, 0.0);
    }
    let mo = motion(instance, actions, timing);
    let mut order: Vec<usize> = (0..actions.len()).collect();
    // Stable: an arm's actions in its start order, ties in the plan's order.
    order.sort_by(|&i, &j| timing[i].start.total_cmp(&timing[j].start));
    for &i in &order {
        let t = timing[i];
        let (m, path) = (&models[t.arm], &mut paths[t.arm]);
        let from = path.last().map_or(m.home, |w| w.1);
        let s = mo.steps[i];
        path.push((t.start, from));
        path.push((s.t_pick, mo.pick[i]));
        path.push((s.t_lift, mo.pick[i]));
        path.push((s.t_place, mo.place[i]));
        path.push((s.end, mo.place[i]));
        if t.retreat {
            path.push((s.end + m.home_from(mo.place[i]), m.home));
        }
    }
    let mut makespan: f64 = 0.0;
    if !actions.is_empty() {
        for (m, path) in models.iter().zip(paths.iter_mut()) {
            if path.len() > 1 {
                let (t, at) = *path.last().expect("a waypoint");
                path.push((t + m.home_from(at), m.home));
                makespan = makespan.max(t + m.home_from(at));
            }
        }
    }
    (paths, makespan)
}

/// Where an arm's end effector is at time `t` on `path` (its home before the first
/// waypoint's time, its last position after the last).
pub fn position_at(path: &[(f64, (f64, f64))], t: f64) -> (f64, f64) {
    let Some(first) = path.first() else {
        return (f64::NAN, f64::NAN);
    };
    if t <= first.0 {
        return first.1;
    }
    for w in path.windows(2) {
        let ((t0, p0), (t1, p1)) = (w[0], w[1]);
        if t <= t1 {
            if t1 <= t0 {
                return p1;
            }
            let s = (t - t0) / (t1 - t0);
            return (p0.0 + s * (p1.0 - p0.0), p0.1 + s * (p1.1 - p0.1));
        }
    }
    path.last().expect("non-empty").1
}

/// The smallest distance between two end effectors over the time both paths cover (each
/// waiting at its last position after its end), and the first time it is reached: the exact
/// minimum of the distance between two linearly moving points on every interval between
/// consecutive waypoint times of either path.
pub fn closest_approach(a: &[(f64, (f64, f64))], b: &[(f64, (f64, f64))]) -> (f64, f64) {
    let mut times: Vec<f64> = a.iter().chain(b.iter()).map(|w| w.0).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let mut best = (f64::INFINITY, 0.0);
    let mut consider = |t: f64| {
        let (p, q) = (position_at(a, t), position_at(b, t));
        let d = dist(p, q);
        if d < best.0 {
            best = (d, t);
        }
    };
    for w in times.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        consider(t0);
        // On [t0, t1] both move linearly: the difference is r(s) = r0 + s (r1 - r0).
        let (p0, q0) = (position_at(a, t0), position_at(b, t0));
        let (p1, q1) = (position_at(a, t1), position_at(b, t1));
        let r0 = (p0.0 - q0.0, p0.1 - q0.1);
        let dr = (p1.0 - q1.0 - r0.0, p1.1 - q1.1 - r0.1);
        let dd = dr.0 * dr.0 + dr.1 * dr.1;
        if dd > 0.0 {
            let s = (-(r0.0 * dr.0 + r0.1 * dr.1) / dd).clamp(0.0, 1.0);
            consider(t0 + s * (t1 - t0));
        }
    }
    if let Some(&t) = times.last() {
        consider(t);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact closest approach against a fine time grid on random paths.
    #[test]
    fn closest_approach_matches_a_fine_grid() {
        let mut rng = crate::rng::rng_from_seed(5);
        use rand::RngExt;
        for _ in 0..50 {
            let mut path = |n: usize| -> ArmPath {
                let mut t = 0.0;
                (0..n)
                    .map(|_| {
                        t += rng.random_range(0.0..2.0);
                        (t, (rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)))
                    })
                    .collect()
            };
            let (a, b) = (path(6), path(5));
            let (d, t) = closest_approach(&a, &b);
            let end = a.last().unwrap().0.max(b.last().unwrap().0);
            let grid = (0..=20_000)
                .map(|k| end * k as f64 / 20_000.0)
                .map(|t| dist(position_at(&a, t), position_at(&b, t)))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= grid + 1e-12, "exact {d} above the grid's {grid}");
            assert!(grid - d < 1e-2, "exact {d} far below the grid's {grid}");
            assert!((dist(position_at(&a, t), position_at(&b, t)) - d).abs() < 1e-9);
        }
    }
}
