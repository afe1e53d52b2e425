//! Seeded random instances: discs, rectangles, ellipses, library polygons (concave ones
//! included) and mixes of them at a given density, and the paper's special families
//! "dense-small" and "lattice".
//!
//! A [`GeneratorSpec`] says what to make; [`generate`] makes it, reproducibly from the spec's
//! seed, and returns a validated [`Instance`] (start and goal are independent random feasible
//! arrangements of the same objects). Density is total footprint area over workspace area;
//! the object sizes are computed from it, so the density of the result equals the target up
//! to rounding.
//!
//! Specs have a one-line text form (the CLI's and the bench sets'), `FAMILY:key=value:...`:
//!
//! ```
//! use trlb::generate::{GeneratorSpec, generate};
//! let spec: GeneratorSpec = "discs:n=20:density=0.5:seed=3".parse().unwrap();
//! let inst = generate(&spec).unwrap();
//! assert_eq!(inst.len(), 20);
//! assert!((inst.density() - 0.5).abs() < 1e-9);
//! assert_eq!(spec.to_string(), "discs:n=20:density=0.5:seed=3");
//! ```
//!
//! Families: `discs` (alias `disks`), `rectangles` (alias `cuboids`), `ellipses`, `polygons`,
//! `mixed`, `dense-small`, `lattice`. Keys: `n` (required), `density` (default 0.4; 0.5 for
//! dense-small), `seed` (0), `sizes=equal|mixed` (equal; mixed for `mixed`),
//! `aspect=A|mixed` (short over long side of rectangles and ellipses, in (0, 1]; default
//! mixed, i.e. uniform in [0.25, 1]), `shapes=L+T+U` (polygon library subset; default all, see
//! [`library_names`]), `gap=G` (lattice gap in radii, default 0.01), `width=W`, `height=H`
//! (workspace, default 1000 x 1000), `placement=packed|uniform` (how an arrangement is made,
//! [`Placement`]; default packed).

mod packing;
mod shapes;
mod uniform;

use std::fmt;
use std::str::FromStr;

use rand::RngExt;
use rand::seq::IndexedRandom;
use rand::seq::SliceRandom;

pub use shapes::{library_names, library_polygon};

use crate::geometry::ShapeGeometry;
use crate::model::{
    Instance, InstanceError, ObjectSpec, Pose, RobotModel, Shape, Side, Workspace, display_number,
};
use crate::rng::rng_from_seed;
use packing::{PackOptions, pack};

/// What kind of instance to generate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    /// Discs (equal radii unless `sizes=mixed`).
    Discs,
    /// Rectangles at random orientations.
    Rectangles,
    /// Ellipses at random orientations.
    Ellipses,
    /// Polygons of the built-in library (convex and concave) at random orientations.
    Polygons,
    /// A heterogeneous mix: each object a disc, rectangle, ellipse or library polygon.
    Mixed,
    /// The paper's "dense-small": a few (5 to 8) equal discs, density 0.5 by default.
    DenseSmall,
    /// The paper's lattice instances: equal discs on a square grid whose neighbours are
    /// `gap` radii apart (at least one cell empty), start and goal two random assignments of
    /// objects to grid cells. Default density 0.4: at 0.5 a grid with an empty cell is wider
    /// than a square workspace for some n (e.g. 9).
    Lattice,
}

impl Family {
    /// The family's name in spec strings.
    pub fn as_str(&self) -> &'static str {
        match self {
            Family::Discs => "discs",
            Family::Rectangles => "rectangles",
            Family::Ellipses => "ellipses",
            Family::Polygons => "polygons",
            Family::Mixed => "mixed",
            Family::DenseSmall => "dense-small",
            Family::Lattice => "lattice",
        }
    }

    /// All families, in documentation order.
    pub const ALL: [Family; 7] = [
        Family::Discs,
        Family::Rectangles,
        Family::Ellipses,
        Family::Polygons,
        Family::Mixed,
        Family::DenseSmall,
        Family::Lattice,
    ];

    fn parse(s: &str) -> Option<Family> {
        match s {
            "disks" => Some(Family::Discs),
            "cuboids" => Some(Family::Rectangles),
            _ => Family::ALL.into_iter().find(|f| f.as_str() == s),
        }
    }

    fn default_density(&self) -> f64 {
        match self {
            Family::DenseSmall => 0.5,
            _ => 0.4,
        }
    }
}

