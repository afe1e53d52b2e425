//! MCTS (being implemented).

use crate::buffers::Move;
use crate::model::Arrangement;
use crate::search::{Context, Status};

/// MCTS.
pub(crate) fn mcts(
    _cx: &mut Context,
    _start: &Arrangement,
    _goal: &Arrangement,
) -> Result<Vec<Move>, Status> {
    Err(Status::AttemptsExhausted)
}
