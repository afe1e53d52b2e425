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
//! - [`Budget`]: every limit of a run (time, expansions, nodes, iterations), checked by every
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
//! let config: PlannerConfig = trlb::config::DEFAULT_PLANNER.parse()?;
//! let out = trlb::solve(&inst, &config, 0, &Budget::with_time_limit(std::time::Duration::from_secs(5)))?;
//! assert_eq!(out.status, Status::Solved);
//! let plan = out.plan.unwrap();
//! assert_eq!((plan.stats.actions, plan.stats.buffers), (4, 1));
//! assert!(trlb::validate(&inst, &plan.actions).is_ok());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod auto;
mod baselines;
pub mod budget;
mod buffers;
pub mod config;
pub mod execution;
mod finish;
#[cfg(test)]
mod fixtures;
pub mod generate;
pub mod geometry;
pub mod graph;
mod inspect;
pub mod model;
pub mod plan;
pub mod primitive;
pub mod rng;
mod run;
mod scene;
mod search;
mod solve;
pub mod tolerance;
mod types;
pub mod validate;

pub use budget::Budget;
pub use config::{Baseline, BufferMethod, FALLBACK_AFTER_EXPANSIONS, HighLevel, PlannerConfig};
pub use execution::{Objective, RobotModel};
pub use inspect::{Inspection, inspect};
pub use model::{Arrangement, Instance, InstanceError, ObjectSpec, Side};
pub use plan::{Action, ActionKind, Improvement, Plan, Stats};
pub use rng::{Rng, rng_from_seed};
pub use run::Status;
pub use solve::{Outcome, SolveError, solve};
pub use types::{Pose, Shape, Workspace};
pub use validate::{Summary, Violation, validate};
