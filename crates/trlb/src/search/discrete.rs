//! The discrete search over candidate poses, for small instances: weighted A* over
//! arrangements whose poses are drawn from a candidate set per object, refined level by level.
//! `+fallback` ([`search`]) stops at its first plan of weight 3; `optimal` ([`optimal`]) runs
//! weights 3, 2, 1.5 and 1 at each level, each pass pruned by the best plan so far, and says
//! what it proved ([`Claim`]).
//!
//! The TRLB trees only move objects along primitive plans, whose buffers must stay valid for
//! their whole lifetime; in tiny dense workspaces ("dense-small": 5 discs at density 0.6) a
//! plan often has to shuffle several objects aside first, which the trees find only by luck.
//! Here every single pick-n-place to a free candidate is an edge of cost 1, and states are
//! ordered by `g + w x h`, `h` the lower bound of the state's arrangement ([`Heuristic`]:
//! admissible from any arrangement; the search reopens states reached by shorter paths, so
//! weight 1 gives a shortest plan among the candidates). Collision tests between candidates
//! are done once per level, up front, into a bit matrix.
//!
//! Candidates of an object at every level: its start and goal; *contact poses* against the
//! other objects' start and goal footprints and the walls (for a disc, every pose touching
//! two of them: the vertices of its free space whatever subset of the others is in place; for
//! other shapes, poses slid along rays from each footprint until they touch it); seeded random
//! poses over the other objects' start and goal regions (free once those objects moved); and
//! a grid over the workspace. [`LEVELS`] says which of these each level holds: finer grids,
//! more samples and rays, more candidates in all, level after level. A level ends when
//! its open list empties (no plan among its candidates) or it holds [`FALLBACK_MAX_STATES`]
//! states; the search then goes on at the next level. After the last (finest) level the
//! status says which: [`Status::NoPlanAtResolution`] or [`Status::NodeLimit`]. Any limit of
//! the run's budget ends the search at once with that limit's status.
//!
//! Memory: at most [`FALLBACK_MAX_STATES`] states of about 130 bytes (their fixed-size key of
//! 16 indices twice, parent, cost, heuristic, open-list entries) plus the conflict matrix of
//! `MAX_CANDIDATES^2` bits (18 MiB) at the finest level, one level (and pass) at a time, and
//! the heuristic's memory (at most [`HEURISTIC_MEMORY`] graphs of 33 bytes): about 190 MiB at
//! most.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};
use std::time::Duration;

use rand::RngExt;

use crate::geometry;
use crate::graph;
use crate::model::{Arrangement, Instance, Pose};
use crate::plan::Move;
use crate::run::{Claim, Run, Status};

/// Largest instance the fallback is used for.
pub(crate) const FALLBACK_MAX_OBJECTS: usize = 12;
/// Largest instance the `optimal` planner takes (states hold one `u16` per object).
pub(crate) const OPTIMAL_MAX_OBJECTS: usize = 16;
/// What one refinement level puts in the candidate sets.
struct Level {
    /// Upper bound on candidate poses over all objects (bit matrix of `cap^2` bits).
    cap: usize,
    /// Contact poses against the others' start and goal footprints and the walls.
    contacts: bool,
    /// Random poses per anchor footprint (and rays per anchor for non-disc contacts, x4).
    samples: usize,
    /// Grid spacing as a fraction of the object's size before coarsening (0: no grid).
    spacing: f64,
    /// Grid shifted by half a step (poses the previous grid missed).
    shifted: bool,
}

/// The refinement levels, in order; the last one is the finest resolution the search tries.
/// Level 0 is the contact poses alone (few candidates, so its state space is searched out
/// fast); every later level keeps the contacts and adds random poses around the anchors and a
/// grid, the samples doubling and the grid twice as fine from one level to the next (level 2's
/// grid shifted by half a step, so it holds poses level 1's missed).
const LEVELS: [Level; 4] = [
    Level {
        cap: 4096,
        contacts: true,
        samples: 0,
        spacing: 0.0,
        shifted: false,
    },
    Level {
        cap: 4096,
        contacts: true,
        samples: 4,
        spacing: 0.25,
        shifted: false,
    },
    Level {
        cap: 8192,
        contacts: true,
        samples: 8,
        spacing: 0.125,
        shifted: true,
    },
    Level {
        cap: 12288,
        contacts: true,
        samples: 16,
        spacing: 0.0625,
        shifted: false,
    },
];
/// The largest cap of [`LEVELS`] (indices fit a `u16`).
const MAX_CANDIDATES: usize = 12288;
/// States kept by one level before it gives up (memory bound), whatever the node cap says;
/// the solved shared dense-small pairs need up to ~240,000.
const FALLBACK_MAX_STATES: usize = 1_000_000;
/// Rays per anchor footprint for the contact poses of a non-disc object, per sample of the
/// level (at least 16).
const RAYS_PER_SAMPLE: usize = 4;
/// Candidates of one object tested against another object's between two budget checks while
/// the conflicts are computed (at most ~200,000 pairs: milliseconds even for polygons).
const CHUNK: usize = 64;

/// A state: the global candidate index of every object (entries past `n` are 0). Fixed size,
/// so states live inline in the arena and the index (no allocation per state).
type State = [u16; OPTIMAL_MAX_OBJECTS];

/// A multiply-rotate hash for states (a few u16 words): several times faster than the
/// default SipHash on the search's hot path; states are not adversarial input.
#[derive(Default)]
struct StateHasher(u64);

impl Hasher for StateHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.0 = (self.0.rotate_left(5) ^ u64::from_le_bytes(word)).wrapping_mul(0x517c_c1b7_2722_0a95);
        }
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

/// A plan of the discrete search and what it proved.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Found {
    /// The plan; `None` when the search was given a plan's length as its bound
    /// ([`optimal_below`]) and found no shorter one: `claim` is then about that plan.
    pub moves: Option<Vec<Move>>,
    /// Actions of the plan (of the given one when `moves` is `None`).
    pub len: usize,
    /// What the search proved about it; `None` only for a given plan it proved nothing about.
    pub claim: Option<Claim>,
}

/// How one weighted pass over a level ended.
enum LevelEnd {
    /// A plan (shorter than the incumbent, when there is one).
    Found(Vec<Move>),
    /// The open list emptied: no plan (shorter than the incumbent) among this level's
    /// candidates.
    Exhausted,
    /// The level's state cap was reached.
    Capped,
    /// A limit of the run's budget.
    Limit(Status),
}

