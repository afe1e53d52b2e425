//! The local planner ("LazyBufferAllocation" of Algorithm 2): from any feasible arrangement
//! toward any feasible target, dependency graph -> primitive plan -> buffer allocation ->
//! execution, returning what it managed and the arrangement reached.

use super::Context;
use super::preprocess;
use crate::buffers::{Allocation, Step, allocate};
use crate::graph::Digraph;
use crate::model::Arrangement;
use crate::primitive::{PrimitiveMove, PrimitivePlan};

impl Context<'_, '_> {
    /// One local-planner call; with PP the complex components are first reduced.
    pub(crate) fn local_plan(&mut self, current: &Arrangement, target: &Arrangement) -> Allocation {
        self.run.expansion();
        if self.config.preprocess {
            return preprocess::local_plan_pp(self, current, target);
        }
        let moving = self.run.scene.moving(current, target);
        let g = self.run.scene.dependency_graph(current, target, &moving);
        let steps = self.primitive_steps(&g, &moving);
        allocate(
            self.run.scene,
            current,
            target,
            &steps,
            &self.generation,
            &mut self.run.rng,
            &self.run.budget,
        )
    }

    /// A primitive plan of `g` (vertex k = object `objects[k]`) as steps on objects.
    pub(crate) fn primitive_steps(&mut self, g: &Digraph, objects: &[usize]) -> Vec<Step> {
        let before = self.primitive.components();
        let plan: PrimitivePlan = self
            .primitive
            .plan_for(g, objects, &mut self.run.rng, &self.run.budget);
        // The planner counts over its own life; the run sums over all its planners (`auto`
        // makes one per attempt).
        let after = self.primitive.components();
        self.run.components.0 += after.0 - before.0;
        self.run.components.1 += after.1 - before.1;
        plan.actions
            .iter()
            .map(|a| {
                let o = objects[a.vertex];
                match a.movement {
                    PrimitiveMove::StartToBuffer => Step::ToBuffer(o),
                    PrimitiveMove::BufferToGoal => Step::BufferToGoal(o),
                    PrimitiveMove::StartToGoal => Step::StartToGoal(o),
                }
            })
            .collect()
    }
}
