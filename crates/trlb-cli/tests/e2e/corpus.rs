//! The project's own corpus (`tests/corpus/`): every file is what `specs.tsv` says it is, and
//! the binary inspects, solves, checks and converts one instance of every input format and
//! every trlb-instance file of the corpus (every shape kind, dense and sparse).

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use trlb::generate::{GeneratorSpec, generate};

use crate::common::{corpus, stderr, trlb};

/// The rows of `specs.tsv`: (file below the corpus, generator spec, seed, what was taken).
fn specs() -> Vec<(PathBuf, String, u64, String)> {
    let root = corpus().root;
    let text = std::fs::read_to_string(root.join("specs.tsv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(f.len(), 4, "specs.tsv row {l:?}");
            (
                root.join(f[0]),
                f[1].to_string(),
                f[2].parse().unwrap(),
                f[3].to_string(),
            )
        })
        .collect()
}

fn json_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            json_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "json") {
            out.push(p);
        }
    }
}

#[test]
fn every_corpus_file_is_listed_with_the_spec_it_was_made_from() {
    let rows = specs();
    let listed: HashSet<PathBuf> = rows.iter().map(|r| r.0.clone()).collect();
    let mut on_disk = Vec::new();
    let root = corpus().root;
    for sub in ["trlb", "hetetoro/instances", "instances"] {
        json_files(&root.join(sub), &mut on_disk);
    }
    for f in &on_disk {
        assert!(listed.contains(f), "{} is not in specs.tsv", f.display());
    }
    assert_eq!(on_disk.len(), listed.len(), "specs.tsv lists missing files");
    // The small corpus stays small.
    let bytes: u64 = on_disk.iter().map(|f| f.metadata().unwrap().len()).sum();
    assert!(bytes < 1 << 20, "the corpus has {bytes} bytes of instances");
    for (file, spec, seed, taken) in &rows {
        let mut spec: GeneratorSpec = spec.parse().unwrap_or_else(|e| panic!("{spec}: {e}"));
        spec.seed = *seed;
        let made = generate(&spec).unwrap();
        match taken.as_str() {
            // Written by `trlb generate` itself: the library makes the same instance today.
            "as written" => {
                let inst = trlb_io::load_instance(file.to_str().unwrap(), None).unwrap();
                assert_eq!(
                    inst.objects(),
                    made.objects(),
                    "{}: regenerate with tests/corpus/make.py",
                    file.display()
                );
            }
            // One arrangement of a TRLB-style pair: its objects' shapes and poses.
            "start" | "goal" => {
                let v: serde_json::Value =
                    serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
                let points = v["point_list"].as_array().unwrap();
                assert_eq!(points.len(), made.len(), "{}", file.display());
                for (o, p) in made.objects().iter().zip(points) {
                    let pose = if taken == "start" { o.start } else { o.goal };
                    assert_eq!(p[0].as_f64().unwrap(), pose.x, "{}", file.display());
                    assert_eq!(p[1].as_f64().unwrap(), pose.y, "{}", file.display());
                }
            }
            // A heteTORO-style file: the same objects after import (outlines scaled exactly).
            "whole instance" => {
                let inst = trlb_io::load_instance(file.to_str().unwrap(), None).unwrap();
                assert_eq!(inst.len(), made.len(), "{}", file.display());
                for (a, b) in inst.objects().iter().zip(made.objects()) {
                    assert_eq!(a.shape.kind(), b.shape.kind(), "{}", file.display());
                    assert_eq!(
                        (a.start.x, a.start.y),
                        (b.start.x, b.start.y),
                        "{}",
                        file.display()
                    );
                }
            }
            other => panic!("specs.tsv: unknown source {other:?}"),
        }
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-corpus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// `inspect`, `solve` (default planner), `check` and `convert` on one instance argument; the
/// converted trlb-instance/1 file plans to the same plan.
fn through_the_binary(arg: &str, extra: &[&str], what: &str) {
    let with = |args: &[&str]| {
        let mut v = args.to_vec();
        v.extend_from_slice(extra);
        trlb(&v)
    };
    let o = with(&["inspect", arg, "--json"]);
    assert_eq!(o.status.code(), Some(0), "{what}: {}", stderr(&o));
    let facts: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let plan = scratch(&format!("{what}.plan.json"));
    // The fixed pipeline: `auto` may use the whole time limit on a dense table, and then its
    // plan depends on the machine's speed; this test is about the files, not the planner.
    let fixed = trlb::FIXED_PIPELINE_PLANNER;
    let o = with(&[
        "solve",
        arg,
        "--planner",
        fixed,
        "--seed",
        "2",
        "-o",
        plan.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{what}: {}", stderr(&o));
    let o = with(&["check", arg, plan.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{what}: {}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let actions: u64 = out
        .strip_prefix("valid: ")
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{what}: {out}"));
    assert!(
        actions >= facts["lower_bound"].as_u64().unwrap(),
        "{what}: below the lower bound"
    );
    let converted = scratch(&format!("{what}.instance.json"));
    let o = with(&["convert", arg, "-o", converted.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{what}: {}", stderr(&o));
    let again = scratch(&format!("{what}.again.json"));
    let o = trlb(&[
        "solve",
        converted.to_str().unwrap(),
        "--planner",
        fixed,
        "--seed",
        "2",
        "-o",
        again.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{what}: {}", stderr(&o));
    let actions_of = |p: &Path| {
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
        v["actions"].clone()
    };
    assert_eq!(
        actions_of(&plan),
        actions_of(&again),
        "{what}: converted instance planned differently"
    );
}

#[test]
fn the_binary_handles_every_input_format_of_the_corpus() {
    let src = corpus();
    through_the_binary(&src.pair_arg("disks", 0.5, 20, 0, 1), &[], "trlb-pair-discs");
    through_the_binary(&src.pair_arg("cuboids", 0.3, 15, 2, 3), &[], "trlb-pair-cuboids");
    let het = src
        .hetetoro()
        .join("mixed_shapes/Density=0.40/numObjs=16/0_16_0.40.json");
    through_the_binary(het.to_str().unwrap(), &[], "hetetoro");
    let shapes = src.root.join("hetetoro/shapes");
    let poly = src
        .hetetoro()
        .join("library_polygons/Density=0.30/numObjs=12/1_12_0.30.json");
    through_the_binary(
        poly.to_str().unwrap(),
        &["--shapes", shapes.to_str().unwrap()],
        "hetetoro-explicit-shapes",
    );
}

#[test]
fn every_trlb_instance_file_of_the_corpus_is_solved_and_checked() {
    let mut files = Vec::new();
    json_files(&corpus().root.join("instances"), &mut files);
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    let mut kinds = HashSet::new();
    for f in &files {
        let inst = trlb_io::load_instance(f.to_str().unwrap(), None).unwrap();
        kinds.extend(inst.objects().iter().map(|o| o.shape.kind()));
        let what = f.file_stem().unwrap().to_str().unwrap();
        through_the_binary(f.to_str().unwrap(), &[], what);
    }
    let mut kinds: Vec<_> = kinds.into_iter().collect();
    kinds.sort_unstable();
    assert_eq!(kinds, ["disc", "ellipse", "polygon", "rectangle"]);
}
