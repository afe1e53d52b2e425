//! Lazy buffer allocation on hand-made primitive plans: every executed prefix is replayed
//! and checked move by move.

use super::index::{Obstacles, Targets};
use super::*;
use crate::fixtures::disc;
use crate::model::{Arrangement, Instance, ObjectSpec, Pose, Shape, Side, Workspace};
use crate::plan::Move;
use crate::rng::rng_from_seed;

/// Unit discs on one row of a workspace two high: each object has one admissible `y`.
fn row(width: f64, objects: &[(f64, f64)]) -> Instance {
    let objs = objects
        .iter()
        .enumerate()
        .map(|(i, &(s, g))| disc(i as u64, (s, 1.0), (g, 1.0)))
        .collect();
    Instance::new(None, Workspace { width, height: 2.0 }, objs).unwrap()
}

fn opts(method: BufferMethod, near: bool, repair: bool) -> GenerationOptions {
    GenerationOptions {
        method,
        samples_per_buffer: 64,
        rounds: 8,
        optimization_starts: 24,
        near,
        repair,
    }
}

/// Replays `moves` from `from`: each starts where its object is, ends inside the workspace
/// and overlaps no other object where it stands. Returns the arrangement reached.
fn replay(scene: &Scene, from: &Arrangement, moves: &[Move]) -> Arrangement {
    let mut state = from.clone();
    for (k, m) in moves.iter().enumerate() {
        assert_eq!(
            m.from,
            state.pose(m.object),
            "move {k} starts where its object is"
        );
        let f = scene.footprint(m.object, m.to);
        assert!(scene.inside(&f), "move {k} ({m:?}) leaves the workspace");
        for j in (0..state.len()).filter(|&j| j != m.object) {
            let g = scene.footprint(j, state.pose(j));
            assert!(!scene.overlap(&f, &g), "move {k} ({m:?}) hits object {j}");
        }
        state.set(m.object, m.to);
    }
    state
}

fn run(inst: &Instance, steps: &[Step], o: GenerationOptions, seed: u64) -> Allocation {
    let scene = Scene::new(inst);
    let start = inst.arrangement(Side::Start);
    let goal = inst.arrangement(Side::Goal);
    let mut rng = rng_from_seed(seed);
    let a = allocate(&scene, &start, &goal, steps, &o, &mut rng, &Budget::unlimited());
    let reached = replay(&scene, &start, &a.moves);
    assert_eq!(reached, a.reached, "the reported arrangement is the replayed one");
    a
}

use Step::{BufferToGoal, StartToGoal, ToBuffer};

/// Two discs swapping in a row with a gap of slack `s` next to the second one, closed by a
/// third disc touching the right wall: the only buffer for disc 0 is the gap.
fn tight_gap(s: f64) -> Instance {
    let x2 = 7.1 + s;
    row(x2 + 1.0, &[(1.0, 3.1), (3.1, 1.0), (x2, x2)])
}

/// The repair case: at creation disc 0's buffer fits only at the far right (or at its own
/// start, which disc 2 fills next); disc 1 then fills the far right. Only the space disc 2
/// vacated is left, which the buffer's lifetime constraints forbid: a relocation is needed.
fn needs_relocation() -> Instance {
    row(9.5, &[(1.0, 3.5), (3.5, 8.5), (6.0, 1.0)])
}

const SWAP: [Step; 3] = [ToBuffer(0), StartToGoal(1), BufferToGoal(0)];

