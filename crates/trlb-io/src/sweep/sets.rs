//! Instance sets of a sweep: folders of TRLB arrangement pairs or heteTORO files, single
//! instance arguments, and generator specs.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use trlb::Instance;
use trlb::generate::{GenerateError, GeneratorSpec, generate};

/// Why a set argument could not be expanded. The message is one line naming the set or file.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// An instance file could not be loaded.
    #[error(transparent)]
    Load(#[from] crate::IoError),
    /// A generator spec is malformed, cannot be met, or (a bug) made an invalid instance.
    #[error(transparent)]
    Generate(#[from] GenerateError),
    /// A set argument or flag value that is not understood.
    #[error("{0}")]
    Bad(String),
    /// [`super::record`] was given the outcome of another run than the one it names.
    #[error(
        "the outcome to record is of planner {ran_planner} with seed {ran_seed}, not of the run \
         named (planner {planner}, seed {seed})"
    )]
    NotThisRun {
        /// The planner named.
        planner: String,
        /// The seed named.
        seed: u64,
        /// The planner the outcome's statistics name.
        ran_planner: String,
        /// The seed the outcome's statistics name.
        ran_seed: u64,
    },
}

fn bad_input(m: impl Into<String>) -> SweepError {
    SweepError::Bad(m.into())
}

/// One instance of a sweep.
pub struct BenchInstance {
    /// Key of the instance in the JSON lines (its name, or the argument it was loaded from).
    pub label: String,
    /// The set argument it came from.
    pub set: String,
    /// Shape class: `discs`, `cuboids`, a heteTORO class, a generator family, or what the
    /// shapes are (`discs`, `rectangles`, `ellipses`, `polygons`, `mixed`).
    pub class: String,
    /// What identifies it ([`instance_hash`]): the resume key.
    pub hash: String,
    /// The files it was read from (none for a generated instance).
    pub files: Vec<PathBuf>,
    /// The instance.
    pub instance: Arc<Instance>,
}

/// What a set argument turned into, and the files skipped (unreadable or infeasible) with the
/// reason.
pub struct Loaded {
    /// Instances, in a deterministic order.
    pub instances: Vec<BenchInstance>,
    /// `(file, reason)` of skipped files.
    pub skipped: Vec<(String, String)>,
}

/// Expands the set arguments. `limit`: at most this many instances per folder (TRLB pairs
/// count as one) and exactly this many per generator spec without `seed=` (seeds 0..limit;
/// default 10 for specs, all for folders).
pub fn load_sets(sets: &[String], limit: Option<usize>, shapes: Option<&Path>) -> Result<Loaded, SweepError> {
    let mut out = Loaded {
        instances: Vec::new(),
        skipped: Vec::new(),
    };
    let mut walked = Walked::default();
    for set in sets {
        let path = Path::new(set);
        if path.is_dir() {
            load_folder(set, path, limit, shapes, &mut walked, &mut out)?;
        } else if path.is_file() || (set.contains('+') && set.to_ascii_lowercase().contains(".json")) {
            let inst = crate::load_instance(set, shapes)?;
            out.instances.push(entry(set, set, inst, None));
        } else if set.contains(':') || !set.contains('/') {
            for spec in expand_spec(set)? {
                let seeds: Vec<GeneratorSpec> = if spec_has_seed(set) {
                    vec![spec]
                } else {
                    (0..limit.unwrap_or(10) as u64)
                        .map(|s| spec.with_seed(s))
                        .collect()
                };
                for s in seeds {
                    let inst = generate(&s)?;
                    let class = s.family.as_str().to_string();
                    out.instances.push(entry(set, &s.to_string(), inst, Some(class)));
                }
            }
        } else {
            return Err(bad_input(format!(
                "{set}: not a folder, an instance file, START.json+GOAL.json or a generator spec"
            )));
        }
    }
    Ok(out)
}

fn spec_has_seed(set: &str) -> bool {
    set.split(':').any(|kv| kv.starts_with("seed="))
}

