//! The problem: a rectangular workspace, objects with a shape, a start and a goal pose.
//!
//! An [`Instance`] is validated completely when it is built; one that exists is a feasible
//! TORO instance (every footprint inside the workspace, no two start or two goal footprints
//! overlapping), so nothing downstream re-checks it.

use std::collections::HashMap;
use std::sync::Arc;

use crate::geometry::{self, Footprint, ShapeGeometry};
pub(crate) use crate::types::{
    Pose, RobotModel, Shape, Unit, Workspace, angle_distance, display_length, display_number,
};

/// One object of an instance, as given by the user.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectSpec {
    /// User-visible id, unique in the instance.
    pub id: u64,
    /// Footprint in the object's frame.
    pub shape: Shape,
    /// Pose in the start arrangement.
    pub start: Pose,
    /// Pose in the goal arrangement.
    pub goal: Pose,
    /// Cost of one action on this object for the `weighted` objective (heteTORO's effort or
    /// risk): positive and finite; 1 when the input does not say.
    pub weight: f64,
}

/// Which of the two given arrangements an error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The start arrangement.
    Start,
    /// The goal arrangement.
    Goal,
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Side::Start => "start",
            Side::Goal => "goal",
        })
    }
}

/// The largest instance accepted; larger ones are refused rather than planned for hours.
pub const MAX_OBJECTS: usize = 100_000;

/// Why an instance is not a valid TORO instance. Every variant names the object(s).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InstanceError {
    /// Workspace sides must be finite and positive.
    #[error(
        "workspace {} x {} is invalid: sides must be finite and positive",
        display_number(*.width),
        display_number(*.height)
    )]
    BadWorkspace {
        /// Given width.
        width: f64,
        /// Given height.
        height: f64,
    },
    /// The workspace is so large that squared distances would overflow.
    #[error(
        "workspace {} x {}: coordinates too large to compute with (sides at most {:e})",
        display_length(*.width), display_length(*.height), crate::tolerance::MAX_COORDINATE
    )]
    WorkspaceTooLarge {
        /// Given width.
        width: f64,
        /// Given height.
        height: f64,
    },
    /// An object is so small relative to the workspace that coordinates cannot resolve it.
    #[error(
        "object {id}: coordinates too large to compute with: the workspace's longer side {} is more than {:e} times the object's size {}",
        display_length(*.side), 1.0 / crate::tolerance::MIN_RELATIVE_SIZE, display_length(*.size)
    )]
    TooSmallForWorkspace {
        /// Object id.
        id: u64,
        /// The object's smallest dimension.
        size: f64,
        /// The workspace's longer side.
        side: f64,
    },
    /// No objects at all.
    #[error("instance has no objects")]
    Empty,
    /// More objects than [`MAX_OBJECTS`].
    #[error("instance has {count} objects; the limit is {limit}")]
    TooLarge {
        /// Objects given.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// Two objects share an id.
    #[error("duplicate object id {id}")]
    DuplicateId {
        /// The repeated id.
        id: u64,
    },
    /// A pose holds NaN or an infinity.
    #[error("object {id}: {side} pose has a non-finite number")]
    NonFinitePose {
        /// Object id.
        id: u64,
        /// Which pose.
        side: Side,
    },
    /// A weight that is not positive and finite.
    #[error("object {id}: weight {} is invalid: it must be positive and finite", display_number(*.weight))]
    BadWeight {
        /// Object id.
        id: u64,
        /// Given weight.
        weight: f64,
    },
    /// A weight so large that weighted action counts could overflow.
    #[error(
        "object {id}: weight {} is too large: weights must be at most {:e} (weighted action counts must stay finite)",
        display_number(*.weight), crate::tolerance::MAX_COORDINATE
    )]
    WeightTooLarge {
        /// Object id.
        id: u64,
        /// Given weight.
        weight: f64,
    },
    /// A height that is not positive and finite.
    #[error("object {id}: height {} is invalid: it must be positive and finite", display_number(*.height))]
    BadHeight {
        /// Object id.
        id: u64,
        /// Given height.
        height: f64,
    },
    /// A height beyond the coordinate bound.
    #[error(
        "object {id}: height {} is too large: heights must be at most {:e}",
        display_number(*.height), crate::tolerance::MAX_COORDINATE
    )]
    HeightTooLarge {
        /// Object id.
        id: u64,
        /// Given height.
        height: f64,
    },
    /// Not one height per object (a caller's list of the wrong length).
    #[error("{given} heights given for {objects} objects")]
    HeightCount {
        /// Heights given.
        given: usize,
        /// Objects of the instance.
        objects: usize,
    },
    /// The robot model is unusable (see [`RobotModel::check`]).
    #[error("robot: {reason}")]
    BadRobot {
        /// What is wrong.
        reason: String,
    },
    /// A start or goal pose out of the robot's reach: its reference point (the grasp point)
    /// is outside the reach region by more than the tolerance.
    #[error(
        "object {id}: {side} pose ({}, {}) is out of the robot's reach by {}",
        display_number(*.x), display_number(*.y), display_length(*.by)
    )]
    OutOfReach {
        /// Object id.
        id: u64,
        /// Which arrangement.
        side: Side,
        /// The pose's reference point.
        x: f64,
        /// The pose's reference point.
        y: f64,
        /// Distance to the reach region, in length units.
        by: f64,
    },
    /// An object wider, in its narrowest direction, than the parallel gripper opens.
    #[error(
        "object {id}: {kind} {} wide at its narrowest is too wide for the parallel gripper's opening {}",
        display_number(*.width), display_number(*.opening)
    )]
    TooWideToGrasp {
        /// Object id.
        id: u64,
        /// Shape kind.
        kind: &'static str,
        /// The shape's narrowest width ([`Shape::narrowest_width`]).
        width: f64,
        /// The gripper's opening.
        opening: f64,
    },
    /// The shape is unusable (non-finite or non-positive size, bad polygon).
    #[error("object {id}: invalid {kind}: {reason}")]
    BadShape {
        /// Object id.
        id: u64,
        /// Shape kind.
        kind: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A footprint leaves the workspace.
    #[error("object {id}: {side} footprint sticks out of the workspace by {}", display_length(*.by))]
    Outside {
        /// Object id.
        id: u64,
        /// Which arrangement.
        side: Side,
        /// How far it sticks out, in length units.
        by: f64,
    },
    /// Two footprints of one arrangement overlap.
    #[error(
        "objects {a} and {b} overlap in the {side} arrangement (penetration depth {})",
        display_length(*.depth)
    )]
    Overlap {
        /// First object id.
        a: u64,
        /// Second object id.
        b: u64,
        /// Which arrangement.
        side: Side,
        /// Penetration depth in length units.
        depth: f64,
    },
}

