//! Running-buffer minimisation (RBM) on one strongly connected component.
//!
//! A state is the set `S` of objects already at their goal; `buf(S) = N(S) \ S` are the objects
//! in buffers. Placing `x` from `S` costs `|buf(S) ∪ (N(x) \ S)| = |buf(S)| + |N(x) ∩ A(S)|`
//! where `A(S)` are the objects still at their start. The minimum running buffer (MRB) is the
//! minimum over orders of the largest step cost, a bottleneck shortest path from `∅` to `V`.
//!
//! * Free moves: when `N(x) ∩ A(S) = ∅`, placing `x` costs `|buf(S)|` (no more than the step
//!   that produced `S`) and never hurts: for every later prefix `T ⊇ S`,
//!   `buf(T ∪ {x}) ⊆ buf(T)`, so no later step gets dearer. Every state is closed under free
//!   moves before it is stored.
//! * Levels: states are explored depth first at the current level `L` (only transitions of
//!   cost `<= L`), children ordered by resulting buffer size with random tie-breaks; transitions
//!   above `L` park their state in the bucket of the smallest such cost. When level `L` is
//!   exhausted the next non-empty bucket is opened; nothing is explored twice, because every state
//!   reachable under `L` stays reachable under `L + 1`. The first level reaching `V` is the MRB.
//! * A greedy plan (cheapest transition first) gives an upper bound `U`: transitions costing
//!   `>= U` are never needed, and exhausting every level below `U` proves the greedy optimal.
//! * Memory across calls: the MRB of a component (keyed by its adjacency) and the states known
//!   dead at that level are cached; later calls only run one depth-first search at the MRB.

use super::bits::{Bits, FastBuild, FastHasher};
use crate::budget::Budget;
use crate::graph::Digraph;
use crate::rng::Rng;
use rand::RngExt;
use std::any::Any;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::hash::{Hash, Hasher};

/// Result of one component.
pub(crate) struct SccPlan {
    /// Order of the component's vertices (local labels).
    pub(crate) order: Vec<usize>,
    /// Running buffer of `order`.
    pub(crate) value: usize,
    /// True when `value` is proven minimum.
    pub(crate) optimal: bool,
    /// A proven lower bound on the minimum (`== value` when `optimal`).
    pub(crate) lower: usize,
    /// States stored by the search (effort).
    pub(crate) states: usize,
}

/// Cached knowledge about one component graph.
struct Entry {
    graph: Digraph,
    mrb: usize,
    order: Vec<usize>,
    /// `HashSet<Bits<W>, FastBuild>` of states from which `V` is unreachable under `mrb`.
    dead: Box<dyn Any + Send>,
}

/// Per-planner memory: component graph -> MRB, one optimal order and dead states.
#[derive(Default)]
pub(crate) struct RbmCache {
    map: HashMap<u64, Vec<Entry>, FastBuild>,
    entries: usize,
}

const MAX_ENTRIES: usize = 256;
const MAX_DEAD: usize = 1 << 18;
const NONE: u32 = u32::MAX;

impl RbmCache {
    fn key(g: &Digraph) -> u64 {
        let mut h = FastHasher::default();
        g.hash(&mut h);
        h.finish()
    }

    fn get(&mut self, g: &Digraph) -> Option<&mut Entry> {
        self.map
            .get_mut(&Self::key(g))?
            .iter_mut()
            .find(|e| e.graph == *g)
    }

    fn insert(&mut self, e: Entry) {
        if self.entries >= MAX_ENTRIES {
            self.map.clear();
            self.entries = 0;
        }
        self.entries += 1;
        self.map.entry(Self::key(&e.graph)).or_default().push(e);
    }

    /// Number of cached component graphs.
    pub(crate) fn len(&self) -> usize {
        self.entries
    }
}

/// Plans one strongly connected component (`local.len() >= 2`).
pub(crate) fn solve_scc(
    local: &Digraph,
    rng: &mut Rng,
    budget: &Budget,
    max_states: usize,
    cache: &mut RbmCache,
) -> SccPlan {
    match local.len() {
        0..=64 => exact::<1>(local, rng, budget, max_states, cache),
        65..=128 => exact::<2>(local, rng, budget, max_states, cache),
        129..=256 => exact::<4>(local, rng, budget, max_states, cache),
        257..=512 => exact::<8>(local, rng, budget, max_states, cache),
        _ => {
            let (order, value) = greedy(local, rng);
            let lower = trivial_lower_bound(local);
            SccPlan {
                order,
                value,
                optimal: value <= lower,
                lower: lower.min(value),
                states: 0,
            }
        }
    }
}

