//! Every numerical tolerance of trlb, in one place.
//!
//! The bottom of the module graph: it imports nothing and names its users in plain text
//! (a link to them would be a dependency on the layers above).
//!
//! Lengths are in the user's unit (millimetres in the published benchmarks, metres on a real
//! 0.6 x 0.9 m table): every length tolerance below is **relative** to the workspace or to
//! the objects, so the same instance in metres and in millimetres gives the same plan up to
//! scale (tested by `crates/trlb-cli/tests/e2e/units.rs`). The exceptions are angles (radians
//! are unitless) and [`MIN_SIZE`], a sanity floor far below any real object.
//!
//! | what | value | relative to | used by |
//! |---|---|---|---|
//! | overlap, excursion and "same position" tolerance `tol` (`Instance::tolerance`) | the smaller of [`RELATIVE_TOLERANCE`] = 1e-7 and [`OBJECT_RELATIVE_TOLERANCE`] = 1e-5 | `max(width, height)`, resp. the smallest object's smallest dimension (`Shape::min_size`) | instance validation, every collision test of the planners, buffer allocation, the validator, "is the object at its goal" (the validator's `Instance::same_pose`; the planners' `Instance::at_target` takes a start within `tol` of the goal only when it is clear of the other goals) |
//! | "same orientation" | [`ANGLE_TOLERANCE`] = 1e-9 rad | (angle, modulo 2 pi) | `Instance::same_pose`: goals reached, no-op moves dropped; not for discs, whose angle is irrelevant |
//! | largest workspace side, largest polygon vertex coordinate | [`MAX_COORDINATE`] = 1e50 | absolute | instance validation ("coordinates too large to compute with") |
//! | largest robot home coordinate, pick or place time, object weight; smallest speed | [`MAX_COORDINATE`]; [`MIN_SPEED`] = 1e-50 | absolute | robot and weight validation: travel, execution time and weighted actions stay finite |
//! | smallest object relative to the workspace | [`MIN_RELATIVE_SIZE`] = 1e-8 | `max(width, height)` | instance validation (same message): keeps `tol` far above coordinate rounding |
//! | smallest accepted size (radius, side, axis, polygon extent) | [`MIN_SIZE`] = 1e-9 | absolute | shape validation (`ShapeGeometry::new`) |
//! | polygon vertex "collinear" (dropped) or edges "parallel" | `|sin angle| <=` [`COLLINEAR_SINE`] = 1e-12 | the two edges' lengths | polygon validation |
//! | polygon of zero area (rejected) | twice the area `<=` [`ZERO_AREA`] = 1e-14 | extent squared | polygon validation |
//! | concave partition check (pieces must add up to the area) | [`PARTITION_AREA`] = 1e-9, plus rounding (8 k ulp x extent squared) | polygon area | polygon validation |
//! | convex depth (calipers walk): steps that rise by rounding only | 1e-12 | coordinate magnitude | polygon kernels (a tiny edge collapsed by rounding must not stop the walk) |
//! | ellipse depth search: Brent bracket | 1e-8 on the chord parameter (~1e-9 rad) | unitless | ellipse kernels; the result only ever **over**-estimates depth (measured margin <= 4e-16 x size), so an ellipse never passes for free |
//! | OPT buffer relaxation: extra push beyond contact | [`OPT_MARGIN`] = 4 | multiples of `tol` | OPT buffer generation (results are re-verified with `tol`) |
//! | instance generation: gap left between packed neighbours | [`PACKING_SEPARATION`] = 2e-6 | `max(width, height)` | `trlb generate` (20 x `tol`, so rounding in a written file cannot create overlaps) |
//!
//! The object term keeps `tol` far below every object whatever the workspace's aspect ratio
//! (objects of size 100 in a 1000 x 1e9 workspace: 1e-3, not 100); on the published
//! benchmarks (objects larger than 1 % of the workspace) the workspace term is the smaller.
//!
//! Overlap is *strict*: two footprints collide when their penetration depth exceeds `tol`;
//! touching (depth within `[-tol, tol]`) is allowed, as in the reference code. A footprint
//! may stick out of the workspace by at most `tol`.
//!
//! ```
//! use trlb::Workspace;
//! let mm = Workspace { width: 1000.0, height: 1000.0 };
//! let m = Workspace { width: 0.9, height: 0.6 };
//! assert!((mm.tolerance() - 1e-4).abs() < 1e-18); // 0.1 micrometre on a 1 m table in mm
//! assert!((m.tolerance() - 9e-8).abs() < 1e-20); // the same fraction of a 0.9 m table in m
//! ```

/// Length tolerance relative to the workspace's longer side: see
/// `Workspace::tolerance`.
pub(crate) const RELATIVE_TOLERANCE: f64 = 1e-7;

/// Length tolerance relative to the smallest object's smallest dimension: the tolerance
/// never exceeds this fraction of any object (see `Instance::tolerance`).
pub(crate) const OBJECT_RELATIVE_TOLERANCE: f64 = 1e-5;

/// Largest accepted workspace side and polygon vertex coordinate (absolute): every point of a
/// valid instance then has coordinates of at most this magnitude, so squared distances and the
/// kernels' products (up to fourth powers of lengths) neither overflow nor lose their meaning.
pub(crate) const MAX_COORDINATE: f64 = 1e50;

/// Smallest accepted robot speed (length units per second): with [`MAX_COORDINATE`] as the
/// largest home coordinate, duration and weight, execution figures stay finite.
pub(crate) const MIN_SPEED: f64 = 1e-50;

/// Smallest accepted ratio of an object's smallest dimension to the workspace's longer side:
/// below it the tolerance would drown in the rounding of the coordinates (about 2e-16 of
/// them).
pub(crate) const MIN_RELATIVE_SIZE: f64 = 1e-8;

/// Angle tolerance for "same orientation", radians, modulo 2 pi (docs/formats.md: 1e-9 rad).
pub(crate) const ANGLE_TOLERANCE: f64 = 1e-9;

/// Smallest accepted size (radius, side, axis, polygon extent), in absolute length units.
/// Anything smaller is almost certainly a unit error, and relative rounding would dominate.
pub const MIN_SIZE: f64 = 1e-9;

/// Polygon vertices whose two edges make an angle with `|sin| <=` this are collinear.
pub(crate) const COLLINEAR_SINE: f64 = 1e-12;

/// A polygon whose doubled signed area is at most this times its extent squared has zero area.
pub(crate) const ZERO_AREA: f64 = 1e-14;

/// A concave polygon's convex partition must reproduce its area within this fraction.
pub(crate) const PARTITION_AREA: f64 = 1e-9;

/// OPT buffer generation pushes overlapping buffers this many `tol` beyond contact.
pub(crate) const OPT_MARGIN: f64 = 4.0;

/// Gap that instance generation leaves between packed neighbours, relative to the
/// workspace's longer side.
pub(crate) const PACKING_SEPARATION: f64 = 2e-6;
