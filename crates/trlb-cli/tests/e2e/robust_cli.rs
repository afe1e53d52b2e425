//! Issue 15, the CLI and file-format findings: output errors never panic, `-o` loses no data
//! (links, FIFOs, devices, an output that is an input, a failed solve), bench keys, the input
//! cap, messages, and specs with repeated keys.

use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::{demo_path, stderr};

const TRLB: &str = env!("CARGO_BIN_EXE_trlb");

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trlb-robust-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `trlb ARGS` in `dir`.
fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(TRLB)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("trlb runs")
}

fn assert_no_panic(o: &Output, what: &str) {
    let err = stderr(o);
    assert!(!err.contains("panicked"), "{what}: panicked: {err}");
    assert_ne!(o.status.code(), Some(101), "{what}: exit 101 is a panic: {err}");
}

/// Runs `trlb ARGS` with standard output a pipe whose reader is already closed, as after
/// `| head -c1` has exited (closed beforehand, so no write can slip into the pipe's buffer).
fn run_with_closed_stdout(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    Command::new(TRLB)
        .args(args)
        .stdin(Stdio::null())
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .expect("trlb runs")
}

#[test]
fn a_closed_standard_output_ends_quietly_with_141() {
    let demo = demo_path();
    for args in [
        vec!["solve", demo.to_str().unwrap()],
        vec!["generate", "discs:n=500"],
        vec!["inspect", demo.to_str().unwrap()],
        vec!["--help"],
    ] {
        let o = run_with_closed_stdout(&args);
        assert_no_panic(&o, &format!("{args:?}"));
        assert_eq!(o.status.code(), Some(141), "{args:?}: {}", stderr(&o));
        assert!(
            !stderr(&o).contains("standard output"),
            "{args:?}: a closed pipe is not an error to report: {}",
            stderr(&o)
        );
    }
}

#[test]
fn a_full_disk_is_exit_3_and_a_full_stderr_changes_nothing() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let demo = demo_path();
    let o = Command::new(TRLB)
        .args(["inspect", demo.to_str().unwrap()])
        .stdout(full())
        .output()
        .unwrap();
    assert_no_panic(&o, "inspect > /dev/full");
    assert_eq!(o.status.code(), Some(3));
    assert!(
        stderr(&o).contains("trlb: cannot write to standard output: No space left on device"),
        "{}",
        stderr(&o)
    );
    // A message that cannot be written: the exit code still tells what happened.
    let o = Command::new(TRLB)
        .args(["inspect", "no-such-file.json"])
        .stderr(full())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = Command::new(TRLB)
        .args(["solve", demo.to_str().unwrap()])
        .stdout(full())
        .stderr(full())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3));
    // -o /dev/full writes the device directly (no rename over it) and fails as a full disk.
    let o = Command::new(TRLB)
        .args(["generate", "discs:n=3", "-o", "/dev/full"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("/dev/full: cannot write: No space left on device"),
        "{}",
        stderr(&o)
    );
    use std::os::unix::fs::FileTypeExt;
    let node = std::fs::symlink_metadata("/dev/full").unwrap();
    assert!(node.file_type().is_char_device(), "/dev/full is still a device");
}

