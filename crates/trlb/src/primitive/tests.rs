use super::*;
use crate::graph::is_monotone;
use crate::graph::tests::{brute_min_fvs, graph_strategy};
use crate::rng::rng_from_seed;
use proptest::prelude::*;

fn nbr(g: &Digraph, v: usize) -> u32 {
    g.successors(v).iter().map(|&w| 1u32 << w).sum()
}

fn buf_of(g: &Digraph, s: u32) -> u32 {
    let mut n = 0;
    for v in 0..g.len() {
        if s >> v & 1 == 1 {
            n |= nbr(g, v);
        }
    }
    n & !s
}

/// Cost of placing `x` after the set `s`: `|buf(S) ∪ (N(x) \ S)|`.
fn step_cost(g: &Digraph, s: u32, x: usize) -> u32 {
    (buf_of(g, s) | (nbr(g, x) & !s)).count_ones()
}

/// `r[S]` = minimum over completions from `S` of the largest remaining step cost.
fn remaining_mrb(g: &Digraph) -> Vec<u32> {
    let n = g.len();
    let full = (1u32 << n) - 1;
    let mut r = vec![0u32; 1 << n];
    for s in (0..full).rev() {
        r[s as usize] = (0..n)
            .filter(|&x| s >> x & 1 == 0)
            .map(|x| step_cost(g, s, x).max(r[(s | 1 << x) as usize]))
            .min()
            .unwrap();
    }
    r
}

/// Minimum over orders of buffer visits (subset DP).
fn min_order_buffers(g: &Digraph) -> u32 {
    let n = g.len();
    let mut h = vec![u32::MAX; 1 << n];
    h[0] = 0;
    for s in 1u32..1 << n {
        for x in 0..n {
            if s >> x & 1 == 1 {
                let t = s & !(1 << x);
                let new = (nbr(g, x) & !t & !buf_of(g, t)).count_ones();
                h[s as usize] = h[s as usize].min(h[t as usize] + new);
            }
        }
    }
    h[(1usize << n) - 1]
}

fn permutations(n: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut p: Vec<usize> = (0..n).collect();
    fn rec(p: &mut Vec<usize>, k: usize, out: &mut Vec<Vec<usize>>) {
        if k == p.len() {
            out.push(p.clone());
            return;
        }
        for i in k..p.len() {
            p.swap(k, i);
            rec(p, k + 1, out);
            p.swap(k, i);
        }
    }
    rec(&mut p, 0, &mut out);
    out
}

fn plan_with(kind: PrimitiveKind, g: &Digraph, seed: u64) -> PrimitivePlan {
    let mut planner = PrimitivePlanner::new(kind, PrimitiveOptions::default());
    planner.plan(g, &mut rng_from_seed(seed), &Budget::unlimited())
}

