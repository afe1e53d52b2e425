//! Every code example of `README.md` and `docs/*.md` runs (issue 31), so a changed default
//! or message cannot leave a document behind. The rules, by the fenced block's language
//! (the first word after the backticks; more words are options):
//!
//! - `console`: a transcript. Each `$ COMMAND` line (continued by a trailing `\`) runs in
//!   `bash` with the built `trlb` first on the `PATH`; the lines up to the next `$` are its
//!   output (standard output and error as one stream), compared line by line: `...` alone
//!   on a line stands for any number of lines, `...` inside a line for any text. A last
//!   output line `[exit N]` says the command exits with N (otherwise it must exit 0).
//! - `sh` / `bash`: a script run with `set -e`: it must exit 0; its output is not compared.
//! - `json`: must parse; a `trlb-instance/1` file must also load. With `file=NAME` the block
//!   is written to NAME for later blocks; with `output-of=NAME` it must equal the file NAME
//!   that an earlier block wrote, but for the values of `time_s` and `peak_rss_bytes`.
//! - `python` / `pycon`: run by the Python suite (`crates/trlb-py/tests/test_docs.py`).
//! - `rust`: README.md's, as doctests of trlb-io (`crates/trlb-io/src/lib.rs`).
//! - `text`: not code (syntax summaries, sample output); never run.
//!
//! The option `no-run` shows a block without running it (installs, long sweeps,
//! placeholders such as `INSTANCE`). The blocks of one document run in order in one fresh
//! folder holding links to the checkout's `examples/` and `tests/`, so a later block can
//! read what an earlier one wrote.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The checkout's root.
fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// README.md and every `docs/*.md`.
fn documents() -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    docs.insert(0, root().join("README.md"));
    docs
}

/// A fenced block: where it starts (1-based line of the fence), its language, options, body.
pub struct Block {
    pub line: usize,
    pub lang: String,
    pub options: Vec<String>,
    pub body: Vec<String>,
}

/// The fenced blocks of a Markdown text (fences of three or more backticks, indented in list items).
pub fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    // The open block and its fence's indentation (a block inside a list item is indented).
    let mut open: Option<(Block, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        let indent = line.len() - line.trim_start().len();
        let fence = line.trim_start().starts_with("```");
        match (&mut open, fence) {
            (None, true) => {
                let mut words = line.trim_start().trim_start_matches('`').split_whitespace();
                let block = Block {
                    line: i + 1,
                    lang: words.next().unwrap_or("").to_string(),
                    options: words.map(str::to_string).collect(),
                    body: Vec::new(),
                };
                open = Some((block, indent));
            }
            (Some(_), true) => out.push(open.take().unwrap().0),
            (Some((b, at)), false) => b.body.push(line.get(*at..).unwrap_or("").to_string()),
            (None, false) => {}
        }
    }
    assert!(open.is_none(), "a fenced block is not closed");
    out
}

impl Block {
    /// The value of the option `key=VALUE`, if given.
    fn option(&self, key: &str) -> Option<&str> {
        self.options
            .iter()
            .find_map(|o| o.strip_prefix(key).and_then(|v| v.strip_prefix('=')))
    }
}

/// Keys whose values differ from run to run (times, memory): any value matches.
const VOLATILE: [&str; 2] = ["time_s", "peak_rss_bytes"];

/// The documented JSON `want` and a written file `got` are equal but for [`VOLATILE`] values.
fn same_json(want: &serde_json::Value, got: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (want, got) {
        (Value::Object(a), Value::Object(b)) => {
            a.len() == b.len()
                && a.iter().all(|(k, v)| {
                    b.get(k)
                        .is_some_and(|w| VOLATILE.contains(&k.as_str()) || same_json(v, w))
                })
        }
        (Value::Array(a), Value::Array(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(v, w)| same_json(v, w))
        }
        _ => want == got,
    }
}

/// One `$ COMMAND` of a transcript and what it prints.
struct Step {
    command: String,
    expected: Vec<String>,
    exit: i32,
}

fn transcript(body: &[String]) -> Vec<Step> {
    let mut steps: Vec<Step> = Vec::new();
    let mut lines = body.iter();
    while let Some(line) = lines.next() {
        if let Some(cmd) = line.strip_prefix("$ ") {
            let mut command = cmd.to_string();
            while command.ends_with('\\') {
                command.pop();
                command.push('\n');
                command.push_str(lines.next().expect("a continued command goes on"));
            }
            steps.push(Step {
                command,
                expected: Vec::new(),
                exit: 0,
            });
        } else {
            let step = steps.last_mut().expect("a transcript starts with `$ `");
            match line.strip_prefix("[exit ").and_then(|l| l.strip_suffix(']')) {
                Some(code) => step.exit = code.parse().expect("[exit N]"),
                None => step.expected.push(line.trim_end().to_string()),
            }
        }
    }
    steps
}

