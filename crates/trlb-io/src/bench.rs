//! `trlb bench` records: one JSON object a line per run (instance x planner x seed), the run's
//! key fields and its [`RunStats`] flattened. Keys are written sorted; lines written before a
//! field was recorded still read (missing fields default as documented on [`Record`]).

use serde::{Deserialize, Serialize};
use trlb::Status;

use crate::stats::RunStats;

/// How a run ended: the planner's [`Status`], or an internal error (a planner bug, see
/// [`Record::error`]). Written as [`Status::as_str`] or `error`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunStatus {
    /// The planner returned this status.
    Planned(Status),
    /// The planner failed with an internal error.
    Error,
}

impl RunStatus {
    /// The name in records: [`Status::as_str`], or `error`.
    pub fn as_str(&self) -> &'static str {
        match self {
            RunStatus::Planned(s) => s.as_str(),
            RunStatus::Error => "error",
        }
    }
}

impl std::str::FromStr for RunStatus {
    type Err = trlb::UnknownStatus;

    fn from_str(s: &str) -> Result<RunStatus, Self::Err> {
        match s {
            "error" => Ok(RunStatus::Error),
            _ => s.parse().map(RunStatus::Planned),
        }
    }
}

impl Serialize for RunStatus {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for RunStatus {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<RunStatus, D::Error> {
        String::deserialize(d)?.parse().map_err(serde::de::Error::custom)
    }
}

/// The measurements of one run (instance x planner x seed): the run's key fields and the
/// planner's [`RunStats`], flattened into one JSON object a line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The instance's label: its name, or the argument it was loaded from.
    pub instance: String,
    /// What identifies the instance: a hash of its content (`trlb bench` writes 16 hex digits
    /// of FNV-1a over its `trlb-instance/1` text); `None` in lines written before it was
    /// recorded, which are keyed by `instance`.
    #[serde(default)]
    pub instance_hash: Option<String>,
    /// The set argument the instance came from.
    #[serde(default)]
    pub set: String,
    /// Objects.
    pub n: usize,
    /// Density of the instance.
    pub density: f64,
    /// Shape class.
    #[serde(default)]
    pub class: String,
    /// How the run ended.
    pub status: RunStatus,
    /// Per-run limit, seconds.
    #[serde(default = "nan", deserialize_with = "crate::stats::f64_or_nan")]
    pub time_limit_s: f64,
    /// What the planner measured (`planner`, `seed`, `time_s`, ...). `actions`, `buffers`
    /// and `running_buffer` are set for solved runs only. `peak_rss_bytes` is the peak of the
    /// whole `trlb bench` process when the run ended: with several `--jobs` an upper bound
    /// for the run, since other runs shared the process.
    #[serde(flatten)]
    pub stats: RunStats,
    /// The internal error, when status is `error`.
    #[serde(default)]
    pub error: Option<String>,
    /// The machine the run ran on (`trlb bench`: this host; the Python runner: the Ray
    /// worker's host). Not part of the key: the same run gives the same plan anywhere.
    /// Absent in lines written before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub host: Option<String>,
    /// The run stopped at its first plan (`trlb bench --first-plan`): its figures are the
    /// first plan's. Absent (false) otherwise; a sweep refuses to mix both kinds in one file.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub first_plan: bool,
}

fn nan() -> f64 {
    f64::NAN
}

/// A line as written: the record and two fields derived from it, for readers of the file.
#[derive(Serialize)]
struct Line<'a> {
    #[serde(flatten)]
    record: &'a Record,
    solved: bool,
    actions_per_object: Option<f64>,
}

impl Record {
    /// True when the run found a plan.
    pub fn solved(&self) -> bool {
        self.status == RunStatus::Planned(Status::Solved)
    }

    /// Actions divided by the number of objects (solved runs only).
    pub fn actions_per_object(&self) -> Option<f64> {
        self.stats.plan.actions.map(|a| a as f64 / self.n as f64)
    }

    /// The resume key: (content hash, or the label in old lines; planner; seed).
    pub fn key(&self) -> (String, String, u64) {
        let id = self.instance_hash.as_ref().unwrap_or(&self.instance);
        (id.clone(), self.stats.plan.planner.clone(), self.stats.plan.seed)
    }

    /// The JSON line (no newline), keys sorted (they always were).
    pub fn to_line(&self) -> String {
        let line = Line {
            record: self,
            solved: self.solved(),
            actions_per_object: self.actions_per_object(),
        };
        // Through a `Value`: its object sorts the keys.
        let v = serde_json::to_value(&line).expect("records serialise");
        serde_json::to_string(&v).expect("JSON values serialise")
    }

    /// Parses a line written by [`Record::to_line`]; `None` when it is not one.
    pub fn from_line(line: &str) -> Option<Record> {
        serde_json::from_str(line).ok()
    }
}

