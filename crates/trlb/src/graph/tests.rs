use super::*;
use crate::budget::Budget;
use proptest::prelude::*;

/// Random digraphs of 1 to `max_n` vertices and random density (shared with `primitive`).
pub(crate) fn graph_strategy(max_n: usize) -> impl Strategy<Value = Digraph> {
    (1..=max_n, 0.05f64..0.6).prop_flat_map(|(n, p)| {
        proptest::collection::vec(proptest::bool::weighted(p), n * n).prop_map(move |bits| {
            let mut g = Digraph::new(n);
            for i in 0..n {
                for j in 0..n {
                    if bits[i * n + j] {
                        g.add_edge(i, j);
                    }
                }
            }
            g
        })
    })
}

fn reachability(g: &Digraph) -> Vec<Vec<bool>> {
    let n = g.len();
    let mut r = vec![vec![false; n]; n];
    for (s, row) in r.iter_mut().enumerate() {
        let mut todo = vec![s];
        row[s] = true;
        while let Some(u) = todo.pop() {
            for &w in g.successors(u) {
                if !row[w] {
                    row[w] = true;
                    todo.push(w);
                }
            }
        }
    }
    r
}

/// Minimum feedback vertex set by trying every subset (test oracle, n <= ~12).
pub(crate) fn brute_min_fvs(g: &Digraph) -> usize {
    let n = g.len();
    (0u32..1 << n)
        .filter(|m| {
            let removed: Vec<bool> = (0..n).map(|v| m >> v & 1 == 1).collect();
            acyclic_without(g, &removed)
        })
        .map(u32::count_ones)
        .min()
        .unwrap() as usize
}

/// Least weight of a feedback vertex set by trying every subset (test oracle, n <= ~10).
pub(crate) fn brute_min_weight(g: &Digraph, w: &[f64]) -> f64 {
    let n = g.len();
    (0u32..1 << n)
        .filter(|s| acyclic_without(g, &(0..n).map(|v| s >> v & 1 == 1).collect::<Vec<_>>()))
        .map(|s| (0..n).filter(|v| s >> v & 1 == 1).map(|v| w[v]).sum::<f64>())
        .fold(f64::INFINITY, f64::min)
}

/// True when `set` is a feedback vertex set of `g` (shared with the weighted tests).
pub(crate) fn is_fvs(g: &Digraph, set: &[usize]) -> bool {
    let mut removed = vec![false; g.len()];
    for &v in set {
        removed[v] = true;
    }
    acyclic_without(g, &removed)
}

proptest! {
    #[test]
    fn scc_order_and_maximality(g in graph_strategy(12)) {
        let comps = strongly_connected_components(&g);
        let n = g.len();
        let mut idx = vec![usize::MAX; n];
        for (c, comp) in comps.iter().enumerate() {
            prop_assert!(comp.windows(2).all(|w| w[0] < w[1]));
            for &v in comp {
                prop_assert_eq!(idx[v], usize::MAX);
                idx[v] = c;
            }
        }
        prop_assert!(idx.iter().all(|&c| c != usize::MAX));
        for (i, j) in g.edges() {
            prop_assert!(idx[i] >= idx[j], "edge {}->{} goes to a later component", i, j);
        }
        let r = reachability(&g);
        for u in 0..n {
            for v in 0..n {
                prop_assert_eq!(idx[u] == idx[v], r[u][v] && r[v][u]);
            }
        }
        prop_assert_eq!(is_monotone(&g), comps.len() == n);
    }

    #[test]
    fn fvs_is_minimum(g in graph_strategy(10)) {
        let f = minimum_feedback_vertex_set(&g, &Budget::unlimited());
        let best = brute_min_fvs(&g);
        prop_assert!(f.exact);
        prop_assert!(is_fvs(&g, &f.vertices));
        prop_assert_eq!(f.vertices.len(), best);
        prop_assert_eq!(f.lower_bound, best);
        let lb = action_lower_bound(&g, &Budget::unlimited());
        prop_assert_eq!(lb, LowerBound { value: g.len() + best, exact: true });
    }

    #[test]
    fn fvs_cut_off_is_valid(g in graph_strategy(10)) {
        let f = feedback_vertex_set_with_limit(&g, &Budget::unlimited(), 1);
        let best = brute_min_fvs(&g);
        prop_assert!(is_fvs(&g, &f.vertices));
        prop_assert!(f.lower_bound <= best && best <= f.vertices.len());
        prop_assert!(!f.exact || f.vertices.len() == best);
    }
}