#[test]
fn allocation_table() {
    use BufferMethod::Sampling as Sp;
    const OPT: BufferMethod = BufferMethod::Optimization { presample: false };
    let roomy = Instance::new(
        None,
        Workspace {
            width: 10.0,
            height: 10.0,
        },
        vec![disc(0, (3.0, 5.0), (6.0, 5.0)), disc(1, (6.0, 5.0), (3.0, 5.0))],
    )
    .unwrap();
    // A swap with no room for a buffer but at disc 0's own start, which disc 1's goal
    // takes: disc 0 steps aside in place and the walk stops at disc 1's step.
    let packed = row(4.2, &[(1.0, 3.2), (3.2, 1.0)]);
    // Disc 2 can shift right first; then disc 0's only buffer is at its own start, which
    // disc 1's goal takes: the walk stops at that step.
    let packed_after_shift = row(6.6, &[(1.0, 3.2), (3.2, 1.0), (5.4, 5.6)]);
    let shift_then_swap = [StartToGoal(2), ToBuffer(0), StartToGoal(1), BufferToGoal(0)];
    let relocation = [ToBuffer(0), StartToGoal(2), StartToGoal(1), BufferToGoal(0)];
    struct Case<'a> {
        name: &'a str,
        inst: &'a Instance,
        steps: &'a [Step],
        method: BufferMethod,
        repair: bool,
        complete: bool,
        /// Moves executed (replayed and checked by `run`).
        moves: usize,
        /// Objects the executed prefix must not have touched.
        untouched: &'a [usize],
    }
    let table = [
        Case {
            name: "roomy swap SP",
            inst: &roomy,
            steps: &SWAP,
            method: Sp,
            repair: false,
            complete: true,
            moves: 3,
            untouched: &[],
        },
        Case {
            name: "roomy swap OPT",
            inst: &roomy,
            steps: &SWAP,
            method: OPT,
            repair: false,
            complete: true,
            moves: 3,
            untouched: &[],
        },
        Case {
            name: "packed SP",
            inst: &packed,
            steps: &SWAP,
            method: Sp,
            repair: false,
            complete: false,
            moves: 1,
            untouched: &[1],
        },
        Case {
            name: "packed OPT",
            inst: &packed,
            steps: &SWAP,
            method: OPT,
            repair: false,
            complete: false,
            moves: 1,
            untouched: &[1],
        },
        Case {
            name: "packed SP+repair",
            inst: &packed,
            steps: &SWAP,
            method: Sp,
            repair: true,
            complete: false,
            moves: 1,
            untouched: &[1],
        },
        Case {
            name: "shift then packed SP",
            inst: &packed_after_shift,
            steps: &shift_then_swap,
            method: Sp,
            repair: false,
            complete: false,
            moves: 2,
            untouched: &[1],
        },
        Case {
            name: "shift then packed OPT+repair",
            inst: &packed_after_shift,
            steps: &shift_then_swap,
            method: OPT,
            repair: true,
            complete: false,
            moves: 2,
            untouched: &[1],
        },
        Case {
            name: "relocation needed SP",
            inst: &needs_relocation(),
            steps: &relocation,
            method: Sp,
            repair: false,
            complete: false,
            moves: 2,
            untouched: &[1],
        },
        Case {
            name: "relocation needed OPT",
            inst: &needs_relocation(),
            steps: &relocation,
            method: OPT,
            repair: false,
            complete: false,
            moves: 2,
            untouched: &[1],
        },
        Case {
            name: "relocation SP+repair",
            inst: &needs_relocation(),
            steps: &relocation,
            method: Sp,
            repair: true,
            complete: true,
            moves: 5,
            untouched: &[],
        },
        Case {
            name: "relocation OPT+repair",
            inst: &needs_relocation(),
            steps: &relocation,
            method: OPT,
            repair: true,
            complete: true,
            moves: 5,
            untouched: &[],
        },
    ];
    for c in table {
        for seed in 0..3 {
            let a = run(c.inst, c.steps, opts(c.method, false, c.repair), seed);
            assert_eq!(a.complete, c.complete, "{} (seed {seed}): {:?}", c.name, a.moves);
            assert_eq!(a.moves.len(), c.moves, "{} (seed {seed}): {:?}", c.name, a.moves);
            // `complete` tells the truth both ways: the walk reached the goal exactly when it
            // says so (a stopped walk leaves an object off its goal).
            let at_goal = c.inst.arrangement(Side::Goal);
            let reached_goal = Scene::new(c.inst).moving(&a.reached, &at_goal).is_empty();
            assert_eq!(reached_goal, c.complete, "{} (seed {seed})", c.name);
            for &o in c.untouched {
                assert!(a.moves.iter().all(|m| m.object != o), "{}: {o} moved", c.name);
            }
        }
    }
}

