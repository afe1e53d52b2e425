//! The bad-input corpus (`tests/bad-input/`, issue 10): every file of `cases.txt` run through
//! the binary must give its exit code and its exact stderr substring, on one line, quickly and
//! without a panic. Also two generated cases that are too big to commit: an instance of
//! one object over the object limit and a file over the size limit.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const TRLB: &str = env!("CARGO_BIN_EXE_trlb");

/// Any single bad input must be refused within this (a hang is a bug).
const DEADLINE: Duration = Duration::from_secs(20);

fn corpus() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/bad-input"))
}

/// Runs `trlb ARGS` in `dir`, killing it after [`DEADLINE`].
fn run(dir: &Path, args: &[&str]) -> (Output, Duration) {
    let t0 = Instant::now();
    let mut child = Command::new(TRLB)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn trlb");
    loop {
        if child.try_wait().expect("wait").is_some() {
            break;
        }
        if t0.elapsed() > DEADLINE {
            let _ = child.kill();
            let _ = child.wait();
            panic!("trlb {args:?} did not finish within {DEADLINE:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    (child.wait_with_output().expect("output"), t0.elapsed())
}

/// One line of `cases.txt`: `COMMAND EXIT INSTANCE [PLAN] | EXPECTED STDERR SUBSTRING`.
struct Case {
    line: usize,
    command: String,
    exit: i32,
    files: Vec<String>,
    expected: String,
}

fn cases() -> Vec<Case> {
    let text = std::fs::read_to_string(corpus().join("cases.txt")).expect("cases.txt");
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|(i, l)| {
            let (head, expected) = l
                .split_once(" | ")
                .unwrap_or_else(|| panic!("cases.txt:{}: no ' | '", i + 1));
            let mut words = head.split_whitespace();
            let command = words.next().expect("command").to_string();
            let exit = words.next().and_then(|e| e.parse().ok()).expect("exit code");
            Case {
                line: i + 1,
                command,
                exit,
                files: words.map(str::to_string).collect(),
                expected: expected.to_string(),
            }
        })
        .collect()
}

fn assert_refused(out: &Output, took: Duration, exit: i32, expected: &str, what: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(exit),
        "{what}: exit code; stderr: {stderr}"
    );
    assert!(
        stderr.contains(expected),
        "{what}: stderr does not contain {expected:?}:\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{what}: panicked:\n{stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "{what}: the message must be one line:\n{stderr}"
    );
    assert!(took < DEADLINE, "{what}: took {took:?}");
}

#[test]
fn every_corpus_case_gives_its_exit_code_and_message() {
    let dir = corpus();
    let cases = cases();
    assert!(cases.len() >= 40, "only {} cases", cases.len());
    let mut used = std::collections::BTreeSet::new();
    for c in &cases {
        for f in &c.files {
            for part in f.split('+') {
                used.insert(part.to_string());
            }
        }
        let mut args: Vec<&str> = vec![&c.command];
        args.extend(c.files.iter().map(String::as_str));
        if c.command == "solve" && !c.files.iter().any(|f| f == "--time-limit") {
            args.extend(["--time-limit", "2"]);
        }
        let (out, took) = run(&dir, &args);
        let what = format!("cases.txt:{} (trlb {})", c.line, args.join(" "));
        assert_refused(&out, took, c.exit, &c.expected, &what);
    }
    // Every committed file is exercised (the two good files included, as partners).
    for entry in std::fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if name.ends_with(".json") {
            assert!(used.contains(&name), "{name} is in the corpus but in no case");
        }
    }
}

