//! Tests of the handoffs and the schedulers, with a replay check of their own (precedence,
//! table feasibility, arm overlap, reach and separation from the motion model) beside the
//! schedule validator's twins.

use super::super::handoff::{Transfers, arm_reaches};
use super::super::{Schedule, Scheduler, arm_models, arm_paths, closest_approach};
use super::*;
use crate::execution::dist;
use crate::geometry::overlaps;
use crate::model::{ObjectSpec, Pose};
use crate::plan::ActionKind;
use crate::types::{Arm, Reach, RobotModel, Shape, Unit, Workspace};
use crate::{Budget, PlannerConfig};

/// The two-sided setting of Gao & Yu (IROS 2022) for a table of height `h`
/// ([`crate::arms::two_sided`]).
pub(crate) fn two_sided_arms(h: f64, o: f64) -> (Workspace, Vec<Arm>) {
    crate::arms::two_sided(h, o).expect("a valid two-sided setting")
}

/// `instance` with the robot's `arms`.
pub(crate) fn with_arms(instance: &Instance, arms: Vec<Arm>) -> Instance {
    let mut robot = instance.robot().clone();
    robot.arms = arms;
    instance.clone().with_robot(robot).expect("a valid robot")
}

/// A discs instance in the two-sided setting (millimetres, table height 1000) and a plan of
/// it made for a single arm reaching the whole table.
pub(crate) fn two_sided(n: usize, density: f64, o: f64, seed: u64) -> (Instance, Instance) {
    let (ws, arms) = two_sided_arms(1000.0, o);
    let spec = format!(
        "discs:n={n}:density={density}:seed={seed}:width={}:height={}",
        ws.width, ws.height
    );
    let single = crate::generate::generate(&spec.parse().expect("a spec"))
        .expect("generated")
        .with_unit(Some(Unit::MILLIMETRE));
    let mut robot = RobotModel::default_for(&ws);
    robot.home = arms[0].home;
    let single = single.with_robot(robot).expect("a robot");
    let two = with_arms(&single, arms);
    (single, two)
}

/// A plan of `instance` by RBM-SP-BST (seed 7).
pub(crate) fn plan_of(instance: &Instance) -> Vec<Action> {
    let config: PlannerConfig = "RBM-SP-BST".parse().expect("a planner");
    let out = crate::solve(instance, &config, 7, &Budget::unlimited()).expect("solved");
    out.plan.expect("a plan").actions
}

