//! Exact minimum feedback vertex sets of graphs of at most 16 vertices held as successor bit
//! masks: the heuristic of the discrete search evaluates one per arrangement it stores, so
//! it must cost microseconds, not the general solver's set-up.

/// Vertices of a mask, lowest first.
fn bits(m: u16) -> impl Iterator<Item = usize> {
    super::kernel::word_ones(u64::from(m), 0)
}

/// The size of a minimum feedback vertex set of the graph with successors `adj[v]` (bit `w`
/// of `adj[v]`: edge `v -> w`; at most 16 vertices, no self-loops): iterative deepening on
/// the size, branching on the vertices of a shortest cycle (one of them is in every
/// feedback vertex set) after dropping vertices that lie on no cycle.
pub(crate) fn small_mfvs_size(adj: &[u16]) -> usize {
    assert!(adj.len() <= 16, "at most 16 vertices");
    let all = if adj.len() == 16 {
        u16::MAX
    } else {
        (1u16 << adj.len()) - 1
    };
    let core = reduce(adj, all);
    (0..=adj.len())
        .find(|&k| breakable(adj, core, k))
        .expect("removing every vertex breaks every cycle")
}

/// `set` without the vertices of in- or out-degree 0 inside it, repeatedly.
fn reduce(adj: &[u16], mut set: u16) -> u16 {
    loop {
        let mut into = 0u16;
        for v in bits(set) {
            into |= adj[v] & set;
        }
        let next = bits(set)
            .filter(|&v| adj[v] & set != 0 && into >> v & 1 == 1)
            .fold(0u16, |m, v| m | 1 << v);
        if next == set {
            return set;
        }
        set = next;
    }
}

/// Whether removing at most `k` vertices of `set` leaves its induced graph acyclic.
fn breakable(adj: &[u16], set: u16, k: usize) -> bool {
    let set = reduce(adj, set);
    if set == 0 {
        return true;
    }
    if k == 0 {
        return false;
    }
    bits(shortest_cycle(adj, set)).any(|v| breakable(adj, set & !(1 << v), k - 1))
}

/// The vertices of a shortest cycle of the graph induced by `set` (which has one: every
/// vertex of a reduced set has a successor in it).
fn shortest_cycle(adj: &[u16], set: u16) -> u16 {
    let mut best = (usize::MAX, 0u16);
    for v in bits(set) {
        let mut parent = [0usize; 16];
        let mut dist = [0usize; 16];
        let mut queue = [0usize; 16];
        let (mut head, mut tail) = (0, 1);
        queue[0] = v;
        let mut seen = 1u16 << v;
        'bfs: while head < tail {
            let u = queue[head];
            head += 1;
            if dist[u] + 1 >= best.0 {
                break;
            }
            for w in bits(adj[u] & set) {
                if w == v {
                    let (mut mask, mut x) = (0u16, u);
                    loop {
                        mask |= 1 << x;
                        if x == v {
                            break;
                        }
                        x = parent[x];
                    }
                    best = (dist[u] + 1, mask);
                    break 'bfs;
                }
                if seen >> w & 1 == 0 {
                    seen |= 1 << w;
                    (parent[w], dist[w]) = (u, dist[u] + 1);
                    queue[tail] = w;
                    tail += 1;
                }
            }
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::Budget;
    use crate::graph::{Digraph, minimum_feedback_vertex_set};
    use proptest::prelude::*;

    #[test]
    fn cycles_and_acyclic_graphs() {
        assert_eq!(small_mfvs_size(&[]), 0);
        assert_eq!(small_mfvs_size(&[0b10, 0b100, 0]), 0);
        assert_eq!(small_mfvs_size(&[0b10, 0b100, 0b1]), 1);
        // Two disjoint 2-cycles.
        assert_eq!(small_mfvs_size(&[0b10, 0b1, 0b1000, 0b100]), 2);
        // The complete graph on 16 vertices: all but one.
        let k16: Vec<u16> = (0..16).map(|v| !(1u16 << v)).collect();
        assert_eq!(small_mfvs_size(&k16), 15);
    }

    proptest! {
        #[test]
        fn agrees_with_the_general_solver(n in 1usize..=10, edges in proptest::collection::vec((0usize..10, 0usize..10), 0..40)) {
            let edges: Vec<(usize, usize)> = edges.into_iter().filter(|&(a, b)| a < n && b < n && a != b).collect();
            let mut adj = vec![0u16; n];
            for &(a, b) in &edges {
                adj[a] |= 1 << b;
            }
            let f = minimum_feedback_vertex_set(&Digraph::from_edges(n, &edges), &Budget::unlimited());
            prop_assert!(f.exact);
            prop_assert_eq!(small_mfvs_size(&adj), f.vertices.len());
        }
    }
}
