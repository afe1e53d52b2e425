//! End-to-end tests: real instances (the corpus of tests/corpus, and the published benchmark
//! files when found) through the library and the binary.
//! One integration-test binary; modules by subject.

mod anytime;
mod arms_model;
mod bad_input;
mod baselines;
mod bench;
mod cli;
mod common;
mod corpus;
mod docs;
mod export;
mod generate;
mod graphs;
mod large_limits;
mod limits;
mod memory;
mod objectives;
mod optimal;
mod planners;
mod reach;
mod render;
mod robust_cli;
mod scale;
mod schedules;
mod snapshots;
mod units;
