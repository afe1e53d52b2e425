//! Geometry: the only module that knows shapes. Everything above asks "do these footprints
//! overlap?", "how deep?", "is it inside the workspace?".
//!
//! API CONTRACT (skeleton written by the lead; the geometry helper owns the implementation):
//! - [`ShapeGeometry::new`] validates a shape and precomputes its convex parts (exact convex
//!   partition for concave polygons), area and bounding radius, once per shape.
//! - [`Footprint::new`] places it at a pose (world frame) with its axis-aligned bounding box.
//! - [`overlap_depth`]: penetration depth (> 0 when interiors intersect; <= 0 otherwise).
//! - [`overlaps`]: bounding-box reject, then `overlap_depth > tol` (one narrow-phase test).
//! - [`push_out`]: minimum translation that moves `b` out of `a` (depth and unit direction).
//! - [`outside_by`]: how far a footprint sticks out of the workspace (<= 0 when inside).
//! - [`all_pairs`], [`cross_pairs`]: broad phase (sort and sweep) + narrow phase, returning the
//!   overlapping pairs and the number of narrow-phase tests made.

use crate::model::{Pose, Shape, Workspace};

/// Axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Lower-left corner.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
}

/// Why a shape is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ShapeError(pub String);

/// A shape with its precomputed convex parts, area and bounding radius.
#[derive(Debug, Clone)]
pub struct ShapeGeometry {
    _todo: (),
}

impl ShapeGeometry {
    /// Validates `shape` and precomputes its geometry.
    pub fn new(_shape: &Shape) -> Result<Self, ShapeError> {
        todo!("geometry helper")
    }
    /// Footprint area.
    pub fn area(&self) -> f64 {
        todo!()
    }
    /// Largest distance from the reference point to the footprint.
    pub fn bounding_radius(&self) -> f64 {
        todo!()
    }
}

/// A shape placed at a pose, in the world frame.
#[derive(Debug, Clone)]
pub struct Footprint {
    _todo: (),
}

impl Footprint {
    /// Places `geometry` at `pose`.
    pub fn new(_geometry: &ShapeGeometry, _pose: Pose) -> Self {
        todo!()
    }
    /// Bounding box.
    pub fn aabb(&self) -> Aabb {
        todo!()
    }
}

/// Penetration depth of two footprints (> 0 overlap, <= 0 apart or touching).
pub fn overlap_depth(_a: &Footprint, _b: &Footprint) -> f64 {
    todo!()
}

/// True when the interiors of `a` and `b` intersect by more than `tol`.
pub fn overlaps(_a: &Footprint, _b: &Footprint, _tol: f64) -> bool {
    todo!()
}

/// Minimum translation moving `b` out of `a`: `Some((depth, unit direction))` when they overlap.
pub fn push_out(_a: &Footprint, _b: &Footprint) -> Option<(f64, [f64; 2])> {
    todo!()
}

/// How far `f` sticks out of the workspace (largest excursion; <= 0 when inside).
pub fn outside_by(_f: &Footprint, _ws: &Workspace) -> f64 {
    todo!()
}

/// All overlapping pairs `(i, j)`, `i < j`, and the number of narrow-phase tests made.
pub fn all_pairs(_fs: &[Footprint], _tol: f64) -> (Vec<(usize, usize)>, u64) {
    todo!()
}

/// All overlapping pairs `(i in a, j in b)` and the number of narrow-phase tests made.
pub fn cross_pairs(_a: &[Footprint], _b: &[Footprint], _tol: f64) -> (Vec<(usize, usize)>, u64) {
    todo!()
}
