//! `trlb.Instance`: a validated instance, built from JSON, files or NumPy arrays.

use std::sync::Arc;

use numpy::{AllowTypeChange, PyArray2, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use trlb::{ObjectSpec, Pose, RobotModel, Shape, Workspace};
use trlb_io::shape::{ShapeFields, check_point_count, shape_from_fields};

use crate::{bad_input, render_default};

/// A validated tabletop-rearrangement instance: a workspace and objects with a start and a
/// goal pose each. An `Instance` that exists is valid (inside the workspace, no overlaps in
/// start or goal). Build one with `from_json`, `from_file`, `from_arrays` or `trlb.generate`.
#[pyclass(frozen, module = "trlb", name = "Instance")]
pub struct PyInstance {
    /// The library's instance, shared with results built from it.
    pub inner: Arc<trlb::Instance>,
}

impl PyInstance {
    /// Wraps a library instance.
    pub fn new(inst: trlb::Instance) -> PyInstance {
        PyInstance {
            inner: Arc::new(inst),
        }
    }
}

/// `(n, 3)` float64 array of poses.
pub fn poses_array<'py>(
    py: Python<'py>,
    poses: impl Iterator<Item = Pose>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = poses.flat_map(|p| [p.x, p.y, p.theta]).collect();
    let n = flat.len() / 3;
    numpy::PyArray1::from_vec(py, flat).reshape([n, 3])
}

/// A shape as the dict of the instance format: `{"kind": "disc", "radius": r}`, ...
pub fn shape_dict<'py>(py: Python<'py>, shape: &Shape) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kind", shape.kind())?;
    match shape {
        Shape::Disc { radius } => d.set_item("radius", radius)?,
        Shape::Rectangle { length, width } | Shape::Ellipse { length, width } => {
            d.set_item("length", length)?;
            d.set_item("width", width)?;
        }
        Shape::Polygon { points } => {
            d.set_item("points", points.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>())?
        }
    }
    Ok(d)
}

/// A shape from Python: a number (a disc's radius) or a dict in the file format, read by
/// [`trlb_io::shape::shape_from_fields`] like the files' shapes (Python's type names in errors).
fn parse_shape(v: &Bound<'_, PyAny>) -> Result<Shape, String> {
    if let Ok(radius) = v.extract::<f64>() {
        return Ok(Shape::Disc { radius });
    }
    let d = v.cast::<PyDict>().map_err(|_| {
        format!(
            "expected a dict with \"kind\" or a disc radius, got {}",
            type_name(v)
        )
    })?;
    shape_from_fields(&DictShape(d))
}

/// A shape dict.
struct DictShape<'a, 'py>(&'a Bound<'py, PyDict>);

impl DictShape<'_, '_> {
    fn get(&self, key: &str) -> Result<Bound<'_, PyAny>, String> {
        self.0
            .get_item(key)
            .map_err(|e| e.to_string())?
            .ok_or_else(|| format!("missing field {key:?}"))
    }
}

impl ShapeFields for DictShape<'_, '_> {
    fn kind(&self) -> Result<String, String> {
        let kind = self.get("kind")?;
        kind.extract()
            .map_err(|_| format!("\"kind\" must be a string, got {}", type_name(&kind)))
    }

    fn number(&self, key: &str) -> Result<f64, String> {
        let x = self.get(key)?;
        x.extract::<f64>()
            .map_err(|_| format!("{key:?} must be a number, got {}", type_name(&x)))
    }

    fn points(&self) -> Result<Vec<[f64; 2]>, String> {
        let points: Vec<[f64; 2]> = self
            .get("points")?
            .extract()
            .map_err(|_| "\"points\" must be a sequence of [x, y] pairs of numbers".to_string())?;
        check_point_count(points.len())?;
        Ok(points)
    }
}

/// The Python type name of `v`, for messages.
pub fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".to_string())
}

/// Object ids from a sequence or 1-d array of non-negative integers; a bad one is a
/// ValueError naming the object as the files' message does (`object 1: "id" must be ...`).
fn parse_ids(v: &Bound<'_, PyAny>) -> PyResult<Vec<u64>> {
    let items = v.try_iter().map_err(|_| {
        PyValueError::new_err(format!(
            "ids must be a sequence of integers, got {}",
            type_name(v)
        ))
    })?;
    items
        .enumerate()
        .map(|(k, id)| crate::non_negative(&id?, &format!("object {k}: \"id\"")))
        .collect()
}

