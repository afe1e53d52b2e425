//! PP (paper §IV-C): before the labeled planning of a "complex" strongly connected component
//! (one that is not a single vertex or a simple cycle), solve it as an *unlabeled* problem —
//! the component's goal poses are interchangeable slots — with the fewest running buffers,
//! and execute that. Afterwards every object of the component sits on one of the
//! component's goal slots, or where it stood when it blocks no slot filled after the one it
//! was matched to, so the remaining labeled problem is a permutation: disjoint cycles, each
//! needing one running buffer.
//!
//! Unlabeled model (our own formulation): slots are filled one at a time. Filling slot g
//! requires vacating every object still at its start that overlaps g (`U[g]`). With `k`
//! new vacates and `b` objects in buffers, one vacated object goes straight into g
//! (peak `b + k - 1`); with `k = 0` an object comes from a buffer (peak `b`) or, when the
//! buffers are empty, from its start. Filling a slot with `k = 1`, or with `k = 0` from a
//! non-empty buffer, never raises any later peak (it only grows the vacated set or shrinks
//! the buffer), so those fills are applied eagerly; the search (iterative deepening on the
//! peak, with memory of visited states) branches only on the others.
//!
//! `+room` (ours): where a fill vacates several objects, the one with the least room around
//! it ([`Standing::room`]) fills the slot and the others go to buffers, instead of the first
//! by index.

use super::Context;
use super::unlabeled::{Fill, Unlabeled};
use crate::buffers::{Allocation, Step, allocate};
use crate::geometry::Footprint;
use crate::geometry::grid::Grid;
use crate::graph::{Digraph, strongly_connected_components};
use crate::model::{Arrangement, Pose};
use crate::scene::Scene;

/// The local planner with preprocessing, component by component in dependency order.
pub(super) fn local_plan_pp(cx: &mut Context, current: &Arrangement, target: &Arrangement) -> Allocation {
    let moving = cx.run.scene.moving(current, target);
    let g = cx.run.scene.dependency_graph(current, target, &moving);
    let mut done = Allocation {
        moves: Vec::new(),
        reached: current.clone(),
        complete: true,
    };
    // Allocates and executes `steps` toward `goal`, appending to `done`; false on failure.
    let run = |cx: &mut Context, done: &mut Allocation, goal: &Arrangement, steps: &[Step]| {
        let a = allocate(
            cx.run.scene,
            &done.reached,
            goal,
            steps,
            &cx.generation,
            &mut cx.run.rng,
            &cx.run.budget,
        );
        done.moves.extend(a.moves);
        done.reached = a.reached;
        done.complete = a.complete;
        a.complete
    };
    for comp in strongly_connected_components(&g) {
        if cx.run.budget.expired_precise() {
            done.complete = false;
            return done;
        }
        let mut objects: Vec<usize> = comp.iter().map(|&v| moving[v]).collect();
        // Earlier components moved only their own objects: while this one's stand where they
        // stood, its graph is the induced part of the whole one (no new collision tests).
        let untouched = objects.iter().all(|&o| done.reached.pose(o) == current.pose(o));
        let mut sub = match untouched {
            true => g.induced(&comp),
            false => cx.run.scene.dependency_graph(&done.reached, target, &objects),
        };
        if is_complex(&sub) && same_shape(cx, &objects) {
            let Some((slot_target, steps)) = reduce(cx, &done.reached, target, &objects, &sub) else {
                // Out of time: stop here, like an allocation cut short.
                done.complete = false;
                return done;
            };
            if !run(cx, &mut done, &slot_target, &steps) {
                return done;
            }
            objects.retain(|&o| {
                !cx.run
                    .scene
                    .instance
                    .at_target(o, &done.reached.pose(o), &target.pose(o))
            });
            sub = cx.run.scene.dependency_graph(&done.reached, target, &objects);
        }
        let steps = cx.primitive_steps(&sub, &objects);
        if !run(cx, &mut done, target, &steps) {
            return done;
        }
    }
    done
}

/// Goal slots are interchangeable only among objects of one shape; mixed components are
/// planned labeled only.
fn same_shape(cx: &Context, objects: &[usize]) -> bool {
    let objs = cx.run.scene.instance.objects();
    objects.iter().all(|&o| objs[o].shape == objs[objects[0]].shape)
}

/// Not a single vertex or a simple cycle: some vertex has more than one successor.
pub(crate) fn is_complex(g: &Digraph) -> bool {
    (0..g.len()).any(|v| g.successors(v).len() > 1)
}