/// The first placement of any order moves all successors of that vertex: MRB >= min out-degree.
fn trivial_lower_bound(g: &Digraph) -> usize {
    (0..g.len()).map(|v| g.successors(v).len()).min().unwrap_or(0)
}

/// Greedy order: always place a vertex of cheapest step cost (fewest successors still at their
/// start; then one already in a buffer; then random). Free moves come first automatically.
/// `O((V + E) log V)`, any size.
pub(crate) fn greedy(g: &Digraph, rng: &mut Rng) -> (Vec<usize>, usize) {
    const START: u8 = 0;
    const BUFFER: u8 = 1;
    const GOAL: u8 = 2;
    let n = g.len();
    let pred = g.predecessors();
    let prio: Vec<u32> = (0..n).map(|_| rng.random()).collect();
    let mut fresh: Vec<usize> = (0..n).map(|v| g.successors(v).len()).collect();
    let mut state = vec![START; n];
    let mut heap: BinaryHeap<Reverse<(usize, u8, u32, usize)>> =
        (0..n).map(|v| Reverse((fresh[v], 1, prio[v], v))).collect();
    let mut in_buffer = 0usize;
    let mut value = 0usize;
    let mut order = Vec::with_capacity(n);
    let mut leaving = Vec::new();
    while let Some(Reverse((f, at_start, _, x))) = heap.pop() {
        if state[x] == GOAL || f != fresh[x] || at_start != u8::from(state[x] == START) {
            continue;
        }
        value = value.max(in_buffer + f);
        order.push(x);
        leaving.clear();
        for &y in g.successors(x) {
            if state[y] == START {
                state[y] = BUFFER;
                in_buffer += 1;
                leaving.push(y);
            }
        }
        if state[x] == BUFFER {
            in_buffer -= 1;
        } else {
            leaving.push(x);
        }
        state[x] = GOAL;
        for &y in &leaving {
            if y != x {
                heap.push(Reverse((fresh[y], 0, prio[y], y)));
            }
            for &p in &pred[y] {
                if state[p] != GOAL {
                    fresh[p] -= 1;
                    heap.push(Reverse((fresh[p], u8::from(state[p] == START), prio[p], p)));
                }
            }
        }
    }
    debug_assert_eq!(order.len(), n);
    (order, value)
}

struct Ctx<const W: usize> {
    out: Vec<Bits<W>>,
    pred: Vec<Bits<W>>,
    full: Bits<W>,
}

type Kids<const W: usize> = Vec<(u64, Bits<W>, Bits<W>, u32)>;

impl<const W: usize> Ctx<W> {
    fn new(g: &Digraph) -> Self {
        let k = g.len();
        let mut out = vec![Bits::EMPTY; k];
        let mut pred = vec![Bits::EMPTY; k];
        for (i, j) in g.edges() {
            out[i].set(j);
            pred[j].set(i);
        }
        Ctx {
            out,
            pred,
            full: Bits::full(k),
        }
    }

    #[inline]
    fn cost(&self, s: Bits<W>, buf: Bits<W>, x: usize) -> usize {
        let avail = self.full.andnot(s.or(buf));
        buf.count() + self.out[x].and(avail).count()
    }

    /// Places `x` and then every free move (recorded in `rec` in the order made).
    fn place(&self, s: &mut Bits<W>, buf: &mut Bits<W>, x: usize, mut rec: Option<&mut Vec<usize>>) {
        let avail = self.full.andnot(s.or(*buf));
        let mut leaving = self.out[x].and(avail);
        if avail.get(x) {
            leaving.set(x);
        }
        s.set(x);
        *buf = buf.or(self.out[x]).andnot(*s);
        let mut avail = avail.andnot(leaving);
        let mut cand = Bits::EMPTY;
        for d in leaving.ones() {
            cand = cand.or(self.pred[d]);
        }
        cand = cand.andnot(*s);
        while let Some(p) = cand.pop_first() {
            if self.out[p].and(avail).is_empty() {
                s.set(p);
                buf.clear(p);
                if let Some(r) = rec.as_mut() {
                    r.push(p);
                }
                if avail.get(p) {
                    avail.clear(p);
                    cand = cand.or(self.pred[p].andnot(*s));
                }
            }
        }
    }

