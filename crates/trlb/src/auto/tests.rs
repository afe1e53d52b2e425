use super::improve::{accept, polished, remove_buffer_visits};
use super::*;
use crate::fixtures::{cycle3, disc, on_slots, packed, slots, solve_with};
use crate::model::{Instance, Side, Workspace};
use crate::plan::ActionKind;
use crate::rng::rng_from_seed;
use crate::scene::Scene;
use crate::{Pose, validate};

/// Runs `f` with an `Auto` over `inst` and an unlimited budget.
fn with_auto<T>(inst: &Instance, f: impl FnOnce(&mut Auto) -> T) -> T {
    let scene = Scene::new(inst);
    let mut run = Run::new(&scene, &Budget::unlimited(), rng_from_seed(0));
    let config = AutoConfig::default();
    let mut auto = Auto {
        run: &mut run,
        base: Budget::unlimited(),
        config: &config,
        time_share: None,
        seed: None,
        tried: Vec::new(),
    };
    f(&mut auto)
}

fn goal(o: usize, inst: &Instance) -> Action {
    Action {
        object: o,
        to: inst.objects()[o].goal,
        kind: ActionKind::Goal,
    }
}

fn buffer(o: usize, (x, y): (f64, f64)) -> Action {
    Action {
        object: o,
        to: Pose::new(x, y, 0.0),
        kind: ActionKind::Buffer,
    }
}

#[test]
fn a_needless_buffer_visit_goes_and_a_needed_one_stays() {
    let s = slots();
    // One disc, slot 0 -> slot 1, detoured through slot 4: the detour goes.
    let one = on_slots(&[(0, 1)]);
    let detour = vec![buffer(0, s[4]), goal(0, &one)];
    let out = with_auto(&one, |a| remove_buffer_visits(a, &detour)).unwrap();
    assert_eq!(out, vec![goal(0, &one)]);
    // The 3-cycle's optimal plan needs its one buffer visit: nothing to remove.
    let c = cycle3();
    let optimal = vec![buffer(0, s[4]), goal(2, &c), goal(1, &c), goal(0, &c)];
    assert!(validate(&c, &optimal).is_ok());
    assert_eq!(with_auto(&c, |a| remove_buffer_visits(a, &optimal)), None);
    // Two visits where one suffices: polishing leaves a valid plan of the optimal length.
    let twice = vec![
        buffer(0, s[4]),
        buffer(1, s[5]),
        goal(2, &c),
        goal(1, &c),
        goal(0, &c),
    ];
    assert!(validate(&c, &twice).is_ok());
    let p = with_auto(&c, |a| polished(a, twice.clone()));
    assert_eq!(p.len(), 4, "{p:?}");
    assert!(validate(&c, &p).is_ok());
}

#[test]
fn a_buffer_visit_becomes_a_direct_move_when_staying_put_would_collide() {
    // Disc 0 must leave slot 1 before disc 1 lands there; going straight from its buffer
    // to its goal (slot 2) early would be fine, staying put would not.
    let inst = on_slots(&[(1, 2), (0, 1)]);
    let s = slots();
    let plan = vec![buffer(0, s[4]), goal(1, &inst), goal(0, &inst)];
    assert!(validate(&inst, &plan).is_ok());
    let out = with_auto(&inst, |a| remove_buffer_visits(a, &plan)).unwrap();
    assert_eq!(out, vec![goal(0, &inst), goal(1, &inst)]);
    assert!(validate(&inst, &out).is_ok());
}

#[test]
fn the_trace_decreases_ends_at_the_plan_and_starts_at_the_first_plan() {
    let inst = two_cycles();
    for seed in 0..4 {
        let full = solve_with(&inst, "auto", seed, &Budget::unlimited());
        let plan = full.plan.expect("solved");
        let trace = &plan.stats.improvements;
        assert!(!trace.is_empty());
        assert!(
            trace
                .windows(2)
                .all(|w| w[1].actions < w[0].actions && w[1].time_s >= w[0].time_s)
        );
        assert_eq!(trace.last().unwrap().actions, plan.actions.len());
        // Hand-computed: six discs off goal and one buffer per 3-cycle, 8 actions, which a
        // plan in this roomy workspace reaches; the certificate says so exactly then.
        assert_eq!(plan.stats.lower_bound, 8);
        assert_eq!(plan.stats.proven_optimal, plan.actions.len() == 8, "seed {seed}");
        let first = solve_with(&inst, "auto", seed, &Budget::unlimited().with_first_plan_only());
        let first = first.plan.expect("solved");
        assert_eq!(first.stats.improvements.len(), 1);
        assert_eq!(first.actions.len(), trace[0].actions, "seed {seed}");
        assert!(plan.actions.len() <= first.actions.len());
    }
}

#[test]
fn the_tiny_optimum_is_reached_and_proven() {
    let out = solve_with(&cycle3(), "auto", 3, &Budget::unlimited());
    let st = out.plan.unwrap().stats;
    assert_eq!((st.actions, st.lower_bound), (4, 4));
    assert!(st.proven_optimal && st.gap() == 0.0);
}

#[test]
fn same_seed_and_expansion_budget_same_plan() {
    let inst = two_cycles();
    for budget in [Budget::unlimited(), Budget::unlimited().with_max_expansions(40)] {
        let a = solve_with(&inst, "auto", 5, &budget);
        let b = solve_with(&inst, "auto", 5, &budget);
        assert_eq!(a.status, b.status);
        assert_eq!(a.plan.map(|p| p.actions), b.plan.map(|p| p.actions));
        assert_eq!(a.stats.expansions, b.stats.expansions);
    }
}

