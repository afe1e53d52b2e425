//! The three schedulers over one engine (ours, issue 30): actions committed one at a time, each
//! at its earliest start on its arm that keeps the plan's partial order and the arms apart.
//!
//! **Precedences** (from the motion model of [`super`], on the partial order of the travel
//! pass, `precedence::Order`: an action stays after an earlier one it does not commute
//! with). For an earlier action `e` and a later `l`:
//! - same object: `l.start >= e.end` (an object's actions do not overlap in time);
//! - `l`'s place overlaps `e`'s pick-up footprint (other objects): `l.t_place > e.t_lift` (the
//!   earlier object is off the table before the later one lands);
//! - two overlapping places (other objects): nothing directly: the earlier object must leave
//!   that place by a later action `e'` of its own before `l`, and `e -> e' -> l` orders them
//!   through the two rules above. So the objects standing on the table never overlap: two
//!   standing intervals of overlapping poses are ordered by the plan, and the pick of the
//!   first one's object and the place of the second are ordered by the second rule.
//!
//! **Separation.** An arm waits at its last place point between actions and returns home
//! after its last one. When an action is committed on arm `a`, its path from `a`'s last end
//! (the wait, the action, then either a wait or the way home) is checked against every other
//! arm's committed path followed by either of its futures (waiting where it is, or going
//! home now; only the way home when no action left can use that arm), exactly, segment pair
//! by segment pair ([`super::closest_approach`] on the paths clipped to the window): whatever
//! is committed later is checked against what is committed now, so the final paths keep
//! [`crate::RobotModel::arm_separation`]. The start is the earliest of: the bound from the
//! precedences and the arm, then the other arms' waypoint times after it, then the time all
//! other arms are still, that passes.
//!
//! **Retreats** ([`super::Timing::retreat`]). An arm retreats home after a move whose
//! object's next move none of the arms that can make it can make (a handoff's first half):
//! waiting at the buffer it would keep the other arm from taking the object on. When no
//! action can start at all (an arm waiting where another must go), an idle arm with actions
//! left retreats after its last action, the one idle longest first (the first whose retreat
//! unblocks is kept, else all of them retreat): always safe, since every path committed
//! after that action was checked against the arm going home from its end.
//!
//! **Naive** (the "naive parallelization" of the issue: a single-arm plan split by reach and
//! run in order with waits): every action to the arm whose home is nearest to its pick
//! point among those reaching both its points (ties: the lower arm); the plan's order is
//! kept strictly: action `k + 1`'s pick does not begin before action `k`'s place has ended
//! (its arm may leave for the pick earlier, so that it arrives then; it also waits for its
//! own previous action, its object's and the separation). When that arm cannot start it
//! (another waits in its way, even after the retreats below), another arm that reaches it.
//!
//! **Naive-parallel** (ours, a stronger baseline): the same arms; each arm makes its
//! actions in the plan's order; an action waits for its arm, for the end of every earlier
//! action it does not commute with, and for the separation; the arm heads are committed by
//! earliest start. When every head is blocked (an arm waits where another must go), the
//! plan's first action not committed goes to another arm that reaches it and can start it.
//!
//! **List**: the ready actions (every predecessor committed) on every arm
//! that reaches both points, the pair that ends first committed (ties: earlier start, lower
//! action, lower arm), with the exact precedences above. With the local search (the final
//! schedule; `@makespan`'s comparisons go without it), the rule runs twice, the second time
//! with a critical-path priority (a pair's end less 0.3 times the longest chain of
//! pick-to-place times from the action to the end of the partial order, [`tails`]: what the
//! other arm waits for goes first), the shorter kept; then a bounded local search that moves
//! one action of the arm finishing last to another arm (the whole schedule redone) while the
//! makespan drops, then one that swaps such an action with one of another arm near it in time.

use super::handoff::{arm_reaches, reaching};
use super::{
    ArmModel, ArmPath, Schedule, ScheduleError, Scheduler, StepTimes, Timing, arm_models, closest_approach,
    exchange_points,
};
use crate::execution::dist;
use crate::model::Instance;
use crate::plan::{Action, ActionKind};
use crate::precedence::Order;
use crate::scene::Scene;

type Point = (f64, f64);

/// Start times tried per (action, arm) beyond the precedence bound.
const MAX_TRIES: usize = 48;
/// Schedules the local search evaluates at most.
const MAX_EVALS: usize = 24;