    /// The plan of placements `xs` that reached the full set at bucket `level`, which the
    /// bucketed search has proven optimal.
    fn proven(&self, xs: &[usize], level: usize, states: usize) -> SccPlan {
        let (order, value) = self.replay(xs);
        debug_assert_eq!(value, level);
        SccPlan {
            order,
            value,
            optimal: true,
            lower: value,
            states,
        }
    }

    /// Order and running buffer of a sequence of chosen (non-free) placements.
    fn replay(&self, xs: &[usize]) -> (Vec<usize>, usize) {
        let (mut s, mut buf) = (Bits::EMPTY, Bits::EMPTY);
        let mut order = Vec::new();
        let mut value = 0;
        for &x in xs {
            value = value.max(self.cost(s, buf, x));
            order.push(x);
            self.place(&mut s, &mut buf, x, Some(&mut order));
        }
        debug_assert_eq!(s, self.full);
        (order, value)
    }
}

fn exact<const W: usize>(
    local: &Digraph,
    rng: &mut Rng,
    budget: &Budget,
    max_states: usize,
    cache: &mut RbmCache,
) -> SccPlan {
    let ctx = Ctx::<W>::new(local);
    if let Some(entry) = cache.get(local) {
        return single_level(&ctx, entry, rng, budget, max_states);
    }
    let lb = trivial_lower_bound(local);
    let (g_order, g_value) = greedy(local, rng);
    let plan = if g_value <= lb {
        SccPlan {
            order: g_order,
            value: g_value,
            optimal: true,
            lower: g_value,
            states: 0,
        }
    } else {
        bucketed(&ctx, local, lb, g_order, g_value, rng, budget, max_states)
    };
    if plan.optimal {
        cache.insert(Entry {
            graph: local.clone(),
            mrb: plan.value,
            order: plan.order.clone(),
            dead: Box::new(HashSet::<Bits<W>, FastBuild>::default()),
        });
    }
    plan
}

/// A parked or stacked state: (placed set, buffered set, cost floor of its children).
type Parked<const W: usize> = (Bits<W>, Bits<W>, u32);

/// The state of [`bucketed`]'s search.
struct Levels<'c, const W: usize> {
    ctx: &'c Ctx<W>,
    local: &'c Digraph,
    g_order: Vec<usize>,
    g_value: usize,
    /// State -> (parent state, placement that led to it).
    visited: HashMap<Bits<W>, (Bits<W>, u32), FastBuild>,
    buckets: Vec<Vec<Parked<W>>>,
    stack: Vec<Parked<W>>,
    kids: Kids<W>,
    level: usize,
    jumped: bool,
    /// States of `visited` already counted on the budget's meter.
    counted: usize,
}

/// Level-by-level search (bottleneck Dijkstra with depth-first levels); see the module docs.
#[allow(clippy::too_many_arguments)]
fn bucketed<const W: usize>(
    ctx: &Ctx<W>,
    local: &Digraph,
    lb: usize,
    g_order: Vec<usize>,
    g_value: usize,
    rng: &mut Rng,
    budget: &Budget,
    max_states: usize,
) -> SccPlan {
    let empty = Bits::<W>::EMPTY;
    let mut visited: HashMap<Bits<W>, (Bits<W>, u32), FastBuild> = HashMap::default();
    visited.insert(empty, (empty, NONE));
    let mut search = Levels {
        ctx,
        local,
        g_order,
        g_value,
        visited,
        buckets: vec![Vec::new(); g_value],
        stack: vec![(empty, empty, NONE)],
        kids: Vec::new(),
        level: lb,
        jumped: local.len() <= BALL,
        counted: 0,
    };
    let plan = 'search: loop {
        while let Some((s, buf, lo)) = search.stack.pop() {
            // The states stored since the last step count on the run's meter, so an attempt's
            // cap (and the deadline) stops the search as its own cap does.
            let new = search.visited.len() - search.counted;
            search.counted = search.visited.len();
            let stop = budget.states(new as u64);
            if search.visited.len() > max_states || stop {
                let level = search.level;
                break 'search search.greedy(level);
            }
            if let Some(done) = search.maybe_jump(rng, budget) {
                break 'search done;
            }
            if let Some(done) = search.expand(s, buf, lo, rng) {
                break 'search done;
            }
        }
        if let Some(done) = search.next_level() {
            break done;
        }
    };
    budget
        .meter()
        .states((search.visited.len() - search.counted) as u64);
    plan
}

