//! Strongly connected components (iterative Tarjan) and acyclicity.

use super::Digraph;

const UNSEEN: usize = usize::MAX;

/// Strongly connected components of `g` in dependency order.
///
/// A component comes after every component it has edges into, so sinks come first: solving the
/// components in the returned order always finds the blockers of a component already solved.
/// Vertices inside a component are sorted. The search is an iterative Tarjan (no recursion), so
/// graphs of any size are safe for the stack; time and memory are `O(V + E)`.
///
/// ```
/// use trlb::graph::{Digraph, strongly_connected_components};
/// // 0 -> 1 <-> 2 -> 3: {3} has no out-edges, so it comes first, {0} last.
/// let g = Digraph::from_edges(4, &[(0, 1), (1, 2), (2, 1), (2, 3)]);
/// assert_eq!(strongly_connected_components(&g), vec![vec![3], vec![1, 2], vec![0]]);
/// ```
pub fn strongly_connected_components(g: &Digraph) -> Vec<Vec<usize>> {
    let n = g.len();
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0usize; n];
    let mut on_stack = vec![false; n];
    let mut stack: Vec<usize> = Vec::new();
    // Call stack of (vertex, position of the next successor to look at).
    let mut calls: Vec<(usize, usize)> = Vec::new();
    let mut next_index = 0usize;
    let mut comps = Vec::new();
    for root in 0..n {
        if index[root] != UNSEEN {
            continue;
        }
        // The vertex to visit next (the root, then each unseen successor), numbered and
        // pushed in one place.
        let mut descend = Some(root);
        loop {
            if let Some(w) = descend.take() {
                index[w] = next_index;
                low[w] = next_index;
                next_index += 1;
                stack.push(w);
                on_stack[w] = true;
                calls.push((w, 0));
            }
            let Some(&mut (v, ref mut pos)) = calls.last_mut() else {
                break;
            };
            let succ = g.successors(v);
            if *pos < succ.len() {
                let w = succ[*pos];
                *pos += 1;
                if index[w] == UNSEEN {
                    descend = Some(w);
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            calls.pop();
            if let Some(&(parent, _)) = calls.last() {
                low[parent] = low[parent].min(low[v]);
            }
            if low[v] == index[v] {
                let mut comp = Vec::new();
                loop {
                    let w = stack.pop().expect("Tarjan stack holds the component");
                    on_stack[w] = false;
                    comp.push(w);
                    if w == v {
                        break;
                    }
                }
                comp.sort_unstable();
                comps.push(comp);
            }
        }
    }
    comps
}

/// True when `g` is acyclic ("monotone": every object can go straight to its target in some
/// order). Kahn's algorithm, `O(V + E)`.
///
/// ```
/// use trlb::graph::{Digraph, is_monotone};
/// assert!(is_monotone(&Digraph::from_edges(3, &[(0, 1), (1, 2)])));
/// assert!(!is_monotone(&Digraph::from_edges(2, &[(0, 1), (1, 0)])));
/// ```
pub fn is_monotone(g: &Digraph) -> bool {
    let n = g.len();
    let mut indeg = vec![0usize; n];
    for (_, j) in g.edges() {
        indeg[j] += 1;
    }
    let mut ready: Vec<usize> = (0..n).filter(|&v| indeg[v] == 0).collect();
    let mut seen = 0;
    while let Some(v) = ready.pop() {
        seen += 1;
        for &w in g.successors(v) {
            indeg[w] -= 1;
            if indeg[w] == 0 {
                ready.push(w);
            }
        }
    }
    seen == n
}
