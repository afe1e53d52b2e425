//! How figures are written for people: durations, lengths with their unit, the certificate,
//! and the one-line headline of a plan. The one formatter of these for `trlb solve`'s report
//! line, `trlb inspect`, `trlb check` and the HTML player's panel (which gets the strings in
//! its inline data, so the page and the terminal cannot disagree).
//!
//! Numbers are rounded to what they mean: a robot's time to the second (tenths below 10 s,
//! minutes and hours beyond a minute), a length to three significant digits in m, cm, mm or
//! km when the unit is known, to four significant digits (no unit) otherwise, a gap to a
//! tenth of a percent.

use trlb::Unit;

/// A count of seconds as a person reads it: `0.25 s`, `4.2 s`, `42 s`, `2 min 31 s`,
/// `3 h 05 min`, `2 d 4 h`; non-finite or negative: `unknown`.
///
/// ```
/// use trlb_io::figures::duration;
/// assert_eq!(duration(0.25), "0.25 s");
/// assert_eq!(duration(4.24), "4.2 s");
/// assert_eq!(duration(41.6), "42 s");
/// assert_eq!(duration(151.2), "2 min 31 s");
/// assert_eq!(duration(11_105.0), "3 h 05 min");
/// assert_eq!(duration(103_013.7), "1 d 5 h");
/// ```
pub fn duration(s: f64) -> String {
    if !(s.is_finite() && s >= 0.0) {
        return "unknown".to_string();
    }
    if s < 1.0 {
        return format!("{} s", significant(s, 2));
    }
    if s < 9.95 {
        return format!("{s:.1} s");
    }
    // Whole seconds from here on: rounding first, so that 59.6 s reads "1 min 0 s".
    let whole = s.round();
    if whole < 60.0 {
        return format!("{whole} s");
    }
    if whole < 3600.0 {
        let m = (whole / 60.0).floor();
        return format!("{m} min {} s", whole - 60.0 * m);
    }
    let minutes = (s / 60.0).round();
    if minutes < 24.0 * 60.0 {
        let h = (minutes / 60.0).floor();
        return format!("{h} h {:02} min", minutes - 60.0 * h);
    }
    let hours = (s / 3600.0).round();
    let d = (hours / 24.0).floor();
    if d >= 1e6 {
        return format!("{:.2e} d", s / 86_400.0);
    }
    format!("{d} d {} h", hours - 24.0 * d)
}

/// A length of `x` instance units: in metric units from `unit` (`51.5 m`, `40.6 cm`,
/// `4.20 mm`, `1.23 km`, three significant digits), else the number to four significant
/// digits followed by `units`.
///
/// ```
/// use trlb::Unit;
/// use trlb_io::figures::length;
/// assert_eq!(length(51_459.87, Some(Unit::MILLIMETRE)), "51.5 m");
/// assert_eq!(length(406.3, Some(Unit::MILLIMETRE)), "40.6 cm");
/// assert_eq!(length(4.2, Some(Unit::MILLIMETRE)), "4.2 mm");
/// assert_eq!(length(1234.5, Some(Unit::METRE)), "1.23 km");
/// assert_eq!(length(51_459.87, None), "51460 units");
/// assert_eq!(length(40.632, None), "40.63 units");
/// ```
pub fn length(x: f64, unit: Option<Unit>) -> String {
    let Some(unit) = unit else {
        return format!("{} units", significant(x, 4));
    };
    let m = x * unit.metres();
    let (value, symbol) = match m.abs() {
        a if a >= 1000.0 => (m / 1000.0, "km"),
        a if a >= 1.0 => (m, "m"),
        a if a >= 0.01 => (m * 100.0, "cm"),
        _ => (m * 1000.0, "mm"),
    };
    format!("{} {symbol}", significant(value, 3))
}