/// What a JSON-lines file of records holds.
#[derive(Debug, Default)]
pub struct Contents {
    /// The complete records, in file order, each key once (the first line of a key wins).
    pub records: Vec<Record>,
    /// The file ends without a newline in a line that is not a whole record: the line being
    /// written when the sweep was killed (dropped).
    pub torn_tail: bool,
    /// The file ends with a whole record but no newline (kept; the file is rewritten with
    /// the newline before anything is appended).
    pub unterminated_tail: bool,
    /// 1-based numbers of complete lines that are not records (a foreign or damaged file).
    pub bad_lines: Vec<usize>,
    /// Lines dropped because their key was already recorded above them.
    pub duplicates: usize,
}

impl Contents {
    /// True when rewriting the file with `records` would change it.
    pub fn needs_cleaning(&self) -> bool {
        self.torn_tail || self.unterminated_tail || !self.bad_lines.is_empty() || self.duplicates > 0
    }

    /// Why a sweep may not append to the file `file` holding these contents, if it may not:
    /// a line that is not a record (unless `overwrite`), or runs already there (unless
    /// `resume` or `overwrite`). The same rule for `trlb bench` and the Python runner.
    pub fn refusal(&self, file: &str, resume: bool, overwrite: bool) -> Option<String> {
        if overwrite {
            return None;
        }
        if let Some(&line) = self.bad_lines.first() {
            return Some(format!(
                "{file}: line {line} is not a trlb bench record ({} such lines): not a sweep's output? pass --overwrite to start afresh",
                self.bad_lines.len()
            ));
        }
        (!self.records.is_empty() && !resume).then(|| {
            format!(
                "{file} already holds {} runs: pass --resume to continue the sweep or --overwrite to start afresh",
                self.records.len()
            )
        })
    }
}

/// Splits the bytes of a JSON-lines file into records. Works on bytes: a line torn inside a
/// multi-byte character (or any non-UTF-8 line) is dropped, never an error for the whole file.
pub fn parse_records(bytes: &[u8]) -> Contents {
    let mut c = Contents::default();
    let lines: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
    // The piece after the last newline (empty when the file ends with one).
    let open = lines.len() - 1;
    let mut keys = std::collections::HashSet::new();
    for (k, line) in lines.into_iter().enumerate() {
        let record = std::str::from_utf8(line).ok().and_then(Record::from_line);
        match record {
            // A last line without its newline is kept when it is a whole record: a record is
            // one JSON object, and no proper prefix of one parses.
            Some(r) => {
                c.unterminated_tail |= k == open;
                if keys.insert(r.key()) {
                    c.records.push(r);
                } else {
                    c.duplicates += 1;
                }
            }
            None if k == open => c.torn_tail = !line.is_empty(),
            None if line.trim_ascii().is_empty() => {}
            None => c.bad_lines.push(k + 1),
        }
    }
    c
}

