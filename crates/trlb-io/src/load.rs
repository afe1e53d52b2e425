//! The CLI's `INSTANCE` argument: one file told apart by content, or `START.json+GOAL.json`.

use std::path::{Path, PathBuf};

use serde_json::Value;
use trlb::Instance;

use crate::IoError;
use crate::hetetoro::{hetetoro_from_value, is_plain_name};
use crate::instance::{INSTANCE_FORMAT, instance_from_value};
use crate::json;
use crate::trlb_pairs::trlb_pair_from_values;

/// Files larger than this are refused: a regular file before reading (no published instance
/// comes near), anything else (a pipe, `/dev/zero`, a device) once this many bytes have been
/// read, so endless input cannot exhaust memory.
pub const MAX_FILE_BYTES: u64 = 256 * 1024 * 1024;

/// Reads a whole UTF-8 text file of at most [`MAX_FILE_BYTES`]; errors name the file.
pub(crate) fn read_text(path: &Path) -> Result<String, IoError> {
    use std::io::Read;
    let file = path.display().to_string();
    let read_err = |source| IoError::Read {
        file: file.clone(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(read_err)?;
    if meta.is_dir() {
        return Err(IoError::format("is a directory, not a file").in_file(&file));
    }
    if meta.is_file() && meta.len() > MAX_FILE_BYTES {
        return Err(IoError::format(format!(
            "file is {} bytes; the limit is {MAX_FILE_BYTES}",
            meta.len()
        ))
        .in_file(&file));
    }
    let f = std::fs::File::open(path).map_err(read_err)?;
    let mut bytes = Vec::new();
    // One byte more than the limit tells "at the limit" from "over it".
    f.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read_err)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(IoError::format(format!(
            "input is longer than the limit of {MAX_FILE_BYTES} bytes (reading stopped there)"
        ))
        .in_file(&file));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        IoError::format(format!("not UTF-8 text: invalid byte at offset {at}")).in_file(&file)
    })
}

/// Reads and parses a JSON file; errors name the file.
fn read_json(path: &Path) -> Result<Value, IoError> {
    let text = read_text(path)?;
    json::parse(&text).map_err(|e| e.in_path(path))
}

/// Splits `START.json+GOAL.json`. A `+` inside a path is allowed: the split is made after a
/// `.json` (any case) when there is one, otherwise at the first `+`. Returns `None` when
/// `arg` holds no `+` or one side is empty.
pub fn split_pair(arg: &str) -> Option<(&str, &str)> {
    let candidates: Vec<usize> = arg.match_indices('+').map(|(i, _)| i).collect();
    let valid = |&i: &usize| i > 0 && i + 1 < arg.len();
    let after_json = candidates
        .iter()
        .copied()
        .filter(valid)
        .find(|&i| arg[..i].to_ascii_lowercase().ends_with(".json"));
    let i = after_json.or_else(|| candidates.iter().copied().find(valid))?;
    Some((&arg[..i], &arg[i + 1..]))
}

/// The default shape library of a heteTORO file: `<root>/shapes` for
/// `<root>/instances/<class>/...` (the nearest ancestor folder named `instances`; the path is
/// made absolute first when the given one has no such ancestor). `None` without one.
pub fn default_shapes_dir(file: &Path) -> Option<PathBuf> {
    let find = |p: &Path| {
        p.ancestors()
            .skip(1)
            .find(|a| a.file_name().is_some_and(|n| n == "instances"))
            .map(|a| a.parent().unwrap_or(Path::new("")).join("shapes"))
    };
    find(file).or_else(|| std::fs::canonicalize(file).ok().and_then(|abs| find(&abs)))
}

