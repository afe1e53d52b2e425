//! Motion as data: the waypoints a top-down gripper follows to execute a plan, in metres,
//! timed by the robot model so that the last waypoint's time is the plan's execution time.
//!
//! **Frame.** The table frame: x and y as in the instance (the workspace is `[0, W] x [0, H]`),
//! z up, every length multiplied by `unit_m` (metres per instance unit). Positions are the
//! gripper's tool point; orientations are quaternions `[x, y, z, w]` of the tool frame, whose
//! z axis points down (into the table) and whose x axis is the carried object's x axis, so a
//! pose `(x, y, theta)` is grasped with the quaternion `[cos(theta / 2), sin(theta / 2), 0, 0]`.
//!
//! **Heights.** The tool point grasps an object at its reference point (the pose's position,
//! where the execution figures put the pick, see [`crate::execution`]) on its top face,
//! `table_top + height` above z = 0. Between actions the empty gripper moves at
//! `table_top + tallest + clearance`, and a carried object moves with its bottom at that
//! height (the tool point `height` higher), so it passes over every object.
//!
//! **Timing** (the definition of [`crate::execution`], split into phases). Per action: the
//! horizontal `approach` from where the gripper is to above the object takes its distance /
//! speed; the pick duration is split 40 % `descend`, 20 % `grasp`, 40 % `lift`; the
//! horizontal `transfer` takes its distance / speed; the place duration is split 40 %
//! `descend`, 20 % `release`, 40 % `retreat`. After the last action the gripper goes `home`.
//! Vertical moves are inside the durations, as travel does not count them. Times are
//! accumulated exactly as [`crate::execution::travel`] sums its segments, so the last
//! waypoint's time equals [`crate::execution::execution_time`] bit for bit.

use crate::execution::{RobotModel, dist, time_of};
use crate::model::Instance;
use crate::plan::{Action, ActionKind};

/// Share of the pick duration spent descending to the object (and of the place duration
/// descending to the table).
pub const DESCEND_SHARE: f64 = 0.4;
/// Share of the pick (place) duration spent closing (opening) the gripper.
pub const GRIP_SHARE: f64 = 0.2;

/// What the gripper does on the way to a waypoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// The first waypoint: at home, at the travel height.
    Start,
    /// Horizontally, empty, to above the object to pick.
    Approach,
    /// Down to the object's top (pick) or until the object stands on the table (place).
    Descend,
    /// Closes on the object (no motion).
    Grasp,
    /// Up with the object, its bottom at the travel height.
    Lift,
    /// Horizontally with the object to above its place, turning it to its new angle.
    Transfer,
    /// Opens (no motion): the object stands at its place.
    Release,
    /// Up, empty, to the travel height.
    Retreat,
    /// The last waypoint: back at home.
    Home,
}

impl Phase {
    /// The name written in trajectory files (`approach`, `descend`, ...).
    pub fn as_str(&self) -> &'static str {
        match self {
            Phase::Start => "start",
            Phase::Approach => "approach",
            Phase::Descend => "descend",
            Phase::Grasp => "grasp",
            Phase::Lift => "lift",
            Phase::Transfer => "transfer",
            Phase::Release => "release",
            Phase::Retreat => "retreat",
            Phase::Home => "home",
        }
    }
}

/// A pose of the tool point reached at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// The motion that ends here.
    pub phase: Phase,
    /// Seconds from the start of the execution.
    pub t: f64,
    /// Tool point `[x, y, z]`, metres, table frame.
    pub position: [f64; 3],
    /// Tool frame orientation `[x, y, z, w]` (z axis down, see the module).
    pub orientation: [f64; 4],
    /// True while the gripper holds an object (from the grasp until the release).
    pub closed: bool,
}

