//! The neighbourhood operators of `auto`'s improvement phase on dense tables (issue 27):
//! destroy-and-repair windows where buffer visits cluster ([`repair`]), re-planned by a
//! randomised goal-first greedy ([`greedy`]) and by a TRLB member, and buffer poses re-chosen
//! to free goals filled later ([`rechoose_buffers`]). Each returns a shorter plan or `None`;
//! `improve` has the validator replay it before it replaces the incumbent, so a bug here is
//! a `SolveError`, never a wrong plan.

use std::cmp::Reverse;

use rand::RngExt;

use super::improve::{
    arrangement_after, buffer_positions, cleaned, next_positions, polished, promising, walk_grids,
};
use super::{Auto, Effort, Member};
use crate::finish::cleaned_actions;
use crate::geometry::Aabb;
use crate::geometry::grid::Grid;
use crate::model::{Arrangement, Pose};
use crate::plan::{Action, ActionKind, Move};

/// Destroy-and-repair of a window where buffer visits cluster: the stretch `i..j` of
/// `actions` around the densest of a few randomly drawn buffer visits, closed so that every
/// buffer visit begun in it also ends in it (the sub-problem's end has no object in a buffer
/// it chose, so the repair is free to put objects anywhere in between; a window that would
/// exceed `repair_max_len` actions becomes the whole suffix, whose end is the goal), is
/// re-planned from the arrangement at `i` to the one at `j`, the objects that do not move in
/// it standing as obstacles: first by [`greedy`] (`repair_greedy_restarts` randomised runs,
/// each abandoned once it is no shorter), then by `member` within `cap`. Windows whose
/// stretch already meets the sub-problem's lower bound (objects moved + MFVS of its
/// dependency graph) are skipped before any search: up to `repair_tries` windows are drawn
/// for one that may get shorter. The plan with the shorter stretch spliced in and polished,
/// and which of the two found it; or `None`.
pub(super) fn repair(
    auto: &mut Auto,
    member: &Member,
    actions: &[Action],
    cap: Effort,
) -> Option<(Vec<Action>, String)> {
    let instance = auto.run.scene.instance;
    let m = actions.len();
    let buffers = buffer_positions(actions);
    if buffers.is_empty() {
        return None;
    }
    let next = next_positions(instance, actions);
    let config = auto.config;
    let span = config.repair_span.max(1);
    for _ in 0..config.repair_tries {
        if auto.limit().is_some() {
            return None;
        }
        // The densest of a few drawn buffer visits: most buffer actions within `span`.
        let mut seed: Option<(usize, usize)> = None;
        for _ in 0..config.repair_draws.max(1) {
            let b = buffers[auto.run.rng.random_range(0..buffers.len())];
            let lo = buffers.partition_point(|&t| t + span < b);
            let hi = buffers.partition_point(|&t| t <= b + span);
            if seed.is_none_or(|(c, _)| hi - lo > c) {
                seed = Some((hi - lo, b));
            }
        }
        let (_, b) = seed?;
        let i = b.saturating_sub(auto.run.rng.random_range(0..=span));
        let mut j = (b + 1 + auto.run.rng.random_range(0..=span)).min(m);
        // Close the window over the buffer visits begun in it.
        let mut t = i;
        while t < j {
            if actions[t].kind == ActionKind::Buffer {
                j = j.max((next[t] + 1).min(m));
            }
            t += 1;
        }
        if j - i > config.repair_max_len {
            j = m;
        }
        let (from, to) = (
            arrangement_after(instance, actions, i),
            arrangement_after(instance, actions, j),
        );
        let moving = auto.run.scene.moving(&from, &to);
        if j - i <= moving.len() {
            continue;
        }
        let g = auto.run.scene.dependency_graph(&from, &to, &moving);
        let bound = crate::graph::action_lower_bound(&g, &auto.base).value;
        if j - i <= bound {
            continue;
        }
        let splice = |auto: &Auto, stretch: Vec<Action>| {
            let mut out = actions[..i].to_vec();
            out.extend(stretch);
            out.extend_from_slice(&actions[j..]);
            polished(auto, cleaned(instance, &out))
        };
        for _ in 0..config.repair_greedy_restarts {
            let Some(moves) = greedy(auto, &from, &to, j - i - 1) else {
                continue;
            };
            let stretch = cleaned_actions(instance, moves);
            if promising(auto, &stretch, &actions[i..j]) {
                return Some((splice(auto, stretch), "window repair (greedy)".to_string()));
            }
        }
        let moves: Vec<Move> = auto.search(member, &from, &to, cap).ok()?.ok()?;
        let stretch = cleaned_actions(instance, moves);
        if !promising(auto, &stretch, &actions[i..j]) {
            return None;
        }
        return Some((
            splice(auto, stretch),
            format!("window repair ({})", member.label()),
        ));
    }
    None
}