impl<const W: usize> Levels<'_, W> {
    /// The greedy plan, proven optimal when `proven_below` (every level below it exhausted, or
    /// a lower bound) reaches its value.
    fn greedy(&mut self, proven_below: usize) -> SccPlan {
        SccPlan {
            order: std::mem::take(&mut self.g_order),
            value: self.g_value,
            optimal: self.g_value <= proven_below,
            lower: proven_below.min(self.g_value),
            states: self.visited.len(),
        }
    }

    /// Once the search is getting long: a lower bound from small induced subgraphs may let it
    /// skip levels (everything parked in buckets up to the bound joins this level), or prove
    /// the greedy plan optimal.
    fn maybe_jump(&mut self, rng: &mut Rng, budget: &Budget) -> Option<SccPlan> {
        if self.jumped || self.visited.len() < JUMP_AT {
            return None;
        }
        self.jumped = true;
        let bound = subgraph_lower_bound(self.local, rng, budget);
        if bound >= self.g_value {
            let g = self.g_value;
            return Some(self.greedy(g));
        }
        if bound > self.level {
            for b in &mut self.buckets[self.level + 1..=bound] {
                self.stack.append(b);
            }
            self.level = bound;
        }
        None
    }

    /// Expands `s` at the current level: children within it are stacked (smallest buffer
    /// next), dearer ones park `s` in the bucket of the cheapest such cost. Returns the proven
    /// plan when a child is the full set.
    fn expand(&mut self, s: Bits<W>, buf: Bits<W>, lo: u32, rng: &mut Rng) -> Option<SccPlan> {
        let (ctx, level) = (self.ctx, self.level);
        let mut deferred = usize::MAX;
        self.kids.clear();
        for x in ctx.full.andnot(s).ones() {
            let c = ctx.cost(s, buf, x);
            if c > level {
                if c < self.g_value {
                    deferred = deferred.min(c);
                }
                continue;
            }
            if lo != NONE && c <= lo as usize {
                continue;
            }
            let (mut t, mut tb) = (s, buf);
            ctx.place(&mut t, &mut tb, x, None);
            if self.visited.contains_key(&t) {
                continue;
            }
            self.visited.insert(t, (s, x as u32));
            if t == ctx.full {
                return Some(ctx.proven(&self.path_to(t), level, self.visited.len()));
            }
            let key = ((tb.count() as u64) << 32) | u64::from(rng.random::<u32>());
            self.kids.push((key, t, tb, x as u32));
        }
        if deferred != usize::MAX {
            self.buckets[deferred].push((s, buf, level as u32));
        }
        // Largest key first on the stack, so the smallest buffer is explored next.
        self.kids.sort_unstable_by_key(|k| Reverse(k.0));
        self.stack
            .extend(self.kids.drain(..).map(|(_, t, tb, _)| (t, tb, NONE)));
        None
    }

    /// The placements from the empty set to `t`, by the parent links.
    fn path_to(&self, t: Bits<W>) -> Vec<usize> {
        let mut xs = Vec::new();
        let mut cur = t;
        loop {
            let (p, x) = self.visited[&cur];
            if x == NONE {
                break;
            }
            xs.push(x as usize);
            cur = p;
        }
        xs.reverse();
        xs
    }

    /// Opens the next non-empty bucket below the greedy value; when there is none, every
    /// level below the greedy value is exhausted: the greedy plan is optimal.
    fn next_level(&mut self) -> Option<SccPlan> {
        match (self.level + 1..self.g_value).find(|&l| !self.buckets[l].is_empty()) {
            Some(l) => {
                self.level = l;
                self.stack = std::mem::take(&mut self.buckets[l]);
                None
            }
            None => {
                let g = self.g_value;
                Some(self.greedy(g))
            }
        }
    }
}

/// States after which `bucketed` tries [`subgraph_lower_bound`].
const JUMP_AT: usize = 3000;
/// Size of the induced subgraphs of [`subgraph_lower_bound`].
const BALL: usize = 22;
/// Number of subgraphs tried.
const BALLS: usize = 10;

