//! Minimum feedback vertex sets (branch and bound with reductions) and the action lower bound.

use super::{Digraph, strongly_connected_components};
use crate::budget::Budget;
use std::collections::BinaryHeap;

/// A feedback vertex set: removing `vertices` leaves the graph acyclic.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FeedbackVertexSet {
    /// The vertices of the set, sorted.
    pub vertices: Vec<usize>,
    /// True when `vertices` is proven minimum.
    pub exact: bool,
    /// A proven lower bound on the minimum size (`== vertices.len()` when `exact`).
    pub lower_bound: usize,
}

/// A lower bound on the number of actions of any rearrangement with the dependency graph `g`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LowerBound {
    /// The bound: objects off target plus (a lower bound on) the minimum feedback vertex set.
    pub value: usize,
    /// True when the feedback vertex set part is exact (the bound is the TORO-E optimum).
    pub exact: bool,
}

/// Branch-and-bound nodes per strongly connected component before giving up on exactness.
pub(crate) const DEFAULT_FVS_NODES: u64 = 1_000_000;

/// SCCs larger than this get the sparse greedy only (the dense bit matrix would be too big).
const DENSE_LIMIT: usize = 2048;

/// Minimum feedback vertex set of `g`, solved per strongly connected component.
///
/// Each component is reduced (vertices of in- or out-degree 0 dropped, self-loops forced into
/// the set, vertices of in- or out-degree 1 bypassed), split again into components and solved by
/// branch and bound: a vertex of maximum `in * out` degree is either deleted or kept (bypassed:
/// its in-neighbours get edges to its out-neighbours), with a greedy upper bound and a packing of
/// vertex-disjoint cycles as lower bound at every node. When the budget or the internal node
/// budget runs out, the best set found is returned with `exact = false` and `lower_bound` from
/// the cycle packing.
///
/// ```
/// use trlb::{Budget, graph::{Digraph, minimum_feedback_vertex_set}};
/// // Two 2-cycles sharing vertex 0: deleting 0 breaks both.
/// let g = Digraph::from_edges(3, &[(0, 1), (1, 0), (0, 2), (2, 0)]);
/// let f = minimum_feedback_vertex_set(&g, &Budget::unlimited());
/// assert_eq!(f.vertices, vec![0]);
/// assert!(f.exact && f.lower_bound == 1);
/// ```
pub fn minimum_feedback_vertex_set(g: &Digraph, budget: &Budget) -> FeedbackVertexSet {
    feedback_vertex_set_with_limit(g, budget, DEFAULT_FVS_NODES)
}

/// [`minimum_feedback_vertex_set`] with an explicit node budget per component.
pub(crate) fn feedback_vertex_set_with_limit(
    g: &Digraph,
    budget: &Budget,
    node_limit: u64,
) -> FeedbackVertexSet {
    per_component(g, budget, node_limit, usize::MAX)
}

/// The lower bound's and TBM's branch and bound on large components run only when the greedy
/// set is at most this many vertices above the component's cycle packing. Measured on every component of the
/// shared pairs at density 0.4 and 0.5 (n = 60..100) and generated discs at density 0.5
/// (n = 150..500): all with a difference of 5 or less were solved within 800 nodes, none of 7
/// or more within the bound's share of a 10 s limit. An aborted search leaves the bound at the
/// packing, so that share was spent for nothing; the plan's search starts sooner instead.
const BRANCH_MAX_GAP: usize = 6;

/// [`feedback_vertex_set_with_limit`], but a component whose greedy set is more than
/// [`BRANCH_MAX_GAP`] above its cycle packing keeps the greedy set (not exact), without
/// branch and bound: TBM's sets on large components.
pub(crate) fn feedback_vertex_set_near_greedy(
    g: &Digraph,
    budget: &Budget,
    node_limit: u64,
) -> FeedbackVertexSet {
    per_component(g, budget, node_limit, BRANCH_MAX_GAP)
}

