//! A stroke font for digits (and `/`, `-`, `.`): labels in rasterised pictures.
//!
//! resvg is built without its text stack (fonts differ between machines, and it is a large
//! build), so PNG and GIF labels are drawn as paths: identical on every machine.

use std::fmt::Write;

use crate::number::num;

/// Strokes of a glyph in a box 0.6 wide and 1 high, y down; `None` for an unknown character.
fn strokes(c: char) -> Option<&'static [&'static [(f64, f64)]]> {
    const TOP: f64 = 0.0;
    const MID: f64 = 0.5;
    const BOT: f64 = 1.0;
    const R: f64 = 0.6;
    Some(match c {
        '0' => &[
            &[(0.0, TOP), (R, TOP), (R, BOT), (0.0, BOT), (0.0, TOP)],
            &[(R, TOP), (0.0, BOT)],
        ],
        '1' => &[
            &[(0.12, 0.2), (0.36, TOP), (0.36, BOT)],
            &[(0.12, BOT), (0.56, BOT)],
        ],
        '2' => &[&[(0.0, TOP), (R, TOP), (R, MID), (0.0, MID), (0.0, BOT), (R, BOT)]],
        '3' => &[
            &[(0.0, TOP), (R, TOP), (R, BOT), (0.0, BOT)],
            &[(0.1, MID), (R, MID)],
        ],
        '4' => &[&[(0.45, BOT), (0.45, TOP), (0.0, 0.68), (R, 0.68)]],
        '5' => &[&[(R, TOP), (0.0, TOP), (0.0, MID), (R, MID), (R, BOT), (0.0, BOT)]],
        '6' => &[&[(R, TOP), (0.0, TOP), (0.0, BOT), (R, BOT), (R, MID), (0.0, MID)]],
        '7' => &[&[(0.0, TOP), (R, TOP), (0.2, BOT)]],
        '8' => &[
            &[(0.0, TOP), (R, TOP), (R, BOT), (0.0, BOT), (0.0, TOP)],
            &[(0.0, MID), (R, MID)],
        ],
        '9' => &[&[(R, MID), (0.0, MID), (0.0, TOP), (R, TOP), (R, BOT), (0.0, BOT)]],
        '/' => &[&[(R, TOP), (0.0, BOT)]],
        '-' => &[&[(0.1, MID), (0.5, MID)]],
        '.' => &[&[(0.28, 0.95), (0.32, 0.95)]],
        ' ' => &[],
        _ => return None,
    })
}

/// Horizontal advance per character, in glyph heights.
const ADVANCE: f64 = 0.85;

/// Width of `text` drawn `size` pixels high.
pub(crate) fn width(text: &str, size: f64) -> f64 {
    let n = text.chars().filter(|&c| strokes(c).is_some()).count() as f64;
    (n * ADVANCE - (ADVANCE - 0.6)).max(0.0) * size
}

/// Path data for `text`, `size` pixels high, its box's top-left corner at `(x, y)`.
/// Unknown characters are skipped.
pub(crate) fn path_data(text: &str, x: f64, y: f64, size: f64) -> String {
    let mut d = String::new();
    let mut pen = x;
    for c in text.chars() {
        let Some(glyph) = strokes(c) else { continue };
        for stroke in glyph {
            for (i, &(gx, gy)) in stroke.iter().enumerate() {
                let cmd = if i == 0 { 'M' } else { 'L' };
                let _ = write!(d, "{cmd}{} {}", num(pen + gx * size), num(y + gy * size));
            }
        }
        pen += ADVANCE * size;
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_digit_has_strokes() {
        for c in '0'..='9' {
            assert!(strokes(c).is_some_and(|s| !s.is_empty()), "{c}");
        }
        assert!(strokes('x').is_none());
    }

    #[test]
    fn path_data_moves_per_stroke_and_skips_unknown_characters() {
        assert_eq!(path_data("7", 0.0, 0.0, 10.0), "M0 0L6 0L2 10");
        assert_eq!(path_data("x7", 0.0, 0.0, 10.0), path_data("7", 0.0, 0.0, 10.0));
        assert_eq!(path_data("10", 0.0, 0.0, 10.0).matches('M').count(), 4);
        assert!((width("12", 10.0) - 14.5).abs() < 1e-9);
    }
}
