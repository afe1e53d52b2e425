//! `trlb bench`: a tiny sweep end to end, its JSON lines, summary, plots, OMPL logs and resume.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use crate::common::{corpus, sources, trlb};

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
                assert_eq!(c[8], format!("{mean:.3}"), "{table}");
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
    for src in sources("trlb_pair_folders_make_pairs_and_summary_only_mode_reads_the_file") {
        pair_folder_sweep(&src);
    }
}

fn pair_folder_sweep(src: &crate::common::Source) {
    let out = scratch(&format!("pairs-{}.jsonl", src.name));
    let dir = src.cell("disks", 0.3, 10);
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

/// The (instance, planner, seed) keys of a file's lines, asserting every complete line is a
/// record and no key is there twice. With `torn_ok`, the last line may be an incomplete one
/// (a sweep killed while writing it); it is not counted. Returns the keys and whether the
/// file ended torn.
fn keys_once(path: &Path, torn_ok: bool) -> (HashSet<(String, String, u64)>, bool) {
    let bytes = std::fs::read(path).unwrap_or_default();
    let torn = !bytes.is_empty() && !bytes.ends_with(b"\n");
    assert!(torn_ok || !torn, "{}: ends with a torn line", path.display());
    let complete = &bytes[..bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1)];
    let mut keys = HashSet::new();
    for line in complete.split(|&b| b == b'\n').filter(|l| !l.is_empty()) {
        let line = std::str::from_utf8(line).expect("complete lines are UTF-8");
        let r: serde_json::Value =
            serde_json::from_str(line).unwrap_or_else(|e| panic!("corrupt line {line:?}: {e}"));
        for k in KEYS {
            assert!(r.get(k).is_some(), "missing {k} in {r}");
        }
        let key = (
            r["instance"].as_str().unwrap().to_string(),
            r["planner"].as_str().unwrap().to_string(),
            r["seed"].as_u64().unwrap(),
        );
        assert!(keys.insert(key.clone()), "{key:?} recorded twice");
    }
    (keys, torn)
}

