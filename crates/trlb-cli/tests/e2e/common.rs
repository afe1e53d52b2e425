//! Helpers shared by the end-to-end tests.

use std::path::PathBuf;
use std::process::{Command, Output};

use trlb::Instance;

/// `../shared/benchmarks` beside the checkout; panics with a clear message when missing.
pub fn benchmarks() -> PathBuf {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/benchmarks"));
    assert!(
        p.join("trlb").is_dir(),
        "the shared benchmark files are missing: expected {} (the tests read ../shared/benchmarks beside the checkout)",
        p.display()
    );
    p
}

/// The TRLB pair `(a, b)` of a cell, e.g. `trlb_pair("disks", 0.5, 60, 0, 1)`.
pub fn trlb_pair_arg(family: &str, density: f64, n: usize, a: usize, b: usize) -> String {
    let dir = benchmarks().join(format!("trlb/{family}/D={density}/n={n}"));
    format!(
        "{}+{}",
        dir.join(format!("{a}_{n}_{density}.json")).display(),
        dir.join(format!("{b}_{n}_{density}.json")).display()
    )
}

/// Loads a TRLB pair.
pub fn trlb_pair(family: &str, density: f64, n: usize, a: usize, b: usize) -> Instance {
    let arg = trlb_pair_arg(family, density, n, a, b);
    trlb_io::load_instance(&arg, None).unwrap_or_else(|e| panic!("{arg}: {e}"))
}

/// Path of the bundled demo instance.
pub fn demo_path() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/demo.json"))
}

/// Runs the `trlb` binary built for these tests.
pub fn trlb(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trlb"))
        .args(args)
        .output()
        .expect("the trlb binary runs")
}

/// Standard error of a run, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}
