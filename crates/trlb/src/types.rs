//! The problem's plain types: the workspace rectangle, poses, shapes, and how numbers are
//! written in messages. A leaf below `geometry` and `model`: it knows no footprint and no
//! instance, so the geometry can take these types without depending on the instance that
//! is validated with it.

use std::f64::consts::PI;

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

/// Default end-effector speed: length units (metres in a metre instance) per second.
pub const DEFAULT_SPEED: f64 = 0.5;
/// Default duration of one pick, seconds.
pub const DEFAULT_PICK_S: f64 = 1.0;
/// Default duration of one place, seconds.
pub const DEFAULT_PLACE_S: f64 = 1.0;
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
/// a pick and a place take.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// Height of the table top above the robot's z = 0, length units (finite; the objects
    /// stand on it). Used by the trajectory and the MuJoCo scene, not by planning.
    pub table_top: f64,
    /// Approach clearance, length units (positive): the gripper moves between actions with
    /// its tool point this far above the tallest object, and carries an object with the
    /// object's bottom this far above it. Used by the trajectory, not by planning.
    pub clearance: f64,
}

impl RobotModel {
    /// The default robot for `workspace`: home at the middle of its lower edge
    /// `(width / 2, 0)`, [`DEFAULT_SPEED`], [`DEFAULT_PICK_S`], [`DEFAULT_PLACE_S`], the
    /// table top at [`DEFAULT_TABLE_TOP`] and a clearance of [`DEFAULT_CLEARANCE_FRACTION`]
    /// of the workspace's longer side.
    pub fn default_for(workspace: &Workspace) -> RobotModel {
        RobotModel {
            home: (workspace.width / 2.0, 0.0),
            speed: DEFAULT_SPEED,
            pick_s: DEFAULT_PICK_S,
            place_s: DEFAULT_PLACE_S,
            table_top: DEFAULT_TABLE_TOP,
            clearance: DEFAULT_CLEARANCE_FRACTION * workspace.width.max(workspace.height),
        }
    }

    /// Why the model is unusable, if it is: a non-finite home, a speed that is not positive
    /// and finite, or a duration that is negative or not finite; or values whose figures
    /// could overflow: a home coordinate or a duration beyond [`MAX_COORDINATE`] (1e50), a
    /// speed below `MIN_SPEED` (1e-50). Within these bounds travel and execution time stay finite
    /// for any plan of fewer than 1e200 actions. The table top must be finite and the
    /// clearance positive and finite (both at most 1e50 in magnitude).
    pub fn check(&self) -> Result<(), String> {
        let (x, y) = self.home;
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
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(format!(
                "speed {} must be positive and finite",
                display_number(self.speed)
            ));
        }
        if self.speed < MIN_SPEED {
            return Err(format!(
                "speed {} is too small: it must be at least {MIN_SPEED:e} (execution time must stay finite)",
                display_number(self.speed),
            ));
        }
        for (name, v) in [("pick time", self.pick_s), ("place time", self.place_s)] {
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
        }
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
        Ok(())
    }
}
