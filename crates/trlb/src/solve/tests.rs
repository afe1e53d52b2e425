//! `solve` on the tolerance seam (issue 31): an object whose start is its goal within the
//! tolerance, but whose start overlaps another object's goal by more than it, must move, under
//! every planner.

use proptest::prelude::*;

use crate::budget::Budget;
use crate::config::{PLANNER_FAMILIES, PlannerConfig};
use crate::model::{Instance, ObjectSpec, Workspace};
use crate::run::Status;

/// A disc of radius 10 (the reproduction).
fn disc(id: u64, start: (f64, f64), goal: (f64, f64)) -> ObjectSpec {
    crate::fixtures::disc_of(10.0, id, start, goal)
}

/// Every paper name, the families (our suffixes, `auto`) and the baselines.
fn every_planner() -> Vec<String> {
    let mut names: Vec<String> = PLANNER_FAMILIES.iter().map(|s| s.to_string()).collect();
    names.extend(crate::fixtures::paper_names());
    names
}

/// Solves `inst` with `name` under count caps (reproducible) and asserts a plan.
fn assert_solves(inst: &Instance, name: &str) -> usize {
    let config: PlannerConfig = name.parse().unwrap();
    let budget = Budget::with_time_limit_secs(20.0)
        .with_max_expansions(200)
        .with_max_iterations(2_000);
    let out = super::solve(inst, &config, 7, &budget).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(out.status, Status::Solved, "{name}: {:?}", out.stats);
    out.stats.actions
}

