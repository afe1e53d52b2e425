//! PP's unlabeled search (see [`super::preprocess`] for the model): slots are filled one at a
//! time, eager fills that never hurt are applied at once, and an iterative deepening search on
//! the peak of running buffers branches on the others, falling back to a greedy order.
//!
//! Bookkeeping is incremental so that a step costs what it changes, not a scan of the
//! component: each slot keeps its count of blockers still at their start (`pending`), the
//! slots with at most one such blocker are kept in ordered sets (the only candidates of an
//! eager fill), the search undoes a fill instead of cloning the state, and visited states are
//! hashed by a Zobrist key kept up to date. The choices, and the generator's draws, are those
//! of the plain formulation (checked against it in the tests below).

use std::cmp::Reverse;
use std::collections::{BTreeSet, HashSet};
use std::hash::{Hash, Hasher};

use rand::seq::SliceRandom;

use crate::budget::Budget;
use crate::rng::Rng;

/// States explored by one unlabeled search before falling back to the greedy order.
const UNLABELED_MAX_STATES: usize = 50_000;

/// How a slot gets its object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Fill {
    /// The last of the new vacates goes straight in.
    Direct,
    /// From a buffer.
    FromBuffer,
    /// From its start (buffers empty, no new vacate): the object with this local index.
    FromStart(usize),
}

/// One change to a [`State`], for undoing it.
#[derive(Debug, Clone, Copy)]
enum Change {
    Vacated(usize),
    /// Slot filled, with the buffer count before the fill.
    Filled(usize, usize),
}

/// Unlabeled search state: filled slots and vacated objects (local indices), with what is
/// derived from them kept up to date.
#[derive(Debug, Clone)]
struct State {
    filled: Vec<bool>,
    vacated: Vec<bool>,
    /// Per slot: its blockers still at their start (the new vacates filling it needs).
    pending: Vec<u32>,
    /// Objects in buffers: vacated minus filled.
    buffered: usize,
    unfilled: usize,
    /// Unfilled slots with `pending` 0, and with `pending` 1.
    ready: [BTreeSet<usize>; 2],
    /// Per object: the unfilled slots it blocks.
    score: Vec<u32>,
    /// Objects at their start by (`score`, reversed index): the last is [`Unlabeled::start_pick`]'s.
    at_start: BTreeSet<(u32, Reverse<usize>)>,
    /// Zobrist key of (`filled`, `vacated`).
    key: u64,
}

/// A visited state: compared by its bits, hashed by its Zobrist key.
#[derive(Debug, PartialEq, Eq)]
struct Seen {
    key: u64,
    bits: Box<[u64]>,
}

impl Hash for Seen {
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(self.key);
    }
}

/// The unlabeled problem of one component.
pub(super) struct Unlabeled<'a> {
    /// `blockers[g]`: objects whose current footprint overlaps slot g (goal of object g).
    blockers: Vec<Vec<usize>>,
    /// `blocks[o]`: the slots object `o` blocks (the transpose of `blockers`).
    blocks: Vec<Vec<usize>>,
    /// The search stops when this expires or its state cap is reached.
    budget: &'a Budget,
    /// States the exact search may explore before the greedy order.
    max_states: usize,
}

