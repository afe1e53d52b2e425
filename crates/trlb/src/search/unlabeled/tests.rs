//! The incremental unlabeled search against the plain formulation it replaced (kept here
//! verbatim as the reference): same orders, same draws, on random blocking relations, with the
//! exact search finishing and with it cut short by a small state cap (the greedy order).

use std::collections::HashSet;

use rand::RngExt;
use rand::seq::SliceRandom;

use super::{Fill, Unlabeled};
use crate::budget::Budget;
use crate::rng::{Rng, rng_from_seed};

/// Unlabeled search state: filled slots and vacated objects (local indices into `objects`).
#[derive(Clone, PartialEq, Eq, Hash)]
struct RefState {
    filled: Vec<bool>,
    vacated: Vec<bool>,
}

struct Reference<'a> {
    /// `blockers[g]`: objects whose current footprint overlaps slot g (goal of `objects[g]`).
    blockers: Vec<Vec<usize>>,
    /// Large components make every step O(n^2): the search stops when this expires.
    budget: &'a Budget,
    max_states: usize,
}

impl Reference<'_> {
    fn new_vacates(&self, s: &RefState, g: usize) -> usize {
        self.blockers[g].iter().filter(|&&o| !s.vacated[o]).count()
    }

    fn buffered(s: &RefState) -> usize {
        s.vacated.iter().filter(|&&v| v).count() - s.filled.iter().filter(|&&f| f).count()
    }

    /// Applies fill of slot g; returns the peak of the transition.
    fn apply(&self, s: &mut RefState, g: usize, fill: Fill) -> usize {
        let b = Self::buffered(s);
        let k = self.new_vacates(s, g);
        for &o in &self.blockers[g] {
            s.vacated[o] = true;
        }
        if let Fill::FromStart(o) = fill {
            s.vacated[o] = true;
        }
        s.filled[g] = true;
        match fill {
            Fill::Direct => b + k - 1,
            Fill::FromBuffer | Fill::FromStart(_) => b,
        }
    }

    /// The fill a slot would use from this state.
    fn fill_for(&self, s: &RefState, g: usize, start_pick: impl Fn(&RefState) -> usize) -> Fill {
        if self.new_vacates(s, g) > 0 {
            Fill::Direct
        } else if Self::buffered(s) > 0 {
            Fill::FromBuffer
        } else {
            Fill::FromStart(start_pick(s))
        }
    }

    /// Eager fills that never hurt; appends them to `order`. False when the budget expired
    /// first (the state is then only partly closed).
    fn close(&self, s: &mut RefState, order: &mut Vec<(usize, Fill)>) -> bool {
        loop {
            if self.budget.expired_precise() {
                return false;
            }
            let free = (0..s.filled.len()).find(|&g| {
                !s.filled[g] && {
                    let k = self.new_vacates(s, g);
                    k == 1 || (k == 0 && Self::buffered(s) > 0)
                }
            });
            let Some(g) = free else { return true };
            let fill = if self.new_vacates(s, g) == 1 {
                Fill::Direct
            } else {
                Fill::FromBuffer
            };
            self.apply(s, g, fill);
            order.push((g, fill));
        }
    }

    /// With empty buffers and nothing to vacate: the object at start blocking most unfilled slots.
    fn start_pick(&self, s: &RefState) -> usize {
        let n = s.vacated.len();
        let mut score = vec![0usize; n];
        for g in (0..n).filter(|&g| !s.filled[g]) {
            for &o in &self.blockers[g] {
                score[o] += 1;
            }
        }
        (0..n)
            .filter(|&o| !s.vacated[o])
            .max_by_key(|&o| (score[o], std::cmp::Reverse(o)))
            .expect("an unfilled slot implies an object still at start")
    }

    /// Slot order with the fewest running buffers found (exact unless the state cap is hit);
    /// `None` when the budget expired first.
    fn search(&self, rng: &mut Rng) -> Option<Vec<(usize, Fill)>> {
        let n = self.blockers.len();
        let root = RefState {
            filled: vec![false; n],
            vacated: vec![false; n],
        };
        let mut budget = self.max_states;
        for limit in 0..n {
            let mut seen = HashSet::new();
            let mut order = Vec::new();
            let mut s = root.clone();
            if !self.close(&mut s, &mut order) {
                return None;
            }
            if self.dfs(&mut s, limit, &mut order, &mut seen, &mut budget, rng) {
                return Some(order);
            }
            if self.budget.expired_precise() {
                return None;
            }
            if budget == 0 {
                break;
            }
        }
        self.greedy(rng)
    }

    fn dfs(
        &self,
        s: &mut RefState,
        limit: usize,
        order: &mut Vec<(usize, Fill)>,
        seen: &mut HashSet<RefState>,
        budget: &mut usize,
        rng: &mut Rng,
    ) -> bool {
        if s.filled.iter().all(|&f| f) {
            return true;
        }
        if *budget == 0 || self.budget.expired_precise() || !seen.insert(s.clone()) {
            return false;
        }
        *budget -= 1;
        let b = Self::buffered(s);
        let mut cands: Vec<(usize, usize)> = (0..s.filled.len())
            .filter(|&g| !s.filled[g])
            .map(|g| {
                let k = self.new_vacates(s, g);
                (if k > 0 { b + k - 1 } else { b }, g)
            })
            .filter(|&(peak, _)| peak <= limit)
            .collect();
        cands.shuffle(rng);
        cands.sort_by_key(|&(peak, _)| peak);
        for (_, g) in cands {
            let mut next = s.clone();
            let mark = order.len();
            let fill = self.fill_for(&next, g, |st| self.start_pick(st));
            self.apply(&mut next, g, fill);
            order.push((g, fill));
            if !self.close(&mut next, order) {
                return false;
            }
            if self.dfs(&mut next, limit, order, seen, budget, rng) {
                *s = next;
                return true;
            }
            order.truncate(mark);
        }
        false
    }

    /// Repeatedly the cheapest fill (used when the exact search gives up); `None` when the
    /// budget expired first.
    fn greedy(&self, rng: &mut Rng) -> Option<Vec<(usize, Fill)>> {
        let n = self.blockers.len();
        let mut s = RefState {
            filled: vec![false; n],
            vacated: vec![false; n],
        };
        let mut order = Vec::new();
        loop {
            if !self.close(&mut s, &mut order) {
                return None;
            }
            let b = Self::buffered(&s);
            let mut cands: Vec<(usize, usize)> = (0..n)
                .filter(|&g| !s.filled[g])
                .map(|g| (b + self.new_vacates(&s, g), g))
                .collect();
            if cands.is_empty() {
                return Some(order);
            }
            cands.shuffle(rng);
            cands.sort_by_key(|&(c, _)| c);
            let g = cands[0].1;
            let fill = self.fill_for(&s, g, |st| self.start_pick(st));
            self.apply(&mut s, g, fill);
            order.push((g, fill));
        }
    }
}