/// The replay check: every rule of the motion model recomputed from the starts.
pub(crate) fn replay_check(instance: &Instance, actions: &[Action], s: &Schedule) -> Result<(), String> {
    if s.timing.len() != actions.len() {
        return Err(format!(
            "{} timings for {} actions",
            s.timing.len(),
            actions.len()
        ));
    }
    crate::validate(instance, actions).map_err(|v| format!("plan: {v}"))?;
    let arms = instance.robot().arm_list();
    let models = arm_models(instance);
    let tol = instance.tolerance();
    let rel = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
    // Pick points in the plan's order.
    let mut at: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
    let mut pick = Vec::new();
    for a in actions {
        pick.push(at[a.object]);
        at[a.object] = a.to;
    }
    // A transfer's giver k (kind handover) and its taker k + 1; their end effectors hold the
    // object half the separation (plus the tolerance) from the transfer point, each at its
    // side along the line from the giver's base to the taker's.
    let held = |k: usize| actions[k].kind == ActionKind::Handover;
    let handover = instance.robot().handover_s;
    let xy = |p: &Pose| (p.x, p.y);
    let mut pick_at: Vec<(f64, f64)> = pick.iter().map(xy).collect();
    let mut place_at: Vec<(f64, f64)> = actions.iter().map(|a| xy(&a.to)).collect();
    let d = instance.robot().arm_separation / 2.0 + tol;
    for k in (0..actions.len()).filter(|&k| held(k)) {
        let j = k + 1;
        if j >= actions.len() || actions[j].object != actions[k].object {
            return Err(format!(
                "action {k}: a transfer not taken over by the next action"
            ));
        }
        if s.timing[j].arm == s.timing[k].arm {
            return Err(format!("action {k}: a transfer to its own arm"));
        }
        let (g, t) = (arms[s.timing[k].arm].base, arms[s.timing[j].arm].base);
        let len = dist(g, t);
        let u = if len > tol {
            ((t.0 - g.0) / len, (t.1 - g.1) / len)
        } else {
            (1.0, 0.0)
        };
        let x = place_at[k];
        place_at[k] = (x.0 - d * u.0, x.1 - d * u.1);
        pick_at[j] = (x.0 + d * u.0, x.1 + d * u.1);
    }
    // Event times per action, arm by arm in start order.
    let mut order: Vec<usize> = (0..actions.len()).collect();
    order.sort_by(|&i, &j| s.timing[i].start.total_cmp(&s.timing[j].start));
    let mut pos: Vec<(f64, f64)> = models.iter().map(|m| m.home).collect();
    let mut free = vec![0.0f64; models.len()];
    let mut times = vec![None; actions.len()];
    for &k in &order {
        let t = s.timing[k];
        let m = models.get(t.arm).ok_or(format!("action {k}: no arm {}", t.arm))?;
        let (p, q) = ((pick[k].x, pick[k].y), (actions[k].to.x, actions[k].to.y));
        if !arm_reaches(instance, &arms[t.arm], p) || !arm_reaches(instance, &arms[t.arm], q) {
            return Err(format!("action {k}: arm {} does not reach it", t.arm));
        }
        if t.start < free[t.arm] - 1e-9 * free[t.arm].max(1.0) {
            return Err(format!(
                "action {k}: arm {} busy until {}, starts {}",
                t.arm, free[t.arm], t.start
            ));
        }
        let t_pick = t.start + dist(pos[t.arm], pick_at[k]) / m.speed;
        let t_lift = if k > 0 && held(k - 1) {
            s.timing[k - 1].end
        } else {
            t_pick + m.pick_s
        };
        let t_place = t_lift + dist(pick_at[k], place_at[k]) / m.speed;
        let end = if held(k) { t.end } else { t_place + m.place_s };
        if !rel(end, t.end) {
            return Err(format!("action {k}: end {} but the model gives {end}", t.end));
        }
        // A retreat: back home before the arm's next action, which leaves from there.
        (free[t.arm], pos[t.arm]) = if t.retreat {
            (end + dist(place_at[k], m.home) / m.speed, m.home)
        } else {
            (end, place_at[k])
        };
        times[k] = Some((t_pick, t_lift, t_place, end));
    }
    let times: Vec<_> = times.into_iter().map(|t| t.expect("every action")).collect();
    let slack = |t: f64| 1e-9 * t.abs().max(1.0);
    for k in (0..actions.len()).filter(|&k| held(k)) {
        let (giver, taker, end) = (times[k].2, times[k + 1].0, times[k].3);
        if giver + handover > end + slack(end) || taker + handover > end + slack(end) {
            return Err(format!(
                "action {k}: the exchange ends at {end} but the giver arrives at {giver} and the taker at {taker} (handover {handover})"
            ));
        }
    }
    // Standing intervals: (object, pose, from, to), from the pose's place to the next lift;
    // a transfer's pose stands nowhere.
    let mut standing: Vec<(usize, Pose, f64, f64)> = Vec::new();
    let mut current: Vec<Option<(Pose, f64)>> = instance
        .objects()
        .iter()
        .map(|o| Some((o.start, f64::NEG_INFINITY)))
        .collect();
    let mut last_end = vec![f64::NEG_INFINITY; instance.len()];
    for (k, a) in actions.iter().enumerate() {
        let taker = k > 0 && held(k - 1);
        if !taker && s.timing[k].start < last_end[a.object] {
            return Err(format!(
                "action {k}: starts before the object's previous action ends"
            ));
        }
        last_end[a.object] = times[k].3;
        if let Some((p, since)) = current[a.object] {
            standing.push((a.object, p, since, times[k].1));
            if times[k].1 < since {
                return Err(format!("action {k}: lifts before the object is placed"));
            }
        }
        current[a.object] = (!held(k)).then_some((a.to, times[k].2));
    }
    for (o, c) in current.into_iter().enumerate() {
        let (p, since) = c.ok_or(format!("object {o} ends in the air"))?;
        standing.push((o, p, since, f64::INFINITY));
    }
    let prints: Vec<_> = standing
        .iter()
        .map(|&(o, p, _, _)| instance.footprint(o, p))
        .collect();
    for i in 0..standing.len() {
        for j in i + 1..standing.len() {
            let (a, b) = (standing[i], standing[j]);
            if a.0 != b.0 && a.2 < b.3 && b.2 < a.3 && overlaps(&prints[i], &prints[j], tol) {
                return Err(format!(
                    "objects {} and {} overlap on the table during [{}, {}]",
                    a.0,
                    b.0,
                    a.2.max(b.2),
                    a.3.min(b.3)
                ));
            }
        }
    }
    let (paths, makespan) = arm_paths(instance, actions, s);
    if !rel(makespan, s.makespan) {
        return Err(format!("makespan {} but the model gives {makespan}", s.makespan));
    }
    let sep = instance.robot().arm_separation;
    for a in 0..paths.len() {
        for b in a + 1..paths.len() {
            let (d, t) = closest_approach(&paths[a], &paths[b]);
            if d < sep - tol {
                return Err(format!("arms {a} and {b} {d} apart at {t} (separation {sep})"));
            }
        }
    }
    Ok(())
}

#[test]
fn every_schedule_passes_the_replay_check_at_every_overlap() {
    // Under the motion model an arm waits where it placed last: a handoff's first arm
    // retreats home from the buffer so that the second may take the object on, so no
    // schedule is stuck (NoSafeStart); a handoff with no free table pose goes hand to hand
    // (a direct transfer), so every plan is scheduled, at o = 0 too.
    for o in [0.0, 0.5, 1.0] {
        for seed in 0..4 {
            let (single, two) = two_sided(12, 0.3, o, seed);
            let plan = plan_of(&single);
            for s in Scheduler::ALL {
                let (actions, sched) = unchecked(&two, &plan, s, true)
                    .unwrap_or_else(|e| panic!("{s:?} o {o} seed {seed}: {e}"));
                replay_check(&two, &actions, &sched).unwrap_or_else(|e| panic!("{s:?} o {o}: {e}"));
                assert_eq!(sched.scheduler, s);
                if o == 1.0 {
                    assert_eq!(sched.handoffs(), 0);
                }
            }
        }
    }
}

