//! Shape validation and the once-per-shape precomputation (convex partition, normals).

use std::collections::HashMap;
use std::sync::Arc;

use super::vec::{cross, dot, norm, sub};
use super::{MIN_SIZE, ShapeError};
use crate::tolerance::{COLLINEAR_SINE, PARTITION_AREA, ZERO_AREA};

/// Precomputed local-frame geometry of a shape.
#[derive(Debug, Clone)]
pub(crate) enum Local {
    /// Disc of radius `r` centred at the origin.
    Disc { r: f64 },
    /// Ellipse with semi-axes `a` (along x) and `b` (along y), `a != b`.
    Ellipse { a: f64, b: f64 },
    /// Rectangle with half sides `hx`, `hy`.
    Rect { hx: f64, hy: f64 },
    /// Convex polygon: CCW vertices and their outward unit edge normals
    /// (`n[i]` is the normal of edge `v[i] -> v[i+1]`).
    Convex { v: Vec<[f64; 2]>, n: Vec<[f64; 2]> },
    /// Concave polygon: the convex parts' CCW vertices concatenated, their normals, and the
    /// `(start, end)` range of each part in `v` / `n`.
    Concave {
        v: Vec<[f64; 2]>,
        n: Vec<[f64; 2]>,
        parts: Arc<[(u32, u32)]>,
    },
}

/// Validates a size (radius, side, axis).
pub(crate) fn check_size(field: &'static str, value: f64) -> Result<f64, ShapeError> {
    if !(value.is_finite() && value > 0.0) {
        return Err(ShapeError::NotPositive { field, value });
    }
    if value < MIN_SIZE {
        return Err(ShapeError::BelowMinSize { field, value });
    }
    Ok(value)
}

/// Outward unit normal of the CCW edge `p -> q`.
pub(crate) fn edge_normal(p: [f64; 2], q: [f64; 2]) -> [f64; 2] {
    let e = sub(q, p);
    let l = norm(e);
    [e[1] / l, -e[0] / l]
}

fn normals_of(v: &[[f64; 2]]) -> Vec<[f64; 2]> {
    (0..v.len())
        .map(|i| edge_normal(v[i], v[(i + 1) % v.len()]))
        .collect()
}

/// Twice the signed area (positive for CCW). Relative to the first vertex: the shoelace sum on
/// absolute coordinates loses ~1e-16 x |coordinates|^2 per term, far more than the area of a
/// thin polygon away from the origin.
pub(crate) fn signed_area2(v: &[[f64; 2]]) -> f64 {
    let o = v[0];
    let mut s = 0.0;
    for i in 1..v.len().saturating_sub(1) {
        s += cross(sub(v[i], o), sub(v[i + 1], o));
    }
    s
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    cross(sub(b, a), sub(c, a))
}

/// The turn at `b` of the path `a -> b -> c` (> 0: left), as the cross product of the two edges:
/// the same value as `orient(a, b, c)`, but with rounding ~1e-16 x |ab| x |bc| rather than
/// ~1e-16 x |ab| x |ac|, so a tiny edge beside a long one keeps the sign of its turn.
fn turn(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    cross(sub(b, a), sub(c, b))
}

fn on_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0]) && p[0] <= a[0].max(b[0]) && p[1] >= a[1].min(b[1]) && p[1] <= a[1].max(b[1])
}

/// `Some("cross")` / `Some("touch")` when the closed segments `ab` and `cd` share a point.
pub(super) fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<&'static str> {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return Some("cross");
    }
    if (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
    {
        return Some("touch");
    }
    None
}

/// Result of polygon validation: CCW cleaned outline and its precomputed parts.
pub(crate) struct PolygonGeometry {
    pub outline: Vec<[f64; 2]>,
    pub local: Local,
    pub area: f64,
}

/// Validates a polygon and computes its exact convex partition.
///
/// Policy: repeated consecutive vertices (including a last vertex equal to the first) are
/// rejected; vertices whose two edges are collinear (|sin angle| <= 1e-12) and continue in the
/// same direction are removed (they do not change the region); an edge folding straight back
/// onto the previous one is rejected.
pub(crate) fn polygon(points: &[[f64; 2]]) -> Result<PolygonGeometry, ShapeError> {
    let (extent, idx) = cleaned(points)?;
    let mut v: Vec<[f64; 2]> = idx.iter().map(|&i| points[i]).collect();
    check_simple(&v, &idx)?;
    let mut a2 = signed_area2(&v);
    if a2.abs() <= ZERO_AREA * extent * extent {
        return Err(ShapeError::TinyArea(a2.abs() / 2.0));
    }
    if a2 < 0.0 {
        v.reverse();
        a2 = -a2;
    }
    let area = a2 / 2.0;
    let local = convex_parts(&v, area)?;
    Ok(PolygonGeometry {
        outline: v,
        local,
        area,
    })
}

