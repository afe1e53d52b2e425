//! The one feedback-vertex-set kernel of the library, generic over the vertices' weights:
//! unit weights ([`Unit`]) for the minimum feedback vertex set (the action lower bound, TBM)
//! and positive reals ([`Weighted`]) for the minimum-weight one (the `weighted` objective).
//!
//! Per strongly connected component of two or more vertices ([`per_component`]): a bit-matrix
//! graph ([`BitGraph`]) is reduced (vertices of in- or out-degree 0 dropped, self-loops
//! forced into the set, a vertex of in- or out-degree 1 bypassed when that neighbour is no
//! heavier: every cycle through it passes the neighbour, which may replace it in any set),
//! bounded below by a cycle packing (local ratio: a short cycle's lightest residual weight is
//! charged to each of its vertices, those left with none are deleted; with unit weights the
//! packing of disjoint cycles), bounded above by a greedy set (largest `in * out` degree per
//! unit of weight, then redundant vertices dropped heaviest first), and solved by branch and
//! bound (the vertex of largest score deleted or bypassed, components split again at every
//! node) within a node cap. Components beyond [`DENSE_LIMIT`] vertices get the sparse greedy
//! and the sparse packing of disjoint cycles only.
//!
//! Every tie breaks towards the lowest vertex, for both weight types, so that the unit case
//! is exactly the unweighted search it always was (same sets, same bounds, same plans).

use super::{Digraph, strongly_connected_components};
use crate::budget::Budget;
use std::collections::BinaryHeap;
use std::ops::{Add, Sub};
use std::rc::Rc;

/// SCCs larger than this get the sparse greedy only (the dense bit matrix would be too big).
pub(super) const DENSE_LIMIT: usize = 2048;

/// Relative slack of weight comparisons of sums of floats ([`Weight::below`] on `f64`).
const EPS: f64 = 1e-9;

/// The weight of a set: a count (`usize`, exact) or a sum of positive floats (`f64`).
pub(super) trait Weight:
    Copy + PartialOrd + Add<Output = Self> + Sub<Output = Self> + std::fmt::Debug
{
    /// The weight of the empty set.
    const ZERO: Self;

    /// `a` is below `b` by more than the comparison's slack: a set of weight `a` improves on
    /// one of weight `b` (exact for counts; for floats, by more than [`EPS`] relative).
    fn below(a: Self, b: Self) -> bool;
}

impl Weight for usize {
    const ZERO: usize = 0;

    fn below(a: usize, b: usize) -> bool {
        a < b
    }
}

impl Weight for f64 {
    const ZERO: f64 = 0.0;

    fn below(a: f64, b: f64) -> bool {
        a < b - EPS * b.max(1.0)
    }
}

/// The vertices' weights as the kernel reads them: by a vertex's label (its index in the
/// component the search started from), the residual weight after the packing's charges.
pub(super) trait Weights: Clone {
    /// The weight of a vertex or a set.
    type W: Weight;
    /// What the greedy set and the branching maximise: `in * out` degree per unit of weight,
    /// ordered exactly (a heap key for the sparse greedy).
    type Score: Ord + Copy;
    /// Every weight is one: the reductions need no comparison and the packing deletes every
    /// vertex of a cycle.
    const UNIT: bool;

    /// The (residual) weight of vertex `v`.
    fn of(&self, v: usize) -> Self::W;

    /// The score of vertex `v` of in-degree times out-degree `product`.
    fn score(&self, v: usize, product: usize) -> Self::Score;

    /// Charges `m` to `v`'s residual weight; true when none is left (the packing deletes it).
    fn charge(&mut self, v: usize, m: Self::W) -> bool;

    /// The weights of the vertices `comp` (of the graph these weights are for), relabelled
    /// `0..comp.len()`.
    fn restrict(&self, comp: &[usize]) -> Self;

    /// The total weight of `set`.
    fn sum(&self, set: &[usize]) -> Self::W {
        set.iter().fold(Self::W::ZERO, |s, &v| s + self.of(v))
    }

    /// The least weight of a vertex of `0..n`, the bound of a strongly connected graph of two
    /// or more vertices (it has a cycle).
    fn lightest(&self, n: usize) -> Self::W {
        (0..n)
            .map(|v| self.of(v))
            .reduce(|a, b| if Weight::below(b, a) { b } else { a })
            .unwrap_or(Self::W::ZERO)
    }
}