#[test]
fn every_scheduler_passes_the_schedule_validator_at_every_overlap() {
    // Every plan here is scheduled by both schedulers at every overlap. At o = 0 the reach
    // squares only meet on the line x = 1000, and in seed 1 object 6 crosses when objects 0,
    // 1 and 4 cover all of it, in seed 3 object 10 likewise: those two handoffs (the same
    // for both schedulers: the handoffs come before scheduling) go hand to hand.
    let mut transfers = Vec::new();
    for o in [0.0, 0.5, 1.0] {
        for seed in 0..4 {
            let (single, two) = two_sided(12, 0.3, o, seed);
            let plan = plan_of(&single);
            for s in Scheduler::ALL {
                let (actions, sched) =
                    schedule(&two, &plan, s).unwrap_or_else(|e| panic!("{s:?} o {o} seed {seed}: {e}"));
                let sum = super::super::validate_schedule(&two, &actions, &sched).expect("valid");
                assert_eq!(sum.makespan, sched.makespan);
                for a in actions.iter().filter(|a| a.kind == ActionKind::Handover) {
                    transfers.push((o, seed, two.objects()[a.object].id));
                }
                assert_eq!(
                    sum.transfers,
                    actions.iter().filter(|a| a.kind == ActionKind::Handover).count()
                );
            }
        }
    }
    assert_eq!(transfers, [[(0.0, 1, 6); 3], [(0.0, 3, 10); 3]].concat());
}

#[test]
fn naive_keeps_the_plan_order_strictly_and_naive_parallel_does_not() {
    // The naive parallelization: action k + 1's pick (its arm's arrival at the pick
    // point) is never before the end of action k's place; the arm may leave before that.
    // Naive-parallel overlaps actions of different arms, so it is shorter here.
    let mut left_early = 0;
    for o in [0.5, 1.0] {
        for seed in 0..3 {
            let (single, two) = two_sided(20, 0.3, o, seed);
            let plan = plan_of(&single);
            let (actions, naive) = schedule(&two, &plan, Scheduler::Naive).expect("naive");
            replay_check(&two, &actions, &naive).expect("valid");
            let steps = super::super::validate::step_times(&two, &actions, &naive.timing);
            for (k, (w, step)) in naive.timing.windows(2).zip(&steps[1..]).enumerate() {
                let before = w[0].end;
                assert!(
                    step.t_pick >= before,
                    "o {o} seed {seed}: action {} picks at {} before action {k} ends at {before}",
                    k + 1,
                    step.t_pick
                );
                left_early += usize::from(w[1].start < before);
            }
            assert_eq!(naive.scheduler, Scheduler::Naive);
            let (_, parallel) = schedule(&two, &plan, Scheduler::NaiveParallel).expect("naive-parallel");
            assert_eq!(parallel.scheduler, Scheduler::NaiveParallel);
            assert!(
                parallel.makespan < naive.makespan,
                "o {o} seed {seed}: naive-parallel {} naive {}",
                parallel.makespan,
                naive.makespan
            );
        }
    }
    assert!(left_early > 0, "no arm ever left before the previous place ended");
}

#[test]
fn schedulers_are_named_both_ways() {
    for s in Scheduler::ALL {
        assert_eq!(s.as_str().parse::<Scheduler>(), Ok(s));
    }
    assert_eq!(Scheduler::NaiveParallel.to_string(), "naive-parallel");
    assert!(
        "parallel"
            .parse::<Scheduler>()
            .unwrap_err()
            .contains("\"parallel\"")
    );
}

fn disc(id: u64, s: (f64, f64), g: (f64, f64)) -> ObjectSpec {
    ObjectSpec {
        id,
        shape: Shape::Disc { radius: 0.1 },
        start: Pose::new(s.0, s.1, 0.0),
        goal: Pose::new(g.0, g.1, 0.0),
        weight: 1.0,
    }
}

/// Two arms reaching disjoint halves (o = 0) and one disc crossing from left to right.
fn crossing() -> (Instance, Vec<Action>) {
    let (ws, arms) = two_sided_arms(1.0, 0.0);
    let single = Instance::new(
        None,
        ws,
        vec![disc(4, (0.3, 0.5), (1.7, 0.5)), disc(5, (0.5, 0.2), (0.5, 0.8))],
    )
    .expect("valid");
    let plan = plan_of(&single);
    (with_arms(&single, arms), plan)
}

#[test]
fn an_unavoidable_handoff_is_made_in_the_overlap() {
    let (two, plan) = crossing();
    assert_eq!(plan.len(), 2);
    for s in Scheduler::ALL {
        let (actions, sched) = unchecked(&two, &plan, s, true).expect("scheduled");
        replay_check(&two, &actions, &sched).expect("valid");
        assert_eq!(actions.len(), 3);
        assert_eq!(sched.handoffs(), 1);
        let k = sched.timing.iter().position(|t| t.handoff).expect("a handoff");
        assert_eq!(two.objects()[actions[k].object].id, 4);
        // The buffer lies on the line both arms reach; the next action of that object takes
        // it on with the other arm.
        assert!(
            (actions[k].to.x - 1.0).abs() < 1e-9,
            "buffer at {:?}",
            actions[k].to
        );
        let next = (k + 1..actions.len())
            .find(|&j| actions[j].object == actions[k].object)
            .expect("next");
        assert_ne!(sched.timing[k].arm, sched.timing[next].arm);
        assert!(sched.timing[next].start >= sched.timing[k].end);
    }
}

