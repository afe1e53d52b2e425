//! Shared helpers: where instances come from (corpus, published files) and small instances.

use std::path::{Path, PathBuf};

#[path = "../../../../tests/support/sources.rs"]
mod sources;
pub use sources::{Source, corpus, published, sources};

#[path = "../../../../tests/support/two_arms.rs"]
pub mod two_arms;

/// Sorted entries of a folder (panics with the folder name on error).
pub fn entries(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// Every `.json` file below `dir`, sorted.
pub fn json_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for p in entries(dir) {
        if p.is_dir() {
            out.extend(json_files(&p));
        } else if p.extension().is_some_and(|e| e == "json") {
            out.push(p);
        }
    }
    out
}

/// A fresh empty scratch folder for one test.
pub fn scratch(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trlb-io-test-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// One object of every shape kind in a 1000 x 1000 workspace (valid, non-overlapping).
pub const ALL_KINDS: &str = r#"{
  "format": "trlb-instance/1",
  "name": "every kind",
  "workspace": { "width": 1000.0, "height": 1000.0 },
  "objects": [
    { "id": 0, "shape": { "kind": "disc", "radius": 126.2 },
      "start": [869.8, 401.1], "goal": [132.2, 398.7, 0.0] },
    { "id": 1, "shape": { "kind": "rectangle", "length": 316.2, "width": 94.9 },
      "start": [600.8, 755.9, 1.149], "goal": [543.6, 352.3, 0.700] },
    { "id": 2, "shape": { "kind": "polygon", "points": [[-40, -30], [40, -30], [40, 30], [0, 0], [-40, 30]] },
      "start": [300.0, 300.0, 0.0], "goal": [700.0, 650.0, 1.57] },
    { "id": 9, "shape": { "kind": "ellipse", "length": 120.5, "width": 0.1 },
      "start": [150.0, 900.0, -0.3], "goal": [850.0, 100.0, 7.0] }
  ]
}"#;
