//! The problem's plain types: the workspace rectangle, poses, shapes, and how numbers are
//! written in messages. A leaf below `geometry` and `model`: it knows no footprint and no
//! instance, so the geometry can take these types without depending on the instance that
//! is validated with it.

use std::f64::consts::PI;

pub use crate::reach::{Gripper, Reach};
use crate::tolerance::{ANGLE_TOLERANCE, MAX_COORDINATE, MIN_SPEED};

/// The rectangle `[0, width] x [0, height]` that every footprint must stay inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    /// Extent along x, in the user's length unit.
    pub width: f64,
    /// Extent along y, in the user's length unit.
    pub height: f64,
}

impl Workspace {
    /// The workspace-relative part of the tolerance: `1e-7 x max(width, height)` (see
    /// docs/formats.md). Tests on an instance use
    /// `Instance::tolerance`, which is also at most `1e-5 x` its smallest object.
    pub fn tolerance(&self) -> f64 {
        crate::tolerance::RELATIVE_TOLERANCE * self.width.max(self.height)
    }

    /// Area of the workspace.
    pub fn area(&self) -> f64 {
        self.width * self.height
    }
}

/// An SE(2) pose: the shape's reference point at `(x, y)`, turned counter-clockwise by `theta`
/// radians about it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// x of the reference point.
    pub x: f64,
    /// y of the reference point.
    pub y: f64,
    /// Counter-clockwise rotation in radians (any range).
    pub theta: f64,
}

impl Pose {
    /// A pose from its three numbers.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose { x, y, theta }
    }

    /// True when all three numbers are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// Same placement within `tol` in position and 1e-9 rad in angle (modulo 2 pi;
    /// the same angle tolerance as every test of the library).
    /// Rotational symmetry of the shape is deliberately ignored: a checker cannot know it.
    pub fn approx_eq(&self, other: &Pose, tol: f64) -> bool {
        (self.x - other.x).abs() <= tol
            && (self.y - other.y).abs() <= tol
            && angle_distance(self.theta, other.theta) <= ANGLE_TOLERANCE
    }
}

/// Distance between two angles on the circle, in `[0, pi]`.
pub fn angle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// An object's footprint in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A disc centred at the origin.
    Disc {
        /// Radius.
        radius: f64,
    },
    /// A rectangle centred at the origin.
    Rectangle {
        /// Side along the object's x axis.
        length: f64,
        /// Side along the object's y axis.
        width: f64,
    },
    /// An ellipse centred at the origin.
    Ellipse {
        /// Full axis along the object's x axis.
        length: f64,
        /// Full axis along the object's y axis.
        width: f64,
    },
    /// A simple polygon (convex or concave), vertices in order, either orientation.
    Polygon {
        /// At least three vertices in the object's frame.
        points: Vec<[f64; 2]>,
    },
}

impl Shape {
    /// The radius of a round shape (a disc, or an ellipse with equal axes), `None` for any
    /// other: the shapes whose footprint does not depend on the orientation.
    pub fn disc_radius(&self) -> Option<f64> {
        match *self {
            Shape::Disc { radius } => Some(radius),
            Shape::Ellipse { length, width } if length == width => Some(0.5 * length),
            _ => None,
        }
    }

    /// The kind's name as written in files (`disc`, `rectangle`, `ellipse`, `polygon`).
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Disc { .. } => "disc",
            Shape::Rectangle { .. } => "rectangle",
            Shape::Ellipse { .. } => "ellipse",
            Shape::Polygon { .. } => "polygon",
        }
    }

    /// True when turning the shape about its reference point changes nothing (a disc): its
    /// angle is then irrelevant to "at the goal" and to the plan.
    pub fn is_rotation_symmetric(&self) -> bool {
        matches!(self, Shape::Disc { .. })
    }

    /// The shape's smallest dimension: a disc's diameter, a rectangle's or ellipse's shorter
    /// side, a polygon's shorter bounding-box side (in its own frame).
    ///
    /// ```
    /// use trlb::Shape;
    /// assert_eq!(Shape::Rectangle { length: 4.0, width: 1.0 }.min_size(), 1.0);
    /// assert_eq!(Shape::Disc { radius: 2.0 }.min_size(), 4.0);
    /// ```
    pub fn min_size(&self) -> f64 {
        match self {
            Shape::Disc { radius } => 2.0 * radius,
            Shape::Rectangle { length, width } | Shape::Ellipse { length, width } => length.min(*width),
            Shape::Polygon { points } => {
                let span = |k: usize| {
                    let (lo, hi) = points
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                            (lo.min(p[k]), hi.max(p[k]))
                        });
                    hi - lo
                };
                span(0).min(span(1))
            }
        }
    }

    /// The width of the shape in its narrowest direction: what parallel jaws closing on it
    /// must span (a disc's diameter, a rectangle's or ellipse's shorter side, the narrowest
    /// width of a polygon's convex hull: the jaws close on the hull of a concave polygon).
    ///
    /// ```
    /// use trlb::Shape;
    /// let tri = Shape::Polygon { points: vec![[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]] };
    /// assert!((tri.narrowest_width() - 2.4).abs() < 1e-12); // the height onto the hypotenuse
    /// assert_eq!(Shape::Ellipse { length: 4.0, width: 1.0 }.narrowest_width(), 1.0);
    /// ```
    pub fn narrowest_width(&self) -> f64 {
        match self {
            Shape::Polygon { points } => crate::reach::narrowest_width(points),
            _ => self.min_size(),
        }
    }
}