/// A spec whose `n=` is a list (`n=10,20,30`) or a range (`n=10..40/10`, end inclusive, step
/// after the slash) stands for one spec per count.
pub fn expand_spec(set: &str) -> Result<Vec<GeneratorSpec>, SweepError> {
    trlb::generate::check_spec_keys(set)?;
    let parts: Vec<&str> = set.split(':').collect();
    let Some(k) = parts.iter().position(|p| p.starts_with("n=")) else {
        return Ok(vec![set.parse()?]);
    };
    let counts = parse_counts(&parts[k][2..]).map_err(|m| bad_input(format!("{set}: {m}")))?;
    counts
        .into_iter()
        .map(|n| {
            let mut p = parts.clone();
            let nn = format!("n={n}");
            p[k] = &nn;
            p.join(":").parse().map_err(SweepError::from)
        })
        .collect()
}

/// `10`, `10,20,30` or `10..40/10` (inclusive, default step 1).
pub fn parse_counts(s: &str) -> Result<Vec<usize>, String> {
    let num = |x: &str| x.trim().parse::<usize>().map_err(|_| format!("bad count {x:?}"));
    if let Some((a, rest)) = s.split_once("..") {
        let (b, step) = match rest.split_once('/') {
            Some((b, st)) => (num(b)?, num(st)?),
            None => (num(rest)?, 1),
        };
        let a = num(a)?;
        if step == 0 || b < a {
            return Err(format!(
                "bad range {s:?}: expected FROM..TO[/STEP] with FROM <= TO, STEP > 0"
            ));
        }
        Ok((a..=b).step_by(step).collect())
    } else {
        s.split(',').map(num).collect()
    }
}

fn entry(set: &str, arg: &str, inst: Instance, class: Option<String>) -> BenchInstance {
    let label = inst.name().map(str::to_string).unwrap_or_else(|| arg.to_string());
    // Only generated instances come with their class; they have no files.
    let files = match class {
        Some(_) => Vec::new(),
        None => instance_files(arg),
    };
    let class = class.unwrap_or_else(|| class_of(&inst));
    BenchInstance {
        label,
        set: set.to_string(),
        class,
        hash: instance_hash(&inst),
        files,
        instance: Arc::new(inst),
    }
}

/// The class from the instance's name (`trlb:disks/...`, `hetetoro:<class>/...`, `gen:<family>:...`)
/// or else from its shapes.
pub fn class_of(inst: &Instance) -> String {
    if let Some(name) = inst.name() {
        if let Some(rest) = name.strip_prefix("trlb:") {
            return match rest.split('/').next() {
                Some("disks") => "discs".into(),
                Some(c) => c.into(),
                None => "trlb".into(),
            };
        }
        if let Some(rest) = name.strip_prefix("hetetoro:")
            && let Some(c) = rest.split('/').next()
        {
            return c.into();
        }
        if let Some(rest) = name.strip_prefix("gen:")
            && let Some(c) = rest.split(':').next()
        {
            return c.into();
        }
    }
    let kinds: std::collections::BTreeSet<&str> = inst.objects().iter().map(|o| o.shape.kind()).collect();
    match kinds.into_iter().collect::<Vec<_>>().as_slice() {
        [k] => format!("{k}s"),
        _ => "mixed".into(),
    }
}

enum FileKind {
    TrlbArrangement,
    Other,
}

fn file_kind(path: &Path) -> FileKind {
    // A cheap look at the keys: TRLB arrangements hold `point_list`, instances do not. Read
    // no more than the loader would accept (a FIFO or device in a folder must not hang us).
    use std::io::Read;
    let mut bytes = Vec::new();
    let read =
        std::fs::File::open(path).and_then(|f| f.take(crate::MAX_FILE_BYTES + 1).read_to_end(&mut bytes));
    match (read, std::str::from_utf8(&bytes)) {
        (Ok(_), Ok(t)) if t.contains("\"point_list\"") && !t.contains("\"object_list\"") => {
            FileKind::TrlbArrangement
        }
        _ => FileKind::Other,
    }
}

/// The folders walked so far, by identity (device and inode on Unix, the canonical path
/// elsewhere) with the path they were first walked by: symbolic links may lead back to a
/// folder (a loop) or twice to one folder, and each folder is walked once.
#[derive(Default)]
struct Walked(std::collections::HashMap<FolderId, PathBuf>);

#[cfg(unix)]
type FolderId = (u64, u64);
#[cfg(not(unix))]
type FolderId = PathBuf;