#[test]
fn output_through_a_symlink_replaces_its_target_and_keeps_the_link() {
    let d = scratch("symlink");
    std::fs::write(d.join("target.json"), "old").unwrap();
    symlink("target.json", d.join("link.json")).unwrap();
    let o = run_in(&d, &["generate", "discs:n=4", "-o", "link.json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let meta = std::fs::symlink_metadata(d.join("link.json")).unwrap();
    assert!(meta.file_type().is_symlink(), "the link was replaced by a file");
    let text = std::fs::read_to_string(d.join("target.json")).unwrap();
    assert!(text.contains("trlb-instance/1"), "{text}");
    let names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("tmp-trlb"))
        .collect();
    assert!(names.is_empty(), "temporary files left: {names:?}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn output_to_a_fifo_or_dev_stdout_is_written_directly() {
    let d = scratch("fifo");
    let fifo = d.join("pipe");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let o = run_in(&d, &["generate", "discs:n=3", "-o", "pipe"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = reader.join().unwrap();
    assert!(text.contains("trlb-instance/1"), "{text}");
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(),
        "the FIFO was replaced"
    );
    // Standard output is a pipe here: /dev/stdout leads to it.
    let o = run_in(&d, &["generate", "discs:n=3", "-o", "/dev/stdout"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("trlb-instance/1"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_output_that_is_an_input_is_refused_and_left_intact() {
    let d = scratch("same-file");
    std::fs::copy(demo_path(), d.join("d.json")).unwrap();
    std::fs::hard_link(d.join("d.json"), d.join("hard.json")).unwrap();
    symlink("d.json", d.join("pic.svg")).unwrap();
    let arrangement = |r: f64, x: f64| {
        format!(
            r#"{{"Object_Radius": {r}, "Object_Shape": "disc", "Workspace_Height": 100, "Workspace_Width": 100, "point_list": [[{x}, 10], [30, 50]]}}"#
        )
    };
    std::fs::write(d.join("s.json"), arrangement(5.0, 10.0)).unwrap();
    std::fs::write(d.join("g.json"), arrangement(5.0, 80.0)).unwrap();
    let original = std::fs::read(d.join("d.json")).unwrap();
    let cases: [&[&str]; 7] = [
        &["solve", "d.json", "-o", "d.json"],
        &["solve", "d.json", "-o", "hard.json"],
        &["convert", "hard.json", "-o", "d.json"],
        &["convert", "s.json+g.json", "-o", "s.json"],
        &["convert", "s.json+g.json", "-o", "g.json"],
        &["render", "d.json", "-o", "pic.svg"],
        &["bench", "d.json", "-o", "d.json", "--overwrite", "-q"],
    ];
    for args in cases {
        let o = run_in(&d, args);
        assert_no_panic(&o, &format!("{args:?}"));
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("refusing to overwrite an input"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
    assert_eq!(std::fs::read(d.join("d.json")).unwrap(), original);
    assert!(
        std::fs::read_to_string(d.join("s.json"))
            .unwrap()
            .contains("point_list")
    );
    // A different file is fine.
    let o = run_in(&d, &["convert", "s.json+g.json", "-o", "pair.json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_failed_solve_says_that_the_old_output_was_kept() {
    let d = scratch("stale");
    std::fs::copy(demo_path(), d.join("d.json")).unwrap();
    std::fs::write(d.join("old.json"), "an earlier plan").unwrap();
    let o = run_in(
        &d,
        &["solve", "d.json", "--max-expansions", "0", "-o", "old.json"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no plan: ")
            && stderr(&o).contains("; old.json was not written and still holds an earlier file"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(d.join("old.json")).unwrap(),
        "an earlier plan"
    );
    // Without an earlier file there is nothing to warn about.
    let o = run_in(
        &d,
        &["solve", "d.json", "--max-expansions", "0", "-o", "new.json"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(!stderr(&o).contains("was not written"), "{}", stderr(&o));
    assert!(!d.join("new.json").exists());
    let _ = std::fs::remove_dir_all(&d);
}

fn records(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn bench_keys_runs_by_content_and_refuses_repeated_seeds() {
    let d = scratch("bench-keys");
    // Two different instances with the same name, in different folders with the same name.
    std::fs::create_dir_all(d.join("a")).unwrap();
    std::fs::create_dir_all(d.join("b")).unwrap();
    let demo = std::fs::read_to_string(demo_path()).unwrap();
    let one = trlb_io::instance_from_json(&demo).unwrap();
    let mut objects = one.objects().to_vec();
    objects.truncate(objects.len() - 1);
    let other = trlb::Instance::new(one.name().map(str::to_string), one.workspace(), objects).unwrap();
    std::fs::write(d.join("a/i.json"), trlb_io::instance_to_json(&one)).unwrap();
    std::fs::write(d.join("b/i.json"), trlb_io::instance_to_json(&other)).unwrap();
    let base = ["--time-limit", "5", "-q", "-o", "runs.jsonl"];
    let mut args = vec!["bench", "a/i.json", "b/i.json", "a/i.json"];
    args.extend(base);
    let o = run_in(&d, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let recs = records(&d.join("runs.jsonl"));
    assert_eq!(recs.len(), 2, "both instances run, the repeated file once");
    assert_ne!(recs[0]["instance_hash"], recs[1]["instance_hash"]);
    assert_eq!(recs[0]["instance"], recs[1]["instance"], "same name");
    assert!(!stderr(&o).contains("already in"), "a fresh file: {}", stderr(&o));
    assert!(stderr(&o).contains("1 runs repeat an instance"), "{}", stderr(&o));
    // Resuming does nothing more, and says why.
    args.push("--resume");
    let o = run_in(&d, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("2 runs already in runs.jsonl: skipped"),
        "{}",
        stderr(&o)
    );
    assert_eq!(records(&d.join("runs.jsonl")).len(), 2);
    // Repeated seeds are refused rather than silently made one run.
    let mut args = vec!["bench", "a/i.json", "--seeds", "0,0"];
    args.extend(base);
    let last = args.len() - 1;
    args[last] = "seeds.jsonl";
    let o = run_in(&d, &args);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--seeds: seed 0 is given twice in \"0,0\""),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("seeds.jsonl").exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn endless_input_is_cut_at_the_cap() {
    let t0 = Instant::now();
    let o = run_in(Path::new("/"), &["inspect", "/dev/zero"]);
    assert_no_panic(&o, "inspect /dev/zero");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(&format!(
            "/dev/zero: input is longer than the limit of {} bytes",
            trlb_io::MAX_FILE_BYTES
        )),
        "{}",
        stderr(&o)
    );
    assert!(t0.elapsed() < Duration::from_secs(60), "{:?}", t0.elapsed());
}

#[test]
fn messages_are_short_words_and_a_bom_is_accepted() {
    let d = scratch("messages");
    let mut bom = b"\xef\xbb\xbf".to_vec();
    bom.extend(std::fs::read(demo_path()).unwrap());
    std::fs::write(d.join("bom.json"), bom).unwrap();
    let o = run_in(&d, &["inspect", "bom.json"]);
    assert!(o.status.success(), "{}", stderr(&o));

    let o = run_in(&d, &["generate", "discs:n=3:width=1e-300"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("width=1e-300") && err.contains("radius 6.5147001587056e-150"),
        "{err}"
    );
    let longest = err
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .map(str::len)
        .max()
        .unwrap();
    assert!(longest <= 20, "a {longest}-character number: {err}");

    std::fs::write(d.join("existing.json"), "{}").unwrap();
    let o = run_in(
        &d,
        &["generate", "discs:n=3", "--count", "3", "-o", "existing.json"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "existing.json: --count 3 writes one file per instance into a folder, but this is an existing file"
        ),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("os error"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn control_characters_in_a_name_give_well_formed_svg() {
    let d = scratch("svg-name");
    let demo = std::fs::read_to_string(demo_path()).unwrap();
    let inst = trlb_io::instance_from_json(&demo).unwrap();
    let named = trlb::Instance::new(
        Some("bell\u{7} esc\u{1b}[1m <&>".to_string()),
        inst.workspace(),
        inst.objects().to_vec(),
    )
    .unwrap();
    std::fs::write(d.join("n.json"), trlb_io::instance_to_json(&named)).unwrap();
    let o = run_in(&d, &["solve", "n.json", "-o", "plan.json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for args in [
        vec!["render", "n.json", "-o", "i.svg"],
        vec!["render", "n.json", "plan.json", "-o", "g.svg"],
    ] {
        let o = run_in(&d, &args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let svg = std::fs::read_to_string(d.join(args.last().unwrap())).unwrap();
        let bad: Vec<char> = svg
            .chars()
            .filter(|&c| c < ' ' && !matches!(c, '\t' | '\n' | '\r'))
            .collect();
        assert!(bad.is_empty(), "{args:?}: characters XML 1.0 forbids: {bad:?}");
        // resvg's XML parser is strict: a picture it reads is well-formed.
        let png = d.join("check.png");
        let o = run_in(&d, &["render", "n.json", "-o", png.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn repeated_or_empty_generator_keys_are_refused() {
    let d = scratch("spec-keys");
    for (spec, want) in [
        (
            "discs:n=5:n=6",
            "invalid generator spec: n is given twice in \"discs:n=5:n=6\"",
        ),
        (
            "polygons:n=3:shapes=",
            "invalid generator spec: shapes= has no value in \"polygons:n=3:shapes=\"",
        ),
        (
            "discs:n=5:density=0.3:density=0.4",
            "invalid generator spec: density is given twice",
        ),
    ] {
        let o = run_in(&d, &["generate", spec]);
        assert_eq!(o.status.code(), Some(2), "{spec}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{spec}: {}", stderr(&o));
        let o = run_in(&d, &["bench", spec, "-q", "-o", "b.jsonl"]);
        assert_eq!(o.status.code(), Some(2), "bench {spec}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "bench {spec}: {}", stderr(&o));
    }
    assert!(!d.join("b.jsonl").exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn large_renders_are_bounded_and_say_so() {
    let d = scratch("render-bounds");
    std::fs::copy(demo_path(), d.join("d.json")).unwrap();
    let o = run_in(&d, &["solve", "d.json", "-o", "plan.json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // 2,000 actions: the plan's actions over and over (drawn even though it is not valid).
    let mut plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("plan.json")).unwrap()).unwrap();
    let actions = plan["actions"].as_array().unwrap().clone();
    let long: Vec<serde_json::Value> = actions.iter().cycle().take(2000).cloned().collect();
    plan["actions"] = serde_json::Value::Array(long);
    std::fs::write(d.join("long.json"), plan.to_string()).unwrap();
    let t0 = Instant::now();
    let o = run_in(&d, &["render", "d.json", "long.json", "-o", "long.gif"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "long.gif: a GIF of 2000 actions of 5 objects at 8 frames per action is 16001 frames x (5 objects + 15) = 320020 units of drawing; the limit is 250000 (about 30 s)"
        ),
        "{}",
        stderr(&o)
    );
    assert!(
        t0.elapsed() < Duration::from_secs(20),
        "refused late: {:?}",
        t0.elapsed()
    );
    assert!(!d.join("long.gif").exists());

    // A grid of a 20,000-object plan: 2 panels, not 36.
    let o = run_in(&d, &["generate", "lattice:n=20000", "-o", "l.json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let inst: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("l.json")).unwrap()).unwrap();
    let moves: Vec<serde_json::Value> = inst["objects"].as_array().unwrap()[..5]
        .iter()
        .map(|o| serde_json::json!({"object": o["id"], "to": o["goal"], "kind": "goal"}))
        .collect();
    std::fs::write(
        d.join("lp.json"),
        serde_json::json!({"format": "trlb-plan/1", "actions": moves}).to_string(),
    )
    .unwrap();
    let o = run_in(&d, &["render", "l.json", "lp.json", "-o", "l.svg"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout)
            .contains("grid of 2 steps of 5; at most 2 panels for 20000 objects"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let _ = std::fs::remove_dir_all(&d);
}