#[test]
fn every_limit_ends_auto_with_its_status() {
    let inst = two_cycles();
    let none = solve_with(&inst, "auto", 0, &Budget::unlimited().with_max_expansions(0));
    assert_eq!(none.status, Status::ExpansionLimit);
    let out = solve_with(
        &inst,
        "auto",
        0,
        &Budget::with_time_limit(std::time::Duration::ZERO),
    );
    assert_eq!(out.status, Status::TimeLimit);
    // The user's expansion cap holds over all attempts together.
    for cap in [1, 3, 10, 30] {
        let out = solve_with(&inst, "auto", 0, &Budget::unlimited().with_max_expansions(cap));
        assert!(out.stats.expansions <= cap, "{cap}: {:?}", out.stats);
    }
    // A tree node cap of 1 leaves no member able to start: the run ends, not loops.
    let out = solve_with(&inst, "auto", 0, &Budget::unlimited().with_max_nodes(1));
    assert_ne!(out.status, Status::Solved);
}

#[test]
fn an_infeasible_instance_ends_without_a_plan() {
    let out = solve_with(
        &packed(),
        "auto",
        0,
        &Budget::unlimited().with_max_expansions(20_000),
    );
    assert_ne!(out.status, Status::Solved);
    assert!(out.plan.is_none());
}

#[test]
fn the_portfolio_follows_the_facts() {
    let base = AutoConfig::default();
    let names = |f: Facts| {
        let p = Portfolio::new(&f, &base);
        p.lead
            .iter()
            .chain(&p.others)
            .map(Member::label)
            .collect::<Vec<_>>()
    };
    let lead = |f: &Facts| lead_cap(f, &base);
    let sparse = Facts {
        objects: 100,
        density: 0.3,
        largest_component: 3,
    };
    assert_eq!(
        names(sparse),
        [
            "TBM-SP-BST+near+repair",
            "RBM-SP-BST-PP+near+repair+room",
            "RBM-SP-BST+near+repair"
        ]
    );
    let dense = Facts {
        density: 0.5,
        ..sparse
    };
    assert_eq!(
        names(dense),
        ["RBM-SP-BST-PP+near+repair+room", "RBM-SP-BST+near+repair"]
    );
    let dense_small = Facts {
        objects: 6,
        density: 0.6,
        ..sparse
    };
    assert_eq!(
        names(dense_small),
        [
            "RBM-SP-BST-PP+near+repair+room",
            "RBM-SP-BST+near+repair",
            "fallback"
        ]
    );
    let big_component = Facts {
        largest_component: 50,
        ..dense
    };
    // A large component on a dense table: TBM leads, with an attempt of its own.
    assert_eq!(
        names(big_component),
        [
            "TBM-SP-BST+near+repair",
            "RBM-SP-BST-PP+near+repair+room",
            "RBM-SP-BST+near+repair"
        ]
    );
    assert!(lead(&big_component).is_some() && lead(&dense).is_none() && lead(&sparse).is_none());
    // At any size: 10,000 objects too (no fallback member there).
    let big_table = Facts {
        objects: 10_000,
        ..big_component
    };
    assert_eq!(names(big_table)[0], "TBM-SP-BST+near+repair");
    assert!(lead(&big_table).is_some_and(|cap| cap.checks > lead(&big_component).unwrap().checks));
    // The improvers always include TBM, once.
    for f in [sparse, dense, dense_small, big_component, big_table] {
        let m = Portfolio::new(&f, &base).improvers;
        let tbm = m.iter().filter(|m| m.label().starts_with("TBM")).count();
        assert_eq!(tbm, 1);
    }
    // After its own attempt the lead comes last in the rounds.
    let p = Portfolio::new(&big_component, &base);
    let rounds: Vec<String> = p.rounds().into_iter().map(Member::label).collect();
    assert_eq!(rounds.last().unwrap(), "TBM-SP-BST+near+repair");
    assert!((p.first_seeds, p.lead_after_first) == (1, false));
    // The densest tables: PP first with several seeds a round, the lead after the first plan.
    let densest = Facts {
        density: 0.6,
        ..big_component
    };
    let p = Portfolio::new(&densest, &base);
    let rounds: Vec<String> = p.rounds().into_iter().map(Member::label).collect();
    assert_eq!(
        rounds,
        [
            "RBM-SP-BST-PP+near+repair+room",
            "RBM-SP-BST+near+repair",
            "TBM-SP-BST+near+repair"
        ]
    );
    assert!((p.first_seeds, p.lead_after_first) == (base.dense_seeds, true));
    // Without a large component there is no lead to defer, but PP still gets its seeds.
    let p = Portfolio::new(
        &Facts {
            density: 0.6,
            ..dense
        },
        &base,
    );
    assert!((p.first_seeds, p.lead_after_first) == (base.dense_seeds, false));
    // A table below `dense_density` whose largest component holds nearly every object (what
    // uniform rejection placement makes at 0.48) gets the densest tables' schedule; one
    // whose component leaves a tenth of the table out keeps TBM's lead first.
    let entangled = Facts {
        density: 0.48,
        largest_component: 95,
        ..big_component
    };
    assert!(dense_schedule(&entangled, &base) && !dense_schedule(&big_component, &base));
    let p = Portfolio::new(&entangled, &base);
    assert!((p.first_seeds, p.lead_after_first) == (base.dense_seeds, true));
    // On a table of several shapes PP reduces nothing: the lead goes first, PP one seed.
    let p = Portfolio::new(&entangled, &base).for_shapes(false);
    assert!((p.first_seeds, p.lead_after_first) == (1, false));
    let p = Portfolio::new(&densest, &base).for_shapes(true);
    assert!((p.first_seeds, p.lead_after_first) == (base.dense_seeds, true));
    let loose = Facts {
        largest_component: 89,
        ..entangled
    };
    assert!(
        (
            Portfolio::new(&loose, &base).first_seeds,
            dense_schedule(&loose, &base)
        ) == (1, false)
    );
    // Small components never make a table entangled, nor do sparse tables.
    let small = Facts {
        objects: 20,
        largest_component: 20,
        ..entangled
    };
    let sparse_whole = Facts {
        density: 0.3,
        ..entangled
    };
    assert!(!dense_schedule(&small, &base) && !dense_schedule(&sparse_whole, &base));
    // The weighted lead keeps its place.
    let weighted = AutoConfig {
        objective: Objective::Weighted,
        ..AutoConfig::default()
    };
    let p = Portfolio::new(&densest, &weighted);
    assert!((p.first_seeds, p.lead_after_first) == (1, false));
}

