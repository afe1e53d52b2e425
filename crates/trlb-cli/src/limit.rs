//! `--time-limit`: parsing, and the deadline of a whole `trlb solve` command.
//!
//! The limit covers the command from the start of the process: reading and validating the
//! instance, planning, checking the plan and writing it. Reading runs on a worker thread so
//! that an input too large to read in time ends the command at the deadline with "time limit
//! hit while reading the instance" (exit 1) instead of a late plan; the planner gets what is
//! left minus a reserve for writing the plan (see [`write_reserve`]).

use std::path::PathBuf;
use std::sync::OnceLock;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use trlb::{Budget, Instance};

use crate::Failure;

/// Largest accepted `--time-limit`, in seconds (the rule of [`trlb_io::limit`]).
pub(crate) const MAX_TIME_LIMIT_S: f64 = trlb_io::limit::MAX_TIME_LIMIT_S;

static START: OnceLock<Instant> = OnceLock::new();

/// Marks the start of the command (call first thing in `main`); the limit counts from here.
pub(crate) fn start_clock() {
    START.get_or_init(Instant::now);
}

fn started() -> Instant {
    *START.get_or_init(Instant::now)
}

/// Checks a `--time-limit` value: a positive number of seconds, from one nanosecond to
/// [`MAX_TIME_LIMIT_S`] ([`trlb_io::limit::check_time_limit`], the rule Python shares).
pub(crate) fn check_secs(secs: f64) -> Result<Duration, Failure> {
    trlb_io::limit::check_time_limit("--time-limit", secs).map_err(crate::bad_input)
}

/// The duration of a `--time-limit` already accepted by [`check_secs`] (saturating, so that
/// it can never panic).
pub(crate) fn duration(secs: f64) -> Duration {
    Duration::try_from_secs_f64(secs.clamp(0.0, MAX_TIME_LIMIT_S)).unwrap_or(Duration::ZERO)
}

/// Time reserved after planning for turning the plan into text and writing it: measured at
/// 40-50 ms for a 20,000-object plan (1.8 MB, synced) on a busy 2-core machine; doubled.
pub(crate) fn write_reserve(objects: usize) -> Duration {
    Duration::from_millis(10) + Duration::from_nanos(4_000 * objects as u64)
}

/// The limits of one `trlb solve` command: its deadline and the work caps of the flags.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Deadline {
    limit: Duration,
    /// What a hit ends: "no plan" for `solve`, "stopped" for the other commands.
    ends: &'static str,
    max_expansions: Option<u64>,
    max_nodes: Option<usize>,
    max_checks: Option<u64>,
    max_states: Option<u64>,
    first_plan: bool,
}

impl Deadline {
    /// `secs` after the start of the process (see [`check_secs`]).
    pub(crate) fn new(secs: f64) -> Result<Self, Failure> {
        Ok(Deadline {
            limit: check_secs(secs)?,
            ends: "no plan",
            max_expansions: None,
            max_nodes: None,
            max_checks: None,
            max_states: None,
            first_plan: false,
        })
    }

    /// With the `--max-expansions` and `--max-tree-nodes` caps.
    pub(crate) fn with_caps(mut self, max_expansions: Option<u64>, max_nodes: Option<usize>) -> Self {
        self.max_expansions = max_expansions;
        self.max_nodes = max_nodes;
        self
    }

    /// With the `--max-checks` cap (narrow-phase collision tests of the whole run).
    pub(crate) fn with_max_checks(mut self, max_checks: Option<u64>) -> Self {
        self.max_checks = max_checks;
        self
    }

    /// With the `--max-states` cap (states of the searches inside local-planner calls).
    pub(crate) fn with_max_states(mut self, max_states: Option<u64>) -> Self {
        self.max_states = max_states;
        self
    }

    /// With `--first-plan`: the anytime planner stops at its first plan.
    pub(crate) fn with_first_plan(mut self, first_plan: bool) -> Self {
        self.first_plan = first_plan;
        self
    }

    fn at(&self) -> Option<Instant> {
        started().checked_add(self.limit)
    }