/// A length for messages: six decimals, or scientific notation when huge (a footprint
/// placed at 1e308 must not print a 300-digit number).
pub fn display_length(x: f64) -> String {
    if x.abs() < 1e9 {
        format!("{x:.6}")
    } else {
        format!("{x:.6e}")
    }
}

/// A number for messages and names: its shortest form that reads back as the same f64 when
/// that is short (`0.5`, `1000`, `0.000000001`), else scientific notation (`5e-320`,
/// `1.5e300`), so a denormal or huge input never prints a 300-digit number.
pub fn display_number(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 20 {
        plain
    } else {
        format!("{x:e}")
    }
}

/// Default end-effector speed of an instance without a unit, length units per second: a
/// placeholder that keeps the model a plain number, never reported as a time (the
/// instance's `Instance::execution_time_known` is false, and `@time` is refused). With a
/// unit the default is [`DEFAULT_SPEED_M_S`] converted to the unit.
pub const DEFAULT_SPEED: f64 = 0.5;
/// Default end-effector speed in SI, metres per second (0.5 m/s = 500 mm/s in a millimetre
/// instance).
pub const DEFAULT_SPEED_M_S: f64 = 0.5;
/// Default duration of one pick, seconds.
pub const DEFAULT_PICK_S: f64 = 1.0;
/// Default duration of one place, seconds.
pub const DEFAULT_PLACE_S: f64 = 1.0;
/// Default duration of a direct hand-to-hand transfer between two arms (ours, issue 30),
/// seconds: the time both end effectors hold the object at the transfer point, as long as
/// one pick (the taker grasps, the giver lets go).
pub const DEFAULT_HANDOVER_S: f64 = 1.0;
/// Default height of the table top (the plane the objects stand on), length units: 0, so the
/// table top is the plane z = 0 of the trajectory and the MuJoCo scene.
pub const DEFAULT_TABLE_TOP: f64 = 0.0;
/// Default approach clearance as a fraction of the workspace's longer side (30 mm on a 0.6 m
/// table): far enough above the tallest object that a carried object never grazes one, short
/// enough that the vertical moves stay a small part of a pick.
pub const DEFAULT_CLEARANCE_FRACTION: f64 = 0.05;
/// An object's default height as a fraction of its footprint's smallest dimension (a disc of
/// radius r stands r high): squat enough to stand stably under gravity whatever its shape.
pub const DEFAULT_HEIGHT_FRACTION: f64 = 0.5;

