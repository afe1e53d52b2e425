//! The one place that owns every limit of a planning run: wall-clock time, local-planner
//! calls (expansions), nodes kept by a search (memory) and MCTS iterations.
//!
//! The library reads the clock only through a [`Budget`], so a caller (or a test) decides what
//! time means; a budget without a deadline never expires on time. Every search asks
//! [`Budget::check`] with the [`Work`] done so far, one call, and stops on the [`Limit`] it
//! names. Phases of a run (the lower bound's share, the tree phase before the `+fallback`
//! search) are budgets derived from the run's one ([`Budget::share`],
//! [`Budget::with_max_expansions`]): the same deadline, never a fixed slice of wall time.

use std::cell::Cell;
use std::time::{Duration, Instant};

/// Nodes a search may hold in all, counted in poses (a pose is 24 bytes: about 480 MB),
/// whatever [`Budget::max_nodes`] says: a tree node keeps a whole arrangement.
pub(crate) const TREE_POSE_BUDGET: usize = 20_000_000;

/// The node cap when none is given.
pub(crate) const DEFAULT_MAX_NODES: usize = 2_000_000;

/// Time and work limits of one planning call.
///
/// ```
/// use std::time::Duration;
/// use trlb::{Limit, Work};
/// let b = trlb::Budget::with_time_limit(Duration::from_secs(60)).with_max_expansions(3);
/// assert!(!b.expired());
/// assert_eq!(b.check(&Work { expansions: 2, ..Work::default() }, 10), None);
/// assert_eq!(b.check(&Work { expansions: 3, ..Work::default() }, 10), Some(Limit::Expansions));
/// ```
#[derive(Debug, Clone)]
pub struct Budget {
    started: Instant,
    deadline: Option<Instant>,
    /// Maximum number of local-planner calls: tree expansions, one-shot attempts, states
    /// expanded by the `+fallback` search, baseline expansions; `None` for no cap.
    pub max_expansions: Option<u64>,
    /// Maximum number of nodes a search keeps (tree nodes, fallback states); `None` for
    /// 2,000,000. The cap in force is also at most `20,000,000 / n` for n objects (a node
    /// keeps a whole arrangement; [`Budget::node_cap`]).
    pub max_nodes: Option<usize>,
    /// Maximum number of MCTS iterations; `None` for no cap.
    pub max_iterations: Option<u64>,
    /// Stop at the first plan: the anytime planner (`auto`) skips its improvement phase.
    pub first_plan: bool,
    /// Polled `expired()` calls; the clock is read only every [`Budget::POLL`] calls.
    polls: Cell<u32>,
    hit: Cell<bool>,
}

/// The work a search has done so far, as [`Budget::check`] counts it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Work {
    /// Local-planner calls (see [`Budget::max_expansions`]).
    pub expansions: u64,
    /// Nodes held now.
    pub nodes: usize,
    /// MCTS iterations.
    pub iterations: u64,
}

/// Which limit a search reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Limit {
    /// The deadline passed.
    Time,
    /// [`Budget::max_expansions`] was reached.
    Expansions,
    /// The node cap in force was reached.
    Nodes,
    /// [`Budget::max_iterations`] was reached.
    Iterations,
}

impl Budget {
    /// How many `expired()` calls share one clock read (hot loops poll often).
    pub(crate) const POLL: u32 = 64;

    /// A budget without any limit.
    pub fn unlimited() -> Self {
        Budget {
            started: Instant::now(),
            deadline: None,
            max_expansions: None,
            max_nodes: None,
            max_iterations: None,
            first_plan: false,
            polls: Cell::new(0),
            hit: Cell::new(false),
        }
    }

    /// A budget that expires `limit` after now.
    pub fn with_time_limit(limit: Duration) -> Self {
        Self::with_time_limit_from(Instant::now(), limit)
    }