/// A validated TORO instance. Objects are addressed by their index `0..len()` inside the
/// library and by their id in files and messages.
#[derive(Debug, Clone)]
pub struct Instance {
    name: Option<String>,
    workspace: Workspace,
    objects: Vec<ObjectSpec>,
    geometry: Vec<Arc<ShapeGeometry>>,
    tol: f64,
    /// id -> index, built once: plans and files address objects by id on every action.
    index: HashMap<u64, usize>,
    /// The robot that executes plans (travel and execution-time figures, objectives).
    robot: RobotModel,
    /// Metres per length unit, when known (docs/formats.md, "Units").
    unit: Option<Unit>,
    /// Per object: its start may stand for its goal (see [`Instance::at_target`]).
    start_is_goal: Vec<bool>,
    /// Per object: the height given by the input, `None` for the default
    /// ([`Instance::height`]). Empty when no height was given (the common case).
    heights: Vec<Option<f64>>,
}

/// `min(workspace part, object part)`, see [`Instance::tolerance`].
fn instance_tolerance(workspace: &Workspace, objects: &[ObjectSpec]) -> f64 {
    let smallest = objects
        .iter()
        .map(|o| o.shape.min_size())
        .fold(f64::INFINITY, f64::min);
    workspace
        .tolerance()
        .min(crate::tolerance::OBJECT_RELATIVE_TOLERANCE * smallest)
}

