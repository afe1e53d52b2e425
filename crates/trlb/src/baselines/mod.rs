//! The baselines the paper compares against (§V-B), behind the same planner interface:
//! BiRRT with the fmRS local planner, and MCTS.
//!
//! (Being implemented; until then both report that they found no plan.)

use crate::buffers::Move;
use crate::model::Arrangement;
use crate::search::{Context, Status};

/// BiRRT(fmRS).
pub(crate) fn fmrs_birrt(
    _cx: &mut Context,
    _start: &Arrangement,
    _goal: &Arrangement,
) -> Result<Vec<Move>, Status> {
    Err(Status::AttemptsExhausted)
}

/// MCTS.
pub(crate) fn mcts(
    _cx: &mut Context,
    _start: &Arrangement,
    _goal: &Arrangement,
) -> Result<Vec<Move>, Status> {
    Err(Status::AttemptsExhausted)
}