/// The checks before simplicity: the extent and the indices of the vertices kept. What they
/// pass has no equal consecutive vertices and no two adjacent edges on one line, the
/// sweep's precondition.
pub(super) fn cleaned(points: &[[f64; 2]]) -> Result<(f64, Vec<usize>), ShapeError> {
    let extent = check_vertices(points)?;
    reject_all_collinear(points)?;
    Ok((extent, drop_collinear_vertices(points)?))
}

/// At least three finite vertices, none too large, no two consecutive ones equal, an extent
/// of at least [`MIN_SIZE`]; returns the extent (the bounding box's longer side).
fn check_vertices(points: &[[f64; 2]]) -> Result<f64, ShapeError> {
    let m = points.len();
    if m < 3 {
        return Err(ShapeError::TooFewVertices(m));
    }
    for (i, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(ShapeError::NonFiniteVertex { index: i, point: *p });
        }
    }
    let limit = crate::tolerance::MAX_COORDINATE;
    if let Some((i, p)) = points
        .iter()
        .enumerate()
        .find(|(_, p)| p[0].abs().max(p[1].abs()) > limit)
    {
        return Err(ShapeError::CoordinateTooLarge {
            index: i,
            point: *p,
            limit,
        });
    }
    for i in 0..m {
        let j = (i + 1) % m;
        if points[i] == points[j] {
            return Err(ShapeError::EqualVertices {
                i,
                j,
                point: points[i],
            });
        }
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    if extent < MIN_SIZE {
        return Err(ShapeError::ExtentBelowMinSize(extent));
    }
    Ok(extent)
}

/// All vertices on one line: say so rather than report the first fold.
fn reject_all_collinear(points: &[[f64; 2]]) -> Result<(), ShapeError> {
    let p0 = points[0];
    let far = points
        .iter()
        .copied()
        .max_by(|p, q| norm(sub(*p, p0)).total_cmp(&norm(sub(*q, p0))))
        .expect("non-empty");
    let axis = sub(far, p0);
    if points
        .iter()
        .all(|&p| cross(axis, sub(p, p0)).abs() <= COLLINEAR_SINE * norm(axis) * norm(sub(p, p0)))
    {
        return Err(ShapeError::Collinear);
    }
    Ok(())
}

/// Indices of the vertices kept once collinear middle vertices are removed (original
/// indices, for messages); an edge folding straight back is an error.
fn drop_collinear_vertices(points: &[[f64; 2]]) -> Result<Vec<usize>, ShapeError> {
    let m = points.len();
    let mut idx: Vec<usize> = (0..m).collect();
    loop {
        let k = idx.len();
        if k < 3 {
            break;
        }
        let mut removed = false;
        for t in 0..k {
            let a = points[idx[(t + k - 1) % k]];
            let b = points[idx[t]];
            let c = points[idx[(t + 1) % k]];
            let (e1, e2) = (sub(b, a), sub(c, b));
            if cross(e1, e2).abs() <= COLLINEAR_SINE * norm(e1) * norm(e2) {
                if dot(e1, e2) < 0.0 {
                    return Err(ShapeError::FoldsBack {
                        vertex: idx[t],
                        before: idx[(t + k - 1) % k],
                        after: idx[(t + 1) % k],
                    });
                }
                idx.remove(t);
                removed = true;
                break;
            }
        }
        if !removed {
            break;
        }
    }
    if idx.len() < 3 {
        return Err(ShapeError::Collinear);
    }
    Ok(idx)
}

/// Simplicity: no two non-adjacent edges of `v` may share a point, found by the sweep of
/// `geometry/sweep.rs` in O(k log k) (the same decisions as a test of all pairs, which
/// `geometry/tests.rs` keeps as the oracle). `idx` maps `v`'s vertices to the user's indices.
fn check_simple(v: &[[f64; 2]], idx: &[usize]) -> Result<(), ShapeError> {
    let k = v.len();
    let edge = |i: usize| (v[i], v[(i + 1) % k]);
    let meet = |i: usize, j: usize| {
        let ((a, b), (c, d)) = (edge(i), edge(j));
        segments_meet(a, b, c, d)
    };
    match super::sweep::meeting_pair(v, meet) {
        None => Ok(()),
        Some((i, j, how)) => Err(ShapeError::EdgesMeet {
            edges: [[idx[i], idx[(i + 1) % k]], [idx[j], idx[(j + 1) % k]]],
            how,
        }),
    }
}