/// Does `got` match the pattern line `want` (`...` inside it: any text)?
fn line_matches(want: &str, got: &str) -> bool {
    let parts: Vec<&str> = want.split("...").collect();
    if parts.len() == 1 {
        return want == got;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !got.starts_with(first) || !got[first.len()..].ends_with(last) || got.len() < first.len() + last.len()
    {
        return false;
    }
    let mut rest = &got[first.len()..got.len() - last.len()];
    for p in &parts[1..parts.len() - 1] {
        match rest.find(p) {
            Some(at) => rest = &rest[at + p.len()..],
            None => return false,
        }
    }
    true
}

/// Does the output `got` match the expected lines (`...` alone: any number of lines)?
fn output_matches(want: &[String], got: &[&str]) -> bool {
    match want.split_first() {
        None => got.is_empty(),
        Some((w, rest)) if w == "..." => (0..=got.len()).any(|k| output_matches(rest, &got[k..])),
        Some((w, rest)) => !got.is_empty() && line_matches(w, got[0]) && output_matches(rest, &got[1..]),
    }
}

/// A fresh folder for one document's blocks, with links to the checkout's inputs.
fn workdir(doc: &Path) -> PathBuf {
    let name = doc.file_stem().unwrap().to_string_lossy();
    let d = std::env::temp_dir().join(format!("trlb-docs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for linked in ["examples", "tests"] {
        std::os::unix::fs::symlink(root().join(linked).canonicalize().unwrap(), d.join(linked)).unwrap();
    }
    d
}

/// Runs `script` in `bash` in `dir` with the built `trlb` first on the PATH; exit code and
/// the output (standard error folded into standard output).
fn bash(dir: &Path, script: &str) -> (i32, String) {
    let bin = Path::new(env!("CARGO_BIN_EXE_trlb"))
        .parent()
        .unwrap()
        .to_path_buf();
    let path = std::env::join_paths(std::iter::once(bin).chain(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    )))
    .unwrap();
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!("exec 2>&1\n{script}"))
        .current_dir(dir)
        .env("PATH", path)
        .output()
        .expect("bash runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

/// Runs one block; the failures, each naming the block.
fn run_block(doc: &str, dir: &Path, b: &Block) -> Vec<String> {
    let at = format!("{doc}:{}", b.line);
    let mut failures = Vec::new();
    match b.lang.as_str() {
        "console" => {
            for step in transcript(&b.body) {
                let (code, out) = bash(dir, &step.command);
                let got: Vec<&str> = out.lines().map(str::trim_end).collect();
                if code != step.exit || !output_matches(&step.expected, &got) {
                    failures.push(format!(
                        "{at}: `$ {}` exited {code} (documented: {}) and printed:\n{out}documented:\n{}\n",
                        step.command,
                        step.exit,
                        step.expected.join("\n")
                    ));
                }
            }
        }
        "sh" | "bash" => {
            let (code, out) = bash(dir, &format!("set -e\n{}", b.body.join("\n")));
            if code != 0 {
                failures.push(format!("{at}: the script exited {code}:\n{out}"));
            }
        }
        "json" => {
            let text = b.body.join("\n") + "\n";
            let value = match serde_json::from_str::<serde_json::Value>(&text) {
                Err(e) => return vec![format!("{at}: not JSON: {e}")],
                Ok(v) => v,
            };
            if value["format"] == "trlb-instance/1"
                && let Err(e) = trlb_io::instance_from_json(&text)
            {
                failures.push(format!("{at}: the instance does not load: {e}"));
            }
            if let Some(name) = b.option("file") {
                std::fs::write(dir.join(name), &text).unwrap();
            }
            if let Some(name) = b.option("output-of") {
                let written = std::fs::read_to_string(dir.join(name)).unwrap_or_default();
                match serde_json::from_str::<serde_json::Value>(&written) {
                    Ok(got) if same_json(&value, &got) => {}
                    _ => failures.push(format!("{at}: {name} is not the documented file; it holds:\n{written}")),
                }
            }
        }
        "rust" if doc == "README.md" => {}
        "python" | "pycon" | "text" => {}
        other => failures.push(format!(
            "{at}: a block of language {other:?}: use console, sh, json, python, pycon, rust (README.md) or text"
        )),
    }
    failures
}

#[test]
fn every_code_example_of_the_docs_runs_and_prints_what_the_docs_say() {
    let mut failures = Vec::new();
    let mut ran = 0;
    for doc in documents() {
        let name = doc.strip_prefix(root()).unwrap().display().to_string();
        let text = std::fs::read_to_string(&doc).unwrap();
        let dir = workdir(&doc);
        for b in blocks(&text) {
            if b.options.iter().any(|o| o == "no-run") {
                continue;
            }
            ran += 1;
            failures.extend(run_block(&name, &dir, &b));
        }
        std::fs::remove_dir_all(&dir).ok();
    }
    assert!(ran >= 10, "only {ran} blocks ran");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn transcripts_match_with_ellipses() {
    let want = |s: &str| s.lines().map(str::to_string).collect::<Vec<_>>();
    assert!(output_matches(
        &want("a ... c\n...\nz"),
        &["a b c", "x", "y", "z"]
    ));
    assert!(output_matches(&want("a ... c"), &["a  c"]));
    assert!(!output_matches(&want("a ... c"), &["a b d"]));
    assert!(!output_matches(&want("a"), &["a", "b"]));
    assert!(line_matches("t: ... s, ... MiB", "t: 0.3 s, 6.0 MiB"));
    assert!(!line_matches("ab...ba", "aba"));
    let steps = transcript(&want("$ trlb x \\\n  --y\nout\n[exit 1]\n$ trlb z"));
    assert_eq!(steps.len(), 2);
    assert_eq!(steps[0].command, "trlb x \n  --y");
    assert_eq!(
        (steps[0].expected.clone(), steps[0].exit),
        (vec!["out".to_string()], 1)
    );
}