#[test]
fn huge_graphs_do_not_overflow() {
    let n = 20_000;
    let cycle: Vec<(usize, usize)> = (0..n).map(|i| (i, (i + 1) % n)).collect();
    let g = Digraph::from_edges(n, &cycle);
    let comps = strongly_connected_components(&g);
    assert_eq!(comps.len(), 1);
    assert_eq!(comps[0].len(), n);
    assert!(!is_monotone(&g));
    let f = minimum_feedback_vertex_set(&g, &Budget::unlimited());
    assert_eq!(f.vertices.len(), 1);
    assert!(f.lower_bound <= 1);
    let path = Digraph::from_edges(n, &cycle[..n - 1]);
    let comps = strongly_connected_components(&path);
    assert_eq!(comps.len(), n);
    assert_eq!(comps[0], vec![n - 1]);
    assert!(is_monotone(&path));
}

#[test]
fn fvs_small_cases() {
    let b = Budget::unlimited();
    let k3 = Digraph::from_edges(3, &[(0, 1), (1, 0), (0, 2), (2, 0), (1, 2), (2, 1)]);
    assert_eq!(minimum_feedback_vertex_set(&k3, &b).vertices.len(), 2);
    let dag = Digraph::from_edges(3, &[(0, 1), (1, 2), (0, 2)]);
    let f = minimum_feedback_vertex_set(&dag, &b);
    assert!(f.vertices.is_empty() && f.exact && f.lower_bound == 0);
}

proptest! {
    /// Edges added one by one (in any order, repeated) or all at once give the same graph:
    /// sorted successor lists without self-loops or duplicates.
    #[test]
    fn edges_one_by_one_and_all_at_once_agree(
        n in 1usize..12,
        raw in proptest::collection::vec((0usize..12, 0usize..12), 0..80),
    ) {
        let edges: Vec<(usize, usize)> = raw.into_iter().map(|(i, j)| (i % n, j % n)).collect();
        let mut one = Digraph::new(n);
        for &(i, j) in edges.iter().rev() {
            one.add_edge(i, j);
        }
        let all = Digraph::from_edges(n, &edges);
        prop_assert_eq!(&one, &all);
        for i in 0..n {
            let s = all.successors(i);
            prop_assert!(s.windows(2).all(|w| w[0] < w[1]), "{:?}", s);
            prop_assert!(!s.contains(&i));
            for &j in s {
                prop_assert!(edges.contains(&(i, j)));
            }
        }
        let distinct: std::collections::BTreeSet<_> =
            edges.iter().filter(|(i, j)| i != j).collect();
        prop_assert_eq!(all.edge_count(), distinct.len());
    }
}

proptest! {
    #[test]
    fn sparse_cycle_packing_is_disjoint_cycles_and_a_valid_bound(g in graph_strategy(11)) {
        let cycles = kernel::sparse_cycle_packing(&g, &Budget::unlimited());
        let mut used = vec![false; g.len()];
        for c in &cycles {
            prop_assert!(c.len() >= 2);
            for (k, &u) in c.iter().enumerate() {
                prop_assert!(!used[u], "cycles share vertex {}", u);
                used[u] = true;
                // c lists the cycle backwards: c[k + 1] -> c[k].
                let w = c[(k + 1) % c.len()];
                prop_assert!(g.successors(w).contains(&u), "{} -> {} is no edge", w, u);
            }
        }
        prop_assert!(cycles.len() <= brute_min_fvs(&g));
    }
}

