//! Every benchmark file, through `load_instance`: the project's corpus always, the published
//! files when they are found (see `tests/support/sources.rs`: skipped with a line without
//! them, a failure under `TRLB_REQUIRE_BENCHMARKS=1`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use trlb::InstanceError;
use trlb_io::{IoError, instance_from_json, instance_to_json, load_instance};

use crate::common::{Source, corpus, entries, json_files, published, sources};

/// The TRLB cells: `<disks|cuboids>/D=<d>/n=<n>`.
fn trlb_cells(src: &Source) -> Vec<PathBuf> {
    let root = src.root.join("trlb");
    let mut cells = Vec::new();
    for kind in ["disks", "cuboids"] {
        for d in entries(&root.join(kind)) {
            cells.extend(entries(&d).into_iter().filter(|p| p.is_dir()));
        }
    }
    cells
}

/// Arrangement `id` of a cell `.../D=<d>/n=<n>`.
fn arrangement(cell: &Path, id: usize) -> PathBuf {
    let name = |p: &Path, pre: &str| {
        p.file_name()
            .unwrap()
            .to_str()
            .unwrap()
            .strip_prefix(pre)
            .unwrap()
            .to_string()
    };
    let n = name(cell, "n=");
    let d = name(cell.parent().unwrap(), "D=");
    cell.join(format!("{id}_{n}_{d}.json"))
}

/// Converting an imported instance to trlb-instance/1 and back changes nothing.
fn assert_round_trip(inst: &trlb::Instance, what: &str) {
    let text = instance_to_json(inst);
    let back = instance_from_json(&text).unwrap_or_else(|e| panic!("{what}: converted file rejected: {e}"));
    assert_eq!(back.objects(), inst.objects(), "{what}");
    assert_eq!(back.name(), inst.name(), "{what}");
    assert_eq!(instance_to_json(&back), text, "{what}");
}

#[test]
fn every_trlb_pair_imports() {
    for src in sources("every_trlb_pair_imports") {
        // 90 published cells of 20 arrangements; the corpus has 2 to 3 pairs a cell.
        let (cells, files) = if src.name == "published" {
            (90, 20)
        } else {
            (20, 4)
        };
        trlb_pairs_import(&src, cells, files);
    }
}

