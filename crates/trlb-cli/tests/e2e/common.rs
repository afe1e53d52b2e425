//! Helpers shared by the end-to-end tests.

use std::path::PathBuf;
use std::process::{Command, Output};

use trlb::Instance;

#[path = "../../../../tests/support/sources.rs"]
mod sources;
pub use sources::{Source, corpus, published, say, sources};

#[path = "../../../../tests/support/two_arms.rs"]
pub mod two_arms;

impl Source {
    /// Loads the TRLB-style pair `(a, b)` of a cell.
    pub fn pair(&self, family: &str, density: f64, n: usize, a: usize, b: usize) -> Instance {
        let arg = self.pair_arg(family, density, n, a, b);
        trlb_io::load_instance(&arg, None).unwrap_or_else(|e| panic!("{arg}: {e}"))
    }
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

/// The pair `(a, b)` of a cell from every source (the corpus, and the published files when
/// found), as `START+GOAL` arguments.
pub fn pair_args(test: &str, family: &str, density: f64, n: usize, a: usize, b: usize) -> Vec<String> {
    sources(test)
        .iter()
        .map(|s| s.pair_arg(family, density, n, a, b))
        .collect()
}

/// The pair `(a, b)` of a cell from every source, loaded, with a label naming source and cell.
pub fn pairs(
    test: &str,
    family: &str,
    density: f64,
    n: usize,
    a: usize,
    b: usize,
) -> Vec<(Instance, String)> {
    sources(test)
        .iter()
        .map(|s| {
            let label = format!("{} {family} D={density} n={n} ({a},{b})", s.name);
            (s.pair(family, density, n, a, b), label)
        })
        .collect()
}