/// Heuristic weights in halves (6 is weight 3): `+fallback` stops at the first plan of
/// weight 3, its weight before it became this search; `optimal` goes on with 2, 1.5 and 1,
/// each pass only looking for plans shorter than the last (restarting weighted A*, the
/// anytime scheme of ARA* without its reuse of the previous pass's states).
const FALLBACK_WEIGHTS: [u32; 1] = [6];
const OPTIMAL_WEIGHTS: [u32; 4] = [6, 4, 3, 2];

/// `+fallback`: runs the search within the run's budget (its expansions count as the run's):
/// level after level of [`LEVELS`] until a plan is found, a limit of the budget is reached,
/// or the finest level ends. Returns as soon as `run.limit()` names a limit, with that
/// limit's status.
pub(crate) fn search(run: &mut Run, start: &Arrangement, goal: &Arrangement) -> Result<Vec<Move>, Status> {
    if start.len() > FALLBACK_MAX_OBJECTS {
        return Err(Status::AttemptsExhausted);
    }
    let found = search_levels(run, start, goal, &LEVELS, &FALLBACK_WEIGHTS, None)?;
    // Without a given plan every result holds a plan of its own.
    found.moves.ok_or(Status::AttemptsExhausted)
}

/// `optimal` (ours): weighted A* with weights decreasing to 1 at every level of [`LEVELS`],
/// each level's passes pruned by the best plan so far, until the plan meets the lower bound
/// of the start, the finest level is done or a limit of the budget is reached (then the best
/// plan so far, or that limit's status without one). [`Status::NoPlanAtResolution`] when
/// the finest level was searched out without a plan, [`Status::NodeLimit`] when it filled
/// up. Instances of at most [`OPTIMAL_MAX_OBJECTS`] objects (else `AttemptsExhausted`; `solve`
/// refuses them first with a typed error). The result always holds a plan and its claim.
pub(crate) fn optimal(run: &mut Run, start: &Arrangement, goal: &Arrangement) -> Result<Found, Status> {
    optimal_below(run, start, goal, None)
}

/// [`optimal`] seeded with the length `bound` of a plan known already (`auto`'s): every pass
/// prunes the states whose actions so far + heuristic reach it, so the search only looks for
/// shorter plans from its first pass on. When a level is searched out without one, the known
/// plan is optimal among that level's candidates: `moves: None` with that claim. `Err` when
/// it found no shorter plan and proved nothing (a limit first).
pub(crate) fn optimal_below(
    run: &mut Run,
    start: &Arrangement,
    goal: &Arrangement,
    bound: Option<usize>,
) -> Result<Found, Status> {
    if start.len() > OPTIMAL_MAX_OBJECTS {
        return Err(Status::AttemptsExhausted);
    }
    // The finest level usually runs to the deadline; the plan found before must still be
    // cleaned up and validated within the limit, or the caller loses it (at 5 discs and
    // density 0.5 that cost half of the plans at 10 s).
    let whole = run.budget.clone();
    let reserve = whole
        .remaining()
        .map_or(Duration::ZERO, |r| (r / 20).min(CHECK_RESERVE));
    run.budget = whole.reserving(reserve);
    let found = search_levels(run, start, goal, &LEVELS, &OPTIMAL_WEIGHTS, bound);
    run.budget = whole;
    found
}

/// Time `optimal` leaves its caller before the deadline (at most a twentieth of the time
/// left) to clean up and validate its plan: microseconds of work for 16 objects and a hundred
/// actions, but on a machine loaded 6-fold 50 ms still lost 3 of 10 plans at 5 discs and
/// density 0.5 (the process waits for a core between the search and the check).
const CHECK_RESERVE: Duration = Duration::from_millis(500);

/// The search over the given levels with the given weight schedule (one weight: the first
/// plan is returned; several: each pass prunes by the best plan of the ones before, or by
/// `bound`, the length of a plan known outside, until one is found).
fn search_levels(
    run: &mut Run,
    start: &Arrangement,
    goal: &Arrangement,
    levels: &[Level],
    weights: &[u32],
    bound: Option<usize>,
) -> Result<Found, Status> {
    let n = start.len();
    let anytime = weights.len() > 1;
    // One state below the cap, so that the run's own node check never fires on a level that
    // is only full: a full level refines, the run's limits end the search.
    let max_states = FALLBACK_MAX_STATES
        .min(run.budget.node_cap(n))
        .saturating_sub(1)
        .max(1);
    let mut last = Status::NoPlanAtResolution;
    // The incumbent: the given plan (nothing proved about it yet), then the search's own.
    let mut best: Option<Found> = bound.map(|len| Found {
        moves: None,
        len,
        claim: None,
    });
    let mut heuristic = Heuristic::default();
    // A given plan the search proved nothing about is no result.
    let stop = |best: Option<Found>, s: Status| best.filter(|f| f.claim.is_some()).ok_or(s);
    for (k, level) in levels.iter().enumerate() {
        // The previous level's states are gone.
        run.set_nodes(0);
        if let Some(s) = run.limit() {
            return stop(best, s);
        }
        let cands = match candidate_poses(run, start, goal, level).and_then(|p| Candidates::new(run, p)) {
            Ok(c) => c,
            Err(s) => return stop(best, s),
        };
        for &w in weights {
            let incumbent = best.as_ref().map(|f| f.len as u32);
            let pass = search_level(run, &cands, start, goal, w, incumbent, max_states, &mut heuristic);
            let claim = |optimal: bool, bound: u32| {
                Some(Claim {
                    level: k,
                    optimal,
                    lower_bound: bound as usize,
                })
            };
            let keep_proof = best.as_ref().is_some_and(|f| f.claim.is_some_and(|c| c.optimal));
            match pass.end {
                LevelEnd::Found(moves) => {
                    // At weight 1 the first plan popped is a shortest one.
                    let closed = w == 2;
                    let len = moves.len() as u32;
                    best = Some(Found {
                        len: moves.len(),
                        moves: Some(moves),
                        claim: claim(closed, if closed { len } else { pass.bound.min(len) }),
                    });
                    if !anytime {
                        return Ok(best.expect("just set"));
                    }
                    if closed {
                        break;
                    }
                }
                LevelEnd::Exhausted => {
                    // Searched out with reopening: complete whatever the weight.
                    match &mut best {
                        Some(f) => f.claim = claim(true, f.len as u32),
                        None => last = Status::NoPlanAtResolution,
                    }
                    break;
                }
                LevelEnd::Capped => {
                    match &mut best {
                        Some(f) if !keep_proof => f.claim = claim(false, pass.bound),
                        Some(_) => {}
                        None => last = Status::NodeLimit,
                    }
                    break;
                }
                LevelEnd::Limit(s) => {
                    if let Some(f) = best.as_mut().filter(|_| !keep_proof) {
                        f.claim = claim(false, pass.bound);
                    }
                    return stop(best, s);
                }
            }
        }
        if let Some(f) = &best {
            // A plan meeting the lower bound of the start is shortest among all plans.
            if f.len as u32 <= heuristic.of_start(run, &cands, start, goal) {
                return stop(best, last);
            }
        }
    }
    match best {
        Some(f) if f.claim.is_some() => Ok(f),
        // A given plan and a finest level that filled up before proving anything about it.
        Some(_) => Err(Status::NodeLimit),
        None => Err(last),
    }
}

