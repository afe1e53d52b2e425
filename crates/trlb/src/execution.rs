//! What executing a plan costs a robot: the end effector's travel, the execution time, and the
//! weighted action count; the [`Objective`] a planner optimises.
//!
//! **Definitions** (docs/formats.md repeats them so that anyone can recompute them from a plan
//! file). The end effector starts at the robot's `home`, goes to the centre (pose position) of
//! the object picked by action 1 where that object stands, carries it to the action's pose,
//! goes on to the pick of action 2, and so on; after the last place it returns home. Travel is
//! the sum of the straight-line (planar, Euclidean) segment lengths; lifting is a fixed cost
//! inside the pick and place durations. Execution time = travel / speed + actions x pick
//! duration + actions x place duration. The weighted action count is the sum of the moved
//! objects' weights over the actions (an object moved twice counts twice).
//!
//! Lengths are in the instance's unit and times in seconds. The default speed is 0.5 m/s
//! converted to the instance's unit (500 mm/s in millimetres); a speed given is in the
//! instance's unit per second. Without a unit and without a given speed the execution time
//! is not known ([`Execution::time_s`] is `None`, and `solve` refuses `@time` with
//! `SolveError::NeedsSpeed`); the model then holds the placeholder [`DEFAULT_SPEED`].

use crate::model::Instance;
use crate::plan::Action;
pub use crate::types::{
    Arm, DEFAULT_ARM_SEPARATION_FRACTION, DEFAULT_CLEARANCE_FRACTION, DEFAULT_HANDOVER_S,
    DEFAULT_HEIGHT_FRACTION, DEFAULT_PICK_S, DEFAULT_PLACE_S, DEFAULT_SPEED, DEFAULT_SPEED_M_S,
    DEFAULT_TABLE_TOP, Gripper, Reach, RobotModel,
};

/// The execution figures of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Execution {
    /// End-effector travel, length units (see the module's definition).
    pub travel: f64,
    /// Execution time, seconds; `None` when the instance's robot speed is not known
    /// ([`Instance::execution_time_known`]).
    pub time_s: Option<f64>,
    /// Sum of the moved objects' weights over the actions.
    pub weighted_actions: f64,
}

/// The end effector's travel for `actions` on `instance` with `robot`: home, then each
/// action's pick (where the object stands) and place, then home.
///
/// ```
/// use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace, Action, ActionKind};
/// use trlb::execution::{RobotModel, travel};
/// let o = ObjectSpec { id: 0, shape: Shape::Disc { radius: 1.0 },
///     start: Pose::new(3.0, 4.0, 0.0), goal: Pose::new(7.0, 4.0, 0.0), weight: 1.0 };
/// let inst = Instance::new(None, Workspace { width: 10.0, height: 10.0 }, vec![o]).unwrap();
/// let plan = [Action { object: 0, to: Pose::new(7.0, 4.0, 0.0), kind: ActionKind::Goal }];
/// let robot = RobotModel { home: (0.0, 0.0), speed: 1.0, pick_s: 0.0, place_s: 0.0, speed_given: true,
///     ..RobotModel::default_for(&inst.workspace()) };
/// // (0,0) -> (3,4): 5, -> (7,4): 4, -> (0,0): sqrt(65).
/// assert!((travel(&inst, &plan, &robot) - (9.0 + 65f64.sqrt())).abs() < 1e-12);
/// ```
pub fn travel(instance: &Instance, actions: &[Action], robot: &RobotModel) -> f64 {
    if actions.is_empty() {
        return 0.0;
    }
    let mut at: Vec<(f64, f64)> = instance
        .objects()
        .iter()
        .map(|o| (o.start.x, o.start.y))
        .collect();
    let mut here = robot.home;
    let mut sum = 0.0;
    for a in actions {
        let pick = at[a.object];
        let place = (a.to.x, a.to.y);
        sum += dist(here, pick) + dist(pick, place);
        at[a.object] = place;
        here = place;
    }
    sum + dist(here, robot.home)
}

