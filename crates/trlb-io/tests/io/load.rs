//! `load_instance`: the CLI's INSTANCE argument.

use std::path::Path;

use trlb_io::{IoError, instance_to_json, load_instance};

use crate::common::{ALL_KINDS, Source, corpus, published, scratch, sources};

#[test]
fn loads_trlb_instance_files_by_content() {
    let dir = scratch("load-own");
    let f = dir.join("any name.txt");
    std::fs::write(&f, ALL_KINDS).unwrap();
    let inst = load_instance(f.to_str().unwrap(), None).unwrap();
    assert_eq!(inst.name(), Some("every kind"));
    assert_eq!(inst.len(), 4);
    // A file whose name contains '+' is still one file.
    let plus = dir.join("a.json+b.json");
    std::fs::write(&plus, instance_to_json(&inst)).unwrap();
    assert_eq!(load_instance(plus.to_str().unwrap(), None).unwrap().len(), 4);
    // Infeasible: the error names the file, then the objects.
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        ALL_KINDS.replace("[132.2, 398.7, 0.0]", "[543.6, 352.3, 0.0]"),
    )
    .unwrap();
    let e = load_instance(bad.to_str().unwrap(), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!(
            "{}: invalid instance: objects 0 and 1 overlap in the goal arrangement",
            bad.display()
        )),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn loads_trlb_pairs() {
    for src in sources("loads_trlb_pairs") {
        trlb_pairs_load(&src);
    }
}

fn trlb_pairs_load(src: &Source) {
    let cell = src.cell("disks", 0.5, 10);
    let arg = format!(
        "{}+{}",
        cell.join("0_10_0.5.json").display(),
        cell.join("1_10_0.5.json").display()
    );
    let inst = load_instance(&arg, None).unwrap();
    assert_eq!(inst.name(), Some("trlb:disks/D=0.5/n=10/0+1"));
    assert_eq!(inst.len(), 10);
    let ids: Vec<u64> = inst.objects().iter().map(|o| o.id).collect();
    assert_eq!(ids, (0..10).collect::<Vec<u64>>());
    // Start and goal of different cells do not agree.
    let other = src.cell("disks", 0.5, 20).join("1_20_0.5.json");
    let arg = format!("{}+{}", cell.join("0_10_0.5.json").display(), other.display());
    let e = load_instance(&arg, None).unwrap_err().to_string();
    assert!(
        e.contains("start and goal files disagree on the number of objects: start has 10, goal has 20"),
        "{e}"
    );
    // A missing goal file is named.
    let arg = format!(
        "{}+{}",
        cell.join("0_10_0.5.json").display(),
        cell.join("99_10_0.5.json").display()
    );
    let e = load_instance(&arg, None).unwrap_err();
    assert!(
        matches!(&e, IoError::Read { file, .. } if file.ends_with("99_10_0.5.json")),
        "{e}"
    );
    // One arrangement alone is not an instance.
    let e = load_instance(cell.join("0_10_0.5.json").to_str().unwrap(), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("single TRLB arrangement file") && e.contains("START.json+GOAL.json"),
        "{e}"
    );
}

#[test]
fn loads_hetetoro_with_default_and_explicit_shapes() {
    let own = "library_polygons/Density=0.30/numObjs=12/0_12_0.30";
    hetetoro_loads(&corpus(), own);
    if let Some(src) = published("loads_hetetoro_with_default_and_explicit_shapes") {
        hetetoro_loads(&src, "Tetris0/Density=0.00/numObjs=1/0_1_0.00");
    }
}