#[test]
fn under_weighted_the_weighted_tbm_leads_and_the_unweighted_one_never_runs_first() {
    let base = AutoConfig {
        objective: Objective::Weighted,
        ..AutoConfig::default()
    };
    let weighted = "TBM-SP-BST+near+repair@weighted";
    for (density, largest_component) in [(0.3, 3), (0.5, 3), (0.5, 50)] {
        let f = Facts {
            objects: 100,
            density,
            largest_component,
        };
        let p = Portfolio::new(&f, &base);
        assert_eq!(p.lead.as_ref().map(Member::label).as_deref(), Some(weighted));
        let rounds: Vec<String> = p.rounds().into_iter().map(Member::label).collect();
        assert_ne!(rounds[0], "TBM-SP-BST+near+repair", "{rounds:?}");
        if p.lead_cap.is_none() {
            assert_eq!(rounds[0], weighted);
        }
        assert_eq!(
            p.improvers
                .iter()
                .filter(|m| m.label() == "TBM-SP-BST+near+repair")
                .count(),
            1
        );
    }
    // The dense table with a large component is the one the list positions got wrong.
    let f = Facts {
        objects: 100,
        density: 0.5,
        largest_component: 50,
    };
    let p = Portfolio::new(&f, &base);
    let rounds: Vec<String> = p.rounds().into_iter().map(Member::label).collect();
    assert_eq!(rounds[0], "RBM-SP-BST-PP+near+repair+room");
    assert_eq!(rounds.last().unwrap(), weighted);
}

#[test]
fn the_schedule_alternates_windows_and_replans_and_removal_takes_the_next_place() {
    use super::improve::{Schedule, Step::*};
    let mut s = Schedule::new(2, 3);
    let first: Vec<_> = s.by_ref().take(6).collect();
    assert_eq!(
        first,
        [RemoveVisits, Rebuffer, Window(1), Repair(1), Replan(1), Repair(0)]
    );
    s.improved();
    let next: Vec<_> = s.by_ref().take(4).collect();
    assert_eq!(next, [RemoveVisits, Rebuffer, Replan(2), Repair(0)]);
    // Without TRLB members every step is a whole re-plan.
    let only: Vec<_> = Schedule::new(0, 2).take(4).collect();
    assert_eq!(only, [RemoveVisits, Rebuffer, Replan(0), Replan(1)]);
}

/// Two 3-cycles side by side in a roomy workspace: optimum 8 actions (two buffers).
fn two_cycles() -> Instance {
    let ws = Workspace {
        width: 16.0,
        height: 8.0,
    };
    let mut objs = Vec::new();
    for (k, x0) in [1.5, 9.5].into_iter().enumerate() {
        let xs = [x0, x0 + 2.2, x0 + 4.4];
        for i in 0..3 {
            objs.push(disc((3 * k + i) as u64, (xs[i], 2.0), (xs[(i + 1) % 3], 2.0)));
        }
    }
    Instance::new(None, ws, objs).unwrap()
}

/// The `weighted` objective changes the plan where it should, and only there.
mod weighted {
    use crate::budget::Budget;
    use crate::fixtures::solve_with;
    use crate::model::{Instance, ObjectSpec, Pose, Shape, Workspace};
    use crate::plan::{ActionKind, Plan};

    fn disc(id: u64, radius: f64, start: (f64, f64), goal: (f64, f64), weight: f64) -> ObjectSpec {
        ObjectSpec {
            id,
            shape: Shape::Disc { radius },
            start: Pose::new(start.0, start.1, 0.0),
            goal: Pose::new(goal.0, goal.1, 0.0),
            weight,
        }
    }

    fn instance(objects: Vec<ObjectSpec>) -> Instance {
        let ws = Workspace {
            width: 10.0,
            height: 6.0,
        };
        Instance::new(None, ws, objects).unwrap()
    }

    /// Two unit discs swapping places (a 2-cycle): object 0 weighs `heavy`, object 1 weighs 1.
    fn swap(heavy: f64) -> Instance {
        instance(vec![
            disc(0, 1.0, (3.0, 3.0), (7.0, 3.0), heavy),
            disc(1, 1.0, (7.0, 3.0), (3.0, 3.0), 1.0),
        ])
    }

    /// A heavy disc (0, weight 10) in two 2-cycles with light ones (1 and 2, weight 1): moving
    /// the heavy one twice takes 4 actions (weight 22), the two light ones twice 5 (weight 14).
    fn star() -> Instance {
        instance(vec![
            disc(0, 1.2, (5.0, 1.5), (5.0, 4.5), 10.0),
            disc(1, 0.5, (3.5, 4.5), (4.2, 1.8), 1.0),
            disc(2, 0.5, (6.5, 4.5), (5.8, 1.8), 1.0),
        ])
    }