    /// A budget that expires `secs` seconds after now, never panicking: a limit too large for
    /// a `Duration` or the clock (`1e300`, infinity) means no deadline, zero, a negative number
    /// or NaN an expired budget. For callers that take seconds from users (bindings).
    ///
    /// ```
    /// let b = trlb::Budget::with_time_limit_secs(1e300);
    /// assert!(b.deadline().is_none());
    /// assert!(trlb::Budget::with_time_limit_secs(f64::NAN).expired_precise());
    /// assert!(!trlb::Budget::with_time_limit_secs(60.0).expired_precise());
    /// ```
    pub fn with_time_limit_secs(secs: f64) -> Self {
        if secs.is_nan() || secs <= 0.0 {
            return Self::with_time_limit(Duration::ZERO);
        }
        match Duration::try_from_secs_f64(secs) {
            Ok(limit) => Self::with_time_limit(limit),
            Err(_) => Self::unlimited(),
        }
    }

    /// A budget that expires `limit` after `started` (an instant in the past, e.g. when the
    /// process started, so that the limit also covers the work done before planning).
    /// `elapsed()` counts from `started`. A limit too long for the clock means no deadline.
    ///
    /// ```
    /// use std::time::{Duration, Instant};
    /// let t0 = Instant::now() - Duration::from_millis(30);
    /// let b = trlb::Budget::with_time_limit_from(t0, Duration::from_millis(20));
    /// assert!(b.expired_precise());
    /// assert!(b.elapsed() >= Duration::from_millis(30));
    /// ```
    pub fn with_time_limit_from(started: Instant, limit: Duration) -> Self {
        Budget {
            started,
            deadline: started.checked_add(limit),
            max_expansions: None,
            max_nodes: None,
            max_iterations: None,
            first_plan: false,
            polls: Cell::new(0),
            hit: Cell::new(false),
        }
    }

    /// Sets the expansion cap; a cap already set stays when it is lower (a phase of a run
    /// never gets more than the run).
    pub fn with_max_expansions(mut self, cap: u64) -> Self {
        self.max_expansions = Some(self.max_expansions.map_or(cap, |c| c.min(cap)));
        self
    }

    /// Sets the node cap (at least 1); a lower cap already set stays.
    pub fn with_max_nodes(mut self, cap: usize) -> Self {
        let cap = cap.max(1);
        self.max_nodes = Some(self.max_nodes.map_or(cap, |c| c.min(cap)));
        self
    }

    /// Sets the MCTS iteration cap; a lower cap already set stays.
    pub fn with_max_iterations(mut self, cap: u64) -> Self {
        self.max_iterations = Some(self.max_iterations.map_or(cap, |c| c.min(cap)));
        self
    }

    /// Asks the anytime planner for its first plan only (`trlb solve --first-plan`).
    pub fn with_first_plan_only(mut self) -> Self {
        self.first_plan = true;
        self
    }

    /// The node cap in force for an instance of `objects` objects:
    /// `min(max_nodes or DEFAULT_MAX_NODES, TREE_POSE_BUDGET / objects)`, at least 1.
    ///
    /// ```
    /// let b = trlb::Budget::unlimited();
    /// assert_eq!(b.node_cap(5), 2_000_000);
    /// assert_eq!(b.node_cap(100), 200_000);
    /// assert_eq!(b.node_cap(20_000), 1_000);
    /// assert_eq!(b.with_max_nodes(40).node_cap(5), 40);
    /// ```
    pub fn node_cap(&self, objects: usize) -> usize {
        self.max_nodes
            .unwrap_or(DEFAULT_MAX_NODES)
            .min(TREE_POSE_BUDGET / objects.max(1))
            .max(1)
    }

    /// The one check every search makes between steps: the first limit reached by `work` on an
    /// instance of `objects` objects (time first; the clock is read), or `None`.
    pub fn check(&self, work: &Work, objects: usize) -> Option<Limit> {
        if self.expired_precise() {
            Some(Limit::Time)
        } else if self.max_expansions.is_some_and(|cap| work.expansions >= cap) {
            Some(Limit::Expansions)
        } else if work.nodes >= self.node_cap(objects) {
            Some(Limit::Nodes)
        } else if self.max_iterations.is_some_and(|cap| work.iterations >= cap) {
            Some(Limit::Iterations)
        } else {
            None
        }
    }

