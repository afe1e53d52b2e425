//! # trlb-py: the `trlb` Python package
//!
//! PyO3 bindings of the planner, compiled as the extension module `trlb._trlb` (abi3, one
//! wheel for CPython 3.9+); the pure-Python package `python/trlb` re-exports it and carries
//! the type stubs. Thin by design: every function converts its arguments, calls the library
//! (`trlb`, `trlb-io`, `trlb-render`) and converts the answer back; there is no planning
//! logic here.
//!
//! Errors: bad input raises `ValueError` with the library's one-line message (the CLI's,
//! without its `trlb: ` prefix), an invalid plan given to `check` raises `InvalidPlanError`
//! (a `ValueError`), an internal error of the planner (`SolveError::InvalidPlan`) raises `RuntimeError`; an instance too
//! large for the planner (`SolveError::TooLarge`) or an `@time` planner on an instance without a unit or speed
//! (`SolveError::NeedsSpeed`) a `ValueError`.
//! `solve` releases the GIL while planning.
//!
//! NumPy: arrays come in through rust-numpy's `PyArrayLike` (any array-like, converted to
//! float64 when needed) and go out as new float64 arrays.

use std::time::Duration;

use interrupt::interruptible;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trlb::{Action, Budget, CancelToken, Instance, PlannerConfig};

mod actions;
mod instance;
mod interrupt;
mod result;
mod sweep;

use instance::PyInstance;
use result::PySolveResult;

create_exception!(
    trlb,
    InvalidPlanError,
    PyValueError,
    "A plan that does not take the start to the goal without collisions; the message names the first bad action and object."
);

/// A ValueError carrying the library's message.
pub(crate) fn bad_input(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A non-negative integer below 2^64 from Python (an id, a seed, a step): anything else,
/// a negative or too large int included, is a ValueError `{what} must be a non-negative
/// integer, got the number -1` (the files' message) or `{what} must be at most ...`, never
/// PyO3's OverflowError.
pub(crate) fn non_negative(v: &Bound<'_, PyAny>, what: &str) -> PyResult<u64> {
    if let Ok(x) = v.extract::<u64>() {
        return Ok(x);
    }
    let number = v.is_instance_of::<pyo3::types::PyInt>() || v.is_instance_of::<pyo3::types::PyFloat>();
    if !number {
        let got = instance::type_name(v);
        return Err(PyValueError::new_err(format!(
            "{what} must be a non-negative integer, got {got}"
        )));
    }
    let text = v.str()?.to_string();
    let message = if v.is_instance_of::<pyo3::types::PyInt>() && !text.starts_with('-') {
        format!("{what} must be at most {}, got the number {text}", u64::MAX)
    } else {
        format!("{what} must be a non-negative integer, got the number {text}")
    };
    Err(PyValueError::new_err(message))
}

/// The `seed=` argument of `solve`: a non-negative integer below 2^64 ([`non_negative`]).
struct Seed(u64);

impl<'py> FromPyObject<'_, 'py> for Seed {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'_, 'py, PyAny>) -> PyResult<Self> {
        non_negative(&obj, "seed").map(Seed)
    }
}

/// A `time_limit=` argument by the rule of the CLI's `--time-limit`
/// ([`trlb_io::limit::check_time_limit`]): from 1e-9 to 1e9 seconds.
fn time_limit_arg(secs: f64) -> PyResult<Duration> {
    trlb_io::limit::check_time_limit("time_limit", secs).map_err(bad_input)
}

/// The rule of a time limit for the pure-Python sweep runner: the seconds back, or
/// ValueError naming `name` (`trlb_io::limit::check_time_limit`).
#[pyfunction]
fn _check_time_limit(name: &str, secs: f64) -> PyResult<f64> {
    trlb_io::limit::check_time_limit(name, secs).map_err(bad_input)?;
    Ok(secs)
}

/// The default picture: the instance alone, or a grid of the plan's steps (as `trlb render`).
pub(crate) fn render_default(inst: &Instance, actions: Option<&[Action]>) -> String {
    match actions {
        None => trlb_render::instance_svg(inst, &[], trlb_render::DEFAULT_WIDTH, trlb_render::Labels::Text),
        Some(actions) => grid(inst, actions, None),
    }
}

fn grid(inst: &Instance, actions: &[Action], width: Option<u32>) -> String {
    let steps = trlb_render::grid_steps(actions.len(), trlb_render::MAX_PANELS);
    let columns = trlb_render::default_columns(steps.len()).min(steps.len());
    let width = width.unwrap_or(trlb_render::DEFAULT_PANEL_WIDTH * columns as u32);
    trlb_render::grid_svg(inst, actions, &steps, columns, width, trlb_render::Labels::Text)
}

