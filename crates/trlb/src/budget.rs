//! The one place that owns every limit of a planning run and the counters behind them:
//! wall-clock time, cancellation, local-planner calls (expansions), nodes kept by a search
//! (memory), narrow-phase collision tests, states of the searches inside a local-planner call
//! (RBM's running-buffer search, PP's unlabeled search) and MCTS iterations.
//!
//! The library reads the clock only through a [`Budget`], so a caller (or a test) decides what
//! time means; a budget without a deadline never expires on time. A [`CancelToken`] given
//! with [`Budget::with_cancel`] stops a run from another thread (a signal handler, a
//! binding polling for Ctrl-C): it is checked wherever the time is.
//!
//! The work done is counted on a meter that every budget derived from the run's shares
//! (searches count expansions, nodes and iterations on it, the run's scene its collision
//! tests, the primitive-plan and PP searches their states), so the run's totals are the sum of its parts by construction. Every search asks
//! [`Budget::check`], one call, and stops on the [`Limit`] it names. Phases and attempts of a
//! run are derived budgets: [`Budget::share`] (the lower bound's share of the time),
//! [`Budget::child`] (caps counted from now, never beyond the parent's: `auto`'s attempts,
//! `budget.child().with_max_checks(n)`), [`Budget::with_max_expansions`] (the tree phase
//! before the `+fallback` search): the same deadline, never a fixed slice of wall time.

use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Nodes a search may hold in all, counted in poses (a pose is 24 bytes: about 480 MB),
/// whatever [`Budget::max_nodes`] says: a tree node keeps a whole arrangement.
pub(crate) const TREE_POSE_BUDGET: usize = 20_000_000;

/// The node cap when none is given.
pub(crate) const DEFAULT_MAX_NODES: usize = 2_000_000;

/// Time and work limits of one planning call, and the meter they are counted on.
///
/// ```
/// use std::time::Duration;
/// use trlb::{Budget, CancelToken, Limit};
/// let b = Budget::with_time_limit(Duration::from_secs(60)).with_max_expansions(3);
/// assert!(!b.expired());
/// assert_eq!(b.check(10), None);
/// let cancel = CancelToken::new();
/// let b = b.with_cancel(cancel.clone());
/// cancel.cancel();
/// assert_eq!(b.check(10), Some(Limit::Cancelled));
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
    /// Maximum number of narrow-phase collision tests (a deterministic measure of effort:
    /// `auto` gives each attempt one, beside its expansions); `None` for no cap.
    pub max_checks: Option<u64>,
    /// Maximum number of states of the searches inside a local-planner call: those RBM's
    /// running-buffer search stores and those PP's unlabeled search explores (the work one
    /// call may spend without a collision test; `auto` gives each attempt a cap); `None` for
    /// no cap. A search that reaches it stops as it does at the deadline.
    pub max_states: Option<u64>,
    /// Stop at the first plan: the anytime planner (`auto`) skips its improvement phase.
    pub first_plan: bool,
    cancel: Option<CancelToken>,
    meter: Meter,
    /// The meter's reading when this budget was made: its caps count from there.
    origin: Work,
    /// Polled `expired()` calls; the clock is read only every [`Budget::POLL`] calls.
    polls: Cell<u32>,
    hit: Cell<bool>,
}

/// A flag that stops every run whose budget carries it ([`Budget::with_cancel`]), set from
/// any thread (or a signal handler: [`CancelToken::flag`] is the bare flag).
///
/// A cancelled run ends with [`Limit::Cancelled`] (status `cancelled`) within one poll of
/// the clock; the flag stays set.
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A token not yet cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Cancels every run that carries this token.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// True once [`CancelToken::cancel`] was called (or the flag set).
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// The flag itself, for code that sets an `AtomicBool` (a signal handler).
    pub fn flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.0)
    }
}

impl From<Arc<AtomicBool>> for CancelToken {
    fn from(flag: Arc<AtomicBool>) -> Self {
        CancelToken(flag)
    }
}

/// The counters of one run, shared by every budget derived from the run's and by its scene.
/// Atomic only so that a [`Budget`] can be sent to another thread; one thread counts.
#[derive(Debug, Clone, Default)]
pub(crate) struct Meter(Arc<Counters>);