    fn hit(&self, what: &str) -> Failure {
        Failure {
            code: 1,
            message: format!(
                "{}: time limit hit while {what} ({} s limit, {:.3} s since start)",
                self.ends,
                self.limit.as_secs_f64(),
                started().elapsed().as_secs_f64()
            ),
        }
    }

    /// Loads the instance on a worker thread and waits for it until the deadline at most.
    pub(crate) fn load(&self, instance: &str, shapes: Option<PathBuf>) -> Result<Instance, Failure> {
        let (tx, rx) = mpsc::channel();
        let arg = instance.to_string();
        // Detached: if the deadline passes first, the process ends without waiting for it.
        std::thread::Builder::new()
            .name("load".into())
            .spawn(move || {
                let _ = tx.send(crate::load(&arg, shapes.as_deref()));
            })
            .map_err(|e| Failure {
                code: 3,
                message: format!("cannot start a thread: {e}"),
            })?;
        let wait = self.at().map(|d| d.saturating_duration_since(Instant::now()));
        let got = match wait {
            Some(w) => rx.recv_timeout(w).map_err(|_| ()),
            None => rx.recv().map_err(|_| ()),
        };
        match got {
            Ok(result) => {
                let inst = result?;
                if self.at().is_some_and(|d| Instant::now() >= d) {
                    return Err(self.hit("reading and validating the instance"));
                }
                Ok(inst)
            }
            Err(()) => Err(self.hit("reading and validating the instance")),
        }
    }

    /// The budget of a command's work after reading (`inspect`'s lower bound): until the
    /// deadline, and at most `cap`.
    pub(crate) fn budget_capped(&self, cap: Duration) -> Budget {
        Budget::with_time_limit_from(started(), self.limit.min(started().elapsed() + cap))
    }

    /// The planner's budget: the time left until the deadline, minus the writing reserve,
    /// and the work caps.
    pub(crate) fn budget(&self, inst: &Instance) -> Budget {
        let mut b = Budget::with_time_limit_from(started(), self.limit)
            .reserving(write_reserve(inst.len()))
            .with_cancel(crate::interrupt::token().clone());
        if let Some(cap) = self.max_expansions {
            b = b.with_max_expansions(cap);
        }
        if let Some(cap) = self.max_nodes {
            b = b.with_max_nodes(cap);
        }
        if let Some(cap) = self.max_checks {
            b = b.with_max_checks(cap);
        }
        if let Some(cap) = self.max_states {
            b = b.with_max_states(cap);
        }
        if self.first_plan {
            b = b.with_first_plan_only();
        }
        b
    }
}

/// The `--time-limit` of `convert`, `inspect` and `check`: when given, the instance is read
/// and validated within it (else "stopped: time limit hit while reading and validating the
/// instance", exit 1); without it, reading is bounded by the file size limit and near-linear
/// validation (docs/cli.md).
pub(crate) fn command_deadline(secs: Option<f64>) -> Result<Option<Deadline>, Failure> {
    secs.map(|s| Deadline::new(s).map(|d| Deadline { ends: "stopped", ..d }))
        .transpose()
}

/// Loads the instance within `deadline` when there is one.
pub(crate) fn load_within(
    deadline: Option<&Deadline>,
    instance: &str,
    shapes: Option<PathBuf>,
) -> Result<Instance, Failure> {
    match deadline {
        Some(d) => d.load(instance, shapes),
        None => crate::load(instance, shapes.as_deref()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_bad_limits_are_refused_not_panicking() {
        for s in [1e300, 18446744073709551616.0, MAX_TIME_LIMIT_S * 2.0] {
            let e = check_secs(s).unwrap_err();
            assert_eq!(e.code, 2);
            assert!(e.message.contains("at most 1e9 seconds"), "{}", e.message);
        }
        for s in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(check_secs(s).unwrap_err().code, 2);
        }
        assert_eq!(
            check_secs(MAX_TIME_LIMIT_S).unwrap(),
            Duration::from_secs(1_000_000_000)
        );
        assert_eq!(duration(1e300), Duration::from_secs(1_000_000_000));
        assert_eq!(duration(f64::NAN), Duration::ZERO);
    }
}