impl Instance {
    /// Validates and builds an instance.
    ///
    /// Checks, in this order: workspace, object count, ids, finite poses, shapes, containment of
    /// every start and goal footprint, pairwise overlaps in the start and in the goal
    /// arrangement. The first failure is returned.
    ///
    /// ```
    /// use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace};
    /// let disc = |id, sx, gx| ObjectSpec { id, shape: Shape::Disc { radius: 1.0 },
    ///     start: Pose::new(sx, 2.0, 0.0), goal: Pose::new(gx, 2.0, 0.0), weight: 1.0 };
    /// let ws = Workspace { width: 10.0, height: 4.0 };
    /// assert!(Instance::new(None, ws, vec![disc(0, 2.0, 5.0), disc(1, 5.0, 8.0)]).is_ok());
    /// assert!(Instance::new(None, ws, vec![disc(0, 2.0, 5.0), disc(1, 2.5, 8.0)]).is_err());
    /// ```
    pub fn new(
        name: Option<String>,
        workspace: Workspace,
        objects: Vec<ObjectSpec>,
    ) -> Result<Instance, InstanceError> {
        check_workspace(&workspace)?;
        check_objects(&objects)?;
        let geometry = shape_geometries(&workspace, &objects)?;
        let index = objects.iter().enumerate().map(|(k, o)| (o.id, k)).collect();
        let tol = instance_tolerance(&workspace, &objects);
        let inst = Instance {
            name,
            workspace,
            objects,
            geometry,
            tol,
            index,
            robot: RobotModel::default_for(&workspace),
            unit: None,
            start_is_goal: Vec::new(),
            heights: Vec::new(),
        };
        inst.check_placements()?;
        let start_is_goal = inst.starts_that_are_goals();
        Ok(Instance {
            start_is_goal,
            ..inst
        })
    }

    /// Per object, whether its start may stand for its goal: the two are the same pose
    /// ([`Instance::same_pose`]) and, with every such object left at its start (or at its
    /// goal) and every other object at its goal (or start), no two footprints overlap. An
    /// object within the tolerance of its goal whose start still overlaps another object's goal
    /// must move ("at its goal" and "overlaps" are one notion). Objects whose start is their
    /// goal bit for bit never overlap; the others are dropped until the mixed arrangements are
    /// free (two broad-phase sweeps a round, only when such objects exist).
    fn starts_that_are_goals(&self) -> Vec<bool> {
        let mut keep: Vec<bool> = (0..self.len())
            .map(|i| self.same_pose(i, &self.objects[i].start, &self.objects[i].goal))
            .collect();
        let inexact = |i: usize| !self.exact_pose(i, &self.objects[i].start, &self.objects[i].goal);
        if !(0..self.len()).any(|i| keep[i] && inexact(i)) {
            return keep;
        }
        let pose = |i: usize, side: Side| match side {
            Side::Start => self.objects[i].start,
            Side::Goal => self.objects[i].goal,
        };
        let mut changed = true;
        while changed {
            changed = false;
            for (stay, rest) in [(Side::Start, Side::Goal), (Side::Goal, Side::Start)] {
                let fps: Vec<Footprint> = (0..self.len())
                    .map(|i| self.footprint(i, pose(i, if keep[i] { stay } else { rest })))
                    .collect();
                // Only pairs of a kept and a moving object can overlap (the others are pairs
                // of one given arrangement).
                for (a, b) in geometry::all_pairs(&fps, self.tol).0 {
                    for k in [a, b] {
                        if keep[k] && keep[a] != keep[b] {
                            keep[k] = false;
                            changed = true;
                        }
                    }
                }
            }
        }
        keep
    }

    /// Object `index` at `a` and at `b` is the same placement bit for bit (a disc's angle
    /// ignored).
    fn exact_pose(&self, index: usize, a: &Pose, b: &Pose) -> bool {
        a.x == b.x && a.y == b.y && (a.theta == b.theta || self.objects[index].shape.is_rotation_symmetric())
    }

    /// Every object inside the workspace and no two overlapping, in the start and in the goal.
    fn check_placements(&self) -> Result<(), InstanceError> {
        for side in [Side::Start, Side::Goal] {
            let fps = self.footprints(side);
            for (i, f) in fps.iter().enumerate() {
                let by = geometry::outside_by(f, &self.workspace);
                if by > self.tol {
                    return Err(InstanceError::Outside {
                        id: self.objects[i].id,
                        side,
                        by,
                    });
                }
            }
            let (pairs, _) = geometry::all_pairs(&fps, self.tol);
            if let Some(&(a, b)) = pairs.iter().min() {
                return Err(InstanceError::Overlap {
                    a: self.objects[a].id,
                    b: self.objects[b].id,
                    side,
                    depth: geometry::overlap_depth(&fps[a], &fps[b]),
                });
            }
        }
        Ok(())
    }

