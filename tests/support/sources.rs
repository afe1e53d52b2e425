//! Where the end-to-end tests find instances: the project's own corpus (`tests/corpus/`,
//! always there) and the published TRLB and heteTORO benchmark files (optional).
//!
//! Included by the test crates of `trlb-cli` and `trlb-io` with `#[path]`, so both read the
//! same rules:
//! - the published files are looked for in `$TRLB_BENCHMARKS`, else `../shared/benchmarks`
//!   beside the checkout; the folder holds `trlb/` and `hetetoro/`;
//! - when they are missing, a test over them prints one line (`skipped: ...`) and returns,
//!   unless `TRLB_REQUIRE_BENCHMARKS=1` (set by `.ci/run`), under which it fails.
//!
//! Both sources have the layout of the published folders (`trlb/<family>/D=<d>/n=<n>/
//! <k>_<n>_<d>.json`, `hetetoro/instances/...`, `hetetoro/shapes/`), so one test body runs over
//! either. The corpus is made by `tests/corpus/make.py` (specs in `tests/corpus/specs.tsv`).

#![allow(dead_code)] // each test crate uses part of it

use std::io::Write;
use std::path::{Path, PathBuf};

/// The checkout's root.
pub fn checkout() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A folder of instances with the layout of the published benchmark folders.
#[derive(Debug, Clone)]
pub struct Source {
    /// "corpus" or "published", for messages.
    pub name: &'static str,
    /// Holds `trlb/` (and `hetetoro/`).
    pub root: PathBuf,
}

impl Source {
    /// The folder of a TRLB-style cell, e.g. `cell("disks", 0.5, 60)`.
    pub fn cell(&self, family: &str, density: f64, n: usize) -> PathBuf {
        self.root.join(format!("trlb/{family}/D={density}/n={n}"))
    }

    /// `START+GOAL` argument of the pair `(a, b)` of a cell.
    pub fn pair_arg(&self, family: &str, density: f64, n: usize, a: usize, b: usize) -> String {
        let dir = self.cell(family, density, n);
        format!(
            "{}+{}",
            dir.join(format!("{a}_{n}_{density}.json")).display(),
            dir.join(format!("{b}_{n}_{density}.json")).display()
        )
    }

    /// How many arrangement files a cell holds (pairs `(2k, 2k + 1)` exist for `2k + 1 < files`).
    pub fn files_in(&self, family: &str, density: f64, n: usize) -> usize {
        std::fs::read_dir(self.cell(family, density, n))
            .map(|d| d.count())
            .unwrap_or(0)
    }

    /// The heteTORO-style instance folder.
    pub fn hetetoro(&self) -> PathBuf {
        self.root.join("hetetoro/instances")
    }
}

/// The project's own corpus, `tests/corpus/`.
pub fn corpus() -> Source {
    let root = checkout().join("tests/corpus");
    assert!(
        root.join("trlb").is_dir(),
        "the test corpus is missing: expected {} (it is committed with the project)",
        root.display()
    );
    Source { name: "corpus", root }
}

/// Where the published files are looked for.
pub fn published_root() -> PathBuf {
    std::env::var_os("TRLB_BENCHMARKS")
        .map(PathBuf::from)
        .unwrap_or_else(|| checkout().join("../shared/benchmarks"))
}

/// Whether a missing published folder fails the test (`TRLB_REQUIRE_BENCHMARKS=1`).
fn required() -> bool {
    std::env::var("TRLB_REQUIRE_BENCHMARKS").is_ok_and(|v| v == "1")
}

/// Prints one line past the test harness's capture, so a skip is seen in `cargo test`'s output.
pub fn say(line: &str) {
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// The published benchmark files, or `None` after printing what `test` skips and why (a
/// failure under `TRLB_REQUIRE_BENCHMARKS=1`).
pub fn published(test: &str) -> Option<Source> {
    let root = published_root();
    if root.join("trlb").is_dir() && root.join("hetetoro").is_dir() {
        return Some(Source {
            name: "published",
            root,
        });
    }
    let why = format!(
        "the published benchmark files are not at {} (expected trlb/ and hetetoro/ there; set TRLB_BENCHMARKS=DIR)",
        root.display()
    );
    assert!(!required(), "{test}: TRLB_REQUIRE_BENCHMARKS=1 but {why}");
    say(&format!("skipped: {test} over the published files: {why}"));
    None
}

/// The corpus, then the published files when they are found (see [`published`]).
pub fn sources(test: &str) -> Vec<Source> {
    let mut v = vec![corpus()];
    v.extend(published(test));
    v
}