#[test]
fn a_move_with_no_overlap_is_refused_naming_the_object() {
    let (_, plan) = crossing();
    let (_, mut arms) = two_sided_arms(1.0, 0.0);
    let ws = Workspace {
        width: 2.0,
        height: 1.0,
    };
    // Arm 1 now reaches only the right part beyond x = 1.2: no overlap with arm 0.
    arms[1].reach = Reach::Polygon {
        points: vec![[1.2, 0.0], [2.0, 0.0], [2.0, 1.0], [1.2, 1.0]],
    };
    let single = Instance::new(
        None,
        ws,
        vec![disc(4, (0.3, 0.5), (1.7, 0.5)), disc(5, (0.5, 0.2), (0.5, 0.8))],
    )
    .expect("valid");
    let two = with_arms(&single, arms);
    let e = unchecked(&two, &plan, Scheduler::List, true).expect_err("no overlap");
    assert_eq!(
        e,
        ScheduleError::NoHandoffPose {
            object: 4,
            overlap: false
        }
    );
    assert!(e.to_string().starts_with("object 4: "), "{e}");
    assert!(e.is_bad_input());
}

#[test]
fn three_arms_share_the_work() {
    // A 3 x 1 table: arms on the left and right reaching two thirds each, a third one above
    // the middle reaching the middle third.
    let poly = |x0: f64, x1: f64| Reach::Polygon {
        points: vec![[x0, 0.0], [x1, 0.0], [x1, 1.0], [x0, 1.0]],
    };
    let arm = Arm::at;
    let arms = vec![
        arm((0.0, 0.5), poly(0.0, 2.0)),
        arm((3.0, 0.5), poly(1.0, 3.0)),
        arm((1.5, 1.0), poly(1.0, 2.0)),
    ];
    let spec = "discs:n=10:density=0.15:seed=3:width=3:height=1";
    let single = crate::generate::generate(&spec.parse().expect("spec")).expect("generated");
    let plan = plan_of(&single);
    let three = with_arms(&single, arms);
    for s in Scheduler::ALL {
        let (actions, sched) = unchecked(&three, &plan, s, true).expect("scheduled");
        replay_check(&three, &actions, &sched).unwrap_or_else(|e| panic!("{s:?}: {e}"));
        let used: std::collections::BTreeSet<usize> = sched.timing.iter().map(|t| t.arm).collect();
        assert!(used.len() >= 2, "{s:?} used arms {used:?}");
    }
}

#[test]
fn the_same_plan_gives_the_same_schedule() {
    let (single, two) = two_sided(15, 0.3, 0.5, 2);
    let plan = plan_of(&single);
    for s in Scheduler::ALL {
        let a = unchecked(&two, &plan, s, true).expect("scheduled");
        let b = unchecked(&two, &plan, s, true).expect("scheduled");
        assert_eq!(a, b);
    }
}

#[test]
fn one_arm_without_waits_makes_the_execution_time() {
    let (single, _) = two_sided(10, 0.3, 1.0, 1);
    let plan = plan_of(&single);
    let (actions, sched) = unchecked(&single, &plan, Scheduler::Naive, true).expect("scheduled");
    replay_check(&single, &actions, &sched).expect("valid");
    let time = crate::execution::execution_time(&single, &plan, single.robot());
    assert!(
        (sched.makespan - time).abs() < 1e-9 * time,
        "{} vs {time}",
        sched.makespan
    );
    // The list schedule may reorder the plan within its partial order: valid all the same.
    let (actions, sched) = unchecked(&single, &plan, Scheduler::List, true).expect("scheduled");
    replay_check(&single, &actions, &sched).expect("valid");
}

#[test]
#[ignore = "a measurement: prints how often each scheduler is stuck"]
fn stuck_rates() {
    for o in [0.0, 0.5, 1.0] {
        for density in [0.2, 0.3, 0.4] {
            let mut line = format!("o {o} d {density}:");
            for n in [10, 20, 40] {
                let (mut stuck, mut ratio) = ([0; 2], Vec::new());
                for seed in 0..10 {
                    let (single, two) = two_sided(n, density, o, seed);
                    let plan = plan_of(&single);
                    let r: Vec<_> = [Scheduler::Naive, Scheduler::List]
                        .into_iter()
                        .map(|s| unchecked(&two, &plan, s, true))
                        .collect();
                    for (i, x) in r.iter().enumerate() {
                        match x {
                            Err(_) => stuck[i] += 1,
                            Ok((a, s)) => replay_check(&two, a, s).expect("valid"),
                        }
                    }
                    if let (Ok(a), Ok(b)) = (&r[0], &r[1]) {
                        ratio.push(b.1.makespan / a.1.makespan);
                    }
                }
                let mean = ratio.iter().sum::<f64>() / ratio.len().max(1) as f64;
                line += &format!(" n{n} stuck {:?} list/naive {mean:.3};", stuck);
            }
            println!("{line}");
        }
    }
}