#[derive(Debug, Default)]
struct Counters {
    expansions: AtomicU64,
    iterations: AtomicU64,
    checks: AtomicU64,
    states: AtomicU64,
    nodes: AtomicUsize,
    peak_nodes: AtomicUsize,
}

impl Meter {
    /// One local-planner call.
    pub(crate) fn expansion(&self) {
        self.0.expansions.fetch_add(1, Ordering::Relaxed);
    }

    /// One MCTS iteration.
    pub(crate) fn iteration(&self) {
        self.0.iterations.fetch_add(1, Ordering::Relaxed);
    }

    /// `k` narrow-phase collision tests.
    pub(crate) fn checks(&self, k: u64) {
        self.0.checks.fetch_add(k, Ordering::Relaxed);
    }

    /// `k` states of a search inside a local-planner call (RBM's, PP's unlabeled search).
    pub(crate) fn states(&self, k: u64) {
        self.0.states.fetch_add(k, Ordering::Relaxed);
    }

    /// The nodes a search holds now (0 once its trees are gone).
    pub(crate) fn set_nodes(&self, n: usize) {
        self.0.nodes.store(n, Ordering::Relaxed);
        self.0.peak_nodes.fetch_max(n, Ordering::Relaxed);
    }

    /// The most nodes held at once so far (`Stats::tree_nodes`).
    pub(crate) fn peak_nodes(&self) -> usize {
        self.0.peak_nodes.load(Ordering::Relaxed)
    }

    /// Everything counted so far (nodes: held now).
    pub(crate) fn read(&self) -> Work {
        let c = &self.0;
        Work {
            expansions: c.expansions.load(Ordering::Relaxed),
            nodes: c.nodes.load(Ordering::Relaxed),
            iterations: c.iterations.load(Ordering::Relaxed),
            checks: c.checks.load(Ordering::Relaxed),
            states: c.states.load(Ordering::Relaxed),
        }
    }
}

/// Work done, as a [`Budget`] counts it ([`Budget::spent`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Work {
    /// Local-planner calls (see [`Budget::max_expansions`]).
    pub expansions: u64,
    /// Nodes held now.
    pub nodes: usize,
    /// MCTS iterations.
    pub iterations: u64,
    /// Narrow-phase collision tests.
    pub checks: u64,
    /// States of the searches inside local-planner calls (see [`Budget::max_states`]).
    pub states: u64,
}

impl Work {
    /// The work done since `earlier` (nodes: those held now).
    pub fn since(&self, earlier: &Work) -> Work {
        Work {
            expansions: self.expansions - earlier.expansions.min(self.expansions),
            nodes: self.nodes,
            iterations: self.iterations - earlier.iterations.min(self.iterations),
            checks: self.checks - earlier.checks.min(self.checks),
            states: self.states - earlier.states.min(self.states),
        }
    }
}

/// Which limit a search reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Limit {
    /// The budget's [`CancelToken`] was cancelled.
    Cancelled,
    /// The deadline passed.
    Time,
    /// [`Budget::max_expansions`] was reached.
    Expansions,
    /// The node cap in force was reached.
    Nodes,
    /// [`Budget::max_iterations`] was reached.
    Iterations,
    /// [`Budget::max_checks`] was reached.
    Checks,
    /// [`Budget::max_states`] was reached.
    States,
}

/// The cap `cap` less what was already `spent` of it.
fn left(cap: Option<u64>, spent: u64) -> Option<u64> {
    cap.map(|c| c - spent.min(c))
}