#[test]
fn the_good_partners_are_good() {
    // The plan cases are only meaningful if good.json and plan-good.json are accepted.
    let (out, _) = run(&corpus(), &["check", "good.json", "plan-good.json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (out, _) = run(&corpus(), &["solve", "good.json", "--time-limit", "5"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trlb-bad-input-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn an_instance_over_the_object_limit_is_refused_quickly_with_the_limit() {
    let dir = scratch("huge");
    let path = dir.join("huge.json");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    writeln!(
        f,
        r#"{{"format": "trlb-instance/1", "workspace": {{"width": 1000, "height": 1000}}, "objects": ["#
    )
    .unwrap();
    let n = trlb::MAX_OBJECTS + 1;
    for i in 0..n {
        // A grid of tiny discs, 400 a row: a feasible instance but for its size.
        let (x, y) = (1.0 + (i % 400) as f64 * 2.5, 1.0 + (i / 400) as f64 * 2.5);
        let sep = if i + 1 < n { "," } else { "" };
        writeln!(
            f,
            r#"{{"id": {i}, "shape": {{"kind": "disc", "radius": 0.5}}, "start": [{x}, {y}], "goal": [{x}, {y}]}}{sep}"#
        )
        .unwrap();
    }
    writeln!(f, "]}}").unwrap();
    drop(f);
    for cmd in ["inspect", "solve"] {
        let (out, took) = run(&dir, &[cmd, "huge.json"]);
        assert_refused(
            &out,
            took,
            2,
            &format!(
                "huge.json: invalid instance: instance has {n} objects; the limit is {}",
                n - 1
            ),
            &format!("trlb {cmd} huge.json"),
        );
        assert!(took < Duration::from_secs(10), "{cmd} took {took:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_enormous_file_is_refused_before_reading() {
    let dir = scratch("enormous");
    let path = dir.join("enormous.json");
    // Sparse: no disk space used, but its length is over the limit.
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(trlb_io::MAX_FILE_BYTES + 1).unwrap();
    drop(f);
    let expected = format!(
        "enormous.json: file is {} bytes; the limit is {}",
        trlb_io::MAX_FILE_BYTES + 1,
        trlb_io::MAX_FILE_BYTES
    );
    for args in [
        vec!["inspect", "enormous.json"],
        vec!["solve", "enormous.json"],
        vec!["check", "enormous.json", "plan.json"],
    ] {
        let (out, took) = run(&dir, &args);
        assert_refused(&out, took, 2, &expected, &format!("trlb {args:?}"));
        assert!(took < Duration::from_secs(5), "{args:?} took {took:?}");
    }
    // The same limit for a plan file.
    std::fs::write(
        dir.join("good.json"),
        std::fs::read(corpus().join("good.json")).unwrap(),
    )
    .unwrap();
    let plan = dir.join("plan.json");
    let f = std::fs::File::create(&plan).unwrap();
    f.set_len(trlb_io::MAX_FILE_BYTES + 1).unwrap();
    drop(f);
    let (out, took) = run(&dir, &["check", "good.json", "plan.json"]);
    let expected = format!("plan.json: file is {} bytes", trlb_io::MAX_FILE_BYTES + 1);
    assert_refused(&out, took, 2, &expected, "check with an enormous plan");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_comb_polygon_converts_quickly_and_every_reading_command_keeps_its_time_limit() {
    // Issue 31: a comb (a base edge, then teeth alternating high and low, every edge's box
    // spanning the height) made the grid-based simplicity test quadratic (100,000 vertices:
    // 14.9 s); 30,000 keep this test short in debug builds.
    let dir = scratch("comb");
    let k = 30_000 - 2;
    let mut pts = vec![[0.0, 0.0], [1.0, 0.0]];
    pts.extend(
        (0..k)
            .rev()
            .map(|i| [i as f64 / k as f64, if i % 2 == 1 { 1.0 } else { 0.01 }]),
    );
    let points: Vec<String> = pts.iter().map(|p| format!("[{}, {}]", p[0], p[1])).collect();
    std::fs::write(
        dir.join("comb.json"),
        format!(
            r#"{{"format": "trlb-instance/1", "workspace": {{"width": 10, "height": 10}}, "objects": [{{"id": 0, "shape": {{"kind": "polygon", "points": [{}]}}, "start": [3, 3, 0], "goal": [7, 7, 0]}}]}}"#,
            points.join(", ")
        ),
    )
    .unwrap();
    let (out, took) = run(&dir, &["convert", "comb.json", "-o", "out.json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(took < DEADLINE, "{took:?}");
    for cmd in [
        vec!["convert", "comb.json", "-o", "late.json"],
        vec!["inspect", "comb.json"],
        vec!["check", "comb.json", "missing-plan.json"],
    ] {
        let mut args = cmd.clone();
        args.extend(["--time-limit", "0.001"]);
        let (out, took) = run(&dir, &args);
        assert_refused(
            &out,
            took,
            1,
            "trlb: stopped: time limit hit while reading and validating the instance (0.001 s limit",
            &format!("trlb {}", args.join(" ")),
        );
    }
    assert!(!dir.join("late.json").exists());
    std::fs::remove_dir_all(&dir).ok();
}