/// Solves `g` component by component; branch and bound only where the greedy set exceeds the
/// cycle packing by at most `max_gap` (else the packing is the component's bound).
fn per_component(g: &Digraph, budget: &Budget, node_limit: u64, max_gap: usize) -> FeedbackVertexSet {
    let mut out = FeedbackVertexSet {
        vertices: Vec::new(),
        exact: true,
        lower_bound: 0,
    };
    for comp in strongly_connected_components(g) {
        if comp.len() < 2 {
            continue;
        }
        let local = g.induced(&comp);
        let r = scc_fvs(&local, budget, node_limit, max_gap);
        out.exact &= r.exact;
        out.lower_bound += r.lower_bound;
        out.vertices.extend(r.vertices.iter().map(|&v| comp[v]));
    }
    out.vertices.sort_unstable();
    if out.exact {
        out.lower_bound = out.vertices.len();
    }
    out
}

/// Lower bound on the number of actions: every vertex (object off its target) needs one action
/// and every vertex of a minimum feedback vertex set a second one (through a buffer). A
/// component whose greedy set exceeds its packing of disjoint cycles by more than
/// `BRANCH_MAX_GAP` (6) vertices contributes the packing, without branch and bound.
///
/// ```
/// use trlb::{Budget, graph::{Digraph, action_lower_bound}};
/// let g = Digraph::from_edges(2, &[(0, 1), (1, 0)]);
/// let lb = action_lower_bound(&g, &Budget::unlimited());
/// assert_eq!((lb.value, lb.exact), (3, true));
/// ```
pub fn action_lower_bound(g: &Digraph, budget: &Budget) -> LowerBound {
    let f = per_component(g, budget, DEFAULT_FVS_NODES, BRANCH_MAX_GAP);
    LowerBound {
        value: g.len() + if f.exact { f.vertices.len() } else { f.lower_bound },
        exact: f.exact,
    }
}

/// FVS of one strongly connected graph (local labels).
fn scc_fvs(local: &Digraph, budget: &Budget, node_limit: u64, max_gap: usize) -> FeedbackVertexSet {
    if local.len() > DENSE_LIMIT {
        let vertices = sparse_greedy(local);
        // A strongly connected graph of two or more vertices has a cycle: at least 1.
        let lower = sparse_cycle_packing(local, budget).len().max(1);
        return FeedbackVertexSet {
            exact: lower >= vertices.len(),
            lower_bound: lower,
            vertices,
        };
    }
    let bg = BitGraph::from_digraph(local);
    let lower = bg.packing_lower_bound(budget);
    let mut best = prune_redundant(local, bg.greedy(budget), budget);
    if best.len() <= lower {
        best.sort_unstable();
        return FeedbackVertexSet {
            lower_bound: best.len(),
            vertices: best,
            exact: true,
        };
    }
    if best.len() - lower > max_gap {
        best.sort_unstable();
        return FeedbackVertexSet {
            lower_bound: lower,
            vertices: best,
            exact: false,
        };
    }
    let mut bnb = BranchAndBound {
        nodes: 0,
        limit: node_limit,
        budget,
        aborted: false,
    };
    if let Some(better) = bnb.solve(bg, best.len()) {
        best = better;
    }
    best.sort_unstable();
    let exact = !bnb.aborted;
    FeedbackVertexSet {
        lower_bound: if exact { best.len() } else { lower },
        vertices: best,
        exact,
    }
}

/// Drops vertices of `set` that are not needed (the rest still breaks every cycle).
/// Each test costs O(V + E): stops (keeping the rest, still a valid set) when `budget` expires.
fn prune_redundant(g: &Digraph, mut set: Vec<usize>, budget: &Budget) -> Vec<usize> {
    let mut inset = vec![false; g.len()];
    for &v in &set {
        inset[v] = true;
    }
    let mut i = set.len();
    while i > 0 {
        if budget.expired_precise() {
            break;
        }
        i -= 1;
        let v = set[i];
        inset[v] = false;
        if acyclic_without(g, &inset) {
            set.swap_remove(i);
        } else {
            inset[v] = true;
        }
    }
    set
}

/// True when `g` minus the vertices flagged in `removed` is acyclic.
pub(crate) fn acyclic_without(g: &Digraph, removed: &[bool]) -> bool {
    let n = g.len();
    let mut indeg = vec![0usize; n];
    for (i, j) in g.edges() {
        if !removed[i] && !removed[j] {
            indeg[j] += 1;
        }
    }
    let mut ready: Vec<usize> = (0..n).filter(|&v| !removed[v] && indeg[v] == 0).collect();
    let mut seen = 0;
    while let Some(v) = ready.pop() {
        seen += 1;
        for &w in g.successors(v) {
            if !removed[w] {
                indeg[w] -= 1;
                if indeg[w] == 0 {
                    ready.push(w);
                }
            }
        }
    }
    seen == removed.iter().filter(|&&r| !r).count()
}