    /// The robot model plans are measured with (travel, execution time): the default for the
    /// workspace unless [`Instance::with_robot`] set one.
    pub fn robot(&self) -> &RobotModel {
        &self.robot
    }

    /// This instance with `robot` as its robot model, checked by [`RobotModel::check`] (and
    /// a reach polygon must be simple, like a shape's); then every object must be graspable
    /// by the gripper ([`InstanceError::TooWideToGrasp`]) and its start and goal reachable
    /// ([`InstanceError::OutOfReach`], see [`Instance::reaches`]). A robot whose speed is not
    /// `speed_given` gets the default speed of the instance's unit
    /// ([`RobotModel::default_speed`]) whatever its `speed` says.
    ///
    /// ```
    /// use trlb::{Instance, InstanceError, ObjectSpec, Pose, Reach, Shape, Workspace};
    /// let o = ObjectSpec { id: 4, shape: Shape::Disc { radius: 1.0 },
    ///     start: Pose::new(2.0, 2.0, 0.0), goal: Pose::new(8.0, 2.0, 0.0), weight: 1.0 };
    /// let inst = Instance::new(None, Workspace { width: 10.0, height: 4.0 }, vec![o]).unwrap();
    /// let mut robot = inst.robot().clone();
    /// (robot.base, robot.reach) = ((0.0, 0.0), Reach::Radius { min: 0.0, max: 6.0 });
    /// let e = inst.with_robot(robot).unwrap_err();
    /// assert!(matches!(e, InstanceError::OutOfReach { id: 4, .. }), "{e}");
    /// ```
    pub fn with_robot(mut self, mut robot: RobotModel) -> Result<Instance, InstanceError> {
        if !robot.speed_given {
            robot.speed = RobotModel::default_speed(self.unit);
        }
        robot
            .check()
            .map_err(|reason| InstanceError::BadRobot { reason })?;
        // Each arm's reach polygon must be simple, like a shape (the single arm's unprefixed).
        let several = !robot.arms.is_empty();
        for (k, (reach, _)) in robot.reach_regions().enumerate() {
            if let crate::types::Reach::Polygon { points } = reach {
                ShapeGeometry::new(&Shape::Polygon {
                    points: points.clone(),
                })
                .map_err(|e| InstanceError::BadRobot {
                    reason: if several {
                        format!("arm {k}: invalid reach polygon: {e}")
                    } else {
                        format!("invalid reach polygon: {e}")
                    },
                })?;
            }
        }
        self.robot = robot;
        self.check_robot_fits()?;
        Ok(self)
    }

    /// The length unit of the instance's coordinates, when known.
    pub fn unit(&self) -> Option<Unit> {
        self.unit
    }

    /// This instance with its lengths in `unit` (or of no known unit): the robot's default
    /// speed follows (0.5 m/s is 500 mm/s); a speed given stays the number it is, in the
    /// instance's unit per second.
    pub fn with_unit(mut self, unit: Option<Unit>) -> Instance {
        self.unit = unit;
        if !self.robot.speed_given {
            self.robot.speed = RobotModel::default_speed(unit);
        }
        self
    }

    /// True when plans' execution times can be reported: the robot's speed was given, or
    /// the instance has a unit to convert the default speed into. Without either the
    /// placeholder speed ([`crate::types::DEFAULT_SPEED`] units per second) orders plans
    /// but gives no time.
    pub fn execution_time_known(&self) -> bool {
        self.robot.speed_given || self.unit.is_some()
    }

    /// Every object graspable by the gripper, every start and goal reachable.
    fn check_robot_fits(&self) -> Result<(), InstanceError> {
        if let crate::types::Gripper::Parallel { opening } = self.robot.gripper {
            for o in &self.objects {
                let width = o.shape.narrowest_width();
                if width > opening + self.tol {
                    return Err(InstanceError::TooWideToGrasp {
                        id: o.id,
                        kind: o.shape.kind(),
                        width,
                        opening,
                    });
                }
            }
        }
        if self.robot.reaches_everything() {
            return Ok(());
        }
        for side in [Side::Start, Side::Goal] {
            for o in &self.objects {
                let p = match side {
                    Side::Start => o.start,
                    Side::Goal => o.goal,
                };
                let by = self.robot.out_of_reach_by(p.x, p.y);
                if by > self.tol {
                    return Err(InstanceError::OutOfReach {
                        id: o.id,
                        side,
                        x: p.x,
                        y: p.y,
                        by,
                    });
                }
            }
        }
        Ok(())
    }

