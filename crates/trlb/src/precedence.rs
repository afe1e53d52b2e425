//! The partial order of a plan's actions (ours): which actions must keep their order in any
//! reordering or parallel execution. Action `e` stays before a later action `l` when they do
//! not *commute*: same object, or `l`'s place overlaps `e`'s object where it stood before `e`,
//! or the two places overlap (the argument is in `travel/tour.rs`). Computed once by a sort and
//! sweep over the footprints' boxes. Shared by the travel pass's tour (`travel`) and the
//! schedulers of several arms (`arms`), both above it.

use crate::geometry::{Footprint, all_pairs, cross_pairs};
use crate::model::Pose;
use crate::plan::Action;
use crate::scene::Scene;

/// A point of the table.
pub(crate) type Point = (f64, f64);

/// A plan's actions as stops of a tour and the precedences any reordering keeps (also the
/// partial order the schedulers of several arms keep).
pub(crate) struct Order {
    /// Where each action picks its object (where the object stands before it).
    pub(crate) pick: Vec<Point>,
    /// Where each action places it.
    pub(crate) place: Vec<Point>,
    /// Direct predecessors of each action (earlier actions it does not commute with).
    pub(crate) pred: Vec<Vec<usize>>,
    /// Of `pred`, the earlier actions (of other objects) whose pick-up footprint this action's
    /// place overlaps: the earlier object must be off the table before this one lands.
    pub(crate) fills: Vec<Vec<usize>>,
    /// Direct successors.
    pub(crate) succ: Vec<Vec<usize>>,
    /// Each action's component.
    pub(crate) component: Vec<usize>,
    /// Actions per component.
    pub(crate) sizes: Vec<usize>,
    /// The end effector's home.
    pub(crate) home: Point,
}

impl Order {
    /// The precedences of `actions` (a valid plan) on `scene`.
    pub(crate) fn of(scene: &Scene, actions: &[Action]) -> Order {
        let instance = scene.instance;
        let m = actions.len();
        let mut poses: Vec<Pose> = instance.objects().iter().map(|o| o.start).collect();
        let mut last: Vec<Option<usize>> = vec![None; instance.len()];
        let (mut froms, mut places): (Vec<Footprint>, Vec<Footprint>) = (Vec::new(), Vec::new());
        let (mut pick, mut place) = (Vec::with_capacity(m), Vec::with_capacity(m));
        let mut edges = Vec::new();
        for (k, a) in actions.iter().enumerate() {
            let from = std::mem::replace(&mut poses[a.object], a.to);
            froms.push(scene.footprint(a.object, from));
            places.push(scene.footprint(a.object, a.to));
            pick.push((from.x, from.y));
            place.push((a.to.x, a.to.y));
            // An object's own actions keep their order (consecutive ones suffice).
            if let Some(p) = last[a.object].replace(k) {
                edges.push((p, k));
            }
        }
        let (on_pick, t1) = cross_pairs(&places, &froms, scene.tol);
        let (placed, t2) = all_pairs(&places, scene.tol);
        scene.count(t1 + t2);
        // A place on an earlier action's pick-up footprint: the earlier one goes first.
        let mut fills = vec![Vec::new(); m];
        for &(l, e) in &on_pick {
            if e < l && actions[e].object != actions[l].object {
                fills[l].push(e);
            }
        }
        for v in fills.iter_mut() {
            v.sort_unstable();
            v.dedup();
        }
        edges.extend(on_pick.into_iter().filter(|&(l, e)| e < l).map(|(l, e)| (e, l)));
        // Two overlapping places: the earlier object must have left before the later comes.
        edges.extend(placed);
        let (mut pred, mut succ) = (vec![Vec::new(); m], vec![Vec::new(); m]);
        for &(e, l) in &edges {
            pred[l].push(e);
            succ[e].push(l);
        }
        for v in pred.iter_mut().chain(succ.iter_mut()) {
            v.sort_unstable();
            v.dedup();
        }
        let (component, sizes) = components(m, &edges);
        Order {
            pick,
            place,
            pred,
            fills,
            succ,
            component,
            sizes,
            home: instance.robot().home,
        }
    }
}

/// Connected components of `m` vertices under `edges` (union-find): each vertex's component
/// (numbered by first vertex) and the components' sizes.
fn components(m: usize, edges: &[(usize, usize)]) -> (Vec<usize>, Vec<usize>) {
    let mut parent: Vec<usize> = (0..m).collect();
    fn root(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for &(a, b) in edges {
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        parent[ra.max(rb)] = ra.min(rb);
    }
    let mut id = vec![usize::MAX; m];
    let mut sizes = Vec::new();
    let component = (0..m)
        .map(|k| {
            let r = root(&mut parent, k);
            if id[r] == usize::MAX {
                id[r] = sizes.len();
                sizes.push(0);
            }
            sizes[id[r]] += 1;
            id[r]
        })
        .collect();
    (component, sizes)
}