/// Plans a rearrangement of `instance` and returns a `SolveResult`.
///
/// `planner` is `auto` (the default, our anytime planner) or a name in the paper's notation
/// (`RBM-SP-BST`, `TBM-OPT-ST`, `RO-SP-OS`, suffix `-PP`), with our extensions as `+near`,
/// `+presample`, `+repair`, `+ppmove` and `+room` (with `-PP`), `+fallback`; also `fmRS-BiRRT`, `MCTS`); `seed` makes the run
/// reproducible (same instance, planner and seed: same plan, unless the time limit cuts the
/// search); `time_limit` is in seconds; `first_plan=True` stops `auto` at its first plan.
/// The GIL is released while planning, so other Python threads
/// run meanwhile. A limit reached is a status of the result, not an exception; Ctrl-C
/// raises `KeyboardInterrupt` within 100 ms (the run is cancelled).
#[pyfunction]
#[pyo3(signature = (instance, planner = trlb::DEFAULT_PLANNER, seed = Seed(0), time_limit = 10.0, first_plan = false))]
#[pyo3(text_signature = "(instance, planner='auto', seed=0, time_limit=10.0, first_plan=False)")]
fn solve(
    py: Python<'_>,
    instance: &PyInstance,
    planner: &str,
    seed: Seed,
    time_limit: f64,
    first_plan: bool,
) -> PyResult<PySolveResult> {
    let config: PlannerConfig = planner.parse().map_err(bad_input)?;
    let Seed(seed) = seed;
    let limit = time_limit_arg(time_limit)?;
    let inst = std::sync::Arc::clone(&instance.inner);
    // The budget (not Sync) is made on the planning side; its clock starts there.
    let cancel = CancelToken::new();
    let (planned, token) = (std::sync::Arc::clone(&inst), cancel.clone());
    let outcome = interruptible(py, &cancel, move || {
        let mut budget = Budget::with_time_limit(limit).with_cancel(token);
        if first_plan {
            budget = budget.with_first_plan_only();
        }
        trlb::solve(&planned, &config, seed, &budget)
    })?
    .map_err(|e| {
        if e.is_bad_input() {
            PyValueError::new_err(e.to_string())
        } else {
            PyRuntimeError::new_err(e.to_string())
        }
    })?;
    Ok(PySolveResult {
        instance: inst,
        outcome,
    })
}

/// Replays `plan` on `instance` with the independent validator.
///
/// `plan` is a `SolveResult`, a `trlb-plan/1` JSON string, a sequence of `(object id, x, y,
/// theta[, kind])` tuples, or a `(k, 5)` array as `SolveResult.actions_array`. Returns a
/// summary dict (actions, buffers, running_buffer, moved_more_than_once) when the plan is
/// valid; raises `InvalidPlanError` naming the first bad action and object when it is not,
/// and ValueError when the plan cannot be read.
#[pyfunction]
fn check<'py>(
    py: Python<'py>,
    instance: &PyInstance,
    plan: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let actions = actions::actions_from(&instance.inner, plan)?;
    let s = trlb::validate(&instance.inner, &actions)
        .map_err(|v| InvalidPlanError::new_err(format!("invalid plan: {v}")))?;
    let d = PyDict::new(py);
    d.set_item("actions", s.actions)?;
    d.set_item("buffers", s.buffers)?;
    d.set_item("running_buffer", s.running_buffer)?;
    d.set_item("moved_more_than_once", s.moved_more_than_once)?;
    Ok(d)
}

/// Facts about an instance before planning (the CLI's `inspect --json`): objects, moving
/// (objects not at goal), edges (dependency-graph edges `(a, b)` by id: a's goal overlaps
/// b's start), components (strongly connected, in dependency order), scc_sizes, monotone,
/// lower_bound (on the number of actions), lower_bound_exact, density, unit, metres_per_unit,
/// collision_checks.
/// `time_limit` (seconds) bounds the exact lower bound's computation.
#[pyfunction]
#[pyo3(signature = (instance, time_limit = 2.0))]
fn inspect<'py>(py: Python<'py>, instance: &PyInstance, time_limit: f64) -> PyResult<Bound<'py, PyDict>> {
    let limit = time_limit_arg(time_limit)?;
    let inst = std::sync::Arc::clone(&instance.inner);
    let (cancel, inspected) = (CancelToken::new(), std::sync::Arc::clone(&inst));
    let token = cancel.clone();
    let r = interruptible(py, &cancel, move || {
        trlb::inspect(&inspected, &Budget::with_time_limit(limit).with_cancel(token))
    })?;
    let d = PyDict::new(py);
    d.set_item("objects", r.objects)?;
    d.set_item("moving", r.moving)?;
    d.set_item("edges", &r.edges)?;
    d.set_item("scc_sizes", r.scc_sizes())?;
    d.set_item("components", &r.components)?;
    d.set_item("monotone", r.monotone)?;
    d.set_item("lower_bound", r.lower_bound.value)?;
    d.set_item("lower_bound_exact", r.lower_bound.exact)?;
    d.set_item("density", inst.density())?;
    // As `trlb inspect --json`: the unit's name (or number) and its metres, None without one.
    d.set_item("unit", inst.unit().map(|u| u.to_string()))?;
    d.set_item("metres_per_unit", inst.unit().map(|u| u.metres()))?;
    d.set_item("collision_checks", r.collision_checks)?;
    Ok(d)
}