    fn plan(inst: &Instance, planner: &str, seed: u64) -> Plan {
        let out = solve_with(inst, planner, seed, &Budget::unlimited().with_max_expansions(400));
        out.plan.unwrap_or_else(|| panic!("{planner}: no plan"))
    }

    fn buffered(p: &Plan) -> Vec<usize> {
        p.actions
            .iter()
            .filter(|a| a.kind == ActionKind::Buffer)
            .map(|a| a.object)
            .collect()
    }

    #[test]
    fn a_swap_sends_the_light_object_to_the_buffer() {
        let inst = swap(10.0);
        for seed in 0..4 {
            for planner in ["auto@weighted", "TBM-SP-BST@weighted"] {
                let p = plan(&inst, planner, seed);
                assert_eq!(buffered(&p), vec![1], "{planner} seed {seed}");
                assert_eq!(
                    (p.actions.len(), p.stats.weighted_actions),
                    (3, 12.0),
                    "{planner}"
                );
            }
        }
        // With the weights exchanged the other object waits: that plan costs 21 here.
        let exchanged = instance(vec![
            disc(0, 1.0, (3.0, 3.0), (7.0, 3.0), 1.0),
            disc(1, 1.0, (7.0, 3.0), (3.0, 3.0), 10.0),
        ]);
        let p = plan(&exchanged, "auto@weighted", 0);
        assert_eq!(buffered(&p), vec![0]);
        assert_eq!(crate::execution::weighted_actions(&inst, &p.actions), 21.0);
    }

    #[test]
    fn weighted_and_action_counts_choose_different_plans() {
        let inst = star();
        for seed in 0..3 {
            let a = plan(&inst, "auto", seed);
            assert_eq!(
                (a.actions.len(), a.stats.weighted_actions),
                (4, 22.0),
                "auto seed {seed}"
            );
            assert!(a.stats.proven_optimal);
            let w = plan(&inst, "auto@weighted", seed);
            assert_eq!(
                (w.actions.len(), w.stats.weighted_actions),
                (5, 14.0),
                "weighted seed {seed}"
            );
            let mut b = buffered(&w);
            b.sort_unstable();
            assert_eq!(b, vec![1, 2]);
        }
    }

    #[test]
    fn weights_do_not_change_plans_of_the_default_objective() {
        // The same instances with unit weights and with the weights above: same plans.
        let unit = |inst: &Instance| {
            let objects = inst
                .objects()
                .iter()
                .map(|o| ObjectSpec {
                    weight: 1.0,
                    ..o.clone()
                })
                .collect();
            Instance::new(None, inst.workspace(), objects).unwrap()
        };
        for inst in [star(), swap(10.0), crate::fixtures::cycle3()] {
            for planner in ["auto", "RBM-SP-BST", "TBM-SP-BST"] {
                for seed in 0..2 {
                    let weighted = plan(&inst, planner, seed);
                    let plain = plan(&unit(&inst), planner, seed);
                    assert_eq!(weighted.actions, plain.actions, "{planner} seed {seed}");
                }
            }
        }
    }
}

/// Buffer-visit removal as first written: a scan of every object and of the whole lifetime
/// per visit. The grids of [`remove_buffer_visits`] must give exactly its plans.
fn remove_buffer_visits_plain(auto: &Auto, actions: &[Action]) -> Option<Vec<Action>> {
    let scene = &auto.run.scene;
    let inst = scene.instance;
    let mut acts = actions.to_vec();
    let mut poses: Vec<Pose> = inst.objects().iter().map(|o| o.start).collect();
    let clear = |acts: &[Action], o: usize, pose: Pose, from: usize, to: usize| {
        let f = scene.footprint(o, pose);
        acts[from..to]
            .iter()
            .all(|a| a.object == o || !scene.overlap(&f, &scene.footprint(a.object, a.to)))
    };
    let mut removed = false;
    let mut k = 0;
    while k < acts.len() {
        let a = acts[k];
        let next = (a.kind == ActionKind::Buffer)
            .then(|| (k + 1..acts.len()).find(|&t| acts[t].object == a.object))
            .flatten();
        if let Some(l) = next {
            let (o, q) = (a.object, acts[l].to);
            let fq = scene.footprint(o, q);
            let free = (0..inst.len()).all(|u| u == o || !scene.overlap(&fq, &scene.footprint(u, poses[u])));
            if free && clear(&acts, o, q, k + 1, l) {
                acts[k] = acts[l];
                acts.remove(l);
                removed = true;
                continue;
            }
            if clear(&acts, o, poses[o], k + 1, l) {
                acts.remove(k);
                removed = true;
                continue;
            }
        }
        poses[a.object] = a.to;
        k += 1;
    }
    removed.then(|| crate::finish::cleaned_actions(inst, crate::finish::to_moves(inst, &acts)))
}

#[test]
fn buffer_visit_removal_over_grids_equals_the_plain_scan() {
    let mut compared = 0;
    for (spec, planner) in [
        ("discs:n=150:density=0.5", "RBM-SP-BST-PP+near+repair+room"),
        ("mixed:n=60:density=0.4", "RBM-SP-BST-PP+near+repair+room"),
        ("rectangles:n=80:density=0.45", "RO-SP-BST+near+repair"),
    ] {
        for seed in 0..3 {
            let spec = format!("{spec}:seed={seed}");
            let inst = crate::generate::generate(&spec.parse().unwrap()).unwrap();
            let Some(plan) =
                solve_with(&inst, planner, seed, &Budget::unlimited().with_max_expansions(50)).plan
            else {
                continue;
            };
            let fast = with_auto(&inst, |a| remove_buffer_visits(a, &plan.actions));
            let plain = with_auto(&inst, |a| remove_buffer_visits_plain(a, &plan.actions));
            assert_eq!(fast, plain, "{spec} with {planner}");
            compared += usize::from(fast.is_some());
        }
    }
    // The comparison is not vacuous: most of these plans have visits to remove.
    assert!(compared >= 5, "only {compared} plans had visits removed");
}