/// The robot that executes a plan: where its end effector rests, how fast it moves, how long
/// a pick and a place take, where it reaches and what it can grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    /// The end effector's home position `(x, y)`, where the tour starts and ends (it may be
    /// outside the workspace: a robot usually stands beside the table).
    pub home: (f64, f64),
    /// Travel speed, length units per second (positive).
    pub speed: f64,
    /// Duration of one pick, seconds (0 or more).
    pub pick_s: f64,
    /// Duration of one place, seconds (0 or more).
    pub place_s: f64,
    /// True when `speed` was given (file, command line, caller), in the instance's unit per
    /// second; false when it is the default, which the instance derives from its unit
    /// ([`RobotModel::default_speed`]) and re-derives when the unit changes.
    pub speed_given: bool,
    /// Where the robot stands `(x, y)`: the centre of a [`Reach::Radius`] (it may be outside
    /// the workspace).
    pub base: (f64, f64),
    /// Where the end effector can grasp and release (every pose's reference point must be
    /// in it); [`Reach::Table`], the default, reaches everything.
    pub reach: Reach,
    /// The top-down gripper; [`Gripper::Suction`], the default, picks any object.
    pub gripper: Gripper,
    /// Height of the table top above the robot's z = 0, length units (finite; the objects
    /// stand on it). Used by the trajectory and the MuJoCo scene, not by planning.
    pub table_top: f64,
    /// Approach clearance, length units (positive): the gripper moves between actions with
    /// its tool point this far above the tallest object, and carries an object with the
    /// object's bottom this far above it. Used by the trajectory, not by planning.
    pub clearance: f64,
    /// The arms (ours, issue 30): empty for today's single arm, described by `home`, `base`,
    /// `reach`, `speed`, `pick_s` and `place_s` above; otherwise every arm with its own
    /// (see [`Arm`]), and the single-arm fields `home`, `base` and `reach` are unused.
    pub arms: Vec<Arm>,
    /// Smallest distance between two arms' end effectors (planar, tool points) at any time
    /// of a schedule, length units (0 or more). Used by schedules of several arms only.
    pub arm_separation: f64,
    /// Duration of a direct hand-to-hand transfer between two arms, seconds (0 or more; ours,
    /// issue 30): both arms hold the object at the transfer point this long, the giver lets go
    /// at its end (see `trlb::arms`). Used by schedules of several arms only.
    pub handover_s: f64,
}

/// Default smallest distance between two arms' end effectors as a fraction of the
/// workspace's longer side (30 mm on a 0.6 m table).
pub const DEFAULT_ARM_SEPARATION_FRACTION: f64 = 0.05;

/// One arm of a robot with several ([`RobotModel::arms`]): where it stands, rests and
/// reaches, and how fast it works. A field left `None` takes the robot's own value
/// ([`RobotModel::speed`], [`RobotModel::pick_s`], [`RobotModel::place_s`]), so the default
/// speed follows the instance's unit as the single arm's does.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    /// Where the arm stands: the centre of a [`Reach::Radius`].
    pub base: (f64, f64),
    /// Where its end effector rests at the start and returns at the end.
    pub home: (f64, f64),
    /// Where it grasps and releases.
    pub reach: Reach,
    /// Travel speed, length units per second; `None`: the robot's.
    pub speed: Option<f64>,
    /// Duration of one pick, seconds; `None`: the robot's.
    pub pick_s: Option<f64>,
    /// Duration of one place, seconds; `None`: the robot's.
    pub place_s: Option<f64>,
}

impl RobotModel {
    /// The default robot for `workspace`: home and base at the middle of its lower edge
    /// `(width / 2, 0)`, [`DEFAULT_SPEED`], [`DEFAULT_PICK_S`], [`DEFAULT_PLACE_S`],
    /// [`DEFAULT_HANDOVER_S`], reaching
    /// the whole table with a suction gripper, the table top at [`DEFAULT_TABLE_TOP`] and a
    /// clearance of [`DEFAULT_CLEARANCE_FRACTION`] of the workspace's longer side.
    pub fn default_for(workspace: &Workspace) -> RobotModel {
        RobotModel {
            home: (workspace.width / 2.0, 0.0),
            speed: DEFAULT_SPEED,
            pick_s: DEFAULT_PICK_S,
            place_s: DEFAULT_PLACE_S,
            speed_given: false,
            base: (workspace.width / 2.0, 0.0),
            reach: Reach::Table,
            gripper: Gripper::Suction,
            table_top: DEFAULT_TABLE_TOP,
            clearance: DEFAULT_CLEARANCE_FRACTION * workspace.width.max(workspace.height),
            arms: Vec::new(),
            arm_separation: DEFAULT_ARM_SEPARATION_FRACTION * workspace.width.max(workspace.height),
            handover_s: DEFAULT_HANDOVER_S,
        }
    }

    /// The default speed in an instance of `unit`, length units per second:
    /// [`DEFAULT_SPEED_M_S`] converted (500 in millimetres), or the placeholder
    /// [`DEFAULT_SPEED`] without a unit.
    pub fn default_speed(unit: Option<Unit>) -> f64 {
        unit.map_or(DEFAULT_SPEED, |u| DEFAULT_SPEED_M_S / u.metres())
    }

