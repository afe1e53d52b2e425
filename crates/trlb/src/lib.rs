//! # trlb: tabletop rearrangement with lazy buffers
//!
//! A planner for TORO with internal buffers (Gao et al., "Fast High-Quality Tabletop
//! Rearrangement in Bounded Workspace", ICRA 2022).
#![deny(missing_docs)]

pub mod budget;
pub mod geometry;
pub mod graph;
pub mod model;
pub mod plan;
pub mod primitive;
pub mod rng;

pub use budget::Budget;
pub use model::{Arrangement, Instance, InstanceError, ObjectSpec, Pose, Shape, Side, Workspace};
pub use plan::{Action, ActionKind, Plan, Stats};
pub use rng::{Rng, rng_from_seed};
