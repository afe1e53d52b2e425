//! The independent plan checker: replays a plan on an instance, the way an outside checker
//! would, sharing nothing with the planners but the overlap and containment kernels.
//!
//! It keeps its own bookkeeping and its own broad phase (a uniform grid of bounding boxes,
//! nothing like the planners' sort-and-sweep), so that a bug in the planners' broad phase or
//! bookkeeping cannot hide here. The grid below stays apart from the planners' shared index
//! (`geometry::grid::Grid`) on purpose: one bug in a shared grid would otherwise make the
//! planners and their checker miss the same overlap. Every pair whose boxes share a grid cell gets the exact
//! test, and two footprints that overlap always share a cell, so the grid only saves time.

use crate::budget::Budget;
use crate::geometry::{self, Footprint};
use crate::model::{Instance, Pose};
use crate::plan::{Action, ActionKind};

/// What is wrong with a plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ViolationReason {
    /// The action names an object index outside the instance.
    #[error("unknown object index {0}")]
    UnknownObject(usize),
    /// The target pose holds NaN or an infinity.
    #[error("target pose is not finite")]
    NonFinite,
    /// The placed footprint leaves the workspace.
    #[error("placed footprint sticks out of the workspace by {}", crate::model::display_length(*.by))]
    Outside {
        /// Excursion in length units.
        by: f64,
    },
    /// The target pose's reference point (the grasp point) is out of the robot's reach.
    #[error(
        "pose ({}, {}) is out of the robot's reach by {}",
        crate::model::display_number(*.x), crate::model::display_number(*.y), crate::model::display_length(*.by)
    )]
    OutOfReach {
        /// The pose's x.
        x: f64,
        /// The pose's y.
        y: f64,
        /// Distance to the reach region in length units.
        by: f64,
    },
    /// The placed footprint overlaps another object.
    #[error("placed footprint overlaps object {other} by {}", crate::model::display_length(*.depth))]
    Overlap {
        /// Id of the object hit.
        other: u64,
        /// Penetration depth.
        depth: f64,
    },
    /// `kind` says goal but the pose is not the goal, or the reverse.
    #[error(
        "kind is {} but the pose {} the object's goal",
        kind.as_str(),
        if *kind == ActionKind::Goal { "is not" } else { "is" }
    )]
    WrongKind {
        /// The kind written in the plan (the pose is the goal exactly when it is `Buffer`).
        kind: ActionKind,
    },
    /// A direct transfer ([`ActionKind::Handover`]) whose object the plan's next action does
    /// not move: a held object must be taken over at once.
    #[error("is a direct transfer (kind handover) but the plan's next action does not take its object over")]
    HandoverNotTaken,
    /// Objects not at their goal after the last action.
    #[error("after the last action, objects {} are not at their goal", id_list(.0))]
    NotAtGoal(Vec<u64>),
}

/// Ids for a message: `[1, 2, 3]`, the first ten and a count when there are more, so a
/// plan that leaves 2,000 objects off goal gives one short line.
fn id_list(ids: &[u64]) -> String {
    const SHOWN: usize = 10;
    let head: Vec<String> = ids.iter().take(SHOWN).map(u64::to_string).collect();
    if ids.len() > SHOWN {
        format!("[{}, ... and {} more]", head.join(", "), ids.len() - SHOWN)
    } else {
        format!("[{}]", head.join(", "))
    }
}

/// The first violation of a plan: where and what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", match (.action, .object) {
    (Some(a), Some(o)) => format!("action {a} (object {o}): {}", .reason),
    (Some(a), None) => format!("action {a}: {}", .reason),
    _ => format!("{}", .reason),
})]
pub struct Violation {
    /// Index of the offending action (`None` for a final-state violation).
    pub action: Option<usize>,
    /// Id of the moved object, when known.
    pub object: Option<u64>,
    /// What went wrong.
    pub reason: ViolationReason,
}

/// Facts about a valid plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Number of actions.
    pub actions: usize,
    /// Actions of kind buffer.
    pub buffers: usize,
    /// Ids of objects picked more than once.
    pub moved_more_than_once: Vec<u64>,
    /// Largest number of objects at neither their start nor their goal at once.
    pub running_buffer: usize,
}