    /// True when the robot reaches `pose`: its reference point (the grasp point: a disc's,
    /// rectangle's or ellipse's centre, a polygon's origin) lies in the reach region of some
    /// arm within [`Instance::tolerance`]. Always true with the default
    /// [`crate::types::Reach::Table`] (or any arm reaching the table).
    pub fn reaches(&self, pose: &Pose) -> bool {
        self.robot.reaches_everything() || self.robot.out_of_reach_by(pose.x, pose.y) <= self.tol
    }

    /// This instance with per-object heights, in object order: `Some(h)` an object's height
    /// (positive, finite, at most 1e50), `None` its default ([`Instance::height`]). Heights
    /// do not change planning (objects are lifted over each other); they are the third
    /// dimension of the trajectory and the MuJoCo scene.
    ///
    /// ```
    /// use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace};
    /// let o = |id, x| ObjectSpec { id, shape: Shape::Disc { radius: 1.0 },
    ///     start: Pose::new(x, 2.0, 0.0), goal: Pose::new(x, 2.0, 0.0), weight: 1.0 };
    /// let inst = Instance::new(None, Workspace { width: 10.0, height: 4.0 }, vec![o(0, 2.0), o(1, 5.0)]).unwrap();
    /// let inst = inst.with_heights(vec![Some(3.0), None]).unwrap();
    /// assert_eq!((inst.height(0), inst.height(1)), (3.0, 1.0)); // default: half of 2
    /// assert_eq!(inst.tallest(), 3.0);
    /// let err = inst.with_heights(vec![Some(0.0), None]).unwrap_err().to_string();
    /// assert_eq!(err, "object 0: height 0 is invalid: it must be positive and finite");
    /// ```
    pub fn with_heights(mut self, heights: Vec<Option<f64>>) -> Result<Instance, InstanceError> {
        if heights.len() != self.len() {
            return Err(InstanceError::HeightCount {
                given: heights.len(),
                objects: self.len(),
            });
        }
        for (o, h) in self.objects.iter().zip(&heights) {
            match *h {
                Some(height) if !(height.is_finite() && height > 0.0) => {
                    return Err(InstanceError::BadHeight { id: o.id, height });
                }
                Some(height) if height > crate::tolerance::MAX_COORDINATE => {
                    return Err(InstanceError::HeightTooLarge { id: o.id, height });
                }
                _ => {}
            }
        }
        self.heights = if heights.iter().all(Option::is_none) {
            Vec::new()
        } else {
            heights
        };
        Ok(self)
    }

    /// The height object `index` was given, `None` when it has the default.
    pub fn given_height(&self, index: usize) -> Option<f64> {
        self.heights.get(index).copied().flatten()
    }

    /// Object `index`'s height, length units: the given one, else
    /// [`crate::types::DEFAULT_HEIGHT_FRACTION`] (one half) of its footprint's smallest
    /// dimension ([`Shape::min_size`]: a disc of radius r stands r high).
    pub fn height(&self, index: usize) -> f64 {
        self.given_height(index)
            .unwrap_or_else(|| crate::types::DEFAULT_HEIGHT_FRACTION * self.objects[index].shape.min_size())
    }

    /// The tallest object's height (the approach clearance is measured from it).
    pub fn tallest(&self) -> f64 {
        (0..self.len()).map(|i| self.height(i)).fold(0.0, f64::max)
    }

    /// The length tolerance of every test on this instance (overlap, excursion, "same
    /// position"): `min(1e-7 x max(width, height), 1e-5 x smallest object size)`, so that it
    /// stays far below every object whatever the workspace's aspect ratio, and scales with
    /// the unit (docs/formats.md, "Units, angles and tolerances").
    ///
    /// ```
    /// use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace};
    /// let o = ObjectSpec { id: 0, shape: Shape::Disc { radius: 50.0 },
    ///     start: Pose::new(100.0, 100.0, 0.0), goal: Pose::new(300.0, 100.0, 0.0), weight: 1.0 };
    /// let tall = Instance::new(None, Workspace { width: 1000.0, height: 1e9 }, vec![o]).unwrap();
    /// assert!((tall.tolerance() - 1e-3).abs() < 1e-15); // not 100 = 1e-7 x 1e9
    /// ```
    pub fn tolerance(&self) -> f64 {
        self.tol
    }