/// Object sizes: all equal, or random (area factors uniform in [0.35, 1], before scaling to
/// the density).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sizes {
    /// Every object has the same footprint area.
    Equal,
    /// Footprint areas vary by up to a factor of about 3.
    Mixed,
}

/// How the start and goal arrangements are made (every family but `lattice`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Placement {
    /// Compression and relaxation (`packing.rs`): reaches disc densities above 0.6.
    Packed,
    /// Independent uniform random placement with rejection, objects one at a time, the way
    /// other published benchmark sets are made (`uniform.rs`): jams near density 0.5 for
    /// discs, and a density it cannot reach is refused with [`GenerateError::PackingFailed`].
    Uniform,
}

/// A complete description of an instance to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratorSpec {
    /// The family.
    pub family: Family,
    /// Number of objects (at least 1).
    pub n: usize,
    /// Target density: total footprint area over workspace area, in (0, 1).
    pub density: f64,
    /// Seed of every random choice; equal specs give equal instances.
    pub seed: u64,
    /// Object sizes.
    pub sizes: Sizes,
    /// Short over long side of rectangles and ellipses, in (0, 1]; `None`: random per
    /// object, uniform in [0.25, 1].
    pub aspect: Option<f64>,
    /// Library polygons to draw from (names of [`library_names`]); empty: all of them.
    pub shapes: Vec<String>,
    /// Lattice only: gap between neighbouring discs, in radii.
    pub gap: f64,
    /// The workspace.
    pub workspace: Workspace,
    /// How the arrangements are made.
    pub placement: Placement,
}

/// Default workspace side: the TRLB benchmarks' 1000 x 1000.
pub const DEFAULT_SIDE: f64 = 1000.0;

impl GeneratorSpec {
    /// A spec with the family's defaults for `n` objects.
    pub fn new(family: Family, n: usize) -> Self {
        GeneratorSpec {
            family,
            n,
            density: family.default_density(),
            seed: 0,
            sizes: if family == Family::Mixed {
                Sizes::Mixed
            } else {
                Sizes::Equal
            },
            aspect: None,
            shapes: Vec::new(),
            gap: 0.01,
            workspace: Workspace {
                width: DEFAULT_SIDE,
                height: DEFAULT_SIDE,
            },
            placement: Placement::Packed,
        }
    }

    /// The same spec with another seed.
    pub fn with_seed(&self, seed: u64) -> Self {
        GeneratorSpec { seed, ..self.clone() }
    }

    fn check(&self) -> Result<(), GenerateError> {
        let bad = |m: String| Err(GenerateError::BadSpec(m));
        if self.n == 0 || self.n > crate::model::MAX_OBJECTS {
            return bad(format!(
                "n must be in 1..={}, got {}",
                crate::model::MAX_OBJECTS,
                self.n
            ));
        }
        if !(self.density > 0.0 && self.density < 1.0) {
            return bad(format!(
                "density must be in (0, 1), got {}",
                display_number(self.density)
            ));
        }
        if let Some(a) = self.aspect
            && !(a > 0.0 && a <= 1.0)
        {
            return bad(format!("aspect must be in (0, 1], got {}", display_number(a)));
        }
        if !(self.gap.is_finite() && self.gap >= 0.0) {
            return bad(format!(
                "gap must be a non-negative number of radii, got {}",
                display_number(self.gap)
            ));
        }
        let Workspace { width, height } = self.workspace;
        if !(width.is_finite() && height.is_finite() && width > 0.0 && height > 0.0) {
            return bad(format!(
                "workspace {} x {}: sides must be positive",
                display_number(width),
                display_number(height)
            ));
        }
        if self.family == Family::Lattice && self.placement == Placement::Uniform {
            return bad("placement=uniform does not apply to lattice (its poses are grid cells)".to_string());
        }
        if let Some(s) = self.shapes.iter().find(|s| library_polygon(s).is_none()) {
            return bad(format!(
                "unknown library shape {s:?}; known: {}",
                library_names().join(", ")
            ));
        }
        Ok(())
    }
}