/// Replays `actions` from the start arrangement and returns the first violation, or a
/// summary when every intermediate arrangement is feasible and the last one is the goal.
///
/// Complexity: about O(objects + actions x neighbours) narrow-phase tests, where neighbours
/// are the objects whose bounding boxes share a grid cell with the placed one (all objects in
/// the worst case, e.g. objects of very different sizes).
pub fn validate(instance: &Instance, actions: &[Action]) -> Result<Summary, Violation> {
    match replay(instance, actions, None) {
        Ok(r) => r,
        Err(TimedOut) => unreachable!("no budget, no time out"),
    }
}

/// The validator ran out of time before reaching a verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct TimedOut;

/// [`validate`] that gives up (`Err(TimedOut)`) once `budget` has expired: a plan whose
/// check cannot finish in time is not returned.
pub(crate) fn validate_within(
    instance: &Instance,
    actions: &[Action],
    budget: &Budget,
) -> Result<Result<Summary, Violation>, TimedOut> {
    replay(instance, actions, Some(budget))
}

fn replay(
    instance: &Instance,
    actions: &[Action],
    budget: Option<&Budget>,
) -> Result<Result<Summary, Violation>, TimedOut> {
    let mut r = Replay::new(instance);
    for (k, a) in actions.iter().enumerate() {
        // An action costs O(objects) tests: read the clock at every one.
        if budget.is_some_and(Budget::expired_precise) {
            return Err(TimedOut);
        }
        r.next_object = actions.get(k + 1).map(|n| n.object);
        if let Err(v) = r.step(k, a) {
            return Ok(Err(v));
        }
    }
    Ok(r.finish(actions.len()))
}

/// The state of a replay: where every object is, its footprint in the grid, and the counts
/// the [`Summary`] reports.
struct Replay<'a> {
    instance: &'a Instance,
    tol: f64,
    poses: Vec<Pose>,
    fps: Vec<Footprint>,
    grid: Grid,
    /// Per object, the last grid query that returned it (see [`Grid::near`]).
    stamp: Vec<usize>,
    picks: Vec<usize>,
    buffers: usize,
    /// Objects now at neither their start nor their goal, and the most there ever were.
    in_buffer: usize,
    running: usize,
    /// The object of the action after the one being checked (a held object's taker).
    next_object: Option<usize>,
}

impl<'a> Replay<'a> {
    /// Every object at its start.
    fn new(instance: &'a Instance) -> Self {
        let n = instance.len();
        let poses: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
        let fps: Vec<Footprint> = (0..n).map(|i| instance.footprint(i, poses[i])).collect();
        let mut grid = Grid::new(instance);
        for (i, f) in fps.iter().enumerate() {
            grid.insert(i, &f.aabb());
        }
        Replay {
            instance,
            tol: instance.tolerance(),
            poses,
            fps,
            grid,
            stamp: vec![usize::MAX; n],
            picks: vec![0; n],
            buffers: 0,
            in_buffer: 0,
            running: 0,
            next_object: None,
        }
    }

    /// Checks action `k` against the current state and, when it is valid, performs it.
    fn step(&mut self, k: usize, a: &Action) -> Result<(), Violation> {
        let fail = |object: Option<u64>, reason| Violation {
            action: Some(k),
            object,
            reason,
        };
        let objs = self.instance.objects();
        let i = a.object;
        if i >= objs.len() {
            return Err(fail(None, ViolationReason::UnknownObject(i)));
        }
        let id = objs[i].id;
        if !a.to.is_finite() {
            return Err(fail(Some(id), ViolationReason::NonFinite));
        }
        let held = a.kind == ActionKind::Handover;
        if held && self.next_object != Some(i) {
            return Err(fail(Some(id), ViolationReason::HandoverNotTaken));
        }
        // A disc's angle is irrelevant: at its goal position it is at its goal.
        let at_goal = self.instance.same_pose(i, &a.to, &objs[i].goal);
        if !held && (a.kind == ActionKind::Goal) != at_goal {
            return Err(fail(Some(id), ViolationReason::WrongKind { kind: a.kind }));
        }
        let f = self.instance.footprint(i, a.to);
        let by = geometry::outside_by(&f, &self.instance.workspace());
        // A held object is in the air: it may stick out over the table's edge.
        if !held && by > self.tol {
            return Err(fail(Some(id), ViolationReason::Outside { by }));
        }
        // Picks happen where an earlier action (or the start, checked with the instance) put
        // the object: checking every place checks every grasp.
        let by = self.instance.robot().out_of_reach_by(a.to.x, a.to.y);
        if by > self.tol {
            return Err(fail(
                Some(id),
                ViolationReason::OutOfReach {
                    x: a.to.x,
                    y: a.to.y,
                    by,
                },
            ));
        }
        self.grid.remove(i, &self.fps[i].aabb());
        if held {
            // Off the table until the next action (the taker's) places it: out of the grid,
            // its last pose on the table kept for the counts of that place.
            self.picks[i] += 1;
            return Ok(());
        }
        if let Some((other, depth)) = self.first_overlap(&f, k) {
            return Err(fail(Some(id), ViolationReason::Overlap { other, depth }));
        }
        self.place(i, a, f);
        Ok(())
    }