/// `cap` lowered to `to` (a derived budget never gets more than its parent).
fn lower(cap: Option<u64>, to: u64) -> Option<u64> {
    Some(cap.map_or(to, |c| c.min(to)))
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
            max_checks: None,
            max_states: None,
            first_plan: false,
            cancel: None,
            meter: Meter::default(),
            origin: Work::default(),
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
            ..Self::unlimited()
        }
    }

    /// Sets the expansion cap; a cap already set stays when it is lower (a phase of a run
    /// never gets more than the run).
    pub fn with_max_expansions(mut self, cap: u64) -> Self {
        self.max_expansions = lower(self.max_expansions, cap);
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
        self.max_iterations = lower(self.max_iterations, cap);
        self
    }

    /// Sets the collision-test cap; a lower cap already set stays.
    pub fn with_max_checks(mut self, cap: u64) -> Self {
        self.max_checks = lower(self.max_checks, cap);
        self
    }

    /// Sets the cap on states of the searches inside local-planner calls
    /// ([`Budget::max_states`]); a lower cap already set stays.
    ///
    /// ```
    /// let b = trlb::Budget::unlimited().with_max_states(100).with_max_states(500);
    /// assert_eq!(b.max_states, Some(100));
    /// ```
    pub fn with_max_states(mut self, cap: u64) -> Self {
        self.max_states = lower(self.max_states, cap);
        self
    }

    /// Asks the anytime planner for its first plan only (`trlb solve --first-plan`).
    pub fn with_first_plan_only(mut self) -> Self {
        self.first_plan = true;
        self
    }

    /// Stops the run once `token` is cancelled ([`Limit::Cancelled`]), checked wherever the
    /// time is (every [`Budget::POLL`] cheap polls at most).
    pub fn with_cancel(mut self, token: CancelToken) -> Self {
        self.cancel = Some(token);
        self
    }

    /// True once the budget's [`CancelToken`] was cancelled.
    pub fn cancelled(&self) -> bool {
        self.cancel.as_ref().is_some_and(CancelToken::is_cancelled)
    }

    /// A budget for a part of the run (an attempt, a phase): the same deadline, cancel token
    /// and meter, its caps counted from now and at most what is left of this budget's, so
    /// that the work of every part adds up on the one meter and no part outspends the whole.
    ///
    /// ```
    /// let run = trlb::Budget::unlimited().with_max_expansions(10);
    /// let attempt = run.child().with_max_expansions(50).with_max_checks(4096);
    /// assert_eq!((attempt.max_expansions, attempt.max_checks), (Some(10), Some(4096)));
    /// ```
    pub fn child(&self) -> Budget {
        let spent = self.spent();
        Budget {
            max_expansions: left(self.max_expansions, spent.expansions),
            max_iterations: left(self.max_iterations, spent.iterations),
            max_checks: left(self.max_checks, spent.checks),
            max_states: left(self.max_states, spent.states),
            origin: self.meter.read(),
            polls: Cell::new(0),
            ..self.clone()
        }
    }

    /// The same limits counted on `meter` from its present reading: the budget of a run
    /// whose scene counts on `meter` (a fresh one per run, so a caller's budget may serve
    /// several runs, each with its caps in full).
    pub(crate) fn metered(&self, meter: &Meter) -> Budget {
        Budget {
            meter: meter.clone(),
            origin: meter.read(),
            polls: Cell::new(0),
            ..self.clone()
        }
    }

    /// The meter this budget counts on.
    pub(crate) fn meter(&self) -> &Meter {
        &self.meter
    }

    /// The work counted since this budget was made (nodes: those held now).
    pub fn spent(&self) -> Work {
        self.meter.read().since(&self.origin)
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

    /// The one check every search makes between steps: the first limit the work counted so
    /// far reaches on an instance of `objects` objects (cancellation and time first; the
    /// clock is read), or `None`.
    pub fn check(&self, objects: usize) -> Option<Limit> {
        self.check_work(&self.spent(), objects)
    }

    /// [`Budget::check`] of a given amount of `work`.
    pub(crate) fn check_work(&self, work: &Work, objects: usize) -> Option<Limit> {
        let reached = |cap: Option<u64>, n: u64| cap.is_some_and(|cap| n >= cap);
        if self.expired_precise() {
            Some(self.expiry())
        } else if reached(self.max_expansions, work.expansions) {
            Some(Limit::Expansions)
        } else if work.nodes >= self.node_cap(objects) {
            Some(Limit::Nodes)
        } else if reached(self.max_iterations, work.iterations) {
            Some(Limit::Iterations)
        } else if reached(self.max_checks, work.checks) {
            Some(Limit::Checks)
        } else if reached(self.max_states, work.states) {
            Some(Limit::States)
        } else {
            None
        }
    }

    /// The limits a step may reach midway (cancellation, time, collision tests, states), for
    /// loops inside one local-planner call such as buffer allocation.
    pub(crate) fn midway(&self) -> Option<Limit> {
        if self.expired_precise() {
            return Some(self.expiry());
        }
        if self.max_checks.is_none() && self.max_states.is_none() {
            return None;
        }
        let spent = self.spent();
        let reached = |cap: Option<u64>, n: u64| cap.is_some_and(|cap| n >= cap);
        if reached(self.max_checks, spent.checks) {
            Some(Limit::Checks)
        } else if reached(self.max_states, spent.states) {
            Some(Limit::States)
        } else {
            None
        }
    }

    /// Counts `k` states of a search inside a local-planner call on the meter and says
    /// whether that search must stop now: the deadline passed or the run was cancelled (the
    /// cheap poll of [`Budget::expired`]), or [`Budget::max_states`] is reached. Under a
    /// budget without a state cap the answer is that of `expired()`, so the searches of a
    /// run without caps make the same choices as before they were counted.
    pub(crate) fn states(&self, k: u64) -> bool {
        self.meter.states(k);
        self.expired() || self.states_reached()
    }

    /// True once the states counted since this budget was made reach [`Budget::max_states`]
    /// (never without that cap).
    pub(crate) fn states_reached(&self) -> bool {
        self.max_states.is_some_and(|cap| {
            self.meter
                .0
                .states
                .load(Ordering::Relaxed)
                .saturating_sub(self.origin.states)
                >= cap
        })
    }

    /// Why an expired budget expired: [`Limit::Cancelled`] when its token was cancelled,
    /// [`Limit::Time`] otherwise.
    pub fn expiry(&self) -> Limit {
        if self.cancelled() {
            Limit::Cancelled
        } else {
            Limit::Time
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
            deadline: self
                .deadline
                .map(|d| d.checked_sub(reserve).unwrap_or(self.started).max(self.started)),
            polls: Cell::new(0),
            ..self.clone()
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

    /// True once the deadline has passed or the run was cancelled ([`Budget::expiry`] says
    /// which); cheap enough for inner loops (reads the clock and the cancel flag every 64
    /// calls) and sticky once true.
    pub fn expired(&self) -> bool {
        if self.hit.get() {
            return true;
        }
        if self.deadline.is_none() && self.cancel.is_none() {
            return false;
        }
        let p = self.polls.get().wrapping_add(1);
        self.polls.set(p);
        if !p.is_multiple_of(Self::POLL) {
            return false;
        }
        self.expired_now()
    }

    /// Like [`Budget::expired`] but always reads the clock and the flag (for outer loops).
    pub fn expired_precise(&self) -> bool {
        self.hit.get() || self.expired_now()
    }

    fn expired_now(&self) -> bool {
        let over = self.cancelled() || self.deadline.is_some_and(|d| Instant::now() >= d);
        if over {
            self.hit.set(true);
        }
        over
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
            checks: 0,
            states: 0,
        }
    }

    #[test]
    fn check_names_time_then_expansions_then_nodes_then_iterations() {
        let caps = |b: Budget| b.with_max_expansions(5).with_max_nodes(7).with_max_iterations(3);
        let all = work(5, 7, 3);
        // Every limit reached at once: the order decides.
        let expired = caps(Budget::with_time_limit(Duration::ZERO));
        assert_eq!(expired.check_work(&all, 1), Some(Limit::Time));
        // Time beats everything even with no work done.
        assert_eq!(expired.check_work(&Work::default(), 1), Some(Limit::Time));
        let b = caps(Budget::unlimited());
        assert_eq!(b.check_work(&all, 1), Some(Limit::Expansions));
        assert_eq!(b.check_work(&work(4, 7, 3), 1), Some(Limit::Nodes));
        assert_eq!(b.check_work(&work(4, 6, 3), 1), Some(Limit::Iterations));
        assert_eq!(b.check_work(&work(4, 6, 2), 1), None);
        // Caps are reached at equality, not one past it.
        assert_eq!(b.check_work(&work(5, 0, 0), 1), Some(Limit::Expansions));
        assert_eq!(b.check_work(&work(0, 7, 0), 1), Some(Limit::Nodes));
        assert_eq!(b.check_work(&work(0, 0, 3), 1), Some(Limit::Iterations));
    }

    #[test]
    fn unlimited_budget_stops_only_on_the_memory_caps() {
        let b = Budget::unlimited();
        assert_eq!(b.check_work(&work(u64::MAX, 0, u64::MAX), 10), None);
        assert_eq!(b.check_work(&work(0, DEFAULT_MAX_NODES - 1, 0), 10), None);
        assert_eq!(
            b.check_work(&work(0, DEFAULT_MAX_NODES, 0), 10),
            Some(Limit::Nodes)
        );
        // The pose budget caps large instances below the default node cap.
        let n = 1000;
        assert_eq!(
            b.check_work(&work(0, TREE_POSE_BUDGET / n, 0), n),
            Some(Limit::Nodes)
        );
        assert_eq!(b.check_work(&work(0, TREE_POSE_BUDGET / n - 1, 0), n), None);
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

    #[test]
    fn a_child_counts_from_now_on_the_shared_meter_within_the_parent() {
        let run = Budget::unlimited().with_max_expansions(5).with_max_checks(100);
        run.meter().expansion();
        run.meter().expansion();
        run.meter().checks(30);
        let attempt = run.child().with_max_checks(50);
        // What is left of the run's caps, lowered by the attempt's own.
        assert_eq!((attempt.max_expansions, attempt.max_checks), (Some(3), Some(50)));
        assert_eq!(attempt.spent(), Work::default());
        attempt.meter().checks(50);
        assert_eq!(attempt.check(1), Some(Limit::Checks));
        // The attempt's work is the run's: it adds up by construction.
        assert_eq!(run.spent().checks, 80);
        assert_eq!(run.check(1), None);
        attempt.meter().checks(20);
        assert_eq!(run.check(1), Some(Limit::Checks));
        // A collision-test cap hit is its own limit, after the others.
        assert_eq!(run.check_work(&work(5, 0, 0), 1), Some(Limit::Expansions));
    }

    #[test]
    fn a_cancelled_token_stops_every_budget_that_carries_it() {
        let token = CancelToken::new();
        let b = Budget::unlimited().with_cancel(token.clone());
        let derived = [b.child(), b.share(0.5), b.reserving(Duration::from_secs(1))];
        assert_eq!(b.check(1), None);
        assert!(!b.expired());
        token.cancel();
        assert_eq!(b.check(1), Some(Limit::Cancelled));
        for d in &derived {
            assert_eq!(d.check(1), Some(Limit::Cancelled));
            // The cheap poll sees it within one round of polls, without a deadline.
            assert!((0..Budget::POLL).any(|_| d.expired()));
            assert_eq!(d.expiry(), Limit::Cancelled);
        }
        // A deadline passing without a cancellation reads as time.
        let gone = Budget::with_time_limit(Duration::ZERO).with_cancel(CancelToken::new());
        assert_eq!(gone.check(1), Some(Limit::Time));
        // The bare flag (for signal handlers) is the token's.
        let flag = Arc::new(AtomicBool::new(false));
        let b = Budget::unlimited().with_cancel(CancelToken::from(Arc::clone(&flag)));
        flag.store(true, Ordering::Relaxed);
        assert!(b.expired_precise());
    }

    #[test]
    fn metered_budgets_count_from_the_meters_reading_and_keep_the_peak_of_nodes() {
        let meter = Meter::default();
        meter.checks(7);
        meter.set_nodes(9);
        meter.set_nodes(0);
        let b = Budget::unlimited().with_max_checks(3).metered(&meter);
        assert_eq!(b.spent().checks, 0);
        assert_eq!(b.check(1), None);
        meter.checks(3);
        assert_eq!(b.midway(), Some(Limit::Checks));
        assert_eq!(meter.peak_nodes(), 9);
        assert_eq!(meter.read().nodes, 0);
    }
}
