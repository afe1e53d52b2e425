//! Integration tests of trlb-io: one test binary, one module per topic.

#[path = "io/common.rs"]
mod common;

#[path = "io/benchmarks.rs"]
mod benchmarks;
#[path = "io/errors.rs"]
mod errors;
#[path = "io/load.rs"]
mod load;
#[path = "io/plans.rs"]
mod plans;
#[path = "io/roundtrip.rs"]
mod roundtrip;