fn folder_id(dir: &Path) -> std::io::Result<FolderId> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let m = std::fs::metadata(dir)?;
        Ok((m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        std::fs::canonicalize(dir)
    }
}

/// Walks `dir` (recursively, sorted): in every folder the TRLB arrangement files make pairs
/// (0,1), (2,3), ... in the order of their numeric id prefix; every other `.json` file is one
/// instance. Unloadable files are skipped and reported, and so is a folder already walked
/// (reached again through a symbolic link).
fn load_folder(
    set: &str,
    dir: &Path,
    limit: Option<usize>,
    shapes: Option<&Path>,
    walked: &mut Walked,
    out: &mut Loaded,
) -> Result<(), SweepError> {
    let id = folder_id(dir).map_err(|e| bad_input(format!("{}: cannot read folder: {e}", dir.display())))?;
    if let Some(first) = walked.0.get(&id) {
        let reason = format!(
            "the folder {} again (through a symbolic link): walked once",
            first.display()
        );
        out.skipped.push((dir.display().to_string(), reason));
        return Ok(());
    }
    walked.0.insert(id, dir.to_path_buf());
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| bad_input(format!("{}: cannot read folder: {e}", dir.display())))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort_by_key(|p| (id_prefix(p), p.clone()));
    let (dirs, files): (Vec<PathBuf>, Vec<PathBuf>) = entries.into_iter().partition(|p| p.is_dir());
    let files: Vec<PathBuf> = files
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")))
        .collect();
    let mut arrangements = Vec::new();
    let mut count = 0usize;
    let full = |count: usize| limit.is_some_and(|l| count >= l);
    for f in &files {
        match file_kind(f) {
            FileKind::TrlbArrangement => arrangements.push(f.clone()),
            FileKind::Other => {
                if full(count) {
                    continue;
                }
                let arg = f.display().to_string();
                match crate::load_instance(&arg, shapes) {
                    Ok(inst) => {
                        out.instances.push(entry(set, &arg, inst, None));
                        count += 1;
                    }
                    Err(e) => out.skipped.push((arg, e.to_string())),
                }
            }
        }
    }
    for pair in arrangements.chunks_exact(2) {
        if full(count) {
            break;
        }
        let arg = format!("{}+{}", pair[0].display(), pair[1].display());
        match crate::load_instance(&arg, shapes) {
            Ok(inst) => {
                out.instances.push(entry(set, &arg, inst, None));
                count += 1;
            }
            Err(e) => out.skipped.push((arg, e.to_string())),
        }
    }
    for d in dirs {
        load_folder(set, &d, limit, shapes, walked, out)?;
    }
    Ok(())
}

/// Sort key: the file's leading number (`12_60_0.5.json` -> 12, `n=20` -> 20), so ids and
/// object counts sort numerically.
fn id_prefix(p: &Path) -> (u64, u64) {
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let digits: String = name
        .trim_start_matches(|c: char| !c.is_ascii_digit())
        .chars()
        .take_while(|c| c.is_ascii_digit())
        .collect();
    match digits.parse() {
        Ok(v) => (0, v),
        Err(_) => (1, 0),
    }
}

/// The files of an instance argument: the file itself, or the two files of `START+GOAL`.
pub fn instance_files(arg: &str) -> Vec<PathBuf> {
    let whole = Path::new(arg);
    if !whole.is_file()
        && let Some((s, g)) = crate::split_pair(arg)
    {
        return vec![PathBuf::from(s), PathBuf::from(g)];
    }
    vec![whole.to_path_buf()]
}

/// 64-bit FNV-1a of some bytes: the hash of instances and of run keys (stable across
/// platforms, versions and processes, unlike the standard library's hasher).
pub(super) fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// What identifies an instance in a sweep: 16 hex digits of the 64-bit FNV-1a hash of its
/// `trlb-instance/1` text (name included). The text is canonical (fixed layout, shortest
/// numbers), so the same instance read from any file, path or format gets the same hash, and
/// two different instances that carry the same name or file names get different ones.
pub fn instance_hash(inst: &Instance) -> String {
    format!("{:016x}", fnv1a(crate::instance_to_json(inst).as_bytes()))
}