    /// A budget for a part of the run that may take at most `fraction` of the time left (the
    /// whole of it without a deadline), with the same work caps. For a step whose exact answer
    /// is optional, such as the lower bound: under a budget without a deadline it is bounded
    /// by its own deterministic effort cap only, so its result does not depend on the
    /// machine's speed.
    ///
    /// ```
    /// use std::time::Duration;
    /// let b = trlb::Budget::with_time_limit(Duration::from_secs(8));
    /// assert!(b.share(0.125).remaining().unwrap() <= Duration::from_secs(1));
    /// assert!(trlb::Budget::unlimited().share(0.125).deadline().is_none());
    /// ```
    pub fn share(&self, fraction: f64) -> Budget {
        let now = Instant::now();
        let mut b = self.clone();
        b.polls = Cell::new(0);
        b.deadline = self
            .deadline
            .map(|d| now + d.saturating_duration_since(now).mul_f64(fraction.clamp(0.0, 1.0)));
        b
    }

    /// The deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// The same limits with the deadline moved `reserve` earlier (never before the start):
    /// for a caller that needs `reserve` after planning, e.g. to write the plan.
    ///
    /// ```
    /// use std::time::Duration;
    /// let b = trlb::Budget::with_time_limit(Duration::from_secs(60));
    /// let r = b.reserving(Duration::from_secs(50));
    /// assert!(r.remaining().unwrap() <= Duration::from_secs(10));
    /// assert!(b.reserving(Duration::from_secs(3600)).expired_precise());
    /// assert!(trlb::Budget::unlimited().reserving(Duration::from_secs(1)).deadline().is_none());
    /// ```
    pub fn reserving(&self, reserve: Duration) -> Budget {
        Budget {
            started: self.started,
            deadline: self
                .deadline
                .map(|d| d.checked_sub(reserve).unwrap_or(self.started).max(self.started)),
            max_expansions: self.max_expansions,
            max_nodes: self.max_nodes,
            max_iterations: self.max_iterations,
            first_plan: self.first_plan,
            polls: Cell::new(0),
            hit: Cell::new(self.hit.get()),
        }
    }

    /// Time left before the deadline (`None` without a deadline).
    pub fn remaining(&self) -> Option<Duration> {
        self.deadline.map(|d| d.saturating_duration_since(Instant::now()))
    }

    /// Time since the budget was created.
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// True once the deadline has passed; cheap enough for inner loops (reads the clock every
    /// 64 calls) and sticky once true.
    pub fn expired(&self) -> bool {
        if self.hit.get() {
            return true;
        }
        let Some(deadline) = self.deadline else {
            return false;
        };
        let p = self.polls.get().wrapping_add(1);
        self.polls.set(p);
        if !p.is_multiple_of(Self::POLL) {
            return false;
        }
        self.expired_now(deadline)
    }

    /// Like [`Budget::expired`] but always reads the clock (for outer loops).
    pub fn expired_precise(&self) -> bool {
        if self.hit.get() {
            return true;
        }
        match self.deadline {
            Some(d) => self.expired_now(d),
            None => false,
        }
    }