impl fmt::Display for GeneratorSpec {
    /// The canonical text form: family, `n`, `density`, then only the keys that differ from the
    /// family's defaults, `seed` last. Parsing it gives the same spec.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = GeneratorSpec::new(self.family, self.n);
        write!(
            f,
            "{}:n={}:density={}",
            self.family.as_str(),
            self.n,
            display_number(self.density)
        )?;
        if self.sizes != d.sizes {
            let s = match self.sizes {
                Sizes::Equal => "equal",
                Sizes::Mixed => "mixed",
            };
            write!(f, ":sizes={s}")?;
        }
        if let Some(a) = self.aspect {
            write!(f, ":aspect={}", display_number(a))?;
        }
        if !self.shapes.is_empty() {
            write!(f, ":shapes={}", self.shapes.join("+"))?;
        }
        if self.gap != d.gap {
            write!(f, ":gap={}", display_number(self.gap))?;
        }
        if self.workspace != d.workspace {
            write!(
                f,
                ":width={}:height={}",
                display_number(self.workspace.width),
                display_number(self.workspace.height)
            )?;
        }
        if self.placement == Placement::Uniform {
            write!(f, ":placement=uniform")?;
        }
        write!(f, ":seed={}", self.seed)
    }
}

/// Refuses what the key/value parser would otherwise accept silently: a key given twice
/// (`discs:n=5:n=6`, where the last would win) and a key with an empty value (`shapes=`).
/// Part of [`GeneratorSpec`]'s `from_str`; public for callers that check a spec text before
/// expanding it (`trlb bench` sets with `n=10,20`).
///
/// ```
/// use trlb::generate::{GeneratorSpec, check_spec_keys};
/// assert!(check_spec_keys("discs:n=5:n=6").is_err());
/// assert!("polygons:n=3:shapes=".parse::<GeneratorSpec>().is_err());
/// assert!(check_spec_keys("discs:n=10,20:density=0.5").is_ok());
/// ```
pub fn check_spec_keys(spec: &str) -> Result<(), GenerateError> {
    let mut seen = std::collections::HashSet::new();
    for part in spec.trim().split(':').skip(1) {
        let Some((key, value)) = part.split_once('=') else {
            continue; // the parser names a part that is not key=value
        };
        let key = key.trim();
        if value.trim().is_empty() {
            return Err(GenerateError::BadSpec(format!("{key}= has no value in {spec:?}")));
        }
        if !seen.insert(key.to_ascii_lowercase()) {
            return Err(GenerateError::BadSpec(format!(
                "{key} is given twice in {spec:?}"
            )));
        }
    }
    Ok(())
}

impl FromStr for GeneratorSpec {
    type Err = GenerateError;

    /// Parses `FAMILY:key=value:...` (see the module docs); `n` is required.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        check_spec_keys(s)?;
        let bad = |m: String| GenerateError::BadSpec(m);
        let mut parts = s.trim().split(':');
        let fam = parts.next().unwrap_or("");
        let family = Family::parse(&fam.to_ascii_lowercase()).ok_or_else(|| {
            bad(format!(
                "unknown generator family {fam:?} in {s:?}; expected one of {}",
                Family::ALL.map(|f| f.as_str()).join(", ")
            ))
        })?;
        let mut spec = GeneratorSpec::new(family, 0);
        let mut have_n = false;
        for kv in parts {
            let (k, v) = kv
                .split_once('=')
                .ok_or_else(|| bad(format!("expected key=value, got {kv:?} in {s:?}")))?;
            let num = |v: &str| -> Result<f64, GenerateError> {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad(format!("{k}: expected a number, got {v:?}")))
            };
            match k {
                "n" => {
                    spec.n = v
                        .parse()
                        .map_err(|_| bad(format!("n: expected a whole number, got {v:?}")))?;
                    have_n = true;
                }
                "density" | "rho" => spec.density = num(v)?,
                "seed" => {
                    spec.seed = v
                        .parse()
                        .map_err(|_| bad(format!("seed: expected a whole number, got {v:?}")))?
                }
                "sizes" | "radii" => {
                    spec.sizes = match v {
                        "equal" => Sizes::Equal,
                        "mixed" => Sizes::Mixed,
                        _ => return Err(bad(format!("{k}: expected equal or mixed, got {v:?}"))),
                    }
                }
                "aspect" => spec.aspect = if v == "mixed" { None } else { Some(num(v)?) },
                "shapes" => spec.shapes = v.split('+').filter(|x| !x.is_empty()).map(String::from).collect(),
                "gap" => spec.gap = num(v)?,
                "width" => spec.workspace.width = num(v)?,
                "height" => spec.workspace.height = num(v)?,
                "placement" => {
                    spec.placement = match v {
                        "packed" => Placement::Packed,
                        "uniform" => Placement::Uniform,
                        _ => return Err(bad(format!("{k}: expected packed or uniform, got {v:?}"))),
                    }
                }
                _ => {
                    return Err(bad(format!(
                        "unknown key {k:?} in {s:?}; keys: n, density, seed, sizes, aspect, shapes, gap, width, height, placement"
                    )));
                }
            }
        }
        if !have_n {
            return Err(bad(format!("{s:?}: the number of objects n=... is required")));
        }
        spec.check()?;
        Ok(spec)
    }
}