/// Longest cycle [`sparse_cycle_packing`] looks for.
const PACKED_CYCLE_MAX: usize = 24;
/// Vertices one search for a cycle through a vertex may visit.
const PACKED_CYCLE_VISITS: usize = 4096;

/// Vertex-disjoint cycles of `g`, found greedily shortest first (2-cycles, then 3-cycles, ...
/// up to [`PACKED_CYCLE_MAX`] edges), each vertex tried in order of out-degree. Every feedback
/// vertex set holds a vertex of each, so their number is a lower bound on the minimum;
/// near-linear on the bounded-degree graphs of tables: a search visits at most
/// [`PACKED_CYCLE_VISITS`] vertices. When `budget` expires the cycles so far are returned.
///
/// A vertex is not searched once per length: one search finds the length of its shortest
/// cycle, and since vertices only leave, no shorter one can appear later; it is searched
/// again when the lengths reach that one (its cycle may have lost a vertex meanwhile). A
/// search that reaches its visit cap first is not repeated (at 10,000 discs at density 0.5
/// most are, from length 5 on: repeating them cost 23 capped searches a vertex).
pub(crate) fn sparse_cycle_packing(g: &Digraph, budget: &Budget) -> Vec<Vec<usize>> {
    let n = g.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&v| (g.successors(v).len(), v));
    let mut alive = vec![true; n];
    // No cycle through v is shorter than shortest[v] edges; beyond the maximum: none to seek.
    let mut shortest = vec![2usize; n];
    let pred = g.predecessors();
    let mut search = CycleSearch::new(n);
    let mut cycles = Vec::new();
    for len in 2..=PACKED_CYCLE_MAX {
        for &v in &order {
            if !alive[v] || shortest[v] > len {
                continue;
            }
            if budget.expired_precise() {
                return cycles;
            }
            match search.through(g, &pred, v, PACKED_CYCLE_MAX, &alive) {
                Some(c) if c.len() <= len => {
                    for &u in &c {
                        alive[u] = false;
                    }
                    cycles.push(c);
                }
                Some(c) => shortest[v] = c.len(),
                None => shortest[v] = usize::MAX,
            }
        }
    }
    cycles
}

/// Bidirectional breadth-first search state of [`sparse_cycle_packing`], reused between
/// searches: forward from the start over successors, backward over predecessors, a layer of
/// the smaller side at a time, until the two meet. A cycle of `L` edges costs two searches of
/// depth `L / 2` (cycles on dense tables run to 10-20 edges: one-sided, most searches hit the
/// visit cap first).
pub(super) struct CycleSearch {
    /// Per side (0 forward, 1 backward): the vertex a reached vertex was reached from.
    parent: [Vec<usize>; 2],
    /// Per side: `stamp[u] == epoch` when the current search reached `u` on that side.
    stamp: [Vec<u32>; 2],
    epoch: u32,
    /// Per side: the current and next layers (kept to reuse their allocations).
    layer: [Vec<usize>; 2],
    next: Vec<usize>,
}

impl CycleSearch {
    /// Search state for graphs of `n` vertices.
    pub(super) fn new(n: usize) -> Self {
        CycleSearch {
            parent: [vec![usize::MAX; n], vec![usize::MAX; n]],
            stamp: [vec![0; n], vec![0; n]],
            epoch: 0,
            layer: [Vec::new(), Vec::new()],
            next: Vec::new(),
        }
    }