    /// The id of the lowest-indexed object (as a scan of all objects in order would report)
    /// that `f` overlaps, and the depth; grid query number `k`.
    fn first_overlap(&mut self, f: &Footprint, k: usize) -> Option<(u64, f64)> {
        let (fps, tol) = (&self.fps, self.tol);
        let j = self
            .grid
            .near(&f.aabb(), &mut self.stamp, k)
            .filter(|&j| geometry::overlaps(f, &fps[j], tol))
            .min()?;
        Some((self.instance.objects()[j].id, geometry::overlap_depth(f, &fps[j])))
    }

    /// Moves object `i` to `a.to` (footprint `f`, already checked) and counts the action.
    fn place(&mut self, i: usize, a: &Action, f: Footprint) {
        let o = &self.instance.objects()[i];
        let off =
            |p: &Pose| !self.instance.same_pose(i, p, &o.start) && !self.instance.same_pose(i, p, &o.goal);
        if a.kind == ActionKind::Buffer {
            self.buffers += 1;
        }
        if off(&self.poses[i]) {
            self.in_buffer -= 1;
        }
        if off(&a.to) {
            self.in_buffer += 1;
        }
        self.running = self.running.max(self.in_buffer);
        self.picks[i] += 1;
        self.poses[i] = a.to;
        self.grid.insert(i, &f.aabb());
        self.fps[i] = f;
    }

    /// The verdict after the last of `actions` actions: every object must be at its goal.
    fn finish(self, actions: usize) -> Result<Summary, Violation> {
        let objs = self.instance.objects();
        let n = objs.len();
        let missing: Vec<u64> = (0..n)
            .filter(|&i| !self.instance.same_pose(i, &self.poses[i], &objs[i].goal))
            .map(|i| objs[i].id)
            .collect();
        if !missing.is_empty() {
            return Err(Violation {
                action: None,
                object: None,
                reason: ViolationReason::NotAtGoal(missing),
            });
        }
        Ok(Summary {
            actions,
            buffers: self.buffers,
            moved_more_than_once: (0..n)
                .filter(|&i| self.picks[i] > 1)
                .map(|i| objs[i].id)
                .collect(),
            running_buffer: self.running,
        })
    }
}

/// A uniform grid over the workspace: each cell lists the objects whose bounding box touches
/// it. Boxes beyond the workspace are clamped to the border cells (the same clamping for
/// every box, so two boxes with a common point still share the cell of that point).
struct Grid {
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<usize>>,
}