/// Poses from an array-like of shape `(n, 3)`; `what` names the argument in errors.
fn parse_poses(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Pose>> {
    let arr: PyArrayLikeDyn<'_, f64, AllowTypeChange> = v.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "{what} must be an (n, 3) array of poses [x, y, theta] of numbers, got {}",
            type_name(v)
        ))
    })?;
    let shape = arr.shape().to_vec();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "{what} must be an (n, 3) array of poses [x, y, theta], got shape {shape:?}"
        )));
    }
    let view = arr.as_array();
    Ok(view.outer_iter().map(|r| Pose::new(r[0], r[1], r[2])).collect())
}

/// The workspace from `(width, height)` or `{"width": w, "height": h}`.
fn parse_workspace(v: &Bound<'_, PyAny>) -> PyResult<Workspace> {
    if let Ok(d) = v.cast::<PyDict>() {
        let get = |k: &str| -> PyResult<f64> {
            d.get_item(k)?
                .ok_or_else(|| PyValueError::new_err(format!("workspace: missing field {k:?}")))?
                .extract::<f64>()
                .map_err(|_| PyValueError::new_err(format!("workspace: {k:?} must be a number")))
        };
        return Ok(Workspace {
            width: get("width")?,
            height: get("height")?,
        });
    }
    // Any sequence of two numbers: a tuple, a list, a NumPy array.
    match v.extract::<Vec<f64>>().ok().as_deref() {
        Some(&[width, height]) => Ok(Workspace { width, height }),
        _ => Err(PyValueError::new_err(format!(
            "workspace must be (width, height) or {{\"width\": w, \"height\": h}}, got {}",
            type_name(v)
        ))),
    }
}

/// Per-object weights from a sequence or 1-d array of `n` numbers (checked for being positive
/// by `Instance::new`, which names the object).
fn parse_weights(v: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<f64>> {
    let arr: PyArrayLikeDyn<'_, f64, AllowTypeChange> = v.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "weights must be a sequence of {n} numbers, got {}",
            type_name(v)
        ))
    })?;
    let shape = arr.shape().to_vec();
    if shape != [n] {
        return Err(PyValueError::new_err(format!(
            "weights must be a sequence of {n} numbers (one per object), got shape {shape:?}"
        )));
    }
    Ok(arr.as_array().iter().copied().collect())
}

/// The robot model from a dict of the file's `robot` fields (`home`, `speed`, `pick_time`,
/// `place_time`, `handover_time`, `base`, `reach`, `gripper`, `arms`, `arm_separation`, `table_top`,
/// `clearance`, each optional: `default`'s value when missing); unknown keys are refused, and
/// `arms` with `base` or `reach`.
fn parse_robot(d: &Bound<'_, PyDict>, default: RobotModel) -> PyResult<RobotModel> {
    let bad = |m: String| PyValueError::new_err(format!("robot: {m}"));
    let keys: Vec<String> = d.keys().iter().filter_map(|k| k.extract().ok()).collect();
    trlb_io::robot::check_arms_exclusive(keys.iter().map(String::as_str)).map_err(bad)?;
    let mut r = default;
    for (k, v) in d.iter() {
        let key: String = k
            .extract()
            .map_err(|_| bad(format!("keys must be strings, got {}", type_name(&k))))?;
        let number = || {
            v.extract::<f64>()
                .map_err(|_| bad(format!("{key:?} must be a number, got {}", type_name(&v))))
        };
        match key.as_str() {
            "home" => {
                r.home = match v.extract::<Vec<f64>>().ok().as_deref() {
                    Some(&[x, y]) => (x, y),
                    _ => return Err(bad(format!("\"home\" must be [x, y], got {}", type_name(&v)))),
                }
            }
            "speed" => {
                r.speed = number()?;
                r.speed_given = true;
            }
            "pick_time" => r.pick_s = number()?,
            "place_time" => r.place_s = number()?,
            "handover_time" => r.handover_s = number()?,
            "table_top" => r.table_top = number()?,
            "clearance" => r.clearance = number()?,
            k if trlb_io::robot::REACH_FIELDS.contains(&k) => {
                // One reading of the reach fields for files and dicts: the value as JSON.
                let text: String = v
                    .py()
                    .import("json")?
                    .call_method1("dumps", (&v,))
                    .and_then(|t| t.extract())
                    .map_err(|_| {
                        bad(format!(
                            "{key:?} must be plain numbers, lists and dicts, got {}",
                            type_name(&v)
                        ))
                    })?;
                trlb_io::robot::reach_field_text(&mut r, k, &text).map_err(bad)?;
            }
            _ => {
                return Err(bad(format!(
                    "unknown field {key:?} (expected home, speed, pick_time, place_time, handover_time, base, reach, gripper, arms, arm_separation, table_top, clearance)"
                )));
            }
        }
    }
    Ok(r)
}