    /// The reach regions of the robot's arms with their bases, in arm order: the single
    /// arm's `(reach, base)` when [`RobotModel::arms`] is empty, else every arm's (borrowed:
    /// the planners ask this for every pose they test).
    pub fn reach_regions(&self) -> impl Iterator<Item = (&Reach, (f64, f64))> {
        let single = self.arms.is_empty().then_some((&self.reach, self.base));
        single
            .into_iter()
            .chain(self.arms.iter().map(|a| (&a.reach, a.base)))
    }

    /// True when some arm reaches every point ([`Reach::Table`]): nothing is out of the
    /// union of the arms' reaches, and the planners skip every reach test (the plans are
    /// those of a robot without a reach).
    pub fn reaches_everything(&self) -> bool {
        self.reach_regions().any(|(r, _)| r.is_table())
    }

    /// How far the point `(x, y)` lies outside the union of the arms' reaches: the smallest
    /// distance to one of them (0 when some arm reaches it).
    pub fn out_of_reach_by(&self, x: f64, y: f64) -> f64 {
        self.reach_regions()
            .map(|(r, base)| r.out_by(base, x, y))
            .fold(f64::INFINITY, f64::min)
    }

    /// The point of the union of the arms' reaches nearest to `(x, y)` (the point itself
    /// when reachable): the projection onto the nearest arm's region (the first on ties).
    pub fn nearest_reachable(&self, x: f64, y: f64) -> (f64, f64) {
        let mut best: Option<(f64, &Reach, (f64, f64))> = None;
        for (r, base) in self.reach_regions() {
            let by = r.out_by(base, x, y);
            if best.is_none_or(|b| by < b.0) {
                best = Some((by, r, base));
            }
        }
        best.map_or((x, y), |(_, r, base)| r.project(base, x, y))
    }

    /// The bounding box `[x_lo, x_hi, y_lo, y_hi]` of the union of the arms' reaches, `None`
    /// when some arm reaches everything ([`RobotModel::reaches_everything`]).
    pub fn reach_bounds(&self) -> Option<[f64; 4]> {
        let mut out: Option<[f64; 4]> = None;
        for (r, base) in self.reach_regions() {
            let b = r.bounds(base)?;
            out = Some(match out {
                None => b,
                Some(o) => [o[0].min(b[0]), o[1].max(b[1]), o[2].min(b[2]), o[3].max(b[3])],
            });
        }
        out
    }

    /// Why the model is unusable, if it is: a non-finite home, a speed that is not positive
    /// and finite, or a duration that is negative or not finite; or values whose figures
    /// could overflow: a home coordinate or a duration beyond [`MAX_COORDINATE`] (1e50), a
    /// speed below `MIN_SPEED` (1e-50). Within these bounds travel and execution time stay finite
    /// for any plan of fewer than 1e200 actions. The table top must be finite and the
    /// clearance positive and finite (both at most 1e50 in magnitude). Every arm of
    /// [`RobotModel::arms`] is checked alike (base, home, reach, and its speed and durations
    /// when given; messages start with `arm K: `), and the arm separation must be finite and
    /// at least 0.
    pub fn check(&self) -> Result<(), String> {
        self.check_reach()?;
        check_home(self.home)?;
        check_speed(self.speed)?;
        check_duration("pick time", self.pick_s)?;
        check_duration("place time", self.place_s)?;
        check_duration("handover time", self.handover_s)?;
        if !self.table_top.is_finite() || self.table_top.abs() > MAX_COORDINATE {
            return Err(format!(
                "table top {} must be finite and at most {MAX_COORDINATE:e} in magnitude",
                display_number(self.table_top)
            ));
        }
        if !(self.clearance.is_finite() && self.clearance > 0.0 && self.clearance <= MAX_COORDINATE) {
            return Err(format!(
                "clearance {} must be positive, finite and at most {MAX_COORDINATE:e}",
                display_number(self.clearance)
            ));
        }
        for (k, arm) in self.arms.iter().enumerate() {
            arm.check().map_err(|m| format!("arm {k}: {m}"))?;
        }
        if !(self.arm_separation.is_finite()
            && self.arm_separation >= 0.0
            && self.arm_separation <= MAX_COORDINATE)
        {
            return Err(format!(
                "arm separation {} must be finite, at least 0 and at most {MAX_COORDINATE:e}",
                display_number(self.arm_separation)
            ));
        }
        Ok(())
    }

    /// The base, reach and gripper part of [`RobotModel::check`]: a finite base within
    /// [`MAX_COORDINATE`], [`Reach::check`], [`Gripper::check`].
    fn check_reach(&self) -> Result<(), String> {
        check_base(self.base)?;
        self.reach.check()?;
        self.gripper.check()
    }
}