/// Why no instance was generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// The spec (or its text form) is invalid.
    #[error("invalid generator spec: {0}")]
    BadSpec(String),
    /// An object would not fit in the workspace (too few objects for the density, or too
    /// thin an aspect ratio), or the lattice grid is larger than the workspace.
    #[error("{spec}: {reason}")]
    DoesNotFit {
        /// The spec, in text form.
        spec: String,
        /// What does not fit.
        reason: String,
    },
    /// The packing did not reach a feasible arrangement within its restarts (the density is
    /// too close to the largest possible for these shapes).
    #[error(
        "{spec}: no feasible {side} arrangement found after {attempts} packing attempt(s) (fewer for more objects, to bound the time); lower the density or use fewer objects"
    )]
    PackingFailed {
        /// The spec, in text form.
        spec: String,
        /// The arrangement that could not be packed.
        side: Side,
        /// Restarts made.
        attempts: usize,
    },
    /// The instance failed validation: a bug in the generator.
    #[error("{spec}: internal error, generated instance is invalid: {error}")]
    Invalid {
        /// The spec, in text form.
        spec: String,
        /// The validation error.
        error: InstanceError,
    },
}

/// Packing restarts x objects allowed per arrangement (at least one attempt, at most the
/// default twelve): 1000 objects or more get one attempt, 500 get two, 83 or fewer twelve.
pub(crate) const MAX_PACKING_WORK: usize = 1000;

/// Generates the instance described by `spec`: deterministic in the spec (same spec, same
/// instance, on every platform), validated with [`Instance::new`], named by the spec's text form
/// prefixed with `gen:`.
///
/// Cost: about 60 compression steps of O(n) each, plus relaxation sweeps that cost what the
/// objects they move cost (2-core VM: 1000 mixed shapes at density 0.5 in under a second,
/// 100,000 discs in about 1.5 s at density 0.3 and 5 s at 0.5; a spec too dense to pack
/// fails within seconds).
pub fn generate(spec: &GeneratorSpec) -> Result<Instance, GenerateError> {
    generate_for(spec, &RobotModel::default_for(&spec.workspace))
}