#[test]
fn repair_moves_the_buffer_once_into_the_space_just_vacated() {
    let inst = needs_relocation();
    let steps = [ToBuffer(0), StartToGoal(2), StartToGoal(1), BufferToGoal(0)];
    let a = run(&inst, &steps, opts(BufferMethod::Sampling, false, true), 4);
    let objects: Vec<usize> = a.moves.iter().map(|m| m.object).collect();
    assert_eq!(objects, [0, 2, 0, 1, 0]);
    // First buffer at the far right, relocated between disc 1's goal and disc 2's goal.
    assert!(a.moves[0].to.x >= 8.0 - 1e-6, "{:?}", a.moves[0]);
    let relocated = a.moves[2].to.x;
    assert!((5.5 - 1e-6..=6.5 + 1e-6).contains(&relocated), "{relocated}");
}

#[test]
fn optimisation_finds_a_tight_gap_that_uniform_sampling_misses() {
    let inst = tight_gap(1e-3);
    let (mut sp, mut opt) = (0, 0);
    let seeds = 8;
    for seed in 0..seeds {
        let a = run(&inst, &SWAP, opts(BufferMethod::Sampling, false, false), seed);
        sp += usize::from(a.complete);
        let b = run(
            &inst,
            &SWAP,
            opts(BufferMethod::Optimization { presample: false }, false, false),
            seed,
        );
        if b.complete {
            opt += 1;
            let x = b.moves[0].to.x;
            assert!(
                (5.1 - 1e-6..=5.101 + 1e-6).contains(&x),
                "the buffer is the gap: {x}"
            );
        }
    }
    assert_eq!(opt, seeds, "OPT slides into the gap from any start");
    assert!(
        sp <= 2,
        "uniform SP hit a gap of 1/6000 of the row {sp} times in 8"
    );
}

/// `+near` slides samples out of what they overlap, keeping a clearance of 1 % of the disc's
/// diameter (`SLIDE_CLEARANCE`): a gap of 1/160 of the row, which uniform samples hit one
/// time in 160, is found from any seed.
#[test]
fn near_sampling_slides_into_a_tight_gap() {
    let inst = tight_gap(0.05);
    for seed in 0..8 {
        let a = run(&inst, &SWAP, opts(BufferMethod::Sampling, true, false), seed);
        assert!(a.complete, "seed {seed}");
        let x = a.moves[0].to.x;
        assert!(
            (5.1 - 1e-6..=5.15 + 1e-6).contains(&x),
            "the buffer is the gap: {x}"
        );
    }
}

#[test]
fn a_buffer_still_valid_is_kept_when_a_later_step_does_not_touch_it() {
    // Disc 2 moves far from wherever disc 0 is buffered: the buffer is not re-chosen, so the
    // same seed gives the same buffer pose with or without that step.
    let inst = Instance::new(
        None,
        Workspace {
            width: 30.0,
            height: 10.0,
        },
        vec![
            disc(0, (3.0, 5.0), (6.0, 5.0)),
            disc(1, (6.0, 5.0), (3.0, 5.0)),
            disc(2, (28.0, 1.5), (28.0, 8.5)),
        ],
    )
    .unwrap();
    for method in [
        BufferMethod::Sampling,
        BufferMethod::Optimization { presample: false },
    ] {
        for seed in 0..4 {
            let o = opts(method, false, false);
            let alone = run(&inst, &[ToBuffer(0)], o, seed);
            let with_step = run(&inst, &[ToBuffer(0), StartToGoal(2)], o, seed);
            let buffer = alone.moves[0].to;
            if buffer.x < 25.0 {
                assert_eq!(with_step.moves[0].to, buffer, "{method:?} seed {seed}");
            }
        }
    }
}