/// Every attempt's components are the run's (`Stats::components` is "summed over its calls"):
/// two attempts count twice what one does. Before the meter, the second overwrote the first.
#[test]
fn components_add_up_over_attempts() {
    let inst = cycle3();
    let (start, end) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    let member = Member::Trlb(trlb_member(&AutoConfig::default(), PrimitiveKind::Rbm, false));
    let cap = Effort {
        expansions: 1,
        checks: u64::MAX,
    };
    with_auto(&inst, |auto| {
        let run_budget = auto.run.budget.clone();
        assert!(
            auto.search(&member, &start, &end, cap).is_ok(),
            "within the run's budget"
        );
        let one = auto.run.components;
        let work = run_budget.spent();
        assert!(one.0 >= 1, "the 3-cycle is a component: {one:?}");
        assert!(
            auto.search(&member, &start, &end, cap).is_ok(),
            "within the run's budget"
        );
        assert_eq!(auto.run.components, (2 * one.0, 2 * one.1));
        // The expansions and collision tests of both attempts are the run's too.
        let both = run_budget.spent();
        assert_eq!(both.expansions, 2 * work.expansions);
        assert!(both.checks > work.checks && work.checks > 0, "{work:?} {both:?}");
    });
}

/// A collision-test cap hit is its own status, and an attempt stopped by it may go on with a
/// larger cap (`Capped`), as one stopped by its expansion cap.
#[test]
fn an_attempt_on_its_check_cap_ends_with_check_limit() {
    let inst = cycle3();
    let (start, end) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    let member = Member::Trlb(trlb_member(&AutoConfig::default(), PrimitiveKind::Rbm, false));
    let cap = Effort {
        expansions: 100,
        checks: 0,
    };
    with_auto(&inst, |auto| {
        let r = auto
            .search(&member, &start, &end, cap)
            .ok()
            .expect("within the run's budget");
        assert_eq!(r.err(), Some(Status::CheckLimit));
        assert!(matches!(
            auto.attempt(&member, &start, &end, cap),
            Ok(Attempt::Capped)
        ));
    });
}

/// One budget serves several runs, each with its caps in full (every run counts on a meter
/// of its own): the second run of the same seed and caps is the first one again.
#[test]
fn a_budget_reused_gives_each_run_its_caps_in_full() {
    let inst = on_slots(&[(0, 1), (1, 2), (2, 0), (3, 4), (4, 3)]);
    let budget = Budget::unlimited()
        .with_max_expansions(64)
        .with_max_checks(1 << 20);
    let first = solve_with(&inst, "auto", 3, &budget);
    let again = solve_with(&inst, "auto", 3, &budget);
    assert_eq!(first.status, again.status);
    assert_eq!(first.stats.expansions, again.stats.expansions);
    assert_eq!(first.stats.collision_checks, again.stats.collision_checks);
    assert_eq!(first.plan.map(|p| p.actions), again.plan.map(|p| p.actions));
}

#[test]
fn a_candidate_the_validator_rejects_is_an_error_not_dropped() {
    let (s, c) = (slots(), cycle3());
    let valid = vec![
        buffer(0, s[4]),
        buffer(1, s[5]),
        goal(2, &c),
        goal(1, &c),
        goal(0, &c),
    ];
    // Shorter, so worth checking, but every goal is still occupied: invalid.
    let invalid = vec![goal(2, &c), goal(1, &c), goal(0, &c)];
    assert!(validate(&c, &invalid).is_err());
    let verdict = with_auto(&c, |a| accept(a, invalid, &valid, "an operator"));
    assert!(matches!(verdict, Err(Stop::Invalid(_, by)) if by == "an operator"));
    // Through `solve` the rejection is a `SolveError` naming the planner and the operator
    // (solve.rs maps `Stop::Invalid`); a valid shorter candidate is accepted.
    let shorter = vec![buffer(0, s[4]), goal(2, &c), goal(1, &c), goal(0, &c)];
    let ok = with_auto(&c, |a| accept(a, shorter, &valid, "an operator"));
    assert!(matches!(ok, Ok(Some((a, _))) if a.len() == 4));
}

/// On a small table whose improvement steps stall above the optimum, the optimal search gets
/// the time left and shortens the plan (issue 28, item 4): a 10-disc table at density 0.5
/// (seed 12) where the steps end at 14 actions and only that search finds 13. (The seeds
/// used before, 6 and 4, stopped meeting this premise as PP and the repair greedy improved:
/// their steps now reach what the search would.)
#[test]
fn a_small_table_ends_with_the_optimal_search_plan() {
    let spec: crate::generate::GeneratorSpec = "discs:n=10:density=0.5:seed=12".parse().unwrap();
    let inst = crate::generate::generate(&spec).unwrap();
    let with = solve_with(&inst, "auto", 0, &Budget::unlimited());
    let plan = with.plan.expect("solved");
    assert_eq!(plan.stats.improvements.last().unwrap().by, "optimal search");
    // Without it the same run stops above the plan the search found.
    let off = PlannerConfig::Auto(AutoConfig {
        optimal_max_objects: 0,
        ..AutoConfig::default()
    });
    let without = crate::solve(&inst, &off, 0, &Budget::unlimited()).unwrap();
    assert!(without.plan.expect("solved").stats.actions > plan.stats.actions);
}

