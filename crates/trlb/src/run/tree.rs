//! A tree of arrangements: node 0 is the root, each other node's edge is the partial plan that
//! leads to it from its parent. Equal arrangements (bit for bit: nodes hold copies of start,
//! goal and buffer poses) are one node.

use std::collections::HashMap;
use std::hash::{BuildHasher, Hasher, RandomState};

use crate::model::{Arrangement, Pose};
use crate::plan::Move;

pub(crate) struct Tree {
    pub nodes: Vec<Arrangement>,
    pub parent: Vec<usize>,
    pub edge: Vec<Vec<Move>>,
    /// Objects whose pose differs from the parent's, per node: [`Tree::nearest`] walks these
    /// instead of whole arrangements.
    changed: Vec<Vec<usize>>,
    /// Nodes by the hash of their arrangement's bits: a lookup allocates nothing.
    index: HashMap<u64, Vec<usize>>,
    hasher: RandomState,
}

fn same_bits(a: &Pose, b: &Pose) -> bool {
    a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits() && a.theta.to_bits() == b.theta.to_bits()
}

impl Tree {
    pub(crate) fn new(root: Arrangement) -> Self {
        let mut t = Tree {
            nodes: Vec::new(),
            parent: Vec::new(),
            edge: Vec::new(),
            changed: Vec::new(),
            index: HashMap::new(),
            hasher: RandomState::new(),
        };
        t.push(root, 0, Vec::new(), Vec::new());
        t
    }

    fn hash(&self, arr: &Arrangement) -> u64 {
        let mut h = self.hasher.build_hasher();
        for p in arr.iter() {
            h.write_u64(p.x.to_bits());
            h.write_u64(p.y.to_bits());
            h.write_u64(p.theta.to_bits());
        }
        h.finish()
    }

    fn push(&mut self, arr: Arrangement, parent: usize, moves: Vec<Move>, changed: Vec<usize>) -> usize {
        let k = self.nodes.len();
        let h = self.hash(&arr);
        self.index.entry(h).or_default().push(k);
        self.nodes.push(arr);
        self.parent.push(parent);
        self.edge.push(moves);
        self.changed.push(changed);
        k
    }

    /// The node holding exactly `arr`, if any.
    pub(crate) fn find(&self, arr: &Arrangement) -> Option<usize> {
        let bucket = self.index.get(&self.hash(arr))?;
        bucket
            .iter()
            .copied()
            .find(|&k| self.nodes[k].iter().zip(arr.iter()).all(|(a, b)| same_bits(a, b)))
    }

    /// Adds a node unless an equal arrangement exists; returns (node, was new).
    pub(crate) fn add(&mut self, arr: Arrangement, parent: usize, moves: Vec<Move>) -> (usize, bool) {
        if let Some(k) = self.find(&arr) {
            return (k, false);
        }
        let from = self.nodes[parent].poses();
        let changed = (0..arr.len())
            .filter(|&o| !same_bits(&from[o], &arr.poses()[o]))
            .collect();
        (self.push(arr, parent, moves, changed), true)
    }

    /// Moves from the root to `node`.
    pub(crate) fn path_from_root(&self, mut node: usize) -> Vec<Move> {
        let mut edges = Vec::new();
        while node != 0 {
            edges.push(&self.edge[node]);
            node = self.parent[node];
        }
        edges.into_iter().rev().flatten().copied().collect()
    }

    /// Moves from `node` to the root: each edge replayed backwards.
    pub(crate) fn path_to_root(&self, node: usize) -> Vec<Move> {
        let mut out: Vec<Move> = self.path_from_root(node);
        out.reverse();
        for m in &mut out {
            std::mem::swap(&mut m.from, &mut m.to);
        }
        out
    }

    /// Node with the fewest objects at a different pose than `arr` (oldest on ties).
    ///
    /// Parents come before their children, so each node's distance is its parent's corrected
    /// for the objects its edge changed: O(nodes + changed poses), not O(nodes x objects).
    pub(crate) fn nearest(&self, arr: &Arrangement) -> usize {
        let target = arr.poses();
        let differs = |k: usize, o: usize| !same_bits(&self.nodes[k].poses()[o], &target[o]);
        let mut dist = Vec::with_capacity(self.nodes.len());
        dist.push((0..target.len()).filter(|&o| differs(0, o)).count());
        let mut best = (dist[0], 0);
        for k in 1..self.nodes.len() {
            let p = self.parent[k];
            let mut d = dist[p];
            for &o in &self.changed[k] {
                d = d + usize::from(differs(k, o)) - usize::from(differs(p, o));
            }
            dist.push(d);
            if d < best.0 {
                best = (d, k);
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arr(xs: &[f64]) -> Arrangement {
        Arrangement::new(xs.iter().map(|&x| Pose::new(x, 0.0, 0.0)).collect())
    }

    /// The brute-force distance the tree's nearest must agree with.
    fn brute_nearest(t: &Tree, a: &Arrangement) -> usize {
        let mut best = (usize::MAX, 0);
        for (k, n) in t.nodes.iter().enumerate() {
            let d = n.iter().zip(a.iter()).filter(|(p, q)| !same_bits(p, q)).count();
            if d < best.0 {
                best = (d, k);
            }
        }
        best.1
    }

    #[test]
    fn equal_arrangements_are_one_node_and_paths_replay() {
        let mut t = Tree::new(arr(&[0.0, 1.0, 2.0]));
        let m = |object, from: f64, to: f64| Move {
            object,
            from: Pose::new(from, 0.0, 0.0),
            to: Pose::new(to, 0.0, 0.0),
        };
        let (a, fresh) = t.add(arr(&[5.0, 1.0, 2.0]), 0, vec![m(0, 0.0, 5.0)]);
        assert!(fresh);
        let (b, _) = t.add(arr(&[5.0, 6.0, 2.0]), a, vec![m(1, 1.0, 6.0)]);
        assert_eq!(t.add(arr(&[5.0, 1.0, 2.0]), b, vec![]), (a, false));
        assert_eq!(t.find(&arr(&[5.0, 6.0, 2.0])), Some(b));
        assert_eq!(t.find(&arr(&[5.0, 6.0, 3.0])), None);
        // -0.0 and 0.0 are different bits: not the same node.
        assert_eq!(t.find(&arr(&[-0.0, 1.0, 2.0])), None);
        assert_eq!(t.path_from_root(b), vec![m(0, 0.0, 5.0), m(1, 1.0, 6.0)]);
        assert_eq!(t.path_to_root(b), vec![m(1, 6.0, 1.0), m(0, 5.0, 0.0)]);
    }

    #[test]
    fn nearest_agrees_with_brute_force_on_random_trees() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        for _ in 0..50 {
            let n = rng.random_range(1..8);
            let poses = |rng: &mut rand_pcg::Pcg64| -> Vec<f64> {
                (0..n).map(|_| rng.random_range(0..3) as f64).collect()
            };
            let mut t = Tree::new(arr(&poses(&mut rng)));
            for _ in 0..rng.random_range(0..30) {
                let parent = rng.random_range(0..t.nodes.len());
                let mut xs: Vec<f64> = t.nodes[parent].iter().map(|p| p.x).collect();
                let o = rng.random_range(0..n);
                xs[o] = rng.random_range(0..3) as f64;
                t.add(arr(&xs), parent, Vec::new());
            }
            for _ in 0..5 {
                let a = arr(&poses(&mut rng));
                assert_eq!(t.nearest(&a), brute_nearest(&t, &a));
            }
        }
    }
}