#[test]
fn generation_keeps_valid_poses_and_places_the_rest() {
    let inst = Instance::new(
        None,
        Workspace {
            width: 10.0,
            height: 10.0,
        },
        vec![
            disc(0, (2.0, 2.0), (8.0, 8.0)),
            disc(1, (8.0, 8.0), (2.0, 2.0)),
            disc(2, (5.0, 5.0), (5.0, 5.0)),
        ],
    )
    .unwrap();
    let scene = Scene::new(&inst);
    let obstacle = scene.footprint(2, Pose::new(5.0, 5.0, 0.0));
    let kept = Pose::new(2.0, 8.0, 0.0);
    // Objects 0 and 1 left their starts at tick 1; the buffers are born at tick 2, so only
    // object 2 is in their way.
    let start = inst.arrangement(Side::Start);
    let mut obstacles = Obstacles::new(&scene, &start);
    obstacles.leave(0, 1);
    obstacles.leave(1, 1);
    let cons = Constraints {
        obstacles,
        targets: Targets::new(&scene, &start, &inst.arrangement(Side::Goal)),
        cell: super::index::cell_size(&scene),
    };
    let buffer = |object, pose| LiveBuffer {
        pose,
        ..LiveBuffer::new(
            object,
            2,
            super::index::NEVER,
            [inst.objects()[object].start, inst.objects()[object].goal],
        )
    };
    for method in [
        BufferMethod::Sampling,
        BufferMethod::Optimization { presample: false },
    ] {
        let mut live = vec![buffer(0, Some(kept)), buffer(1, None)];
        let mut rng = rng_from_seed(1);
        assert!(generate(
            &scene,
            &cons,
            &mut live,
            &opts(method, false, false),
            &mut rng,
            &Budget::unlimited()
        ));
        assert_eq!(live[0].pose, Some(kept), "{method:?}: a valid buffer stays");
        let p = live[1].pose.expect("placed");
        let f = scene.footprint(1, p);
        assert!(scene.inside(&f) && !scene.overlap(&f, &obstacle));
        assert!(
            !scene.overlap(&f, &scene.footprint(0, kept)),
            "{method:?}: buffers apart"
        );
    }
    // An expired budget places nothing and leaves the poses as they were.
    let mut live = vec![buffer(0, None)];
    let mut rng = rng_from_seed(1);
    let gone = Budget::with_time_limit(std::time::Duration::ZERO);
    assert!(!generate(
        &scene,
        &cons,
        &mut live,
        &opts(BufferMethod::Sampling, false, false),
        &mut rng,
        &gone
    ));
    assert_eq!(live[0].pose, None);
}

/// A full-width slab moving from the bottom band to the top band, and two discs swapping in
/// the middle: the top band is free while disc 0 is buffered.
fn slab_table() -> Instance {
    let slab = ObjectSpec {
        id: 2,
        shape: Shape::Rectangle {
            length: 10.0,
            width: 3.0,
        },
        start: Pose::new(5.25, 1.5, 0.0),
        goal: Pose::new(5.25, 10.5, 0.0),
        weight: 1.0,
    };
    Instance::new(
        None,
        Workspace {
            width: 10.5,
            height: 12.0,
        },
        vec![
            disc(0, (3.0, 6.0), (7.0, 6.0)),
            disc(1, (7.0, 6.0), (3.0, 6.0)),
            slab,
        ],
    )
    .unwrap()
}

#[test]
fn near_scoring_keeps_buffers_off_goals_still_to_be_filled() {
    // The slab's goal is filled after the swap: only the soft constraint keeps disc 0 away.
    let inst = slab_table();
    let scene = Scene::new(&inst);
    let slab_goal = scene.footprint(2, inst.objects()[2].goal);
    let steps = [ToBuffer(0), StartToGoal(1), StartToGoal(2), BufferToGoal(0)];
    let mut plain_obstructs = 0;
    for seed in 0..12 {
        let near = run(&inst, &steps, opts(BufferMethod::Sampling, true, false), seed);
        assert!(near.complete);
        let f = scene.footprint(0, near.moves[0].to);
        assert!(
            !scene.overlap(&f, &slab_goal),
            "+near (seed {seed}): {:?}",
            near.moves[0]
        );
        // Uniform SP picks the band at first; the slab's fill then moves the buffer: see the
        // first choice through one generation round.
        let (cons, mut live) = slab_buffer(&inst, &scene, 4);
        let mut rng = rng_from_seed(seed);
        let plain = opts(BufferMethod::Sampling, false, false);
        assert!(generate(
            &scene,
            &cons,
            &mut live,
            &plain,
            &mut rng,
            &Budget::unlimited()
        ));
        let f = scene.footprint(0, live[0].pose.expect("placed"));
        plain_obstructs += usize::from(scene.overlap(&f, &slab_goal));
    }
    assert!(
        plain_obstructs > 0,
        "uniform SP never used the top band: the case tests nothing"
    );
}