proptest! {
    #[test]
    fn bidirectional_cycle_search_finds_a_shortest_cycle(g in graph_strategy(11), dead in 0u32..2048) {
        // Some vertices dead (not in the graph for the search), as during a packing.
        let alive: Vec<bool> = (0..g.len()).map(|v| dead >> v & 1 == 0).collect();
        let pred = g.predecessors();
        let mut search = kernel::CycleSearch::new(g.len());
        for v in (0..g.len()).filter(|&v| alive[v]) {
            // Plain one-sided BFS: the shortest cycle through v has dist(v, u) + 1 edges for
            // the nearest u with an edge to v.
            let mut dist = vec![usize::MAX; g.len()];
            dist[v] = 0;
            let mut queue = std::collections::VecDeque::from([v]);
            let mut shortest = None;
            while let Some(u) = queue.pop_front() {
                if g.successors(u).contains(&v) {
                    shortest = Some(dist[u] + 1);
                    break;
                }
                for &x in g.successors(u) {
                    if alive[x] && dist[x] == usize::MAX {
                        dist[x] = dist[u] + 1;
                        queue.push_back(x);
                    }
                }
            }
            let found = search.through(&g, &pred, v, g.len(), &alive);
            prop_assert_eq!(found.as_ref().map(Vec::len), shortest, "through {}", v);
            if let Some(c) = found {
                prop_assert!(c.contains(&v));
                let distinct: std::collections::BTreeSet<_> = c.iter().collect();
                prop_assert_eq!(distinct.len(), c.len(), "repeats a vertex");
                for (k, &u) in c.iter().enumerate() {
                    prop_assert!(alive[u]);
                    let w = c[(k + 1) % c.len()];
                    prop_assert!(g.successors(w).contains(&u), "{} -> {} is no edge", w, u);
                }
            }
        }
    }
}

#[test]
fn sparse_cycle_packing_finds_every_two_cycle_of_a_ladder() {
    // 500 disjoint 2-cycles chained by one-way edges into one strongly connected graph.
    let k = 500;
    let mut edges = Vec::new();
    for i in 0..k {
        edges.extend([
            (2 * i, 2 * i + 1),
            (2 * i + 1, 2 * i),
            (2 * i + 1, (2 * i + 2) % (2 * k)),
        ]);
    }
    let g = Digraph::from_edges(2 * k, &edges);
    assert_eq!(kernel::sparse_cycle_packing(&g, &Budget::unlimited()).len(), k);
}

#[test]
fn lower_bound_skips_branch_and_bound_on_a_wide_gap() {
    // The complete digraph on 16 vertices: its minimum feedback vertex set has 15 vertices,
    // a packing of disjoint cycles 8 (2-cycles), so the greedy set is 7 above the packing.
    let k = 16;
    let edges: Vec<(usize, usize)> = (0..k)
        .flat_map(|i| (0..k).filter(move |&j| j != i).map(move |j| (i, j)))
        .collect();
    let g = Digraph::from_edges(k, &edges);
    let lb = action_lower_bound(&g, &Budget::unlimited());
    assert_eq!((lb.value, lb.exact), (k + 8, false));
    let f = minimum_feedback_vertex_set(&g, &Budget::unlimited());
    assert_eq!((f.vertices.len(), f.exact), (k - 1, true));
}

proptest! {
    /// The one kernel against the oracles on random digraphs: with unit weights it gives the
    /// size of a minimum feedback vertex set (brute force, and `small`'s exact search), with
    /// weights all one the same, and with weights the least weight (brute force); cut off
    /// after one node, its sets and bounds still bracket the optimum.
    #[test]
    fn the_kernel_agrees_with_the_oracles((g, w) in super::weighted::tests::graph_and_weights(10)) {
        let b = Budget::unlimited();
        let size = brute_min_fvs(&g);
        let mut adj = vec![0u16; g.len()];
        for (i, j) in g.edges() {
            adj[i] |= 1 << j;
        }
        prop_assert_eq!(small_mfvs_size(&adj), size);
        let f = minimum_feedback_vertex_set(&g, &b);
        prop_assert_eq!((f.vertices.len(), f.exact), (size, true));
        let ones = minimum_weight_feedback_vertex_set(&g, &vec![1.0; g.len()], &b).unwrap();
        prop_assert_eq!((ones.vertices.len(), ones.exact, ones.weight), (size, true, size as f64));
        let best = brute_min_weight(&g, &w);
        let weighted = minimum_weight_feedback_vertex_set(&g, &w, &b).unwrap();
        prop_assert!(is_fvs(&g, &weighted.vertices) && weighted.exact);
        prop_assert!((weighted.weight - best).abs() < 1e-9, "{} vs {}", weighted.weight, best);
        let cut = weighted_fvs_with_limit(&g, &w, &b, 1);
        prop_assert!(is_fvs(&g, &cut.vertices));
        prop_assert!(cut.lower_bound <= best + 1e-9 && best <= cut.weight + 1e-9);
    }
}