/// The motion of one action: eight waypoints, `approach` to `retreat`.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionMotion {
    /// Object index (not id).
    pub object: usize,
    /// Buffer or goal.
    pub kind: ActionKind,
    /// Where the object stands before the action: `[x, y, theta]`, metres and radians.
    pub from: [f64; 3],
    /// Where the action places it: `[x, y, theta]`, metres and radians.
    pub to: [f64; 3],
    /// The object's height, metres.
    pub height_m: f64,
    /// Approach, descend, grasp, lift, transfer, descend, release, retreat.
    pub waypoints: Vec<Waypoint>,
}

/// The whole motion of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Metres per instance length unit.
    pub unit_m: f64,
    /// The table top's height, metres.
    pub table_top_m: f64,
    /// The empty gripper's travel height (tool point), metres.
    pub travel_height_m: f64,
    /// At home before the first action.
    pub start: Waypoint,
    /// One entry per action, in plan order.
    pub actions: Vec<ActionMotion>,
    /// Back at home; its time is the plan's execution time.
    pub end: Waypoint,
}

impl Trajectory {
    /// The last waypoint's time: the plan's execution time, seconds.
    pub fn duration_s(&self) -> f64 {
        self.end.t
    }
}

/// Why no trajectory can be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MotionError {
    /// The unit scale is not a positive finite number.
    #[error("unit {} m is invalid: metres per unit must be positive and finite", crate::types::display_number(*.0))]
    BadUnit(f64),
}

/// The tool frame's orientation grasping an object turned by `theta` (z down).
pub fn grasp_orientation(theta: f64) -> [f64; 4] {
    let (s, c) = (0.5 * theta).sin_cos();
    [c, s, 0.0, 0.0]
}

