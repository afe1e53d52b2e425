//! One JSON line per run: writing, reading back, and resuming.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::Path;

use serde_json::{Value, json};

use crate::{Failure, bad_input};

/// The measurements of one run (instance x planner x seed).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Instance key (its name or path).
    pub instance: String,
    /// The set argument the instance came from.
    pub set: String,
    /// Objects.
    pub n: usize,
    /// Density of the instance.
    pub density: f64,
    /// Shape class.
    pub class: String,
    /// Planner name.
    pub planner: String,
    /// Planner seed.
    pub seed: u64,
    /// `solved`, `time_limit`, ... or `error` (a planner bug, see `error`).
    pub status: String,
    /// Wall seconds of planning.
    pub time_s: f64,
    /// Per-run limit, seconds.
    pub time_limit_s: f64,
    /// Actions of the plan (solved runs only).
    pub actions: Option<usize>,
    /// Lower bound on actions.
    pub lower_bound: usize,
    /// Whether the lower bound is the exact value of its formula.
    pub lower_bound_exact: bool,
    /// Buffer actions (solved runs only).
    pub buffers: Option<usize>,
    /// Running buffer of the plan (solved runs only).
    pub running_buffer: Option<usize>,
    /// Narrow-phase collision tests.
    pub collision_checks: u64,
    /// Search-tree nodes.
    pub tree_nodes: usize,
    /// Local-planner calls.
    pub expansions: u64,
    /// The internal error, when status is `error`.
    pub error: Option<String>,
}

impl Record {
    /// True when the run found a plan.
    pub fn solved(&self) -> bool {
        self.status == "solved"
    }

    /// Actions divided by the number of objects (solved runs only).
    pub fn actions_per_object(&self) -> Option<f64> {
        self.actions.map(|a| a as f64 / self.n as f64)
    }

    /// The resume key.
    pub fn key(&self) -> (String, String, u64) {
        (self.instance.clone(), self.planner.clone(), self.seed)
    }

    /// The JSON line (no newline).
    pub fn to_line(&self) -> String {
        let v = json!({
            "instance": self.instance,
            "set": self.set,
            "n": self.n,
            "density": self.density,
            "class": self.class,
            "planner": self.planner,
            "seed": self.seed,
            "status": self.status,
            "solved": self.solved(),
            "time_s": self.time_s,
            "time_limit_s": self.time_limit_s,
            "actions": self.actions,
            "actions_per_object": self.actions_per_object(),
            "lower_bound": self.lower_bound,
            "lower_bound_exact": self.lower_bound_exact,
            "buffers": self.buffers,
            "running_buffer": self.running_buffer,
            "collision_checks": self.collision_checks,
            "tree_nodes": self.tree_nodes,
            "expansions": self.expansions,
            "error": self.error,
        });
        serde_json::to_string(&v).expect("JSON values serialise")
    }

    /// Parses a line written by [`Record::to_line`]; `None` when it is not one.
    pub fn from_line(line: &str) -> Option<Record> {
        let v: Value = serde_json::from_str(line).ok()?;
        let s = |k: &str| v.get(k)?.as_str().map(str::to_string);
        let u = |k: &str| v.get(k)?.as_u64();
        let f = |k: &str| v.get(k)?.as_f64();
        Some(Record {
            instance: s("instance")?,
            set: s("set").unwrap_or_default(),
            n: u("n")? as usize,
            density: f("density")?,
            class: s("class").unwrap_or_default(),
            planner: s("planner")?,
            seed: u("seed")?,
            status: s("status")?,
            time_s: f("time_s")?,
            time_limit_s: f("time_limit_s").unwrap_or(f64::NAN),
            actions: u("actions").map(|x| x as usize),
            lower_bound: u("lower_bound").unwrap_or(0) as usize,
            lower_bound_exact: v
                .get("lower_bound_exact")
                .and_then(Value::as_bool)
                .unwrap_or(false),
            buffers: u("buffers").map(|x| x as usize),
            running_buffer: u("running_buffer").map(|x| x as usize),
            collision_checks: u("collision_checks").unwrap_or(0),
            tree_nodes: u("tree_nodes").unwrap_or(0) as usize,
            expansions: u("expansions").unwrap_or(0),
            error: s("error"),
        })
    }
}

/// Reads every complete record of a JSON-lines file (a missing file has none). Returns the
/// records and whether the file held anything else (an interrupted last line, foreign lines).
pub fn read_records(path: &Path) -> Result<(Vec<Record>, bool), Failure> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((Vec::new(), false)),
        Err(e) => return Err(bad_input(format!("{}: cannot read: {e}", path.display()))),
    };
    let mut dirty = !text.is_empty() && !text.ends_with('\n');
    let mut out = Vec::new();
    let complete = if text.ends_with('\n') {
        &text[..]
    } else {
        // The last line was being written when the sweep stopped: drop it.
        text.rfind('\n').map_or("", |i| &text[..=i])
    };
    for line in complete.lines().filter(|l| !l.trim().is_empty()) {
        match Record::from_line(line) {
            Some(r) => out.push(r),
            None => dirty = true,
        }
    }
    Ok((out, dirty))
}

/// Appends whole lines: one `write` of line + newline, then a flush, so an interrupted sweep
/// leaves only complete lines (except possibly the one being written, which resume drops).
pub struct LineWriter {
    file: File,
}

impl LineWriter {
    /// Opens `path` for appending (creating it).
    pub fn append(path: &Path) -> Result<LineWriter, Failure> {
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| bad_input(format!("{}: cannot open for appending: {e}", path.display())))?;
        Ok(LineWriter { file })
    }

    /// Writes one record as one line.
    pub fn write(&mut self, r: &Record) -> std::io::Result<()> {
        let mut line = r.to_line();
        line.push('\n');
        self.file.write_all(line.as_bytes())?;
        self.file.flush()
    }
}

/// Rewrites `path` with exactly `records` (atomic rename), used by resume to drop a torn line.
pub fn rewrite(path: &Path, records: &[Record]) -> Result<(), Failure> {
    let text: String = records.iter().map(|r| r.to_line() + "\n").collect();
    crate::write(path, &text)
}
