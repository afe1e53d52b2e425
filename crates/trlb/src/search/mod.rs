//! The paper's planners (§IV-B): one-shot (OS), forward search tree (ST) and bidirectional
//! search tree (BST, Algorithm 2), all over the same local planner, with optional
//! preprocessing (PP, §IV-C); plus our `+fallback` search for small instances and the plan
//! clean-up. They share the run's state ([`Run`]) with the baselines; `solve` picks.

pub(crate) mod cleanup;
mod discrete;
mod local;
mod preprocess;
#[cfg(test)]
mod tests;
mod trees;
mod unlabeled;

pub(crate) use discrete::{
    FALLBACK_MAX_OBJECTS, OPTIMAL_MAX_OBJECTS, optimal, optimal_below, search as fallback,
};

use crate::buffers::GenerationOptions;
use crate::config::{HighLevel, TrlbConfig};
use crate::execution::Objective;
use crate::model::Arrangement;
use crate::plan::Move;
use crate::primitive::{PrimitiveOptions, PrimitivePlanner};
use crate::run::{Run, Status};

/// Plans from `start` to `goal` with the TRLB planner `config` names, within the run's
/// budget: the moves, or why there are none.
pub(crate) fn plan(
    run: &mut Run,
    config: &TrlbConfig,
    start: &Arrangement,
    goal: &Arrangement,
) -> Result<Vec<Move>, Status> {
    let mut primitive = PrimitivePlanner::new(
        config.primitive,
        PrimitiveOptions {
            max_states: config.effort.primitive_max_states,
        },
    );
    let weighted = config.objective == Objective::Weighted;
    if weighted || config.small_buffers {
        // `@weighted`: TBM buffers the lightest objects; `+small`: those of least footprint
        // area (times the weight under both). Weights and shapes are validated by `Instance`
        // (positive, finite); the product is clamped so that it stays so.
        let inst = run.scene.instance;
        let weights = (0..inst.len())
            .map(|o| {
                let w = if weighted { inst.objects()[o].weight } else { 1.0 };
                let a = if config.small_buffers {
                    inst.shape_geometry(o).area()
                } else {
                    1.0
                };
                (w * a).clamp(f64::MIN_POSITIVE, f64::MAX)
            })
            .collect();
        primitive = primitive
            .with_weights(weights)
            .expect("clamped weights are positive and finite");
    }
    let mut cx = Context {
        run,
        config,
        primitive,
        generation: GenerationOptions {
            method: config.buffers,
            samples_per_buffer: config.effort.samples_per_buffer,
            rounds: config.effort.sampling_rounds,
            optimization_starts: config.effort.optimization_starts,
            near: config.near_sampling,
            repair: config.buffer_repair,
        },
    };
    match config.search {
        HighLevel::OneShot => cx.one_shot(start, goal),
        HighLevel::ForwardTree => trees::forward(&mut cx, start, goal),
        HighLevel::BidirectionalTree => trees::bidirectional(&mut cx, start, goal),
    }
}

/// What the TRLB planners carry around on top of the run: the configuration, the primitive
/// planner (with its memory across calls) and the buffer-generation settings.
pub(crate) struct Context<'a, 'r> {
    pub run: &'r mut Run<'a>,
    pub config: &'r TrlbConfig,
    pub primitive: PrimitivePlanner,
    pub generation: GenerationOptions,
}

impl Context<'_, '_> {
    /// OS: whole attempts from the start until one completes; partial progress is discarded.
    fn one_shot(&mut self, start: &Arrangement, goal: &Arrangement) -> Result<Vec<Move>, Status> {
        self.run.set_nodes(1);
        let attempts = self.config.effort.one_shot_attempts_per_object.max(1) as u64 * start.len() as u64;
        for _ in 0..attempts {
            if let Some(s) = self.run.limit() {
                return Err(s);
            }
            let a = self.local_plan(start, goal);
            if a.complete {
                return Ok(a.moves);
            }
        }
        Err(self.run.limit().unwrap_or(Status::AttemptsExhausted))
    }
}