/// `blockers[g]`: the objects whose footprint in `state` overlaps slot g, in index order: the
/// graph's successors of g, and g itself when its own start overlaps its goal (the graph
/// drops self-loops).
fn blockers(
    cx: &Context,
    state: &Arrangement,
    target: &Arrangement,
    objects: &[usize],
    sub: &Digraph,
) -> Vec<Vec<usize>> {
    let scene = &cx.run.scene;
    (0..objects.len())
        .map(|g| {
            let o = objects[g];
            let own = scene.overlap(
                &scene.footprint(o, target.pose(o)),
                &scene.footprint(o, state.pose(o)),
            );
            let mut b = sub.successors(g).to_vec();
            if own {
                let at = b.partition_point(|&k| k < g);
                b.insert(at, g);
            }
            b
        })
        .collect()
}

/// `+room`'s view of the table during a reduction: every object's footprint where it stands
/// (`None` while in a buffer), behind a grid of their boxes.
struct Standing {
    fps: Vec<Option<Footprint>>,
    grid: Grid,
}

/// Distances (in bounding radii of the object) and directions of the poses [`Standing::room`]
/// tries around an object: rings out to two radii, where a buffer beside its start lies.
const ROOM_RINGS: [f64; 9] = [0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0];
/// Directions per ring of [`ROOM_RINGS`] (144 poses in all: a few hundred collision tests a
/// vacate, counted on the run's meter like every other).
const ROOM_DIRECTIONS: usize = 16;

impl Standing {
    fn new(scene: &Scene, state: &Arrangement) -> Self {
        let inst = scene.instance;
        let fps: Vec<Option<Footprint>> = (0..inst.len())
            .map(|o| Some(scene.footprint(o, state.pose(o))))
            .collect();
        let boxes: Vec<_> = fps.iter().flatten().map(Footprint::aabb).collect();
        let size = boxes
            .iter()
            .map(|b| (b.max[0] - b.min[0]).max(b.max[1] - b.min[1]))
            .fold(0.0, f64::max);
        let ws = inst.workspace();
        let grid = Grid::of_boxes(&boxes, [0.0, 0.0], [ws.width, ws.height], size);
        Standing { fps, grid }
    }

    /// Object `o` stands at `fp` now (`None`: in a buffer).
    fn set(&mut self, o: usize, fp: Option<Footprint>) {
        let id = o as u32;
        match (&self.fps[o], &fp) {
            (Some(_), Some(f)) => self.grid.update(id, &f.aabb()),
            (None, Some(f)) => self.grid.insert(id, &f.aabb()),
            (Some(_), None) => self.grid.remove(id),
            (None, None) => {}
        }
        self.fps[o] = fp;
    }

    /// How many of a fixed pattern of poses around `pose` ([`ROOM_RINGS`] x
    /// [`ROOM_DIRECTIONS`], no draw from the generator) hold `o` inside the workspace, in
    /// reach, clear of every other object where it stands and of `avoid` (the slot about to
    /// be filled, which `o`'s buffer must avoid).
    fn room(&self, scene: &Scene, o: usize, pose: Pose, avoid: &Footprint) -> usize {
        let r = scene.instance.shape_geometry(o).bounding_radius();
        let mut free = 0;
        for (ring, d) in ROOM_RINGS.iter().enumerate() {
            for k in 0..ROOM_DIRECTIONS {
                // Each ring turned by a little, so the rings do not line up.
                let a = std::f64::consts::TAU * (k as f64 + 0.1 * ring as f64) / ROOM_DIRECTIONS as f64;
                let p = Pose::new(pose.x + d * r * a.cos(), pose.y + d * r * a.sin(), pose.theta);
                let f = scene.footprint(o, p);
                let hit = |b: &Footprint| scene.boxes_near(b, &f) && scene.overlap(b, &f);
                if !scene.inside(&f) || !scene.reaches(&p) || hit(avoid) {
                    continue;
                }
                let mut blocked = false;
                self.grid.near(&f.aabb(), 0.0, |j| {
                    let j = j as usize;
                    blocked = blocked || (j != o && self.fps[j].as_ref().is_some_and(hit));
                });
                free += usize::from(!blocked);
            }
        }
        free
    }
}