/// Every vertex weighs one: the minimum feedback vertex set.
#[derive(Clone, Copy, Debug)]
pub(super) struct Unit;

impl Weights for Unit {
    type W = usize;
    type Score = usize;
    const UNIT: bool = true;

    fn of(&self, _: usize) -> usize {
        1
    }

    fn score(&self, _: usize, product: usize) -> usize {
        product
    }

    fn charge(&mut self, _: usize, _: usize) -> bool {
        true
    }

    fn restrict(&self, _: &[usize]) -> Unit {
        Unit
    }
}

/// Positive finite weights: the minimum-weight feedback vertex set.
#[derive(Clone, Debug)]
pub(super) struct Weighted {
    /// The weights given (shared by every copy: a packing copies only `left`).
    base: Rc<[f64]>,
    /// What the packing's charges left of each weight (`base` until charged).
    left: Vec<f64>,
}

impl Weighted {
    /// One positive finite weight per vertex (checked by the caller).
    pub(super) fn new(weights: &[f64]) -> Weighted {
        Weighted {
            base: weights.into(),
            left: weights.to_vec(),
        }
    }
}

impl Weights for Weighted {
    type W = f64;
    /// The bits of a non-negative finite float: ordered as the float is.
    type Score = u64;
    const UNIT: bool = false;

    fn of(&self, v: usize) -> f64 {
        self.left[v]
    }

    fn score(&self, v: usize, product: usize) -> u64 {
        (product as f64 / self.base[v]).to_bits()
    }

    fn charge(&mut self, v: usize, m: f64) -> bool {
        self.left[v] -= m;
        self.left[v] <= EPS * self.base[v]
    }

    fn restrict(&self, comp: &[usize]) -> Weighted {
        let w: Vec<f64> = comp.iter().map(|&v| self.left[v]).collect();
        Weighted::new(&w)
    }
}

/// What the kernel may spend on a graph.
#[derive(Clone, Copy, Debug)]
pub(super) struct Effort<W> {
    /// Branch-and-bound nodes per component before giving up on exactness.
    pub nodes: u64,
    /// Branch and bound only where the greedy set's weight exceeds the packing by at most
    /// this (`None`: always); else the packing is the component's bound.
    pub max_gap: Option<W>,
    /// Branch and bound only on components of at most this many vertices.
    pub branch_max_vertices: usize,
    /// Bound the components too large for branch and bound by the cycle packing; `false`
    /// when only the set is asked (TBM's): their bound is then the lightest vertex, which
    /// spares the packing, most of the time of a weighted set on a large component (900
    /// vertices: tens of milliseconds a call, see [`packing_needed`]). The sets are the same.
    pub bound_unbranched: bool,
}

/// Whether [`component`] computes the cycle packing of a component of `vertices` vertices
/// under `effort`: always where branch and bound may run (the packing decides it), elsewhere
/// only when the bound is asked for ([`Effort::bound_unbranched`]).
pub(super) fn packing_needed<W>(effort: &Effort<W>, vertices: usize) -> bool {
    effort.bound_unbranched || vertices <= effort.branch_max_vertices
}

/// A feedback vertex set found by the kernel, in the labels of the graph it was given.
#[derive(Debug, Clone)]
pub(super) struct Found<W> {
    /// The set, sorted.
    pub vertices: Vec<usize>,
    /// A proven lower bound on the least weight (the set's weight when `exact`).
    pub lower: W,
    /// True when the set is proven of least weight.
    pub exact: bool,
}

/// A feedback vertex set of `g` solved component by component (see the module's comment).
pub(super) fn per_component<W: Weights>(
    g: &Digraph,
    w: &W,
    budget: &Budget,
    effort: Effort<W::W>,
) -> Found<W::W> {
    let mut out = Found {
        vertices: Vec::new(),
        lower: W::W::ZERO,
        exact: true,
    };
    for comp in strongly_connected_components(g) {
        if comp.len() < 2 {
            // A `Digraph` has no self-loops: a single vertex is on no cycle.
            continue;
        }
        let local = g.induced(&comp);
        let r = component(&local, &w.restrict(&comp), budget, effort);
        out.exact &= r.exact;
        out.lower = out.lower + r.lower;
        out.vertices.extend(r.vertices.iter().map(|&v| comp[v]));
    }
    out.vertices.sort_unstable();
    if out.exact {
        out.lower = w.sum(&out.vertices);
    }
    out
}