/// The constraints at tick 1 of the slab table's walk, the slab's goal planned at tick 3,
/// and disc 0's buffer, born at 1, leaving at `leaves`.
fn slab_buffer(inst: &Instance, scene: &Scene, leaves: index::Tick) -> (Constraints, Vec<LiveBuffer>) {
    let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    let mut obstacles = Obstacles::new(scene, &start);
    obstacles.leave(0, 1);
    let mut targets = Targets::new(scene, &start, &goal);
    targets.schedule(1, 2);
    targets.schedule(2, 3);
    targets.schedule(0, leaves);
    let cons = Constraints {
        obstacles,
        targets,
        cell: index::cell_size(scene),
    };
    let hints = [start.pose(0), goal.pose(0)];
    (cons, vec![LiveBuffer::new(0, 1, leaves, hints)])
}

/// `+near` scores a buffer pose by the goals filled while the buffer stands: one that leaves
/// before the slab moves may take the band (a free pose obstructing nothing is taken at
/// once), one that leaves after never does.
#[test]
fn near_scoring_counts_only_goals_filled_within_the_buffers_lifetime() {
    let inst = slab_table();
    let scene = Scene::new(&inst);
    let slab_goal = scene.footprint(2, inst.objects()[2].goal);
    let near = opts(BufferMethod::Sampling, true, false);
    let mut in_band = [0, 0];
    for seed in 0..40 {
        for (k, leaves) in [2, 4].into_iter().enumerate() {
            let (cons, mut live) = slab_buffer(&inst, &scene, leaves);
            let mut rng = rng_from_seed(seed);
            assert!(generate(
                &scene,
                &cons,
                &mut live,
                &near,
                &mut rng,
                &Budget::unlimited()
            ));
            let f = scene.footprint(0, live[0].pose.expect("placed"));
            assert_eq!(
                cons.obstruction(&scene, &live[0], &f),
                0,
                "seed {seed}, leaves {leaves}"
            );
            in_band[k] += usize::from(scene.overlap(&f, &slab_goal));
        }
    }
    assert_eq!(
        in_band[1], 0,
        "a buffer standing while the slab moves avoids its goal"
    );
    assert!(
        in_band[0] > 0,
        "a buffer gone before the slab moves never used the band: {in_band:?}"
    );
}

/// [`Targets::obstructed`] counts the goals of other objects not filled yet and planned before
/// the buffer leaves; filled ones and later ones are not counted.
#[test]
fn obstruction_counts_goals_planned_before_the_buffer_leaves() {
    let inst = slab_table();
    let scene = Scene::new(&inst);
    let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    let mut targets = Targets::new(&scene, &start, &goal);
    targets.schedule(2, 3);
    let on_slab_goal = scene.footprint(0, Pose::new(5.0, 10.5, 0.0));
    assert_eq!(targets.planned(2), 3);
    assert_eq!(
        targets.obstructed(&scene, 0, 3, &on_slab_goal),
        0,
        "filled as it leaves"
    );
    assert_eq!(targets.obstructed(&scene, 0, 4, &on_slab_goal), 1);
    assert_eq!(targets.obstructed(&scene, 2, 4, &on_slab_goal), 0, "its own goal");
    targets.fill(2, 3);
    assert_eq!(
        targets.obstructed(&scene, 0, 4, &on_slab_goal),
        0,
        "filled: a hard constraint now"
    );
}