/// The box of reference points at which object `i` turned by `theta` lies in the workspace,
/// narrowed to the reach's bounding box (`Instance::reach_box`): `[lx, hx, ly, hy]`, `None`
/// when it fits nowhere. Candidates in it may still be out of reach: `candidate_poses` drops
/// those.
fn pose_box(inst: &Instance, i: usize, theta: f64) -> Option<[f64; 4]> {
    let ws = inst.workspace();
    let [x0, x1, y0, y1] = inst.shape_geometry(i).extents(theta);
    let b = [-x0, ws.width - x1, -y0, ws.height - y1];
    (b[0] <= b[1] && b[2] <= b[3]).then(|| inst.reach_box(b))
}

/// `(x, y)` moved into `b` when it is outside by at most `slack` (rounding of contact
/// computations), `None` when farther out.
fn into_box(b: [f64; 4], x: f64, y: f64, slack: f64) -> Option<(f64, f64)> {
    let ok = x >= b[0] - slack && x <= b[1] + slack && y >= b[2] - slack && y <= b[3] + slack;
    ok.then(|| (x.clamp(b[0], b[1]), y.clamp(b[2], b[3])))
}

/// Candidate poses of every object at `level`: index 0 its start, 1 its goal, then contact
/// poses, random poses over the others' regions and a grid, at most
/// `level.cap / n` in all (the orientations of its start and goal), every one reachable.
/// Checks the run's limits before each object (slid contacts cost thousands of tests).
fn candidate_poses(
    run: &mut Run,
    start: &Arrangement,
    goal: &Arrangement,
    level: &Level,
) -> Result<Vec<Vec<Pose>>, Status> {
    let inst = run.scene.instance;
    let n = start.len();
    let per_object = level.cap / n.max(1);
    let mut all = Vec::with_capacity(n);
    for i in 0..n {
        if let Some(s) = run.limit() {
            return Err(s);
        }
        let g = inst.shape_geometry(i);
        let size = g.bounding_radius();
        let thetas: Vec<f64> = if start.pose(i).theta == goal.pose(i).theta {
            vec![goal.pose(i).theta]
        } else {
            vec![start.pose(i).theta, goal.pose(i).theta]
        };
        // Other objects' start and goal poses: what contact and random poses are built around.
        let anchors: Vec<(usize, Pose)> = (0..n)
            .filter(|&j| j != i)
            .flat_map(|j| [(j, start.pose(j)), (j, goal.pose(j))])
            .collect();
        let mut c = vec![start.pose(i), goal.pose(i)];
        for &th in thetas.iter().filter(|_| level.contacts) {
            let Some(b) = pose_box(inst, i, th) else { continue };
            let rays = (RAYS_PER_SAMPLE * level.samples).max(16);
            match inst.objects()[i].shape.disc_radius() {
                Some(r) => {
                    disc_contacts(inst, r, b, &anchors, th, &mut c);
                    // Anchors of other shapes: slid contacts.
                    let others: Vec<(usize, Pose)> = anchors
                        .iter()
                        .copied()
                        .filter(|&(j, _)| inst.objects()[j].shape.disc_radius().is_none())
                        .collect();
                    slid_contacts(run, i, b, &others, th, rays, &mut c);
                }
                None => slid_contacts(run, i, b, &anchors, th, rays, &mut c),
            }
        }
        for &(j, q) in &anchors {
            let reach = inst.shape_geometry(j).bounding_radius();
            for _ in 0..level.samples {
                let th = thetas[run.pick(thetas.len())];
                let Some(b) = pose_box(inst, i, th) else { continue };
                let x = run.rng.random_range(-reach..=reach);
                let y = run.rng.random_range(-reach..=reach);
                let (x, y) = ((q.x + x).clamp(b[0], b[1]), (q.y + y).clamp(b[2], b[3]));
                c.push(Pose::new(x, y, th));
            }
        }
        dedupe(&mut c, 1e-3 * size);
        keep_reachable(inst, [start.pose(i), goal.pose(i)], &mut c);
        c.truncate(per_object.max(2));
        if level.spacing > 0.0 {
            let budget = per_object.saturating_sub(c.len());
            grid(
                inst,
                i,
                &thetas,
                level.spacing * size,
                level.shifted,
                budget,
                &mut c,
            );
        }
        keep_reachable(inst, [start.pose(i), goal.pose(i)], &mut c);
        all.push(c);
    }
    Ok(all)
}

/// Drops the candidates the robot does not reach, keeping the search's start and goal poses
/// `ends` (reachable, as every pose of a plan is: the indices 0 and 1 must stay theirs).
fn keep_reachable(inst: &Instance, ends: [Pose; 2], c: &mut Vec<Pose>) {
    if !inst.robot().reaches_everything() {
        c.retain(|p| ends.contains(p) || inst.reaches(p));
    }
}

/// Poses of a disc of radius `r` touching two of: the anchors' footprints (discs only) and the
/// walls. The free space of the disc among any subset of the anchors is the box `b` minus
/// discs of radius `r + r_j`; when it is not empty it has such a vertex (a corner of the box,
/// or a crossing of two of these circles or of one with a side), so these poses meet every
/// free region whenever the other objects (discs) stand at their starts or goals.
fn disc_contacts(
    inst: &Instance,
    r: f64,
    b: [f64; 4],
    anchors: &[(usize, Pose)],
    th: f64,
    out: &mut Vec<Pose>,
) {
    let circles: Vec<([f64; 2], f64)> = anchors
        .iter()
        .filter_map(|&(j, q)| {
            inst.objects()[j]
                .shape
                .disc_radius()
                .map(|rj| ([q.x, q.y], r + rj))
        })
        .collect();
    let slack = 1e-9 * (b[1] - b[0] + b[3] - b[2] + r);
    let mut push = |x: f64, y: f64| {
        if let Some((x, y)) = into_box(b, x, y, slack) {
            out.push(Pose::new(x, y, th));
        }
    };
    for &(x, y) in &[(b[0], b[2]), (b[1], b[2]), (b[0], b[3]), (b[1], b[3])] {
        push(x, y);
    }
    for (k, &(c1, r1)) in circles.iter().enumerate() {
        // With the sides x = const and y = const.
        for (axis, v) in [(0, b[0]), (0, b[1]), (1, b[2]), (1, b[3])] {
            let d = v - c1[axis];
            let h2 = r1 * r1 - d * d;
            if h2 < 0.0 {
                continue;
            }
            let h = h2.sqrt();
            for s in [-h, h] {
                if axis == 0 {
                    push(v, c1[1] + s);
                } else {
                    push(c1[0] + s, v);
                }
            }
        }
        for &(c2, r2) in &circles[k + 1..] {
            let (dx, dy) = (c2[0] - c1[0], c2[1] - c1[1]);
            let d2 = dx * dx + dy * dy;
            let d = d2.sqrt();
            if d == 0.0 || d > r1 + r2 || d < (r1 - r2).abs() {
                continue;
            }
            let a = (r1 * r1 - r2 * r2 + d2) / (2.0 * d);
            let h = (r1 * r1 - a * a).max(0.0).sqrt();
            let (mx, my) = (c1[0] + a * dx / d, c1[1] + a * dy / d);
            let (ux, uy) = (-dy / d, dx / d);
            push(mx + h * ux, my + h * uy);
            push(mx - h * ux, my - h * uy);
        }
    }
}