    /// A shortest cycle through `v` over `alive` vertices, of at most `len` edges, unless the
    /// search reaches [`PACKED_CYCLE_VISITS`] vertices first; listed backwards (each vertex's
    /// successor on the cycle is the one before it). `pred`: `g`'s in-neighbours.
    ///
    /// Shortest: no meeting before a layer means every closed walk through `v` is longer than
    /// the two depths, so the first meeting closes a shortest walk, and a shortest closed walk
    /// through `v` repeats no vertex.
    pub(super) fn through(
        &mut self,
        g: &Digraph,
        pred: &[Vec<usize>],
        v: usize,
        len: usize,
        alive: &[bool],
    ) -> Option<Vec<usize>> {
        self.epoch += 1;
        let epoch = self.epoch;
        let mut depth = [0usize; 2];
        for side in 0..2 {
            self.stamp[side][v] = epoch;
            self.layer[side].clear();
            self.layer[side].push(v);
        }
        let mut visits = 1;
        while depth[0] + depth[1] < len {
            let side = usize::from(self.layer[1].len() < self.layer[0].len());
            let other = 1 - side;
            let mut next = std::mem::take(&mut self.next);
            next.clear();
            let mut meet = None;
            'layer: for &u in &self.layer[side] {
                let out = if side == 0 { g.successors(u) } else { &pred[u][..] };
                for &x in out {
                    if x == v {
                        // An edge straight back to the start: `u` meets its depth-0 side.
                        self.parent[other][u] = v;
                        meet = Some(u);
                        break 'layer;
                    }
                    if !alive[x] || self.stamp[side][x] == epoch {
                        continue;
                    }
                    self.stamp[side][x] = epoch;
                    self.parent[side][x] = u;
                    if self.stamp[other][x] == epoch {
                        meet = Some(x);
                        break 'layer;
                    }
                    next.push(x);
                    visits += 1;
                    if visits >= PACKED_CYCLE_VISITS {
                        break 'layer;
                    }
                }
            }
            depth[side] += 1;
            std::mem::swap(&mut self.layer[side], &mut next);
            self.next = next;
            if let Some(m) = meet {
                return Some(self.cycle(v, m));
            }
            if visits >= PACKED_CYCLE_VISITS || self.layer[side].is_empty() {
                return None;
            }
        }
        None
    }

    /// The cycle through `v` and the meeting vertex `m`, listed backwards.
    fn cycle(&self, v: usize, m: usize) -> Vec<usize> {
        // Forward order: v .. m along the forward parents, then m .. v along the backward ones.
        let mut fwd = vec![m];
        let mut x = m;
        while x != v {
            x = self.parent[0][x];
            fwd.push(x);
        }
        fwd.reverse();
        let mut x = m;
        loop {
            x = self.parent[1][x];
            if x == v {
                break;
            }
            fwd.push(x);
        }
        fwd.reverse();
        fwd
    }
}

/// Greedy FVS for graphs of any size: repeatedly peel vertices of in- or out-degree 0 and delete
/// a vertex of maximum `in * out` degree. `O((V + E) log V)`.
fn sparse_greedy(g: &Digraph) -> Vec<usize> {
    let n = g.len();
    let pred = g.predecessors();
    let mut outd: Vec<usize> = (0..n).map(|v| g.successors(v).len()).collect();
    let mut ind: Vec<usize> = pred.iter().map(Vec::len).collect();
    let mut alive = vec![true; n];
    let mut heap: BinaryHeap<(usize, usize)> = (0..n).map(|v| (ind[v] * outd[v], v)).collect();
    let mut peel: Vec<usize> = (0..n).filter(|&v| ind[v] == 0 || outd[v] == 0).collect();
    let mut chosen = Vec::new();
    let mut left = n;
    loop {
        while let Some(v) = peel.pop() {
            if !alive[v] {
                continue;
            }
            alive[v] = false;
            left -= 1;
            remove_sparse(g, &pred, v, &alive, &mut ind, &mut outd, &mut peel, &mut heap);
        }
        if left == 0 {
            break;
        }
        let Some((key, v)) = heap.pop() else { break };
        if !alive[v] || key != ind[v] * outd[v] {
            continue;
        }
        alive[v] = false;
        left -= 1;
        chosen.push(v);
        remove_sparse(g, &pred, v, &alive, &mut ind, &mut outd, &mut peel, &mut heap);
    }
    chosen
}

#[allow(clippy::too_many_arguments)]
fn remove_sparse(
    g: &Digraph,
    pred: &[Vec<usize>],
    v: usize,
    alive: &[bool],
    ind: &mut [usize],
    outd: &mut [usize],
    peel: &mut Vec<usize>,
    heap: &mut BinaryHeap<(usize, usize)>,
) {
    for &w in g.successors(v) {
        if alive[w] {
            ind[w] -= 1;
            if ind[w] == 0 {
                peel.push(w);
            } else {
                heap.push((ind[w] * outd[w], w));
            }
        }
    }
    for &u in &pred[v] {
        if alive[u] {
            outd[u] -= 1;
            if outd[u] == 0 {
                peel.push(u);
            } else {
                heap.push((ind[u] * outd[u], u));
            }
        }
    }
}