/// One `key=value` of a generator spec from a keyword argument.
fn spec_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    if key == "shapes"
        && let Ok(names) = v.extract::<Vec<String>>()
        && !v.is_instance_of::<pyo3::types::PyString>()
    {
        return Ok(names.join("+"));
    }
    if let Ok(i) = v.extract::<u64>() {
        return Ok(i.to_string());
    }
    if let Ok(x) = v.extract::<f64>() {
        // Rust's shortest round-trip form, which the spec parser reads back exactly.
        return Ok(format!("{x}"));
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(s);
    }
    Err(PyValueError::new_err(format!(
        "generate: {key} must be a number or a string, got {}",
        instance::type_name(v)
    )))
}

/// Generates a seeded random instance (deterministic in its arguments).
///
/// Either a spec string, `generate("discs:n=20:density=0.5:seed=3")`, or keywords,
/// `generate(family="discs", n=20, density=0.5, seed=3)`. Families: discs, rectangles,
/// ellipses, polygons, mixed, dense-small, lattice. Keys: n (required), density, seed,
/// sizes ("equal" or "mixed"), aspect (a number in (0, 1] or "mixed"), shapes (library
/// polygon names, a list or "L+T"), gap (lattice), width, height. Raises ValueError for a
/// bad spec or one that cannot be packed.
#[pyfunction]
#[pyo3(signature = (spec = None, **keywords))]
fn generate(
    py: Python<'_>,
    spec: Option<&str>,
    keywords: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyInstance> {
    let text = match (spec, keywords.filter(|k| !k.is_empty())) {
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "generate: give a spec string or keywords, not both",
            ));
        }
        (Some(s), None) => s.to_string(),
        (None, None) => {
            return Err(PyValueError::new_err(
                "generate: give a spec string (\"discs:n=20\") or keywords (family=\"discs\", n=20)",
            ));
        }
        (None, Some(kw)) => {
            let family = kw
                .get_item("family")?
                .ok_or_else(|| PyValueError::new_err("generate: the keyword family=... is required"))?;
            let mut text: String = family
                .extract()
                .map_err(|_| PyValueError::new_err("generate: family must be a string"))?;
            for (k, v) in kw.iter() {
                let k: String = k.extract()?;
                if k == "family" || v.is_none() {
                    continue;
                }
                text.push_str(&format!(":{k}={}", spec_value(&k, &v)?));
            }
            text
        }
    };
    let spec: trlb::generate::GeneratorSpec = text.parse().map_err(bad_input)?;
    match interruptible(py, &CancelToken::new(), move || trlb::generate::generate(&spec))? {
        Ok(inst) => Ok(PyInstance::new(inst)),
        Err(e @ trlb::generate::GenerateError::Invalid { .. }) => Err(PyRuntimeError::new_err(e.to_string())),
        Err(e) => Err(bad_input(e)),
    }
}