/// The measurement (docs/RESULTS.md, "Several arms"): two arms, o in {0, 0.5, 1},
/// discs at density 0.2/0.3/0.4, n = 10/20/40/100, instance seeds 0..10 (`TRLB_ARMS_SEEDS`
/// to change), `auto` with `TRLB_ARMS_LIMIT` seconds (default 1). Per row: instances solved
/// (a plan and a schedule), mean makespan / naive, at o = 1 the mean makespan / the single-arm
/// execution time of `auto`'s plan, mean planning time, the slowest scheduling, mean handoffs,
/// mean retreats, mean direct transfers, and the mean makespan when every handoff of the
/// same plan (its handoffs taken out) goes hand to hand over the default policy's (transfers
/// only where no table pose is free).
/// Every schedule is replayed by the check above.
#[test]
#[ignore = "a measurement (minutes): cargo test --release -p trlb --lib arms_measurement -- --ignored --nocapture"]
fn arms_measurement() {
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let (seeds, limit) = (env("TRLB_ARMS_SEEDS", 10.0) as u64, env("TRLB_ARMS_LIMIT", 1.0));
    let sizes: Vec<usize> = std::env::var("TRLB_ARMS_N")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.parse().ok()).collect())
        .unwrap_or(vec![10, 20, 40, 100]);
    let auto = PlannerConfig::default();
    println!(
        "| o | density | n | solved | makespan / naive | makespan / single arm | planning s | scheduling ms (max) | handoffs | retreats | transfers | all transfers / default |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for o in [1.0, 0.5, 0.0] {
        for density in [0.2, 0.3, 0.4] {
            for &n in &sizes {
                let (mut solved, mut vs_naive, mut vs_single, mut plan_s, mut sched_ms, mut handoffs) =
                    (0, vec![], vec![], vec![], 0.0f64, vec![]);
                let (mut retreats, mut transfers, mut always) = (vec![], vec![], vec![]);
                for seed in 0..seeds {
                    let (single, two) = two_sided(n, density, o, seed);
                    let budget = Budget::with_time_limit_secs(limit);
                    let out = match crate::solve(&two, &auto, 7, &budget) {
                        Ok(out) => out,
                        Err(e) => {
                            println!("<!-- o {o} d {density} n {n} seed {seed}: {e} -->");
                            continue;
                        }
                    };
                    let Some(plan) = out.plan else { continue };
                    let sched = plan.schedule.as_ref().expect("a schedule");
                    replay_check(&two, &plan.actions, sched).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
                    solved += 1;
                    plan_s.push(out.stats.time_s);
                    handoffs.push(sched.handoffs() as f64);
                    retreats.push(sched.timing.iter().filter(|t| t.retreat).count() as f64);
                    transfers.push(
                        plan.actions
                            .iter()
                            .filter(|a| a.kind == ActionKind::Handover)
                            .count() as f64,
                    );
                    // The plan before its handoffs, scheduled under both policies.
                    let bare: Vec<Action> = (0..plan.actions.len())
                        .filter(|&k| !sched.timing[k].handoff)
                        .map(|k| plan.actions[k])
                        .collect();
                    let by = |p| unchecked_with(&two, &bare, Scheduler::List, true, p);
                    if let (Ok((a0, s0)), Ok((a1, s1))) = (by(Transfers::Fallback), by(Transfers::Always)) {
                        replay_check(&two, &a0, &s0).expect("valid");
                        replay_check(&two, &a1, &s1).expect("valid");
                        always.push(s1.makespan / s0.makespan);
                    }
                    let t = std::time::Instant::now();
                    let again = unchecked(&two, &plan.actions, Scheduler::List, true).expect("scheduled");
                    sched_ms = sched_ms.max(t.elapsed().as_secs_f64() * 1e3);
                    // The same makespan (the handoffs are in the plan now, so not marked again).
                    assert_eq!(again.1.makespan, sched.makespan);
                    match unchecked(&two, &plan.actions, Scheduler::Naive, true) {
                        Ok((a, naive)) => {
                            replay_check(&two, &a, &naive).expect("a valid naive schedule");
                            vs_naive.push(sched.makespan / naive.makespan);
                        }
                        Err(e) => println!("<!-- naive o {o} d {density} n {n} seed {seed}: {e} -->"),
                    }
                    if o == 1.0 {
                        let one = crate::solve(&single, &auto, 7, &Budget::with_time_limit_secs(limit))
                            .expect("solved");
                        let time = one.stats.execution_time_s.expect("a speed");
                        vs_single.push(sched.makespan / time);
                    }
                }
                let mean = |v: &[f64]| {
                    if v.is_empty() {
                        "-".to_string()
                    } else {
                        format!("{:.3}", v.iter().sum::<f64>() / v.len() as f64)
                    }
                };
                println!(
                    "| {o} | {density} | {n} | {solved}/{seeds} | {} ({} naive) | {} | {} | {sched_ms:.1} | {} | {} | {} | {} |",
                    mean(&vs_naive),
                    vs_naive.len(),
                    mean(&vs_single),
                    mean(&plan_s),
                    mean(&handoffs),
                    mean(&retreats),
                    mean(&transfers),
                    mean(&always)
                );
            }
        }
    }
}

