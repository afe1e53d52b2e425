//! `trlb.SolveResult`: the outcome of `trlb.solve`.

use std::sync::Arc;

use numpy::{PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trlb::{ActionKind, Outcome};
use trlb_io::RunStats;

use crate::instance::PyInstance;
use crate::render_default;

/// The outcome of `trlb.solve`: a status and, when solved, a plan that has passed the
/// independent validator.
#[pyclass(frozen, module = "trlb", name = "SolveResult")]
pub struct PySolveResult {
    /// The instance planned for.
    pub instance: Arc<trlb::Instance>,
    /// The library's outcome.
    pub outcome: Outcome,
}

/// The statistics as a dict: [`trlb_io::RunStats`] of the outcome (without a plan, the
/// plan's figures are `None`), the keys of plan files' `stats` plus `peak_rss_bytes` (the
/// process's peak resident set size when the run ended, or `None`; not in plan files), in
/// that order. Made by Python's `json.loads` of the serde text, so the keys and values are
/// those of the files and bench records, mapped once.
pub fn stats_dict<'py>(py: Python<'py>, outcome: &Outcome) -> PyResult<Bound<'py, PyDict>> {
    let text = RunStats::from(outcome).to_json();
    let value = py.import("json")?.call_method1("loads", (text,))?;
    Ok(value.cast_into::<PyDict>()?)
}

impl PySolveResult {
    fn actions_slice(&self) -> &[trlb::Action] {
        self.outcome.plan.as_ref().map_or(&[], |p| &p.actions[..])
    }
}

#[pymethods]
impl PySolveResult {
    /// `"solved"`, `"time_limit"`, `"expansion_limit"`, `"node_limit"`, `"check_limit"`,
    /// `"state_limit"`, `"cancelled"`, `"attempts_exhausted"` or `"no_plan_at_resolution"`.
    #[getter]
    fn status(&self) -> &'static str {
        self.outcome.status.as_str()
    }

    /// True when a plan was found.
    #[getter]
    fn solved(&self) -> bool {
        self.outcome.plan.is_some()
    }

    /// The status in a sentence.
    #[getter]
    fn message(&self) -> String {
        self.outcome.status.describe().to_string()
    }

    /// The plan's actions as `(object id, x, y, theta, kind)` tuples, kind `"goal"`,
    /// `"buffer"` or `"handover"` (a direct transfer between two arms); empty when not solved.
    #[getter]
    fn actions(&self) -> Vec<(u64, f64, f64, f64, &'static str)> {
        self.actions_slice()
            .iter()
            .map(|a| {
                (
                    self.instance.objects()[a.object].id,
                    a.to.x,
                    a.to.y,
                    a.to.theta,
                    a.kind.as_str(),
                )
            })
            .collect()
    }

    /// The actions as a `(k, 5)` float64 array: columns object id, x, y, theta, and 1.0 for
    /// a buffer placement (0.0 for a goal placement, 2.0 for a direct transfer). A new array
    /// each call.
    #[getter]
    fn actions_array<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let acts = self.actions_slice();
        let flat: Vec<f64> = acts
            .iter()
            .flat_map(|a| {
                [
                    self.instance.objects()[a.object].id as f64,
                    a.to.x,
                    a.to.y,
                    a.to.theta,
                    match a.kind {
                        ActionKind::Goal => 0.0,
                        ActionKind::Buffer => 1.0,
                        ActionKind::Handover => 2.0,
                    },
                ]
            })
            .collect();
        numpy::PyArray1::from_vec(py, flat).reshape([acts.len(), 5])
    }

    /// What planning measured: planner, seed, time_s, actions, buffers, collision_checks,
    /// lower_bound, lower_bound_exact, running_buffer, tree_nodes, expansions, components,
    /// components_exact, and
    /// peak_rss_bytes: the peak resident set size of the whole Python process when the run
    /// ended (an upper bound for the run; None where the platform does not report it).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        stats_dict(py, &self.outcome)
    }

    /// The plan's schedule over the robot's arms (issue 30): `None` without one (a single
    /// arm, or no plan), else one dict per action, aligned with `actions`: `arm` (index in
    /// the robot's arm list), `start` and `end` (seconds), `handoff` (true on the first half
    /// of a handoff), `retreat` (true when the arm returns home after the action) — the
    /// per-action fields of the plan file.
    #[getter]
    fn schedule<'py>(&self, py: Python<'py>) -> PyResult<Option<Vec<Bound<'py, PyDict>>>> {
        let Some(schedule) = self.outcome.plan.as_ref().and_then(|p| p.schedule.as_ref()) else {
            return Ok(None);
        };
        schedule
            .timing
            .iter()
            .map(|t| {
                let d = PyDict::new(py);
                d.set_item("arm", t.arm)?;
                d.set_item("start", t.start)?;
                d.set_item("end", t.end)?;
                d.set_item("handoff", t.handoff)?;
                d.set_item("retreat", t.retreat)?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()
            .map(Some)
    }

    /// When the last arm is back home under the schedule, seconds; `None` without a schedule.
    #[getter]
    fn makespan(&self) -> Option<f64> {
        self.outcome
            .plan
            .as_ref()
            .and_then(|p| p.schedule.as_ref())
            .map(|s| s.makespan)
    }

    /// The instance planned for.
    #[getter]
    fn instance(&self) -> PyInstance {
        PyInstance {
            inner: Arc::clone(&self.instance),
        }
    }

    /// The plan as `trlb-plan/1` JSON (the CLI's `solve -o` format). Raises ValueError when
    /// there is no plan.
    fn to_json(&self) -> PyResult<String> {
        match &self.outcome.plan {
            Some(p) => Ok(trlb_io::plan_to_json(&self.instance, p, self.instance.name())),
            None => Err(PyValueError::new_err(format!(
                "no plan: {}",
                self.outcome.status.describe()
            ))),
        }
    }

    /// Number of actions (0 when not solved).
    fn __len__(&self) -> usize {
        self.actions_slice().len()
    }

    fn __repr__(&self) -> String {
        let s = &self.outcome.stats;
        format!(
            "SolveResult(status='{}', actions={}, buffers={}, planner='{}', seed={}, time_s={:.3})",
            self.outcome.status.as_str(),
            s.actions,
            s.buffers,
            s.planner,
            s.seed,
            s.time_s
        )
    }

    /// SVG for Jupyter: a grid of the plan's steps (the instance alone when not solved).
    fn _repr_svg_(&self) -> String {
        render_default(&self.instance, self.outcome.plan.as_ref().map(|p| &p.actions[..]))
    }
}