/// The sweep of the kill test: three dense pairs of the corpus that the planners often do not
/// solve (such runs last their whole 50 ms limit, about a second of sweep on 2 jobs) and six
/// small generated instances, x 3 planners x 6 seeds = 162 runs.
fn kill_sweep_args(out: &Path) -> Vec<String> {
    let hard = corpus().cell("disks", 0.5, 5);
    [
        "bench",
        hard.to_str().unwrap(),
        "discs:n=6,8:density=0.3",
        "--instances",
        "3",
        "--planners",
        "RBM-SP-BST,RO-SP-OS,RBM-SP-ST",
        "--seeds",
        "0..6",
        "--time-limit",
        "0.05",
        "--jobs",
        "2",
        "-q",
        "--resume",
        "-o",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

#[test]
fn a_sweep_killed_at_random_moments_and_resumed_records_every_run_exactly_once() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};

    let t0 = Instant::now();
    // The keys an uninterrupted sweep records.
    let reference = scratch("uninterrupted.jsonl");
    let o = trlb(
        &kill_sweep_args(&reference)
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (expected, _) = keys_once(&reference, false);
    assert_eq!(expected.len(), 9 * 3 * 6);

    // SIGKILL at pseudo-random moments (fixed sequence), resuming each time.
    let out = scratch("killed.jsonl");
    let args = kill_sweep_args(&out);
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let (mut killed, mut tails) = (0, 0);
    for round in 0..8 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let delay = Duration::from_millis(20 + state % 281);
        let mut child = Command::new(env!("CARGO_BIN_EXE_trlb"))
            .args(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        match child.try_wait().unwrap() {
            // Finished before its moment: nothing left to interrupt.
            Some(status) => assert!(status.success(), "round {round}: {status}"),
            None => {
                child.kill().unwrap(); // SIGKILL
                child.wait().unwrap();
                killed += 1;
            }
        }
        let (keys, torn) = keys_once(&out, true);
        assert!(keys.is_subset(&expected), "round {round}: foreign keys");
        tails += usize::from(torn);
    }
    // The first three moments add up to about half the sweep's length: they all interrupt it.
    assert!(
        killed >= 3,
        "only {killed} sweeps were interrupted: the test lost its point"
    );

    // The last resume completes the sweep.
    let o = trlb(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (keys, _) = keys_once(&out, false);
    assert_eq!(keys, expected, "every run exactly once");
    assert_eq!(
        std::fs::read_to_string(&out).unwrap().lines().count(),
        expected.len()
    );

    // The summary counts every run once: per (n, planner) cell, 3 instances x 6 seeds.
    let table = String::from_utf8_lossy(&o.stdout).into_owned();
    let recs = lines(&out);
    for (n, instances) in [(5usize, 3usize), (6, 3), (8, 3)] {
        for planner in ["RBM-SP-BST", "RO-SP-OS", "RBM-SP-ST"] {
            let solved = recs
                .iter()
                .filter(|r| r["n"] == n && r["planner"] == planner && r["status"] == "solved")
                .count();
            let c = row(&table, "discs", n, planner);
            assert_eq!(c[4], format!("{solved}/{}", instances * 6), "{table}");
        }
    }
    eprintln!(
        "{killed} kills, {tails} torn last lines; the test took {:?}",
        t0.elapsed()
    );
}

#[test]
fn a_torn_last_line_is_dropped_even_inside_a_multibyte_character() {
    // An instance whose name (the run's key) is not ASCII.
    let inst = scratch("caf\u{e9}.json");
    let demo = std::fs::read_to_string(crate::common::demo_path()).unwrap();
    let v: serde_json::Value = serde_json::from_str(&demo).unwrap();
    let mut v = v.as_object().unwrap().clone();
    v.insert("name".into(), "d\u{e9}mo caf\u{e9}".into());
    std::fs::write(&inst, serde_json::to_string(&v).unwrap()).unwrap();
    let out = scratch("torn.jsonl");
    let args = [
        "bench",
        inst.to_str().unwrap(),
        "--planners",
        "RBM-SP-BST",
        "--seeds",
        "0..3",
        "--time-limit",
        "5",
        "-q",
        "--resume",
        "-o",
        out.to_str().unwrap(),
    ];
    let o = trlb(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let full = std::fs::read(&out).unwrap();
    let (keys, _) = keys_once(&out, false);
    assert_eq!(keys.len(), 3);

    // As if killed while writing the second line, right after the first byte of an "é".
    let first_end = full.iter().position(|&b| b == b'\n').unwrap() + 1;
    let e_acute = full[first_end..].iter().position(|&b| b == 0xc3).unwrap();
    let cut = first_end + e_acute + 1;
    std::fs::write(&out, &full[..cut]).unwrap();
    assert!(
        std::str::from_utf8(&full[..cut]).is_err(),
        "the tail is not UTF-8"
    );
    let o = trlb(&args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    assert!(err.contains("dropping an incomplete last line"), "{err}");
    assert!(err.contains("1 runs already"), "{err}");
    let (again, _) = keys_once(&out, false);
    assert_eq!(again, keys);
    let text = std::fs::read(&out).unwrap();
    assert_eq!(
        &text[..first_end],
        &full[..first_end],
        "the complete line is kept as it was"
    );
}

#[test]
fn a_file_that_is_not_a_sweep_or_a_mistyped_command_never_erases_data() {
    let out = scratch("precious.jsonl");
    let precious = b"{\"a\": 1}\nnot a record either\n";
    std::fs::write(&out, precious).unwrap();
    let o_ = out.to_str().unwrap();
    for args in [
        // Not a sweep's output: refused with and without --resume.
        vec!["bench", "discs:n=4", "--instances", "1", "-q", "-o", o_],
        vec![
            "bench",
            "discs:n=4",
            "--instances",
            "1",
            "-q",
            "--resume",
            "-o",
            o_,
        ],
        // --overwrite with a set that does not load, or without sets: refused before writing.
        vec!["bench", "/nonexistent/folder/", "--overwrite", "-q", "-o", o_],
        vec!["bench", "--overwrite", "-o", o_],
    ] {
        let o = trlb(&args);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(
            std::fs::read(&out).unwrap(),
            precious,
            "{args:?} changed the file"
        );
    }
    let o = trlb(&["bench", "discs:n=4", "--instances", "1", "-q", "-o", o_]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 1 is not a trlb bench record"));
    // Asked for explicitly, it is replaced.
    let o = trlb(&[
        "bench",
        "discs:n=4",
        "--instances",
        "1",
        "-q",
        "--overwrite",
        "-o",
        o_,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(keys_once(&out, false).0.len(), 1);
}

#[test]
fn two_sweeps_on_one_file_by_mistake_leave_whole_lines_and_a_resume_keeps_each_run_once() {
    use std::process::{Command, Stdio};

    let out = scratch("twice.jsonl");
    let args = [
        "bench",
        "discs:n=6,8:density=0.3",
        "--instances",
        "3",
        "--planners",
        "RBM-SP-BST,RO-SP-OS",
        "--seeds",
        "0..5",
        "--jobs",
        "1",
        "-q",
        "--resume",
        "-o",
        out.to_str().unwrap(),
    ];
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_trlb"))
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap()
    };
    let (mut a, mut b) = (spawn(), spawn());
    assert!(a.wait().unwrap().success() && b.wait().unwrap().success());
    // Every line whole (the same run may be there twice).
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.ends_with('\n'));
    let mut seen = HashSet::new();
    let mut repeats = 0;
    for l in text.lines() {
        let r: serde_json::Value =
            serde_json::from_str(l).unwrap_or_else(|e| panic!("corrupt line {l:?}: {e}"));
        repeats += usize::from(!seen.insert(format!("{} {} {}", r["instance"], r["planner"], r["seed"])));
    }
    assert_eq!(seen.len(), 2 * 3 * 2 * 5);
    let o = trlb(&args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    assert_eq!(
        err.contains("repeated run"),
        repeats > 0,
        "{repeats} repeats: {err}"
    );
    let (keys, _) = keys_once(&out, false);
    assert_eq!(keys.len(), seen.len());
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), seen.len());
}

/// `trlb` with owned arguments.
fn trlb_s(args: &[String]) -> std::process::Output {
    trlb(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// The sweep of the shard tests: 2 counts x 3 instances x 2 planners x 2 seeds = 24 runs.
fn shard_sweep_args(out: &Path, shard: Option<&str>) -> Vec<String> {
    let mut args: Vec<String> = [
        "bench",
        "discs:n=6,10:density=0.4",
        "--instances",
        "3",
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
    ]
    .map(String::from)
    .to_vec();
    if let Some(s) = shard {
        args.extend(["--shard".to_string(), s.to_string()]);
    }
    args
}

/// (instance hash, planner, seed) -> (status, actions) of a file's lines.
fn outcomes(path: &Path) -> std::collections::BTreeMap<(String, String, u64), (String, Option<u64>)> {
    lines(path)
        .iter()
        .map(|r| {
            (
                (
                    r["instance_hash"].as_str().unwrap().to_string(),
                    r["planner"].as_str().unwrap().to_string(),
                    r["seed"].as_u64().unwrap(),
                ),
                (r["status"].as_str().unwrap().to_string(), r["actions"].as_u64()),
            )
        })
        .collect()
}

/// The summary without its three time columns (first plan s, median s, mean s): they differ from run to run.
fn summary_without_times(stdout: &[u8]) -> Vec<String> {
    String::from_utf8_lossy(stdout)
        .lines()
        .map(|l| {
            // Cells 6..9: first plan s, median s, mean s.
            let c: Vec<&str> = l.split('|').collect();
            if c.len() > 9 {
                [&c[..6], &c[9..]].concat().join("|")
            } else {
                l.to_string()
            }
        })
        .collect()
}

#[test]
fn shards_are_disjoint_their_merge_is_the_unsharded_sweep_and_each_resumes() {
    let whole = scratch("unsharded.jsonl");
    let o = trlb_s(&shard_sweep_args(&whole, None));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let expected = outcomes(&whole);
    assert_eq!(expected.len(), 24);

    let mut union = std::collections::BTreeMap::new();
    let mut parts = Vec::new();
    for i in 1..=3 {
        let part = scratch(&format!("shard{i}.jsonl"));
        let shard = format!("{i}/3");
        let o = trlb_s(&shard_sweep_args(&part, Some(&shard)));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let got = outcomes(&part);
        assert!(
            !got.is_empty() && got.len() < 24,
            "shard {shard}: {} runs",
            got.len()
        );
        for (k, v) in got {
            assert!(union.insert(k.clone(), v).is_none(), "{k:?} in two shards");
        }
        for r in lines(&part) {
            assert!(
                r["host"].as_str().is_some_and(|h| !h.is_empty()),
                "host recorded: {r}"
            );
        }
        // A shard resumes on its own file: nothing to redo.
        let mut resume = shard_sweep_args(&part, Some(&shard));
        resume.push("--resume".into());
        let before = std::fs::read(&part).unwrap();
        let o = trlb_s(&resume);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(
            std::fs::read(&part).unwrap(),
            before,
            "a finished shard adds nothing"
        );
        parts.push(part);
    }
    assert_eq!(
        union, expected,
        "the shards' union is the sweep, with the same outcomes"
    );

    let merged = scratch("merged.jsonl");
    let mut args = vec![
        "bench".to_string(),
        "-q".into(),
        "--merge".into(),
        merged.display().to_string(),
    ];
    args.extend(parts.iter().map(|p| p.display().to_string()));
    let o = trlb_s(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(outcomes(&merged), expected);
    let o_whole = trlb(&["bench", "-o", whole.to_str().unwrap()]);
    assert_eq!(
        summary_without_times(&o.stdout),
        summary_without_times(&o_whole.stdout)
    );

    // Bad shard arguments are refused before anything runs.
    for bad in ["0/3", "4/3", "1/0", "2"] {
        let o = trlb_s(&shard_sweep_args(&scratch("badshard.jsonl"), Some(bad)));
        assert_eq!(o.status.code(), Some(2), "--shard {bad}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("--shard: expected I/N"));
    }
}

#[test]
fn merge_drops_a_torn_line_and_a_repeated_key_and_refuses_a_foreign_file() {
    let (a, b) = (scratch("merge-a.jsonl"), scratch("merge-b.jsonl"));
    for (p, s) in [(&a, "1/2"), (&b, "2/2")] {
        let o = trlb_s(&shard_sweep_args(p, Some(s)));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let expected: std::collections::BTreeMap<_, _> = outcomes(&a).into_iter().chain(outcomes(&b)).collect();
    let a_text = std::fs::read_to_string(&a).unwrap();
    let first_a = a_text.lines().next().unwrap().to_string();
    // b repeats a's first run and ends with a torn line.
    let mut b_text = std::fs::read_to_string(&b).unwrap();
    b_text.push_str(&first_a);
    b_text.push('\n');
    b_text.push_str(&first_a[..first_a.len() / 2]);
    std::fs::write(&b, &b_text).unwrap();

    let out = scratch("merge-out.jsonl");
    let o = trlb(&[
        "bench",
        "-q",
        "--merge",
        out.to_str().unwrap(),
        a.to_str().unwrap(),
        b.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("dropping an incomplete last line"), "{err}");
    assert!(err.contains("dropping 1 repeated run(s)"), "{err}");
    assert_eq!(outcomes(&out), expected);
    assert_eq!(lines(&out).len(), expected.len(), "every run once");
    assert!(std::fs::read_to_string(&out).unwrap().lines().next() == Some(first_a.as_str()));

    // OUT exists now: refused without --resume or --overwrite; --overwrite redoes it.
    let args = [
        "bench",
        "-q",
        "--merge",
        out.to_str().unwrap(),
        a.to_str().unwrap(),
    ];
    let o = trlb(&args);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let before = std::fs::read(&out).unwrap();

    // A foreign file among the parts: refused, naming it, and OUT is left as it was.
    let foreign = scratch("notes.txt");
    std::fs::write(&foreign, "my notes\n").unwrap();
    let o = trlb(&[
        "bench",
        "-q",
        "--overwrite",
        "--merge",
        out.to_str().unwrap(),
        a.to_str().unwrap(),
        foreign.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!(
            "{}: line 1 is not a trlb bench record",
            foreign.display()
        )),
        "{err}"
    );
    assert_eq!(std::fs::read(&out).unwrap(), before, "OUT untouched");
    // OUT among the parts, and no parts at all, are refused too.
    let o = trlb(&["bench", "--merge", out.to_str().unwrap(), out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let o = trlb(&["bench", "--merge", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
}

/// Sends `signal` (`INT`, `TERM`) to `child` with kill(1).
fn signal(child: &std::process::Child, signal: &str) {
    let sent = std::process::Command::new("kill")
        .args(["-s", signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success(), "kill -s {signal}");
}

#[test]
fn sigint_or_sigterm_during_a_sweep_exits_130_with_whole_records_and_a_resume_completes_it() {
    use std::process::{Command, Stdio};
    for sig in ["INT", "TERM"] {
        let out = scratch(&format!("signalled-{sig}.jsonl"));
        let args = kill_sweep_args(&out);
        let child = Command::new(env!("CARGO_BIN_EXE_trlb"))
            .args(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The sweep takes about a second on 2 jobs: a third of it is done.
        std::thread::sleep(std::time::Duration::from_millis(300));
        signal(&child, sig);
        let o = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(130), "SIG{sig}: {stderr}");
        assert!(stderr.contains("interrupted (SIGINT or SIGTERM)"), "{stderr}");
        // Nothing torn: every line a whole record, none twice; some runs were left to do.
        let (done, _) = keys_once(&out, false);
        assert!(done.len() < 9 * 3 * 6, "SIG{sig} came after the sweep's end");
        // The resume does the rest, each run once.
        let o = trlb(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (keys, _) = keys_once(&out, false);
        assert!(done.is_subset(&keys));
        assert_eq!(keys.len(), 9 * 3 * 6);
        assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), keys.len());
    }
}