#[test]
fn solve_schedules_the_plan_over_two_arms_and_auto_plans_for_the_makespan() {
    let (_, two) = two_sided(12, 0.3, 0.5, 1);
    let out = crate::solve(
        &two,
        &PlannerConfig::default(),
        7,
        &Budget::unlimited().with_max_expansions(2000),
    )
    .expect("solved");
    let plan = out.plan.expect("a plan");
    assert_eq!(out.stats.planner, "auto@makespan");
    let sched = plan.schedule.as_ref().expect("a schedule");
    assert_eq!(out.stats.scheduler.as_deref(), Some("list"));
    assert_eq!(out.stats.makespan_s, Some(sched.makespan));
    assert_eq!(out.stats.handoffs, sched.handoffs());
    // The same plan under both baselines, the strict one the longest.
    let (naive, parallel) = (out.stats.naive_makespan_s, out.stats.naive_parallel_makespan_s);
    assert!(
        naive.unwrap() > parallel.unwrap() && parallel.unwrap() >= sched.makespan,
        "{naive:?} {parallel:?} {}",
        sched.makespan
    );
    assert_eq!(out.stats.actions, plan.actions.len());
    crate::validate(&two, &plan.actions).expect("a valid plan");
    super::super::validate_schedule(&two, &plan.actions, sched).expect("a valid schedule");
    replay_check(&two, &plan.actions, sched).expect("valid");
}

#[test]
fn a_handoff_makes_its_arm_retreat_and_without_it_the_arms_come_too_close() {
    // The handoff's first arm would wait at the buffer on the line x = 1 where the second
    // arm must pick: it retreats home, and the same schedule without that retreat is refused.
    let (two, plan) = crossing();
    assert!(two.robot().arm_separation > 0.0);
    for s in Scheduler::ALL {
        let (actions, sched) = schedule(&two, &plan, s).expect("scheduled");
        replay_check(&two, &actions, &sched).expect("valid");
        let k = sched.timing.iter().position(|t| t.handoff).expect("a handoff");
        assert!(sched.timing[k].retreat, "{s:?}: {:?}", sched.timing);
        assert_eq!(sched.timing.iter().filter(|t| t.retreat).count(), 1);
        let mut stay = sched.clone();
        stay.timing[k].retreat = false;
        let steps = super::super::validate::step_times(&two, &actions, &stay.timing);
        for (t, st) in stay.timing.iter_mut().zip(&steps) {
            t.end = st.end;
        }
        stay.makespan = arm_paths(&two, &actions, &stay).1;
        let v = super::super::validate_schedule(&two, &actions, &stay).expect_err("too close");
        assert!(
            matches!(
                v.reason,
                super::super::ScheduleViolationReason::ArmsTooClose { .. }
            ),
            "{s:?}: {v}"
        );
    }
}

/// The list scheduler against both baselines on fixed plans (RBM-SP-BST's for one arm, discs
/// at density 0.3, instance seeds 0..6): mean makespan ratios and the slowest list scheduling
/// (docs/RESULTS.md, "Several arms": how the critical-path priority was chosen).
#[test]
#[ignore = "a measurement: cargo test --release -p trlb --lib list_gains -- --ignored --nocapture"]
fn list_gains() {
    let mut line = String::new();
    for o in [1.0, 0.5, 0.0] {
        for n in [20, 40, 100] {
            let (mut r, mut p, mut ms) = (vec![], vec![], 0.0f64);
            for seed in 0..6 {
                let (single, two) = two_sided(n, 0.3, o, seed);
                let plan = plan_of(&single);
                let Ok((_, l)) = unchecked(&two, &plan, Scheduler::List, true) else {
                    continue;
                };
                let t = std::time::Instant::now();
                let _ = unchecked(&two, &plan, Scheduler::List, true);
                ms = ms.max(t.elapsed().as_secs_f64() * 1e3);
                let (_, nv) = unchecked(&two, &plan, Scheduler::Naive, true).unwrap();
                let (_, np) = unchecked(&two, &plan, Scheduler::NaiveParallel, true).unwrap();
                r.push(l.makespan / nv.makespan);
                p.push(l.makespan / np.makespan);
            }
            let m = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
            line += &format!(
                "o {o} n {n}: /naive {:.4} /par {:.4} ({}) {ms:.1} ms\n",
                m(&r),
                m(&p),
                r.len()
            );
        }
    }
    println!("{line}");
}

/// Five discs of radius 0.1 standing at their goals on the line `x`, covering all of it on a
/// table of height 1: no disc of radius 0.1 centred on the line is free.
fn wall(x: f64, first_id: u64) -> Vec<ObjectSpec> {
    (0..5)
        .map(|i| {
            let y = 0.1 + 0.2 * i as f64;
            disc(first_id + i, (x, y), (x, y))
        })
        .collect()
}

/// Two arms reaching disjoint halves (o = 0), the middle line walled off by discs at their
/// goals, and disc 4 crossing from left to right: no table pose is free for its handoff.
fn crossing_a_wall() -> (Instance, Vec<Action>) {
    let (ws, arms) = two_sided_arms(1.0, 0.0);
    let mut objects = vec![disc(4, (0.3, 0.5), (1.7, 0.5))];
    objects.extend(wall(1.0, 10));
    let single = Instance::new(None, ws, objects).expect("valid");
    let plan = plan_of(&single);
    (with_arms(&single, arms), plan)
}

