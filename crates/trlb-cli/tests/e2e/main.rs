//! End-to-end tests: real shared benchmark instances through the library and the binary.
//! One integration-test binary; modules by subject.

mod bad_input;
mod baselines;
mod bench;
mod cli;
mod common;
mod generate;
mod graphs;
mod large_limits;
mod limits;
mod memory;
mod planners;
mod render;
mod units;