    /// True when object `index` at `a` and at `b` is the same placement: positions within
    /// [`Instance::tolerance`], angles within 1e-9 rad (modulo 2 pi) unless the
    /// shape is rotation-symmetric (a disc), whose angle is irrelevant.
    pub fn same_pose(&self, index: usize, a: &Pose, b: &Pose) -> bool {
        if self.objects[index].shape.is_rotation_symmetric() {
            (a.x - b.x).abs() <= self.tol && (a.y - b.y).abs() <= self.tol
        } else {
            a.approx_eq(b, self.tol)
        }
    }

    /// True when object `index` at `pose` needs no action to be at `target`: the planners'
    /// notion of "at its target" (objects for which it holds are not vertices of the
    /// dependency graph, and a move between two such poses is a no-op the clean-up drops).
    /// It holds for the same pose bit for bit (a disc's angle ignored) and between the
    /// object's start and goal when they are the same pose within the tolerance *and* the start
    /// overlaps no footprint the others take at their goals (and the goal none of their
    /// starts). Then it implies [`Instance::same_pose`], so a plan never leaves an object where
    /// the validator would find it in the way.
    ///
    /// ```
    /// use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace};
    /// let disc = |id, s: (f64, f64), g: (f64, f64)| ObjectSpec { id,
    ///     shape: Shape::Disc { radius: 10.0 }, start: Pose::new(s.0, s.1, 0.0),
    ///     goal: Pose::new(g.0, g.1, 0.0), weight: 1.0 };
    /// let ws = Workspace { width: 100.0, height: 100.0 };
    /// // Object 1's start is its goal within the tolerance 1e-5, but it overlaps object 0's
    /// // goal by 1.5e-5: it must move.
    /// let inst = Instance::new(None, ws, vec![disc(0, (20.0, 20.0), (69.999985, 50.0)),
    ///     disc(1, (50.0, 50.0), (49.999991, 50.0))]).unwrap();
    /// let o = &inst.objects()[1];
    /// assert!(inst.same_pose(1, &o.start, &o.goal));
    /// assert!(!inst.at_target(1, &o.start, &o.goal));
    /// ```
    pub fn at_target(&self, index: usize, pose: &Pose, target: &Pose) -> bool {
        if self.exact_pose(index, pose, target) {
            return true;
        }
        let o = &self.objects[index];
        self.start_is_goal[index]
            && ((*pose == o.start && *target == o.goal) || (*pose == o.goal && *target == o.start))
    }

    /// The box `b` = `[x_lo, x_hi, y_lo, y_hi]` of admissible reference points narrowed to
    /// the bounding box of the arms' reaches ([`RobotModel::reach_bounds`]), so that samplers
    /// draw where the robot can reach; `b` itself when some arm reaches the table or when the
    /// two boxes are disjoint (nothing there is reachable: the caller's reach test refuses
    /// every sample).
    pub(crate) fn reach_box(&self, b: [f64; 4]) -> [f64; 4] {
        let Some(r) = self.robot.reach_bounds() else {
            return b;
        };
        let c = [b[0].max(r[0]), b[1].min(r[1]), b[2].max(r[2]), b[3].min(r[3])];
        if c[0] <= c[1] && c[2] <= c[3] { c } else { b }
    }

    /// Optional free-text name.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The workspace.
    pub fn workspace(&self) -> Workspace {
        self.workspace
    }

    /// The objects, in index order.
    pub fn objects(&self) -> &[ObjectSpec] {
        &self.objects
    }

