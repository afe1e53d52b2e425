//! Everything `trlb` writes: standard output and standard error without panics, and output
//! files (`-o`) without data loss.
//!
//! - Standard output: a reader that went away (`trlb solve x | head -c1`) ends the command
//!   quietly with [`BROKEN_PIPE_EXIT`], the status a shell reports for a tool killed by
//!   `SIGPIPE`; any other write error (a full disk) is exit 3 with a message.
//! - Standard error: messages are best effort; when it cannot take them (`2> /dev/full`) they
//!   are dropped and the exit code alone tells the outcome.
//! - Files: see [`write_bytes`] (symbolic links, FIFOs and devices) and [`refuse_inputs`]
//!   (an output that is one of the inputs).

use std::fmt::Display;
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

use crate::Failure;

/// Exit status when standard output (or an output FIFO) is closed by its reader: 128 + 13
/// (`SIGPIPE`), what a shell shows for other tools in the same place.
pub const BROKEN_PIPE_EXIT: u8 = 141;

/// Most symbolic links followed from one `-o` path (the kernel's own limit is 40).
const MAX_LINKS: usize = 40;

/// Writes a line to standard error, ignoring errors: a message that cannot be shown must not
/// turn into a panic or change the outcome.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// The failure for an error while writing a stream: a closed pipe is quiet (no message),
/// anything else is an internal failure (exit 3) naming `what`.
fn stream_failure(what: &str, e: std::io::Error) -> Failure {
    if e.kind() == ErrorKind::BrokenPipe {
        Failure {
            code: BROKEN_PIPE_EXIT,
            message: String::new(),
        }
    } else {
        Failure {
            code: 3,
            message: format!("cannot write to {what}: {e}"),
        }
    }
}

/// Writes `text` to standard output and flushes it.
pub fn stdout(text: impl Display) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    write!(out, "{text}")
        .and_then(|()| out.flush())
        .map_err(|e| stream_failure("standard output", e))
}

/// [`stdout`] with a newline.
pub fn stdout_line(text: impl Display) -> Result<(), Failure> {
    stdout(format_args!("{text}\n"))
}

/// The files an `INSTANCE` argument reads: the file itself, or both files of
/// `START.json+GOAL.json` (split as [`trlb_io::load_instance`] does).
pub fn instance_files(arg: &str) -> Vec<PathBuf> {
    let whole = Path::new(arg);
    if !whole.is_file()
        && let Some((s, g)) = trlb_io::split_pair(arg)
    {
        return vec![PathBuf::from(s), PathBuf::from(g)];
    }
    vec![whole.to_path_buf()]
}

/// The identity of an existing file (device and inode, links followed).
fn identity(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

/// Refuses (exit 2) when `output` is the same file as one of `inputs`: same device and inode,
/// so another name, a hard link or a symbolic link to an input is caught too. Writing it
/// would replace the input with the result (`trlb solve d.json -o d.json`).
pub fn refuse_inputs(output: &Path, inputs: &[PathBuf]) -> Result<(), Failure> {
    let Some(out) = identity(output) else {
        return Ok(());
    };
    match inputs.iter().find(|i| identity(i) == Some(out)) {
        Some(input) => Err(Failure {
            code: 2,
            message: format!(
                "{}: the output is the input file {}: refusing to overwrite an input; write to another file",
                output.display(),
                input.display()
            ),
        }),
        None => Ok(()),
    }
}

/// Where a write through `path` lands, as one comparable path: links followed (a dangling
/// last link too), the folder canonicalised. `None` when the folder does not exist (the
/// write fails on its own with a clearer message).
fn landing(path: &Path) -> Option<PathBuf> {
    let target = resolve_links(path).ok()?;
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(std::fs::canonicalize(dir).ok()?.join(target.file_name()?))
}

/// Refuses (exit 2) two outputs of one command that are the same file (`trlb demo -o p.json
/// --html p.json`, or through a symbolic link or a hard link): the second write would replace
/// the first. `outputs` are `(flag, path)`. Devices and FIFOs (`/dev/null` twice) are allowed:
/// nothing is replaced there.
pub fn refuse_same_outputs(outputs: &[(&str, &Path)]) -> Result<(), Failure> {
    let regular = |p: &Path| std::fs::metadata(p).map_or(true, |m| m.is_file());
    for (k, (second_flag, second)) in outputs.iter().enumerate() {
        for (first_flag, first) in &outputs[..k] {
            let same = match (identity(first), identity(second)) {
                (Some(a), Some(b)) => a == b,
                _ => landing(first).is_some_and(|a| landing(second) == Some(a)),
            };
            if same && regular(first) {
                return Err(Failure {
                    code: 2,
                    message: format!(
                        "{}: the {second_flag} output is the same file as the {first_flag} output {}: one would overwrite the other; give two different files",
                        second.display(),
                        first.display()
                    ),
                });
            }
        }
    }
    Ok(())
}

/// Follows symbolic links from `path` (a dangling last link included) to the path that is
/// not a link: the file a write through `path` must replace.
fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(std::io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links"
    )))
}