/// Issue 28, items 1 and 2: the optimal-search step starts from `auto`'s plan as its upper
/// bound. On 5 discs at density 0.5 (seed 7) `auto`'s 7 actions stand against a lower bound
/// of 6; every level is searched out below 7 without a plan, so `auto`'s statistics carry
/// the proof that no plan over the candidates is shorter. Cut by an expansion cap before any
/// level is searched out, the same run carries no claim (its frontier bound is not one).
#[test]
fn auto_carries_the_optimal_search_claim_only_when_it_closed() {
    let spec: crate::generate::GeneratorSpec = "discs:n=5:density=0.5:seed=7".parse().unwrap();
    let inst = crate::generate::generate(&spec).unwrap();
    let st = solve_with(&inst, "auto", 0, &Budget::unlimited()).stats;
    assert_eq!((st.actions, st.lower_bound, st.proven_optimal), (7, 6, false));
    assert!(st.optimal_among_candidates, "{st:?}");
    assert_eq!((st.candidate_level, st.candidate_lower_bound), (Some(3), Some(7)));
    // The plan is `auto`'s own: the search found none shorter, so the trace has no entry of it.
    assert!(st.improvements.iter().all(|i| i.by != "optimal search"));
    let st = solve_with(&inst, "auto", 0, &Budget::unlimited().with_max_expansions(100)).stats;
    assert_eq!(st.actions, 7);
    assert!(!st.optimal_among_candidates);
    assert_eq!((st.candidate_level, st.candidate_lower_bound), (None, None));
}

/// The first-plan schedule of `auto` (default configuration) on `inst` with `seed` and
/// `budget`: the attempts it made, in order, and the first plan's actions.
fn first_schedule(inst: &Instance, seed: u64, budget: &Budget) -> (Vec<Tried>, Option<Vec<Action>>) {
    let scene = Scene::new(inst);
    let budget = budget.clone().with_first_plan_only();
    let mut run = Run::new(&scene, &budget, rng_from_seed(seed));
    let start = inst.arrangement(Side::Start);
    let goal = inst.arrangement(Side::Goal);
    let moving = scene.moving(&start, &goal);
    let g = scene.dependency_graph(&start, &goal, &moving);
    let facts = Facts::of(&run, &g);
    let config = AutoConfig::default();
    let portfolio = Portfolio::new(&facts, &config);
    // The run's own budget (its fresh meter), as `solve` gives it to `auto`.
    let base = run.budget.clone();
    let mut auto = Auto {
        run: &mut run,
        base,
        config: &config,
        time_share: None,
        seed: None,
        tried: Vec::new(),
    };
    let plan = auto
        .first_plan(&portfolio, &start, &goal)
        .ok()
        .map(|(b, _)| b.actions);
    (auto.tried, plan)
}

/// A dense table: discs at density 0.6 made by `trlb generate` (the spec is the file's first
/// line) and committed as poses, one disc a line (`start x y goal x y`), so that generator
/// changes cannot change it.
fn dense_table() -> Instance {
    table_of(include_str!("dense_table.txt"))
}

/// The table of a file in `dense_table.txt`'s form.
fn table_of(text: &str) -> Instance {
    let mut lines = text.lines();
    let radius: f64 = lines
        .next()
        .and_then(|l| l.split_whitespace().last())
        .and_then(|r| r.parse().ok())
        .expect("the first line ends with the radius");
    let objects = lines
        .enumerate()
        .map(|(i, l)| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            crate::fixtures::disc_of(radius, i as u64, (v[0], v[1]), (v[2], v[3]))
        })
        .collect();
    let ws = Workspace {
        width: 1000.0,
        height: 1000.0,
    };
    Instance::new(Some("dense table".into()), ws, objects).unwrap()
}

#[test]
fn on_a_dense_table_a_second_pp_seed_in_the_first_round_gives_the_first_plan() {
    // A table where the seed line fails in the first round and a drawn seed plans within the
    // round's caps (PP `+room` alone: 23 local-planner calls with seed 0, 2 with seed 2).
    // `dense_table.txt`, the table of this test before the seed line, is one where seed 0
    // plans within the line's first caps.
    let inst = table_of(include_str!("dense_table_16.txt"));
    assert!(inst.density() >= AutoConfig::default().dense_density);
    let pp = "RBM-SP-BST-PP+near+repair+room".to_string();
    let first = Effort::first(&AutoConfig::default(), inst.len());
    // The seed line's attempt has its factor times the round's caps.
    let line = first.times(AutoConfig::default().seed_line_factor);
    let attempt = |found, seed: Option<u64>| Tried {
        member: pp.clone(),
        cap: if seed.is_some() { line } else { first },
        seed,
        found,
    };
    let mut lucky = None;
    for seed in 0..64 {
        let (tried, plan) = first_schedule(&inst, seed, &Budget::unlimited());
        // The round opens with the seed line: PP with seed 0, whatever the run's seed.
        assert_eq!(tried[0].seed, Some(0), "seed {seed}: {tried:?}");
        // Before, the second attempt of the first round was another member's.
        if tried.len() > 1 {
            assert_eq!(tried[1].member, pp, "seed {seed}: {tried:?}");
        }
        if tried == [attempt(false, Some(0)), attempt(true, None)] {
            assert!(validate(&inst, &plan.expect("a plan")).is_ok());
            lucky.get_or_insert(seed);
        }
    }
    // The table is one where the first PP seed fails and the next one plans, for some run.
    assert!(
        lucky.is_some(),
        "no seed whose first PP attempt failed and second planned"
    );
}

