//! Limits passed into every search: a wall-clock deadline and an expansion cap.
//!
//! The library reads the clock only through a [`Budget`], so a caller (or a test) decides what
//! time means; a budget without a deadline never expires on time.

use std::cell::Cell;
use std::time::{Duration, Instant};

/// Time and work limits of one planning call.
///
/// ```
/// use std::time::Duration;
/// let b = trlb::Budget::with_time_limit(Duration::from_millis(10));
/// assert!(!b.expired());
/// ```
#[derive(Debug, Clone)]
pub struct Budget {
    started: Instant,
    deadline: Option<Instant>,
    /// Maximum number of search-tree expansions (or one-shot attempts); `None` for no cap.
    pub max_expansions: Option<u64>,
    /// Polled `expired()` calls; the clock is read only every [`Budget::POLL`] calls.
    polls: Cell<u32>,
    hit: Cell<bool>,
}

impl Budget {
    /// How many `expired()` calls share one clock read (hot loops poll often).
    pub const POLL: u32 = 64;

    /// A budget without any limit.
    pub fn unlimited() -> Self {
        Budget {
            started: Instant::now(),
            deadline: None,
            max_expansions: None,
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
            polls: Cell::new(0),
            hit: Cell::new(false),
        }
    }

    /// Sets the expansion cap.
    pub fn with_max_expansions(mut self, cap: u64) -> Self {
        self.max_expansions = Some(cap);
        self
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
    /// [`Budget::POLL`] calls) and sticky once true.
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

    /// True when `expansions` has reached the expansion cap.
    pub fn expansions_exhausted(&self, expansions: u64) -> bool {
        self.max_expansions.is_some_and(|cap| expansions >= cap)
    }
}
