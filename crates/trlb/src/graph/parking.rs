//! One more action on top of the lower bound when the one object that could break every cycle
//! has nowhere to wait (discs only).
//!
//! **Claim.** Let `G` be the dependency graph from start to goal on the `V` objects off their
//! goal, with a minimum feedback vertex set of exactly one vertex, and no vertex of in- or
//! out-degree 0. If for every vertex `f` whose removal leaves `G` acyclic there is no pose of
//! `f` inside the workspace clear of every other object's start and goal footprints, then
//! every plan has at least `|V| + 2` actions.
//!
//! **Proof.** A plan of `|V| + 1` actions (fewer are impossible: `|V| + mfvs`) moves every
//! object of `V` at least once; the objects moving at least twice form a feedback vertex set
//! (two single movers `i -> j` must move `j` before `i`, so single movers are acyclic), so
//! exactly one object `f` moves twice, with `{f}` a feedback vertex set, every other object of
//! `V` once (start to goal) and no object at its goal at all (it would move away and back).
//! The first action cannot be a single mover `v`: it would place `v` at its goal with every
//! other object at its start, so `v` would have out-degree 0. So it moves `f` to a pose `b`.
//! The last action cannot be a single mover `v` either: every other object was placed at its
//! goal while `v` stood at its start, so `v` would have in-degree 0. So it moves `f` from `b`
//! to its goal. Hence `f` stands at `b` from the first action to the last: `b` was placed
//! clear of every other object's start (all there at the first action, the objects at their
//! goal included), and every other object was placed at its goal clear of `b`. Such a `b`
//! does not exist by assumption, a contradiction.
//!
//! The test of "no pose clear of ..." is exact for discs up to a margin that can only find a
//! pose where there is none, never miss one: see [`may_park`].

use super::{Digraph, LowerBound, acyclic_without};
use crate::model::{Arrangement, Instance};

/// Largest instance tested (O(n^3) per candidate object, a few ms at this size).
const MAX_OBJECTS: usize = 32;

/// `lower` (the bound of [`super::action_lower_bound`] on `g`) plus one when the claim of
/// the module applies: its feedback vertex set part is exactly one.
pub(crate) fn tightened(
    lower: LowerBound,
    instance: &Instance,
    start: &Arrangement,
    goal: &Arrangement,
    moving: &[usize],
    g: &Digraph,
) -> LowerBound {
    let mut out = lower;
    if lower.exact && lower.value == g.len() + 1 {
        out.value += no_parking_bonus(instance, start, goal, moving, g);
    }
    out
}

/// `1` when the claim of the module applies to `g` (vertex `k` is object `moving[k]`) with a
/// minimum feedback vertex set of size exactly one, `0` otherwise (also when unsure).
pub(crate) fn no_parking_bonus(
    instance: &Instance,
    start: &Arrangement,
    goal: &Arrangement,
    moving: &[usize],
    g: &Digraph,
) -> usize {
    let n = instance.len();
    if n > MAX_OBJECTS || g.len() < 2 || (0..n).any(|i| instance.objects()[i].shape.disc_radius().is_none()) {
        return 0;
    }
    let mut indeg = vec![0usize; g.len()];
    for (_, j) in g.edges() {
        indeg[j] += 1;
    }
    if (0..g.len()).any(|v| indeg[v] == 0 || g.successors(v).is_empty()) {
        return 0;
    }
    let mut removed = vec![false; g.len()];
    for f in 0..g.len() {
        removed[f] = true;
        let breaks_every_cycle = acyclic_without(g, &removed);
        removed[f] = false;
        if !breaks_every_cycle {
            continue;
        }
        let o = moving[f];
        let others: Vec<([f64; 2], f64)> = (0..n)
            .filter(|&j| j != o)
            .flat_map(|j| {
                let r = instance.objects()[j].shape.disc_radius().expect("discs only");
                let (s, t) = (start.pose(j), goal.pose(j));
                [([s.x, s.y], r), ([t.x, t.y], r)]
            })
            .collect();
        let r = instance.objects()[o].shape.disc_radius().expect("discs only");
        if may_park(instance, r, &others) {
            return 0;
        }
    }
    1
}