/// PP and PP `+room` (auto's PP member) on a table that had no cheap seed
/// (`dense_table_4.txt`, `discs:n=20:density=0.6:seed=4`): before `+near` slid its samples
/// out of what they overlap, the paper's PP with `+near` planned there with none of seeds
/// 0..3 within 300 local-planner calls (its buffers found no free pose); with the slides it
/// plans with every one, and `+room` with seed 1 (as before the slides).
#[test]
fn pp_and_pp_room_plan_on_a_tight_table_within_300_calls() {
    let inst = table_of(include_str!("dense_table_4.txt"));
    let budget = Budget::unlimited()
        .with_max_expansions(300)
        .with_first_plan_only();
    let runs = (0..4).map(|seed| ("RBM-SP-BST-PP+near+repair", seed));
    for (planner, seed) in runs.chain([("RBM-SP-BST-PP+near+repair+room", 1)]) {
        let out = solve_with(&inst, planner, seed, &budget);
        let plan = out
            .plan
            .unwrap_or_else(|| panic!("{planner} seed {seed}: no plan"));
        assert!(validate(&inst, &plan.actions).is_ok(), "{planner} seed {seed}");
    }
}

#[test]
fn the_first_plan_schedule_is_deterministic_for_a_seed_and_caps() {
    let inst = dense_table();
    let budgets = [
        Budget::unlimited(),
        Budget::unlimited().with_max_expansions(6),
        Budget::unlimited().with_max_checks(20_000),
    ];
    for budget in &budgets {
        for seed in 0..4 {
            let a = first_schedule(&inst, seed, budget);
            assert!(!a.0.is_empty());
            assert_eq!(a, first_schedule(&inst, seed, budget), "seed {seed}");
        }
    }
    // A run cap cuts the schedule short: the attempts before the one it cut are the
    // unlimited run's (same seeds, same caps).
    for seed in 0..4 {
        let all = first_schedule(&inst, seed, &budgets[0]).0;
        let capped = first_schedule(&inst, seed, &budgets[1]).0;
        let cut = capped.len() - 1;
        assert!(
            capped.len() <= all.len() && capped[..cut] == all[..cut],
            "seed {seed}"
        );
    }
}

/// A dense generated table and a first plan of it by PP (long, with many buffer visits):
/// what the improvement operators start from.
fn dense_start(n: usize, seed: u64) -> (Instance, Vec<Action>) {
    let spec: crate::generate::GeneratorSpec =
        format!("discs:n={n}:density=0.6:seed={seed}").parse().unwrap();
    let inst = crate::generate::generate(&spec).unwrap();
    // PP within a cap (it may search long on some tables), else auto's first plan.
    let capped = Budget::unlimited().with_max_expansions(100);
    let plan = solve_with(&inst, "RBM-SP-BST-PP+near+repair+room", seed, &capped)
        .plan
        .or_else(|| solve_with(&inst, "auto", seed, &Budget::unlimited().with_first_plan_only()).plan)
        .expect("a first plan of the dense table");
    (inst, plan.actions)
}

/// Every candidate of the new operators (destroy-and-repair windows by every TRLB member of
/// the portfolio, buffer re-choice) is a valid plan, shorter than the one it came from, on
/// generated dense tables; each operator is applied to its own output as long as it pays.
/// The proptest seed of the dense tables drawn below (6: on seed 3's tables buffer re-choice
/// found nothing once PP left aside objects where they stand, as the authors' PP does; on
/// seed 5's, 7-10, 12 and 13 nothing once `+near` kept buffers off the goals filled in their
/// lifetimes and slid samples into gaps, which is the re-choice's own aim).
const SEED_OF_DENSE_CASES: u64 = 6;

#[test]
fn repair_and_buffer_rechoice_return_only_valid_shorter_plans_on_dense_tables() {
    use super::repair::{greedy, rechoose_buffers, repair};
    use proptest::prelude::*;
    // A fixed seed: the closing assertion says that both operators pay on some of these
    // tables, which holds for these draws and need not for every draw (CI once drew two
    // tables where neither paid).
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 2,
        rng_seed: proptest::test_runner::RngSeed::Fixed(SEED_OF_DENSE_CASES),
        ..ProptestConfig::default()
    });
    let (repaired, rechosen) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    runner
        .run(&(20usize..=24, 0u64..1000), |(n, seed)| {
            let (inst, first) = dense_start(n, seed);
            let facts = Facts {
                objects: n,
                density: inst.density(),
                largest_component: n,
            };
            let portfolio = Portfolio::new(&facts, &AutoConfig::default());
            with_auto(&inst, |auto| {
                let cap = Effort {
                    expansions: 24,
                    checks: 20_000,
                };
                let mut plan = first.clone();
                for member in portfolio
                    .improvers
                    .iter()
                    .filter(|m| matches!(m, Member::Trlb(_)))
                {
                    for _ in 0..2 {
                        if let Some((shorter, by)) = repair(auto, member, &plan, cap) {
                            prop_assert!(validate(&inst, &shorter).is_ok(), "{by}");
                            prop_assert!(shorter.len() < plan.len());
                            plan = shorter;
                            repaired.set(repaired.get() + 1);
                        }
                    }
                }
                // The greedy alone on the whole table: valid whenever it ends within 3 n moves.
                let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
                if let Some(moves) = greedy(auto, &start, &goal, 3 * n) {
                    let actions = crate::finish::cleaned_actions(&inst, moves);
                    prop_assert!(validate(&inst, &actions).is_ok(), "greedy");
                }
                let mut plan = first.clone();
                while let Some(shorter) = rechoose_buffers(auto, &plan) {
                    prop_assert!(validate(&inst, &shorter).is_ok(), "buffer re-choice");
                    prop_assert!(shorter.len() < plan.len());
                    plan = shorter;
                    rechosen.set(rechosen.get() + 1);
                }
                Ok(())
            })
        })
        .unwrap();
    // Both operators do find something on these tables (else the test would prove nothing).
    assert!(
        repaired.get() > 0 && rechosen.get() > 0,
        "repaired {}, re-chosen {}",
        repaired.get(),
        rechosen.get()
    );
}