#[test]
fn a_walled_off_overlap_gets_a_direct_transfer() {
    let (two, plan) = crossing_a_wall();
    assert_eq!(plan.len(), 1);
    for s in Scheduler::ALL {
        let (actions, sched) = schedule(&two, &plan, s).expect("scheduled");
        replay_check(&two, &actions, &sched).expect("valid");
        let sum = super::super::validate_schedule(&two, &actions, &sched).expect("valid");
        assert_eq!((sum.handoffs, sum.transfers), (1, 1));
        assert_eq!(actions.len(), 2);
        // Held in the air on the middle line (where the wall stands), the grid point of the
        // shortest detour; the right arm takes it over there and places it.
        assert_eq!(actions[0].kind, ActionKind::Handover);
        assert_eq!(actions[0].to.x, 1.0);
        assert!((actions[0].to.y - 0.5).abs() < 0.05, "{:?}", actions[0].to);
        assert!(sched.timing[0].handoff);
        assert_eq!((sched.timing[0].arm, sched.timing[1].arm), (0, 1));
        // Both there for the exchange, the taker starting before the giver lets go.
        let steps = super::super::validate::step_times(&two, &actions, &sched.timing);
        let (end, h) = (sched.timing[0].end, two.robot().handover_s);
        assert!(steps[0].t_place <= end - h + 1e-9 && steps[1].t_pick <= end - h + 1e-9);
        assert!(sched.timing[1].start < end);
        assert_eq!(steps[1].t_lift, end);
        // The plan with its transfer in it is scheduled again alike (the transfer marked).
        let again = schedule(&two, &actions, s).expect("scheduled again");
        assert_eq!(again, (actions.clone(), sched.clone()));
    }
    // Every handoff a transfer (the other policy) gives the same here: no table pose is free.
    let all = unchecked_with(&two, &plan, Scheduler::List, true, Transfers::Always).expect("scheduled");
    assert_eq!(
        all,
        unchecked(&two, &plan, Scheduler::List, true).expect("scheduled")
    );
    // A longer exchange delays the giver's release by as much, the taker's place too.
    let mut robot = two.robot().clone();
    robot.handover_s = 3.0;
    let slow = two.clone().with_robot(robot).expect("valid");
    let (_, a) = schedule(&two, &plan, Scheduler::List).expect("scheduled");
    let (_, b) = schedule(&slow, &plan, Scheduler::List).expect("scheduled");
    assert!(
        (b.timing[0].end - a.timing[0].end - 2.0).abs() < 1e-9,
        "{a:?} {b:?}"
    );
    assert!((b.makespan - a.makespan - 2.0).abs() < 1e-9);
}

#[test]
fn a_transfer_the_taker_misses_or_the_giver_leaves_early_is_refused() {
    use super::super::ScheduleViolationReason as R;
    let (two, plan) = crossing_a_wall();
    let (actions, sched) = schedule(&two, &plan, Scheduler::List).expect("scheduled");
    let check = |s: &Schedule| super::super::validate_schedule(&two, &actions, s);
    let h = two.robot().handover_s;
    // The taker leaves 2 s later: it reaches the transfer point after the exchange began.
    let mut late = sched.clone();
    late.timing[1].start += 2.0;
    let v = check(&late).expect_err("the taker is late");
    assert!(matches!(v.reason, R::TakerLate { taker: 1, arm: 1, .. }), "{v}");
    assert_eq!((v.action, v.object), (Some(0), Some(4)));
    let m = v.to_string();
    assert!(
        m.starts_with("action 0 (object 4): its taker, action 1 on arm 1, reaches the transfer point at ")
            && m.contains("less than the handover time 1 s before the giver lets go at "),
        "{m}"
    );
    // The giver lets go half the handover time after it arrives.
    let steps = super::super::validate::step_times(&two, &actions, &sched.timing);
    let mut early = sched.clone();
    early.timing[0].end = steps[0].t_place + h / 2.0;
    let v = check(&early).expect_err("the giver leaves early");
    assert!(matches!(v.reason, R::GiverLeavesEarly { arm: 0, .. }), "{v}");
    assert!(
        v.to_string()
            .contains("it must hold the object there with the taker for the handover time 1 s"),
        "{v}"
    );
    // Not marked as a handoff.
    let mut unmarked = sched.clone();
    unmarked.timing[0].handoff = false;
    let v = check(&unmarked).expect_err("unmarked");
    assert_eq!(v.reason, R::TransferNotMarked);
    // The untouched schedule passes; a transfer nobody takes over is refused by the
    // sequential validator.
    check(&sched).expect("valid");
    let v = crate::validate(&two, &actions[..1]).expect_err("not taken over");
    assert_eq!(v.reason, crate::validate::ViolationReason::HandoverNotTaken);
    assert_eq!(
        v.to_string(),
        "action 0 (object 4): is a direct transfer (kind handover) but the plan's next action does not take its object over"
    );
}

