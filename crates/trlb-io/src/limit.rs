//! The rule for a time limit given in seconds, one for every front end: `--time-limit` of
//! the `trlb` commands and `time_limit=` of the Python package and its sweep runner.

use std::time::Duration;

/// Largest accepted time limit, in seconds (about 31.7 years): beyond it a deadline is no
/// longer representable on every platform's clock, and nobody waits that long.
pub const MAX_TIME_LIMIT_S: f64 = 1e9;

/// Smallest accepted time limit, in seconds: one nanosecond, the clock's resolution. A
/// smaller positive number would be a limit of 0 s.
pub const MIN_TIME_LIMIT_S: f64 = 1e-9;

/// Checks a time limit of `secs` seconds given as `name` (`--time-limit`, `time_limit`): a
/// finite number from [`MIN_TIME_LIMIT_S`] to [`MAX_TIME_LIMIT_S`]. The error is the one-line
/// message naming `name` and the value.
pub fn check_time_limit(name: &str, secs: f64) -> Result<Duration, String> {
    if !(secs.is_finite() && secs > 0.0) {
        return Err(format!("{name} must be a positive number of seconds, got {secs}"));
    }
    if secs > MAX_TIME_LIMIT_S {
        return Err(format!(
            "{name} must be at most {MAX_TIME_LIMIT_S:e} seconds (about 31 years), got {secs:e}"
        ));
    }
    if secs < MIN_TIME_LIMIT_S {
        return Err(format!(
            "{name} must be at least {MIN_TIME_LIMIT_S:e} seconds (one nanosecond, the clock's resolution), got {secs:e}"
        ));
    }
    Ok(Duration::from_secs_f64(secs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_outside_the_clock_are_refused_with_the_name_and_value() {
        assert_eq!(
            check_time_limit("time_limit", 1e300).unwrap_err(),
            "time_limit must be at most 1e9 seconds (about 31 years), got 1e300"
        );
        assert_eq!(
            check_time_limit("--time-limit", 1e-300).unwrap_err(),
            "--time-limit must be at least 1e-9 seconds (one nanosecond, the clock's resolution), got 1e-300"
        );
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(
                check_time_limit("t", bad)
                    .unwrap_err()
                    .starts_with("t must be a positive number")
            );
        }
        assert_eq!(check_time_limit("t", 1e-9).unwrap(), Duration::from_nanos(1));
        assert_eq!(
            check_time_limit("t", 1e9).unwrap(),
            Duration::from_secs(1_000_000_000)
        );
    }
}