/// `auto` on a dense table under expansion and collision-test caps (no clock) is the same
/// plan, trace steps included, for the same seed, and the trace names the new steps.
#[test]
fn dense_improvement_is_deterministic_under_caps_and_names_its_steps() {
    let spec: crate::generate::GeneratorSpec = "discs:n=30:density=0.6:seed=1".parse().unwrap();
    let inst = crate::generate::generate(&spec).unwrap();
    let budget = Budget::unlimited()
        .with_max_expansions(3000)
        .with_max_checks(30_000_000);
    let first = solve_with(&inst, "auto", 7, &budget).plan.expect("solved");
    let again = solve_with(&inst, "auto", 7, &budget).plan.expect("solved");
    assert_eq!(first.actions, again.actions);
    let steps = |p: &crate::Plan| {
        p.stats
            .improvements
            .iter()
            .map(|i| i.by.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(steps(&first), steps(&again));
    assert!(
        steps(&first)
            .iter()
            .any(|s| s.starts_with("window repair") || s == "buffer re-choice"),
        "{:?}",
        steps(&first)
    );
}

/// An attempt's caps reach inside its local-planner calls: the states of RBM's
/// running-buffer search count on the run's meter, and an attempt whose state cap
/// (`AutoConfig::states_per_expansion` per call) is small returns early with `state_limit`
/// (`Capped`: a later round may go on). Before, one RBM call on this table's 56-disc
/// component searched 480,000 states (a second) inside a first-round attempt.
#[test]
fn a_capped_attempt_stops_inside_the_primitive_search() {
    let spec: crate::generate::GeneratorSpec = "discs:n=60:density=0.6:seed=15".parse().unwrap();
    let inst = crate::generate::generate(&spec).unwrap();
    let (start, end) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    let member = Member::Trlb(trlb_member(&AutoConfig::default(), PrimitiveKind::Rbm, false));
    let cap = Effort {
        expansions: 4,
        checks: u64::MAX,
    };
    let attempt = |states_per_expansion: u64| {
        let scene = Scene::new(&inst);
        let mut run = Run::new(&scene, &Budget::unlimited(), rng_from_seed(1));
        let config = AutoConfig {
            states_per_expansion,
            ..AutoConfig::default()
        };
        let base = run.budget.clone();
        let mut auto = Auto {
            run: &mut run,
            base: base.clone(),
            config: &config,
            time_share: None,
            seed: None,
            tried: Vec::new(),
        };
        let result = auto
            .search(&member, &start, &end, cap)
            .ok()
            .expect("within the run's budget");
        let capped = matches!(auto.attempt(&member, &start, &end, cap), Ok(Attempt::Capped));
        (result.err(), base.spent(), capped)
    };
    let (_, free, _) = attempt(u64::MAX / 8);
    // The search's states are on the meter: far more than a small cap allows.
    assert!(free.states > 20_000, "{free:?}");
    let (status, capped, goes_on) = attempt(100);
    assert_eq!(status, Some(Status::StateLimit));
    assert!(goes_on, "an attempt on its state cap is Capped");
    // Both attempts together (the second with a fresh cap) stay near twice the cap, and
    // the first stopped inside its first local-planner calls.
    assert!(capped.states <= 2 * (4 * 100 + inst.len() as u64), "{capped:?}");
    assert!(capped.expansions < free.expansions + 4, "{capped:?} {free:?}");
}

/// On a dense table with a lead attempt and objects of mixed sizes TBM `+small` leads (and
/// comes last in the rounds), the plain TBM stays an improver; equal sizes, sparse tables and
/// `weighted` keep their lead.
#[test]
fn mixed_sizes_get_the_small_lead() {
    let base = AutoConfig::default();
    let f = Facts {
        objects: 1000,
        density: 0.5,
        largest_component: 900,
    };
    let lead = |p: &Portfolio| p.lead.as_ref().map(Member::label);
    let p = Portfolio::new(&f, &base).with_small_lead(2.85, &base);
    assert_eq!(lead(&p).as_deref(), Some("TBM-SP-BST+near+repair+small"));
    assert_eq!(
        p.rounds().last().map(|m| m.label()).as_deref(),
        Some("TBM-SP-BST+near+repair+small")
    );
    let improvers: Vec<String> = p.improvers.iter().map(Member::label).collect();
    assert!(
        improvers.contains(&"TBM-SP-BST+near+repair".to_string()),
        "{improvers:?}"
    );
    assert_eq!(p.lead_time_share, base.small_lead_time_share);
    assert_eq!(p.lead_cap.map(|c| c.expansions), Some(base.small_lead_expansions));
    let same = Portfolio::new(&f, &base).with_small_lead(1.0, &base);
    assert_eq!(same.lead_time_share, base.lead_time_share);
    assert_eq!(lead(&same).as_deref(), Some("TBM-SP-BST+near+repair"));
    let sparse = Facts { density: 0.3, ..f };
    let p = Portfolio::new(&sparse, &base).with_small_lead(2.85, &base);
    assert_eq!(lead(&p).as_deref(), Some("TBM-SP-BST+near+repair"));
    let weighted = AutoConfig {
        objective: Objective::Weighted,
        ..AutoConfig::default()
    };
    let p = Portfolio::new(&f, &weighted).with_small_lead(2.85, &weighted);
    assert_eq!(lead(&p).as_deref(), Some("TBM-SP-BST+near+repair@weighted"));
}