    fn expired_now(&self, deadline: Instant) -> bool {
        if Instant::now() >= deadline {
            self.hit.set(true);
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn work(expansions: u64, nodes: usize, iterations: u64) -> Work {
        Work {
            expansions,
            nodes,
            iterations,
        }
    }

    #[test]
    fn check_names_time_then_expansions_then_nodes_then_iterations() {
        let caps = |b: Budget| b.with_max_expansions(5).with_max_nodes(7).with_max_iterations(3);
        let all = work(5, 7, 3);
        // Every limit reached at once: the order decides.
        let expired = caps(Budget::with_time_limit(Duration::ZERO));
        assert_eq!(expired.check(&all, 1), Some(Limit::Time));
        // Time beats everything even with no work done.
        assert_eq!(expired.check(&Work::default(), 1), Some(Limit::Time));
        let b = caps(Budget::unlimited());
        assert_eq!(b.check(&all, 1), Some(Limit::Expansions));
        assert_eq!(b.check(&work(4, 7, 3), 1), Some(Limit::Nodes));
        assert_eq!(b.check(&work(4, 6, 3), 1), Some(Limit::Iterations));
        assert_eq!(b.check(&work(4, 6, 2), 1), None);
        // Caps are reached at equality, not one past it.
        assert_eq!(b.check(&work(5, 0, 0), 1), Some(Limit::Expansions));
        assert_eq!(b.check(&work(0, 7, 0), 1), Some(Limit::Nodes));
        assert_eq!(b.check(&work(0, 0, 3), 1), Some(Limit::Iterations));
    }

    #[test]
    fn unlimited_budget_stops_only_on_the_memory_caps() {
        let b = Budget::unlimited();
        assert_eq!(b.check(&work(u64::MAX, 0, u64::MAX), 10), None);
        assert_eq!(b.check(&work(0, DEFAULT_MAX_NODES - 1, 0), 10), None);
        assert_eq!(b.check(&work(0, DEFAULT_MAX_NODES, 0), 10), Some(Limit::Nodes));
        // The pose budget caps large instances below the default node cap.
        let n = 1000;
        assert_eq!(b.check(&work(0, TREE_POSE_BUDGET / n, 0), n), Some(Limit::Nodes));
        assert_eq!(b.check(&work(0, TREE_POSE_BUDGET / n - 1, 0), n), None);
        // Even an explicit larger node cap does not lift the pose budget.
        let big = Budget::unlimited().with_max_nodes(usize::MAX);
        assert_eq!(big.node_cap(n), TREE_POSE_BUDGET / n);
        // A zero node cap is read as one (a search always holds its root).
        assert_eq!(Budget::unlimited().with_max_nodes(0).node_cap(3), 1);
    }

    #[test]
    fn with_max_keeps_the_lower_cap_in_either_order() {
        let b = Budget::unlimited().with_max_expansions(5).with_max_expansions(10);
        assert_eq!(b.max_expansions, Some(5));
        let b = Budget::unlimited().with_max_expansions(10).with_max_expansions(5);
        assert_eq!(b.max_expansions, Some(5));
        let b = Budget::unlimited().with_max_nodes(4).with_max_nodes(9);
        assert_eq!(b.max_nodes, Some(4));
        let b = Budget::unlimited().with_max_nodes(9).with_max_nodes(4);
        assert_eq!(b.max_nodes, Some(4));
        let b = Budget::unlimited().with_max_iterations(2).with_max_iterations(8);
        assert_eq!(b.max_iterations, Some(2));
        let b = Budget::unlimited().with_max_iterations(8).with_max_iterations(2);
        assert_eq!(b.max_iterations, Some(2));
    }

    #[test]
    fn share_and_reserving_keep_every_cap_and_never_extend_the_deadline() {
        let b = Budget::with_time_limit(Duration::from_secs(100))
            .with_max_expansions(5)
            .with_max_nodes(6)
            .with_max_iterations(7);
        for derived in [b.share(0.5), b.share(2.0), b.reserving(Duration::from_secs(10))] {
            assert_eq!(derived.max_expansions, Some(5));
            assert_eq!(derived.max_nodes, Some(6));
            assert_eq!(derived.max_iterations, Some(7));
            assert!(derived.deadline().unwrap() <= b.deadline().unwrap());
            // A phase asking for more gets the run's cap, never more.
            assert_eq!(derived.clone().with_max_expansions(50).max_expansions, Some(5));
        }
        // A share of an expired budget is expired; a negative fraction is an empty share.
        let gone = Budget::with_time_limit(Duration::ZERO);
        assert!(gone.share(1.0).expired_precise());
        assert!(b.share(-1.0).expired_precise());
        // A fraction above one is the whole of the time left, not more.
        assert!(b.share(5.0).remaining().unwrap() <= Duration::from_secs(100));
    }

    #[test]
    fn expiry_is_sticky_and_polled() {
        let t0 = Instant::now() - Duration::from_secs(1);
        let b = Budget::with_time_limit_from(t0, Duration::from_millis(10));
        // The cheap check reads the clock only every POLL calls.
        let polls = (0..Budget::POLL).filter(|_| b.expired()).count();
        assert_eq!(polls, 1);
        // Once seen, expiry stays without reading the clock again.
        assert!(b.expired());
        assert!(b.reserving(Duration::ZERO).expired());
        assert!(!Budget::unlimited().expired() && !Budget::unlimited().expired_precise());
    }
}
