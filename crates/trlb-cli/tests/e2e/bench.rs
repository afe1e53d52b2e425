//! `trlb bench`: a tiny sweep end to end, its JSON lines, summary, plots, OMPL logs and resume.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use crate::common::{benchmarks, trlb};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("bad JSON line {l:?}: {e}")))
        .collect()
}

const KEYS: [&str; 15] = [
    "instance",
    "n",
    "density",
    "class",
    "planner",
    "seed",
    "status",
    "time_s",
    "actions",
    "actions_per_object",
    "lower_bound",
    "buffers",
    "running_buffer",
    "collision_checks",
    "tree_nodes",
];

/// The summary row of (class, n, planner) as cells.
fn row<'a>(table: &'a str, class: &str, n: usize, planner: &str) -> Vec<&'a str> {
    table
        .lines()
        .map(|l| {
            l.split('|')
                .map(str::trim)
                .filter(|c| !c.is_empty())
                .collect::<Vec<_>>()
        })
        .find(|c| c.len() > 4 && c[0] == class && c[2] == n.to_string() && c[3] == planner)
        .unwrap_or_else(|| panic!("no row {class} {n} {planner} in\n{table}"))
}

#[test]
fn tiny_sweep_writes_lines_that_match_its_summary_and_resume_skips_finished_runs() {
    let out = scratch("sweep.jsonl");
    let plot = scratch("sweep.svg");
    let ompl = scratch("ompl");
    let args = [
        "bench",
        "discs:n=6,10:density=0.4",
        "--instances",
        "2",
        "--planners",
        "RBM-SP-BST,RO-SP-OS",
        "--seeds",
        "0..2",
        "--time-limit",
        "5",
        "--jobs",
        "2",
        "-q",
        "-o",
        out.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "--ompl",
        ompl.to_str().unwrap(),
    ];
    let o = trlb(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let recs = lines(&out);
    // 2 counts x 2 instances x 2 planners x 2 seeds.
    assert_eq!(recs.len(), 16);
    for r in &recs {
        for k in KEYS {
            assert!(r.get(k).is_some(), "missing {k} in {r}");
        }
        if r["status"] == "solved" {
            let (a, n) = (r["actions"].as_u64().unwrap(), r["n"].as_u64().unwrap());
            assert!(a >= r["lower_bound"].as_u64().unwrap());
            assert!((r["actions_per_object"].as_f64().unwrap() - a as f64 / n as f64).abs() < 1e-12);
        }
    }
    let keys: HashSet<String> = recs
        .iter()
        .map(|r| format!("{} {} {}", r["instance"], r["planner"], r["seed"]))
        .collect();
    assert_eq!(keys.len(), 16, "every run once");

    // The summary's counts and means are those of the lines.
    let table = String::from_utf8_lossy(&o.stdout).into_owned();
    for n in [6usize, 10] {
        for planner in ["RBM-SP-BST", "RO-SP-OS"] {
            let cell: Vec<&serde_json::Value> = recs
                .iter()
                .filter(|r| r["n"] == n && r["planner"] == planner)
                .collect();
            let solved: Vec<&&serde_json::Value> = cell.iter().filter(|r| r["status"] == "solved").collect();
            let c = row(&table, "discs", n, planner);
            assert_eq!(c[4], format!("{}/{}", solved.len(), cell.len()), "{table}");
            if !solved.is_empty() {
                let mean = solved
                    .iter()
                    .map(|r| r["actions_per_object"].as_f64().unwrap())
                    .sum::<f64>()
                    / solved.len() as f64;
                assert_eq!(c[7], format!("{mean:.3}"), "{table}");
            }
        }
    }
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("success rate") && svg.matches("<polyline").count() == 6);
    let log = std::fs::read_to_string(ompl.join("trlb_discs_D0.40_n6.log")).unwrap();
    assert!(
        log.contains("Experiment trlb_discs_D0.40_n6")
            && log.contains("2 planners")
            && log.contains("4 runs")
    );

    // Without --resume an existing sweep is refused (exit 2); with it nothing is redone.
    let o = trlb(&args);
    assert_eq!(o.status.code(), Some(2));
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = trlb(&resume);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(lines(&out), recs, "resume of a finished sweep adds nothing");
    assert!(String::from_utf8_lossy(&o.stderr).contains("16 runs already"));

    // An interrupted sweep: drop the last 5 lines and tear the one before; resume redoes just those.
    let text = std::fs::read_to_string(&out).unwrap();
    let kept: Vec<&str> = text.lines().take(10).collect();
    let torn = &text.lines().nth(10).unwrap()[..20];
    std::fs::write(&out, format!("{}\n{torn}", kept.join("\n"))).unwrap();
    let o = trlb(&resume);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let again = lines(&out);
    assert_eq!(again.len(), 16);
    assert_eq!(&again[..10], &recs[..10], "finished runs are kept as they were");
    let keys2: HashSet<String> = again
        .iter()
        .map(|r| format!("{} {} {}", r["instance"], r["planner"], r["seed"]))
        .collect();
    assert_eq!(keys2, keys);
}

#[test]
fn trlb_pair_folders_make_pairs_and_summary_only_mode_reads_the_file() {
    let out = scratch("pairs.jsonl");
    let dir = benchmarks().join("trlb/disks/D=0.3/n=10");
    let o = trlb(&[
        "bench",
        dir.to_str().unwrap(),
        "--instances",
        "3",
        "--time-limit",
        "5",
        "-q",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let recs = lines(&out);
    let names: Vec<&str> = recs.iter().map(|r| r["instance"].as_str().unwrap()).collect();
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        [
            "trlb:disks/D=0.3/n=10/0+1",
            "trlb:disks/D=0.3/n=10/2+3",
            "trlb:disks/D=0.3/n=10/4+5"
        ]
    );
    assert!(recs.iter().all(|r| r["class"] == "discs" && r["n"] == 10));
    // No sets: only the summary of the existing file.
    let o = trlb(&["bench", "-o", out.to_str().unwrap()]);
    assert!(o.status.success());
    let table = String::from_utf8_lossy(&o.stdout).into_owned();
    let solved = recs.iter().filter(|r| r["status"] == "solved").count();
    // No --planners: the default planner.
    let default = trlb::PlannerConfig::default().name();
    assert_eq!(row(&table, "discs", 10, &default)[4], format!("{solved}/3"));
}

#[test]
fn bad_bench_input_exits_2() {
    let out = scratch("bad.jsonl");
    let o_ = out.to_str().unwrap();
    for args in [
        vec!["bench", "discs:n=5", "--planners", "XYZ", "-o", o_],
        vec!["bench", "discs:n=5", "--seeds", "3..1", "-o", o_],
        vec!["bench", "/nonexistent/folder/", "-o", o_],
        vec!["bench", "discs:n=5", "--time-limit", "0", "-o", o_],
        vec!["bench", "-o", o_],
    ] {
        let o = trlb(&args);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