/// SVG picture (the CLI's `trlb render` conventions): without a plan, the instance (start
/// footprints filled, goals dashed in the same colour, ids; `arrows` adds the dependency
/// edges); with a plan and `step=k`, the arrangement after k actions (0 = start); with a plan
/// and no step, a grid of the plan's steps (at most 36 panels). `width` in pixels (default
/// 800, or 300 a panel). The plan is drawn as given, valid or not.
#[pyfunction]
#[pyo3(signature = (instance, plan = None, step = None, *, width = None, arrows = false))]
fn render_svg(
    instance: &PyInstance,
    plan: Option<&Bound<'_, PyAny>>,
    step: Option<&Bound<'_, PyAny>>,
    width: Option<u32>,
    arrows: bool,
) -> PyResult<String> {
    let inst = &instance.inner;
    let step = step.filter(|s| !s.is_none());
    if let Some(w) = width
        && !(64..=8192).contains(&w)
    {
        return Err(PyValueError::new_err(format!(
            "width must be between 64 and 8192 pixels, got {w}"
        )));
    }
    let labels = trlb_render::Labels::Text;
    let Some(plan) = plan.filter(|p| !p.is_none()) else {
        if step.is_some() {
            return Err(PyValueError::new_err("step needs a plan"));
        }
        let edges = if arrows {
            // The budget only bounds the lower bound, which is not drawn.
            trlb::inspect(inst, &Budget::with_time_limit(Duration::from_millis(200))).edges
        } else {
            Vec::new()
        };
        let width = width.unwrap_or(trlb_render::DEFAULT_WIDTH);
        return Ok(trlb_render::instance_svg(inst, &edges, width, labels));
    };
    if arrows {
        return Err(PyValueError::new_err(
            "arrows applies to pictures of the instance alone",
        ));
    }
    let actions = actions::actions_from(inst, plan)?;
    let n = actions.len();
    let out_of_range = |k: &dyn std::fmt::Display| {
        PyValueError::new_err(format!(
            "step {k} is out of range: the plan has {n} actions, so step is 0..={n}"
        ))
    };
    let step = match step {
        // A negative or huge int is out of range like any step beyond the plan.
        Some(k) if k.is_instance_of::<pyo3::types::PyInt>() && k.extract::<usize>().is_err() => {
            return Err(out_of_range(&k.str()?));
        }
        Some(k) => Some(non_negative(k, "step")? as usize),
        None => None,
    };
    match step {
        Some(k) if k > n => Err(out_of_range(&k)),
        Some(k) => Ok(trlb_render::snapshot_svg(
            inst,
            &actions,
            k,
            width.unwrap_or(trlb_render::DEFAULT_WIDTH),
            labels,
        )),
        None => Ok(grid(inst, &actions, width)),
    }
}

/// The plan's gripper trajectory as `trlb-trajectory/1` JSON text (`trlb export
/// --trajectory`): per action the waypoints approach, descend, grasp, lift, transfer,
/// descend, release, retreat, in metres (`unit_m` metres per instance unit), timed by the
/// instance's robot model (the last time is the plan's execution time). `plan` as `check`
/// takes it; an invalid plan raises `InvalidPlanError`, a bad unit ValueError, and so does an
/// instance with neither a unit nor a robot speed (no invented times, as `trlb export`).
/// `check=False` skips the validator: the motion of a plan that may collide, for testing what
/// a simulation catches (`trlb.mujoco.execute(..., check=False)`).
#[pyfunction]
#[pyo3(signature = (instance, plan, unit_m = 1.0, *, check = true))]
fn trajectory(instance: &PyInstance, plan: &Bound<'_, PyAny>, unit_m: f64, check: bool) -> PyResult<String> {
    let inst = &instance.inner;
    if !inst.execution_time_known() {
        return Err(PyValueError::new_err(
            "trajectory needs the robot's speed to time the motion, and the instance has neither a unit nor a speed: give it a unit (Instance.with_unit) or a robot speed",
        ));
    }
    let actions = actions::actions_from(inst, plan)?;
    if check {
        trlb::validate(inst, &actions)
            .map_err(|v| InvalidPlanError::new_err(format!("invalid plan: {v}")))?;
    }
    let tr = trlb::motion::trajectory(inst, &actions, unit_m).map_err(bad_input)?;
    Ok(trlb_io::trajectory_to_json(inst, &tr, None, None))
}

/// The instance's MuJoCo scene as MJCF text (`trlb export --mjcf`): the table, every object
/// a free body `object_<id>` at its start, a mocap body `gripper`, one inactive weld
/// `grasp_<id>` per object; lengths in metres (`unit_m` metres per instance unit).
#[pyfunction]
#[pyo3(signature = (instance, unit_m = 1.0))]
fn mjcf(instance: &PyInstance, unit_m: f64) -> PyResult<String> {
    trlb_io::scene_to_mjcf(&instance.inner, unit_m).map_err(bad_input)
}

/// Fast tabletop rearrangement planning with lazy buffers (TRLB, ICRA 2022), in Rust.
#[pymodule]
fn _trlb(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyInstance>()?;
    m.add_class::<PySolveResult>()?;
    m.add("InvalidPlanError", m.py().get_type::<InvalidPlanError>())?;
    m.add("DEFAULT_PLANNER", trlb::DEFAULT_PLANNER)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(inspect, m)?)?;
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add_function(wrap_pyfunction!(render_svg, m)?)?;
    m.add_function(wrap_pyfunction!(trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(mjcf, m)?)?;
    m.add_function(wrap_pyfunction!(_check_time_limit, m)?)?;
    sweep::register(m)?;
    Ok(())
}