    /// Number of objects.
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    /// Always false: an instance has at least one object.
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// Index of the object with user id `id` (a map lookup).
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.index.get(&id).copied()
    }

    /// Precomputed geometry (convex parts, area) of object `index`'s shape.
    pub fn shape_geometry(&self, index: usize) -> &ShapeGeometry {
        &self.geometry[index]
    }

    /// Footprint of object `index` placed at `pose`.
    pub fn footprint(&self, index: usize, pose: Pose) -> Footprint {
        Footprint::new(&self.geometry[index], pose)
    }

    /// The start (or goal) arrangement.
    pub fn arrangement(&self, side: Side) -> Arrangement {
        Arrangement(
            self.objects
                .iter()
                .map(|o| match side {
                    Side::Start => o.start,
                    Side::Goal => o.goal,
                })
                .collect(),
        )
    }

    /// Footprints of every object in the start (or goal) arrangement.
    pub fn footprints(&self, side: Side) -> Vec<Footprint> {
        let arr = self.arrangement(side);
        arr.iter()
            .enumerate()
            .map(|(i, &p)| self.footprint(i, p))
            .collect()
    }

    /// Density: total footprint area over workspace area.
    pub fn density(&self) -> f64 {
        self.geometry.iter().map(|g| g.area()).sum::<f64>() / self.workspace.area()
    }
}

/// Finite, positive sides, not beyond the largest coordinate.
fn check_workspace(workspace: &Workspace) -> Result<(), InstanceError> {
    let Workspace { width, height } = *workspace;
    if !(width.is_finite() && height.is_finite() && width > 0.0 && height > 0.0) {
        return Err(InstanceError::BadWorkspace { width, height });
    }
    if width.max(height) > crate::tolerance::MAX_COORDINATE {
        return Err(InstanceError::WorkspaceTooLarge { width, height });
    }
    Ok(())
}

/// At least one object, at most [`MAX_OBJECTS`], ids distinct.
fn check_objects(objects: &[ObjectSpec]) -> Result<(), InstanceError> {
    if objects.is_empty() {
        return Err(InstanceError::Empty);
    }
    if objects.len() > MAX_OBJECTS {
        return Err(InstanceError::TooLarge {
            count: objects.len(),
            limit: MAX_OBJECTS,
        });
    }
    let mut ids: Vec<u64> = objects.iter().map(|o| o.id).collect();
    ids.sort_unstable();
    if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
        return Err(InstanceError::DuplicateId { id: w[0] });
    }
    Ok(())
}

/// Each object's validated shape geometry, after checking that its poses are finite and its
/// weight positive; then that no object is too small for the workspace (the tolerance would
/// drown in rounding).
fn shape_geometries(
    workspace: &Workspace,
    objects: &[ObjectSpec],
) -> Result<Vec<Arc<ShapeGeometry>>, InstanceError> {
    let mut geometry = Vec::with_capacity(objects.len());
    for o in objects {
        for (side, p) in [(Side::Start, o.start), (Side::Goal, o.goal)] {
            if !p.is_finite() {
                return Err(InstanceError::NonFinitePose { id: o.id, side });
            }
        }
        if !(o.weight.is_finite() && o.weight > 0.0) {
            return Err(InstanceError::BadWeight {
                id: o.id,
                weight: o.weight,
            });
        }
        if o.weight > crate::tolerance::MAX_COORDINATE {
            return Err(InstanceError::WeightTooLarge {
                id: o.id,
                weight: o.weight,
            });
        }
        let g = ShapeGeometry::new(&o.shape).map_err(|e| InstanceError::BadShape {
            id: o.id,
            kind: o.shape.kind(),
            reason: e.to_string(),
        })?;
        geometry.push(Arc::new(g));
    }
    let side = workspace.width.max(workspace.height);
    if let Some(o) = objects
        .iter()
        .find(|o| o.shape.min_size() < crate::tolerance::MIN_RELATIVE_SIZE * side)
    {
        return Err(InstanceError::TooSmallForWorkspace {
            id: o.id,
            size: o.shape.min_size(),
            side,
        });
    }
    Ok(geometry)
}

/// One pose per object, indexed like the instance's objects.
///
/// ```
/// use trlb::{Arrangement, Pose};
/// let a = Arrangement::new(vec![Pose::new(1.0, 2.0, 0.0), Pose::new(3.0, 4.0, 0.5)]);
/// assert_eq!((a.len(), a.pose(1).theta), (2, 0.5));
/// assert_eq!(a.iter().map(|p| p.x).sum::<f64>(), 4.0);
/// assert_eq!(a.into_poses()[0], Pose::new(1.0, 2.0, 0.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Arrangement(Vec<Pose>);