#[test]
fn an_expired_budget_executes_nothing() {
    let inst = needs_relocation();
    let scene = Scene::new(&inst);
    let start = inst.arrangement(Side::Start);
    let goal = inst.arrangement(Side::Goal);
    let mut rng = rng_from_seed(0);
    let gone = Budget::with_time_limit(std::time::Duration::ZERO);
    let steps = [StartToGoal(1), StartToGoal(0), StartToGoal(2)];
    let a = allocate(
        &scene,
        &start,
        &goal,
        &steps,
        &opts(BufferMethod::Sampling, false, false),
        &mut rng,
        &gone,
    );
    assert!(!a.complete && a.moves.is_empty());
    assert_eq!(a.reached, start);
}

/// The budget's collision-test cap stops the walk at the step where it is reached, as the
/// deadline does: the same plan uncapped, a shorter prefix under a cap below its tests.
#[test]
fn the_check_cap_stops_allocation_at_a_step() {
    let inst = needs_relocation();
    let steps = [ToBuffer(0), StartToGoal(2), StartToGoal(1), BufferToGoal(0)];
    let o = opts(BufferMethod::Sampling, false, true);
    let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
    let scene = Scene::new(&inst);
    let full = allocate(
        &scene,
        &start,
        &goal,
        &steps,
        &o,
        &mut rng_from_seed(4),
        &Budget::unlimited(),
    );
    assert!(full.complete);
    let used = scene.collision_checks();
    assert!(used > 1, "the plan needs collision tests");
    for cap in [0, used / 2] {
        let scene = Scene::new(&inst);
        let capped = Budget::unlimited().metered(scene.meter()).with_max_checks(cap);
        let a = allocate(&scene, &start, &goal, &steps, &o, &mut rng_from_seed(4), &capped);
        assert!(!a.complete, "cap {cap} of {used}");
        assert!(a.moves.len() < full.moves.len());
        assert_eq!(
            a.moves[..],
            full.moves[..a.moves.len()],
            "a prefix of the same plan"
        );
        assert_eq!(replay(&scene, &start, &a.moves), a.reached);
    }
}

/// The spatial index visits, for any buffer and candidate, exactly the footprints (in the same
/// order) that the per-buffer lists of a brute-force walk hold and that pass the box test:
/// random walks of leaves, goal fills and retired buffers over generated mixed-shape tables.
#[test]
fn obstacle_index_matches_brute_force_lists() {
    use rand::RngExt;
    for seed in 0..12u64 {
        let (spec, inst) = mixed_table(8 + 3 * seed, seed);
        let scene = Scene::new(&inst);
        let n = inst.len();
        let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
        let mut rng = rng_from_seed(seed);
        let mut index = Obstacles::new(&scene, &start);
        // Brute force: where each object stands (None: in a buffer) and each live buffer's
        // list, built the way Algorithm 1 states it.
        let mut standing: Vec<Option<Pose>> = start.iter().copied().map(Some).collect();
        let mut live: Vec<(usize, usize, Vec<Footprint>, Pose)> = Vec::new(); // object, born, list, pose
        let mut order: Vec<usize> = (0..n).collect();
        rand::seq::SliceRandom::shuffle(&mut order[..], &mut rng);
        let mut tick = 0;
        for &o in &order {
            tick += 1;
            if rng.random_bool(0.5) {
                // o -> buffer (at a random pose), later buffer -> goal.
                let list = (0..n)
                    .filter(|&k| k != o)
                    .filter_map(|k| standing[k].map(|p| scene.footprint(k, p)))
                    .collect();
                let pose = Pose::new(
                    rng.random_range(0.0..inst.workspace().width),
                    rng.random_range(0.0..inst.workspace().height),
                    0.3,
                );
                live.push((o, tick, list, pose));
                index.leave(o, tick);
                standing[o] = None;
            } else {
                let f = scene.footprint(o, goal.pose(o));
                for b in live.iter_mut().filter(|b| b.0 != o) {
                    b.2.push(f.clone());
                }
                index.fill(o, f, tick);
                index.leave(o, tick);
                standing[o] = Some(goal.pose(o));
            }
            // Now and then the oldest buffer retires (to its goal).
            if !live.is_empty() && rng.random_bool(0.4) {
                tick += 1;
                let (b, _, _, pose) = live.remove(0);
                let g = scene.footprint(b, goal.pose(b));
                for other in live.iter_mut() {
                    other.2.push(g.clone());
                }
                index.fill(b, g, tick);
                let fb = scene.footprint(b, pose);
                for other in live.iter_mut() {
                    other.2.push(fb.clone());
                }
                index.freeze(b, fb, tick);
                standing[b] = Some(goal.pose(b));
            }
            // Compare on random candidates of every live buffer.
            for (b, born, list, _) in &live {
                for _ in 0..6 {
                    let p = Pose::new(
                        rng.random_range(0.0..inst.workspace().width),
                        rng.random_range(0.0..inst.workspace().height),
                        rng.random_range(0.0..6.0),
                    );
                    let f = scene.footprint(*b, p);
                    let expected: Vec<Aabbish> = list
                        .iter()
                        .filter(|a| scene.boxes_near(a, &f))
                        .map(boxes)
                        .collect();
                    let mut got = Vec::new();
                    index.any_near(&scene, *b, *born, &f, |a| {
                        got.push(boxes(a));
                        false
                    });
                    assert_eq!(got, expected, "{spec}: object {b} born {born} at tick {tick}");
                }
            }
        }
    }
}