/// Loads the instance named by the CLI's `INSTANCE` argument.
///
/// - `START.json+GOAL.json` (see [`split_pair`]): a pair of TRLB arrangement files, read with
///   [`crate::trlb_pair_from_json`]; named like `trlb:disks/D=0.5/n=60/0+1` when the files sit
///   in the published layout (`<disks|cuboids>/D=<d>/n=<n>/<id>_<n>_<d>.json`), else
///   `trlb:<start stem>+<goal stem>`.
/// - otherwise one file, told apart by content: `"format": "trlb-instance/1"` is the project's
///   format (its own `name`); an `object_list` makes it a heteTORO file, named
///   `hetetoro:<path below instances/ without .json>`, whose named shapes are read from
///   `shapes_dir` (default [`default_shapes_dir`]) as `<dir>/<name>.json`.
///
/// An existing file whose name contains `+` is read as one file. Every error names the file.
pub fn load_instance(arg: &str, shapes_dir: Option<&Path>) -> Result<Instance, IoError> {
    let whole = Path::new(arg);
    if !whole.is_file()
        && let Some((s, g)) = split_pair(arg)
    {
        return load_pair(Path::new(s), Path::new(g));
    }
    let v = read_json(whole)?;
    let Some(top) = v.as_object() else {
        return Err(IoError::format(format!(
            "not an instance: the file holds {}, expected a JSON object",
            json::describe(&v)
        ))
        .in_file(arg));
    };
    if let Some(tag) = top.get("format") {
        if tag.as_str() == Some(INSTANCE_FORMAT) {
            return instance_from_value(&v).map_err(|e| e.in_file(arg));
        }
        return Err(IoError::format(format!(
            "not an instance: \"format\" is {}, expected \"{INSTANCE_FORMAT}\"",
            json::describe(tag)
        ))
        .in_file(arg));
    }
    if top.contains_key("object_list") {
        let dir = shapes_dir
            .map(Path::to_path_buf)
            .or_else(|| default_shapes_dir(whole));
        let lookup = |name: &str| -> Result<String, IoError> {
            match &dir {
                Some(d) if is_plain_name(name) => read_text(&d.join(format!("{name}.json"))),
                Some(_) => Err(IoError::format("not a plain shape name")),
                None => Err(IoError::format(format!(
                    "no shape library: no folder named `instances` above {arg}; give the shapes folder explicitly (--shapes DIR)"
                ))),
            }
        };
        return hetetoro_from_value(&v, &lookup, Some(hetetoro_name(whole))).map_err(|e| e.in_file(arg));
    }
    let msg = if top.contains_key("point_list") {
        "this is a single TRLB arrangement file; an instance is a pair: give START.json+GOAL.json".to_string()
    } else {
        format!(
            "not an instance: expected a {INSTANCE_FORMAT} file (with \"format\": \"{INSTANCE_FORMAT}\"), a heteTORO instance (with \"object_list\") or START.json+GOAL.json"
        )
    };
    Err(IoError::format(msg).in_file(arg))
}

fn load_pair(start: &Path, goal: &Path) -> Result<Instance, IoError> {
    let s = read_json(start)?;
    let g = read_json(goal)?;
    trlb_pair_from_values(
        &s,
        &g,
        Some(pair_name(start, goal)),
        &start.display().to_string(),
        &goal.display().to_string(),
    )
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn folder(p: Option<&Path>) -> Option<String> {
    p.and_then(Path::file_name)
        .map(|s| s.to_string_lossy().into_owned())
}

/// `trlb:<kind>/D=<d>/n=<n>/<a>+<b>` in the published layout, else `trlb:<stem>+<stem>`.
fn pair_name(start: &Path, goal: &Path) -> String {
    let layout = (|| {
        let n_dir = start.parent()?;
        if n_dir != goal.parent()? {
            return None;
        }
        let n = folder(Some(n_dir)).filter(|n| n.starts_with("n="))?;
        let d_dir = n_dir.parent();
        let d = folder(d_dir).filter(|d| d.starts_with("D="))?;
        let a = stem(start);
        let b = stem(goal);
        let (a, b) = (a.split('_').next()?, b.split('_').next()?);
        let kind = folder(d_dir.and_then(Path::parent))
            .filter(|k| k == "disks" || k == "cuboids")
            .map(|k| format!("{k}/"))
            .unwrap_or_default();
        Some(format!("trlb:{kind}{d}/{n}/{a}+{b}"))
    })();
    layout.unwrap_or_else(|| format!("trlb:{}+{}", stem(start), stem(goal)))
}

/// `hetetoro:<class>/Density=<d>/numObjs=<n>/<stem>` below an `instances` folder, else
/// `hetetoro:<stem>`.
fn hetetoro_name(file: &Path) -> String {
    let mut parts = vec![stem(file)];
    for a in file.ancestors().skip(1) {
        match folder(Some(a)) {
            Some(n) if n == "instances" => {
                parts.reverse();
                return format!("hetetoro:{}", parts.join("/"));
            }
            Some(n) => parts.push(n),
            None => break,
        }
    }
    format!("hetetoro:{}", stem(file))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_split_after_json() {
        assert_eq!(split_pair("a.json+b.json"), Some(("a.json", "b.json")));
        assert_eq!(split_pair("x+y/a.json+b.json"), Some(("x+y/a.json", "b.json")));
        assert_eq!(split_pair("a+b"), Some(("a", "b")));
        assert_eq!(split_pair("a.json"), None);
        assert_eq!(split_pair("+a.json"), None);
        assert_eq!(split_pair("a.json+"), None);
    }

    #[test]
    fn names_and_shape_dirs() {
        let s = Path::new("/b/trlb/disks/D=0.5/n=60/0_60_0.5.json");
        let g = Path::new("/b/trlb/disks/D=0.5/n=60/1_60_0.5.json");
        assert_eq!(pair_name(s, g), "trlb:disks/D=0.5/n=60/0+1");
        assert_eq!(
            pair_name(Path::new("x/a.json"), Path::new("y/b.json")),
            "trlb:a+b"
        );
        let h = Path::new("/r/instances/Tetris0/Density=0.30/numObjs=10/3_10_0.30.json");
        assert_eq!(
            hetetoro_name(h),
            "hetetoro:Tetris0/Density=0.30/numObjs=10/3_10_0.30"
        );
        assert_eq!(default_shapes_dir(h), Some(PathBuf::from("/r/shapes")));
        let rel = Path::new("instances/Tetris0/a.json");
        assert_eq!(default_shapes_dir(rel), Some(PathBuf::from("shapes")));
    }
}