/// The convex parts of the simple CCW polygon `v`: itself when convex, else its exact
/// convex partition.
fn convex_parts(v: &[[f64; 2]], area: f64) -> Result<Local, ShapeError> {
    let k = v.len();
    let convex = (0..k).all(|i| turn(v[(i + k - 1) % k], v[i], v[(i + 1) % k]) > 0.0);
    Ok(if convex {
        Local::Convex {
            n: normals_of(v),
            v: v.to_vec(),
        }
    } else {
        let pieces = convex_partition(v, area)?;
        let mut pv = Vec::new();
        let mut pn = Vec::new();
        let mut parts = Vec::new();
        for piece in pieces {
            let poly: Vec<[f64; 2]> = piece.iter().map(|&i| v[i]).collect();
            let s = pv.len() as u32;
            pn.extend(normals_of(&poly));
            pv.extend(poly);
            parts.push((s, pv.len() as u32));
        }
        Local::Concave {
            v: pv,
            n: pn,
            parts: parts.into(),
        }
    })
}

/// Exact convex partition of the simple CCW polygon `v`: ear-clipping triangulation
/// (`earcut`), then Hertel–Mehlhorn merging (a diagonal is removed when the two pieces it
/// separates stay strictly convex at both of its ends). At most 4x the optimal piece count.
/// Returns CCW index lists into `v`.
fn convex_partition(v: &[[f64; 2]], area: f64) -> Result<Vec<Vec<usize>>, ShapeError> {
    let mut tris: Vec<u32> = Vec::new();
    earcut::Earcut::new().earcut(v.iter().copied(), &[] as &[u32], &mut tris);
    let k = v.len();
    let mut pieces: Vec<Option<Vec<usize>>> = Vec::new();
    let mut sum = 0.0;
    for t in tris.chunks_exact(3) {
        let mut tri = [t[0] as usize, t[1] as usize, t[2] as usize];
        let a2 = orient(v[tri[0]], v[tri[1]], v[tri[2]]);
        if a2 < 0.0 {
            tri.swap(1, 2);
        }
        sum += a2.abs() / 2.0;
        pieces.push(Some(tri.to_vec()));
    }
    // A valid triangulation of a simple polygon has k-2 triangles covering its area exactly,
    // up to rounding: each triangle's and each shoelace term's, ~1e-16 x extent^2.
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in v {
        lo = [lo[0].min(p[0]), lo[1].min(p[1])];
        hi = [hi[0].max(p[0]), hi[1].max(p[1])];
    }
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let slack = PARTITION_AREA * area + 8.0 * k as f64 * f64::EPSILON * extent * extent;
    if pieces.len() != k - 2 || (sum - area).abs() > slack {
        return Err(ShapeError::NotTriangulated {
            triangles: pieces.len(),
            sum,
            area,
        });
    }
    let mut owner: HashMap<(usize, usize), usize> = HashMap::new();
    for (p, piece) in pieces.iter().enumerate() {
        let piece = piece.as_ref().expect("fresh");
        for i in 0..piece.len() {
            owner.insert((piece[i], piece[(i + 1) % piece.len()]), p);
        }
    }
    let mut diagonals: Vec<(usize, usize)> = owner
        .keys()
        .filter(|&&(a, b)| a < b && owner.contains_key(&(b, a)))
        .copied()
        .collect();
    diagonals.sort_unstable(); // deterministic merge order
    for (a, b) in diagonals {
        let (Some(&p), Some(&q)) = (owner.get(&(a, b)), owner.get(&(b, a))) else {
            continue;
        };
        if p == q {
            continue;
        }
        let pp = pieces[p].as_ref().expect("live");
        let qq = pieces[q].as_ref().expect("live");
        // p contains a -> b; walk p from b forward to a, then q from a forward to b.
        let ib = pp.iter().position(|&x| x == b).expect("b in p");
        let path_p: Vec<usize> = (0..pp.len()).map(|t| pp[(ib + t) % pp.len()]).collect();
        let ia = qq.iter().position(|&x| x == a).expect("a in q");
        let path_q: Vec<usize> = (0..qq.len()).map(|t| qq[(ia + t) % qq.len()]).collect();
        // path_p = [b, ..., a], path_q = [a, ..., b].
        let mut merged = path_p.clone();
        merged.extend_from_slice(&path_q[1..path_q.len() - 1]);
        let n = merged.len();
        let convex_at =
            |t: usize| turn(v[merged[(t + n - 1) % n]], v[merged[t]], v[merged[(t + 1) % n]]) > 0.0;
        let ta = path_p.len() - 1;
        if !(convex_at(0) && convex_at(ta)) {
            continue;
        }
        owner.remove(&(a, b));
        owner.remove(&(b, a));
        // p's own edges stay p's; only q's (a -> ... -> b) change owner. Re-inserting every
        // edge of the merged piece made a large piece quadratic.
        for w in path_q.windows(2) {
            owner.insert((w[0], w[1]), p);
        }
        pieces[q] = None;
        pieces[p] = Some(merged);
    }
    Ok(pieces.into_iter().flatten().collect())
}