/// Execution time for `actions`: travel / speed + a pick and a place per action.
pub fn execution_time(instance: &Instance, actions: &[Action], robot: &RobotModel) -> f64 {
    time_of(travel(instance, actions, robot), actions.len(), robot)
}

/// The sum of the moved objects' weights over `actions`.
pub fn weighted_actions(instance: &Instance, actions: &[Action]) -> f64 {
    // A fold from +0: `sum` of no floats is -0, which files would write as `-0.0`.
    actions
        .iter()
        .fold(0.0, |w, a| w + instance.objects()[a.object].weight)
}

/// All three figures of `actions` with the instance's own robot model (no time when its speed
/// is not known).
pub fn measure(instance: &Instance, actions: &[Action]) -> Execution {
    let robot = instance.robot();
    let travel = travel(instance, actions, robot);
    Execution {
        travel,
        time_s: Some(time_of(travel, actions.len(), robot)).filter(|_| instance.execution_time_known()),
        weighted_actions: weighted_actions(instance, actions),
    }
}

/// Execution time from a travel and an action count (the one formula, shared by the
/// trajectory's timing).
pub(crate) fn time_of(travel: f64, actions: usize, robot: &RobotModel) -> f64 {
    travel / robot.speed + actions as f64 * (robot.pick_s + robot.place_s)
}

/// Euclidean distance between two points of the workspace, for travel and the tour alike (a
/// plain square root: `hypot`'s care for overflow buys nothing at workspace scales, costs
/// several times more, and the tour computes millions of these).
pub(crate) fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    ((a.0 - b.0) * (a.0 - b.0) + (a.1 - b.1) * (a.1 - b.1)).sqrt()
}

/// What a planner optimises; the action count breaks ties of the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Objective {
    /// Fewest actions (the paper's objective, the default).
    #[default]
    Actions,
    /// Shortest end-effector travel.
    Travel,
    /// Shortest execution time.
    Time,
    /// Smallest weighted action count.
    Weighted,
    /// Shortest makespan over the robot's arms (ours, issue 30): the list schedule's
    /// (`Scheduler::List` of `trlb::arms`, compared without its local search); with one arm
    /// the execution time (as `Time`, no schedule made).
    Makespan,
}

impl Objective {
    /// Every objective, the default first.
    pub const ALL: [Objective; 5] = [
        Objective::Actions,
        Objective::Travel,
        Objective::Time,
        Objective::Weighted,
        Objective::Makespan,
    ];

    /// The name used on the command line and in planner names (`actions`, `travel`, `time`,
    /// `weighted`, `makespan`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Objective::Actions => "actions",
            Objective::Travel => "travel",
            Objective::Time => "time",
            Objective::Weighted => "weighted",
            Objective::Makespan => "makespan",
        }
    }
}

/// A name that is not an objective's.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown objective {0:?} (expected actions, travel, time, weighted or makespan)")]
pub struct UnknownObjective(pub String);

impl std::str::FromStr for Objective {
    type Err = UnknownObjective;

    fn from_str(s: &str) -> Result<Objective, UnknownObjective> {
        Objective::ALL
            .into_iter()
            .find(|o| o.as_str().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownObjective(s.to_string()))
    }
}

