//! A complete-in-the-limit fallback for small, very dense instances: weighted best-first
//! search over arrangements whose poses are drawn from a fixed candidate set per object (its
//! start, its goal and a grid of poses inside the workspace).
//!
//! The TRLB trees only move objects along primitive plans, whose buffers must stay valid for
//! their whole lifetime; in tiny dense workspaces ("dense-small": 5 discs at density 0.5) a
//! plan often has to shuffle several objects aside first, which the trees find only by luck.
//! Here every single pick-n-place to a free candidate is an edge, and states are ordered by
//! `actions so far + W x objects off their goal`. Collision tests between candidates are done
//! once, up front, into a bit matrix.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use crate::buffers::Move;
use crate::geometry::{self, Footprint};
use crate::model::{Arrangement, Pose};
use crate::run::{Run, Status};

/// Largest instance the fallback is used for.
pub(crate) const FALLBACK_MAX_OBJECTS: usize = 12;
/// Upper bound on candidate poses over all objects (bit matrix of `MAX_CANDIDATES^2` bits).
const MAX_CANDIDATES: usize = 4096;
/// Weight of the heuristic (objects off goal): > 1 trades optimality for speed.
const WEIGHT: u32 = 3;
/// States kept before giving up (memory bound), whatever the node cap says; the solved shared
/// dense-small pairs need up to ~240,000. A state costs about 100 bytes (its fixed-size key
/// twice, parent, cost, open-list entries), so the search stays near 100 MiB.
const FALLBACK_MAX_STATES: usize = 1_000_000;

/// A state: the global candidate index of every object (entries past `n` are 0). Fixed size,
/// so states live inline in the arena and the index (no allocation per state).
type State = [u16; FALLBACK_MAX_OBJECTS];

/// Candidate poses of every object: index 0 its start, 1 its goal, then a grid over the
/// workspace (spacing a quarter of its size, coarsened until all objects' grids fit
/// [`MAX_CANDIDATES`]; the orientations of its start and goal).
fn candidate_poses(inst: &crate::model::Instance, start: &Arrangement, goal: &Arrangement) -> Vec<Vec<Pose>> {
    let n = start.len();
    let ws = inst.workspace();
    let total_grid_budget = MAX_CANDIDATES.saturating_sub(2 * n) / n.max(1);
    (0..n)
        .map(|i| {
            let g = inst.shape_geometry(i);
            let mut c = vec![start.pose(i), goal.pose(i)];
            let thetas: Vec<f64> = if start.pose(i).theta == goal.pose(i).theta {
                vec![goal.pose(i).theta]
            } else {
                vec![start.pose(i).theta, goal.pose(i).theta]
            };
            let mut step = 0.25 * g.bounding_radius();
            loop {
                let per = ((ws.width / step).ceil() as usize + 1) * ((ws.height / step).ceil() as usize + 1);
                if per * thetas.len() <= total_grid_budget.max(16) {
                    break;
                }
                step *= 1.25;
            }
            for &th in &thetas {
                let [x0, x1, y0, y1] = g.extents(th);
                let (lx, hx, ly, hy) = (-x0, ws.width - x1, -y0, ws.height - y1);
                if lx > hx || ly > hy {
                    continue;
                }
                let nx = ((hx - lx) / step).floor() as usize;
                let ny = ((hy - ly) / step).floor() as usize;
                // Centre the grid so that it touches neither wall more than the other.
                let ox = lx + 0.5 * ((hx - lx) - nx as f64 * step);
                let oy = ly + 0.5 * ((hy - ly) - ny as f64 * step);
                for a in 0..=nx {
                    for b in 0..=ny {
                        c.push(Pose::new(ox + a as f64 * step, oy + b as f64 * step, th));
                    }
                }
            }
            c
        })
        .collect()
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
    fn new(scene: &crate::scene::Scene, poses: Vec<Vec<Pose>>) -> Self {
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
        let owner: Vec<usize> = (0..n)
            .flat_map(|i| std::iter::repeat_n(i, poses[i].len()))
            .collect();
        let fps: Vec<Footprint> = (0..n)
            .flat_map(|i| poses[i].iter().map(move |&p| (i, p)))
            .map(|(i, p)| scene.footprint(i, p))
            .collect();
        let words = total.div_ceil(64);
        let mut conflict = vec![0u64; total * words];
        let (pairs, tests) = geometry::all_pairs(&fps, scene.tol);
        scene.count(tests);
        for (a, b) in pairs {
            if owner[a] != owner[b] {
                conflict[a * words + b / 64] |= 1 << (b % 64);
                conflict[b * words + a / 64] |= 1 << (a % 64);
            }
        }
        Candidates {
            poses,
            offset,
            words,
            conflict,
        }
    }

    fn clash(&self, a: usize, b: usize) -> bool {
        self.conflict[a * self.words + b / 64] >> (b % 64) & 1 == 1
    }
}

/// Runs the search within the run's budget (its expansions count as the run's).
pub(crate) fn search(cx: &mut Run, start: &Arrangement, goal: &Arrangement) -> Result<Vec<Move>, Status> {
    let n = start.len();
    if n > FALLBACK_MAX_OBJECTS {
        return Err(Status::AttemptsExhausted);
    }
    let max_states = FALLBACK_MAX_STATES.min(cx.budget.node_cap(n));
    let inst = cx.scene.instance;
    let cands = Candidates::new(&cx.scene, candidate_poses(inst, start, goal));
    let (poses, offset) = (&cands.poses, &cands.offset);
    let clash = |a: usize, b: usize| cands.clash(a, b);

    // State: global candidate index per object.
    let mut root: State = [0; FALLBACK_MAX_OBJECTS];
    let mut target: State = [0; FALLBACK_MAX_OBJECTS];
    for i in 0..n {
        root[i] = offset[i] as u16;
        let at_goal = inst.same_pose(i, &start.pose(i), &goal.pose(i));
        target[i] = (offset[i] + usize::from(!at_goal)) as u16;
    }
    let off_goal = |s: &State| s.iter().zip(&target).filter(|(a, b)| a != b).count() as u32;
    let mut states: Vec<State> = vec![root];
    let mut parent: Vec<usize> = vec![usize::MAX];
    let mut cost: Vec<u32> = vec![0];
    // Sized once for the cap: growing a table of a million keys would stall for a rehash.
    let mut index: HashMap<State, usize> = HashMap::with_capacity(max_states.min(1 << 20));
    index.insert(root, 0);
    let mut open = BinaryHeap::new();
    open.push(Reverse((WEIGHT * off_goal(&root), 0u32, 0usize)));
    let mut closed = vec![false];
    while let Some(Reverse((_, g, id))) = open.pop() {
        cx.work.nodes = states.len();
        if let Some(s) = cx.limit() {
            return Err(s);
        }
        if closed[id] || g > cost[id] {
            continue;
        }
        closed[id] = true;
        cx.work.expansions += 1;
        if states[id] == target {
            return Ok(path(&states, &parent, id, poses, offset));
        }
        let s = states[id];
        for i in 0..n {
            for c in offset[i]..offset[i] + poses[i].len() {
                if c == s[i] as usize || (0..n).any(|j| j != i && clash(c, s[j] as usize)) {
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
                        if states.len() >= max_states {
                            return Err(Status::NodeLimit);
                        }
                        let k = states.len();
                        index.insert(t, k);
                        states.push(t);
                        parent.push(id);
                        cost.push(ng);
                        closed.push(false);
                        k
                    }
                };
                open.push(Reverse((ng + WEIGHT * off_goal(&t), ng, k)));
            }
        }
    }
    Err(Status::AttemptsExhausted)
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