/// Poses of object `i` (turned by `th`) touching an anchor's footprint: from the anchor's
/// reference point along `rays` directions, the nearest pose free of that footprint (by
/// bisection; starting beyond both bounding radii, where they cannot touch). Poses outside
/// the workspace are moved into it along the walls (they may touch a wall instead).
fn slid_contacts(
    run: &Run,
    i: usize,
    b: [f64; 4],
    anchors: &[(usize, Pose)],
    th: f64,
    rays: usize,
    out: &mut Vec<Pose>,
) {
    let scene = &run.scene;
    let inst = scene.instance;
    let ri = inst.shape_geometry(i).bounding_radius();
    for &(j, q) in anchors {
        let fj = scene.footprint(j, q);
        let far = ri + inst.shape_geometry(j).bounding_radius();
        for k in 0..rays {
            let a = std::f64::consts::TAU * (k as f64 + 0.5) / rays as f64;
            let (ux, uy) = (a.cos(), a.sin());
            let at = |t: f64| Pose::new(q.x + t * ux, q.y + t * uy, th);
            let (mut lo, mut hi) = (0.0, far);
            for _ in 0..24 {
                let mid = 0.5 * (lo + hi);
                if scene.overlap(&scene.footprint(i, at(mid)), &fj) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let p = at(hi);
            out.push(Pose::new(p.x.clamp(b[0], b[1]), p.y.clamp(b[2], b[3]), th));
        }
    }
}

/// Drops poses within `cell` of an earlier one (same orientation), keeping the order.
fn dedupe(c: &mut Vec<Pose>, cell: f64) {
    let mut seen = HashSet::new();
    c.retain(|p| {
        let key = (
            (p.x / cell).round() as i64,
            (p.y / cell).round() as i64,
            p.theta.to_bits(),
        );
        seen.insert(key)
    });
}

/// A grid over the workspace for object `i` (spacing `step`, coarsened until it fits
/// `budget`; shifted by half a step when asked).
fn grid(
    inst: &Instance,
    i: usize,
    thetas: &[f64],
    mut step: f64,
    shifted: bool,
    budget: usize,
    c: &mut Vec<Pose>,
) {
    let boxes: Vec<(f64, [f64; 4])> = thetas
        .iter()
        .filter_map(|&th| pose_box(inst, i, th).map(|b| (th, b)))
        .collect();
    let points = |step: f64| -> usize {
        let axis = |lo: f64, hi: f64| ((hi - lo) / step).floor() as usize + 1;
        boxes
            .iter()
            .map(|(_, b)| axis(b[0], b[1]) * axis(b[2], b[3]))
            .sum()
    };
    while points(step) > budget.max(16) {
        step *= 1.25;
    }
    let shift = if shifted { 0.5 } else { 0.0 };
    let before = c.len();
    for &(th, [lx, hx, ly, hy]) in &boxes {
        let nx = ((hx - lx) / step).floor() as usize;
        let ny = ((hy - ly) / step).floor() as usize;
        // Centre the grid so that it touches neither wall more than the other.
        let ox = lx + 0.5 * ((hx - lx) - nx as f64 * step);
        let oy = ly + 0.5 * ((hy - ly) - ny as f64 * step);
        for a in 0..=nx {
            for b in 0..=ny {
                let x = (ox + (a as f64 + shift) * step).min(hx);
                let y = (oy + (b as f64 + shift) * step).min(hy);
                c.push(Pose::new(x, y, th));
            }
        }
    }
    c.truncate(before + budget);
}

/// All objects' candidates numbered globally, with the conflicts between candidates of
/// different objects as a bit matrix (tested once, up front).
struct Candidates {
    poses: Vec<Vec<Pose>>,
    /// Global index of each object's first candidate.
    offset: Vec<usize>,
    words: usize,
    conflict: Vec<u64>,
}

impl Candidates {
    /// Tests every pair of candidates of different objects, checking the run's limits every
    /// [`CHUNK`] x (one object's) candidates (a fine level takes tens of millions of tests).
    fn new(run: &Run, poses: Vec<Vec<Pose>>) -> Result<Self, Status> {
        let scene = &run.scene;
        let inst = scene.instance;
        let n = poses.len();
        let offset: Vec<usize> = poses
            .iter()
            .scan(0, |acc, c| {
                let o = *acc;
                *acc += c.len();
                Some(o)
            })
            .collect();
        let total: usize = poses.iter().map(Vec::len).sum();
        debug_assert!(total <= MAX_CANDIDATES);
        let fps: Vec<Vec<geometry::Footprint>> = (0..n)
            .map(|i| poses[i].iter().map(|&p| scene.footprint(i, p)).collect())
            .collect();
        let words = total.div_ceil(64).max(1);
        let mut conflict = vec![0u64; total * words];
        for i in 0..n {
            for (k, block) in fps[i].chunks(CHUNK).enumerate() {
                for j in i + 1..n {
                    if let Some(s) = run.limit() {
                        return Err(s);
                    }
                    let mut set = |a: usize, b: usize| {
                        let (a, b) = (offset[i] + k * CHUNK + a, offset[j] + b);
                        conflict[a * words + b / 64] |= 1 << (b % 64);
                        conflict[b * words + a / 64] |= 1 << (a % 64);
                    };
                    if let (Some(ri), Some(rj)) = (
                        inst.objects()[i].shape.disc_radius(),
                        inst.objects()[j].shape.disc_radius(),
                    ) {
                        // Discs: the test of `geometry::overlaps` (penetration above the
                        // tolerance), without its dispatch: fine levels test ~10^8 pairs.
                        let reach = ri + rj - scene.tol;
                        let block = &poses[i][k * CHUNK..(k * CHUNK + CHUNK).min(poses[i].len())];
                        for (a, p) in block.iter().enumerate() {
                            for (b, q) in poses[j].iter().enumerate() {
                                let (dx, dy) = (q.x - p.x, q.y - p.y);
                                if reach > 0.0 && reach * reach > dx * dx + dy * dy {
                                    set(a, b);
                                }
                            }
                        }
                        scene.count((block.len() * poses[j].len()) as u64);
                    } else {
                        let (pairs, tests) = geometry::cross_pairs(block, &fps[j], scene.tol);
                        scene.count(tests);
                        for (a, b) in pairs {
                            set(a, b);
                        }
                    }
                }
            }
        }
        Ok(Candidates {
            poses,
            offset,
            words,
            conflict,
        })
    }

    /// The pose of object `i`'s candidate of global index `c`.
    fn pose(&self, i: usize, c: u16) -> Pose {
        self.poses[i][c as usize - self.offset[i]]
    }

    fn row(&self, a: usize) -> &[u64] {
        &self.conflict[a * self.words..(a + 1) * self.words]
    }
}

/// The states of `start` and `goal`: every object at its candidate 0 (its start), and at 1
/// (its goal) unless it starts there.
fn root_and_target(
    inst: &crate::model::Instance,
    offset: &[usize],
    start: &Arrangement,
    goal: &Arrangement,
) -> (State, State) {
    let mut root: State = [0; OPTIMAL_MAX_OBJECTS];
    let mut target: State = [0; OPTIMAL_MAX_OBJECTS];
    for i in 0..start.len() {
        root[i] = offset[i] as u16;
        let at_goal = inst.at_target(i, &start.pose(i), &goal.pose(i));
        target[i] = (offset[i] + usize::from(!at_goal)) as u16;
    }
    (root, target)
}

/// The heuristic of the search: the lower bound on actions of an arrangement (objects off
/// their goal + a minimum feedback vertex set of its dependency graph toward the goal, + 1
/// where `graph::tightened`'s parking claim applies). It is a lower bound on the actions
/// left from any arrangement, so admissible; minimum feedback vertex sets are remembered by
/// graph (many arrangements share one).
#[derive(Default)]
struct Heuristic {
    fvs: HashMap<State, u8, BuildHasherDefault<StateHasher>>,
}

/// Entries of the heuristic's memory before it is cleared (bounds its memory to ~40 MiB).
const HEURISTIC_MEMORY: usize = 1 << 20;

impl Heuristic {
    /// The bound of arrangement `s` (candidate indices) toward `target` (`goal`'s indices).
    fn toward(
        &mut self,
        run: &Run,
        cands: &Candidates,
        s: &State,
        target: &State,
        goal: &Arrangement,
    ) -> u32 {
        let n = cands.poses.len();
        let off: Vec<usize> = (0..n).filter(|&i| s[i] != target[i]).collect();
        // Successor masks over the objects off goal: i -> j when i's goal overlaps j's pose.
        let mut adj: State = [0; OPTIMAL_MAX_OBJECTS];
        for &i in &off {
            let row = cands.row(target[i] as usize);
            for &j in &off {
                let c = s[j] as usize;
                if row[c / 64] >> (c % 64) & 1 == 1 {
                    adj[i] |= 1 << j;
                }
            }
        }
        if self.fvs.len() >= HEURISTIC_MEMORY {
            self.fvs.clear();
        }
        let fvs = *self
            .fvs
            .entry(adj)
            .or_insert_with(|| graph::small_mfvs_size(&adj[..n]) as u8) as usize;
        let mut value = off.len() + fvs;
        if fvs == 1 {
            let local: Vec<(usize, usize)> = (0..off.len())
                .flat_map(|a| (0..off.len()).map(move |b| (a, b)))
                .filter(|&(a, b)| adj[off[a]] >> off[b] & 1 == 1)
                .collect();
            let g = graph::Digraph::from_edges(off.len(), &local);
            let here = Arrangement::new((0..n).map(|i| cands.pose(i, s[i])).collect());
            let lower = graph::LowerBound { value, exact: true };
            value = graph::tightened(lower, run.scene.instance, &here, goal, &off, &g).value;
        }
        value as u32
    }

    /// The bound of the start arrangement of `cands` toward `goal`.
    fn of_start(&mut self, run: &Run, cands: &Candidates, start: &Arrangement, goal: &Arrangement) -> u32 {
        let (root, target) = root_and_target(run.scene.instance, &cands.offset, start, goal);
        self.toward(run, cands, &root, &target, goal)
    }
}

/// How a pass ended, and the least `g + h` over its frontier then (with the incumbent's
/// length and the plan found): no plan over the level's candidates is shorter.
struct Pass {
    end: LevelEnd,
    bound: u32,
}

/// Weighted A* over this level's candidates: states ordered by `2g + w x h` (`w` in halves),
/// states reopened when reached by a shorter path (the heuristic need not be consistent),
/// states with `g + h >= incumbent` pruned.
#[allow(clippy::too_many_arguments)]
fn search_level(
    run: &mut Run,
    cands: &Candidates,
    start: &Arrangement,
    goal: &Arrangement,
    w: u32,
    incumbent: Option<u32>,
    max_states: usize,
    heuristic: &mut Heuristic,
) -> Pass {
    let n = start.len();
    let (poses, offset) = (&cands.poses, &cands.offset);
    let (root, target) = root_and_target(run.scene.instance, offset, start, goal);
    let prune = incumbent.unwrap_or(u32::MAX);
    let h0 = heuristic.toward(run, cands, &root, &target, goal);
    let mut states: Vec<State> = vec![root];
    let mut parent: Vec<usize> = vec![usize::MAX];
    let mut cost: Vec<u32> = vec![0];
    let mut h: Vec<u8> = vec![h0 as u8];
    // Sized once for the cap: growing a table of a million keys would stall for a rehash.
    let mut index: HashMap<State, usize, BuildHasherDefault<StateHasher>> =
        HashMap::with_capacity_and_hasher(max_states.min(1 << 20), Default::default());
    index.insert(root, 0);
    let mut open = BinaryHeap::new();
    if h0 < prune {
        open.push(Reverse((w * h0, 0u32, 0usize)));
    }
    let mut closed = vec![false];
    // Candidates blocked by the current state (any object's candidate conflicting with it).
    let mut occupied = vec![0u64; cands.words];
    let frontier =
        |open: &BinaryHeap<Reverse<(u32, u32, usize)>>, cost: &[u32], h: &[u8], closed: &[bool]| {
            open.iter()
                .filter(|Reverse((_, g, id))| !closed[*id] && *g == cost[*id])
                .map(|Reverse((_, g, id))| g + u32::from(h[*id]))
                .min()
                .unwrap_or(u32::MAX)
        };
    while let Some(Reverse((_, g, id))) = open.pop() {
        run.set_nodes(states.len());
        if let Some(s) = run.limit() {
            let bound = frontier(&open, &cost, &h, &closed)
                .min(g + u32::from(h[id]))
                .min(prune);
            return Pass {
                end: LevelEnd::Limit(s),
                bound,
            };
        }
        if closed[id] || g > cost[id] {
            continue;
        }
        closed[id] = true;
        run.expansion();
        if states[id] == target {
            let bound = frontier(&open, &cost, &h, &closed).min(g);
            return Pass {
                end: LevelEnd::Found(path(&states, &parent, id, poses, offset)),
                bound,
            };
        }
        let s = states[id];
        occupied.fill(0);
        for &c in &s[..n] {
            for (o, w) in occupied.iter_mut().zip(cands.row(c as usize)) {
                *o |= w;
            }
        }
        for i in 0..n {
            // A candidate of `i` never conflicts with `i`'s own: its free ones are the clear bits.
            for c in offset[i]..offset[i] + poses[i].len() {
                if c == s[i] as usize || occupied[c / 64] >> (c % 64) & 1 == 1 {
                    continue;
                }
                let mut t = s;
                t[i] = c as u16;
                let ng = g + 1;
                let k = match index.get(&t) {
                    Some(&k) => {
                        if ng >= cost[k] {
                            continue;
                        }
                        cost[k] = ng;
                        parent[k] = id;
                        closed[k] = false;
                        k
                    }
                    None => {
                        let ht = heuristic.toward(run, cands, &t, &target, goal);
                        if ng + ht >= prune {
                            continue;
                        }
                        if states.len() >= max_states {
                            // The state being expanded stays on the frontier: its successors
                            // are not all in the open list.
                            let dropped = (ng + ht).min(g + u32::from(h[id]));
                            let bound = frontier(&open, &cost, &h, &closed).min(dropped).min(prune);
                            return Pass {
                                end: LevelEnd::Capped,
                                bound,
                            };
                        }
                        let k = states.len();
                        index.insert(t, k);
                        states.push(t);
                        parent.push(id);
                        cost.push(ng);
                        h.push(ht as u8);
                        closed.push(false);
                        k
                    }
                };
                if ng + u32::from(h[k]) < prune {
                    open.push(Reverse((2 * ng + w * u32::from(h[k]), ng, k)));
                }
            }
        }
    }
    Pass {
        end: LevelEnd::Exhausted,
        bound: prune,
    }
}

/// Moves along the parent chain from the root to `id`.
fn path(
    states: &[State],
    parent: &[usize],
    mut id: usize,
    poses: &[Vec<Pose>],
    offset: &[usize],
) -> Vec<Move> {
    let mut moves = Vec::new();
    while parent[id] != usize::MAX {
        let p = parent[id];
        let (a, b) = (&states[p], &states[id]);
        let i = (0..poses.len())
            .find(|&i| a[i] != b[i])
            .expect("consecutive states differ in one object");
        let pose = |c: u16| poses[i][c as usize - offset[i]];
        moves.push(Move {
            object: i,
            from: pose(a[i]),
            to: pose(b[i]),
        });
        id = p;
    }
    moves.reverse();
    moves
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::{Budget, Work};
    use crate::fixtures::{cycle3, disc, packed};
    use crate::model::Shape;
    use crate::model::{ObjectSpec, Side, Workspace};
    use crate::rng::rng_from_seed;
    use crate::scene::Scene;

    /// Two unit discs swapping in a 6 x 2 corridor: one of them must wait at the far end
    /// (centre x = 5, touching the wall and the other disc's start), the only free spot.
    fn corridor() -> Instance {
        let ws = Workspace {
            width: 6.0,
            height: 2.0,
        };
        Instance::new(
            None,
            ws,
            vec![disc(0, (1.0, 1.0), (3.0, 1.0)), disc(1, (3.0, 1.0), (1.0, 1.0))],
        )
        .unwrap()
    }

    /// The levels' search on a fresh run: its result and the work it counted.
    fn run_levels(
        inst: &Instance,
        levels: &[Level],
        budget: Budget,
    ) -> (Result<(Vec<Move>, usize), Status>, Work) {
        let scene = Scene::new(inst);
        let mut run = Run::new(&scene, &budget, rng_from_seed(0));
        let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
        let r = search_levels(&mut run, &start, &goal, levels, &FALLBACK_WEIGHTS, None);
        let r = r.map(|f| (f.moves.expect("a plan"), f.claim.expect("a claim").level));
        (r, run.budget.spent())
    }

    /// Replays `moves` from the start: every move from the object's current pose to a pose
    /// inside the workspace and free of the others; ends at the goal.
    fn assert_valid(inst: &Instance, moves: &[Move]) {
        let scene = Scene::new(inst);
        let mut at: Vec<Pose> = inst.objects().iter().map(|o| o.start).collect();
        for m in moves {
            assert_eq!(at[m.object], m.from, "{m:?}");
            let f = scene.footprint(m.object, m.to);
            assert!(scene.inside(&f), "{m:?}");
            for (j, &p) in at.iter().enumerate() {
                assert!(
                    j == m.object || !scene.overlap(&f, &scene.footprint(j, p)),
                    "{m:?}"
                );
            }
            at[m.object] = m.to;
        }
        for (i, o) in inst.objects().iter().enumerate() {
            assert!(
                inst.same_pose(i, &at[i], &o.goal),
                "object {i} ends at {:?}",
                at[i]
            );
        }
    }

    /// One grid pose per object (the centre of its free box) and nothing else.
    const COARSE: Level = Level {
        cap: 64,
        contacts: false,
        samples: 0,
        spacing: 1e6,
        shifted: false,
    };
    const CONTACTS: Level = Level {
        cap: 64,
        contacts: true,
        samples: 0,
        spacing: 0.0,
        shifted: false,
    };

    #[test]
    fn a_coarse_level_without_a_plan_hands_over_to_a_finer_one() {
        let inst = corridor();
        // The centre of the corridor is taken: no plan at this resolution alone.
        let (r, _) = run_levels(&inst, &[COARSE], Budget::unlimited());
        assert_eq!(r.map(|(m, _)| m), Err(Status::NoPlanAtResolution));
        // Refined, the contact poses hold the far end of the corridor.
        let (r, work) = run_levels(&inst, &[COARSE, CONTACTS], Budget::unlimited());
        let (moves, level) = r.expect("solved after refinement");
        assert_eq!(level, 1);
        assert_eq!(moves.len(), 3, "{moves:?}");
        assert_valid(&inst, &moves);
        assert!(work.expansions > 1);
    }

    #[test]
    fn squares_get_slid_contact_poses() {
        // The corridor with 2 x 2 squares: the far end is found by sliding along a ray.
        let mut inst = corridor();
        let objs = inst
            .objects()
            .iter()
            .map(|o| ObjectSpec {
                shape: Shape::Rectangle {
                    length: 2.0,
                    width: 2.0,
                },
                ..o.clone()
            })
            .collect();
        inst = Instance::new(None, inst.workspace(), objs).unwrap();
        let (r, _) = run_levels(&inst, &[COARSE], Budget::unlimited());
        assert_eq!(r.map(|(m, _)| m), Err(Status::NoPlanAtResolution));
        let (r, _) = run_levels(&inst, &[COARSE, CONTACTS], Budget::unlimited());
        let (moves, level) = r.expect("solved after refinement");
        assert_eq!((moves.len(), level), (3, 1), "{moves:?}");
        assert_valid(&inst, &moves);
    }

    #[test]
    fn the_real_levels_solve_the_corridor_and_cycle() {
        for inst in [corridor(), cycle3()] {
            let (r, _) = run_levels(&inst, &LEVELS, Budget::unlimited());
            let (moves, _) = r.expect("solvable");
            assert_valid(&inst, &moves);
        }
    }

    #[test]
    fn no_plan_at_the_finest_level_is_reported_after_every_level() {
        // The packed swap has no plan at all: each level is searched out (the discs can only
        // shift within their slack), then the finest one names the resolution.
        let inst = packed();
        let (r, work) = run_levels(&inst, &LEVELS, Budget::unlimited());
        assert_eq!(r.map(|(m, _)| m), Err(Status::NoPlanAtResolution));
        let full = work.expansions;
        assert!(full >= LEVELS.len() as u64 && full < 100_000, "{full} expansions");
        // A cap below that work ends the search on the cap, not on the resolution.
        let (r, work) = run_levels(&inst, &LEVELS, Budget::unlimited().with_max_expansions(full - 1));
        assert_eq!(r.map(|(m, _)| m), Err(Status::ExpansionLimit));
        assert_eq!(work.expansions, full - 1);
        let (r, _) = run_levels(&inst, &LEVELS, Budget::with_time_limit(std::time::Duration::ZERO));
        assert_eq!(r.map(|(m, _)| m), Err(Status::TimeLimit));
    }

    #[test]
    fn a_full_level_refines_and_the_last_one_ends_on_the_node_cap() {
        // 50 nodes cannot hold the cycle's search at any level: every level fills up, the
        // last one reports the cap; the run's node count never passes it.
        let inst = cycle3();
        let (r, work) = run_levels(&inst, &LEVELS, Budget::unlimited().with_max_nodes(50));
        assert_eq!(r.map(|(m, _)| m), Err(Status::NodeLimit));
        assert!(
            work.nodes < 50 && work.expansions >= LEVELS.len() as u64,
            "{:?}",
            work
        );
    }

    #[test]
    fn candidates_stay_within_each_level_cap_and_are_seeded() {
        assert!(LEVELS.iter().all(|l| l.cap <= MAX_CANDIDATES) && MAX_CANDIDATES <= 1 << 16);
        assert_eq!(LEVELS.iter().map(|l| l.cap).max(), Some(MAX_CANDIDATES));
        let inst = cycle3();
        let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
        let poses = |seed: u64, level: &Level| {
            let scene = Scene::new(&inst);
            let mut run = Run::new(&scene, &Budget::unlimited(), rng_from_seed(seed));
            candidate_poses(&mut run, &start, &goal, level).unwrap()
        };
        for level in &LEVELS {
            let c = poses(0, level);
            assert!(c.iter().map(Vec::len).sum::<usize>() <= level.cap);
            for (i, ci) in c.iter().enumerate() {
                assert_eq!((ci[0], ci[1]), (start.pose(i), goal.pose(i)));
                let scene = Scene::new(&inst);
                assert!(ci.iter().all(|&p| scene.inside(&scene.footprint(i, p))));
            }
            assert_eq!(c, poses(0, level), "same seed, same candidates");
            if level.samples > 0 {
                assert_ne!(c, poses(1, level), "the random poses follow the seed");
            }
        }
    }

    /// Shortest plan lengths to the goal state of `cands` from every state that reaches it,
    /// by breadth-first search over all single moves onto free candidates (moves are
    /// reversible, so a search from the goal gives the distances to it).
    fn brute_force(inst: &Instance, cands: &Candidates) -> HashMap<State, u32> {
        let n = cands.poses.len();
        let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
        let (_, target) = root_and_target(inst, &cands.offset, &start, &goal);
        let hit = |a: usize, b: usize| cands.row(a)[b / 64] >> (b % 64) & 1 == 1;
        let mut dist = HashMap::from([(target, 0u32)]);
        let mut queue = std::collections::VecDeque::from([target]);
        while let Some(s) = queue.pop_front() {
            let d = dist[&s];
            for i in 0..n {
                for c in cands.offset[i]..cands.offset[i] + cands.poses[i].len() {
                    if c != s[i] as usize && (0..n).all(|j| j == i || !hit(c, s[j] as usize)) {
                        let mut t = s;
                        t[i] = c as u16;
                        dist.entry(t).or_insert_with(|| {
                            queue.push_back(t);
                            d + 1
                        });
                    }
                }
            }
        }
        dist
    }

    /// A handful of candidates per object: start, goal and contact poses, 6 per object.
    fn handful(n: usize) -> Level {
        Level {
            cap: 6 * n,
            ..CONTACTS
        }
    }

    fn tiny(seed: u64, n: usize, density: f64) -> Instance {
        let spec: crate::generate::GeneratorSpec = format!("discs:n={n}:density={density}").parse().unwrap();
        crate::generate::generate(&spec.with_seed(seed)).unwrap()
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
        /// `optimal` at weight 1 finds the brute-force optimum (or proves there is none), and
        /// its heuristic is never above the true distance of any state that reaches the goal.
        #[test]
        fn optimal_matches_brute_force_and_the_heuristic_is_admissible(
            seed in 0u64..1000, n in 3usize..=5, dense in proptest::bool::ANY,
        ) {
            let inst = tiny(seed, n, if dense { 0.5 } else { 0.3 });
            let level = handful(n);
            let (scene, budget) = (Scene::new(&inst), Budget::unlimited());
            let mut run = Run::new(&scene, &budget, rng_from_seed(seed));
            let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
            let poses = candidate_poses(&mut run, &start, &goal, &level).unwrap();
            let cands = Candidates::new(&run, poses).unwrap();
            let dist = brute_force(&inst, &cands);
            let (root, target) = root_and_target(&inst, &cands.offset, &start, &goal);
            let mut heuristic = Heuristic::default();
            for (s, &d) in &dist {
                let h = heuristic.toward(&run, &cands, s, &target, &goal);
                proptest::prop_assert!(h <= d, "h {} above the distance {} of {:?}", h, d, s);
            }
            let below = |bound: Option<usize>| {
                let (scene, budget) = (Scene::new(&inst), Budget::unlimited());
                let mut run = Run::new(&scene, &budget, rng_from_seed(seed));
                search_levels(&mut run, &start, &goal, std::slice::from_ref(&level), &OPTIMAL_WEIGHTS, bound)
            };
            let found = below(None);
            match dist.get(&root) {
                Some(&d) => {
                    let f = found.expect("a plan exists among the candidates");
                    let moves = f.moves.expect("a plan of its own");
                    assert_valid(&inst, &moves);
                    proptest::prop_assert_eq!(moves.len() as u32, d);
                    let optimal = Claim { level: 0, optimal: true, lower_bound: d as usize };
                    proptest::prop_assert_eq!(f.claim, Some(optimal));
                    // Seeded with a plan of the optimal length: none shorter, and that plan
                    // proven optimal among the candidates.
                    let f = below(Some(d as usize)).expect("a proof");
                    proptest::prop_assert_eq!((f.moves, f.len, f.claim), (None, d as usize, Some(optimal)));
                    // Seeded with a longer plan: the optimum, found under the bound.
                    let f = below(Some(d as usize + 2)).expect("a shorter plan");
                    proptest::prop_assert_eq!((f.moves.map(|m| m.len()), f.claim), (Some(d as usize), Some(optimal)));
                }
                None => {
                    proptest::prop_assert_eq!(found.map(|f| f.len), Err(Status::NoPlanAtResolution));
                    // A plan over other poses is not beaten by any plan over these candidates.
                    let f = below(Some(9)).expect("a proof");
                    proptest::prop_assert!(f.moves.is_none() && f.claim.is_some_and(|c| c.optimal));
                }
            }
        }
    }

    /// Three unit discs in an 8 x 2 corridor (only contact poses matter there): every
    /// shortest plan among the contact poses moves one disc to two different buffers
    /// (found by an exhaustive search over all shortest plans; 7 actions against a lower
    /// bound of 4).
    fn twice_buffered() -> Instance {
        let ws = Workspace {
            width: 8.0,
            height: 2.0,
        };
        let objs = [(7.0, 4.0), (4.0, 1.5), (1.0, 6.0)]
            .iter()
            .enumerate()
            .map(|(i, &(s, g))| disc(i as u64, (s, 1.0), (g, 1.0)))
            .collect();
        Instance::new(None, ws, objs).unwrap()
    }

    #[test]
    fn an_object_buffered_twice_in_two_places_is_solved_optimally() {
        let inst = twice_buffered();
        let (scene, budget) = (Scene::new(&inst), Budget::unlimited());
        let mut run = Run::new(&scene, &budget, rng_from_seed(0));
        let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
        let f = search_levels(&mut run, &start, &goal, &[CONTACTS], &OPTIMAL_WEIGHTS, None).unwrap();
        let moves = f.moves.expect("a plan");
        assert_valid(&inst, &moves);
        assert_eq!(
            (moves.len(), f.claim),
            (
                7,
                Some(Claim {
                    level: 0,
                    optimal: true,
                    lower_bound: 7
                })
            )
        );
        let twice = (0..3).any(|i| {
            let mut buffers: Vec<Pose> = moves.iter().filter(|m| m.object == i).map(|m| m.to).collect();
            buffers.retain(|p| *p != goal.pose(i));
            buffers.len() >= 2 && buffers.windows(2).any(|w| w[0] != w[1])
        });
        assert!(twice, "{moves:?}");
        // `+fallback`'s weight 3 alone stops at its first plan, longer here or not.
        let (scene, budget) = (Scene::new(&inst), Budget::unlimited());
        let mut run = Run::new(&scene, &budget, rng_from_seed(0));
        let first = search_levels(&mut run, &start, &goal, &[CONTACTS], &FALLBACK_WEIGHTS, None).unwrap();
        assert!(first.len >= 7);
    }

    #[test]
    fn optimal_is_reproducible_and_holds_every_limit_at_every_level() {
        let inst = tiny(3, 10, 0.5);
        let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
        let go = |budget: Budget| {
            let (scene, budget) = (Scene::new(&inst), budget);
            let mut run = Run::new(&scene, &budget, rng_from_seed(5));
            let r = optimal(&mut run, &start, &goal);
            (r, run.budget.spent().expansions, run.budget.meter().peak_nodes())
        };
        let cap = 20_000;
        let (a, ea, _) = go(Budget::unlimited().with_max_expansions(cap));
        let (b, eb, _) = go(Budget::unlimited().with_max_expansions(cap));
        assert_eq!((&a, ea), (&b, eb), "same seed and caps, same result");
        // Expansion caps that end the search in different levels and passes: never passed.
        for cap in [1, 10, 100, 1_000, 5_000, 20_000] {
            let (r, e, _) = go(Budget::unlimited().with_max_expansions(cap));
            assert!(e <= cap, "{e} expansions over a cap of {cap}");
            if let Ok(f) = &r {
                assert_valid(&inst, f.moves.as_ref().expect("a plan"));
                assert!(f.claim.expect("a claim").lower_bound <= f.len);
            }
        }
        for cap in [10, 1_000, 100_000] {
            let (_, _, nodes) = go(Budget::unlimited()
                .with_max_nodes(cap)
                .with_max_expansions(50_000));
            assert!(nodes < cap, "{nodes} states at a cap of {cap}");
        }
        // The deadline: the clock is read before every level, inside candidate generation,
        // the conflict tests and every expansion (a generous margin for a loaded machine).
        for ms in [0u64, 30, 300] {
            let limit = std::time::Duration::from_millis(ms);
            let t = std::time::Instant::now();
            let (r, _, _) = go(Budget::with_time_limit(limit));
            let over = t.elapsed().saturating_sub(limit);
            assert!(
                over < std::time::Duration::from_millis(500),
                "{over:?} over {limit:?}"
            );
            if ms == 0 {
                assert_eq!(r.map(|f| f.len), Err(Status::TimeLimit));
            }
        }
    }
}