#[test]
fn an_object_at_its_goal_within_the_tolerance_that_is_in_the_way_moves_under_every_planner() {
    // Object 1's start is its goal within tol = 1e-5 but overlaps object 0's goal by 1.5e-5.
    let ws = Workspace {
        width: 100.0,
        height: 100.0,
    };
    let inst = Instance::new(
        None,
        ws,
        vec![
            disc(0, (20.0, 20.0), (69.999985, 50.0)),
            disc(1, (50.0, 50.0), (49.999991, 50.0)),
        ],
    )
    .unwrap();
    for name in every_planner() {
        assert!(assert_solves(&inst, &name) >= 2, "{name}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random near-goal starts: object 1's goal within the tolerance of its start, away from
    /// object 0's goal, which overlaps object 1's start by a random depth of up to twice the
    /// tolerance (the goals by at most the tolerance, so the table is valid). Every planner
    /// family returns a plan; before the fix every depth beyond the tolerance gave an invalid
    /// plan (exit 3).
    #[test]
    fn near_goal_perturbations_never_give_an_invalid_plan(
        depth in 0.0f64..2.0,
        off in 0.0f64..1.0,
        angle in 0.0f64..std::f64::consts::TAU,
        other in -1.0f64..1.0,
    ) {
        let tol = 1e-5; // 1e-7 x 100
        let ws = Workspace { width: 100.0, height: 100.0 };
        let c = (50.0, 50.0);
        let (u, v) = (angle.cos(), angle.sin());
        let d = 20.0 - depth * tol;
        // Goal depth = (depth - off) x tol: below the tolerance; off < 1: same pose.
        let lo = (depth - 0.99).max(0.0);
        let off = lo + off * (0.999 - lo);
        let objects = vec![
            disc(0, (15.0, 15.0), (c.0 + d * u, c.1 + d * v)),
            disc(1, c, (c.0 - off * tol * u, c.1 - off * tol * v)),
            // A second near-goal object, clear of everything: it may stay.
            disc(2, (85.0, 85.0), (85.0 + other * tol, 85.0)),
        ];
        let inst = Instance::new(None, ws, objects).unwrap();
        for name in PLANNER_FAMILIES {
            assert_solves(&inst, name);
        }
    }
}

/// Reach (issue 29): every planner places objects only where the robot reaches, on tables
/// wider than the reach; an instance or plan out of reach is refused by name.
mod reach {
    use proptest::prelude::*;

    use crate::budget::Budget;
    use crate::generate::{GeneratorSpec, generate_for};
    use crate::model::{Instance, Workspace};
    use crate::plan::ActionKind;
    use crate::run::Status;
    use crate::types::{Reach, RobotModel};

    /// `auto`, paper names of every primitive planner, buffer method and search, our fixed
    /// pipeline, `optimal` and both baselines.
    const PLANNERS: [&str; 9] = [
        "auto",
        "RBM-SP-BST",
        "TBM-OPT-OS",
        "RO-SP-ST-PP",
        "RBM-OPT-BST-PP",
        "RBM-SP-BST+near+repair+fallback",
        "optimal",
        "fmRS-BiRRT",
        "MCTS",
    ];

    /// Solves under count caps (reproducible); every plan that leaves `solve` passed the
    /// validator, which refuses a pose out of reach; the poses are tested here once more.
    /// Returns the plan's buffer actions.
    fn reachable_plan(inst: &Instance, name: &str) -> usize {
        let budget = Budget::with_time_limit_secs(30.0)
            .with_max_expansions(300)
            .with_max_iterations(3_000);
        let out = crate::fixtures::solve_with(inst, name, 7, &budget);
        assert_eq!(out.status, Status::Solved, "{name}: {:?}", out.stats);
        let plan = out.plan.expect("solved");
        for (k, a) in plan.actions.iter().enumerate() {
            assert!(
                inst.reaches(&a.to),
                "{name}: action {k} at {:?} is out of reach",
                a.to
            );
        }
        plan.actions
            .iter()
            .filter(|a| a.kind == ActionKind::Buffer)
            .count()
    }

    /// The robot at the table's corner `(0, 0)`, reaching `frac` of the diagonal.
    fn at_corner(ws: &Workspace, frac: f64) -> RobotModel {
        RobotModel {
            home: (0.0, 0.0),
            base: (0.0, 0.0),
            reach: Reach::Radius {
                min: 0.0,
                max: frac * ws.width.hypot(ws.height),
            },
            ..RobotModel::default_for(ws)
        }
    }

    #[test]
    fn a_swap_buffers_inside_a_strip_the_robot_reaches() {
        // Two discs swap at the bottom of a 10 x 10 table; the robot reaches only the strip
        // y <= 4 of it: every buffer must be there (uniform sampling over the table would put
        // 60 % of them out of reach).
        let ws = Workspace {
            width: 10.0,
            height: 10.0,
        };
        let objs = vec![
            crate::fixtures::disc(1, (2.0, 2.0), (5.0, 2.0)),
            crate::fixtures::disc(2, (5.0, 2.0), (2.0, 2.0)),
        ];
        let robot = RobotModel {
            reach: Reach::Polygon {
                points: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [0.0, 4.0]],
            },
            ..RobotModel::default_for(&ws)
        };
        let inst = Instance::new(None, ws, objs).unwrap().with_robot(robot).unwrap();
        for name in PLANNERS {
            assert!(reachable_plan(&inst, name) >= 1, "{name}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(6))]

        /// Generated tables of discs and of mixed shapes with the robot at a corner reaching
        /// half to 0.7 of the diagonal (a quarter disc: 39 % to 77 % of the table): every
        /// planner solves them with every pose reachable.
        #[test]
        fn every_planner_keeps_every_pose_in_reach_on_a_table_wider_than_the_reach(
            seed in 0u64..10_000,
            frac in 0.5f64..0.7,
            n in 4usize..8,
            mixed in any::<bool>(),
        ) {
            let family = if mixed { "mixed" } else { "discs" };
            let spec: GeneratorSpec = format!("{family}:n={n}:density=0.12:seed={seed}").parse().unwrap();
            let robot = at_corner(&spec.workspace, frac);
            let inst = generate_for(&spec, &robot).unwrap();
            for o in inst.objects() {
                prop_assert!(inst.reaches(&o.start) && inst.reaches(&o.goal));
            }
            for name in PLANNERS {
                reachable_plan(&inst, name);
            }
        }
    }

    #[test]
    fn starts_goals_and_grippers_are_checked_by_name() {
        use crate::model::{InstanceError, Side};
        use crate::types::Gripper;
        let ws = Workspace {
            width: 10.0,
            height: 10.0,
        };
        let objs = vec![
            crate::fixtures::disc(1, (2.0, 2.0), (8.0, 8.0)),
            crate::fixtures::disc(2, (5.0, 2.0), (2.0, 5.0)),
        ];
        let inst = Instance::new(None, ws, objs).unwrap();
        let e = inst.clone().with_robot(at_corner(&ws, 0.7)).unwrap_err();
        assert!(
            matches!(
                e,
                InstanceError::OutOfReach {
                    id: 1,
                    side: Side::Goal,
                    ..
                }
            ),
            "{e}"
        );
        assert_eq!(
            e.to_string(),
            "object 1: goal pose (8, 8) is out of the robot's reach by 1.414214"
        );
        // Within the tolerance of the boundary is reachable.
        let mut r = at_corner(&ws, 0.8);
        r.reach = Reach::Radius {
            min: 0.0,
            max: 8.0 * 2f64.sqrt() - 1e-7,
        };
        assert!(inst.clone().with_robot(r.clone()).is_ok());
        r.gripper = Gripper::Parallel { opening: 1.9 };
        let e = inst.clone().with_robot(r.clone()).unwrap_err().to_string();
        assert_eq!(
            e,
            "object 1: disc 2 wide at its narrowest is too wide for the parallel gripper's opening 1.9"
        );
        r.gripper = Gripper::Parallel { opening: 2.0 };
        assert!(inst.clone().with_robot(r.clone()).is_ok());
        // A reach polygon that crosses itself is refused like a shape.
        r.reach = Reach::Polygon {
            points: vec![[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]],
        };
        let e = inst.with_robot(r).unwrap_err().to_string();
        assert!(e.starts_with("robot: invalid reach polygon: "), "{e}");
    }
}
