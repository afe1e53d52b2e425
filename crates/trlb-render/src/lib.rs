//! # trlb-render: SVG pictures of instances and plans
//!
//! Hand-written SVG (no dependencies but `trlb`), shared by the `trlb render` command (which
//! adds PNG, GIF and the HTML player on top) and the Python package's `render_svg`.
//!
//! - [`instance_svg`]: the instance, start footprints filled, goal footprints dashed in the
//!   same colour, ids, optional dependency-graph arrows;
//! - [`snapshot_svg`]: the arrangement after the first `k` actions of a plan;
//! - [`grid_svg`]: a grid of such snapshots (steps chosen by [`grid_steps`]);
//! - [`frame_svg`]: one animation frame, an object in the air ([`Moving`]);
//! - [`State`]: the arrangement during a plan; [`action_label`]: an action in words;
//! - [`gantt_svg`]: the Gantt chart of a schedule over several arms (issue 30), each arm in
//!   its [`arm_colour`].
//!
//! Numbers are written with at most 3 decimals ([`num`]), so the same input gives the same
//! bytes (the CLI's snapshot tests rely on it).
//!
//! ```
//! use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace};
//! let disc = ObjectSpec { id: 7, shape: Shape::Disc { radius: 1.0 },
//!     start: Pose::new(2.0, 2.0, 0.0), goal: Pose::new(8.0, 2.0, 0.0), weight: 1.0 };
//! let inst = Instance::new(None, Workspace { width: 10.0, height: 4.0 }, vec![disc]).unwrap();
//! let svg = trlb_render::instance_svg(&inst, &[], 400, trlb_render::Labels::Text);
//! assert!(svg.starts_with("<svg") && svg.contains(r#"class="goal" data-id="7""#));
//! ```
//!
//! Invariant: this crate only draws. It never plans, never validates and never changes a
//! plan: an invalid plan is drawn as given.
#![deny(missing_docs)]

mod digits;
mod gantt;
mod number;
mod state;
mod svg;

pub use gantt::{arm_colour, arm_rows, gantt_svg};
pub use number::num;
pub use state::{
    DEFAULT_PANEL_WIDTH, DEFAULT_WIDTH, MAX_PANELS, State, action_label, default_columns, grid_steps,
};
pub use svg::{Labels, Look, Moving, frame_svg, grid_svg, instance_svg, snapshot_svg};