impl Grid {
    fn new(instance: &Instance) -> Grid {
        let ws = instance.workspace();
        let n = instance.len().max(1);
        let mean_diameter = (0..instance.len())
            .map(|i| 2.0 * instance.shape_geometry(i).bounding_radius())
            .sum::<f64>()
            / n as f64;
        // At most about 4 cells per object, whatever the sizes.
        let floor = (ws.width * ws.height / (4.0 * n as f64)).sqrt();
        let cell = mean_diameter.max(floor);
        let count = |len: f64| ((len / cell).ceil() as usize).clamp(1, 4 * n + 1);
        let (nx, ny) = if cell.is_finite() && cell > 0.0 {
            (count(ws.width), count(ws.height))
        } else {
            (1, 1)
        };
        Grid {
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }

    fn range(&self, b: &crate::geometry::Aabb) -> (usize, usize, usize, usize) {
        let at = |v: f64, len: usize| {
            let c = (v / self.cell).floor();
            if c.is_nan() || c < 0.0 {
                0
            } else {
                (c as usize).min(len - 1)
            }
        };
        (
            at(b.min[0], self.nx),
            at(b.max[0], self.nx),
            at(b.min[1], self.ny),
            at(b.max[1], self.ny),
        )
    }

    fn insert(&mut self, i: usize, b: &crate::geometry::Aabb) {
        let (x0, x1, y0, y1) = self.range(b);
        for y in y0..=y1 {
            for x in x0..=x1 {
                self.cells[y * self.nx + x].push(i);
            }
        }
    }

    fn remove(&mut self, i: usize, b: &crate::geometry::Aabb) {
        let (x0, x1, y0, y1) = self.range(b);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = &mut self.cells[y * self.nx + x];
                if let Some(k) = c.iter().position(|&j| j == i) {
                    c.swap_remove(k);
                }
            }
        }
    }

    /// Objects sharing a cell with `b`, each once (`stamp` marks those seen in query `q`).
    fn near<'a>(
        &'a self,
        b: &crate::geometry::Aabb,
        stamp: &'a mut [usize],
        q: usize,
    ) -> impl Iterator<Item = usize> + 'a {
        let (x0, x1, y0, y1) = self.range(b);
        (y0..=y1)
            .flat_map(move |y| (x0..=x1).map(move |x| y * self.nx + x))
            .flat_map(move |c| self.cells[c].iter().copied())
            .filter(move |&j| std::mem::replace(&mut stamp[j], q) != q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_id_lists_are_cut_in_messages() {
        assert_eq!(id_list(&[1]), "[1]");
        let many: Vec<u64> = (0..2000).collect();
        assert_eq!(
            id_list(&many),
            "[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, ... and 1990 more]"
        );
    }
    use crate::model::{ObjectSpec, Shape, Workspace};

    /// Two unit discs that swap places in a 10 x 4 workspace.
    fn swap() -> Instance {
        let disc = |id, sx, gx| ObjectSpec {
            id,
            shape: Shape::Disc { radius: 1.0 },
            start: Pose::new(sx, 2.0, 0.0),
            goal: Pose::new(gx, 2.0, 0.0),
            weight: 1.0,
        };
        Instance::new(
            None,
            Workspace {
                width: 10.0,
                height: 4.0,
            },
            vec![disc(7, 2.0, 5.0), disc(9, 5.0, 2.0)],
        )
        .unwrap()
    }

    fn act(object: usize, x: f64, y: f64, kind: ActionKind) -> Action {
        Action {
            object,
            to: Pose::new(x, y, 0.0),
            kind,
        }
    }

    use ActionKind::{Buffer, Goal};

    fn check(actions: &[Action]) -> Result<Summary, Violation> {
        validate(&swap(), actions)
    }

    #[test]
    fn a_buffer_out_of_reach_is_refused_with_action_and_object() {
        // The robot reaches x <= 6 of the 10 x 4 table: a buffer at (8, 2) is out of reach.
        let mut robot = swap().robot().clone();
        robot.reach = crate::types::Reach::Polygon {
            points: vec![[0.0, 0.0], [6.0, 0.0], [6.0, 4.0], [0.0, 4.0]],
        };
        let inst = swap().with_robot(robot).unwrap();
        let plan = |bx: f64, by: f64| {
            vec![
                act(1, bx, by, Buffer),
                act(0, 5.0, 2.0, Goal),
                act(1, 2.0, 2.0, Goal),
            ]
        };
        let v = validate(&inst, &plan(8.0, 2.0)).unwrap_err();
        assert_eq!(v.action, Some(0));
        assert_eq!(v.object, Some(9));
        assert!(matches!(v.reason, ViolationReason::OutOfReach { by, .. } if (by - 2.0).abs() < 1e-12));
        assert_eq!(
            v.to_string(),
            "action 0 (object 9): pose (8, 2) is out of the robot's reach by 2.000000"
        );
        // The same plan is valid for the robot that reaches the table.
        assert!(validate(&swap(), &plan(8.0, 2.0)).is_ok());
    }

    #[test]
    fn valid_swap_through_a_buffer() {
        let s = check(&[
            act(0, 8.5, 2.0, Buffer),
            act(1, 2.0, 2.0, Goal),
            act(0, 5.0, 2.0, Goal),
        ])
        .unwrap();
        assert_eq!((s.actions, s.buffers, s.running_buffer), (3, 1, 1));
        assert_eq!(s.moved_more_than_once, vec![7]);
    }

    #[test]
    fn each_violation_is_reported_with_its_action_and_object() {
        let cases: Vec<(Vec<Action>, Option<usize>, ViolationReason)> = vec![
            // Object 9 placed on object 7's start while 7 is still there.
            (
                vec![act(1, 2.5, 2.0, Buffer)],
                Some(0),
                ViolationReason::Overlap { other: 7, depth: 1.5 },
            ),
            // Outside the workspace by 0.5.
            (
                vec![act(0, 9.5, 2.0, Buffer)],
                Some(0),
                ViolationReason::Outside { by: 0.5 },
            ),
            // Left off its goal.
            (
                vec![act(0, 8.5, 2.0, Buffer), act(1, 2.0, 2.0, Goal)],
                None,
                ViolationReason::NotAtGoal(vec![7]),
            ),
            (
                vec![act(5, 8.5, 2.0, Buffer)],
                Some(0),
                ViolationReason::UnknownObject(5),
            ),
            (
                vec![act(0, f64::NAN, 2.0, Buffer)],
                Some(0),
                ViolationReason::NonFinite,
            ),
            (
                vec![act(0, 8.5, 2.0, Goal)],
                Some(0),
                ViolationReason::WrongKind { kind: Goal },
            ),
        ];
        for (plan, action, reason) in cases {
            let v = check(&plan).unwrap_err();
            assert_eq!(v.action, action, "{v}");
            match (&v.reason, &reason) {
                (
                    ViolationReason::Overlap { other: a, depth: d },
                    ViolationReason::Overlap { other: b, depth: e },
                ) => {
                    assert_eq!(a, b);
                    assert!((d - e).abs() < 1e-9, "{d} vs {e}");
                }
                (ViolationReason::Outside { by: a }, ViolationReason::Outside { by: b }) => {
                    assert!((a - b).abs() < 1e-9)
                }
                (got, want) => assert_eq!(got, want),
            }
        }
    }

    #[test]
    fn touching_is_allowed_and_messages_name_the_object() {
        // Disc 7 touching disc 9's start exactly (centres 2 apart) is not an overlap.
        let ok = check(&[act(0, 7.0, 2.0, Buffer)]).unwrap_err();
        assert!(matches!(ok.reason, ViolationReason::NotAtGoal(_)));
        let v = check(&[act(1, 2.5, 2.0, Buffer)]).unwrap_err();
        assert_eq!(
            v.to_string(),
            "action 0 (object 9): placed footprint overlaps object 7 by 1.500000"
        );
    }

    #[test]
    fn a_disc_at_its_goal_is_there_whatever_its_angle() {
        let turned = |a: Action, theta: f64| Action {
            to: Pose::new(a.to.x, a.to.y, theta),
            ..a
        };
        let s = check(&[
            turned(act(0, 8.5, 2.0, Buffer), 1.0),
            turned(act(1, 2.0, 2.0, Goal), 2.5),
            turned(act(0, 5.0, 2.0, Goal), -0.7),
        ])
        .unwrap();
        assert_eq!(s.actions, 3);
        // A turned rectangle at its goal position is not at its goal.
        let rect = Instance::new(
            None,
            Workspace {
                width: 10.0,
                height: 4.0,
            },
            vec![ObjectSpec {
                id: 1,
                shape: Shape::Rectangle {
                    length: 2.0,
                    width: 1.0,
                },
                start: Pose::new(2.0, 2.0, 0.0),
                goal: Pose::new(6.0, 2.0, 0.0),
                weight: 1.0,
            }],
        )
        .unwrap();
        let v = validate(&rect, &[turned(act(0, 6.0, 2.0, Goal), 0.5)]).unwrap_err();
        assert!(matches!(v.reason, ViolationReason::WrongKind { .. }), "{v}");
    }

    #[test]
    fn the_grid_finds_the_same_first_overlap_as_a_scan() {
        // Many small discs in a row, one big disc dropped onto several of them: the lowest
        // index hit is reported, as a scan over all objects would.
        let mut objects: Vec<ObjectSpec> = (0..40)
            .map(|k| ObjectSpec {
                id: 100 + k,
                shape: Shape::Disc { radius: 0.4 },
                start: Pose::new(0.5 + k as f64, 0.5, 0.0),
                goal: Pose::new(0.5 + k as f64, 1.5, 0.0),
                weight: 1.0,
            })
            .collect();
        objects.push(ObjectSpec {
            id: 7,
            shape: Shape::Disc { radius: 3.0 },
            start: Pose::new(20.0, 6.0, 0.0),
            goal: Pose::new(30.0, 6.0, 0.0),
            weight: 1.0,
        });
        let inst = Instance::new(
            None,
            Workspace {
                width: 40.0,
                height: 10.0,
            },
            objects,
        )
        .unwrap();
        let v = validate(&inst, &[act(40, 12.2, 3.0, Buffer)]).unwrap_err();
        assert!(v.to_string().contains("overlaps object 110"), "{v}");
    }
}