/// False only when no pose of a disc of radius `r` lies in the workspace clear of every disc
/// `(centre, radius)` of `obstacles` (clear and inside as the validator decides: penetration
/// and excursion at most the tolerance).
///
/// The centres allowed form the set `F` = box minus open discs of radius `r + r_j - tol`. The
/// test uses `F'` (box grown and radii shrunk by a margin `m`), which contains `F`. A
/// non-empty component of `F'` has a vertex: its lowest point of least `x` is a corner of the
/// box, a crossing of a circle with a side, or a crossing (or tangency) of two circles (from
/// any other boundary point one can move left along the boundary). Every such point is
/// computed and tested with the margin again, which covers the rounding of the computation
/// (about 1e-8 x size for nearly tangent circles, against `m = 1e-6 x size`).
fn may_park(inst: &Instance, r: f64, obstacles: &[([f64; 2], f64)]) -> bool {
    let ws = inst.workspace();
    let tol = inst.tolerance();
    let m = 1e-6 * r;
    let b = [
        r - tol - m,
        ws.width - r + tol + m,
        r - tol - m,
        ws.height - r + tol + m,
    ];
    if b[0] > b[1] || b[2] > b[3] {
        return false;
    }
    let circles: Vec<([f64; 2], f64)> = obstacles
        .iter()
        .map(|&(c, rj)| (c, r + rj - tol - m))
        .filter(|&(_, rho)| rho > 0.0)
        .collect();
    let clear = |x: f64, y: f64| {
        let inside = x >= b[0] - m && x <= b[1] + m && y >= b[2] - m && y <= b[3] + m;
        inside
            && circles.iter().all(|&(c, rho)| {
                let (dx, dy) = (x - c[0], y - c[1]);
                let reach = (rho - m).max(0.0);
                dx * dx + dy * dy >= reach * reach
            })
    };
    if [(b[0], b[2]), (b[1], b[2]), (b[0], b[3]), (b[1], b[3])]
        .iter()
        .any(|&(x, y)| clear(x, y))
    {
        return true;
    }
    for (k, &(c1, r1)) in circles.iter().enumerate() {
        for (axis, v) in [(0, b[0]), (0, b[1]), (1, b[2]), (1, b[3])] {
            let d = v - c1[axis];
            let h2 = r1 * r1 - d * d;
            if h2 < -2.0 * r1 * m {
                continue;
            }
            let h = h2.max(0.0).sqrt();
            for s in [-h, h] {
                let (x, y) = if axis == 0 { (v, c1[1] + s) } else { (c1[0] + s, v) };
                if clear(x, y) {
                    return true;
                }
            }
        }
        for &(c2, r2) in &circles[k + 1..] {
            let (dx, dy) = (c2[0] - c1[0], c2[1] - c1[1]);
            let d2 = dx * dx + dy * dy;
            let d = d2.sqrt();
            // Nearly tangent pairs count (their touching point may be all that is free).
            if d == 0.0 || d > r1 + r2 + m || d < (r1 - r2).abs() - m {
                continue;
            }
            let a = (r1 * r1 - r2 * r2 + d2) / (2.0 * d);
            let h = (r1 * r1 - a * a).max(0.0).sqrt();
            let (mx, my) = (c1[0] + a * dx / d, c1[1] + a * dy / d);
            let (ux, uy) = (-dy / d, dx / d);
            if clear(mx + h * ux, my + h * uy) || clear(mx - h * ux, my - h * uy) {
                return true;
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::Budget;
    use crate::fixtures::disc;
    use crate::graph::action_lower_bound;
    use crate::model::Shape;
    use crate::model::{ObjectSpec, Pose, Side, Workspace};
    use crate::plan::{Action, ActionKind};
    use crate::scene::Scene;

    fn corridor(width: f64, objs: Vec<ObjectSpec>) -> Instance {
        Instance::new(None, Workspace { width, height: 2.0 }, objs).unwrap()
    }

    /// Three unit discs in a corridor of height 2 (no passing, only jumps): A 2 -> 5.5,
    /// B 4.5 -> 1, C 6.5 -> 3. The dependency graph: A -> B, A -> C, B -> A, C -> A, C -> B;
    /// {A} is its only one-vertex feedback vertex set; no vertex of in- or out-degree 0. A can
    /// wait clear of every other start and goal only at x >= 8.5.
    fn three(width: f64) -> Instance {
        corridor(
            width,
            vec![
                disc(0, (2.0, 1.0), (5.5, 1.0)),
                disc(1, (4.5, 1.0), (1.0, 1.0)),
                disc(2, (6.5, 1.0), (3.0, 1.0)),
            ],
        )
    }

    fn bounds(inst: &Instance) -> (usize, usize) {
        let scene = Scene::new(inst);
        let (start, goal) = (inst.arrangement(Side::Start), inst.arrangement(Side::Goal));
        let moving = scene.moving(&start, &goal);
        let g = scene.dependency_graph(&start, &goal, &moving);
        let lower = action_lower_bound(&g, &Budget::unlimited());
        assert!(lower.exact);
        (
            lower.value,
            tightened(lower, inst, &start, &goal, &moving, &g).value,
        )
    }

    fn plan(moves: &[(usize, f64)], inst: &Instance) -> Vec<Action> {
        moves
            .iter()
            .map(|&(object, x)| {
                let to = Pose::new(x, 1.0, 0.0);
                let at_goal = inst.same_pose(object, &to, &inst.objects()[object].goal);
                let kind = if at_goal {
                    ActionKind::Goal
                } else {
                    ActionKind::Buffer
                };
                Action { object, to, kind }
            })
            .collect()
    }

    #[test]
    fn with_room_to_wait_the_bound_stays_and_is_reached() {
        // Width 9.5: A waits at 8.5; the optimum is 4 = the bound.
        let inst = three(9.5);
        assert_eq!(bounds(&inst), (4, 4));
        let p = plan(&[(0, 8.5), (1, 1.0), (2, 3.0), (0, 5.5)], &inst);
        assert_eq!(crate::validate(&inst, &p).unwrap().actions, 4);
    }

    #[test]
    fn without_room_to_wait_one_action_is_added_and_stays_below_the_optimum() {
        // Width 9: nowhere for A to wait. The optimum is 6, by hand: 5 actions would move A
        // three times (then B -> 1 needs A at x >= 3 clear of B and C at their starts: no
        // such x), or two objects twice with the third once: {A, B} (C -> 3 needs both at
        // x <= 1 while C stands at 6.5), {A, C} (B -> 1 needs both in [6.5, 8]), {B, C}
        // (A -> 5.5 needs both in [7.5, 8]), all impossible for two discs of diameter 2.
        let inst = three(9.0);
        assert_eq!(bounds(&inst), (4, 5));
        let p = plan(
            &[(2, 8.0), (1, 6.0), (0, 4.0), (1, 1.0), (0, 5.5), (2, 3.0)],
            &inst,
        );
        assert_eq!(crate::validate(&inst, &p).unwrap().actions, 6);
    }

    #[test]
    fn a_plain_swap_with_a_free_end_gets_nothing() {
        // Two discs swapping in a 6 x 2 corridor wait at x = 5, touching the wall and the
        // other disc's start: that single touching pose must be found.
        let inst = corridor(
            6.0,
            vec![disc(0, (1.0, 1.0), (3.0, 1.0)), disc(1, (3.0, 1.0), (1.0, 1.0))],
        );
        assert_eq!(bounds(&inst), (3, 3));
    }

    #[test]
    fn the_parking_test_finds_single_touching_poses() {
        let inst = corridor(6.0, vec![disc(0, (1.0, 1.0), (1.0, 1.0))]);
        let unit = |x: f64| ([x, 1.0], 1.0);
        // Free centres: x = 5 only (a wall and a disc touch it).
        assert!(may_park(&inst, 1.0, &[unit(1.0), unit(3.0)]));
        // Free centres: x = 3 only (two discs touch it).
        assert!(may_park(&inst, 1.0, &[unit(1.0), unit(5.0)]));
        // Nothing free.
        assert!(!may_park(&inst, 1.0, &[unit(1.0), unit(3.0), unit(5.0)]));
        assert!(!may_park(&inst, 1.0, &[unit(1.0), unit(4.9)]));
        // A disc too large for the workspace fits nowhere.
        assert!(!may_park(&inst, 1.5, &[]));
        assert!(may_park(&inst, 1.0, &[]));
    }

    #[test]
    fn other_shapes_and_larger_feedback_sets_get_nothing() {
        // Two swaps in an 8 x 2 corridor: a feedback vertex set of two.
        let inst = corridor(
            8.0,
            vec![
                disc(0, (1.0, 1.0), (3.0, 1.0)),
                disc(1, (3.0, 1.0), (1.0, 1.0)),
                disc(2, (5.0, 1.0), (7.0, 1.0)),
                disc(3, (7.0, 1.0), (5.0, 1.0)),
            ],
        );
        assert_eq!(bounds(&inst), (6, 6));
        // The width-9 instance with squares: the test is for discs only.
        let sq = |o: ObjectSpec| ObjectSpec {
            shape: Shape::Rectangle {
                length: 2.0,
                width: 2.0,
            },
            ..o
        };
        let inst = corridor(9.0, three(9.0).objects().iter().cloned().map(sq).collect());
        assert_eq!(bounds(&inst), (4, 4));
    }
}