/// One strongly connected graph (local labels).
fn component<W: Weights>(local: &Digraph, w: &W, budget: &Budget, effort: Effort<W::W>) -> Found<W::W> {
    if local.len() > DENSE_LIMIT {
        let vertices = sparse_greedy(local, w);
        let packed = sparse_cycle_packing(local, budget)
            .iter()
            .map(|c| {
                c.iter()
                    .map(|&v| w.of(v))
                    .reduce(|a, b| if Weight::below(b, a) { b } else { a })
            })
            .fold(W::W::ZERO, |s, m| s + m.unwrap_or(W::W::ZERO));
        // A strongly connected graph of two or more vertices has a cycle.
        let lightest = w.lightest(local.len());
        let lower = if Weight::below(packed, lightest) {
            lightest
        } else {
            packed
        };
        let mut vertices = vertices;
        vertices.sort_unstable();
        return Found {
            exact: !Weight::below(lower, w.sum(&vertices)),
            lower,
            vertices,
        };
    }
    let bg = BitGraph::from_digraph(local);
    let lower = if packing_needed(&effort, local.len()) {
        bg.packing_lower_bound(w, budget)
    } else {
        // A strongly connected graph of two or more vertices has a cycle.
        w.lightest(local.len())
    };
    let mut best = prune_redundant(local, bg.greedy(w, budget), w, budget);
    best.sort_unstable();
    let weight = w.sum(&best);
    if !Weight::below(lower, weight) {
        return Found {
            lower: weight,
            vertices: best,
            exact: true,
        };
    }
    let gap_too_large = effort
        .max_gap
        .is_some_and(|gap| Weight::below(lower + gap, weight));
    if gap_too_large || local.len() > effort.branch_max_vertices {
        return Found {
            lower,
            vertices: best,
            exact: false,
        };
    }
    let mut bnb = BranchAndBound {
        w,
        nodes: 0,
        limit: effort.nodes,
        budget,
        aborted: false,
    };
    if let Some(mut better) = bnb.solve(bg, weight) {
        better.sort_unstable();
        best = better;
    }
    let exact = !bnb.aborted;
    Found {
        lower: if exact { w.sum(&best) } else { lower },
        vertices: best,
        exact,
    }
}