proptest! {
    #[test]
    fn rbm_is_minimum(g in graph_strategy(10), seed in any::<u64>()) {
        let best = remaining_mrb(&g)[0] as usize;
        let p = plan_with(PrimitiveKind::Rbm, &g, seed);
        prop_assert_eq!(check_primitive_plan(&g, &p.actions), Ok(()));
        prop_assert!(p.optimal);
        prop_assert_eq!(p.running_buffer, best);
        prop_assert_eq!(running_buffer(&g, &p.actions), best);
        prop_assert_eq!(p.total_buffers, p.actions.len() - g.len());
    }

    #[test]
    fn oracles_agree_with_all_orders(g in graph_strategy(7)) {
        let (mut rb, mut tb) = (usize::MAX, usize::MAX);
        for order in permutations(g.len()) {
            let p = plan_from_order(&g, &order);
            prop_assert_eq!(check_primitive_plan(&g, &p.actions), Ok(()));
            rb = rb.min(p.running_buffer);
            tb = tb.min(p.total_buffers);
        }
        prop_assert_eq!(rb, remaining_mrb(&g)[0] as usize);
        prop_assert_eq!(tb, min_order_buffers(&g) as usize);
        prop_assert_eq!(tb, brute_min_fvs(&g));
    }

    /// The free-move claim: if `N(x) \ S ⊆ buf(S)`, placing `x` costs `|buf(S)|` and does not
    /// raise the best remaining running buffer.
    #[test]
    fn free_moves_never_hurt(g in graph_strategy(9)) {
        let n = g.len();
        let r = remaining_mrb(&g);
        for s in 0u32..(1 << n) {
            let b = buf_of(&g, s);
            for x in (0..n).filter(|&x| s >> x & 1 == 0) {
                if nbr(&g, x) & !s & !b == 0 {
                    prop_assert_eq!(step_cost(&g, s, x), b.count_ones());
                    prop_assert!(r[(s | 1 << x) as usize] <= r[s as usize]);
                }
            }
        }
    }

    #[test]
    fn tbm_is_minimum(g in graph_strategy(10), seed in any::<u64>()) {
        let best = brute_min_fvs(&g);
        let p = plan_with(PrimitiveKind::Tbm, &g, seed);
        prop_assert_eq!(check_primitive_plan(&g, &p.actions), Ok(()));
        prop_assert!(p.optimal);
        prop_assert_eq!(p.total_buffers, best);
        prop_assert_eq!(p.total_buffers as u32, min_order_buffers(&g));
    }

    #[test]
    fn ro_is_valid(g in graph_strategy(10), seed in any::<u64>()) {
        let p = plan_with(PrimitiveKind::Ro, &g, seed);
        prop_assert_eq!(check_primitive_plan(&g, &p.actions), Ok(()));
        prop_assert!(!p.optimal);
        prop_assert_eq!(p.running_buffer, running_buffer(&g, &p.actions));
    }

    #[test]
    fn same_seed_same_plan(g in graph_strategy(10), seed in any::<u64>()) {
        for kind in [PrimitiveKind::Rbm, PrimitiveKind::Tbm, PrimitiveKind::Ro] {
            prop_assert_eq!(plan_with(kind, &g, seed), plan_with(kind, &g, seed));
        }
    }

    /// Repeated calls on one planner (cached MRB, dead states) stay optimal; tiny effort caps
    /// still give valid plans.
    #[test]
    fn cached_and_capped_plans(g in graph_strategy(10), seed in any::<u64>()) {
        let best = remaining_mrb(&g)[0] as usize;
        let mut planner = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default());
        let mut rng = rng_from_seed(seed);
        for _ in 0..4 {
            let p = planner.plan(&g, &mut rng, &Budget::unlimited());
            prop_assert_eq!(check_primitive_plan(&g, &p.actions), Ok(()));
            prop_assert!(p.optimal);
            prop_assert_eq!(p.running_buffer, best);
        }
        for kind in [PrimitiveKind::Rbm, PrimitiveKind::Tbm] {
            let mut capped = PrimitivePlanner::new(kind, PrimitiveOptions { max_states: 1 });
            let p = capped.plan(&g, &mut rng, &Budget::unlimited());
            prop_assert_eq!(check_primitive_plan(&g, &p.actions), Ok(()));
            prop_assert!(p.running_buffer >= best);
            if p.optimal && kind == PrimitiveKind::Rbm {
                prop_assert_eq!(p.running_buffer, best);
            }
        }
    }
}

fn complete(n: usize) -> Digraph {
    let mut g = Digraph::new(n);
    for i in 0..n {
        for j in 0..n {
            g.add_edge(i, j);
        }
    }
    g
}

#[test]
fn hand_made_cases() {
    let two = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
    let p = plan_with(PrimitiveKind::Rbm, &two, 1);
    assert_eq!((p.running_buffer, p.total_buffers, p.optimal), (1, 1, true));
    let k3 = complete(3);
    let p = plan_with(PrimitiveKind::Rbm, &k3, 1);
    assert_eq!((p.running_buffer, p.optimal), (2, true));
    let p = plan_with(PrimitiveKind::Tbm, &k3, 1);
    assert_eq!((p.total_buffers, p.optimal), (2, true));
    let dag = Digraph::from_edges(5, &[(0, 1), (1, 2), (0, 2), (3, 4), (4, 2)]);
    assert!(is_monotone(&dag));
    for kind in [PrimitiveKind::Rbm, PrimitiveKind::Tbm] {
        let p = plan_with(kind, &dag, 3);
        assert_eq!((p.running_buffer, p.total_buffers, p.optimal), (0, 0, true));
        assert!(p.actions.iter().all(|a| a.movement == PrimitiveMove::StartToGoal));
    }
    let empty = Digraph::new(0);
    assert_eq!(plan_with(PrimitiveKind::Rbm, &empty, 0).actions, vec![]);
}

#[test]
fn kinds_parse_and_print() {
    for k in [PrimitiveKind::Rbm, PrimitiveKind::Tbm, PrimitiveKind::Ro] {
        assert_eq!(k.to_string().parse::<PrimitiveKind>(), Ok(k));
        assert_eq!(k.to_string().to_lowercase().parse::<PrimitiveKind>(), Ok(k));
    }
    assert!("rbmx".parse::<PrimitiveKind>().is_err());
}

#[test]
fn checker_rejects_bad_plans() {
    let g = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
    let a = |vertex, movement| PrimitiveAction { vertex, movement };
    use PrimitiveMove::*;
    assert!(check_primitive_plan(&g, &[a(1, StartToBuffer), a(0, StartToGoal), a(1, BufferToGoal)]).is_ok());
    let err = |plan: &[PrimitiveAction]| check_primitive_plan(&g, plan).unwrap_err().to_string();
    assert_eq!(
        err(&[a(0, StartToGoal), a(1, StartToGoal)]),
        "action 0: vertex 0 goes to its goal while 1 still blocks it"
    );
    assert_eq!(
        err(&[a(1, StartToBuffer), a(0, StartToGoal), a(1, StartToGoal)]),
        "action 2: StartToGoal of vertex 1 from the wrong place"
    );
    assert_eq!(
        err(&[a(1, StartToBuffer), a(0, StartToGoal)]),
        "vertex 1 never reaches its goal"
    );
    assert_eq!(
        err(&[a(1, StartToBuffer), a(1, StartToBuffer)]),
        "action 1: vertex 1 is not at its start"
    );
    assert_eq!(
        err(&[a(2, StartToGoal)]),
        "action 0: vertex 2 out of range (n = 2)"
    );
    assert!(
        check_primitive_plan(
            &g,
            &[
                a(1, StartToBuffer),
                a(0, StartToGoal),
                a(1, BufferToGoal),
                a(0, StartToGoal)
            ]
        )
        .is_err()
    );
}