impl Arm {
    /// An arm standing at `base` with its home there, reaching `reach`, with the robot's
    /// speed and durations.
    ///
    /// ```
    /// use trlb::{Arm, Reach};
    /// let a = Arm::at((0.0, 5.0), Reach::Radius { min: 0.0, max: 8.0 });
    /// assert_eq!((a.home, a.speed), ((0.0, 5.0), None));
    /// ```
    pub fn at(base: (f64, f64), reach: Reach) -> Arm {
        Arm {
            base,
            home: base,
            reach,
            speed: None,
            pick_s: None,
            place_s: None,
        }
    }

    /// Why the arm is unusable, if it is: the single arm's rules of [`RobotModel::check`]
    /// for its base, home and reach, and for its speed and durations when it gives them.
    pub fn check(&self) -> Result<(), String> {
        check_base(self.base)?;
        self.reach.check()?;
        check_home(self.home)?;
        if let Some(v) = self.speed {
            check_speed(v)?;
        }
        if let Some(v) = self.pick_s {
            check_duration("pick time", v)?;
        }
        if let Some(v) = self.place_s {
            check_duration("place time", v)?;
        }
        Ok(())
    }
}

/// A base: finite and within [`MAX_COORDINATE`].
fn check_base((x, y): (f64, f64)) -> Result<(), String> {
    if !(x.is_finite() && y.is_finite() && x.abs().max(y.abs()) <= MAX_COORDINATE) {
        return Err(format!(
            "base ({}, {}) must be finite and at most {MAX_COORDINATE:e} in magnitude",
            display_number(x),
            display_number(y)
        ));
    }
    Ok(())
}

/// A home: finite and within [`MAX_COORDINATE`] (travel must stay finite).
fn check_home((x, y): (f64, f64)) -> Result<(), String> {
    if !(x.is_finite() && y.is_finite()) {
        return Err(format!(
            "home ({}, {}) must be finite",
            display_number(x),
            display_number(y)
        ));
    }
    if x.abs().max(y.abs()) > MAX_COORDINATE {
        return Err(format!(
            "home ({}, {}) is too far: coordinates must be at most {MAX_COORDINATE:e} in magnitude (travel must stay finite)",
            display_number(x),
            display_number(y)
        ));
    }
    Ok(())
}

/// A speed: positive, finite, at least `MIN_SPEED`.
fn check_speed(speed: f64) -> Result<(), String> {
    if !(speed.is_finite() && speed > 0.0) {
        return Err(format!(
            "speed {} must be positive and finite",
            display_number(speed)
        ));
    }
    if speed < MIN_SPEED {
        return Err(format!(
            "speed {} is too small: it must be at least {MIN_SPEED:e} (execution time must stay finite)",
            display_number(speed),
        ));
    }
    Ok(())
}

/// A pick or place duration `name`: finite, at least 0, at most [`MAX_COORDINATE`].
fn check_duration(name: &str, v: f64) -> Result<(), String> {
    if !(v.is_finite() && v >= 0.0) {
        return Err(format!(
            "{name} {} must be finite and at least 0",
            display_number(v)
        ));
    }
    if v > MAX_COORDINATE {
        return Err(format!(
            "{name} {} is too large: it must be at most {MAX_COORDINATE:e} s (execution time must stay finite)",
            display_number(v)
        ));
    }
    Ok(())
}

// The checks of the reach types live here, next to the robot's: they word their numbers
// with `display_number`, and `reach` stays below `types`.
impl Reach {
    /// Why the region is unusable, if it is: non-finite or negative radii, `max < min` or
    /// `max = 0`, a polygon of fewer than 3 vertices or with a non-finite one; every number at
    /// most [`MAX_COORDINATE`] in magnitude. (A polygon's simplicity is checked with the
    /// instance, by the geometry.)
    pub fn check(&self) -> Result<(), String> {
        let n = display_number;
        match self {
            Reach::Table => Ok(()),
            Reach::Radius { min, max } => {
                if !(min.is_finite() && max.is_finite() && *min >= 0.0 && *max > 0.0 && max >= min) {
                    return Err(format!(
                        "reach radii {} to {} are invalid: they must be finite, min at least 0 and max positive and at least min",
                        n(*min),
                        n(*max)
                    ));
                }
                if *max > MAX_COORDINATE {
                    return Err(format!(
                        "reach radius {} is too large: it must be at most {MAX_COORDINATE:e}",
                        n(*max)
                    ));
                }
                Ok(())
            }
            Reach::Polygon { points } => {
                if points.len() < 3 {
                    return Err(format!(
                        "reach polygon has {} vertices; it needs at least 3",
                        points.len()
                    ));
                }
                if let Some(p) = points.iter().find(|p| {
                    !(p[0].is_finite() && p[1].is_finite() && p[0].abs().max(p[1].abs()) <= MAX_COORDINATE)
                }) {
                    return Err(format!(
                        "reach polygon vertex ({}, {}) must be finite and at most {MAX_COORDINATE:e} in magnitude",
                        n(p[0]),
                        n(p[1])
                    ));
                }
                Ok(())
            }
        }
    }
}

