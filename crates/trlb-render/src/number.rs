//! How every number is written into the SVG: the bottom of this crate's module graph, shared
//! by the drawing (`svg`), the stroked digits (`digits`) and the action labels (`state`).

/// A number with at most 3 decimals and no trailing zeros; never `-0`.
pub fn num(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" { "0".to_string() } else { s.to_string() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_at_most_three_decimals_and_no_negative_zero() {
        for (v, s) in [
            (1.0, "1"),
            (2.5, "2.5"),
            (1.23456, "1.235"),
            (-0.0001, "0"),
            (-3.1, "-3.1"),
            (100.0, "100"),
            (0.0, "0"),
        ] {
            assert_eq!(num(v), s, "{v}");
        }
    }
}