/// [`generate`] for `robot`: every start and goal pose's reference point (the grasp point)
/// inside the robot's reach (with several arms, in some arm's reach), and the instance carries `robot`. With the default reach it is
/// [`generate`] (the same instances). The density is still over the whole workspace, so the
/// reach's share of the table packs denser: a spec that packs on the table may not pack in a
/// small reach ([`GenerateError::PackingFailed`]). An object the gripper cannot grasp is
/// [`GenerateError::DoesNotFit`]; an unusable robot model is [`GenerateError::BadSpec`].
///
/// ```
/// use trlb::generate::{GeneratorSpec, generate_for};
/// use trlb::{Reach, RobotModel, Workspace};
/// let spec: GeneratorSpec = "discs:n=12:density=0.3:seed=1".parse().unwrap();
/// let mut robot = RobotModel::default_for(&spec.workspace);
/// // Standing at a corner, reaching 0.7 of the table's diagonal.
/// (robot.base, robot.reach) = ((0.0, 0.0), Reach::Radius { min: 0.0, max: 0.7 * 1000.0 * 2f64.sqrt() });
/// let inst = generate_for(&spec, &robot).unwrap();
/// assert!(inst.objects().iter().all(|o| inst.reaches(&o.start) && inst.reaches(&o.goal)));
/// assert_eq!(inst.robot(), &robot);
/// ```
pub fn generate_for(spec: &GeneratorSpec, robot: &RobotModel) -> Result<Instance, GenerateError> {
    spec.check()?;
    robot
        .check()
        .map_err(|m| GenerateError::BadSpec(format!("robot: {m}")))?;
    // The union of the arms' reaches; `None` when some arm reaches the table (no test).
    let reach = (!robot.reaches_everything()).then_some(robot);
    let name = spec.to_string();
    let mut rng = rng_from_seed(spec.seed);
    let ws = spec.workspace;
    let too_big = |reason: String| GenerateError::DoesNotFit {
        spec: name.clone(),
        reason,
    };
    let (shapes, start, goal) = if spec.family == Family::Lattice {
        lattice(spec, reach, &mut rng).map_err(too_big)?
    } else {
        let shapes = object_shapes(spec, &mut rng);
        let geoms: Vec<ShapeGeometry> = shapes
            .iter()
            .map(|s| ShapeGeometry::new(s).map_err(|e| too_big(format!("unusable shape: {e}"))))
            .collect::<Result<_, _>>()?;
        if let Some(g) = geoms
            .iter()
            .find(|g| 2.0 * g.bounding_radius() > ws.width.min(ws.height))
        {
            // A shape wider than the workspace in some direction may still fit turned, but the
            // packer rotates freely: refuse clearly rather than fail after many restarts.
            if !(0..64).any(|k| {
                let e = g.extents(k as f64 * std::f64::consts::PI / 64.0);
                e[1] - e[0] <= ws.width && e[3] - e[2] <= ws.height
            }) {
                return Err(too_big(format!(
                    "an object of area {} does not fit in the {} x {} workspace; use more objects or a lower density",
                    display_number(g.area()),
                    display_number(ws.width),
                    display_number(ws.height)
                )));
            }
        }
        let rotate = !matches!(spec.family, Family::Discs | Family::DenseSmall) || spec.sizes == Sizes::Mixed;
        let mut opts = PackOptions::default();
        // A jammed attempt runs its 4000 final sweeps with most objects moving (2 s for 500
        // concave polygons): large instances get fewer restarts, so that a density too close
        // to jamming fails within seconds with a clear error instead of running for minutes.
        opts.attempts = (MAX_PACKING_WORK / geoms.len().max(1)).clamp(1, opts.attempts);
        let sep = crate::tolerance::PACKING_SEPARATION * ws.width.max(ws.height);
        let mut arrangement = |side: Side| {
            let poses = match spec.placement {
                Placement::Packed => pack(&geoms, ws, reach, rotate, &mut rng, opts),
                Placement::Uniform => uniform::place(&geoms, ws, reach, rotate, &mut rng, opts.attempts, sep),
            };
            poses.ok_or_else(|| GenerateError::PackingFailed {
                spec: name.clone(),
                side,
                attempts: opts.attempts,
            })
        };
        let start = arrangement(Side::Start)?;
        let goal = arrangement(Side::Goal)?;
        (shapes, start, goal)
    };
    let objects = shapes
        .into_iter()
        .zip(start.into_iter().zip(goal))
        .enumerate()
        .map(|(i, (shape, (start, goal)))| ObjectSpec {
            id: i as u64,
            shape,
            start,
            goal,
            weight: 1.0,
        })
        .collect();
    let invalid = |error| GenerateError::Invalid {
        spec: name.clone(),
        error,
    };
    let inst = Instance::new(Some(format!("gen:{name}")), ws, objects).map_err(invalid)?;
    if *robot == *inst.robot() {
        return Ok(inst);
    }
    inst.with_robot(robot.clone()).map_err(|error| match error {
        InstanceError::TooWideToGrasp { .. } | InstanceError::BadRobot { .. } => GenerateError::DoesNotFit {
            spec: name.clone(),
            reason: error.to_string(),
        },
        error => invalid(error),
    })
}

