//! One JSON line per run: writing, reading back, and resuming (the guarantees are in the
//! module docs of `bench`).

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::Path;

pub use trlb_io::bench::{Contents, Record, RunStatus};

use crate::{Failure, bad_input};

/// Reads a JSON-lines file ([`trlb_io::bench::read_file`]); exit 2 when it cannot be read.
pub fn read_records(path: &Path) -> Result<Contents, Failure> {
    trlb_io::bench::read_file(path).map_err(bad_input)
}

/// Replaces `path` with exactly `records`, atomically ([`crate::write`]: a temporary file
/// beside it is written, synced and renamed over it), so a kill at any moment leaves the old
/// file or the new one. Used to drop a torn last line and repeated keys before appending.
pub fn rewrite(path: &Path, records: &[Record]) -> Result<(), Failure> {
    let text: String = records.iter().map(|r| r.to_line() + "\n").collect();
    crate::write(path, &text)
}

/// Appends whole lines to a sweep's output (opened after any [`rewrite`], in append mode).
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

    /// Appends one record as one line with a single `write` of the line and its newline:
    /// killed before it, the file does not have the line; killed during it, the file ends
    /// with a torn line that the next read drops. (In append mode every `write` lands at the
    /// end as one piece, so even two sweeps on one file by mistake do not interleave bytes.)
    pub fn write(&mut self, r: &Record) -> std::io::Result<()> {
        let mut line = r.to_line();
        line.push('\n');
        self.file.write_all(line.as_bytes())
    }

    /// Flushes the file's data to the disk (the end of a sweep).
    pub fn sync(&mut self) -> std::io::Result<()> {
        self.file.sync_data()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use trlb::Status;
    use trlb_io::RunStats;
    use trlb_io::bench::parse_records;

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
                plan: trlb_io::PlanStats {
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
            host: None,
            first_plan: false,
        }
    }

    #[test]
    fn a_torn_tail_bad_lines_and_duplicates_are_reported_and_dropped() {
        let (a, b) = (record("a", 0), record("caf\u{e9}", 0));
        let line = |r: &Record| r.to_line() + "\n";
        let mut bytes = Vec::new();
        bytes.extend(line(&a).as_bytes());
        bytes.extend(b"not a record\n");
        bytes.extend(line(&a).as_bytes());
        bytes.extend(line(&b).as_bytes());
        // Torn inside the two-byte character: the tail is not UTF-8.
        let torn = line(&b);
        let cut = torn.find('\u{e9}').unwrap() + 1;
        bytes.extend(&torn.as_bytes()[..cut]);
        let c = parse_records(&bytes);
        assert_eq!(c.records, [a.clone(), b.clone()]);
        assert!(c.torn_tail && c.needs_cleaning());
        assert_eq!(c.bad_lines, [2]);
        assert_eq!(c.duplicates, 1);

        let clean = parse_records((line(&a) + &line(&b)).as_bytes());
        assert_eq!(clean.records, [a, b]);
        assert!(!clean.needs_cleaning());
        assert!(parse_records(b"").records.is_empty() && !parse_records(b"").needs_cleaning());
    }

    #[test]
    fn rewrite_then_append_gives_whole_lines() {
        let dir = std::env::temp_dir().join(format!("trlb-record-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("runs.jsonl");
        std::fs::write(&path, "{\"torn").unwrap();
        assert!(read_records(&path).unwrap().torn_tail);
        rewrite(&path, &[record("a", 0)]).unwrap();
        let mut w = LineWriter::append(&path).unwrap();
        w.write(&record("b", 0)).unwrap();
        w.sync().unwrap();
        let c = read_records(&path).unwrap();
        let names: Vec<&str> = c.records.iter().map(|r| r.instance.as_str()).collect();
        assert_eq!(names, ["a", "b"]);
        assert!(!c.needs_cleaning());
        let files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(files, ["runs.jsonl"], "no temporary file left");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