/// A unit argument: None, a unit name or a number of metres per unit.
fn parse_unit(v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<trlb::Unit>> {
    let Some(v) = v.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let unit = if let Ok(s) = v.extract::<String>() {
        s.parse::<trlb::Unit>()
    } else if let Ok(x) = v.extract::<f64>() {
        trlb::Unit::from_metres(x)
    } else {
        Err(format!(
            "must be \"m\", \"cm\", \"mm\", \"in\" or a number of metres per unit, got {}",
            type_name(v)
        ))
    };
    unit.map(Some)
        .map_err(|m| PyValueError::new_err(format!("unit: {m}")))
}

/// Shapes for `n` objects: one shape (a number or a dict) for all, or a sequence of `n`.
fn shapes_for<'py>(shapes: &Bound<'py, PyAny>, n: usize) -> PyResult<Vec<Bound<'py, PyAny>>> {
    if shapes.extract::<f64>().is_ok() || shapes.cast::<PyDict>().is_ok() {
        return Ok(vec![shapes.clone(); n]);
    }
    let list: Vec<Bound<'_, PyAny>> = shapes.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "shapes must be a shape or a sequence of {n} shapes, got {}",
            type_name(shapes)
        ))
    })?;
    if list.len() != n {
        return Err(PyValueError::new_err(format!(
            "shapes has {} entries for {n} objects",
            list.len()
        )));
    }
    Ok(list)
}

