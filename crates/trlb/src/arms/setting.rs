//! Ready-made settings of several arms: the two-sided table of Gao and Yu (IROS 2022).

use crate::tolerance::MAX_COORDINATE;
use crate::types::{Arm, Reach, Workspace, display_number};

/// The two-sided setting of Gao and Yu ("Toward Efficient Task Planning for Dual-Arm
/// Tabletop Object Rearrangement", IROS 2022): a table of height `height` = H and width
/// W = 2H / (1 + `overlap`), one arm on each side, each reaching an H x H square. Arm 0 is
/// the left one (reach `[0, H] x [0, H]`, base and home at `(0, H / 2)`), arm 1 the right one
/// (reach `[W - H, W] x [0, H]`, base and home at `(W, H / 2)`): the two squares overlap in a
/// strip `2H - W` wide, the share `overlap` of the table's width (1: both reach everything,
/// the table is square; 0: they meet in the middle). Speeds and durations are left to the robot's.
///
/// Refused: a height that is not positive and finite (or beyond 1e50), an overlap outside
/// `[0, 1]`.
///
/// ```
/// use trlb::arms::two_sided;
/// use trlb::Reach;
/// let (ws, arms) = two_sided(600.0, 0.5).unwrap();
/// assert_eq!((ws.width, ws.height), (800.0, 600.0));
/// assert_eq!((arms[0].base, arms[1].base), ((0.0, 300.0), (800.0, 300.0)));
/// let right = Reach::Polygon { points: vec![[200.0, 0.0], [800.0, 0.0], [800.0, 600.0], [200.0, 600.0]] };
/// assert_eq!(arms[1].reach, right);
/// assert!(two_sided(600.0, 1.5).unwrap_err().contains("overlap 1.5"));
/// ```
pub fn two_sided(height: f64, overlap: f64) -> Result<(Workspace, Vec<Arm>), String> {
    if !(height.is_finite() && height > 0.0 && height <= MAX_COORDINATE) {
        return Err(format!(
            "two-sided: table height {} must be positive, finite and at most {MAX_COORDINATE:e}",
            display_number(height)
        ));
    }
    if !(overlap.is_finite() && (0.0..=1.0).contains(&overlap)) {
        return Err(format!(
            "two-sided: overlap {} must be between 0 and 1",
            display_number(overlap)
        ));
    }
    let h = height;
    let w = 2.0 * h / (1.0 + overlap);
    // At o = 1 the table is square (w = h exactly): both squares are the table.
    let square = |x0: f64, x1: f64| Reach::Polygon {
        points: vec![[x0, 0.0], [x1, 0.0], [x1, h], [x0, h]],
    };
    let arm = |base: (f64, f64), reach: Reach| Arm {
        base,
        home: base,
        reach,
        speed: None,
        pick_s: None,
        place_s: None,
    };
    Ok((
        Workspace {
            width: w,
            height: h,
        },
        vec![
            arm((0.0, h / 2.0), square(0.0, h)),
            arm((w, h / 2.0), square(w - h, w)),
        ],
    ))
}

/// The overlap `o` of the two-sided setting whose table is `workspace` (`W = 2H / (1 + o)`, so
/// `o = 2H / W - 1`), when it lies in `[0, 1]` within a relative 1e-9.
pub fn two_sided_overlap(workspace: &Workspace) -> Option<f64> {
    let o = 2.0 * workspace.height / workspace.width - 1.0;
    (-1e-9..=1.0 + 1e-9).contains(&o).then_some(o.clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_squares_overlap_by_the_share_asked() {
        for o in [0.0, 0.25, 0.5, 1.0] {
            let (ws, arms) = two_sided(10.0, o).unwrap();
            let b0 = arms[0].reach.bounds(arms[0].base).unwrap();
            let b1 = arms[1].reach.bounds(arms[1].base).unwrap();
            // Both squares are H x H, inside the table, touching its left and right sides.
            assert_eq!((b0[0], b1[1]), (0.0, ws.width));
            assert!((b0[1] - b0[0] - 10.0).abs() < 1e-12 && (b1[1] - b1[0] - 10.0).abs() < 1e-12);
            let strip = b0[1] - b1[0];
            assert!((strip / ws.width - o).abs() < 1e-12, "o = {o}: strip {strip}");
            assert!((two_sided_overlap(&ws).unwrap() - o).abs() < 1e-12);
        }
        assert!(two_sided(0.0, 0.5).is_err());
        assert!(two_sided(f64::NAN, 0.5).is_err());
        assert!(two_sided(1.0, -0.1).is_err());
        assert_eq!(two_sided_overlap(&Workspace { width: 30.0, height: 10.0 }), None);
    }
}