/// `file`: the instance's path below `hetetoro/instances`, without `.json`.
fn hetetoro_loads(src: &Source, file: &str) {
    let root = src.root.join("hetetoro");
    let f = root.join(format!("instances/{file}.json"));
    assert!(f.is_file(), "missing {}", f.display());
    let arg = f.to_str().unwrap();
    // Either outcome of the data is fine here, but the shapes must have been found.
    let check = |r: Result<trlb::Instance, IoError>, name: &str| match r {
        Ok(inst) => {
            assert_eq!(inst.name(), Some(name));
            assert!(inst.objects().iter().all(|o| o.shape.kind() == "polygon"));
        }
        Err(e) => assert!(matches!(e, IoError::Instance { .. }), "{e}"),
    };
    let name = format!("hetetoro:{file}");
    let name = name.as_str();
    check(load_instance(arg, None), name);
    check(load_instance(arg, Some(&root.join("shapes"))), name);
    // A wrong shapes folder: the error names the object, the shape and the file looked for.
    let e = load_instance(arg, Some(Path::new("/nonexistent-shapes"))).unwrap_err();
    let IoError::Shapes { shape, msg, .. } = &e else {
        panic!("{e}")
    };
    assert!(msg.contains(&format!("/nonexistent-shapes/{shape}.json")), "{e}");
    assert!(
        e.to_string().starts_with(&format!("{arg}: object 0: shape ")),
        "{e}"
    );
    // Copied away from its library, a file with named shapes needs --shapes.
    let dir = scratch(&format!("load-het-{}", src.name));
    let copy = dir.join("t.json");
    std::fs::copy(&f, &copy).unwrap();
    let e = load_instance(copy.to_str().unwrap(), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no shape library") && e.contains("--shapes"), "{e}");
    check(
        load_instance(copy.to_str().unwrap(), Some(&root.join("shapes"))),
        "hetetoro:t",
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unrecognised_files_are_explained() {
    let dir = scratch("load-bad");
    let cases = [
        (
            "plan.json",
            r#"{"format": "trlb-plan/1", "actions": []}"#,
            "not an instance: \"format\" is the string \"trlb-plan/1\"",
        ),
        (
            "other.json",
            r#"{"hello": 1}"#,
            "not an instance: expected a trlb-instance/1 file",
        ),
        ("array.json", "[1]", "not an instance: the file holds an array"),
        ("broken.json", "{\n\"format\": ", "malformed JSON at line 2"),
    ];
    for (name, text, want) in cases {
        let f = dir.join(name);
        std::fs::write(&f, text).unwrap();
        let e = load_instance(f.to_str().unwrap(), None).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}: ", f.display())), "{e}");
        assert!(e.contains(want), "{e:?} lacks {want:?}");
    }
    let e = load_instance(dir.join("nothing.json").to_str().unwrap(), None).unwrap_err();
    assert!(matches!(e, IoError::Read { .. }), "{e}");
    let e = load_instance(dir.to_str().unwrap(), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("is a directory"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_sweep_folder_with_symbolic_link_loops_is_walked_once_and_says_what_it_skipped() {
    use std::os::unix::fs::symlink;
    // root/set/{one.json, self -> ., up -> .., up2 -> ..}: before, `self` alone made ~40
    // copies of every file and the two links to the parent an exponential walk.
    let root = scratch("sweep-loops");
    let set = root.join("set");
    std::fs::create_dir_all(&set).unwrap();
    std::fs::write(set.join("one.json"), ALL_KINDS).unwrap();
    symlink(".", set.join("self")).unwrap();
    symlink("..", set.join("up")).unwrap();
    symlink("..", set.join("up2")).unwrap();
    let arg = set.display().to_string();
    let loaded = trlb_io::sweep::load_sets(std::slice::from_ref(&arg), None, None).unwrap();
    assert_eq!(loaded.instances.len(), 1, "one file, walked once");
    let mut skipped: Vec<(&str, &str)> = loaded
        .skipped
        .iter()
        .map(|(f, r)| (f.as_str(), r.as_str()))
        .collect();
    skipped.sort();
    // Walked in id order (`up2` first): it walks root, whose `set` is seen before; `self` is
    // `set` again and `up` is root again.
    let at = |f: &str| format!("{arg}/{f}");
    let again = |f: &str| format!("the folder {f} again (through a symbolic link): walked once");
    assert_eq!(
        skipped,
        [
            (at("self").as_str(), again(&arg).as_str()),
            (at("up").as_str(), again(&at("up2")).as_str()),
            (at("up2/set").as_str(), again(&arg).as_str()),
        ],
    );
    std::fs::remove_dir_all(&root).unwrap();
}
