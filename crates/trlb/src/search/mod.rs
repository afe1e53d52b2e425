//! The paper's planners (§IV-B): one-shot (OS), forward search tree (ST) and bidirectional
//! search tree (BST, Algorithm 2), all over the same local planner, with optional
//! preprocessing (PP, §IV-C); plus our `+fallback` search for small instances and the plan
//! clean-up. They share the run's state ([`Run`]) with the baselines; `solve` picks.

pub(crate) mod cleanup;
mod discrete;
mod local;
mod preprocess;
mod trees;

pub(crate) use discrete::{FALLBACK_MAX_OBJECTS, search as fallback};

use crate::buffers::{GenerationOptions, Move};
use crate::config::{HighLevel, PlannerConfig};
use crate::model::Arrangement;
use crate::primitive::{PrimitiveOptions, PrimitivePlanner};
use crate::run::{Run, Status};

/// Plans from `start` to `goal` with the TRLB planner `config` names, within the run's
/// budget: the moves, or why there are none.
pub(crate) fn plan(
    run: &mut Run,
    config: &PlannerConfig,
    start: &Arrangement,
    goal: &Arrangement,
) -> Result<Vec<Move>, Status> {
    let mut cx = Context {
        run,
        config,
        primitive: PrimitivePlanner::new(
            config.primitive,
            PrimitiveOptions {
                max_states: config.primitive_max_states,
            },
        ),
        generation: GenerationOptions {
            method: config.buffers,
            samples_per_buffer: config.samples_per_buffer,
            rounds: config.sampling_rounds,
            optimization_starts: config.optimization_starts,
            near: config.near_sampling,
            presample: config.presample,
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
    pub config: &'r PlannerConfig,
    pub primitive: PrimitivePlanner,
    pub generation: GenerationOptions,
}

impl Context<'_, '_> {
    /// OS: whole attempts from the start until one completes; partial progress is discarded.
    fn one_shot(&mut self, start: &Arrangement, goal: &Arrangement) -> Result<Vec<Move>, Status> {
        self.run.work.nodes = 1;
        let attempts = self.config.one_shot_attempts_per_object.max(1) as u64 * start.len() as u64;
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

#[cfg(test)]
mod tests {
    use crate::model::{Instance, ObjectSpec, Pose, Shape, Workspace};
    use crate::{Budget, PlannerConfig, Status, solve};

    #[test]
    fn a_disc_turned_at_its_goal_costs_no_action() {
        // Disc 0 only differs in angle between start and goal; disc 1 really moves.
        let disc = |id, s: Pose, g: Pose| ObjectSpec {
            id,
            shape: Shape::Disc { radius: 1.0 },
            start: s,
            goal: g,
        };
        let ws = Workspace {
            width: 10.0,
            height: 4.0,
        };
        let inst = Instance::new(
            None,
            ws,
            vec![
                disc(0, Pose::new(2.0, 2.0, 0.0), Pose::new(2.0, 2.0, 1.3)),
                disc(1, Pose::new(5.0, 2.0, 0.2), Pose::new(8.0, 2.0, 0.9)),
            ],
        )
        .unwrap();
        for planner in ["RBM-SP-BST", "RO-SP-OS", "RBM-SP-BST+fallback"] {
            let config: PlannerConfig = planner.parse().unwrap();
            let out = solve(&inst, &config, 0, &Budget::unlimited()).unwrap();
            let plan = out.plan.expect("solved");
            assert_eq!(plan.actions.len(), 1, "{planner}: {:?}", plan.actions);
            assert_eq!(plan.actions[0].object, 1);
            assert_eq!(plan.stats.lower_bound, 1, "{planner}");
        }
    }

    #[test]
    fn the_tolerance_stays_far_below_the_objects_in_a_very_tall_workspace() {
        // Objects of size ~100 in a 1000 x 1e9 workspace: 1e-7 x 1e9 would be 100.
        let o = |id, x: f64, gx: f64| ObjectSpec {
            id,
            shape: Shape::Rectangle {
                length: 100.0,
                width: 80.0,
            },
            start: Pose::new(x, 100.0, 0.0),
            goal: Pose::new(gx, 100.0, 0.0),
        };
        let ws = Workspace {
            width: 1000.0,
            height: 1e9,
        };
        let inst = Instance::new(None, ws, vec![o(0, 100.0, 300.0), o(1, 300.0, 100.0)]).unwrap();
        assert!(inst.tolerance() <= 1e-5 * 80.0 + 1e-15);
        // Two rectangles overlapping by 1 (far above the tolerance) are rejected.
        assert!(Instance::new(None, ws, vec![o(0, 100.0, 300.0), o(1, 199.0, 500.0)]).is_err());
        let config: PlannerConfig = "RO-SP-ST".parse().unwrap();
        let out = solve(
            &inst,
            &config,
            1,
            &Budget::with_time_limit(std::time::Duration::from_secs(5)),
        )
        .unwrap();
        assert_eq!(out.status, Status::Solved);
    }
}