/// Writes `text` to `path`: see [`write_bytes`].
pub fn write(path: &Path, text: &str) -> Result<(), Failure> {
    write_bytes(path, text.as_bytes())
}

/// Writes `bytes` to `path` without ever leaving half a file or destroying a link or a device:
///
/// - a regular file (or a new one) is written atomically: a temporary file beside it, named
///   after the whole file name and this process (`plan.json.1234.tmp-trlb`, so neither
///   `plan.json` and `plan.svg` nor two processes writing the same file share one), is
///   written, synced and renamed over it. A reader, or a kill at any moment, sees the old
///   file or the new one, never half;
/// - through a symbolic link, the file the link points to is replaced that way and the link
///   is kept (a dangling link gets its target created);
/// - a FIFO, a character device or a socket (`-o /dev/stdout`, a named pipe) is opened and
///   written directly: renaming a file over a device node would replace the node;
/// - a directory is refused.
///
/// Errors: a full disk is exit 3, a closed FIFO exits quietly like a closed standard output,
/// anything else (no such folder, no permission) is exit 2; all name the path.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    let fail = |e: std::io::Error| match e.kind() {
        ErrorKind::BrokenPipe => stream_failure("", e),
        ErrorKind::StorageFull => Failure {
            code: 3,
            message: format!("{}: cannot write: {e}", path.display()),
        },
        _ => Failure {
            code: 2,
            message: format!("{}: cannot write: {e}", path.display()),
        },
    };
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => {
            return Err(Failure {
                code: 2,
                message: format!("{}: cannot write: is a directory", path.display()),
            });
        }
        Ok(m) if !m.is_file() => {
            let written = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(|mut f| f.write_all(bytes).and_then(|()| f.flush()));
            return written.map_err(fail);
        }
        _ => {}
    }
    let target = resolve_links(path).map_err(fail)?;
    let Some(name) = target.file_name() else {
        return Err(fail(std::io::Error::new(
            ErrorKind::InvalidInput,
            "not a file name",
        )));
    };
    let mut tmp_name = name.to_os_string();
    tmp_name.push(format!(".{}.tmp-trlb", std::process::id()));
    let tmp = target.with_file_name(tmp_name);
    let written = std::fs::File::create(&tmp).and_then(|mut f| {
        f.write_all(bytes)?;
        f.sync_data()?;
        drop(f);
        std::fs::rename(&tmp, &target)
    });
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("trlb-out-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn writes_through_links_and_keeps_them() {
        let d = scratch("links");
        std::fs::write(d.join("real.json"), "old").unwrap();
        std::os::unix::fs::symlink("real.json", d.join("link.json")).unwrap();
        std::os::unix::fs::symlink("link.json", d.join("link2.json")).unwrap();
        write(&d.join("link2.json"), "new").unwrap();
        assert_eq!(std::fs::read_to_string(d.join("real.json")).unwrap(), "new");
        assert!(
            std::fs::symlink_metadata(d.join("link2.json"))
                .unwrap()
                .file_type()
                .is_symlink()
        );
        std::os::unix::fs::symlink("sub/created.json", d.join("dangling.json")).unwrap();
        std::fs::create_dir(d.join("sub")).unwrap();
        write(&d.join("dangling.json"), "made").unwrap();
        assert_eq!(
            std::fs::read_to_string(d.join("sub/created.json")).unwrap(),
            "made"
        );
        let e = write(&d.join("sub"), "x").unwrap_err();
        assert_eq!(e.code, 2);
        assert!(
            e.message.ends_with("cannot write: is a directory"),
            "{}",
            e.message
        );
        std::os::unix::fs::symlink("loop", d.join("loop")).unwrap();
        assert_eq!(write(&d.join("loop"), "x").unwrap_err().code, 2);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn an_output_that_is_an_input_is_refused_by_identity() {
        let d = scratch("inputs");
        let a = d.join("a.json");
        std::fs::write(&a, "{}").unwrap();
        std::fs::hard_link(&a, d.join("hard.json")).unwrap();
        std::os::unix::fs::symlink(&a, d.join("soft.json")).unwrap();
        std::fs::write(d.join("other.json"), "{}").unwrap();
        let inputs = [a.clone()];
        for name in ["a.json", "hard.json", "soft.json"] {
            let e = refuse_inputs(&d.join(name), &inputs).unwrap_err();
            assert_eq!(e.code, 2);
            assert!(
                e.message.contains("refusing to overwrite an input"),
                "{}",
                e.message
            );
        }
        assert!(refuse_inputs(&d.join("other.json"), &inputs).is_ok());
        assert!(refuse_inputs(&d.join("new.json"), &inputs).is_ok());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn two_outputs_that_are_one_file_are_refused() {
        let d = scratch("outputs");
        std::os::unix::fs::symlink("p.json", d.join("soft.json")).unwrap();
        std::fs::write(d.join("old.json"), "{}").unwrap();
        std::fs::hard_link(d.join("old.json"), d.join("hard.json")).unwrap();
        let p = d.join("p.json");
        let cases = [
            (p.clone(), p.clone()),
            (p.clone(), d.join("soft.json")),
            (p.clone(), d.join("sub/../p.json")),
            (d.join("old.json"), d.join("hard.json")),
        ];
        std::fs::create_dir(d.join("sub")).unwrap();
        for (a, b) in &cases {
            let e = refuse_same_outputs(&[("-o", a), ("--html", b)]).unwrap_err();
            assert_eq!(e.code, 2);
            assert_eq!(
                e.message,
                format!(
                    "{}: the --html output is the same file as the -o output {}: one would overwrite the other; give two different files",
                    b.display(),
                    a.display()
                )
            );
        }
        assert!(refuse_same_outputs(&[("-o", &p), ("--html", &d.join("p.html"))]).is_ok());
        let null = Path::new("/dev/null");
        assert!(refuse_same_outputs(&[("-o", null), ("--html", null)]).is_ok());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn full_disk_is_internal_and_pairs_name_both_files() {
        if Path::new("/dev/full").exists() {
            let e = write(Path::new("/dev/full"), "x").unwrap_err();
            assert_eq!(e.code, 3, "{}", e.message);
            assert!(
                e.message.starts_with("/dev/full: cannot write: "),
                "{}",
                e.message
            );
        }
        assert_eq!(
            instance_files("nowhere/s.json+nowhere/g.json"),
            [PathBuf::from("nowhere/s.json"), PathBuf::from("nowhere/g.json")]
        );
        assert_eq!(instance_files("x.json"), [PathBuf::from("x.json")]);
    }
}
