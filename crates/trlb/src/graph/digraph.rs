/// A directed graph on vertices `0..len()`, without self-loops or parallel edges.
///
/// In a dependency graph an edge `i -> j` means "the target of `i` overlaps the current pose
/// of `j`": `j` must leave before `i` can be placed.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Digraph {
    succ: Vec<Vec<usize>>,
}

impl Digraph {
    /// A graph with `n` vertices and no edges.
    pub fn new(n: usize) -> Self {
        Digraph {
            succ: vec![Vec::new(); n],
        }
    }

    /// A graph from an edge list; self-loops and repeated edges are dropped.
    ///
    /// ```
    /// let g = trlb::graph::Digraph::from_edges(3, &[(0, 1), (1, 2), (1, 2), (2, 2)]);
    /// assert_eq!(g.edge_count(), 2);
    /// ```
    pub fn from_edges(n: usize, edges: &[(usize, usize)]) -> Self {
        let mut g = Digraph::new(n);
        // Collect, then sort and deduplicate each list once (not once per edge).
        for &(i, j) in edges {
            assert!(j < n, "vertex {j} out of range");
            if i != j {
                g.succ[i].push(j);
            }
        }
        for s in &mut g.succ {
            s.sort_unstable();
            s.dedup();
        }
        g
    }

    /// Adds `i -> j` (ignored when `i == j` or already present). Panics when out of range.
    /// The successor list stays sorted by a binary search and one insertion.
    pub fn add_edge(&mut self, i: usize, j: usize) {
        assert!(j < self.succ.len(), "vertex {j} out of range");
        if i != j
            && let Err(at) = self.succ[i].binary_search(&j)
        {
            self.succ[i].insert(at, j);
        }
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.succ.len()
    }

    /// True when there are no vertices.
    pub fn is_empty(&self) -> bool {
        self.succ.is_empty()
    }

    /// Out-neighbours of `i`, sorted.
    pub fn successors(&self, i: usize) -> &[usize] {
        &self.succ[i]
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.succ.iter().map(Vec::len).sum()
    }

    /// All edges in `(from, to)` order.
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.succ
            .iter()
            .enumerate()
            .flat_map(|(i, s)| s.iter().map(move |&j| (i, j)))
    }

    /// In-neighbours of every vertex, each list sorted.
    pub(crate) fn predecessors(&self) -> Vec<Vec<usize>> {
        let mut pred = vec![Vec::new(); self.len()];
        for (i, j) in self.edges() {
            pred[j].push(i);
        }
        pred
    }

    /// The subgraph induced by `vertices`, relabelled `0..vertices.len()` in the given order.
    pub fn induced(&self, vertices: &[usize]) -> Digraph {
        let mut pos = vec![usize::MAX; self.len()];
        for (k, &v) in vertices.iter().enumerate() {
            pos[v] = k;
        }
        let mut g = Digraph::new(vertices.len());
        for (k, &v) in vertices.iter().enumerate() {
            g.succ[k] = self.succ[v]
                .iter()
                .filter(|&&w| pos[w] != usize::MAX)
                .map(|&w| pos[w])
                .collect();
            g.succ[k].sort_unstable();
        }
        g
    }
}