/// The live buffers' index answers what a scan of every held footprint answers, through
/// random puts, moves and takes of buffers on generated mixed-shape tables.
#[test]
fn live_index_matches_a_scan_of_the_live_buffers() {
    use super::index::{LiveIndex, Occupied};
    use rand::RngExt;
    for seed in 0..8u64 {
        let (spec, inst) = mixed_table(20 + 10 * seed, seed);
        let scene = Scene::new(&inst);
        let (n, ws) = (inst.len(), inst.workspace());
        let mut rng = rng_from_seed(seed);
        let pose = |rng: &mut crate::rng::Rng| {
            Pose::new(
                rng.random_range(0.0..ws.width),
                rng.random_range(0.0..ws.height),
                rng.random_range(0.0..6.0),
            )
        };
        let mut index = LiveIndex::new(&scene, index::cell_size(&scene));
        let mut held: Vec<Option<Pose>> = vec![None; n];
        for step in 0..400 {
            let o = rng.random_range(0..n);
            if rng.random_bool(0.3) {
                index.take(o);
                held[o] = None;
            } else {
                let p = pose(&mut rng);
                index.put(o, p, scene.footprint(o, p));
                held[o] = Some(p);
            }
            let q = rng.random_range(0..n);
            let f = scene.footprint(q, pose(&mut rng));
            let expected: Vec<usize> = (0..n)
                .filter(|&k| k != q)
                .filter(|&k| held[k].is_some_and(|p| scene.overlap(&scene.footprint(k, p), &f)))
                .collect();
            let mut got = Vec::new();
            index.overlapping(&scene, &f, q, |k| got.push(k));
            assert_eq!(got, expected, "{spec}, step {step}");
            let any = (0..n).any(|k| held[k].is_some_and(|p| scene.overlap(&scene.footprint(k, p), &f)));
            assert_eq!(index.any_overlap(&scene, &f), any, "{spec}, step {step}");
            assert!((0..n).all(|k| index.pose(k) == held[k]));
        }
    }
}

/// A generated mixed-shape table of `n` objects at density 0.4, with its spec.
fn mixed_table(n: u64, seed: u64) -> (String, Instance) {
    let spec = format!("mixed:n={n}:density=0.4:seed={seed}");
    let inst = crate::generate::generate(&spec.parse().unwrap()).unwrap();
    (spec, inst)
}

type Aabbish = [u64; 4];

/// A footprint's identity for the comparison: the bits of its bounding box.
fn boxes(f: &Footprint) -> Aabbish {
    let b = f.aabb();
    [
        b.min[0].to_bits(),
        b.min[1].to_bits(),
        b.max[0].to_bits(),
        b.max[1].to_bits(),
    ]
}