/// A fixed pseudo-random 64-bit word per index (SplitMix64), for Zobrist keys.
fn zobrist(i: usize) -> u64 {
    let mut z = (i as u64).wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl<'a> Unlabeled<'a> {
    /// The problem with `blockers[g]` the objects blocking slot g.
    pub(super) fn new(blockers: Vec<Vec<usize>>, budget: &'a Budget) -> Self {
        let mut blocks = vec![Vec::new(); blockers.len()];
        for (g, bs) in blockers.iter().enumerate() {
            for &o in bs {
                blocks[o].push(g);
            }
        }
        Unlabeled {
            blockers,
            blocks,
            budget,
            max_states: UNLABELED_MAX_STATES,
        }
    }

    /// The budget expired, or its cap on inner-search states is reached (the states this
    /// search explores count on the run's meter).
    fn stopped(&self) -> bool {
        self.budget.expired_precise() || self.budget.states_reached()
    }

    /// The objects blocking slot g.
    pub(super) fn blockers(&self, g: usize) -> &[usize] {
        &self.blockers[g]
    }

    fn root(&self) -> State {
        let n = self.blockers.len();
        let pending: Vec<u32> = self.blockers.iter().map(|b| b.len() as u32).collect();
        let mut ready = [BTreeSet::new(), BTreeSet::new()];
        for (g, &p) in pending.iter().enumerate() {
            if p <= 1 {
                ready[p as usize].insert(g);
            }
        }
        let score: Vec<u32> = self.blocks.iter().map(|b| b.len() as u32).collect();
        let at_start = (0..n).map(|o| (score[o], Reverse(o))).collect();
        State {
            filled: vec![false; n],
            vacated: vec![false; n],
            pending,
            buffered: 0,
            unfilled: n,
            ready,
            score,
            at_start,
            key: 0,
        }
    }

    /// Moves unfilled slot g between the ready sets as its `pending` goes from `old` to `new`.
    fn requeue(s: &mut State, g: usize, old: u32, new: u32) {
        if s.filled[g] {
            return;
        }
        if old <= 1 {
            s.ready[old as usize].remove(&g);
        }
        if new <= 1 {
            s.ready[new as usize].insert(g);
        }
    }

    /// Slot g was filled (`by` -1) or emptied again (+1): its blockers' scores change.
    fn rescore(&self, s: &mut State, g: usize, by: i32) {
        for &o in &self.blockers[g] {
            let old = s.score[o];
            let new = old.wrapping_add_signed(by);
            s.score[o] = new;
            if !s.vacated[o] {
                s.at_start.remove(&(old, Reverse(o)));
                s.at_start.insert((new, Reverse(o)));
            }
        }
    }

    fn vacate(&self, s: &mut State, o: usize, log: &mut Vec<Change>) -> bool {
        if s.vacated[o] {
            return false;
        }
        s.vacated[o] = true;
        s.key ^= zobrist(2 * o + 1);
        s.at_start.remove(&(s.score[o], Reverse(o)));
        for &g in &self.blocks[o] {
            let p = s.pending[g];
            s.pending[g] = p - 1;
            Self::requeue(s, g, p, p - 1);
        }
        log.push(Change::Vacated(o));
        true
    }

    /// Undoes the changes after `mark` in `log`.
    fn undo(&self, s: &mut State, log: &mut Vec<Change>, mark: usize) {
        while log.len() > mark {
            match log.pop().expect("above the mark") {
                Change::Vacated(o) => {
                    s.vacated[o] = false;
                    s.key ^= zobrist(2 * o + 1);
                    s.at_start.insert((s.score[o], Reverse(o)));
                    for &g in &self.blocks[o] {
                        let p = s.pending[g];
                        s.pending[g] = p + 1;
                        Self::requeue(s, g, p, p + 1);
                    }
                }
                Change::Filled(g, b) => {
                    s.filled[g] = false;
                    s.key ^= zobrist(2 * g);
                    s.buffered = b;
                    s.unfilled += 1;
                    let p = s.pending[g];
                    if p <= 1 {
                        s.ready[p as usize].insert(g);
                    }
                    self.rescore(s, g, 1);
                }
            }
        }
    }

    /// Applies fill of slot g; returns the peak of the transition.
    fn apply(&self, s: &mut State, g: usize, fill: Fill, log: &mut Vec<Change>) -> usize {
        let b = s.buffered;
        let k = s.pending[g] as usize;
        let mut fresh = 0;
        for &o in &self.blockers[g] {
            fresh += usize::from(self.vacate(s, o, log));
        }
        if let Fill::FromStart(o) = fill {
            fresh += usize::from(self.vacate(s, o, log));
        }
        let p = s.pending[g];
        if p <= 1 {
            s.ready[p as usize].remove(&g);
        }
        s.filled[g] = true;
        self.rescore(s, g, -1);
        s.key ^= zobrist(2 * g);
        s.unfilled -= 1;
        s.buffered = b + fresh - 1;
        log.push(Change::Filled(g, b));
        match fill {
            Fill::Direct => b + k - 1,
            Fill::FromBuffer | Fill::FromStart(_) => b,
        }
    }

    /// The fill a slot would use from this state.
    fn fill_for(&self, s: &State, g: usize) -> Fill {
        if s.pending[g] > 0 {
            Fill::Direct
        } else if s.buffered > 0 {
            Fill::FromBuffer
        } else {
            Fill::FromStart(self.start_pick(s))
        }
    }

    /// The first slot an eager fill applies to: one new vacate, or none and a non-empty buffer.
    fn first_eager(s: &State) -> Option<usize> {
        let one = s.ready[1].first().copied();
        match (s.buffered > 0, s.ready[0].first().copied()) {
            (true, Some(z)) => Some(one.map_or(z, |o| o.min(z))),
            _ => one,
        }
    }

    /// Eager fills that never hurt; appends them to `order`. False when the budget expired
    /// first (the state is then only partly closed).
    fn close(&self, s: &mut State, order: &mut Vec<(usize, Fill)>, log: &mut Vec<Change>) -> bool {
        loop {
            if self.stopped() {
                return false;
            }
            let Some(g) = Self::first_eager(s) else {
                return true;
            };
            let fill = if s.pending[g] == 1 {
                Fill::Direct
            } else {
                Fill::FromBuffer
            };
            self.apply(s, g, fill, log);
            order.push((g, fill));
        }
    }

    /// With empty buffers and nothing to vacate: the object at start blocking most unfilled slots.
    fn start_pick(&self, s: &State) -> usize {
        let &(_, Reverse(o)) = s
            .at_start
            .last()
            .expect("an unfilled slot implies an object still at start");
        o
    }

    fn seen_key(s: &State) -> Seen {
        let n = s.filled.len();
        let mut bits = vec![0u64; (2 * n).div_ceil(64)];
        for (i, &v) in s.filled.iter().chain(&s.vacated).enumerate() {
            bits[i / 64] |= u64::from(v) << (i % 64);
        }
        Seen {
            key: s.key,
            bits: bits.into_boxed_slice(),
        }
    }

    /// Slot order with the fewest running buffers found (exact unless the state cap is hit);
    /// `None` when the budget expired first.
    pub(super) fn search(&self, rng: &mut Rng) -> Option<Vec<(usize, Fill)>> {
        let n = self.blockers.len();
        let mut budget = self.max_states;
        for limit in 0..n {
            let mut seen = HashSet::new();
            let mut order = Vec::new();
            let mut log = Vec::new();
            let mut s = self.root();
            if !self.close(&mut s, &mut order, &mut log) {
                return None;
            }
            let mut walk = Dfs {
                limit,
                order: &mut order,
                log: &mut log,
                seen: &mut seen,
                states: &mut budget,
                rng,
            };
            if self.dfs(&mut s, &mut walk) {
                return Some(order);
            }
            if self.stopped() {
                return None;
            }
            if budget == 0 {
                break;
            }
        }
        self.greedy(rng)
    }

    fn dfs(&self, s: &mut State, w: &mut Dfs) -> bool {
        if s.unfilled == 0 {
            return true;
        }
        if *w.states == 0 || self.stopped() || !w.seen.insert(Self::seen_key(s)) {
            return false;
        }
        *w.states -= 1;
        self.budget.meter().states(1);
        let b = s.buffered;
        let mut cands: Vec<(usize, usize)> = (0..s.filled.len())
            .filter(|&g| !s.filled[g])
            .map(|g| {
                let k = s.pending[g] as usize;
                (if k > 0 { b + k - 1 } else { b }, g)
            })
            .filter(|&(peak, _)| peak <= w.limit)
            .collect();
        cands.shuffle(w.rng);
        cands.sort_by_key(|&(peak, _)| peak);
        for (_, g) in cands {
            let (mark, undo_mark) = (w.order.len(), w.log.len());
            let fill = self.fill_for(s, g);
            self.apply(s, g, fill, w.log);
            w.order.push((g, fill));
            if !self.close(s, w.order, w.log) {
                return false;
            }
            if self.dfs(s, w) {
                return true;
            }
            self.undo(s, w.log, undo_mark);
            w.order.truncate(mark);
        }
        false
    }

    /// Repeatedly the cheapest fill (used when the exact search gives up); `None` when the
    /// budget expired first.
    fn greedy(&self, rng: &mut Rng) -> Option<Vec<(usize, Fill)>> {
        let n = self.blockers.len();
        let mut s = self.root();
        let mut order = Vec::new();
        let mut log = Vec::new();
        loop {
            if !self.close(&mut s, &mut order, &mut log) {
                return None;
            }
            // Nothing is undone here: the log need not grow.
            log.clear();
            let b = s.buffered;
            let mut cands: Vec<(usize, usize)> = (0..n)
                .filter(|&g| !s.filled[g])
                .map(|g| (b + s.pending[g] as usize, g))
                .collect();
            if cands.is_empty() {
                return Some(order);
            }
            cands.shuffle(rng);
            // The first cheapest of the shuffled list (what a stable sort would put first).
            let g = cands.iter().min_by_key(|&&(c, _)| c).expect("not empty").1;
            let fill = self.fill_for(&s, g);
            self.apply(&mut s, g, fill, &mut log);
            order.push((g, fill));
        }
    }
}

/// The depth-first search's state besides the unlabeled state.
struct Dfs<'w> {
    /// Peak of running buffers allowed.
    limit: usize,
    order: &'w mut Vec<(usize, Fill)>,
    log: &'w mut Vec<Change>,
    seen: &'w mut HashSet<Seen>,
    /// States left to explore.
    states: &'w mut usize,
    rng: &'w mut Rng,
}

#[cfg(test)]
mod tests;
