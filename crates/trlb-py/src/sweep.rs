//! What the Python runner (`trlb.sweep`) needs of `trlb bench`, from `trlb_io::sweep`: the
//! same sets, seeds, runs, keys, shards, output-file rules, records and summary, so a sweep
//! through Ray writes the lines `trlb bench` writes. No planning here: each run is the
//! extension's `solve`, called by the Python task.

use std::sync::Arc;
use std::time::Duration;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trlb::PlannerConfig;
use trlb_io::bench::Record;
use trlb_io::sweep::{self, BenchInstance, RunResult, Shard, SweepError};

use crate::bad_input;
use crate::instance::PyInstance;
use crate::result::PySolveResult;

fn sweep_error(e: SweepError) -> PyErr {
    match e {
        // A generated instance the library rejects is a bug, as `generate` says.
        SweepError::Generate(g @ trlb::generate::GenerateError::Invalid { .. }) => {
            PyRuntimeError::new_err(g.to_string())
        }
        e => bad_input(e),
    }
}

/// The arguments of `_bench_instance`: instance JSON, label, set, class, hash.
type PickledBenchInstance = (String, String, String, String, String);

/// One instance of a sweep with what `trlb bench` records of it (label, set, class, content
/// hash). Pickles as its `trlb-instance/1` text, so a Ray worker receives it.
#[pyclass(frozen, module = "trlb", name = "BenchInstance")]
pub struct PyBenchInstance {
    inner: Arc<BenchInstance>,
}

#[pymethods]
impl PyBenchInstance {
    /// The label recorded as `instance`: the instance's name, or the argument it came from.
    #[getter]
    fn label(&self) -> &str {
        &self.inner.label
    }

    /// The set argument it came from.
    #[getter]
    fn set(&self) -> &str {
        &self.inner.set
    }

    /// The shape class recorded as `class`.
    #[getter]
    fn class_name(&self) -> &str {
        &self.inner.class
    }

    /// The content hash recorded as `instance_hash` (the run key's first field).
    #[getter]
    fn hash(&self) -> &str {
        &self.inner.hash
    }

    /// The files it was read from (empty for generated instances).
    #[getter]
    fn files(&self) -> Vec<String> {
        self.inner.files.iter().map(|f| f.display().to_string()).collect()
    }

    /// The instance.
    #[getter]
    fn instance(&self) -> PyInstance {
        PyInstance {
            inner: Arc::clone(&self.inner.instance),
        }
    }

    /// The JSON line `trlb bench` writes for this run: `result` a `SolveResult` of
    /// `solve(self.instance, planner, seed, time_limit)`, or None with `error` (the
    /// RuntimeError's message) and `time_s` when the planner failed. `host` is this
    /// machine's ([`host_name`]).
    #[pyo3(signature = (planner, seed, time_limit, result = None, *, error = None, time_s = 0.0))]
    fn record(
        &self,
        planner: &str,
        seed: u64,
        time_limit: f64,
        result: Option<&PySolveResult>,
        error: Option<String>,
        time_s: f64,
    ) -> PyResult<String> {
        let limit = Duration::try_from_secs_f64(time_limit)
            .map_err(|_| PyValueError::new_err(format!("time_limit {time_limit} is not a duration")))?;
        let run = match (result, error) {
            (Some(r), None) => RunResult::Planned(&r.outcome),
            (None, Some(error)) => RunResult::Failed { error, time_s },
            _ => {
                return Err(PyValueError::new_err(
                    "record: give a result or an error, not both",
                ));
            }
        };
        let host = sweep::host_name();
        Ok(sweep::record(&self.inner, planner, seed, limit, run, host)
            .map_err(sweep_error)?
            .to_line())
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, PickledBenchInstance)> {
        let b = &self.inner;
        let make = py.import("trlb._trlb")?.getattr("_bench_instance")?;
        Ok((
            make,
            (
                trlb_io::instance_to_json(&b.instance),
                b.label.clone(),
                b.set.clone(),
                b.class.clone(),
                b.hash.clone(),
            ),
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "BenchInstance(label='{}', hash='{}')",
            self.inner.label, self.inner.hash
        )
    }
}

/// Rebuilds a pickled `BenchInstance` (the hash travels with it: it is the run's key).
#[pyfunction]
fn _bench_instance(
    json: &str,
    label: String,
    set: String,
    class: String,
    hash: String,
) -> PyResult<PyBenchInstance> {
    let instance = trlb_io::instance_from_json(json).map_err(bad_input)?;
    Ok(PyBenchInstance {
        inner: Arc::new(BenchInstance {
            label,
            set,
            class,
            hash,
            files: Vec::new(),
            instance: Arc::new(instance),
        }),
    })
}

/// A sweep's instances and planners, expanded from `trlb bench`'s arguments.
#[pyclass(frozen, module = "trlb", name = "Sweep")]
pub struct PySweep {
    instances: Vec<Arc<BenchInstance>>,
    planners: Vec<String>,
    seeds: Vec<u64>,
    skipped: Vec<(String, String)>,
}

#[pymethods]
impl PySweep {
    /// Expands `sets` (folders, instance files, START.json+GOAL.json, generator specs) as
    /// `trlb bench` does, with `instances` per folder or spec, `planners` (names in the
    /// paper's notation; default the default planner) and `seeds` (`"0,1,2"`, `"0..5"`).
    /// ValueError for anything `trlb bench` refuses with exit 2.
    #[new]
    #[pyo3(signature = (sets, planners = None, seeds = "0", instances = None, shapes = None))]
    fn new(
        py: Python<'_>,
        sets: Vec<String>,
        planners: Option<Vec<String>>,
        seeds: &str,
        instances: Option<usize>,
        shapes: Option<std::path::PathBuf>,
    ) -> PyResult<PySweep> {
        let planners = planners.unwrap_or_else(|| vec![trlb::DEFAULT_PLANNER.to_string()]);
        let names = planners
            .iter()
            .map(|p| p.parse::<PlannerConfig>().map(|c| c.name()).map_err(bad_input))
            .collect::<PyResult<Vec<String>>>()?;
        let seeds = sweep::parse_seeds(seeds).map_err(|e| PyValueError::new_err(format!("seeds: {e}")))?;
        let loaded = py
            .detach(|| sweep::load_sets(&sets, instances, shapes.as_deref()))
            .map_err(sweep_error)?;
        if loaded.instances.is_empty() {
            return Err(PyValueError::new_err("the sets hold no usable instance"));
        }
        Ok(PySweep {
            instances: loaded.instances.into_iter().map(Arc::new).collect(),
            planners: names,
            seeds,
            skipped: loaded.skipped,
        })
    }