/// Solves component `objects` as an unlabeled problem. Returns the slot target (the target
/// with each object of the component sent to the slot it fills, or left where it stands) and
/// the primitive steps toward it. `sub` is the component's dependency graph from `state`.
///
/// An object that fills a slot from where it stands (not from a buffer) and blocks no slot
/// later in the order is not moved (the paper's "o2 will not move to p^g_1 since it does
/// not occupy other goal poses", and the authors' code): the slot it is matched to is needed
/// by no other object of the reduction, and the labeled plan then moves it once, straight to
/// its own goal, instead of once into a slot that is not its own and once more from there.
fn reduce(
    cx: &mut Context,
    state: &Arrangement,
    target: &Arrangement,
    objects: &[usize],
    sub: &Digraph,
) -> Option<(Arrangement, Vec<Step>)> {
    let blockers = blockers(cx, state, target, objects, sub);
    let problem = Unlabeled::new(blockers, &cx.run.budget);
    let order = problem.search(&mut cx.run.rng)?;

    let n = objects.len();
    // The last position in `order` of a slot each object blocks: a filler that blocks no
    // later slot stays where it stands.
    let mut last_blocked = vec![0usize; n];
    for (i, &(g, _)) in order.iter().enumerate() {
        for &o in problem.blockers(g) {
            last_blocked[o] = i;
        }
    }
    // `+ppmove` (ours) moves every matched object into its slot.
    let may_stay = !cx.config.pp_move;
    let mut stays = vec![false; n];
    let mut vacated = vec![false; n];
    let mut pool: Vec<usize> = Vec::new();
    let mut slot_of = vec![usize::MAX; n];
    let mut steps = Vec::new();
    let scene = cx.run.scene;
    // `+room`: where every object stands as the steps go (a buffered one nowhere).
    let mut standing = cx.config.pp_room.then(|| Standing::new(scene, state));
    for (i, &(g, fill)) in order.iter().enumerate() {
        let mut fresh: Vec<usize> = problem
            .blockers(g)
            .iter()
            .copied()
            .filter(|&o| !vacated[o])
            .collect();
        for &o in &fresh {
            vacated[o] = true;
        }
        let filler = match fill {
            Fill::Direct => {
                // The first new vacate fills the slot, the others go to buffers (the
                // authors' matching; preferring the slot's own object measured no shorter).
                // `+room`: the one with the least room fills the slot (the first on ties).
                let at = match &standing {
                    Some(st) if fresh.len() > 1 => {
                        let slot = scene.footprint(objects[g], target.pose(objects[g]));
                        let room = |&o: &usize| st.room(scene, objects[o], state.pose(objects[o]), &slot);
                        let rooms: Vec<usize> = fresh.iter().map(room).collect();
                        (0..fresh.len()).min_by_key(|&j| rooms[j]).expect("several")
                    }
                    _ => 0,
                };
                let d = fresh.remove(at);
                for &o in &fresh {
                    steps.push(Step::ToBuffer(objects[o]));
                    if let Some(st) = standing.as_mut() {
                        st.set(objects[o], None);
                    }
                    pool.push(o);
                }
                match last_blocked[d] > i || !may_stay {
                    true => steps.push(Step::StartToGoal(objects[d])),
                    false => stays[d] = true,
                }
                d
            }
            Fill::FromBuffer => {
                debug_assert!(fresh.is_empty());
                // First in, first out.
                let p = pool.remove(0);
                steps.push(Step::BufferToGoal(objects[p]));
                p
            }
            Fill::FromStart(o) => {
                vacated[o] = true;
                match last_blocked[o] > i || !may_stay {
                    true => steps.push(Step::StartToGoal(objects[o])),
                    false => stays[o] = true,
                }
                o
            }
        };
        slot_of[filler] = g;
        if let Some(st) = standing.as_mut().filter(|_| !stays[filler]) {
            let o = objects[filler];
            st.set(o, Some(scene.footprint(o, target.pose(objects[g]))));
        }
    }
    let mut slot_target = target.clone();
    for (k, &o) in objects.iter().enumerate() {
        debug_assert!(slot_of[k] != usize::MAX, "every object fills a slot");
        let pose = match stays[k] {
            true => state.pose(o),
            false => target.pose(objects[slot_of[k]]),
        };
        slot_target.set(o, pose);
    }
    Some((slot_target, steps))
}

#[cfg(test)]
mod tests {
    use super::Standing;
    use crate::budget::Budget;
    use crate::fixtures::{disc, solve_with};
    use crate::model::{Instance, Side, Workspace};
    use crate::scene::Scene;