/// A randomised goal-first greedy from `from` to `to` of at most `limit` moves (`None` when
/// it needs more, or finds no free buffer pose): while some object's target is free it goes
/// there (objects waiting in a buffer first, then the one whose pose covers the most targets
/// still to fill); otherwise a blocker goes to a free pose, among the poses objects have left
/// and `rebuffer_samples` sampled ones: blockers taken in order of the targets they alone
/// block (ties: the most blocked, then at random), the first `repair_greedy_blockers` of
/// them and more only while none can free a target, the move preferred that frees a target
/// its mover alone blocked, then whose pose covers the fewest targets still to fill. A move
/// that frees nothing and leaves as many targets blocked is made at most
/// `repair_greedy_idle_moves` times in a row (unbounded, such moves shuffled one object over
/// the target it blocks, at density 0.6, until `limit` ran out). Every move is to a
/// pose clear of every other object at that moment, so the plan is valid by construction.
/// Objects at their target in `from` stay (obstacles). Costs about the moves times the
/// objects near each pose, plus the samples of each buffer move; `limit` bounds the moves
/// (objects may be buffered again and again), so any `limit` ends.
pub(super) fn greedy(
    auto: &mut Auto,
    from: &Arrangement,
    to: &Arrangement,
    limit: usize,
) -> Option<Vec<Move>> {
    let scene = auto.run.scene;
    let instance = scene.instance;
    let n = instance.len();
    let mut poses: Vec<Pose> = (0..n).map(|o| from.pose(o)).collect();
    let target: Vec<Pose> = (0..n).map(|o| to.pose(o)).collect();
    let mut left: Vec<bool> = vec![false; n];
    for o in scene.moving(from, to) {
        left[o] = true;
    }
    let ws = instance.workspace();
    let (lo, hi) = ([0.0, 0.0], [ws.width, ws.height]);
    let size = crate::buffers::cell_size(scene);
    let boxes: Vec<Aabb> = (0..n).map(|o| scene.footprint(o, poses[o]).aabb()).collect();
    let mut here = Grid::of_boxes(&boxes, lo, hi, size);
    let boxes: Vec<Aabb> = (0..n).map(|o| scene.footprint(o, target[o]).aabb()).collect();
    let targets = Grid::of_boxes(&boxes, lo, hi, size);
    // Objects (other than `o`) whose pose now overlaps `f`, as a list.
    let covering = |here: &Grid, poses: &[Pose], o: usize, f: &crate::geometry::Footprint| {
        let mut by = Vec::new();
        here.around(&f.aabb(), |u| {
            let u = u as usize;
            if u != o && scene.overlap(f, &scene.footprint(u, poses[u])) {
                by.push(u);
            }
        });
        by
    };
    // Targets still to fill (of objects other than `o`) that `f` overlaps.
    let covered = |left: &[bool], o: usize, f: &crate::geometry::Footprint| {
        let mut by = Vec::new();
        targets.around(&f.aabb(), |u| {
            let u = u as usize;
            if u != o && left[u] && scene.overlap(f, &scene.footprint(u, target[u])) {
                by.push(u);
            }
        });
        by
    };
    // blockers[o]: the objects on o's target now (kept up to date move by move).
    let mut blockers: Vec<Vec<usize>> = (0..n)
        .map(|o| match left[o] {
            true => covering(&here, &poses, o, &scene.footprint(o, target[o])),
            false => Vec::new(),
        })
        .collect();
    let mut in_buffer = vec![false; n];
    let mut vacated: Vec<Pose> = Vec::new();
    let mut moves = Vec::new();
    let mut remaining = left.iter().filter(|&&l| l).count();
    // Buffer moves in a row that were no step forward (see below).
    let mut idle = 0usize;
    while remaining > 0 {
        if moves.len() >= limit || auto.limit().is_some() {
            return None;
        }
        let ready = (0..n).filter(|&o| left[o] && blockers[o].is_empty());
        let pick = ready.max_by_key(|&o| {
            let frees = covered(&left, o, &scene.footprint(o, poses[o])).len();
            (in_buffer[o], frees, std::cmp::Reverse(o))
        });
        let (o, to_pose) = match pick {
            Some(o) => (o, target[o]),
            None => {
                // Who alone blocks the most targets (then the most), at random among equals.
                let mut sole = vec![0usize; n];
                let mut total = vec![0usize; n];
                for t in (0..n).filter(|&t| left[t]) {
                    for &u in &blockers[t] {
                        total[u] += 1;
                        sole[u] += usize::from(blockers[t].len() == 1);
                    }
                }
                let rng = &mut auto.run.rng;
                let mut order: Vec<(usize, usize, u32, usize)> = (0..n)
                    .filter(|&u| total[u] > 0)
                    .map(|u| (sole[u], total[u], rng.random_range(0..1u32 << 16), u))
                    .collect();
                order.sort_unstable_by(|a, b| b.cmp(a));
                // Among the first of them, the move that frees one of the mover's targets
                // (those it alone blocks, which its new pose must not cover: a move that
                // lands on the target it just left frees nothing, and the greedy would move
                // it again and again), its pose covering the fewest targets still to fill,
                // then freeing the most; the first such in the order.
                let mut chosen: Option<BufferMove> = None;
                for (k, &(s, _, _, u)) in order.iter().enumerate() {
                    // Beyond the first few, only while no move frees a target.
                    if k >= auto.config.repair_greedy_blockers.max(1) && chosen.is_some_and(|c| !c.frees()) {
                        break;
                    }
                    let alone: Vec<usize> = match s {
                        0 => Vec::new(),
                        _ => (0..n).filter(|&t| left[t] && blockers[t] == [u]).collect(),
                    };
                    let mut candidates: Vec<Pose> = vacated
                        .iter()
                        .map(|p| Pose::new(p.x, p.y, poses[u].theta))
                        .collect();
                    for _ in 0..auto.config.rebuffer_samples {
                        candidates.push(buffer_sample(auto, u, poses[u]));
                    }
                    for p in candidates {
                        let f = scene.footprint(u, p);
                        if !scene.inside(&f) {
                            continue;
                        }
                        let cov = covered(&left, u, &f);
                        let freed = alone.iter().filter(|t| !cov.contains(t)).count();
                        // A move that neither frees a target nor leaves fewer blocked is
                        // no step forward: allowed only a few times in a row.
                        let forward = freed > 0 || cov.len() < total[u];
                        if !forward && idle >= auto.config.repair_greedy_idle_moves {
                            continue;
                        }
                        let key = (Reverse(freed > 0), cov.len(), Reverse(freed));
                        if chosen.is_some_and(|c| key >= c.key) || !covering(&here, &poses, u, &f).is_empty()
                        {
                            continue;
                        }
                        chosen = Some(BufferMove {
                            key,
                            object: u,
                            pose: p,
                            forward,
                        });
                    }
                    // A move that frees a target and covers none cannot be beaten.
                    if chosen.is_some_and(|c| c.frees() && c.key.1 == 0) {
                        break;
                    }
                }
                let chosen = chosen?;
                idle = if chosen.forward { 0 } else { idle + 1 };
                (chosen.object, chosen.pose)
            }
        };
        // The move: o leaves poses[o] for to_pose.
        let old = scene.footprint(o, poses[o]);
        for t in covered(&left, o, &old) {
            blockers[t].retain(|&u| u != o);
        }
        vacated.push(poses[o]);
        moves.push(Move {
            object: o,
            from: poses[o],
            to: to_pose,
        });
        poses[o] = to_pose;
        let new = scene.footprint(o, to_pose);
        here.update(o as u32, &new.aabb());
        if to_pose == target[o] {
            left[o] = false;
            in_buffer[o] = false;
            remaining -= 1;
        } else {
            in_buffer[o] = true;
            for t in covered(&left, o, &new) {
                blockers[t].push(o);
            }
        }
    }
    Some(moves)
}