/// `x` rounded to `digits` significant digits, written without an exponent below 1e9 and
/// without trailing zeros (`51460`, `40.63`, `0.0042`); beyond, scientific (`2.83e50`).
///
/// ```
/// use trlb_io::figures::significant;
/// assert_eq!(significant(51_459.87, 3), "51500");
/// assert_eq!(significant(0.004_217, 2), "0.0042");
/// assert_eq!(significant(2.828e50, 3), "2.83e50");
/// assert_eq!(significant(0.0, 3), "0");
/// ```
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{}", if x == 0.0 { 0.0 } else { x });
    }
    if x.abs() >= 1e9 {
        return format!("{x:.*e}", digits.saturating_sub(1));
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let scale = 10f64.powi(digits as i32 - 1 - magnitude);
    let rounded = (x * scale).round() / scale;
    let text = format!("{rounded:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The certificate: `proven optimal`, or `gap 4.2 %` (how far above optimal the plan can at
/// most be; `gap < 0.1 %` when positive but smaller).
///
/// ```
/// use trlb_io::figures::certificate;
/// assert_eq!(certificate(47, 47), "proven optimal");
/// assert_eq!(certificate(73, 70), "gap 4.3 %");
/// assert_eq!(certificate(20_001, 20_000), "gap < 0.1 %");
/// ```
pub fn certificate(actions: usize, lower_bound: usize) -> String {
    if actions <= lower_bound {
        return "proven optimal".to_string();
    }
    let gap = 100.0 * (actions - lower_bound) as f64 / lower_bound.max(1) as f64;
    if gap < 0.05 {
        "gap < 0.1 %".to_string()
    } else {
        format!("gap {gap:.1} %")
    }
}

/// What the headline of a plan says: its counts, its certificate when known, and its
/// execution figures with the instance's unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Headline {
    /// Actions of the plan.
    pub actions: usize,
    /// Actions to a buffer.
    pub buffers: usize,
    /// The run's lower bound on actions, when the plan's statistics give it.
    pub lower_bound: Option<usize>,
    /// The robot's execution time, seconds, when known (see
    /// [`trlb::Instance::execution_time_known`]).
    pub time_s: Option<f64>,
    /// End-effector travel, instance units.
    pub travel: f64,
    /// The instance's length unit, when known.
    pub unit: Option<Unit>,
}

/// What the headline says when the robot time is not known.
pub const UNKNOWN_TIME: &str = "robot time unknown (no unit or speed)";

impl Headline {
    /// The headline's figures for `actions` on `inst`, measured with the instance's robot
    /// model, and `lower_bound` when known.
    pub fn of(inst: &trlb::Instance, actions: &[trlb::Action], lower_bound: Option<usize>) -> Headline {
        let e = trlb::execution::measure(inst, actions);
        Headline {
            actions: actions.len(),
            buffers: actions
                .iter()
                .filter(|a| a.kind == trlb::ActionKind::Buffer)
                .count(),
            lower_bound,
            time_s: e.time_s,
            travel: e.travel,
            unit: inst.unit(),
        }
    }

    /// The pieces, in order: `47 actions (7 to buffers)` (`1 action`), the certificate (when the lower
    /// bound is known), `robot ≈ 2 min 31 s` (or [`UNKNOWN_TIME`]), `travel 51.5 m`.
    pub fn parts(&self) -> Vec<String> {
        let mut parts = vec![format!(
            "{} action{} ({} to buffers)",
            self.actions,
            if self.actions == 1 { "" } else { "s" },
            self.buffers
        )];
        if let Some(lb) = self.lower_bound {
            parts.push(certificate(self.actions, lb));
        }
        parts.push(match self.time_s {
            Some(t) => format!("robot ≈ {}", duration(t)),
            None => UNKNOWN_TIME.to_string(),
        });
        parts.push(format!("travel {}", length(self.travel, self.unit)));
        parts
    }

    /// The headline as the player shows it: the pieces joined by ` · `.
    ///
    /// ```
    /// use trlb::Unit;
    /// use trlb_io::figures::Headline;
    /// let h = Headline { actions: 47, buffers: 7, lower_bound: Some(47), time_s: Some(151.2),
    ///     travel: 51_459.9, unit: Some(Unit::MILLIMETRE) };
    /// assert_eq!(h.line(), "47 actions (7 to buffers) · proven optimal · robot ≈ 2 min 31 s · travel 51.5 m");
    /// ```
    pub fn line(&self) -> String {
        self.parts().join(" · ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_round_up_across_their_boundaries() {
        for (s, want) in [
            (0.0, "0 s"),
            (9.96, "10 s"),
            (59.6, "1 min 0 s"),
            (3599.6, "1 h 00 min"),
            (86_399.0, "1 d 0 h"),
            (f64::NAN, "unknown"),
            (-1.0, "unknown"),
            (1e50, "1.16e45 d"),
        ] {
            assert_eq!(duration(s), want, "{s}");
        }
    }

    #[test]
    fn lengths_keep_their_sign_and_scale() {
        assert_eq!(length(0.0, Some(Unit::METRE)), "0 mm");
        assert_eq!(length(2.5, Some("in".parse().unwrap())), "6.35 cm");
        assert_eq!(length(2.828e50, None), "2.828e50 units");
        assert_eq!(significant(99.96, 3), "100");
        assert_eq!(significant(-0.5, 3), "-0.5");
    }

    #[test]
    fn the_headline_says_what_it_cannot_know() {
        let h = Headline {
            actions: 47,
            buffers: 7,
            lower_bound: Some(45),
            time_s: None,
            travel: 51_459.87,
            unit: None,
        };
        assert_eq!(
            h.line(),
            "47 actions (7 to buffers) · gap 4.4 % · robot time unknown (no unit or speed) · travel 51460 units"
        );
    }
}