impl Gripper {
    /// Why the gripper is unusable, if it is: an opening that is not positive and finite, or
    /// beyond [`MAX_COORDINATE`].
    pub fn check(&self) -> Result<(), String> {
        match *self {
            Gripper::Suction => Ok(()),
            Gripper::Parallel { opening } => {
                if opening.is_finite() && opening > 0.0 && opening <= MAX_COORDINATE {
                    Ok(())
                } else {
                    Err(format!(
                        "gripper opening {} must be positive, finite and at most {MAX_COORDINATE:e}",
                        display_number(opening)
                    ))
                }
            }
        }
    }
}

/// The length unit of an instance: how many metres one unit of its coordinates is. Without
/// one (the published benchmark files) lengths are plain numbers and no figure that needs a
/// unit (a robot time from the default speed, a length in metres) is reported.
///
/// ```
/// use trlb::Unit;
/// let mm: Unit = "mm".parse().unwrap();
/// assert_eq!(mm.metres(), 0.001);
/// assert_eq!("0.001".parse::<Unit>().unwrap().to_string(), "mm");
/// assert_eq!("0.0005".parse::<Unit>().unwrap().to_string(), "0.0005");
/// assert!("furlong".parse::<Unit>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    metres: f64,
}

/// The named units, with their metres: the names a file and `--unit` accept.
const NAMED_UNITS: [(&str, f64); 4] = [("m", 1.0), ("cm", 0.01), ("mm", 0.001), ("in", 0.0254)];

/// The range of metres per unit accepted (a picometre to a billion kilometres): beyond it
/// the figures in metres or the derived speed leave the ranges the robot model checks.
pub const UNIT_RANGE: (f64, f64) = (1e-12, 1e12);

impl Unit {
    /// Metres.
    pub const METRE: Unit = Unit { metres: 1.0 };
    /// Millimetres.
    pub const MILLIMETRE: Unit = Unit { metres: 0.001 };

    /// The unit of `metres` metres; refused unless finite and within [`UNIT_RANGE`].
    pub fn from_metres(metres: f64) -> Result<Unit, String> {
        if !(metres.is_finite() && metres >= UNIT_RANGE.0 && metres <= UNIT_RANGE.1) {
            return Err(format!(
                "unit {} must be a number of metres per unit between {:e} and {:e}",
                display_number(metres),
                UNIT_RANGE.0,
                UNIT_RANGE.1
            ));
        }
        Ok(Unit { metres })
    }

    /// Metres per unit.
    pub fn metres(&self) -> f64 {
        self.metres
    }

    /// `m`, `cm`, `mm` or `in` when the unit is one of them (exactly), else `None`.
    pub fn symbol(&self) -> Option<&'static str> {
        NAMED_UNITS
            .iter()
            .find(|(_, m)| *m == self.metres)
            .map(|(name, _)| *name)
    }
}

impl std::fmt::Display for Unit {
    /// The symbol, or the number of metres per unit.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.symbol() {
            Some(s) => f.write_str(s),
            None => f.write_str(&display_number(self.metres)),
        }
    }
}

impl std::str::FromStr for Unit {
    type Err = String;

    /// `m`, `cm`, `mm`, `in`, or a number of metres per unit.
    fn from_str(s: &str) -> Result<Unit, String> {
        let t = s.trim();
        if let Some((_, m)) = NAMED_UNITS.iter().find(|(name, _)| *name == t) {
            return Ok(Unit { metres: *m });
        }
        match t.parse::<f64>() {
            Ok(m) => Unit::from_metres(m),
            Err(_) => Err(format!(
                "unknown unit {s:?} (expected m, cm, mm, in or a number of metres per unit)"
            )),
        }
    }
}