/// A buffer move the greedy considers, ranked by `key` (smallest first).
#[derive(Clone, Copy)]
struct BufferMove {
    /// Whether it frees none of the targets its mover alone blocks (`false` first), the
    /// targets still to fill its pose covers, and (reversed) how many it frees.
    key: (Reverse<bool>, usize, Reverse<usize>),
    object: usize,
    pose: Pose,
    /// It frees a target or leaves fewer blocked.
    forward: bool,
}

impl BufferMove {
    /// It frees a target its mover alone blocked.
    fn frees(&self) -> bool {
        self.key.0.0
    }
}

/// Buffer poses re-chosen to free goals filled later, then buffer-visit removal: at each
/// buffer action whose pose overlaps the goal of an object placed there later, up to
/// `rebuffer_samples` other poses (half near the current one, half anywhere) are tried, and
/// the one overlapping the fewest such goals is taken when it overlaps fewer and stands clear
/// of every other object's pose at that moment and of every placement until the object
/// leaves it (so the plan stays valid pose against pose; the validator replays it anyway).
/// A goal freed this way lets a later buffer visit of its object go (the removal's "straight
/// to its next pose"). The polished plan when shorter, else `None`.
pub(super) fn rechoose_buffers(auto: &mut Auto, actions: &[Action]) -> Option<Vec<Action>> {
    // The scene outlives the borrow of `auto` (sampling needs its generator mutably).
    let scene = auto.run.scene;
    let instance = scene.instance;
    let m = actions.len();
    let mut acts = actions.to_vec();
    let next = next_positions(instance, &acts);
    let mut poses: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
    let (mut here, mut placed) = walk_grids(scene, &acts);
    let mut changed = false;
    for t in 0..m {
        if auto.limit().is_some() {
            break;
        }
        let a = acts[t];
        let (o, l) = (a.object, next[t]);
        if a.kind == ActionKind::Buffer && l < m {
            // Goals of other objects placed after `t` that `pose` overlaps.
            let hindered = |placed: &Grid, acts: &[Action], pose: Pose| {
                let f = scene.footprint(o, pose);
                let mut count = 0usize;
                placed.around(&f.aabb(), |u| {
                    let u = u as usize;
                    let b = acts[u];
                    if u > t && b.kind == ActionKind::Goal && b.object != o {
                        count += usize::from(scene.overlap(&f, &scene.footprint(b.object, b.to)));
                    }
                });
                count
            };
            let mut best = (hindered(&placed, &acts, a.to), a.to);
            if best.0 > 0 {
                for _ in 0..auto.config.rebuffer_samples {
                    let p = buffer_sample(auto, o, a.to);
                    let f = scene.footprint(o, p);
                    if !scene.inside(&f) {
                        continue;
                    }
                    let h = hindered(&placed, &acts, p);
                    if h >= best.0 {
                        continue;
                    }
                    let mut clear = true;
                    here.around(&f.aabb(), |u| {
                        let u = u as usize;
                        if clear && u != o {
                            clear = !scene.overlap(&f, &scene.footprint(u, poses[u]));
                        }
                    });
                    placed.around(&f.aabb(), |u| {
                        let u = u as usize;
                        if clear && t < u && u < l && acts[u].object != o {
                            clear = !scene.overlap(&f, &scene.footprint(acts[u].object, acts[u].to));
                        }
                    });
                    if clear {
                        best = (h, p);
                    }
                }
                if best.1 != a.to {
                    acts[t].to = best.1;
                    placed.update(t as u32, &scene.footprint(o, best.1).aabb());
                    changed = true;
                }
            }
        }
        poses[o] = acts[t].to;
        here.update(o as u32, &scene.footprint(o, acts[t].to).aabb());
    }
    if !changed {
        return None;
    }
    let out = polished(auto, acts);
    (out.len() < actions.len()).then_some(out)
}

/// A candidate buffer pose of object `o` inside the workspace, its orientation kept: half of
/// the time near `near` (within a few object sizes), else uniform.
fn buffer_sample(auto: &mut Auto, o: usize, near: Pose) -> Pose {
    let instance = auto.run.scene.instance;
    let ws = instance.workspace();
    let geom = instance.shape_geometry(o);
    let [x0, x1, y0, y1] = geom.extents(near.theta);
    let (lx, hx, ly, hy) = (-x0, ws.width - x1, -y0, ws.height - y1);
    let rng = &mut auto.run.rng;
    let pick = |rng: &mut crate::rng::Rng, lo: f64, hi: f64, c: Option<f64>| {
        if lo >= hi {
            return (lo + hi) / 2.0;
        }
        match c {
            Some(c) => {
                let (r, c) = (2.0 * geom.bounding_radius(), c.clamp(lo, hi));
                rng.random_range((c - r).max(lo)..=(c + r).min(hi))
            }
            None => rng.random_range(lo..hi),
        }
    };
    let local = rng.random_bool(0.5);
    let x = pick(rng, lx, hx, local.then_some(near.x));
    let y = pick(rng, ly, hy, local.then_some(near.y));
    Pose::new(x, y, near.theta)
}