/// A digraph as two bit matrices (rows of successors and predecessors) plus an alive mask.
/// Removed vertices have empty rows and appear in no row.
#[derive(Clone)]
struct BitGraph {
    n: usize,
    w: usize,
    out: Vec<u64>,
    inn: Vec<u64>,
    alive: Vec<u64>,
    /// Each vertex's label in the graph the search started from (increasing): every vertex
    /// set a `BitGraph` returns is in those labels, so subgraphs can be compact.
    label: Vec<usize>,
}

/// The set bits of `word`, lowest first, each plus `base`: the one bit iterator of the bit
/// graphs (rows of words here, single-word masks in `weighted`).
pub(super) fn word_ones(mut word: u64, base: usize) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (word != 0).then(|| {
            let b = word.trailing_zeros() as usize;
            word &= word - 1;
            base + b
        })
    })
}

/// The set bits of a row of words, lowest first.
fn ones(row: &[u64]) -> impl Iterator<Item = usize> + '_ {
    row.iter()
        .enumerate()
        .flat_map(|(k, &word)| word_ones(word, k * 64))
}

fn has(row: &[u64], v: usize) -> bool {
    row[v / 64] >> (v % 64) & 1 == 1
}

fn count(row: &[u64]) -> usize {
    row.iter().map(|w| w.count_ones() as usize).sum()
}

impl BitGraph {
    fn from_digraph(g: &Digraph) -> Self {
        let n = g.len();
        let w = n.div_ceil(64).max(1);
        let mut bg = BitGraph {
            n,
            w,
            out: vec![0; n * w],
            inn: vec![0; n * w],
            alive: vec![0; w],
            label: (0..n).collect(),
        };
        for v in 0..n {
            bg.alive[v / 64] |= 1 << (v % 64);
        }
        for (i, j) in g.edges() {
            bg.out[i * w + j / 64] |= 1 << (j % 64);
            bg.inn[j * w + i / 64] |= 1 << (i % 64);
        }
        bg
    }

    fn out_row(&self, v: usize) -> &[u64] {
        &self.out[v * self.w..(v + 1) * self.w]
    }

    fn in_row(&self, v: usize) -> &[u64] {
        &self.inn[v * self.w..(v + 1) * self.w]
    }

    fn is_empty(&self) -> bool {
        self.alive.iter().all(|&x| x == 0)
    }

    fn alive_list(&self) -> Vec<usize> {
        ones(&self.alive).collect()
    }

    fn remove(&mut self, v: usize) {
        let w = self.w;
        let (word, bit) = (v / 64, !(1u64 << (v % 64)));
        let ins: Vec<usize> = ones(self.in_row(v)).collect();
        for u in ins {
            self.out[u * w + word] &= bit;
        }
        let outs: Vec<usize> = ones(self.out_row(v)).collect();
        for x in outs {
            self.inn[x * w + word] &= bit;
        }
        self.out[v * w..(v + 1) * w].fill(0);
        self.inn[v * w..(v + 1) * w].fill(0);
        self.alive[word] &= bit;
    }

    /// Removes `v` keeping every path through it: `u -> v -> x` becomes `u -> x`.
    fn bypass(&mut self, v: usize) {
        let w = self.w;
        let ins: Vec<u64> = self.in_row(v).to_vec();
        let outs: Vec<u64> = self.out_row(v).to_vec();
        for u in ones(&ins) {
            for (x, o) in self.out[u * w..(u + 1) * w].iter_mut().zip(&outs) {
                *x |= o;
            }
        }
        for x in ones(&outs) {
            for (y, i) in self.inn[x * w..(x + 1) * w].iter_mut().zip(&ins) {
                *y |= i;
            }
        }
        self.remove(v);
    }

    /// Applies the FVS-preserving reductions until none applies; vertices that must be in every
    /// FVS of the reduced graph (self-loops) are appended to `forced` and removed.
    fn reduce(&mut self, forced: &mut Vec<usize>) {
        loop {
            let mut changed = false;
            for v in self.alive_list() {
                if !has(&self.alive, v) {
                    continue;
                }
                if has(self.out_row(v), v) {
                    forced.push(self.label[v]);
                    self.remove(v);
                    changed = true;
                    continue;
                }
                let (o, i) = (count(self.out_row(v)), count(self.in_row(v)));
                if o == 0 || i == 0 {
                    self.remove(v);
                    changed = true;
                } else if o == 1 || i == 1 {
                    self.bypass(v);
                    changed = true;
                }
            }
            if !changed {
                return;
            }
        }
    }

