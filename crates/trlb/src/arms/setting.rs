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
    Ok((
        Workspace { width: w, height: h },
        vec![
            Arm::at((0.0, h / 2.0), square(0.0, h)),
            Arm::at((w, h / 2.0), square(w - h, w)),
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
        assert_eq!(
            two_sided_overlap(&Workspace {
                width: 30.0,
                height: 10.0
            }),
            None
        );
    }

    /// The robot of the two-sided setting on a generated table.
    fn two_sided_robot(o: f64) -> (crate::generate::GeneratorSpec, crate::RobotModel) {
        let (ws, arms) = two_sided(1000.0, o).unwrap();
        let mut spec: crate::generate::GeneratorSpec = "discs:n=14:density=0.3:seed=2".parse().unwrap();
        spec.workspace = ws;
        let mut robot = crate::RobotModel::default_for(&ws);
        robot.arms = arms;
        (spec, robot)
    }

    /// The reach is the union of the arms' squares: the generator packs in it (at o = 0 the
    /// squares only meet), the planners keep every pose in it, and a pose out of both is
    /// refused by the instance and by the validator.
    #[test]
    fn the_arms_reach_their_union_in_generation_planning_and_validation() {
        for o in [0.0, 0.5] {
            let (spec, robot) = two_sided_robot(o);
            assert!(!robot.reaches_everything());
            let inst = crate::generate::generate_for(&spec, &robot).unwrap();
            let config: crate::PlannerConfig = "auto".parse().unwrap();
            let budget = crate::Budget::unlimited().with_max_expansions(2000);
            let plan = crate::solve(&inst, &config, 1, &budget).unwrap().plan.unwrap();
            let in_some_arm = |x: f64, y: f64| {
                robot
                    .arm_list()
                    .iter()
                    .any(|a| a.reach.out_by(a.base, x, y) <= inst.tolerance())
            };
            assert!(plan.actions.iter().all(|a| in_some_arm(a.to.x, a.to.y)));
            assert!(inst.objects().iter().all(|o| in_some_arm(o.start.x, o.start.y)));
        }
        // A table taller than the arms' squares: a pose above both is out of reach.
        let (_, robot) = two_sided_robot(0.5);
        let ws = Workspace {
            width: 800.0,
            height: 1200.0,
        };
        let o = crate::fixtures::disc_of(50.0, 7, (400.0, 300.0), (400.0, 1100.0));
        let inst = crate::Instance::new(None, ws, vec![o]).unwrap();
        let e = inst.with_robot(robot.clone()).unwrap_err().to_string();
        assert_eq!(
            e,
            "object 7: goal pose (400, 1100) is out of the robot's reach by 100.000000"
        );
        // The union's box and nearest point.
        assert_eq!(robot.reach_bounds(), Some([0.0, 2000.0 / 1.5, 0.0, 1000.0]));
        assert_eq!(robot.nearest_reachable(790.0, 1100.0), (790.0, 1000.0));
        assert_eq!(robot.out_of_reach_by(700.0, 500.0), 0.0);
    }

    /// Every arm is checked like the single arm, its messages prefixed with its index.
    #[test]
    fn each_arm_is_checked_and_named() {
        let (_, robot) = two_sided_robot(0.5);
        let with = |edit: &dyn Fn(&mut crate::RobotModel)| {
            let mut r = robot.clone();
            edit(&mut r);
            r.check().err()
        };
        assert_eq!(with(&|_| {}), None);
        let e = with(&|r| r.arms[1].home = (f64::NAN, 0.0)).unwrap();
        assert_eq!(e, "arm 1: home (NaN, 0) must be finite");
        let e = with(&|r| r.arms[0].speed = Some(0.0)).unwrap();
        assert_eq!(e, "arm 0: speed 0 must be positive and finite");
        let e = with(&|r| r.arms[1].place_s = Some(-1.0)).unwrap();
        assert_eq!(e, "arm 1: place time -1 must be finite and at least 0");
        let e = with(&|r| r.arms[0].reach = Reach::Radius { min: 2.0, max: 1.0 }).unwrap();
        assert!(e.starts_with("arm 0: reach radii 2 to 1 are invalid"), "{e}");
        let e = with(&|r| r.arm_separation = -1.0).unwrap();
        assert!(
            e.starts_with("arm separation -1 must be finite, at least 0"),
            "{e}"
        );
        // A reach polygon that folds back on itself, named by its arm.
        let (ws, _) = two_sided(1000.0, 0.5).unwrap();
        let o = crate::fixtures::disc_of(50.0, 7, (100.0, 300.0), (100.0, 600.0));
        let inst = crate::Instance::new(None, ws, vec![o]).unwrap();
        let mut r = robot.clone();
        r.arms[1].reach = Reach::Polygon {
            points: vec![[200.0, 0.0], [800.0, 1000.0], [800.0, 0.0], [200.0, 1000.0]],
        };
        let e = inst.with_robot(r).unwrap_err().to_string();
        assert!(e.starts_with("robot: arm 1: invalid reach polygon: "), "{e}");
    }
}
