//! Polygon simplicity by a sweep line (Shamos–Hoey): O(k log k) for k edges, where a test of
//! every pair, or of the pairs sharing a grid cell, is quadratic on long thin edges (a comb of
//! 100,000 teeth took 15 s).
//!
//! Events are the edges' endpoints in (x, y) order, an edge's insertion before any removal at
//! the same point, so that edges meeting at a point are in the status together. The status
//! holds the edges crossing the sweep line, bottom to top, in a treap; an inserted edge is
//! tested against its two neighbours, and the two neighbours of a removed edge against each
//! other. If two non-adjacent edges meet, some such test finds a pair that meets before the
//! sweep passes the leftmost meeting point, so the answer is the same as a test of all pairs
//! with the same predicate (`segments_meet`); the property test in `geometry/tests.rs`
//! checks that against the all-pairs test on random and degenerate polygons.
//!
//! The order of two edges depends on them only (the later one's left endpoint against the
//! other's line), never on the sweep position, and the treap terminates whatever it is told:
//! a malformed order can only make the answer wrong in a case the property test would show,
//! never hang or panic.

use std::cmp::Ordering;

/// The endpoints of edge `i` of `v`, left (smaller (x, y)) first.
fn ends(v: &[[f64; 2]], i: usize) -> ([f64; 2], [f64; 2]) {
    let (a, b) = (v[i], v[(i + 1) % v.len()]);
    if lex(a, b) == Ordering::Greater {
        (b, a)
    } else {
        (a, b)
    }
}

fn lex(p: [f64; 2], q: [f64; 2]) -> Ordering {
    p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]))
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    super::vec::cross(super::vec::sub(b, a), super::vec::sub(c, a))
}

/// Bottom-to-top order of edges `s` and `t`, both crossing the sweep line: the one whose left
/// endpoint comes later (`u`) against the other's line (`w`), then `u`'s right endpoint, then
/// the index. Antisymmetric by construction.
fn below(v: &[[f64; 2]], s: usize, t: usize) -> Ordering {
    if s == t {
        return Ordering::Equal;
    }
    let (sa, _) = ends(v, s);
    let (ta, _) = ends(v, t);
    let s_later = lex(sa, ta).then(s.cmp(&t)) == Ordering::Greater;
    let (u, w) = if s_later { (s, t) } else { (t, s) };
    let (ua, ub) = ends(v, u);
    let (wa, wb) = ends(v, w);
    let mut side = orient(wa, wb, ua);
    if side == 0.0 {
        side = orient(wa, wb, ub);
    }
    // u above w: positive.
    let u_vs_w = if side > 0.0 {
        Ordering::Greater
    } else if side < 0.0 {
        Ordering::Less
    } else {
        u.cmp(&w)
    };
    if s_later { u_vs_w } else { u_vs_w.reverse() }
}

const NIL: u32 = u32::MAX;

/// A treap over edge indices with parent links: insert, remove by edge, neighbours.
/// Priorities come from a fixed hash of the edge index (reproducible).
struct Treap {
    left: Vec<u32>,
    right: Vec<u32>,
    parent: Vec<u32>,
    prio: Vec<u64>,
    root: u32,
}