    fn reach(&self, from: usize, forward: bool) -> Vec<u64> {
        let mut seen = vec![0u64; self.w];
        seen[from / 64] |= 1 << (from % 64);
        let mut todo = vec![from];
        while let Some(u) = todo.pop() {
            let row = if forward { self.out_row(u) } else { self.in_row(u) };
            for k in 0..self.w {
                let mut fresh = row[k] & !seen[k];
                seen[k] |= fresh;
                while fresh != 0 {
                    todo.push(k * 64 + fresh.trailing_zeros() as usize);
                    fresh &= fresh - 1;
                }
            }
        }
        seen
    }

    /// Masks of the strongly connected components with a cycle (size >= 2 or a self-loop).
    fn cyclic_components(&self) -> Vec<Vec<u64>> {
        let mut left = self.alive.clone();
        let mut comps = Vec::new();
        loop {
            let Some(v) = ones(&left).next() else {
                break;
            };
            let f = self.reach(v, true);
            let b = self.reach(v, false);
            let comp: Vec<u64> = (0..self.w).map(|k| f[k] & b[k] & left[k]).collect();
            for k in 0..self.w {
                left[k] &= !comp[k];
            }
            if count(&comp) >= 2 || has(self.out_row(v), v) {
                comps.push(comp);
            }
        }
        comps
    }

    /// The subgraph induced by `mask`, relabelled compactly (in increasing order, so that
    /// ties break as they would in `self`): a component of a large graph costs its own size
    /// (whole-size copies made the nodes of a search on 2,000 vertices cost megabytes each).
    fn restrict(&self, mask: &[u64]) -> BitGraph {
        let keep: Vec<usize> = ones(mask).filter(|&v| has(&self.alive, v)).collect();
        let n = keep.len();
        let w = n.div_ceil(64).max(1);
        let mut local = vec![usize::MAX; self.n];
        for (k, &v) in keep.iter().enumerate() {
            local[v] = k;
        }
        let mut g = BitGraph {
            n,
            w,
            out: vec![0; n * w],
            inn: vec![0; n * w],
            alive: vec![0; w],
            label: keep.iter().map(|&v| self.label[v]).collect(),
        };
        for (k, &v) in keep.iter().enumerate() {
            g.alive[k / 64] |= 1 << (k % 64);
            for x in ones(self.out_row(v)).filter(|&x| has(mask, x)) {
                let j = local[x];
                g.out[k * w + j / 64] |= 1 << (j % 64);
                g.inn[j * w + k / 64] |= 1 << (k % 64);
            }
        }
        g
    }