/// Random blocking relations: slot g blocked by a few objects, often its own.
fn random_blockers(rng: &mut Rng, n: usize, max_blockers: usize) -> Vec<Vec<usize>> {
    (0..n)
        .map(|g| {
            let mut b: Vec<usize> = (0..rng.random_range(0..=max_blockers))
                .map(|_| rng.random_range(0..n))
                .collect();
            if rng.random_bool(0.5) {
                b.push(g);
            }
            b.sort_unstable();
            b.dedup();
            b
        })
        .collect()
}

#[test]
fn incremental_search_matches_the_plain_formulation() {
    let budget = Budget::unlimited();
    let mut draw = rng_from_seed(18);
    let mut greedy_runs = 0;
    for case in 0..600u64 {
        let n = draw.random_range(1..=40usize);
        let blockers = random_blockers(&mut draw, n, 2 + (case % 5) as usize);
        // A tiny state cap: the greedy fallback decides; a middling one: the visited
        // states matter before the fallback.
        let cap = [3, 300, 50_000][case as usize % 3];
        let mut fast = Unlabeled::new(blockers.clone(), &budget);
        fast.max_states = cap;
        let reference = Reference {
            blockers,
            budget: &budget,
            max_states: cap,
        };
        let (mut r1, mut r2) = (rng_from_seed(case), rng_from_seed(case));
        let got = fast.search(&mut r1).expect("no time limit");
        let want = reference.search(&mut r2).expect("no time limit");
        assert_eq!(got, want, "case {case}: n = {n}");
        assert_eq!(got.len(), n, "every slot filled once");
        // The generators drew the same numbers.
        assert_eq!(
            r1.random_range(0..u64::MAX),
            r2.random_range(0..u64::MAX),
            "case {case}"
        );
        greedy_runs += usize::from(cap == 3);
    }
    assert!(greedy_runs > 100);
}