/// A plan's actions as a scheduling problem.
pub(crate) struct Job {
    models: Vec<ArmModel>,
    /// The robot's arm separation.
    sep: f64,
    pick: Vec<Point>,
    place: Vec<Point>,
    object: Vec<u64>,
    /// The previous action of the same object.
    same: Vec<Option<usize>>,
    /// Earlier actions whose pick-up footprint this action's place overlaps.
    fills: Vec<Vec<usize>>,
    /// Every direct predecessor (the partial order).
    pred: Vec<Vec<usize>>,
    /// Arms reaching both points.
    can: Vec<Vec<usize>>,
    handoff: Vec<bool>,
    /// Per action, whether its arm retreats after it (see [`Job::retreat`]).
    retreat: Vec<bool>,
    /// Per action, whether it is a direct transfer's giver (the next action its taker).
    held: Vec<bool>,
    /// Per action, the first action of its group: a run of actions linked by transfers,
    /// scheduled together (an action alone is its own group).
    head: Vec<usize>,
    /// The arms' bases (they give the sides of a transfer's exchange points).
    bases: Vec<Point>,
    /// How far from a transfer point each end effector holds the object.
    exchange_d: f64,
    /// The robot's handover time.
    handover_s: f64,
    /// A relative margin on times and lengths (rounding never decides a precedence).
    eps_len: f64,
}

impl Job {
    /// The problem of `actions` (a valid plan, every action made by one arm) with `handoff`
    /// marks; Err names an action no arm can make alone.
    pub(crate) fn new(
        instance: &Instance,
        actions: &[Action],
        handoff: &[bool],
    ) -> Result<Job, ScheduleError> {
        let scene = Scene::new(instance);
        let order = Order::of(&scene, actions);
        let arms = instance.robot().arm_list();
        let mut last = vec![None; instance.len()];
        let mut same = Vec::with_capacity(actions.len());
        let mut can = Vec::with_capacity(actions.len());
        for (k, a) in actions.iter().enumerate() {
            same.push(last[a.object].replace(k));
            let c: Vec<usize> = reaching(instance, &arms, order.pick[k])
                .into_iter()
                .filter(|&i| arm_reaches(instance, &arms[i], order.place[k]))
                .collect();
            if c.is_empty() {
                return Err(ScheduleError::NoArm {
                    object: instance.objects()[a.object].id,
                    action: k,
                });
            }
            can.push(c);
        }
        // A move whose object's next move no arm making it can make: the object changes arms
        // there (a handoff, marked or already in the plan).
        let mut retreat = vec![false; actions.len()];
        for (l, s) in same.iter().enumerate() {
            if let Some(k) = *s {
                retreat[k] = !can[k].iter().any(|a| can[l].contains(a));
            }
        }
        let held: Vec<bool> = (0..actions.len())
            .map(|k| {
                actions[k].kind == ActionKind::Handover
                    && actions.get(k + 1).is_some_and(|n| n.object == actions[k].object)
            })
            .collect();
        let mut head: Vec<usize> = (0..actions.len()).collect();
        for k in 1..actions.len() {
            if held[k - 1] {
                head[k] = head[k - 1];
            }
        }
        // A transfer's place is in the air: it fills no pick-up footprint on the table.
        let mut fills = order.fills;
        for (k, f) in fills.iter_mut().enumerate() {
            if held[k] {
                f.clear();
            }
        }
        Ok(Job {
            retreat,
            held,
            head,
            bases: arms.iter().map(|a| a.base).collect(),
            exchange_d: super::exchange_offset(instance),
            handover_s: instance.robot().handover_s,
            models: arm_models(instance),
            sep: instance.robot().arm_separation,
            object: actions.iter().map(|a| instance.objects()[a.object].id).collect(),
            pick: order.pick,
            place: order.place,
            same,
            fills,
            pred: order.pred,
            can,
            handoff: handoff.to_vec(),
            eps_len: instance.tolerance(),
        })
    }

    fn len(&self) -> usize {
        self.pick.len()
    }

    /// The exchange points of a transfer at `x` from arm `giver` to arm `taker`.
    fn exchange(&self, giver: usize, taker: usize, x: Point) -> (Point, Point) {
        exchange_points(
            self.bases[giver],
            self.bases[taker],
            x,
            self.exchange_d,
            self.eps_len,
        )
    }

    /// The actions of `k`'s group (`k` its head): `k`, then while one is a transfer's giver,
    /// the next.
    fn group(&self, k: usize) -> std::ops::RangeInclusive<usize> {
        let mut e = k;
        while self.held[e] {
            e += 1;
        }
        k..=e
    }

    /// Whether the arm retreats right after action `k` whoever makes it: a handoff's
    /// placement (the arm would wait at the buffer, where the other arm must go next), known
    /// from the arms that can make the object's next move (none of those that can make `k`),
    /// so a plan whose handoffs are already in it is scheduled alike.
    fn retreat(&self, k: usize) -> bool {
        self.retreat[k]
    }
}

/// One arm while the schedule is built.
#[derive(Clone)]
struct ArmState {
    /// Committed waypoints, from `(0, home)`.
    path: ArmPath,
    /// End of its last action (0 before any).
    free: f64,
    /// Where it is then.
    pos: Point,
    /// Actions not committed yet that it could make.
    left: usize,
    /// Whether it has made an action.
    used: bool,
    /// Its last committed action.
    last: Option<usize>,
}