    /// `+room`'s measure: a unit disc ringed by six touching ones has no room at all (every
    /// direction comes closer to one of them), a lone one in a corner has room, and a slot to
    /// avoid over the lone one's surroundings takes it away; a disc sent to a buffer stops
    /// taking room from the others.
    #[test]
    fn a_ringed_disc_has_no_room_and_a_lone_one_has() {
        let ws = Workspace {
            width: 20.0,
            height: 20.0,
        };
        let mut objects = vec![disc(0, (10.0, 10.0), (10.0, 10.0))];
        for k in 0..6 {
            let a = std::f64::consts::TAU * k as f64 / 6.0;
            let p = (10.0 + 2.0 * a.cos(), 10.0 + 2.0 * a.sin());
            objects.push(disc(k + 1, p, p));
        }
        objects.push(disc(7, (3.0, 3.0), (3.0, 3.0)));
        let inst = Instance::new(None, ws, objects).unwrap();
        let scene = Scene::new(&inst);
        let start = inst.arrangement(Side::Start);
        let mut st = Standing::new(&scene, &start);
        let far = scene.footprint(0, crate::model::Pose::new(18.0, 18.0, 0.0));
        let room = |st: &Standing, o: usize, avoid| st.room(&scene, o, start.pose(o), avoid);
        assert_eq!(room(&st, 0, &far), 0);
        let lone = room(&st, 7, &far);
        assert!(lone > 0);
        // A slot of radius 1 at the lone disc's own place: the poses near it overlap it.
        let over = scene.footprint(7, start.pose(7));
        assert!(room(&st, 7, &over) < lone);
        // Two neighbours of the ring in buffers: the ringed disc gets the room between them
        // (one is not enough: the two beside it still come closer in every direction).
        st.set(1, None);
        assert_eq!(room(&st, 0, &far), 0);
        st.set(2, None);
        assert!(room(&st, 0, &far) > 0);
    }

    /// Three unit discs a, b, c (ids 0, 1, 2): a's goal overlaps the starts of b and c, and
    /// the goals of b and c overlap a's start (a complex component: a has two successors).
    /// The unlabeled reduction fills slot b with a (a still blocks slot c), slot c with b
    /// (b still blocks slot a), and slot a with c, which blocks no later slot: c stays.
    fn aside() -> Instance {
        let ws = Workspace {
            width: 20.0,
            height: 20.0,
        };
        let objects = vec![
            disc(0, (10.0, 8.0), (10.0, 13.0)),
            disc(1, (8.8, 13.8), (8.8, 9.0)),
            disc(2, (11.2, 13.8), (11.2, 9.0)),
        ];
        Instance::new(None, ws, objects).unwrap()
    }

    #[test]
    fn an_object_blocking_no_later_slot_stays_where_it_stands() {
        // Moving c into slot a first (the code before the authors' rule) cost 7 actions on
        // most seeds (6 when the clean-up merged two moves of one object): c went to slot a
        // and then on. Left where it stands, c never visits slot a, and the plan has at most
        // 6 actions (3 cycle moves + 1 buffer visit after a and b took their slots; 5 when b's
        // two moves merge).
        let inst = aside();
        let mut lengths = Vec::new();
        for planner in ["RBM-SP-OS-PP", "RBM-SP-BST-PP"] {
            for seed in 0..8 {
                let out = solve_with(&inst, planner, seed, &Budget::unlimited());
                let plan = out
                    .plan
                    .unwrap_or_else(|| panic!("{planner} seed {seed}: {:?}", out.status));
                let slot_a = inst.objects()[0].goal;
                let into_a = plan.actions.iter().any(|a| a.object == 2 && a.to == slot_a);
                assert!(!into_a, "{planner} seed {seed}: {:?}", plan.actions);
                lengths.push(plan.actions.len());
            }
        }
        assert!(lengths.iter().all(|&l| l <= 6), "{lengths:?}");
        assert!(lengths.contains(&5), "{lengths:?}");
        // `+ppmove` moves c into slot a first: 7 actions unless the clean-up merges two of
        // them.
        let mut longer = 0;
        for seed in 0..8 {
            let out = solve_with(&inst, "RBM-SP-OS-PP+ppmove", seed, &Budget::unlimited());
            let plan = out.plan.expect("solved");
            assert!(plan.actions.len() >= 6, "{:?}", plan.actions);
            longer += usize::from(plan.actions.len() == 7);
        }
        assert!(longer > 0);
    }
}
