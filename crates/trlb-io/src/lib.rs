//! # trlb-io: the file formats of trlb
//!
//! - `trlb-instance/1` instances: [`instance_from_json`], [`instance_to_json`];
//! - `trlb-plan/1` plans: [`plan_to_json`], [`plan_from_json`], [`read_plan_file`], and their
//!   schedules over several arms ([`plan_and_schedule_from_json`], [`schedule_from_json`],
//!   [`read_plan_and_schedule`]);
//! - importers of the published benchmark files: TRLB arrangement pairs
//!   ([`trlb_pair_from_json`]) and heteTORO instances ([`hetetoro_from_json`]);
//! - the CLI's `INSTANCE` argument: [`load_instance`];
//! - a plan's gripper waypoints as `trlb-trajectory/1`: [`trajectory_to_json`]; the MuJoCo
//!   scene (MJCF) of an instance: [`scene_to_mjcf`];
//! - the statistics of a run in file form (plan files, bench records, the Python dict):
//!   [`PlanStats`], [`RunStats`]; `trlb bench` records: [`bench::Record`]; what a sweep
//!   consists of (sets, seeds, runs, shards, the record of a run): [`sweep`]; its summary
//!   table: [`summary`]; the rule for a time limit in seconds: [`limit`];
//! - how figures are written for people (durations, lengths with their unit, a plan's
//!   headline): [`figures`].
//!
//! Every error is an [`IoError`] whose message names the file (when known), the object(s) and
//! the reason. Every instance returned has been validated by [`trlb::Instance::new`].
#![deny(missing_docs)]

pub mod bench;
mod error;
pub mod figures;
mod hetetoro;
mod instance;
mod json;
pub mod limit;
mod load;
mod mjcf;
mod motion;
mod plan;
pub mod robot;
pub mod shape;
mod stats;
pub mod summary;
pub mod sweep;
mod trlb_pairs;

pub use error::IoError;
pub use hetetoro::hetetoro_from_json;
pub use instance::{INSTANCE_FORMAT, instance_from_json, instance_to_json};
pub use load::{MAX_FILE_BYTES, default_shapes_dir, load_instance, split_pair};
pub use mjcf::{ELLIPSE_SIDES, scene_to_mjcf};
pub use motion::{TRAJECTORY_FORMAT, trajectory_to_json};
pub use plan::{
    PLAN_FORMAT, plan_and_schedule_from_json, plan_from_json, plan_to_json, read_plan_and_schedule,
    read_plan_file, schedule_from_json,
};
pub use stats::{ImprovementStat, PlanStats, RunStats};
pub use trlb_pairs::trlb_pair_from_json;

/// The README's Rust example, run as a doctest of this crate (it uses `trlb` and `trlb_io`);
/// the other examples of the docs run in `crates/trlb-cli/tests/e2e/docs.rs`.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeExamples;