/// A committed action.
#[derive(Clone, Copy)]
struct Done {
    arm: usize,
    start: f64,
    t: StepTimes,
    /// The arm retreats home after it.
    retreat: bool,
}

/// What an action waits for besides its arm and its object's previous action.
#[derive(Clone, Copy, PartialEq)]
enum Wait {
    /// The exact precedences of the module's documentation (the list scheduler).
    Commuting,
    /// The end of every earlier action it does not commute with (`naive-parallel`).
    Predecessors,
    /// Its pick begins at this time or later: the end of the plan's previous action
    /// (`naive`, which keeps the plan's order strictly).
    Sequence(f64),
}

/// One action as it would be committed: its arm, start, end-effector points and times.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Leg {
    k: usize,
    a: usize,
    start: f64,
    pick: Point,
    place: Point,
    t: StepTimes,
}

/// Relative slack added to a time bound so that rounding never turns a strict precedence into
/// an equality.
fn slack(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

#[derive(Clone)]
struct State<'j> {
    job: &'j Job,
    arms: Vec<ArmState>,
    done: Vec<Option<Done>>,
    /// Per action, the arms whose `left` counts it (shared: states are cloned for trials).
    counted: std::rc::Rc<Vec<Vec<usize>>>,
}

impl<'j> State<'j> {
    fn new(job: &'j Job, counted: Vec<Vec<usize>>) -> State<'j> {
        let mut left = vec![0; job.models.len()];
        for c in &counted {
            for &a in c {
                left[a] += 1;
            }
        }
        State {
            counted: std::rc::Rc::new(counted),
            job,
            arms: job
                .models
                .iter()
                .zip(left)
                .map(|(m, left)| ArmState {
                    path: vec![(0.0, m.home)],
                    free: 0.0,
                    pos: m.home,
                    left,
                    used: false,
                    last: None,
                })
                .collect(),
            done: vec![None; job.len()],
        }
    }

    /// The earliest start of action `k` on arm `a` from the precedences (what it waits for:
    /// `wait`) and the arm, before separation.
    fn bound(&self, k: usize, a: usize, wait: Wait) -> f64 {
        let job = self.job;
        let m = &job.models[a];
        let from = self.arms[a].pos;
        let to_place =
            dist(from, job.pick[k]) / m.speed + m.pick_s + dist(job.pick[k], job.place[k]) / m.speed;
        let mut lb = self.arms[a].free;
        let end_of = |e: usize| self.done[e].expect("a committed predecessor").t.end;
        if let Some(e) = job.same[k] {
            lb = lb.max(end_of(e));
        }
        let wait_all = wait != Wait::Commuting;
        if let Wait::Sequence(after) = wait {
            // The arm may leave early: only its arrival at the pick waits.
            lb = lb.max(after - dist(from, job.pick[k]) / m.speed + slack(after));
        } else if wait_all {
            for &e in &job.pred[k] {
                lb = lb.max(end_of(e));
            }
        } else {
            for &e in &job.fills[k] {
                let lift = self.done[e].expect("a committed predecessor").t.t_lift;
                lb = lb.max(lift - to_place + slack(lift));
            }
        }
        // Recomputing from the start may round below a bound: nudge until it holds.
        for _ in 0..4 {
            let t = m.step(lb, from, job.pick[k], job.place[k]);
            if let Wait::Sequence(after) = wait {
                if t.t_pick >= after {
                    break;
                }
                lb += after - t.t_pick + slack(lb);
                continue;
            }
            let short = job.fills[k]
                .iter()
                .map(|&e| self.done[e].expect("committed").t.t_lift - t.t_place)
                .fold(f64::NEG_INFINITY, f64::max);
            if wait_all || short < 0.0 {
                break;
            }
            lb += short + slack(lb);
        }
        lb
    }

    /// Action `k` alone on arm `a` at `start` (the motion model's times).
    fn leg(&self, k: usize, a: usize, start: f64) -> Leg {
        let job = self.job;
        let (pick, place) = (job.pick[k], job.place[k]);
        let t = job.models[a].step(start, self.arms[a].pos, pick, place);
        Leg {
            k,
            a,
            start,
            pick,
            place,
            t,
        }
    }

    /// The earliest start of group member `j` (not its head) on arm `b`: when the arm is free
    /// and (`wait_all`) every predecessor outside the group has ended.
    fn member_bound(&self, j: usize, b: usize, wait_all: bool) -> f64 {
        let job = self.job;
        let mut lb = self.arms[b].free;
        if wait_all {
            for &e in job.pred[j].iter().filter(|&&e| job.head[e] != job.head[j]) {
                lb = lb.max(self.done[e].expect("a committed predecessor").t.end);
            }
        }
        lb
    }

    /// The legs of `k`'s group (`k` its head) with the head on arm `a` leaving at `start`,
    /// before separation: each later member on the first arm that may make it and is not the
    /// group's yet; each exchange as soon as both arms are there (the taker leaves so as to
    /// arrive then, or as soon as it can), the giver letting go `handover_s` later; the last
    /// member's place delayed (by a later exchange) until the objects it fills have left.
    /// `None` when a member has no arm left.
    fn group_legs(&self, k: usize, a: usize, start: f64, wait_all: bool) -> Option<Vec<Leg>> {
        let job = self.job;
        if !job.held[k] {
            return Some(vec![self.leg(k, a, start)]);
        }
        let members: Vec<usize> = job.group(k).collect();
        let mut arms = vec![a];
        for &j in &members[1..] {
            let b = *self.counted[j].iter().find(|b| !arms.contains(b))?;
            arms.push(b);
        }
        let h = job.handover_s;
        // Exchange i (before member i) no earlier than this (the fills of the last place).
        let mut not_before = vec![f64::NEG_INFINITY; members.len()];
        'again: for _ in 0..4 {
            let mut legs: Vec<Leg> = Vec::with_capacity(members.len());
            for (i, &j) in members.iter().enumerate() {
                let b = arms[i];
                let m = &job.models[b];
                let from = self.arms[b].pos;
                let place = if job.held[j] {
                    job.exchange(b, arms[i + 1], job.place[j]).0
                } else {
                    job.place[j]
                };
                if i == 0 {
                    let t = m.step(start, from, job.pick[j], place);
                    legs.push(Leg {
                        k: j,
                        a: b,
                        start,
                        pick: job.pick[j],
                        place,
                        t,
                    });
                    continue;
                }
                let pick = job.exchange(arms[i - 1], b, job.pick[j]).1;
                let travel = dist(from, pick) / m.speed;
                let giver = legs.last_mut().expect("a giver");
                let x = giver
                    .t
                    .t_place
                    .max(self.member_bound(j, b, wait_all) + travel)
                    .max(not_before[i]);
                giver.t.end = x + h;
                let s = x - travel;
                let t = m.step_held(s, from, pick, place, Some(x + h), None);
                legs.push(Leg {
                    k: j,
                    a: b,
                    start: s,
                    pick,
                    place,
                    t,
                });
            }
            let last = legs.last().expect("members");
            let short = job.fills[last.k]
                .iter()
                .map(|&e| self.done[e].expect("committed").t.t_lift - last.t.t_place)
                .fold(f64::NEG_INFINITY, f64::max);
            if !wait_all && short >= 0.0 {
                let i = members.len() - 1;
                not_before[i] = legs[i - 1].t.end - h + short + slack(last.t.t_place);
                continue 'again;
            }
            return Some(legs);
        }
        None
    }