/// The trajectory of `actions` (a plan of `instance`, assumed valid: callers validate) with
/// the instance's robot model, lengths multiplied by `unit_m`.
///
/// ```
/// use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace, Action, ActionKind};
/// let o = ObjectSpec { id: 0, shape: Shape::Disc { radius: 1.0 },
///     start: Pose::new(3.0, 4.0, 0.0), goal: Pose::new(7.0, 4.0, 0.0), weight: 1.0 };
/// let inst = Instance::new(None, Workspace { width: 10.0, height: 10.0 }, vec![o]).unwrap();
/// let plan = [Action { object: 0, to: Pose::new(7.0, 4.0, 0.0), kind: ActionKind::Goal }];
/// let tr = trlb::motion::trajectory(&inst, &plan, 0.01).unwrap();
/// assert_eq!(tr.duration_s(), trlb::execution::execution_time(&inst, &plan, inst.robot()));
/// let grasp = tr.actions[0].waypoints[2];
/// assert_eq!(grasp.phase, trlb::motion::Phase::Grasp);
/// assert!((grasp.position[0] - 0.03).abs() < 1e-15 && (grasp.position[2] - 0.01).abs() < 1e-15);
/// ```
pub fn trajectory(instance: &Instance, actions: &[Action], unit_m: f64) -> Result<Trajectory, MotionError> {
    if !(unit_m.is_finite() && unit_m > 0.0) {
        return Err(MotionError::BadUnit(unit_m));
    }
    let robot: &RobotModel = instance.robot();
    let m = |v: f64| v * unit_m;
    let free_z = robot.table_top + instance.tallest() + robot.clearance;
    let (p, q, v) = (robot.pick_s, robot.place_s, robot.speed);
    let mut at: Vec<[f64; 3]> = instance
        .objects()
        .iter()
        .map(|o| [o.start.x, o.start.y, o.start.theta])
        .collect();
    let mut here = robot.home;
    let mut yaw = 0.0;
    let mut sum = 0.0;
    let start = Waypoint {
        phase: Phase::Start,
        t: 0.0,
        position: [m(here.0), m(here.1), m(free_z)],
        orientation: grasp_orientation(yaw),
        closed: false,
    };
    let mut motions = Vec::with_capacity(actions.len());
    for (k, a) in actions.iter().enumerate() {
        let from = at[a.object];
        let to = [a.to.x, a.to.y, a.to.theta];
        let h = instance.height(a.object);
        let (pick, place) = ((from[0], from[1]), (to[0], to[1]));
        let (d_in, d_carry) = (dist(here, pick), dist(pick, place));
        // The same additions in the same order as `execution::travel`.
        let before = sum;
        sum += d_in + d_carry;
        let done = time_of(0.0, k, robot);
        let grasp_z = robot.table_top + h;
        let carry_z = free_z + h;
        let point = |xy: (f64, f64), z: f64| [m(xy.0), m(xy.1), m(z)];
        let wp = |phase, t, position, theta, closed| Waypoint {
            phase,
            t,
            position,
            orientation: grasp_orientation(theta),
            closed,
        };
        let t_in = (before + d_in) / v + done;
        let t_out = sum / v + done + p;
        let waypoints = vec![
            wp(Phase::Approach, t_in, point(pick, free_z), from[2], false),
            wp(
                Phase::Descend,
                t_in + DESCEND_SHARE * p,
                point(pick, grasp_z),
                from[2],
                false,
            ),
            wp(
                Phase::Grasp,
                t_in + (DESCEND_SHARE + GRIP_SHARE) * p,
                point(pick, grasp_z),
                from[2],
                true,
            ),
            wp(Phase::Lift, t_in + p, point(pick, carry_z), from[2], true),
            wp(Phase::Transfer, t_out, point(place, carry_z), to[2], true),
            wp(
                Phase::Descend,
                t_out + DESCEND_SHARE * q,
                point(place, grasp_z),
                to[2],
                true,
            ),
            wp(
                Phase::Release,
                t_out + (DESCEND_SHARE + GRIP_SHARE) * q,
                point(place, grasp_z),
                to[2],
                false,
            ),
            wp(
                Phase::Retreat,
                time_of(sum, k + 1, robot),
                point(place, free_z),
                to[2],
                false,
            ),
        ];
        motions.push(ActionMotion {
            object: a.object,
            kind: a.kind,
            from: [m(from[0]), m(from[1]), from[2]],
            to: [m(to[0]), m(to[1]), to[2]],
            height_m: m(h),
            waypoints,
        });
        at[a.object] = to;
        here = place;
        yaw = to[2];
    }
    // Rounding of the durations' sums (k x (pick + place) against k x ... + pick + ...) may
    // put a waypoint one ulp before the previous one: times never go back.
    let mut last = 0.0f64;
    for w in motions.iter_mut().flat_map(|a| a.waypoints.iter_mut()) {
        w.t = w.t.max(last);
        last = w.t;
    }
    let end = if actions.is_empty() {
        Waypoint {
            phase: Phase::Home,
            ..start
        }
    } else {
        let total = sum + dist(here, robot.home);
        Waypoint {
            phase: Phase::Home,
            t: time_of(total, actions.len(), robot),
            position: start.position,
            orientation: grasp_orientation(yaw),
            closed: false,
        }
    };
    Ok(Trajectory {
        unit_m,
        table_top_m: m(robot.table_top),
        travel_height_m: m(free_z),
        start,
        actions: motions,
        end,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::execution::execution_time;
    use crate::types::{Pose, Shape, Workspace};
    use crate::{ObjectSpec, RobotModel};

    #[test]
    fn the_last_time_is_the_execution_time_and_times_never_go_back() {
        let ws = Workspace {
            width: 8.0,
            height: 6.0,
        };
        let obj = |id, s: (f64, f64), g: (f64, f64, f64)| ObjectSpec {
            id,
            shape: Shape::Rectangle {
                length: 1.0,
                width: 0.5,
            },
            start: Pose::new(s.0, s.1, 0.3),
            goal: Pose::new(g.0, g.1, g.2),
            weight: 1.0,
        };
        let inst = Instance::new(
            None,
            ws,
            vec![
                obj(1, (1.0, 3.0), (7.0, 3.0, 2.0)),
                obj(2, (4.0, 3.0), (4.0, 5.0, -1.0)),
            ],
        )
        .unwrap()
        .with_heights(vec![Some(2.0), None])
        .unwrap();
        let robot = RobotModel {
            speed: 0.7,
            pick_s: 1.3,
            place_s: 0.9,
            table_top: 0.5,
            clearance: 0.25,
            speed_given: true,
            ..inst.robot().clone()
        };
        let inst = inst.with_robot(robot).unwrap();
        let act = |object, x, y, theta, kind| Action {
            object,
            to: Pose::new(x, y, theta),
            kind,
        };
        let plan = [
            act(1, 4.0, 1.0, 0.1, ActionKind::Buffer),
            act(0, 7.0, 3.0, 2.0, ActionKind::Goal),
            act(1, 4.0, 5.0, -1.0, ActionKind::Goal),
        ];
        let tr = trajectory(&inst, &plan, 0.001).unwrap();
        assert_eq!(tr.duration_s(), execution_time(&inst, &plan, inst.robot()));
        let mut t = 0.0;
        for w in tr.actions.iter().flat_map(|a| &a.waypoints).chain([&tr.end]) {
            assert!(w.t >= t, "{w:?} before {t}");
            t = w.t;
        }
        // Heights: table 0.5, tallest 2 (object 1), clearance 0.25: the empty gripper travels
        // at 2.75 units, carries object 2 (default height 0.25) with its bottom there.
        assert!((tr.travel_height_m - 2.75e-3).abs() < 1e-15);
        let second = &tr.actions[0].waypoints;
        assert!((second[3].position[2] - 3.0e-3).abs() < 1e-15, "{:?}", second[3]);
        assert!((second[2].position[2] - 0.75e-3).abs() < 1e-15);
        // Each action's phases, the gripper closed from the grasp to the release.
        let phases: Vec<&str> = second.iter().map(|w| w.phase.as_str()).collect();
        assert_eq!(
            phases,
            [
                "approach", "descend", "grasp", "lift", "transfer", "descend", "release", "retreat"
            ]
        );
        let closed: Vec<bool> = second.iter().map(|w| w.closed).collect();
        assert_eq!(closed, [false, false, true, true, true, true, false, false]);
        // The pick lasts pick_s, the place place_s.
        assert!((second[3].t - second[0].t - 1.3).abs() < 1e-12);
        assert!((second[7].t - second[4].t - 0.9).abs() < 1e-12);
        // Transfer ends at the buffer, turned to its angle.
        assert_eq!(second[4].orientation, grasp_orientation(0.1));
        assert!((second[4].position[0] - 4.0e-3).abs() < 1e-15);
        assert_eq!(
            trajectory(&inst, &plan, 0.0).unwrap_err().to_string(),
            "unit 0 m is invalid: metres per unit must be positive and finite"
        );
        let none = trajectory(&inst, &[], 1.0).unwrap();
        assert_eq!((none.duration_s(), none.actions.len()), (0.0, 0));
    }

    #[test]
    fn the_grasp_orientation_points_the_tool_down_along_the_object() {
        // Rotating the tool's z axis (0, 0, 1) by q gives (0, 0, -1); its x axis gives the
        // object's (cos theta, sin theta, 0).
        for theta in [0.0, 0.7, -2.0, 7.0] {
            let [x, y, z, w] = grasp_orientation(theta);
            let rot = |v: [f64; 3]| {
                // v' = v + 2w (u x v) + 2 u x (u x v), u = (x, y, z).
                let u = [x, y, z];
                let cross = |a: [f64; 3], b: [f64; 3]| {
                    [
                        a[1] * b[2] - a[2] * b[1],
                        a[2] * b[0] - a[0] * b[2],
                        a[0] * b[1] - a[1] * b[0],
                    ]
                };
                let c = cross(u, v);
                let cc = cross(u, c);
                [0, 1, 2].map(|i| v[i] + 2.0 * w * c[i] + 2.0 * cc[i])
            };
            let zt = rot([0.0, 0.0, 1.0]);
            let xt = rot([1.0, 0.0, 0.0]);
            assert!((zt[2] + 1.0).abs() < 1e-12, "{zt:?}");
            assert!((xt[0] - theta.cos()).abs() < 1e-12 && (xt[1] - theta.sin()).abs() < 1e-12);
        }
    }
}
