//! Plan snapshots: every paper name, our suffixes, the baselines and `auto` on a few corpus
//! instances, each with a fixed seed and count caps only (no deadline), so the plans are the
//! same on every machine. A refactoring that claims "same plans" is checked against
//! `tests/snapshots/plans.tsv`, one line per (instance, planner): actions, buffers and a hash
//! of the exact action list (object, pose bits, kind).
//!
//! A change that is meant to change plans rewrites the file with `TRLB_UPDATE_SNAPSHOTS=1
//! cargo test -p trlb-cli --test e2e snapshots` and says in its commit which lines moved.

use std::fmt::Write as _;
use std::path::PathBuf;

use trlb::{Budget, Instance, PlannerConfig, Status, solve};

use crate::common::{corpus, demo_path};

/// The snapshot file.
fn snapshot_path() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/snapshots/plans.tsv"
    ))
}

fn instances() -> Vec<(String, Instance)> {
    let c = corpus();
    let load = |arg: String| trlb_io::load_instance(&arg, None).unwrap_or_else(|e| panic!("{arg}: {e}"));
    let mut v = vec![("demo".to_string(), load(demo_path().display().to_string()))];
    for (label, arg) in [
        ("disks-0.3-n10", c.pair_arg("disks", 0.3, 10, 0, 1)),
        ("disks-0.5-n10", c.pair_arg("disks", 0.5, 10, 0, 1)),
        ("cuboids-0.3-n10", c.pair_arg("cuboids", 0.3, 10, 0, 1)),
    ] {
        v.push((label.to_string(), load(arg)));
    }
    for file in ["dense-small-0.5-n6", "polygons-0.4-n12", "ellipses-0.4-n12"] {
        let path = c.root.join(format!("instances/{file}.json"));
        v.push((file.to_string(), load(path.display().to_string())));
    }
    v
}

fn planners() -> Vec<String> {
    let mut v = crate::planners::all_names();
    for extra in [
        "RBM-SP-BST+near+repair+fallback",
        "RBM-OPT-BST+presample",
        "TBM-SP-BST+near+repair",
        "RBM-SP-BST@travel",
        "fmRS-BiRRT",
        "MCTS",
        "auto",
        "auto@travel",
        "auto@weighted",
    ] {
        v.push(extra.to_string());
    }
    v
}

/// FNV-1a: stable across platforms and Rust versions (std's hasher is not).
fn fnv(bytes: &[u8], mut h: u64) -> u64 {
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn line(label: &str, inst: &Instance, name: &str) -> String {
    let config: PlannerConfig = name.parse().unwrap();
    // Count caps only: the same plan whatever the machine's speed.
    let budget = Budget::unlimited()
        .with_max_expansions(60)
        .with_max_iterations(4000)
        .with_max_nodes(20_000);
    let out = solve(inst, &config, 7, &budget).unwrap_or_else(|e| panic!("{name} on {label}: {e}"));
    let (actions, buffers, hash) = match (&out.status, &out.plan) {
        (Status::Solved, Some(plan)) => {
            let mut h = 0xcbf2_9ce4_8422_2325;
            for a in &plan.actions {
                h = fnv(&(a.object as u64).to_le_bytes(), h);
                for x in [a.to.x, a.to.y, a.to.theta] {
                    h = fnv(&x.to_bits().to_le_bytes(), h);
                }
                h = fnv(a.kind.as_str().as_bytes(), h);
            }
            (plan.stats.actions, plan.stats.buffers, format!("{h:016x}"))
        }
        _ => (0, 0, format!("{:?}", out.status)),
    };
    format!("{label}\t{name}\t{actions}\t{buffers}\t{hash}\n")
}

#[test]
fn plans_match_the_snapshots() {
    let mut text = String::from("instance\tplanner\tactions\tbuffers\thash\n");
    for (label, inst) in instances() {
        for name in planners() {
            // fmRS-BiRRT takes about a second an expansion on polygons and ellipses.
            if name == "fmRS-BiRRT" && (label.starts_with("polygons") || label.starts_with("ellipses")) {
                continue;
            }
            let t = std::time::Instant::now();
            text.push_str(&line(&label, &inst, &name));
            if std::env::var_os("TRLB_SNAPSHOT_TIMES").is_some() {
                eprintln!("{label} {name} {:.3}s", t.elapsed().as_secs_f64());
            }
        }
    }
    let path = snapshot_path();
    if std::env::var_os("TRLB_UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &text).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (TRLB_UPDATE_SNAPSHOTS=1 writes it)", path.display()));
    let mut diff = String::new();
    for (got, want) in text.lines().zip(want.lines()) {
        if got != want {
            let _ = writeln!(diff, "  want {want}\n  got  {got}");
        }
    }
    assert_eq!(
        text.lines().count(),
        want.lines().count(),
        "snapshot line count differs"
    );
    assert!(diff.is_empty(), "plans differ from {}:\n{diff}", path.display());
}