impl std::fmt::Display for Objective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::ActionKind;
    use crate::types::{Pose, Shape};
    use crate::{ObjectSpec, Workspace};

    fn disc(id: u64, s: (f64, f64), g: (f64, f64), weight: f64) -> ObjectSpec {
        ObjectSpec {
            id,
            shape: Shape::Disc { radius: 0.5 },
            start: Pose::new(s.0, s.1, 0.0),
            goal: Pose::new(g.0, g.1, 0.0),
            weight,
        }
    }

    #[test]
    fn hand_computed_travel_time_and_weights() {
        // Workspace 8 x 6: the default home is (4, 0).
        let ws = Workspace {
            width: 8.0,
            height: 6.0,
        };
        let inst = Instance::new(
            None,
            ws,
            vec![
                disc(1, (1.0, 3.0), (7.0, 3.0), 2.0),
                disc(2, (4.0, 3.0), (4.0, 5.0), 0.5),
            ],
        )
        .unwrap();
        assert_eq!(inst.robot().home, (4.0, 0.0));
        let act = |object, x, y, kind| Action {
            object,
            to: Pose::new(x, y, 0.0),
            kind,
        };
        // Object 2 to a buffer at (4, 1), object 1 to its goal, object 2 to its goal.
        let plan = [
            act(1, 4.0, 1.0, ActionKind::Buffer),
            act(0, 7.0, 3.0, ActionKind::Goal),
            act(1, 4.0, 5.0, ActionKind::Goal),
        ];
        // home (4,0) -> (4,3): 3; -> (4,1): 2; -> (1,3): sqrt(13); -> (7,3): 6;
        // -> (4,1): sqrt(13); -> (4,5): 4; -> home (4,0): 5.
        let want = 3.0 + 2.0 + 6.0 + 4.0 + 5.0 + 2.0 * 13f64.sqrt();
        let m = measure(&inst, &plan);
        assert!((m.travel - want).abs() < 1e-12, "{} vs {want}", m.travel);
        // No unit, no speed given: no time is invented.
        assert_eq!(m.time_s, None);
        // In metres: 0.5 m/s, 1 s per pick and per place: 2 x travel + 6.
        let metres = inst.clone().with_unit(Some(crate::Unit::METRE));
        let t = measure(&metres, &plan).time_s.unwrap();
        assert!((t - (2.0 * want + 6.0)).abs() < 1e-12);
        // In millimetres the default speed is 500 mm/s: travel / 500 + 6.
        let mm = inst.clone().with_unit(Some(crate::Unit::MILLIMETRE));
        assert_eq!(mm.robot().speed, 500.0);
        let t = measure(&mm, &plan).time_s.unwrap();
        assert!((t - (want / 500.0 + 6.0)).abs() < 1e-12);
        assert_eq!(m.weighted_actions, 0.5 + 2.0 + 0.5);
        assert_eq!(measure(&inst, &[]), Execution::default());
        assert_eq!(measure(&metres, &[]).time_s, Some(0.0));
        let fast = RobotModel {
            home: (0.0, 0.0),
            speed: 2.0,
            pick_s: 0.25,
            place_s: 0.0,
            speed_given: true,
            ..inst.robot().clone()
        };
        let inst = inst.with_robot(fast).unwrap();
        // From (0,0): 5 to (4,3) instead of 3, and back 4 from (4,5)... sqrt(41).
        let want = want - 3.0 - 5.0 + 5.0 + 41f64.sqrt();
        let m = measure(&inst, &plan);
        assert!((m.travel - want).abs() < 1e-12);
        assert!((m.time_s.unwrap() - (want / 2.0 + 0.75)).abs() < 1e-12);
        // A speed given is in the instance's unit per second: a unit does not rescale it.
        let cm = inst.with_unit(Some("cm".parse().unwrap()));
        assert_eq!(cm.robot().speed, 2.0);
    }

    #[test]
    fn bad_robots_and_weights_are_refused_by_name() {
        let ws = Workspace {
            width: 8.0,
            height: 6.0,
        };
        let inst = Instance::new(None, ws, vec![disc(1, (1.0, 3.0), (7.0, 3.0), 1.0)]).unwrap();
        let base = inst.robot().clone();
        for (bad, says) in [
            (
                RobotModel {
                    speed: 0.0,
                    speed_given: true,
                    ..base.clone()
                },
                "robot: speed 0 must be positive",
            ),
            (
                RobotModel {
                    pick_s: -1.0,
                    ..base.clone()
                },
                "robot: pick time -1 must be finite",
            ),
            (
                RobotModel {
                    place_s: f64::NAN,
                    ..base.clone()
                },
                "robot: place time NaN",
            ),
            (
                RobotModel {
                    home: (f64::INFINITY, 0.0),
                    ..base.clone()
                },
                "robot: home (inf, 0) must be finite",
            ),
            (
                RobotModel {
                    clearance: 0.0,
                    ..base.clone()
                },
                "robot: clearance 0 must be positive, finite",
            ),
            (
                RobotModel {
                    table_top: f64::NAN,
                    ..base.clone()
                },
                "robot: table top NaN must be finite",
            ),
        ] {
            let e = inst.clone().with_robot(bad).unwrap_err().to_string();
            assert!(e.starts_with(says), "{e}");
        }
        // Issue 31: values whose figures overflow are refused by field.
        for (bad, says) in [
            (
                RobotModel {
                    home: (1e308, 1e308),
                    ..base.clone()
                },
                "robot: home (1e308, 1e308) is too far: coordinates must be at most 1e50",
            ),
            (
                RobotModel {
                    speed: 1e-300,
                    speed_given: true,
                    ..base.clone()
                },
                "robot: speed 1e-300 is too small: it must be at least 1e-50",
            ),
            (
                RobotModel {
                    pick_s: 1e308,
                    ..base.clone()
                },
                "robot: pick time 1e308 is too large: it must be at most 1e50 s",
            ),
        ] {
            let e = inst.clone().with_robot(bad).unwrap_err().to_string();
            assert!(e.starts_with(says), "{e}");
        }
        let e = Instance::new(None, ws, vec![disc(9, (1.0, 3.0), (7.0, 3.0), 1.5e308)])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("object 9: weight 1.5e308 is too large"), "{e}");
        for w in [0.0, -2.0, f64::NAN, f64::INFINITY] {
            let e = Instance::new(None, ws, vec![disc(9, (1.0, 3.0), (7.0, 3.0), w)])
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with("object 9: weight") && e.contains("positive and finite"),
                "{e}"
            );
        }
    }

    #[test]
    fn the_largest_accepted_values_give_finite_figures_and_no_plan_gives_plus_zero() {
        let ws = Workspace {
            width: 8.0,
            height: 6.0,
        };
        let heavy = |id, s, g| disc(id, s, g, 1e50);
        let inst = Instance::new(
            None,
            ws,
            vec![heavy(1, (1.0, 3.0), (7.0, 3.0)), heavy(2, (4.0, 1.0), (4.0, 5.0))],
        )
        .unwrap();
        let extreme = RobotModel {
            home: (1e50, -1e50),
            speed: 1e-50,
            pick_s: 1e50,
            place_s: 1e50,
            speed_given: true,
            ..inst.robot().clone()
        };
        let inst = inst.with_robot(extreme).unwrap();
        let goal = |object: usize| Action {
            object,
            to: inst.objects()[object].goal,
            kind: ActionKind::Goal,
        };
        let plan: Vec<Action> = (0..1000).map(|k| goal(k % 2)).collect();
        let m = measure(&inst, &plan);
        assert!(
            m.travel.is_finite() && m.time_s.is_some_and(f64::is_finite) && m.weighted_actions.is_finite(),
            "{m:?}"
        );
        let none = measure(&inst, &[]);
        assert!(none.weighted_actions.is_sign_positive() && none.weighted_actions == 0.0);
        assert!(none.travel.is_sign_positive() && none.time_s.is_some_and(f64::is_sign_positive));
    }

    #[test]
    fn objectives_parse_back() {
        for o in Objective::ALL {
            assert_eq!(o.as_str().parse::<Objective>(), Ok(o));
        }
        assert_eq!("Travel".parse::<Objective>(), Ok(Objective::Travel));
        assert!("distance".parse::<Objective>().is_err());
    }
}