/// Disc-like dependency graph: `i -> j` when goal point `i` is within `2r` of start point `j`.
pub(crate) fn disc_graph(n: usize, density: f64, seed: u64) -> Digraph {
    let mut rng = rng_from_seed(seed);
    let r = (density / (n as f64 * std::f64::consts::PI)).sqrt();
    let mut pts = || -> Vec<(f64, f64)> {
        (0..n)
            .map(|_| (rng.random::<f64>(), rng.random::<f64>()))
            .collect()
    };
    let (start, goal) = (pts(), pts());
    let mut g = Digraph::new(n);
    for (i, gi) in goal.iter().enumerate() {
        for (j, sj) in start.iter().enumerate() {
            if (gi.0 - sj.0).hypot(gi.1 - sj.1) <= 2.0 * r {
                g.add_edge(i, j);
            }
        }
    }
    g
}

#[test]
fn variety_over_seeds() {
    let cycle = Digraph::from_edges(6, &(0..6).map(|i| (i, (i + 1) % 6)).collect::<Vec<_>>());
    let g = disc_graph(30, 0.5, 11);
    for graph in [&cycle, &g, &complete(5)] {
        let plans: std::collections::HashSet<Vec<PrimitiveAction>> = (0..20)
            .map(|seed| plan_with(PrimitiveKind::Rbm, graph, seed).actions)
            .collect();
        assert!(plans.len() > 1, "RBM gave one plan only");
        let mut planner = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default());
        let mut rng = rng_from_seed(5);
        let cached: std::collections::HashSet<Vec<PrimitiveAction>> = (0..20)
            .map(|_| planner.plan(graph, &mut rng, &Budget::unlimited()).actions)
            .collect();
        assert!(cached.len() > 1, "cached RBM gave one plan only");
    }
}

#[test]
fn large_components() {
    let n = 20_000;
    let g = Digraph::from_edges(n, &(0..n).map(|i| (i, (i + 1) % n)).collect::<Vec<_>>());
    for kind in [PrimitiveKind::Rbm, PrimitiveKind::Tbm, PrimitiveKind::Ro] {
        let p = plan_with(kind, &g, 1);
        assert_eq!(check_primitive_plan(&g, &p.actions), Ok(()));
        if kind != PrimitiveKind::Ro {
            assert_eq!((p.running_buffer, p.total_buffers), (1, 1));
        }
    }
    // Mid-sized dense-ish component goes through the 2- and 4-word bit sets.
    for n in [100, 200] {
        let g = disc_graph(n, 0.4, 3);
        let p = plan_with(PrimitiveKind::Rbm, &g, 2);
        assert_eq!(check_primitive_plan(&g, &p.actions), Ok(()));
    }
}

/// RBM's running-buffer states count on the budget's meter, and a state cap
/// (`Budget::max_states`) stops the search there with a valid (greedy) plan, as the deadline
/// does; without a cap the plan is the one an uncounted search makes.
#[test]
fn rbm_counts_its_states_on_the_meter_and_stops_at_the_state_cap() {
    // The first disc-like graph of 56 vertices whose exact search stores many states.
    let (g, free, states) = (0..256)
        .find_map(|seed| {
            let g = disc_graph(56, 1.0, seed);
            let budget = Budget::unlimited();
            let mut planner = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default());
            let plan = planner.plan(&g, &mut rng_from_seed(1), &budget);
            let states = budget.spent().states;
            (states > 10_000).then_some((g, plan, states))
        })
        .expect("a graph whose RBM search stores states");
    // Counting changes nothing: a search under an unlimited budget makes the plan it made.
    assert_eq!(free, plan_with(PrimitiveKind::Rbm, &g, 1));
    for cap in [1, 100, 2_000] {
        let budget = Budget::unlimited().with_max_states(cap);
        let mut planner = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default());
        let plan = planner.plan(&g, &mut rng_from_seed(1), &budget);
        assert_eq!(check_primitive_plan(&g, &plan.actions), Ok(()));
        let spent = budget.spent().states;
        // It stops within one expansion's children (at most one per vertex) of the cap.
        assert!(
            spent >= cap && spent <= cap + g.len() as u64,
            "cap {cap}: {spent} of {states}"
        );
        assert_eq!(budget.check(g.len()), Some(crate::budget::Limit::States));
    }
}
