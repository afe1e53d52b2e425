//! `trlb generate`: seeded instances, valid and reproducible; bad specs are exit code 2.

use crate::common::trlb;

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-gen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn generated_files_load_back_valid_with_the_density_asked_for() {
    for (spec, n, density) in [
        ("discs:n=60:density=0.6", 60, 0.6),
        ("rectangles:n=30:density=0.4:aspect=0.3", 30, 0.4),
        ("ellipses:n=20:density=0.4", 20, 0.4),
        ("polygons:n=20:density=0.4:shapes=L+T+U", 20, 0.4),
        ("mixed:n=40:density=0.4", 40, 0.4),
        ("dense-small:n=5", 5, 0.5),
        ("lattice:n=15", 15, 0.4),
    ] {
        let path = scratch("one.json");
        let o = trlb(&["generate", spec, "--seed", "4", "-o", path.to_str().unwrap()]);
        assert!(
            o.status.success(),
            "{spec}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let inst =
            trlb_io::load_instance(path.to_str().unwrap(), None).unwrap_or_else(|e| panic!("{spec}: {e}"));
        assert_eq!(inst.len(), n, "{spec}");
        assert!(
            (inst.density() - density).abs() <= 0.01 * density,
            "{spec}: {}",
            inst.density()
        );
    }
}

#[test]
fn same_seed_same_bytes_other_seed_other_bytes() {
    let a = trlb(&["generate", "mixed:n=15:density=0.4:seed=3"]);
    let b = trlb(&["generate", "mixed:n=15:density=0.4", "--seed", "3"]);
    let c = trlb(&["generate", "mixed:n=15:density=0.4:seed=4"]);
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout);
    assert_ne!(a.stdout, c.stdout);
}

#[test]
fn count_writes_a_folder_of_distinct_instances() {
    let dir = scratch("many");
    let o = trlb(&[
        "generate",
        "discs:n=8:density=0.5",
        "--count",
        "3",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert_eq!(files.len(), 3);
    let texts: std::collections::HashSet<String> = files
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap())
        .collect();
    assert_eq!(texts.len(), 3);
}

#[test]
fn bad_or_impossible_specs_exit_2_with_a_reason() {
    for spec in [
        "blobs:n=3",
        "discs:density=0.5",
        "discs:n=3:density=2",
        "discs:n=2:density=0.6",
    ] {
        let o = trlb(&["generate", spec]);
        assert_eq!(o.status.code(), Some(2), "{spec}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.starts_with("trlb: ") && err.lines().count() == 1,
            "{spec}: {err}"
        );
    }
}