/// Three arms in a row on a 3 x 1 table: arm 0 reaches `[0, 1]`, arm 1 (above the middle)
/// `[1, 2]`, arm 2 `[2, 3]`; disc 4 goes from arm 0's part to arm 2's, through arm 1.
fn three_in_a_row(walls: bool) -> (Instance, Vec<Action>) {
    let poly = |x0: f64, x1: f64| Reach::Polygon {
        points: vec![[x0, 0.0], [x1, 0.0], [x1, 1.0], [x0, 1.0]],
    };
    let arms = vec![
        Arm::at((0.0, 0.5), poly(0.0, 1.0)),
        Arm::at((1.5, 1.0), poly(1.0, 2.0)),
        Arm::at((3.0, 0.5), poly(2.0, 3.0)),
    ];
    let ws = Workspace {
        width: 3.0,
        height: 1.0,
    };
    let mut objects = vec![disc(4, (0.3, 0.5), (2.7, 0.5)), disc(5, (2.5, 0.2), (0.5, 0.8))];
    if walls {
        objects.extend(wall(1.0, 10));
        objects.extend(wall(2.0, 20));
    }
    let single = Instance::new(None, ws, objects).expect("valid");
    let plan = plan_of(&single);
    (with_arms(&single, arms), plan)
}

#[test]
fn three_arms_in_a_row_chain_two_handoffs() {
    for walls in [false, true] {
        let (three, plan) = three_in_a_row(walls);
        assert_eq!(plan.len(), 2);
        for s in Scheduler::ALL {
            let (actions, sched) =
                schedule(&three, &plan, s).unwrap_or_else(|e| panic!("{s:?} walls {walls}: {e}"));
            replay_check(&three, &actions, &sched).unwrap_or_else(|e| panic!("{s:?} walls {walls}: {e}"));
            let sum = super::super::validate_schedule(&three, &actions, &sched).expect("valid");
            // Each object crosses both lines: two handoffs each, arm 0 -> 1 -> 2 for disc 4
            // and 2 -> 1 -> 0 for disc 5; hand to hand exactly when the lines are walled off.
            assert_eq!((actions.len(), sum.handoffs), (6, 4), "{s:?} walls {walls}");
            assert_eq!(sum.transfers, if walls { 4 } else { 0 });
            let arms_of = |id: u64| -> Vec<usize> {
                (0..actions.len())
                    .filter(|&k| three.objects()[actions[k].object].id == id)
                    .map(|k| sched.timing[k].arm)
                    .collect()
            };
            assert_eq!(arms_of(4), vec![0, 1, 2]);
            assert_eq!(arms_of(5), vec![2, 1, 0]);
            for (a, t) in actions.iter().zip(&sched.timing) {
                let kind = if walls {
                    ActionKind::Handover
                } else {
                    ActionKind::Buffer
                };
                assert_eq!(t.handoff, a.kind == kind);
            }
        }
    }
}

/// Issue 30's "no start keeps the arms at their separation" on a valid plan: at o = 0 every
/// handoff is a direct transfer on the line x = 1000, and `auto`'s first plan of this
/// instance (what `trlb generate "discs:n=30:density=0.4:height=1000" --arms two-sided:o=0
/// --seed 10` writes) moves object 21 to (1035.1, 907.9), 35 past the line: the shortest
/// detour's transfer point (1000, 909.1) had the taker carry it back toward the giver
/// retreating from its exchange point, the two closer than the separation after the release
/// whatever the start, so every scheduler was stuck. The transfer point is now one whose
/// release keeps them apart.
#[test]
fn a_transfer_next_to_its_place_is_scheduled_by_every_scheduler() {
    let (ws, arms) = two_sided_arms(1000.0, 0.0);
    let mut spec: crate::generate::GeneratorSpec = "discs:n=30:density=0.4:seed=10".parse().unwrap();
    spec.workspace = ws;
    let mut robot = RobotModel::default_for(&ws);
    robot.arms = arms;
    let two = crate::generate::generate_for(&spec, &robot)
        .expect("generated")
        .with_unit(Some(Unit::MILLIMETRE));
    for objective in [crate::Objective::Actions, crate::Objective::Makespan] {
        let config = PlannerConfig::default().with_objective(objective);
        let budget = Budget::unlimited().with_first_plan_only();
        let out = crate::solve(&two, &config, 7, &budget).unwrap_or_else(|e| panic!("{objective:?}: {e}"));
        let plan = out.plan.expect("a plan");
        for s in Scheduler::ALL {
            let (actions, sched) =
                schedule(&two, &plan.actions, s).unwrap_or_else(|e| panic!("{objective:?} {s:?}: {e}"));
            replay_check(&two, &actions, &sched).unwrap_or_else(|e| panic!("{s:?}: {e}"));
            assert!(sched.handoffs() > 0, "{s:?}: the plan crosses the line");
        }
    }
}

/// The release test of a transfer point: a place 35 past the line x = 1000 straight ahead of
/// the point sends the taker back toward the retreating giver (below the separation), one
/// 200 off to the side does not, nor one far on the taker's side.
#[test]
fn a_transfer_point_is_refused_when_its_release_brings_the_arms_together() {
    let (ws, arms) = two_sided_arms(1000.0, 0.0);
    let mut robot = RobotModel::default_for(&ws);
    robot.arms = arms.clone();
    let inst = Instance::new(None, ws, vec![disc(1, (400.0, 600.0), (1035.0, 908.0))])
        .expect("an instance")
        .with_robot(robot)
        .expect("a robot");
    let apart = |x, next| super::super::handoff::release_apart(&inst, &arms, 0, 1, x, next);
    assert!(!apart((1000.0, 909.0), (1035.0, 908.0)));
    assert!(apart((1000.0, 708.0), (1035.0, 908.0)));
    assert!(apart((1000.0, 909.0), (1500.0, 908.0)));
}