fn priority(i: usize) -> u64 {
    // splitmix64 finaliser: a fixed, well-mixed priority per edge.
    let mut z = (i as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Treap {
    fn new(k: usize) -> Treap {
        Treap {
            left: vec![NIL; k],
            right: vec![NIL; k],
            parent: vec![NIL; k],
            prio: (0..k).map(priority).collect(),
            root: NIL,
        }
    }

    /// Makes `child` the child of `p` on the side `was` had (or the root).
    fn replace_child(&mut self, p: u32, was: u32, child: u32) {
        if p == NIL {
            self.root = child;
        } else if self.left[p as usize] == was {
            self.left[p as usize] = child;
        } else {
            self.right[p as usize] = child;
        }
        if child != NIL {
            self.parent[child as usize] = p;
        }
    }

    /// Rotates `x` above its parent.
    fn rotate_up(&mut self, x: u32) {
        let p = self.parent[x as usize];
        let g = self.parent[p as usize];
        if self.left[p as usize] == x {
            let b = self.right[x as usize];
            self.left[p as usize] = b;
            if b != NIL {
                self.parent[b as usize] = p;
            }
            self.right[x as usize] = p;
        } else {
            let b = self.left[x as usize];
            self.right[p as usize] = b;
            if b != NIL {
                self.parent[b as usize] = p;
            }
            self.left[x as usize] = p;
        }
        self.parent[p as usize] = x;
        self.replace_child(g, p, x);
    }

    fn insert(&mut self, x: usize, mut cmp: impl FnMut(usize, usize) -> Ordering) {
        let xi = x as u32;
        let (mut at, mut p) = (self.root, NIL);
        let mut go_left = false;
        while at != NIL {
            p = at;
            go_left = cmp(x, at as usize) == Ordering::Less;
            at = if go_left {
                self.left[at as usize]
            } else {
                self.right[at as usize]
            };
        }
        self.parent[x] = p;
        if p == NIL {
            self.root = xi;
        } else if go_left {
            self.left[p as usize] = xi;
        } else {
            self.right[p as usize] = xi;
        }
        while self.parent[x] != NIL && self.prio[self.parent[x] as usize] < self.prio[x] {
            self.rotate_up(xi);
        }
    }

    fn remove(&mut self, x: usize) {
        loop {
            let (l, r) = (self.left[x], self.right[x]);
            if l == NIL || r == NIL {
                let child = if l == NIL { r } else { l };
                let p = self.parent[x];
                self.replace_child(p, x as u32, child);
                self.left[x] = NIL;
                self.right[x] = NIL;
                self.parent[x] = NIL;
                return;
            }
            let up = if self.prio[l as usize] > self.prio[r as usize] {
                l
            } else {
                r
            };
            self.rotate_up(up);
        }
    }

    /// The next edge below (`down`) or above `x` in the status.
    fn neighbour(&self, x: usize, down: bool) -> Option<usize> {
        let (near, far) = if down {
            (&self.left, &self.right)
        } else {
            (&self.right, &self.left)
        };
        let mut at = near[x];
        if at != NIL {
            while far[at as usize] != NIL {
                at = far[at as usize];
            }
            return Some(at as usize);
        }
        let mut c = x as u32;
        let mut p = self.parent[x];
        while p != NIL && near[p as usize] == c {
            c = p;
            p = self.parent[p as usize];
        }
        (p != NIL).then_some(p as usize)
    }
}

/// A pair of non-adjacent edges `(i, j)`, `i < j`, of the closed polyline `v` for which
/// `meet(i, j)` holds, if there is one (edge `i` runs from `v[i]` to `v[i + 1]`). `meet` must
/// say whether the closed segments share a point.
pub(super) fn meeting_pair<T>(
    v: &[[f64; 2]],
    mut meet: impl FnMut(usize, usize) -> Option<T>,
) -> Option<(usize, usize, T)> {
    let k = v.len();
    let adjacent = |i: usize, j: usize| {
        let (i, j) = (i.min(j), i.max(j));
        j == i + 1 || (i == 0 && j == k - 1)
    };
    let mut test = |i: usize, j: usize| {
        if adjacent(i, j) {
            return None;
        }
        let (i, j) = (i.min(j), i.max(j));
        meet(i, j).map(|how| (i, j, how))
    };
    // (point, removal?, edge): insertions first at a point.
    let mut events: Vec<([f64; 2], bool, usize)> = Vec::with_capacity(2 * k);
    for i in 0..k {
        let (a, b) = ends(v, i);
        events.push((a, false, i));
        events.push((b, true, i));
    }
    events.sort_unstable_by(|x, y| lex(x.0, y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut status = Treap::new(k);
    for &(_, removal, i) in &events {
        if removal {
            let (down, up) = (status.neighbour(i, true), status.neighbour(i, false));
            status.remove(i);
            if let (Some(d), Some(u)) = (down, up)
                && let Some(hit) = test(d, u)
            {
                return Some(hit);
            }
        } else {
            status.insert(i, |s, t| below(v, s, t));
            for down in [true, false] {
                if let Some(n) = status.neighbour(i, down)
                    && let Some(hit) = test(i, n)
                {
                    return Some(hit);
                }
            }
        }
    }
    None
}