fn trlb_pairs_import(src: &Source, min_cells: usize, min_files: usize) {
    let cells = trlb_cells(src);
    assert!(
        cells.len() >= min_cells,
        "expected at least {min_cells} {} cells, found {}",
        src.name,
        cells.len()
    );
    let mut failures = Vec::new();
    let mut imported = 0;
    for cell in &cells {
        let files = entries(cell).len();
        assert!(files >= min_files, "{}: {files} files", cell.display());
        // Pairs (2k, 2k+1) use every arrangement of the cell once.
        for k in 0..files / 2 {
            let (s, g) = (arrangement(cell, 2 * k), arrangement(cell, 2 * k + 1));
            let arg = format!("{}+{}", s.display(), g.display());
            match load_instance(&arg, None) {
                Ok(inst) => {
                    imported += 1;
                    let n: usize = cell.file_name().unwrap().to_str().unwrap()[2..].parse().unwrap();
                    assert_eq!(inst.len(), n, "{arg}");
                    let name = inst.name().unwrap();
                    assert!(
                        name.starts_with("trlb:") && name.ends_with(&format!("/{}+{}", 2 * k, 2 * k + 1)),
                        "{name}"
                    );
                }
                Err(e) => failures.push(e.to_string()),
            }
        }
    }
    eprintln!(
        "TRLB ({}): {imported} pairs of {} cells imported, {} failed",
        src.name,
        cells.len(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} TRLB pairs failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn trlb_shapes_match_the_files() {
    for src in sources("trlb_shapes_match_the_files") {
        // Any two arrangements of a cell make an instance, in either order.
        let (a, b) = if src.name == "published" { (16, 2) } else { (3, 0) };
        trlb_shapes_match(&src, a, b);
    }
}

fn trlb_shapes_match(src: &Source, a: usize, b: usize) {
    let root = src.root.join("trlb");
    let cell = root.join("cuboids/D=0.3/n=10");
    let arg = format!(
        "{}+{}",
        arrangement(&cell, a).display(),
        arrangement(&cell, b).display()
    );
    let inst = load_instance(&arg, None).unwrap();
    assert_eq!(
        inst.name(),
        Some(format!("trlb:cuboids/D=0.3/n=10/{a}+{b}").as_str())
    );
    let trlb::Shape::Rectangle { length, width } = inst.objects()[0].shape else {
        panic!("{:?}", inst.objects()[0].shape)
    };
    assert!(((length * width * 10.0) / (0.3 * 1e6) - 1.0).abs() < 1e-9);
    assert!((width / length - 0.3).abs() < 1e-9);
    let cell = root.join(if src.name == "published" {
        "disks/D=0.4/n=100"
    } else {
        "disks/D=0.3/n=100"
    });
    let density = if src.name == "published" { 0.4 } else { 0.3 };
    let arg = format!(
        "{}+{}",
        arrangement(&cell, 1).display(),
        arrangement(&cell, 3).display()
    );
    let inst = load_instance(&arg, None).unwrap();
    let trlb::Shape::Disc { radius } = inst.objects()[0].shape else {
        panic!()
    };
    // The file's radius agrees with the paper's recomputation sqrt(D*W*H/(pi*n)).
    let paper = (density * 1e6 / (std::f64::consts::PI * 100.0)).sqrt();
    assert!((radius - paper).abs() <= 1e-9 * paper, "{radius} vs {paper}");
}

/// The classes the README calls clean: every file must import.
const CLEAN: [&str; 5] = [
    "Klotski_blocks",
    "Klotski_blocks_2large",
    "various_sticks",
    "thin_sticks",
    "Organized_Klotski_blocks_one_large_side_3",
];

#[derive(Default)]
struct Tally {
    accepted: usize,
    overlap: usize,
    outside: usize,
    bad_shape: usize,
}

#[test]
fn every_hetetoro_file_of_the_corpus_imports_and_round_trips() {
    let root = corpus().hetetoro();
    let mut classes = 0;
    for class_dir in entries(&root).into_iter().filter(|p| p.is_dir()) {
        let class = class_dir.file_name().unwrap().to_str().unwrap().to_string();
        let files = json_files(&class_dir);
        assert!(!files.is_empty(), "class {class} has no files");
        for f in files {
            let arg = f.to_str().unwrap();
            let inst = load_instance(arg, None).unwrap_or_else(|e| panic!("{e}"));
            assert!(inst.name().unwrap().starts_with(&format!("hetetoro:{class}/")));
            assert_round_trip(&inst, arg);
        }
        classes += 1;
    }
    assert!(classes >= 4, "{classes} classes");
}

#[test]
fn every_hetetoro_file_imports_or_is_rejected_with_a_reason() {
    let Some(src) = published("every_hetetoro_file_imports_or_is_rejected_with_a_reason") else {
        return;
    };
    let root = src.hetetoro();
    let mut tallies: BTreeMap<String, Tally> = BTreeMap::new();
    let mut problems = Vec::new();
    let mut examples: BTreeMap<&str, String> = BTreeMap::new();
    for class_dir in entries(&root).into_iter().filter(|p| p.is_dir()) {
        let class = class_dir.file_name().unwrap().to_str().unwrap().to_string();
        let files = json_files(&class_dir);
        assert!(!files.is_empty(), "class {class} has no files");
        let t = tallies.entry(class.clone()).or_default();
        for f in files {
            let arg = f.to_str().unwrap();
            let e = match load_instance(arg, None) {
                Ok(inst) => {
                    t.accepted += 1;
                    assert!(inst.name().unwrap().starts_with(&format!("hetetoro:{class}/")));
                    assert_round_trip(&inst, arg);
                    continue;
                }
                Err(e) => e,
            };
            let msg = e.to_string();
            if !msg.starts_with(&format!("{arg}: invalid instance: ")) {
                problems.push(format!("unexpected error: {msg}"));
                continue;
            }
            match &e {
                IoError::Instance {
                    source: InstanceError::Overlap { a, b, depth, .. },
                    ..
                } => {
                    t.overlap += 1;
                    let ok = a != b
                        && *depth > 0.0
                        && msg.contains(&format!("objects {a} and {b} overlap"))
                        && msg.contains("penetration depth");
                    if !ok {
                        problems.push(format!("overlap message lacks ids or depth: {msg}"));
                    }
                    examples.entry("overlap").or_insert(msg);
                }
                IoError::Instance {
                    source: InstanceError::Outside { id, by, .. },
                    ..
                } => {
                    t.outside += 1;
                    let ok = *by > 0.0
                        && msg.contains(&format!("object {id}: "))
                        && msg.contains("sticks out of the workspace by");
                    if !ok {
                        problems.push(format!("outside message lacks id or distance: {msg}"));
                    }
                    examples.entry("outside").or_insert(msg);
                }
                IoError::Instance {
                    source: InstanceError::BadShape { id, .. },
                    ..
                } => {
                    t.bad_shape += 1;
                    if !msg.contains(&format!("object {id}: ")) {
                        problems.push(format!("bad-shape message lacks the id: {msg}"));
                    }
                    examples.entry("bad shape").or_insert(msg);
                }
                _ => problems.push(format!("rejected for another reason: {msg}")),
            }
        }
    }
    eprintln!("heteTORO per class: accepted / rejected (overlap, outside, bad shape)");
    let (mut acc, mut rej) = (0, 0);
    for (class, t) in &tallies {
        let r = t.overlap + t.outside + t.bad_shape;
        acc += t.accepted;
        rej += r;
        eprintln!(
            "  {class:<45} {:>4} / {:>4}  ({}, {}, {})",
            t.accepted, r, t.overlap, t.outside, t.bad_shape
        );
    }
    eprintln!("  {:<45} {acc:>4} / {rej:>4}", "total");
    for (kind, m) in &examples {
        eprintln!("  example {kind}: {m}");
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    for class in CLEAN {
        let t = tallies
            .get(class)
            .unwrap_or_else(|| panic!("class {class} is missing"));
        assert!(t.accepted > 0, "{class}: no files");
        assert_eq!(
            t.overlap + t.outside + t.bad_shape,
            0,
            "{class} is documented clean but files were rejected"
        );
    }
    // The README documents defects in these classes; they must be caught, not planned on.
    for class in ["YCB0", "YCB1", "identical_discs"] {
        let t = &tallies[class];
        assert!(
            t.overlap + t.outside + t.bad_shape > 0,
            "{class}: no defective file detected"
        );
    }
}