    /// Vertices of a shortest cycle (by BFS from up to 64 start vertices), if any.
    /// Stops early (with the best cycle so far, possibly none) when `budget` expires.
    fn short_cycle(&self, budget: &Budget) -> Option<Vec<usize>> {
        let mut starts = self.alive_list();
        if starts.len() > 64 {
            starts.sort_by_key(|&v| count(self.out_row(v)) + count(self.in_row(v)));
            starts.truncate(64);
        }
        let mut best: Option<Vec<usize>> = None;
        let mut parent = vec![usize::MAX; self.n];
        for v in starts {
            let limit = best.as_ref().map_or(usize::MAX, Vec::len);
            if limit <= 2 || budget.expired_precise() {
                break;
            }
            let mut seen = vec![0u64; self.w];
            seen[v / 64] |= 1 << (v % 64);
            let mut layer = vec![v];
            let mut dist = 0usize;
            'bfs: while !layer.is_empty() && dist + 1 < limit {
                let mut next = Vec::new();
                for &u in &layer {
                    if has(self.out_row(u), v) {
                        let mut cyc = vec![u];
                        let mut x = u;
                        while x != v {
                            x = parent[x];
                            cyc.push(x);
                        }
                        best = Some(cyc);
                        break 'bfs;
                    }
                    for x in ones(self.out_row(u)) {
                        if !has(&seen, x) {
                            seen[x / 64] |= 1 << (x % 64);
                            parent[x] = u;
                            next.push(x);
                        }
                    }
                }
                layer = next;
                dist += 1;
            }
        }
        best
    }

    /// Lower bound on the minimum FVS: reduce, take a short cycle (some vertex of it is in every
    /// FVS), delete its vertices, repeat. Valid because `fvs(G) >= 1 + fvs(G - V(C))` and the
    /// reductions preserve `fvs` up to the forced vertices.
    ///
    /// When `budget` expires the packing so far is returned: a weaker bound, still valid.
    fn packing_lower_bound(&self, budget: &Budget) -> usize {
        let mut g = self.clone();
        let mut lb = 0;
        let mut forced = Vec::new();
        loop {
            if budget.expired_precise() {
                return lb;
            }
            forced.clear();
            g.reduce(&mut forced);
            lb += forced.len();
            let Some(cyc) = g.short_cycle(budget) else {
                return lb;
            };
            lb += 1;
            for v in cyc {
                g.remove(v);
            }
        }
    }

    fn max_degree_vertex(&self) -> usize {
        ones(&self.alive)
            .max_by_key(|&v| (count(self.in_row(v)) * count(self.out_row(v)), usize::MAX - v))
            .expect("non-empty graph")
    }

    /// Greedy FVS: reduce, delete a vertex of maximum `in * out` degree, repeat. When `budget`
    /// expires every vertex left is taken (still a feedback vertex set, only a poor one).
    fn greedy(&self, budget: &Budget) -> Vec<usize> {
        let mut g = self.clone();
        let mut sol = Vec::new();
        loop {
            g.reduce(&mut sol);
            if g.is_empty() {
                return sol;
            }
            if budget.expired_precise() {
                sol.extend(g.alive_list().into_iter().map(|v| g.label[v]));
                return sol;
            }
            let v = g.max_degree_vertex();
            sol.push(g.label[v]);
            g.remove(v);
        }
    }
}

struct BranchAndBound<'a> {
    nodes: u64,
    limit: u64,
    budget: &'a Budget,
    aborted: bool,
}

impl BranchAndBound<'_> {
    /// A feedback vertex set of `g` of size `< ub` if the search finds one (the minimum one unless
    /// `aborted` gets set); `None` means there is none (or the search was cut off).
    fn solve(&mut self, mut g: BitGraph, ub: usize) -> Option<Vec<usize>> {
        if ub == 0 || self.aborted {
            return None;
        }
        self.nodes += 1;
        // A node costs reductions, components and cycle packings: read the clock each time.
        if self.nodes > self.limit || self.budget.expired_precise() {
            self.aborted = true;
            return None;
        }
        let mut forced = Vec::new();
        g.reduce(&mut forced);
        if forced.len() >= ub {
            return None;
        }
        if g.is_empty() {
            return Some(forced);
        }
        let rem = ub - forced.len();
        let subs: Vec<BitGraph> = g.cyclic_components().iter().map(|m| g.restrict(m)).collect();
        let lbs: Vec<usize> = subs.iter().map(|s| s.packing_lower_bound(self.budget)).collect();
        let mut lb_rest: usize = lbs.iter().sum();
        if lb_rest >= rem {
            return None;
        }
        let mut used = 0;
        for (sub, lb) in subs.into_iter().zip(lbs) {
            lb_rest -= lb;
            // This component must take fewer than `cap` vertices for the total to beat `ub`.
            let cap = rem - used - lb_rest;
            let part = self.solve_component(sub, lb, cap)?;
            used += part.len();
            forced.extend(part);
        }
        Some(forced)
    }

    /// Like `solve` for a reduced strongly connected graph with known lower bound `lb`.
    fn solve_component(&mut self, g: BitGraph, lb: usize, mut ub: usize) -> Option<Vec<usize>> {
        if lb >= ub {
            return None;
        }
        let mut best = None;
        let h = g.greedy(self.budget);
        if h.len() < ub {
            ub = h.len();
            best = Some(h);
        }
        if lb >= ub {
            return best;
        }
        let v = g.max_degree_vertex();
        let mut deleted = g.clone();
        deleted.remove(v);
        if let Some(mut s) = self.solve(deleted, ub - 1) {
            s.push(g.label[v]);
            ub = s.len();
            best = Some(s);
        }
        if self.aborted || lb >= ub {
            return best;
        }
        let mut kept = g;
        kept.bypass(v);
        if let Some(s) = self.solve(kept, ub) {
            best = Some(s);
        }
        best
    }
}