/// Drops vertices of `set` that are not needed (the rest still breaks every cycle), heaviest
/// first (the heavy ones are worth the most to lose), among equals the last chosen first.
/// Each test costs O(V + E): stops (keeping the rest, still a valid set) when `budget` expires.
fn prune_redundant<W: Weights>(g: &Digraph, set: Vec<usize>, w: &W, budget: &Budget) -> Vec<usize> {
    let mut order: Vec<usize> = (0..set.len()).rev().collect();
    if !W::UNIT {
        // Stable: equal weights keep the last chosen first.
        order.sort_by(|&a, &b| {
            w.of(set[b])
                .partial_cmp(&w.of(set[a]))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
    }
    let mut inset = vec![false; g.len()];
    for &v in &set {
        inset[v] = true;
    }
    let mut keep = vec![true; set.len()];
    for i in order {
        if budget.expired_precise() {
            break;
        }
        inset[set[i]] = false;
        if acyclic_without(g, &inset) {
            keep[i] = false;
        } else {
            inset[set[i]] = true;
        }
    }
    set.into_iter()
        .zip(keep)
        .filter_map(|(v, k)| k.then_some(v))
        .collect()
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
/// a vertex of largest score (`in * out` degree per unit of weight; among equals the highest).
/// `O((V + E) log V)`.
fn sparse_greedy<W: Weights>(g: &Digraph, w: &W) -> Vec<usize> {
    let n = g.len();
    let pred = g.predecessors();
    let mut deg = Degrees {
        outd: (0..n).map(|v| g.successors(v).len()).collect(),
        ind: pred.iter().map(Vec::len).collect(),
        peel: Vec::new(),
        heap: BinaryHeap::new(),
    };
    deg.heap = (0..n)
        .map(|v| (w.score(v, deg.ind[v] * deg.outd[v]), v))
        .collect();
    deg.peel = (0..n).filter(|&v| deg.ind[v] == 0 || deg.outd[v] == 0).collect();
    let mut alive = vec![true; n];
    let mut chosen = Vec::new();
    let mut left = n;
    loop {
        while let Some(v) = deg.peel.pop() {
            if !alive[v] {
                continue;
            }
            alive[v] = false;
            left -= 1;
            deg.remove(g, &pred, v, &alive, w);
        }
        if left == 0 {
            break;
        }
        let Some((key, v)) = deg.heap.pop() else { break };
        if !alive[v] || key != w.score(v, deg.ind[v] * deg.outd[v]) {
            continue;
        }
        alive[v] = false;
        left -= 1;
        chosen.push(v);
        deg.remove(g, &pred, v, &alive, w);
    }
    chosen
}

/// The sparse greedy's degrees of the vertices left, with the vertices to peel and the heap
/// of scores (entries go stale when a degree changes; a fresh one is pushed).
struct Degrees<S> {
    outd: Vec<usize>,
    ind: Vec<usize>,
    peel: Vec<usize>,
    heap: BinaryHeap<(S, usize)>,
}

impl<S: Ord + Copy> Degrees<S> {
    /// Updates the neighbours of `v`, just removed.
    fn remove<W: Weights<Score = S>>(
        &mut self,
        g: &Digraph,
        pred: &[Vec<usize>],
        v: usize,
        alive: &[bool],
        w: &W,
    ) {
        for &x in g.successors(v) {
            if alive[x] {
                self.ind[x] -= 1;
                self.touched(x, w);
            }
        }
        for &u in &pred[v] {
            if alive[u] {
                self.outd[u] -= 1;
                self.touched(u, w);
            }
        }
    }

    fn touched<W: Weights<Score = S>>(&mut self, u: usize, w: &W) {
        if self.ind[u] == 0 || self.outd[u] == 0 {
            self.peel.push(u);
        } else {
            self.heap.push((w.score(u, self.ind[u] * self.outd[u]), u));
        }
    }
}

/// A digraph as two bit matrices (rows of successors and predecessors) plus an alive mask.
/// Removed vertices have empty rows and appear in no row.
#[derive(Clone)]
pub(super) struct BitGraph {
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
/// graphs (rows of words here, the 16-bit masks of `small`).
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
    pub(super) fn from_digraph(g: &Digraph) -> Self {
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

    /// Whether the one vertex of `row` weighs no more than `v` under `w`.
    fn no_heavier<W: Weights>(&self, row: &[u64], v: usize, w: &W) -> bool {
        let u = ones(row).next().expect("a row of one vertex");
        !Weight::below(w.of(self.label[v]), w.of(self.label[u]))
    }

    /// Applies the reductions (under the weights `w`) until none applies; vertices that must
    /// be in every FVS of the reduced graph (self-loops) are appended to `forced` (as labels)
    /// and removed.
    fn reduce<W: Weights>(&mut self, w: &W, forced: &mut Vec<usize>) {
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
                } else if (o == 1 && (W::UNIT || self.no_heavier(self.out_row(v), v, w)))
                    || (i == 1 && (W::UNIT || self.no_heavier(self.in_row(v), v, w)))
                {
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

    /// Lower bound on the least weight of a FVS (local ratio): reduce under the residual
    /// weights, take a short cycle, charge its lightest residual weight to each of its
    /// vertices (some vertex of it is in every FVS), delete those left with none, repeat.
    /// Valid because `fvs_w(G) >= m + fvs_(w - m 1_C)(G)` and the reductions preserve the
    /// least weight up to the forced vertices; with unit weights every vertex of the cycle
    /// goes (a packing of disjoint cycles).
    ///
    /// When `budget` expires the packing so far is returned: a weaker bound, still valid.
    pub(super) fn packing_lower_bound<W: Weights>(&self, w: &W, budget: &Budget) -> W::W {
        let mut g = self.clone();
        let mut left = w.clone();
        let mut lb = W::W::ZERO;
        let mut forced = Vec::new();
        loop {
            if budget.expired_precise() {
                return lb;
            }
            forced.clear();
            g.reduce(&left, &mut forced);
            lb = lb + left.sum(&forced);
            let Some(cyc) = g.short_cycle(budget) else {
                return lb;
            };
            let m = cyc
                .iter()
                .map(|&v| left.of(g.label[v]))
                .reduce(|a, b| if Weight::below(b, a) { b } else { a })
                .expect("a cycle has vertices");
            lb = lb + m;
            for v in cyc {
                if left.charge(g.label[v], m) {
                    g.remove(v);
                }
            }
        }
    }

    /// The vertex to delete or branch on: largest score (`in * out` degree per unit of
    /// weight), the lowest among equals.
    fn branch_vertex<W: Weights>(&self, w: &W) -> usize {
        let mut best: Option<(W::Score, usize)> = None;
        for v in ones(&self.alive) {
            let s = w.score(self.label[v], count(self.in_row(v)) * count(self.out_row(v)));
            if best.is_none_or(|(b, _)| s > b) {
                best = Some((s, v));
            }
        }
        best.expect("non-empty graph").1
    }

    /// Greedy FVS (labels): reduce, delete a vertex of largest score, repeat. When `budget`
    /// expires every vertex left is taken (still a feedback vertex set, only a poor one).
    pub(super) fn greedy<W: Weights>(&self, w: &W, budget: &Budget) -> Vec<usize> {
        let mut g = self.clone();
        let mut sol = Vec::new();
        loop {
            g.reduce(w, &mut sol);
            if g.is_empty() {
                return sol;
            }
            if budget.expired_precise() {
                sol.extend(g.alive_list().into_iter().map(|v| g.label[v]));
                return sol;
            }
            let v = g.branch_vertex(w);
            sol.push(g.label[v]);
            g.remove(v);
        }
    }
}

/// The branch and bound's effort and weights.
struct BranchAndBound<'a, W> {
    w: &'a W,
    nodes: u64,
    limit: u64,
    budget: &'a Budget,
    aborted: bool,
}

impl<W: Weights> BranchAndBound<'_, W> {
    /// A feedback vertex set of `g` of weight below `ub` if the search finds one (the
    /// lightest one unless `aborted` gets set); `None` means there is none (or the search
    /// was cut off).
    fn solve(&mut self, mut g: BitGraph, ub: W::W) -> Option<Vec<usize>> {
        if !Weight::below(W::W::ZERO, ub) || self.aborted {
            return None;
        }
        self.nodes += 1;
        // A node costs reductions, components and cycle packings: read the clock each time.
        if self.nodes > self.limit || self.budget.expired_precise() {
            self.aborted = true;
            return None;
        }
        let mut forced = Vec::new();
        g.reduce(self.w, &mut forced);
        let cost = self.w.sum(&forced);
        if !Weight::below(cost, ub) {
            return None;
        }
        if g.is_empty() {
            return Some(forced);
        }
        let rem = ub - cost;
        let subs: Vec<BitGraph> = g.cyclic_components().iter().map(|m| g.restrict(m)).collect();
        let lbs: Vec<W::W> = subs
            .iter()
            .map(|s| s.packing_lower_bound(self.w, self.budget))
            .collect();
        let mut lb_rest = lbs.iter().fold(W::W::ZERO, |s, &l| s + l);
        if !Weight::below(lb_rest, rem) {
            return None;
        }
        let mut used = W::W::ZERO;
        for (sub, lb) in subs.into_iter().zip(lbs) {
            lb_rest = lb_rest - lb;
            // This component must weigh less than `cap` for the total to beat `ub`.
            let cap = rem - used - lb_rest;
            let part = self.solve_component(sub, lb, cap)?;
            used = used + self.w.sum(&part);
            forced.extend(part);
        }
        Some(forced)
    }

    /// Like `solve` for a reduced strongly connected graph with known lower bound `lb`.
    fn solve_component(&mut self, g: BitGraph, lb: W::W, mut ub: W::W) -> Option<Vec<usize>> {
        if !Weight::below(lb, ub) {
            return None;
        }
        let mut best = None;
        let h = g.greedy(self.w, self.budget);
        let hw = self.w.sum(&h);
        if Weight::below(hw, ub) {
            ub = hw;
            best = Some(h);
        }
        if !Weight::below(lb, ub) {
            return best;
        }
        let v = g.branch_vertex(self.w);
        let mut deleted = g.clone();
        deleted.remove(v);
        if let Some(mut s) = self.solve(deleted, ub - self.w.of(g.label[v])) {
            s.push(g.label[v]);
            ub = self.w.sum(&s);
            best = Some(s);
        }
        if self.aborted || !Weight::below(lb, ub) {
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