/// Reads a sweep's JSON-lines file (a missing file holds nothing); the error is the message
/// naming the file. A sweep appending to it at the same time is no obstacle: its line in
/// progress is a torn tail. Refuses what is not a regular file: appending to a FIFO or a
/// device cannot be resumed, and reading one may never end.
pub fn read_file(path: &std::path::Path) -> Result<Contents, String> {
    if let Ok(m) = std::fs::metadata(path)
        && !m.is_file()
    {
        return Err(format!(
            "{}: the output of bench must be a regular file (it is read back to resume)",
            path.display()
        ));
    }
    match std::fs::read(path) {
        Ok(bytes) => Ok(parse_records(&bytes)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Contents::default()),
        Err(e) => Err(format!("{}: cannot read: {e}", path.display())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(instance: &str, seed: u64) -> Record {
        Record {
            instance: instance.into(),
            instance_hash: Some(format!("hash of {instance}")),
            set: "s".into(),
            n: 5,
            density: 0.5,
            class: "discs".into(),
            status: RunStatus::Planned(Status::Solved),
            time_limit_s: 1.0,
            stats: RunStats {
                plan: crate::PlanStats {
                    planner: "RBM-SP-BST".into(),
                    seed,
                    time_s: 0.25,
                    actions: Some(7),
                    buffers: Some(1),
                    collision_checks: 99,
                    lower_bound: 6,
                    lower_bound_exact: true,
                    running_buffer: Some(1),
                    tree_nodes: 3,
                    expansions: 2,
                    components: 1,
                    components_exact: 1,
                    gap: Some(1.0 / 6.0),
                    proven_optimal: false,
                    optimal_among_candidates: false,
                    candidate_level: None,
                    candidate_lower_bound: None,
                    travel: Some(40.0),
                    execution_time_s: Some(94.0),
                    weighted_actions: Some(7.0),
                    improvements: Vec::new(),
                    makespan_s: None,
                    handoffs: 0,
                    scheduler: None,
                    naive_makespan_s: None,
                    naive_parallel_makespan_s: None,
                },
                peak_rss_bytes: Some(12 << 20),
            },
            error: None,
            host: Some("lab-3".into()),
            first_plan: false,
        }
    }

    /// A line as the string-keyed writer before the serde type wrote it (keys sorted).
    const OLD_LINE: &str = r#"{"actions":5,"actions_per_object":1.25,"buffers":1,"class":"discs","collision_checks":31,"density":0.3,"error":null,"expansions":1,"instance":"gen:discs:n=4:density=0.3:seed=0","instance_hash":"47cbdcc2c65ef68c","lower_bound":5,"lower_bound_exact":true,"n":4,"peak_rss_bytes":11251712,"planner":"RBM-SP-BST","running_buffer":1,"seed":0,"set":"discs:n=4:density=0.3","solved":true,"status":"solved","time_limit_s":0.5,"time_s":0.00036739,"tree_nodes":2}"#;

    #[test]
    fn lines_keep_the_old_writers_text() {
        let r = Record::from_line(OLD_LINE).expect("an old line is a record");
        // Written again it keeps every key and value, and gains the keys recorded since
        // (components, the certificate of `auto`, the execution figures) with their defaults.
        let mut again: serde_json::Value = serde_json::from_str(&r.to_line()).unwrap();
        let gained = again.as_object_mut().unwrap();
        assert_eq!(gained.remove("components"), Some(serde_json::json!(0)));
        assert_eq!(gained.remove("components_exact"), Some(serde_json::json!(0)));
        assert_eq!(gained.remove("gap"), Some(serde_json::Value::Null));
        assert_eq!(
            gained.remove("proven_optimal"),
            Some(serde_json::Value::Bool(false))
        );
        assert_eq!(gained.remove("improvements"), Some(serde_json::json!([])));
        for k in ["travel", "execution_time_s", "weighted_actions"] {
            assert_eq!(gained.remove(k), Some(serde_json::Value::Null), "{k}");
        }
        assert_eq!(serde_json::to_string(&again).unwrap(), OLD_LINE);
        let mut failed = r.clone();
        failed.status = RunStatus::Error;
        failed.stats.plan.actions = None;
        failed.error = Some("boom".into());
        let v: serde_json::Value = serde_json::from_str(&failed.to_line()).unwrap();
        assert_eq!(v["status"], "error");
        assert_eq!(v["solved"], false);
        assert!(v["actions"].is_null() && v["actions_per_object"].is_null());
        assert_eq!(Record::from_line(&failed.to_line()), Some(failed));
    }

    #[test]
    fn statuses_are_read_by_name_and_unknown_ones_are_not_records() {
        let names = [
            "solved",
            "time_limit",
            "expansion_limit",
            "node_limit",
            "check_limit",
            "state_limit",
            "cancelled",
            "attempts_exhausted",
            "no_plan_at_resolution",
        ];
        for st in names.map(|n| n.parse::<Status>().unwrap()) {
            let mut r = record("a", 0);
            r.status = RunStatus::Planned(st);
            assert_eq!(Record::from_line(&r.to_line()).unwrap().status, r.status);
            assert_eq!(r.solved(), st == Status::Solved);
        }
        let bad = OLD_LINE.replace("\"status\":\"solved\"", "\"status\":\"exploded\"");
        assert_eq!(Record::from_line(&bad), None);
    }

    #[test]
    fn lines_round_trip_and_old_lines_lack_the_memory() {
        let r = record("caf\u{e9}", 1);
        assert_eq!(Record::from_line(&r.to_line()), Some(r.clone()));
        let mut v: serde_json::Value = serde_json::from_str(&r.to_line()).unwrap();
        v.as_object_mut().unwrap().remove("peak_rss_bytes");
        v.as_object_mut().unwrap().remove("instance_hash");
        let old = Record::from_line(&v.to_string()).unwrap();
        assert_eq!(old.stats.peak_rss_bytes, None);
        assert_eq!(
            old.key(),
            ("caf\u{e9}".to_string(), r.stats.plan.planner.clone(), 1)
        );
        assert_ne!(old.key(), r.key(), "new lines are keyed by the hash");
    }

    #[test]
    fn a_whole_last_record_without_its_newline_is_kept_and_a_torn_one_dropped() {
        let (a, b) = (record("a", 0).to_line(), record("b", 1).to_line());
        // Before, `b` was dropped as incomplete although it is a whole record.
        let c = parse_records(format!("{a}\n{b}").as_bytes());
        assert_eq!(c.records.len(), 2);
        assert!(c.unterminated_tail && !c.torn_tail && c.needs_cleaning());
        assert!(c.bad_lines.is_empty());
        // Every proper prefix of `b` is torn (dropped), never a record or a bad line.
        for cut in 1..b.len() {
            let c = parse_records(format!("{a}\n{}", &b[..cut]).as_bytes());
            assert_eq!(c.records.len(), 1, "cut at {cut}");
            assert!(
                c.torn_tail && !c.unterminated_tail && c.bad_lines.is_empty(),
                "cut at {cut}"
            );
        }
        let c = parse_records(format!("{a}\n{b}\n").as_bytes());
        assert!(c.records.len() == 2 && !c.needs_cleaning());
    }
}