    /// The path of `leg`'s arm from its last end if it makes the leg, and when it would be
    /// home after it.
    fn leg_path(&self, leg: &Leg) -> (ArmPath, f64) {
        let st = &self.arms[leg.a];
        let t = leg.t;
        let path = vec![
            (st.free, st.pos),
            (leg.start, st.pos),
            (t.t_pick, leg.pick),
            (t.t_lift, leg.pick),
            (t.t_place, leg.place),
            (t.end, leg.place),
        ];
        (path, t.end + self.job.models[leg.a].home_from(leg.place))
    }

    /// Whether `leg` keeps its arm's distance to every other arm whatever the futures (see
    /// the module's documentation; after a `retreat` its only future is the way home).
    fn separated(&self, leg: &Leg, retreat: bool) -> bool {
        let job = self.job;
        if job.sep <= 0.0 {
            return true;
        }
        let a = leg.a;
        let (mine, home_at) = self.leg_path(leg);
        let t0 = self.arms[a].free;
        let mut mine_home = mine.clone();
        mine_home.push((home_at, job.models[a].home));
        let mut own: Vec<&ArmPath> = vec![&mine_home];
        if self.arms[a].left > 1 && !retreat {
            own.push(&mine);
        }
        let need = job.sep + job.eps_len;
        for (b, other) in self.arms.iter().enumerate() {
            if b == a {
                continue;
            }
            let known = clip(&other.path, t0);
            let mut futures = vec![];
            if other.used {
                // Going home from its last end (perhaps begun before the window).
                let way = [
                    (other.free, other.pos),
                    (
                        other.free + job.models[b].home_from(other.pos),
                        job.models[b].home,
                    ),
                ];
                let home = if other.free >= t0 {
                    let mut h = known.clone();
                    h.push(way[1]);
                    h
                } else {
                    clip(&way, t0)
                };
                futures.push(home);
            }
            if other.left > 0 || !other.used {
                futures.push(known);
            }
            for f in &futures {
                for o in &own {
                    if closest_approach(o, f).0 < need {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Whether every leg of a group keeps the separation, each checked after committing the
    /// ones before it (on a copy of the state).
    fn group_separated(&self, legs: &[Leg]) -> bool {
        if let [leg] = legs {
            return self.separated(leg, self.job.retreat(leg.k));
        }
        let mut trial = self.clone();
        for leg in legs {
            if !trial.separated(leg, self.job.retreat(leg.k)) {
                return false;
            }
            trial.commit_leg(leg);
        }
        true
    }

    /// The group of `k` (its head) with the head on `a` as early as the precedences allow,
    /// before separation: its lower bound ([`State::bound`]).
    fn lower(&self, k: usize, a: usize, wait: Wait) -> Option<Vec<Leg>> {
        self.group_legs(k, a, self.bound(k, a, wait), wait != Wait::Commuting)
    }

    /// The earliest legs of `k`'s group (`k` its head, on arm `a`) that keep the separation;
    /// `None` when none of the head starts tried does.
    fn earliest(&self, k: usize, a: usize, wait: Wait) -> Option<Vec<Leg>> {
        let lb = self.bound(k, a, wait);
        let wait_all = wait != Wait::Commuting;
        let job = self.job;
        let first = self.group_legs(k, a, lb, wait_all)?;
        if self.group_separated(&first) {
            return Some(first);
        }
        let mut times: Vec<f64> = self
            .arms
            .iter()
            .enumerate()
            .filter(|&(b, _)| b != a)
            .flat_map(|(b, o)| {
                let home = o.free + job.models[b].home_from(o.pos);
                o.path.iter().map(|w| w.0).chain(std::iter::once(home))
            })
            .filter(|&t| t > lb)
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        let still = times.last().copied();
        times.truncate(MAX_TRIES);
        times.extend(still);
        times.into_iter().find_map(|s| {
            self.group_legs(k, a, s, wait_all)
                .filter(|legs| self.group_separated(legs))
        })
    }

    /// Commits every leg of a group.
    fn commit(&mut self, legs: &[Leg]) {
        for leg in legs {
            self.commit_leg(leg);
        }
    }

    fn commit_leg(&mut self, leg: &Leg) {
        let (k, a, t) = (leg.k, leg.a, leg.t);
        let st = &mut self.arms[a];
        st.path.push((leg.start, st.pos));
        st.path.push((t.t_pick, leg.pick));
        st.path.push((t.t_lift, leg.pick));
        st.path.push((t.t_place, leg.place));
        st.path.push((t.end, leg.place));
        st.free = t.end;
        st.pos = leg.place;
        st.used = true;
        st.last = Some(k);
        for &b in self.counted[k].iter() {
            self.arms[b].left -= 1;
        }
        self.done[k] = Some(Done {
            arm: a,
            start: leg.start,
            t,
            retreat: false,
        });
        if self.job.retreat(k) {
            self.retreat(a);
        }
    }

    /// Whether `k` heads a group whose every predecessor outside it is committed.
    fn ready(&self, k: usize) -> bool {
        let job = self.job;
        job.head[k] == k
            && job.group(k).all(|j| {
                job.pred[j]
                    .iter()
                    .all(|&e| job.head[e] == k || self.done[e].is_some())
            })
    }

    /// Sends arm `a` home right after its last action (marked as a retreat): always safe,
    /// since every path committed after that action was checked against `a` going home from
    /// its end, and that action's own check covered its way home.
    fn retreat(&mut self, a: usize) {
        let m = &self.job.models[a];
        let st = &mut self.arms[a];
        let Some(k) = st.last else { return };
        let back = st.free + m.home_from(st.pos);
        st.path.push((back, m.home));
        (st.free, st.pos) = (back, m.home);
        if let Some(d) = self.done[k].as_mut() {
            d.retreat = true;
        }
    }

    /// The arms that may retreat: used, not home (and not retreated yet), with actions left.
    fn may_retreat(&self) -> Vec<usize> {
        (0..self.arms.len())
            .filter(|&a| {
                let st = &self.arms[a];
                st.used && st.left > 0 && self.done[st.last.expect("used")].is_some_and(|d| !d.retreat)
            })
            .collect()
    }

    fn makespan(&self) -> f64 {
        self.arms
            .iter()
            .zip(&self.job.models)
            .filter(|(s, _)| s.used)
            .map(|(s, m)| s.free + m.home_from(s.pos))
            .fold(0.0, f64::max)
    }

    fn into_schedule(self, scheduler: Scheduler) -> Schedule {
        let makespan = self.makespan();
        let job = self.job;
        Schedule {
            timing: self
                .done
                .iter()
                .enumerate()
                .map(|(k, d)| {
                    let d = d.expect("every action committed");
                    Timing {
                        arm: d.arm,
                        start: d.start,
                        end: d.t.end,
                        handoff: job.handoff[k],
                        retreat: d.retreat,
                    }
                })
                .collect(),
            makespan,
            scheduler,
        }
    }
}

/// `path` from time `t0` on: its position at `t0`, then its later waypoints.
fn clip(path: &[(f64, Point)], t0: f64) -> ArmPath {
    let i = path.partition_point(|w| w.0 <= t0);
    let mut out = Vec::with_capacity(path.len() - i + 1);
    out.push((t0, super::position_at(path, t0)));
    out.extend_from_slice(&path[i..]);
    out
}

/// The naive baselines' arm of every action: the arm whose home is nearest its pick point
/// among those reaching both its points (ties: the lower arm).
fn nearest_home_arms(job: &Job) -> Vec<usize> {
    (0..job.len())
        .map(|k| {
            let p = job.pick[k];
            *job.can[k]
                .iter()
                .min_by(|&&a, &&b| {
                    dist(job.models[a].home, p)
                        .total_cmp(&dist(job.models[b].home, p))
                        .then(a.cmp(&b))
                })
                .expect("an arm")
        })
        .collect()
}

/// The naive schedule, the "naive parallelization" (see the module's documentation):
/// the plan's order kept strictly, each pick after the previous action's place (a transfer's
/// taker, committed with its giver, after the giver's exchange).
pub(crate) fn naive(job: &Job) -> Result<Schedule, ScheduleError> {
    let arm_of = nearest_home_arms(job);
    // Every arm that could make an action counts it: the fallback below may give it to any.
    let mut state = State::new(job, job.can.clone());
    let mut after = 0.0;
    for (k, &mine) in arm_of.iter().enumerate() {
        if state.done[k].is_some() {
            continue;
        }
        let wait = Wait::Sequence(after);
        let pick = |state: &State| {
            let on = |a: usize| state.earliest(k, a, wait);
            // Its arm blocked by another waiting in its way: another arm that can start it.
            on(mine).or_else(|| job.can[k].iter().filter(|&&b| b != mine).find_map(|&b| on(b)))
        };
        let Some(legs) = unstick(&mut state, pick) else {
            return Err(stuck(job, &state));
        };
        state.commit(&legs);
        after = legs.iter().map(|l| l.t.end).fold(after, f64::max);
    }
    Ok(state.into_schedule(Scheduler::Naive))
}

/// The naive-parallel schedule (see the module's documentation): the naive arms, each arm's
/// actions in the plan's order, an action waiting for the end of its predecessors only.
pub(crate) fn naive_parallel(job: &Job) -> Result<Schedule, ScheduleError> {
    let m = job.len();
    let arm_of = nearest_home_arms(job);
    let mut queues: Vec<Vec<usize>> = vec![Vec::new(); job.models.len()];
    for (k, &a) in arm_of.iter().enumerate() {
        queues[a].push(k);
    }
    // Every arm that could make an action counts it: the fallback below may give it to any.
    let mut state = State::new(job, job.can.clone());
    let mut head = vec![0; queues.len()];
    while state.done.iter().any(Option::is_none) {
        // A transfer's taker is committed with its giver's group: skip what is done.
        for (a, q) in queues.iter().enumerate() {
            while q.get(head[a]).is_some_and(|&k| state.done[k].is_some()) {
                head[a] += 1;
            }
        }
        let pick = |state: &State| {
            let mut best: Option<(f64, usize, Vec<Leg>)> = None;
            for (a, q) in queues.iter().enumerate() {
                let Some(&k) = q.get(head[a]) else { continue };
                if !state.ready(k) {
                    continue;
                }
                if let Some(legs) = state.earliest(k, a, Wait::Predecessors)
                    && best.as_ref().is_none_or(|b| (legs[0].start, k) < (b.0, b.1))
                {
                    best = Some((legs[0].start, k, legs));
                }
            }
            if best.is_none() {
                // Every head is blocked by another arm waiting in its way: the first action
                // not committed (all its predecessors are) goes to another arm that can
                // start it.
                let k = (0..m).find(|&k| state.done[k].is_none()).expect("an action left");
                best = job.can[k].iter().filter(|&&b| b != arm_of[k]).find_map(|&b| {
                    state
                        .earliest(k, b, Wait::Predecessors)
                        .map(|legs| (legs[0].start, k, legs))
                });
            }
            best
        };
        let Some((_, _, legs)) = unstick(&mut state, pick) else {
            return Err(stuck(job, &state));
        };
        state.commit(&legs);
    }
    Ok(state.into_schedule(Scheduler::NaiveParallel))
}

/// `pick` on `state`; when it finds nothing (an arm waiting where another must go), the same
/// after one idle arm's retreat (the arms that may retreat in the order they became idle,
/// the first that unblocks kept), else after all of theirs. `None` when still stuck.
fn unstick<'j, T>(state: &mut State<'j>, pick: impl Fn(&State<'j>) -> Option<T>) -> Option<T> {
    if let Some(x) = pick(state) {
        return Some(x);
    }
    let mut arms = state.may_retreat();
    arms.sort_by(|&a, &b| state.arms[a].free.total_cmp(&state.arms[b].free).then(a.cmp(&b)));
    for &b in &arms {
        let mut trial = state.clone();
        trial.retreat(b);
        if let Some(x) = pick(&trial) {
            *state = trial;
            return Some(x);
        }
    }
    if arms.len() < 2 {
        return None;
    }
    for &b in &arms {
        state.retreat(b);
    }
    pick(state)
}

/// The error when no action can be committed: the first uncommitted action's object.
fn stuck(job: &Job, state: &State) -> ScheduleError {
    let k = (0..job.len()).find(|&k| state.done[k].is_none()).unwrap_or(0);
    ScheduleError::NoSafeStart {
        object: job.object[k],
        action: k,
    }
}

/// List scheduling with `force`d arms (see the module's documentation), the pairs compared
/// by their end less `tail` times the action's [`tails`] (0: the pair that ends first).
fn list_once(job: &Job, force: &[Option<usize>], tail: f64) -> Result<Schedule, ScheduleError> {
    let m = job.len();
    let arms_of = |k: usize| -> Vec<usize> { force[k].map_or_else(|| job.can[k].clone(), |a| vec![a]) };
    let mut state = State::new(job, (0..m).map(arms_of).collect());
    // Per action its predecessors outside its group not committed yet; a group is ready when
    // none of its actions has one.
    let outside = |l: usize, e: usize| job.head[e] != job.head[l];
    let mut missing: Vec<usize> = (0..m)
        .map(|l| job.pred[l].iter().filter(|&&e| outside(l, e)).count())
        .collect();
    let mut succ: Vec<Vec<usize>> = vec![Vec::new(); m];
    for (l, ps) in job.pred.iter().enumerate() {
        for &e in ps.iter().filter(|&&e| outside(l, e)) {
            succ[e].push(l);
        }
    }
    let group_ready = |missing: &[usize], k: usize| job.group(k).all(|j| missing[j] == 0);
    let mut ready: Vec<usize> = (0..m)
        .filter(|&k| job.head[k] == k && group_ready(&missing, k))
        .collect();
    let tails = if tail > 0.0 {
        tails(job, &succ)
    } else {
        vec![0.0; m]
    };
    let key = |end: f64, k: usize| end - tail * tails[k];
    while !ready.is_empty() {
        let pick = |state: &State| {
            // Lower bounds first (no separation), then the exact earliest in that order.
            let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
            for &k in &ready {
                for a in arms_of(k) {
                    // An action alone: its times at its bound (no allocation: the hot loop).
                    let end = if job.held[k] {
                        state.lower(k, a, Wait::Commuting).map(|legs| legs[0].t.end)
                    } else {
                        Some(state.leg(k, a, state.bound(k, a, Wait::Commuting)).t.end)
                    };
                    if let Some(end) = end {
                        pairs.push((key(end, k), k, a));
                    }
                }
            }
            pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
            let mut best: Option<(f64, f64, usize, usize, Vec<Leg>)> = None;
            // A pair's key is at least its bound's: sorted by the bounds' keys, the first
            // whose bound exceeds the best found ends the search.
            for &(lb_key, k, a) in &pairs {
                if best.as_ref().is_some_and(|b| b.0 < lb_key) {
                    break;
                }
                if let Some(legs) = state.earliest(k, a, Wait::Commuting) {
                    let (end, s) = (key(legs[0].t.end, k), legs[0].start);
                    if best
                        .as_ref()
                        .is_none_or(|b| (end, s, k, a) < (b.0, b.1, b.2, b.3))
                    {
                        best = Some((end, s, k, a, legs));
                    }
                }
            }
            best
        };
        let Some((_, _, k, _, legs)) = unstick(&mut state, pick) else {
            return Err(stuck(job, &state));
        };
        state.commit(&legs);
        ready.retain(|&r| r != k);
        for j in job.group(k) {
            for &l in &succ[j] {
                missing[l] -= 1;
                let h = job.head[l];
                if missing[l] == 0 && group_ready(&missing, h) && !ready.contains(&h) {
                    ready.push(h);
                }
            }
        }
        ready.sort_unstable();
    }
    if state.done.iter().any(Option::is_none) {
        return Err(stuck(job, &state));
    }
    Ok(state.into_schedule(Scheduler::List))
}

/// List scheduling, then the local search (see the module's documentation).
pub(crate) fn list(job: &Job, search: bool) -> Result<Schedule, ScheduleError> {
    let mut force = vec![None; job.len()];
    if !search || job.models.len() < 2 {
        return list_once(job, &force, 0.0);
    }
    let (mut best, tail) = by_tail(job, &force)?;
    let mut evals = 0;
    'improve: while evals < MAX_EVALS {
        // The arm that finishes last; its actions from its last one back.
        let finish = |s: &Schedule, a: usize| {
            s.timing
                .iter()
                .enumerate()
                .filter(|(_, t)| t.arm == a)
                .map(|(k, t)| t.end + job.models[a].home_from(job.place[k]))
                .fold(0.0, f64::max)
        };
        let critical = (0..job.models.len())
            .max_by(|&a, &b| finish(&best, a).total_cmp(&finish(&best, b)).then(b.cmp(&a)))
            .expect("an arm");
        let mut mine: Vec<usize> = (0..job.len())
            .filter(|&k| best.timing[k].arm == critical && job.can[k].len() > 1)
            .collect();
        mine.reverse();
        for k in mine {
            for &b in &job.can[k] {
                if b == critical || evals >= MAX_EVALS {
                    continue;
                }
                evals += 1;
                let mut trial = force.clone();
                trial[k] = Some(b);
                if let Ok(s) = list_once(job, &trial, tail)
                    && s.makespan < best.makespan * (1.0 - 1e-9)
                {
                    (force, best) = (trial, s);
                    continue 'improve;
                }
            }
        }
        break;
    }
    Ok(swap_search(job, force, best, tail))
}

/// Schedules the swap search evaluates at most.
const MAX_SWAP_EVALS: usize = 12;
/// Partners tried per action of the arm finishing last: the other arm's actions nearest in
/// start time.
const SWAP_PARTNERS: usize = 3;

/// The arm whose way home after its last action ends last under `s` (ties: the lower arm).
fn critical_arm(job: &Job, s: &Schedule) -> usize {
    let mut finish = vec![0.0f64; job.models.len()];
    for (k, t) in s.timing.iter().enumerate() {
        finish[t.arm] = finish[t.arm].max(t.end + job.models[t.arm].home_from(job.place[k]));
    }
    (0..finish.len())
        .max_by(|&a, &b| finish[a].total_cmp(&finish[b]).then(b.cmp(&a)))
        .expect("an arm")
}

/// The list schedule's second local search (ours): where moving one action no longer
/// shortens it, swap an action of the arm finishing last (from its last back) with one of
/// another arm near it in time that the first arm can make, the whole schedule redone, while
/// the makespan drops.
fn swap_search(job: &Job, mut force: Vec<Option<usize>>, mut best: Schedule, tail: f64) -> Schedule {
    let mut evals = 0;
    'improve: while evals < MAX_SWAP_EVALS {
        let critical = critical_arm(job, &best);
        let mut mine: Vec<usize> = (0..job.len())
            .filter(|&k| best.timing[k].arm == critical && job.can[k].len() > 1)
            .collect();
        mine.reverse();
        for k in mine {
            for &b in job.can[k].iter().filter(|&&b| b != critical) {
                let mut partners: Vec<usize> = (0..job.len())
                    .filter(|&j| best.timing[j].arm == b && job.can[j].contains(&critical))
                    .collect();
                let at = best.timing[k].start;
                partners.sort_by(|&i, &j| {
                    let d = |x: usize| (best.timing[x].start - at).abs();
                    d(i).total_cmp(&d(j)).then(i.cmp(&j))
                });
                for j in partners.into_iter().take(SWAP_PARTNERS) {
                    if evals >= MAX_SWAP_EVALS {
                        break 'improve;
                    }
                    evals += 1;
                    let mut trial = force.clone();
                    (trial[k], trial[j]) = (Some(b), Some(critical));
                    if let Ok(s) = list_once(job, &trial, tail)
                        && s.makespan < best.makespan * (1.0 - 1e-9)
                    {
                        (force, best) = (trial, s);
                        continue 'improve;
                    }
                }
            }
        }
        break;
    }
    best
}

/// The weights of the critical-path priority tried beside the plain list rule (0).
const TAIL_WEIGHTS: [f64; 2] = [0.0, 0.3];

/// The list schedule with the best of [`TAIL_WEIGHTS`] (ties: the first), and that weight.
fn by_tail(job: &Job, force: &[Option<usize>]) -> Result<(Schedule, f64), ScheduleError> {
    let mut best: Option<(Schedule, f64)> = None;
    let mut first_error = None;
    for w in TAIL_WEIGHTS {
        match list_once(job, force, w) {
            Ok(s) if best.as_ref().is_none_or(|b| s.makespan < b.0.makespan) => best = Some((s, w)),
            Ok(_) => {}
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    best.ok_or_else(|| first_error.expect("a schedule or an error"))
}

/// Per action, the longest chain of actions from it to the end of the plan's partial order
/// (`succ`: the successors), each counted at its shortest pick-to-place time over the arms
/// that can make it (its pick, carry and place; the travel to it left out): the critical
/// path's share still ahead, so that the list rule may prefer what others wait for.
fn tails(job: &Job, succ: &[Vec<usize>]) -> Vec<f64> {
    let mut tail = vec![0.0f64; job.len()];
    for k in (0..job.len()).rev() {
        let own = job.can[k]
            .iter()
            .map(|&a| {
                let m = &job.models[a];
                m.pick_s + m.place_s + dist(job.pick[k], job.place[k]) / m.speed
            })
            .fold(f64::INFINITY, f64::min);
        tail[k] = own + succ[k].iter().map(|&l| tail[l]).fold(0.0, f64::max);
    }
    tail
}
