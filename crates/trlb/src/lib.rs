//! # trlb: tabletop rearrangement with lazy buffers
//!
//! A planner for TORO with internal buffers (Gao et al., "Fast High-Quality Tabletop
//! Rearrangement in Bounded Workspace", ICRA 2022): move many objects on a bounded table from
//! a start to a goal arrangement with overhand pick-n-place, buffers inside the workspace.
//!
//! Brief overview of the principal types:
//! - [`Instance`]: a validated problem (workspace, objects with [`Shape`], start and goal
//!   [`Pose`]); it cannot exist invalid.
//! - [`PlannerConfig`]: a planner, named like the paper (`"RBM-SP-BST-PP"`), our extensions
//!   as `+name` suffixes (`"RBM-SP-BST+near+repair+fallback"`, the default), with its knobs.
//! - [`solve`] returns an [`Outcome`]: a [`Status`] and, when solved, a [`Plan`] of
//!   [`Action`]s with [`Stats`]; every plan has passed [`validate`].
//! - [`Budget`]: every limit of a run (time, cancellation by a [`CancelToken`], expansions,
//!   nodes, collision tests, iterations) and the meter they are counted on, checked by every
//!   search through one call.
//!
//! ```
//! use trlb::{Budget, Instance, ObjectSpec, PlannerConfig, Pose, Shape, Status, Workspace};
//! // Three discs in a cycle: each goal is where the next disc starts.
//! let disc = |id, sx: f64, gx: f64| ObjectSpec {
//!     id,
//!     shape: Shape::Disc { radius: 1.0 },
//!     start: Pose::new(sx, 3.0, 0.0),
//!     goal: Pose::new(gx, 3.0, 0.0),
//!     weight: 1.0,
//! };
//! let ws = Workspace { width: 10.0, height: 6.0 };
//! let inst = Instance::new(None, ws, vec![disc(0, 2.0, 4.2), disc(1, 4.2, 6.4), disc(2, 6.4, 2.0)])?;
//! let config: PlannerConfig = trlb::DEFAULT_PLANNER.parse()?;
//! let out = trlb::solve(&inst, &config, 0, &Budget::with_time_limit(std::time::Duration::from_secs(5)))?;
//! assert_eq!(out.status, Status::Solved);
//! let plan = out.plan.unwrap();
//! assert_eq!((plan.stats.actions, plan.stats.buffers), (4, 1));
//! assert!(trlb::validate(&inst, &plan.actions).is_ok());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod arms;
mod auto;
// Every module is private; the crate root re-exports the API. Seven modules are public as
// groups of an API of their own (each exposes only that API): `generate` (instance
// generators), `geometry` (shapes, footprints, overlap tests), `graph` (dependency graphs,
// SCCs, the lower bound), `primitive` (primitive plans with external buffers),
// `execution` (the robot model and a plan's travel and execution time) and `motion` (a
// plan's gripper waypoints in metres, timed by the robot model); `arms` (schedules over
// several arms, their validator) is the seventh.
mod baselines;
mod budget;
mod buffers;
mod config;
pub mod execution;
mod finish;
#[cfg(test)]
mod fixtures;
pub mod generate;
pub mod geometry;
pub mod graph;
mod inspect;
mod model;
pub mod motion;
mod plan;
mod precedence;
pub mod primitive;
mod reach;
mod rng;
mod run;
mod scene;
mod search;
mod solve;
mod tolerance;
mod travel;
mod types;
mod validate;

pub use budget::{Budget, CancelToken, Limit, Work};
pub use config::{
    AutoConfig, Baseline, BaselineConfig, BufferMethod, ConfigError, ConfigProblem, DEFAULT_PLANNER,
    FALLBACK_AFTER_EXPANSIONS, FIXED_PIPELINE_PLANNER, HighLevel, OPTIMAL_PLANNER, PLANNER_FAMILIES,
    PlannerConfig, SearchEffort, TrlbConfig,
};
pub use execution::{Arm, Gripper, Objective, Reach, RobotModel};
pub use inspect::{Inspection, inspect};
pub use model::{Arrangement, Instance, InstanceError, MAX_OBJECTS, ObjectSpec, Side};
pub use plan::{Action, ActionKind, Improvement, Plan, Stats, peak_rss_bytes};
pub use rng::{Rng, rng_from_seed};
pub use run::{Status, UnknownStatus};
pub use scene::dependency_graph;
pub use solve::{Outcome, SolveError, solve};
pub use types::{Pose, Shape, UNIT_RANGE, Unit, Workspace, angle_distance, display_number};
pub use validate::{Summary, Violation, ViolationReason, validate};
