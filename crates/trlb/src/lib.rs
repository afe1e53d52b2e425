//! # trlb: tabletop rearrangement with lazy buffers
//!
//! A planner for TORO with internal buffers (Gao et al., "Fast High-Quality Tabletop
//! Rearrangement in Bounded Workspace", ICRA 2022).
#![deny(missing_docs)]

mod baselines;
pub mod budget;
mod buffers;
pub mod config;
pub mod generate;
pub mod geometry;
pub mod graph;
mod inspect;
pub mod model;
pub mod plan;
pub mod primitive;
pub mod rng;
mod scene;
pub(crate) mod search;
pub mod validate;

pub use budget::Budget;
pub use config::{BufferMethod, HighLevel, PlannerConfig};
pub use inspect::{Inspection, inspect};
pub use model::{Arrangement, Instance, InstanceError, ObjectSpec, Pose, Shape, Side, Workspace};
pub use plan::{Action, ActionKind, Plan, Stats};
pub use rng::{Rng, rng_from_seed};
pub use search::{FALLBACK_AFTER_EXPANSIONS, Outcome, SolveError, Status, solve};
pub use validate::{Summary, Violation, validate};