#[pymethods]
impl PyInstance {
    /// Reads a `trlb-instance/1` JSON text. Raises ValueError naming the object and reason.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<PyInstance> {
        trlb_io::instance_from_json(text)
            .map(PyInstance::new)
            .map_err(bad_input)
    }

    /// Loads an instance file: a `trlb-instance/1` file, a heteTORO instance file (its named
    /// shapes from `shapes`, by default `<root>/shapes` beside `instances/`), or a TRLB pair
    /// given as `"START.json+GOAL.json"` or as `from_file(start, goal)`.
    #[staticmethod]
    #[pyo3(signature = (path, goal = None, *, shapes = None, unit = None))]
    fn from_file(
        path: std::path::PathBuf,
        goal: Option<std::path::PathBuf>,
        shapes: Option<std::path::PathBuf>,
        unit: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyInstance> {
        let utf8 = |p: &std::path::Path| {
            p.to_str()
                .map(str::to_string)
                .ok_or_else(|| PyValueError::new_err(format!("{}: path is not valid UTF-8", p.display())))
        };
        let arg = match goal {
            Some(g) => format!("{}+{}", utf8(&path)?, utf8(&g)?),
            None => utf8(&path)?,
        };
        let inst = trlb_io::load_instance(&arg, shapes.as_deref()).map_err(bad_input)?;
        let unit = parse_unit(unit)?.or(inst.unit());
        Ok(PyInstance::new(inst.with_unit(unit)))
    }

    /// This instance with its lengths in `unit` (`"m"`, `"cm"`, `"mm"`, `"in"`, a number of
    /// metres per unit, or None for no known unit); the robot's default speed follows it.
    fn with_unit(&self, unit: Option<&Bound<'_, PyAny>>) -> PyResult<PyInstance> {
        Ok(PyInstance::new(
            (*self.inner).clone().with_unit(parse_unit(unit)?),
        ))
    }

    /// The length unit: `"m"`, `"cm"`, `"mm"`, `"in"`, a number of metres per unit, or None
    /// when not known (then no execution time is reported unless the robot's speed is given).
    #[getter]
    fn unit<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        Ok(match self.inner.unit() {
            None => None,
            Some(u) => Some(match u.symbol() {
                Some(s) => s.into_pyobject(py)?.into_any(),
                None => u.metres().into_pyobject(py)?.into_any(),
            }),
        })
    }

    /// Builds an instance from arrays.
    ///
    /// - `workspace`: `(width, height)` (or a dict with those keys);
    /// - `shapes`: one shape for all objects or a sequence of n shapes; a shape is a disc
    ///   radius (a number) or a dict of the file format, e.g. `{"kind": "rectangle",
    ///   "length": 0.2, "width": 0.1}`, `{"kind": "polygon", "points": [[0, 0], ...]}`;
    /// - `start`, `goal`: `(n, 3)` array-likes of poses `[x, y, theta]` (theta in radians);
    /// - `ids`: object ids (default `0..n`); `name`: optional;
    /// - `weights`: n positive numbers, each object's cost per action for the `weighted`
    ///   objective (default all 1);
    /// - `unit`: the length unit, `"m"`, `"cm"`, `"mm"`, `"in"` or a number of metres per
    ///   unit (default None: no unit, so no execution time from the default speed);
    /// - `robot`: a dict of the file format's robot fields, each optional: `home` `(x, y)`,
    ///   `speed` (in the unit per second), `pick_time`, `place_time`, `table_top`, `clearance`,
    ///   `base` `[x, y]`, `reach`, `gripper` as in the file format (default: home at the
    ///   middle of the lower edge, 0.5 m/s in the unit, 1 s per pick and per place, the
    ///   table top at 0, a clearance of 0.05 x the workspace's longer side, the whole table
    ///   reached with a suction gripper);
    /// - `heights`: n numbers or `None`s, each object's height (default, `None`: half its
    ///   footprint's smallest dimension).
    ///
    /// Raises ValueError naming the object and reason (overlap, outside the workspace, a
    /// weight that is not positive, ...) or the robot's field.
    #[staticmethod]
    #[pyo3(signature = (workspace, shapes, start, goal, *, ids = None, name = None, weights = None, robot = None, unit = None, heights = None))]
    #[allow(clippy::too_many_arguments)] // Python's keyword arguments
    fn from_arrays(
        workspace: &Bound<'_, PyAny>,
        shapes: &Bound<'_, PyAny>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        ids: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
        weights: Option<&Bound<'_, PyAny>>,
        robot: Option<&Bound<'_, PyDict>>,
        unit: Option<&Bound<'_, PyAny>>,
        heights: Option<Vec<Option<f64>>>,
    ) -> PyResult<PyInstance> {
        let workspace = parse_workspace(workspace)?;
        let start = parse_poses(start, "start")?;
        let goal = parse_poses(goal, "goal")?;
        let n = start.len();
        if goal.len() != n {
            return Err(PyValueError::new_err(format!(
                "start has {n} poses but goal has {}",
                goal.len()
            )));
        }
        let ids = match ids.filter(|v| !v.is_none()) {
            Some(v) => parse_ids(v)?,
            None => (0..n as u64).collect(),
        };
        if ids.len() != n {
            return Err(PyValueError::new_err(format!(
                "ids has {} entries for {n} objects",
                ids.len()
            )));
        }
        let shape_of = shapes_for(shapes, n)?;
        let weights = match weights {
            Some(w) => parse_weights(w, n)?,
            None => vec![1.0; n],
        };
        let mut objects = Vec::with_capacity(n);
        for (k, (s, (start, goal))) in shape_of.iter().zip(start.into_iter().zip(goal)).enumerate() {
            let id = ids[k];
            let shape = parse_shape(s)
                .map_err(|m| PyValueError::new_err(format!("object {k} (id {id}): shape: {m}")))?;
            objects.push(ObjectSpec {
                id,
                shape,
                start,
                goal,
                weight: weights[k],
            });
        }
        let invalid = |source| bad_input(trlb_io::IoError::Instance { file: None, source });
        let mut inst = trlb::Instance::new(name, workspace, objects)
            .map_err(invalid)?
            .with_unit(parse_unit(unit)?);
        if let Some(h) = heights {
            inst = inst.with_heights(h).map_err(invalid)?;
        }
        if let Some(d) = robot {
            let model = parse_robot(d, inst.robot().clone())?;
            inst = inst.with_robot(model).map_err(invalid)?;
        }
        Ok(PyInstance::new(inst))
    }

    /// This instance with some robot fields replaced: a dict of the file's `robot` fields, as
    /// `from_arrays` takes (e.g. `{"speed": 500, "pick_time": 0.5}`). Raises ValueError
    /// naming the field.
    fn with_robot(&self, robot: &Bound<'_, PyDict>) -> PyResult<PyInstance> {
        let model = parse_robot(robot, self.inner.robot().clone())?;
        let inst = (*self.inner)
            .clone()
            .with_robot(model)
            .map_err(|source| bad_input(trlb_io::IoError::Instance { file: None, source }))?;
        Ok(PyInstance::new(inst))
    }

    /// Per-object heights, in object order (the given ones and the defaults).
    #[getter]
    fn heights(&self) -> Vec<f64> {
        (0..self.inner.len()).map(|i| self.inner.height(i)).collect()
    }

    /// The instance as `trlb-instance/1` JSON (exact: reading it back gives the same instance).
    fn to_json(&self) -> String {
        trlb_io::instance_to_json(&self.inner)
    }

    /// Optional name.
    #[getter]
    fn name(&self) -> Option<String> {
        self.inner.name().map(str::to_string)
    }

    /// `(width, height)` of the workspace.
    #[getter]
    fn workspace(&self) -> (f64, f64) {
        let w = self.inner.workspace();
        (w.width, w.height)
    }

    /// Object ids, in object order.
    #[getter]
    fn ids(&self) -> Vec<u64> {
        self.inner.objects().iter().map(|o| o.id).collect()
    }

    /// Object shapes as dicts of the file format, in object order.
    #[getter]
    fn shapes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let dicts = self
            .inner
            .objects()
            .iter()
            .map(|o| shape_dict(py, &o.shape))
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, dicts)
    }

    /// Start poses, an `(n, 3)` float64 array of `[x, y, theta]` (a copy).
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        poses_array(py, self.inner.objects().iter().map(|o| o.start))
    }

    /// Goal poses, an `(n, 3)` float64 array of `[x, y, theta]` (a copy).
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        poses_array(py, self.inner.objects().iter().map(|o| o.goal))
    }

    /// Per-object weights (the `weighted` objective's cost per action), in object order.
    #[getter]
    fn weights(&self) -> Vec<f64> {
        self.inner.objects().iter().map(|o| o.weight).collect()
    }

    /// The robot model as a dict: `home` `(x, y)`, `speed`, `pick_time`, `place_time`,
    /// `handover_time`, `table_top`, `clearance`, and `base` `[x, y]`, `reach`, `gripper`, `arm_separation` as
    /// in the file format; with several arms `arms` (a list of dicts) instead of `base` and
    /// `reach`.
    #[getter]
    fn robot<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = self.inner.robot();
        let reach = py
            .import("json")?
            .call_method1("loads", (trlb_io::robot::reach_json(r),))?;
        let d = reach.cast_into::<PyDict>()?;
        if r.arms.is_empty() {
            // A tuple like `home` (with several arms each arm has its own base instead).
            d.set_item("base", r.base)?;
        }
        d.set_item("home", r.home)?;
        d.set_item("speed", r.speed)?;
        d.set_item("pick_time", r.pick_s)?;
        d.set_item("place_time", r.place_s)?;
        d.set_item("handover_time", r.handover_s)?;
        d.set_item("table_top", r.table_top)?;
        d.set_item("clearance", r.clearance)?;
        Ok(d)
    }

    /// Total footprint area over workspace area.
    #[getter]
    fn density(&self) -> f64 {
        self.inner.density()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        let w = self.inner.workspace();
        let name = match self.inner.name() {
            Some(n) => format!("'{}'", n.replace('\\', "\\\\").replace('\'', "\\'")),
            None => "None".to_string(),
        };
        format!(
            "Instance(name={name}, objects={}, workspace={} x {}, density={:.3})",
            self.inner.len(),
            w.width,
            w.height,
            self.inner.density()
        )
    }

    /// SVG of the instance for Jupyter: starts filled, goals dashed.
    fn _repr_svg_(&self) -> String {
        render_default(&self.inner, None)
    }
}