impl Arrangement {
    /// The arrangement with `poses[i]` for object `i`.
    pub fn new(poses: Vec<Pose>) -> Self {
        Arrangement(poses)
    }

    /// Pose of object `index` (panics when out of range, like slice indexing).
    pub fn pose(&self, index: usize) -> Pose {
        self.0[index]
    }

    /// All poses, indexed by object.
    pub fn poses(&self) -> &[Pose] {
        &self.0
    }

    /// The poses in object order.
    pub fn iter(&self) -> std::slice::Iter<'_, Pose> {
        self.0.iter()
    }

    /// The poses, by value.
    pub fn into_poses(self) -> Vec<Pose> {
        self.0
    }

    /// Number of poses.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True when there are no poses.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Places object `index` at `pose`.
    pub(crate) fn set(&mut self, index: usize, pose: Pose) {
        self.0[index] = pose;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(id: u64, r: f64, x: f64, y: f64) -> ObjectSpec {
        ObjectSpec {
            id,
            shape: Shape::Disc { radius: r },
            start: Pose::new(x, y, 0.0),
            goal: Pose::new(x, y, 0.0),
            weight: 1.0,
        }
    }

    #[test]
    fn coordinates_too_large_are_refused_with_the_bound() {
        // Two discs of radius 1e155 overlapping by 1e155: squared distances would overflow.
        let ws = Workspace {
            width: 1e157,
            height: 1e157,
        };
        let e = Instance::new(
            None,
            ws,
            vec![disc(0, 1e155, 2e155, 2e155), disc(1, 1e155, 3e155, 2e155)],
        )
        .unwrap_err();
        assert!(matches!(e, InstanceError::WorkspaceTooLarge { .. }), "{e}");
        assert!(
            e.to_string().contains("coordinates too large to compute with"),
            "{e}"
        );
        assert!(e.to_string().contains("1e50"), "{e}");
        // A valid L polygon scaled by 1e160 is not "folding back on itself".
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let big = l.iter().map(|p| [p[0] * 1e160, p[1] * 1e160]).collect();
        let o = ObjectSpec {
            id: 5,
            shape: Shape::Polygon { points: big },
            start: Pose::new(5.0, 5.0, 0.0),
            goal: Pose::new(5.0, 5.0, 0.0),
            weight: 1.0,
        };
        let ws = Workspace {
            width: 10.0,
            height: 10.0,
        };
        let e = Instance::new(None, ws, vec![o]).unwrap_err().to_string();
        assert!(
            e.starts_with("object 5: invalid polygon: coordinates too large to compute with"),
            "{e}"
        );
        // Just inside the bound is fine.
        let ws = Workspace {
            width: 1e50,
            height: 1e50,
        };
        assert!(
            Instance::new(
                None,
                ws,
                vec![disc(0, 1e48, 2e48, 2e48), disc(1, 1e48, 5e48, 2e48)]
            )
            .is_ok()
        );
        let e = Instance::new(
            None,
            ws,
            vec![disc(0, 1e48, 2e48, 2e48), disc(1, 1e48, 3e48, 2e48)],
        )
        .unwrap_err();
        assert!(matches!(e, InstanceError::Overlap { .. }), "{e}");
    }

    #[test]
    fn objects_are_found_by_id() {
        let ws = Workspace {
            width: 100.0,
            height: 10.0,
        };
        let objs = vec![
            disc(42, 1.0, 5.0, 5.0),
            disc(7, 1.0, 10.0, 5.0),
            disc(u64::MAX, 1.0, 15.0, 5.0),
        ];
        let inst = Instance::new(None, ws, objs).unwrap();
        assert_eq!(inst.index_of(42), Some(0));
        assert_eq!(inst.index_of(7), Some(1));
        assert_eq!(inst.index_of(u64::MAX), Some(2));
        assert_eq!(inst.index_of(8), None);
    }

    #[test]
    fn an_object_too_small_for_its_workspace_is_refused() {
        let ws = Workspace {
            width: 1e12,
            height: 10.0,
        };
        let e = Instance::new(None, ws, vec![disc(3, 1.0, 5.0, 5.0)]).unwrap_err();
        assert!(
            matches!(e, InstanceError::TooSmallForWorkspace { id: 3, .. }),
            "{e}"
        );
        assert!(
            e.to_string()
                .contains("object 3: coordinates too large to compute with"),
            "{e}"
        );
    }
}