/// The n shapes, sized so their areas sum to `density x workspace area`.
fn object_shapes(spec: &GeneratorSpec, rng: &mut crate::Rng) -> Vec<Shape> {
    #[derive(Clone, Copy)]
    enum Kind {
        Disc,
        Rect,
        Ellipse,
        Polygon,
    }
    let kinds = [Kind::Disc, Kind::Rect, Kind::Ellipse, Kind::Polygon];
    let library: Vec<String> = if spec.shapes.is_empty() {
        library_names().into_iter().map(String::from).collect()
    } else {
        spec.shapes.clone()
    };
    let drawn: Vec<(Kind, f64, f64, usize)> = (0..spec.n)
        .map(|_| {
            let kind = match spec.family {
                Family::Discs | Family::DenseSmall | Family::Lattice => Kind::Disc,
                Family::Rectangles => Kind::Rect,
                Family::Ellipses => Kind::Ellipse,
                Family::Polygons => Kind::Polygon,
                Family::Mixed => *kinds.choose(rng).expect("four kinds"),
            };
            let weight = match spec.sizes {
                Sizes::Equal => 1.0,
                Sizes::Mixed => rng.random_range(0.35..=1.0),
            };
            let aspect = spec.aspect.unwrap_or_else(|| rng.random_range(0.25..=1.0));
            let poly = rng.random_range(0..library.len());
            (kind, weight, aspect, poly)
        })
        .collect();
    let total: f64 = drawn.iter().map(|d| d.1).sum();
    let area = spec.density * spec.workspace.area();
    drawn
        .into_iter()
        .map(|(kind, weight, aspect, poly)| {
            let a = area * weight / total;
            match kind {
                Kind::Disc => Shape::Disc {
                    radius: (a / std::f64::consts::PI).sqrt(),
                },
                Kind::Rect => {
                    let length = (a / aspect).sqrt();
                    Shape::Rectangle {
                        length,
                        width: a / length,
                    }
                }
                Kind::Ellipse => {
                    let length = (4.0 * a / (std::f64::consts::PI * aspect)).sqrt();
                    Shape::Ellipse {
                        length,
                        width: aspect * length,
                    }
                }
                Kind::Polygon => {
                    let k = a.sqrt();
                    let unit = library_polygon(&library[poly]).expect("checked names");
                    Shape::Polygon {
                        points: unit.iter().map(|p| [p[0] * k, p[1] * k]).collect(),
                    }
                }
            }
        })
        .collect()
}

type Arrangements = (Vec<Shape>, Vec<Pose>, Vec<Pose>);

/// Lattice: the smallest square-ish grid with at least n + 1 cells (columns = ceil(sqrt(n + 1))),
/// centred in the workspace, neighbours `gap` radii apart; start and goal each put the objects
/// on n cells drawn at random. At least one cell stays empty: a full grid can leave no room for
/// any buffer at all (e.g. 9 discs on 3 x 3 at density 0.5), which makes most instances
/// unsolvable rather than hard.
///
/// With a reach only the cells whose centre it reaches are drawn (at least n + 1 of them).
fn lattice(
    spec: &GeneratorSpec,
    reach: Option<&RobotModel>,
    rng: &mut crate::Rng,
) -> Result<Arrangements, String> {
    let n = spec.n;
    let ws = spec.workspace;
    let r = (spec.density * ws.area() / (n as f64 * std::f64::consts::PI)).sqrt();
    let cols = ((n + 1) as f64).sqrt().ceil() as usize;
    let rows = (n + 1).div_ceil(cols);
    let pitch = (2.0 + spec.gap) * r;
    let (gw, gh) = (
        (cols - 1) as f64 * pitch + 2.0 * r,
        (rows - 1) as f64 * pitch + 2.0 * r,
    );
    if gw > ws.width || gh > ws.height {
        return Err(format!(
            "the {cols} x {rows} lattice of discs of radius {r:.3} is {gw:.1} x {gh:.1}, larger than the workspace; lower the density"
        ));
    }
    let (x0, y0) = ((ws.width - gw) / 2.0 + r, (ws.height - gh) / 2.0 + r);
    let cells: Vec<Pose> = (0..rows * cols)
        .map(|k| {
            Pose::new(
                x0 + (k % cols) as f64 * pitch,
                y0 + (k / cols) as f64 * pitch,
                0.0,
            )
        })
        .collect();
    let cells: Vec<Pose> = match reach {
        None => cells,
        Some(robot) => {
            let slack = 1e-9 * ws.width.max(ws.height);
            let within: Vec<Pose> = cells
                .into_iter()
                .filter(|c| robot.out_of_reach_by(c.x, c.y) <= slack)
                .collect();
            if within.len() <= n {
                return Err(format!(
                    "the robot reaches {} cells of the {cols} x {rows} lattice; {n} objects need {}",
                    within.len(),
                    n + 1
                ));
            }
            within
        }
    };
    let mut draw = || {
        let mut c = cells.clone();
        c.shuffle(rng);
        c.truncate(n);
        c
    };
    let start = draw();
    let goal = draw();
    Ok((vec![Shape::Disc { radius: r }; n], start, goal))
}

#[cfg(test)]
mod tests;