/// A lower bound on the MRB of `g`: the MRB of any induced subgraph is one (the costs of an order
/// restricted to a subset of vertices never exceed the original costs). Solves the subgraphs
/// induced by breadth-first balls (edges taken both ways) of `BALL` vertices around the
/// vertices of highest degree.
fn subgraph_lower_bound(g: &Digraph, rng: &mut Rng, budget: &Budget) -> usize {
    let k = g.len();
    let mut adj = vec![Vec::new(); k];
    for (i, j) in g.edges() {
        adj[i].push(j);
        adj[j].push(i);
    }
    let mut centers: Vec<usize> = (0..k).collect();
    centers.sort_by_key(|&v| Reverse(adj[v].len()));
    let mut best = 0;
    let mut cache = RbmCache::default();
    let mut mark = vec![usize::MAX; k];
    for (round, &c) in centers.iter().take(BALLS).enumerate() {
        let mut ball = vec![c];
        mark[c] = round;
        let mut head = 0;
        while head < ball.len() && ball.len() < BALL {
            let u = ball[head];
            head += 1;
            for &w in &adj[u] {
                if mark[w] != round && ball.len() < BALL {
                    mark[w] = round;
                    ball.push(w);
                }
            }
        }
        ball.sort_unstable();
        let sub = g.induced(&ball);
        for comp in crate::graph::strongly_connected_components(&sub) {
            if comp.len() > best + 1 {
                let r = solve_scc(&sub.induced(&comp), rng, budget, 20_000, &mut cache);
                best = best.max(r.lower);
            }
        }
    }
    best
}

/// The children of `s` within `level` that are neither visited nor dead, the full set first,
/// then by buffer size with random tie-breaks (one draw per child, in vertex order).
fn level_kids<const W: usize>(
    ctx: &Ctx<W>,
    level: usize,
    s: Bits<W>,
    rng: &mut Rng,
    visited: &HashSet<Bits<W>, FastBuild>,
    dead: &HashSet<Bits<W>, FastBuild>,
) -> Kids<W> {
    let buf = {
        let mut n = Bits::EMPTY;
        for v in s.ones() {
            n = n.or(ctx.out[v]);
        }
        n.andnot(s)
    };
    let mut kids = Vec::new();
    for x in ctx.full.andnot(s).ones() {
        if ctx.cost(s, buf, x) > level {
            continue;
        }
        let (mut t, mut tb) = (s, buf);
        ctx.place(&mut t, &mut tb, x, None);
        if visited.contains(&t) || dead.contains(&t) {
            continue;
        }
        let key = if t == ctx.full {
            0
        } else {
            ((tb.count() as u64 + 1) << 32) | u64::from(rng.random::<u32>())
        };
        kids.push((key, t, tb, x as u32));
    }
    kids.sort_unstable_by_key(|k| k.0);
    kids
}

struct Frame<const W: usize> {
    s: Bits<W>,
    x: u32,
    kids: Kids<W>,
    pos: usize,
}

/// Depth-first search at the known MRB of a cached component, pruning dead states and recording
/// new ones (a state whose subtree is exhausted cannot reach `V` under the MRB).
fn single_level<const W: usize>(
    ctx: &Ctx<W>,
    entry: &mut Entry,
    rng: &mut Rng,
    budget: &Budget,
    max_states: usize,
) -> SccPlan {
    let level = entry.mrb;
    let cached = SccPlan {
        order: entry.order.clone(),
        value: entry.mrb,
        optimal: true,
        lower: entry.mrb,
        states: 0,
    };
    let Some(dead) = entry.dead.downcast_mut::<HashSet<Bits<W>, FastBuild>>() else {
        return cached;
    };
    let mut visited: HashSet<Bits<W>, FastBuild> = HashSet::default();
    let expand =
        |s: Bits<W>,
         rng: &mut Rng,
         visited: &HashSet<Bits<W>, FastBuild>,
         dead: &HashSet<Bits<W>, FastBuild>| { level_kids(ctx, level, s, rng, visited, dead) };
    let root = Bits::EMPTY;
    let mut frames = vec![Frame {
        s: root,
        x: NONE,
        kids: expand(root, rng, &visited, dead),
        pos: 0,
    }];
    while let Some(top) = frames.last_mut() {
        if top.pos < top.kids.len() {
            let (_, t, _, x) = top.kids[top.pos];
            top.pos += 1;
            if t == ctx.full {
                let mut xs: Vec<usize> = frames[1..].iter().map(|f| f.x as usize).collect();
                xs.push(x as usize);
                return ctx.proven(&xs, level, visited.len());
            }
            if visited.contains(&t) || dead.contains(&t) {
                continue;
            }
            if visited.len() >= max_states || budget.states(1) {
                return SccPlan {
                    states: visited.len(),
                    ..cached
                };
            }
            visited.insert(t);
            let kids = expand(t, rng, &visited, dead);
            frames.push(Frame {
                s: t,
                x,
                kids,
                pos: 0,
            });
        } else {
            let f = frames.pop().expect("non-empty");
            if dead.len() < MAX_DEAD {
                dead.insert(f.s);
            }
        }
    }
    // Unreachable when the cache is right; fall back to the cached optimal order.
    cached
}