    /// The instances, in sweep order.
    #[getter]
    fn instances(&self) -> Vec<PyBenchInstance> {
        self.instances
            .iter()
            .map(|i| PyBenchInstance { inner: Arc::clone(i) })
            .collect()
    }

    /// The planner names as recorded.
    #[getter]
    fn planners(&self) -> Vec<String> {
        self.planners.clone()
    }

    /// `(file, reason)` of files of folders that could not be loaded (skipped).
    #[getter]
    fn skipped(&self) -> Vec<(String, String)> {
        self.skipped.clone()
    }

    /// The runs still to do: those of share `shard` (`"I/N"`, default all) whose key is not
    /// among the records `existing` (JSON lines). A dict: `todo` (a list of `(instance index,
    /// planner, seed)`), `total` (distinct runs of the whole sweep), `already`, `repeated`,
    /// `elsewhere` (in other shards).
    #[pyo3(signature = (shard = None, existing = Vec::new()))]
    fn runs<'py>(
        &self,
        py: Python<'py>,
        shard: Option<&str>,
        existing: Vec<String>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let shard: Option<Shard> = shard
            .map(str::parse)
            .transpose()
            .map_err(|e| PyValueError::new_err(format!("shard: {e}")))?;
        let records: Vec<Record> = existing.iter().filter_map(|l| Record::from_line(l)).collect();
        let instances = self.instances.iter().map(|i| &**i);
        let runs = sweep::runs(instances, &self.planners, &self.seeds, shard, &records);
        let todo: Vec<(usize, String, u64)> = runs
            .todo
            .iter()
            .map(|r| (r.instance, self.planners[r.planner].clone(), r.seed))
            .collect();
        let d = PyDict::new(py);
        d.set_item("todo", todo)?;
        d.set_item("total", runs.total)?;
        d.set_item("already", runs.already)?;
        d.set_item("repeated", runs.repeated)?;
        d.set_item("elsewhere", runs.elsewhere)?;
        Ok(d)
    }
}

/// Reads a sweep's output as `trlb bench` does before appending: ValueError when it may not
/// be continued (a line that is not a record unless `overwrite`; runs there unless `resume`
/// or `overwrite`; not a regular file). A dict: `lines` (the records kept, each key once, as
/// JSON lines; none with `overwrite`), `torn_tail`, `duplicates`, `needs_cleaning` (the file
/// must be rewritten with `lines` before appending).
#[pyfunction]
#[pyo3(signature = (path, resume = false, overwrite = false))]
fn read_bench_output<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    resume: bool,
    overwrite: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let shown = path.display().to_string();
    let c = trlb_io::bench::read_file(&path).map_err(PyValueError::new_err)?;
    if let Some(why) = c.refusal(&shown, resume, overwrite) {
        return Err(PyValueError::new_err(why));
    }
    let lines: Vec<String> = if overwrite {
        Vec::new()
    } else {
        c.records.iter().map(Record::to_line).collect()
    };
    let d = PyDict::new(py);
    d.set_item("lines", lines)?;
    d.set_item("torn_tail", c.torn_tail)?;
    d.set_item("duplicates", c.duplicates)?;
    d.set_item("needs_cleaning", overwrite || c.needs_cleaning())?;
    Ok(d)
}

/// The summary table `trlb bench` prints (Markdown, one row a cell) of records given as
/// JSON lines; lines that are not records are ignored.
#[pyfunction]
fn bench_summary(lines: Vec<String>) -> String {
    let records: Vec<Record> = lines.iter().filter_map(|l| Record::from_line(l)).collect();
    trlb_io::summary::table(&trlb_io::summary::summarise(&records))
}

/// This machine's name as records give it (`host`), or None.
#[pyfunction]
fn host_name() -> Option<String> {
    sweep::host_name()
}

/// Adds the sweep's classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBenchInstance>()?;
    m.add_class::<PySweep>()?;
    m.add_function(wrap_pyfunction!(_bench_instance, m)?)?;
    m.add_function(wrap_pyfunction!(read_bench_output, m)?)?;
    m.add_function(wrap_pyfunction!(bench_summary, m)?)?;
    m.add_function(wrap_pyfunction!(host_name, m)?)?;
    m.add("MAX_TIME_LIMIT_S", trlb_io::limit::MAX_TIME_LIMIT_S)?;
    Ok(())
}
