//! The arrangement during a plan, actions in words, and the layout defaults of pictures.

use trlb::{Action, ActionKind, Instance, Pose};

use crate::number::num;

/// Default width of a picture in pixels.
pub const DEFAULT_WIDTH: u32 = 800;
/// Default width of one panel of a grid of steps, in pixels.
pub const DEFAULT_PANEL_WIDTH: u32 = 300;
/// Grids show at most this many panels; longer plans are sampled evenly (first and last kept).
pub const MAX_PANELS: usize = 36;

/// The steps shown in a grid: all of `0..=n` when they fit in `max` panels, else `max`
/// evenly spaced ones including 0 and n.
pub fn grid_steps(n: usize, max: usize) -> Vec<usize> {
    if n < max {
        return (0..=n).collect();
    }
    let mut steps: Vec<usize> = (0..max).map(|i| (i * n + (max - 1) / 2) / (max - 1)).collect();
    steps.dedup();
    steps
}

/// Default number of columns of a grid of `panels` panels: about its square root.
pub fn default_columns(panels: usize) -> usize {
    (panels as f64).sqrt().ceil() as usize
}

/// The arrangement during a plan: every object's pose and whether it sits at a buffer.
#[derive(Debug, Clone)]
pub struct State {
    /// Pose of every object (by index).
    pub poses: Vec<Pose>,
    /// True for objects whose last placement was a buffer.
    pub at_buffer: Vec<bool>,
}

impl State {
    /// The start arrangement.
    pub fn start(inst: &Instance) -> State {
        State {
            poses: inst.objects().iter().map(|o| o.start).collect(),
            at_buffer: vec![false; inst.len()],
        }
    }

    /// The arrangement after the first `k` actions.
    ///
    /// # Panics
    /// When `k > actions.len()` or an action's object is not an index of `inst`.
    pub fn after(inst: &Instance, actions: &[Action], k: usize) -> State {
        let mut s = State::start(inst);
        for a in &actions[..k] {
            s.apply(a);
        }
        s
    }

    /// Executes one action.
    pub fn apply(&mut self, a: &Action) {
        self.poses[a.object] = a.to;
        self.at_buffer[a.object] = a.kind == ActionKind::Buffer;
    }

    /// True when object `i` is at its goal pose ([`Instance::same_pose`]: within the
    /// instance's tolerance, a disc at any angle).
    pub fn at_goal(&self, inst: &Instance, i: usize) -> bool {
        inst.same_pose(i, &self.poses[i], &inst.objects()[i].goal)
    }
}

/// What action `k` (1-based) does, in words: `Action 3/8: object 4 to buffer at (1.5, 2, 0)`;
/// step 0 is the start. Shared by the SVG captions and the CLI's HTML player, so both say the same.
pub fn action_label(inst: &Instance, actions: &[Action], k: usize) -> String {
    if k == 0 {
        return format!("Start arrangement: no action yet ({} in the plan)", actions.len());
    }
    let a = &actions[k - 1];
    format!(
        "Action {k}/{}: object {} to {} at ({}, {}, {})",
        actions.len(),
        inst.objects()[a.object].id,
        a.kind.as_str(),
        num(a.to.x),
        num(a.to.y),
        num(a.to.theta)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_steps_keep_first_and_last() {
        assert_eq!(grid_steps(3, 36), vec![0, 1, 2, 3]);
        let s = grid_steps(100, 36);
        assert_eq!(s.len(), 36);
        assert_eq!((s[0], s[35]), (0, 100));
        assert!(s.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(grid_steps(35, 36).len(), 36);
    }

    #[test]
    fn default_columns_are_about_the_square_root() {
        for (panels, cols) in [(1, 1), (2, 2), (4, 2), (5, 3), (36, 6)] {
            assert_eq!(default_columns(panels), cols, "{panels}");
        }
    }

    #[test]
    fn a_disc_is_at_its_goal_at_any_angle_a_rectangle_is_not() {
        use trlb::{ObjectSpec, Shape, Workspace};
        let obj = |id, shape| ObjectSpec {
            id,
            shape,
            start: Pose::new(2.0 + 4.0 * id as f64, 2.0, 0.0),
            goal: Pose::new(2.0 + 4.0 * id as f64, 6.0, 0.0),
            weight: 1.0,
        };
        let ws = Workspace {
            width: 10.0,
            height: 8.0,
        };
        let objects = vec![
            obj(0, Shape::Disc { radius: 1.0 }),
            obj(
                1,
                Shape::Rectangle {
                    length: 1.0,
                    width: 1.0,
                },
            ),
        ];
        let inst = Instance::new(None, ws, objects).unwrap();
        let mut s = State::start(&inst);
        assert!(!s.at_goal(&inst, 0));
        for (object, x) in [(0, 2.0), (1, 6.0)] {
            s.apply(&Action {
                object,
                to: Pose::new(x, 6.0, 1.0),
                kind: ActionKind::Goal,
            });
        }
        assert!(s.at_goal(&inst, 0));
        assert!(!s.at_goal(&inst, 1));
    }
}
