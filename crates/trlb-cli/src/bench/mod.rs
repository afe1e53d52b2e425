//! `trlb bench`: sweeps instance sets x planners x seeds in parallel, one JSON line per run,
//! resumable; prints a summary table per cell, draws the paper's three-panel plots (SVG) and
//! optionally writes OMPL benchmark logs.
//!
//! Every run is single threaded and bounded by its own [`Budget`] time limit; `--jobs`
//! worker threads pull runs from a shared queue. Only the main thread writes the output, one
//! `write` + flush per line, so an interrupted sweep leaves whole lines; `--resume` skips
//! the (instance, planner, seed) keys already in the file.

mod ompl;
mod plot;
pub mod record;
mod sets;
pub mod summary;

use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant, SystemTime};

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use trlb::{Budget, PlannerConfig};

use crate::{Failure, bad_input};
use record::{LineWriter, Record, read_records, rewrite};
use sets::{BenchInstance, load_sets};

/// Flags of `trlb bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Instance sets: folders (TRLB arrangement files make pairs (0,1), (2,3), ... per folder;
    /// heteTORO and trlb-instance/1 files are one instance each; searched recursively),
    /// instance files or START.json+GOAL.json, or generator specs such as
    /// discs:n=10..40/10:density=0.5 or dense-small:n=5,6,7,8 (see `trlb generate`).
    /// Without any, only summarises the existing OUTPUT.
    pub sets: Vec<String>,
    /// JSON-lines file the runs are appended to.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Planners, comma separated, in the paper's notation.
    #[arg(long, default_value = trlb::config::DEFAULT_PLANNER, value_delimiter = ',')]
    pub planners: Vec<String>,
    /// Planner seeds: a list (0,1,2) or a range (0..3, end excluded).
    #[arg(long, default_value = "0")]
    pub seeds: String,
    /// At most this many instances per folder; exactly this many per generator spec without
    /// seed= (instance seeds 0..K). Default: every instance of a folder, 10 per spec.
    #[arg(long)]
    pub instances: Option<usize>,
    /// Per-run wall-clock limit in seconds.
    #[arg(long, default_value_t = 10.0)]
    pub time_limit: f64,
    /// Worker threads (default: the available cores); each run is single threaded.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Keep the runs already in OUTPUT and do only the missing ones.
    #[arg(long)]
    pub resume: bool,
    /// Start OUTPUT afresh, discarding its runs.
    #[arg(long, conflicts_with = "resume")]
    pub overwrite: bool,
    /// Write the three-panel plots (time, success rate, actions / n against n) as SVG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write OMPL benchmark logs (one per class, density and n) into this folder.
    #[arg(long)]
    pub ompl: Option<PathBuf>,
    /// Folder of heteTORO named shapes.
    #[arg(long)]
    pub shapes: Option<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Parses `0,1,2` or `A..B` (B excluded) or `A..=B`.
pub fn parse_seeds(s: &str) -> Result<Vec<u64>, String> {
    let num = |x: &str| {
        x.trim()
            .parse::<u64>()
            .map_err(|_| format!("--seeds: bad seed {x:?}"))
    };
    if let Some((a, b)) = s.split_once("..") {
        let a = num(a)?;
        let b = match b.strip_prefix('=') {
            Some(b) => num(b)?.checked_add(1).ok_or("--seeds: range too large")?,
            None => num(b)?,
        };
        if b <= a {
            return Err(format!("--seeds: empty range {s:?}"));
        }
        Ok((a..b).collect())
    } else {
        s.split(',').map(num).collect()
    }
}

struct Job {
    instance: usize,
    planner: usize,
    seed: u64,
}

/// Runs `trlb bench`.
pub fn run(args: BenchArgs) -> Result<(), Failure> {
    let configs: Vec<PlannerConfig> = args
        .planners
        .iter()
        .map(|p| p.parse().map_err(bad_input))
        .collect::<Result<_, _>>()?;
    let seeds = parse_seeds(&args.seeds).map_err(bad_input)?;
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        return Err(bad_input(format!(
            "--time-limit must be a positive number of seconds, got {}",
            args.time_limit
        )));
    }
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(bad_input("--jobs must be at least 1"));
    }

    let (mut existing, dirty) = read_records(&args.output)?;
    if !args.sets.is_empty() && !existing.is_empty() && !args.resume && !args.overwrite {
        return Err(bad_input(format!(
            "{} already holds {} runs: pass --resume to continue the sweep or --overwrite to start afresh",
            args.output.display(),
            existing.len()
        )));
    }
    if args.overwrite {
        existing.clear();
        rewrite(&args.output, &existing)?;
    } else if dirty && !args.sets.is_empty() {
        // An interrupted write left a torn last line: keep only the complete records.
        eprintln!(
            "trlb: {}: dropping an incomplete or unreadable line",
            args.output.display()
        );
        rewrite(&args.output, &existing)?;
    }

    let started = Instant::now();
    let started_unix = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let mut all = existing.clone();
    let mut internal_errors = 0usize;
    if !args.sets.is_empty() {
        let loaded = load_sets(&args.sets, args.instances, args.shapes.as_deref())?;
        for (file, reason) in &loaded.skipped {
            eprintln!("trlb: skipped {file}: {reason}");
        }
        if loaded.instances.is_empty() {
            return Err(bad_input("the sets hold no usable instance"));
        }
        let done: HashSet<(String, String, u64)> = existing.iter().map(Record::key).collect();
        let names: Vec<String> = configs.iter().map(PlannerConfig::name).collect();
        let mut queue = Vec::new();
        let mut seen = HashSet::new();
        for (i, inst) in loaded.instances.iter().enumerate() {
            for (p, name) in names.iter().enumerate() {
                for &seed in &seeds {
                    let key = (inst.label.clone(), name.clone(), seed);
                    // Skip finished runs and duplicate instances (the same file twice).
                    if !done.contains(&key) && seen.insert(key) {
                        queue.push(Job {
                            instance: i,
                            planner: p,
                            seed,
                        });
                    }
                }
            }
        }
        let skipped = loaded.instances.len() * names.len() * seeds.len() - queue.len();
        if skipped > 0 {
            eprintln!(
                "trlb: {skipped} runs already in {}: skipped",
                args.output.display()
            );
        }
        let mut writer = LineWriter::append(&args.output)?;
        let bar = progress(queue.len() as u64, args.quiet);
        let next = AtomicUsize::new(0);
        let (tx, rx) = mpsc::channel::<Record>();
        let limit = Duration::from_secs_f64(args.time_limit);
        let mut io_error = None;
        std::thread::scope(|scope| {
            for _ in 0..jobs.min(queue.len()) {
                let tx = tx.clone();
                let (queue, next, loaded, configs) = (&queue, &next, &loaded.instances, &configs);
                scope.spawn(move || {
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some(job) = queue.get(k) else { break };
                        let r = run_one(&loaded[job.instance], &configs[job.planner], job.seed, limit);
                        if tx.send(r).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            for r in rx {
                if r.status == "error" {
                    internal_errors += 1;
                    bar.suspend(|| {
                        eprintln!(
                            "trlb: internal error on {}: {}",
                            r.instance,
                            r.error.as_deref().unwrap_or("")
                        )
                    });
                }
                if io_error.is_none()
                    && let Err(e) = writer.write(&r)
                {
                    io_error = Some(e);
                }
                bar.set_message(format!("{} {} {}", r.planner, r.status, short(&r.instance)));
                bar.inc(1);
                all.push(r);
            }
        });
        bar.finish_and_clear();
        if let Some(e) = io_error {
            return Err(bad_input(format!("{}: cannot write: {e}", args.output.display())));
        }
    } else if existing.is_empty() {
        return Err(bad_input(format!(
            "no sets given and {} holds no runs to summarise",
            args.output.display()
        )));
    }

    let cells = summary::summarise(&all);
    print!("{}", summary::table(&cells));
    if let Some(path) = &args.plot {
        crate::write(path, &plot::svg(&cells))?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(dir) = &args.ompl {
        std::fs::create_dir_all(dir)
            .map_err(|e| bad_input(format!("{}: cannot create: {e}", dir.display())))?;
        let logs = ompl::logs(&all, started_unix, started.elapsed().as_secs_f64());
        for (name, text) in &logs {
            crate::write(&dir.join(name), text)?;
        }
        eprintln!("wrote {} OMPL logs to {}", logs.len(), dir.display());
    }
    if internal_errors > 0 {
        return Err(Failure {
            code: 3,
            message: format!("{internal_errors} runs hit an internal error (recorded with status \"error\")"),
        });
    }
    Ok(())
}

fn short(s: &str) -> &str {
    let cut = s.len().saturating_sub(48);
    let cut = (cut..s.len()).find(|&i| s.is_char_boundary(i)).unwrap_or(s.len());
    &s[cut..]
}

fn progress(len: u64, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} runs  {elapsed_precise} (eta {eta})  {msg}")
            .expect("valid template"),
    );
    bar
}

fn run_one(inst: &BenchInstance, config: &PlannerConfig, seed: u64, limit: Duration) -> Record {
    let budget = Budget::with_time_limit(limit);
    let i = &inst.instance;
    let mut r = Record {
        instance: inst.label.clone(),
        set: inst.set.clone(),
        n: i.len(),
        density: i.density(),
        class: inst.class.clone(),
        planner: config.name(),
        seed,
        status: String::new(),
        time_s: 0.0,
        time_limit_s: limit.as_secs_f64(),
        actions: None,
        lower_bound: 0,
        lower_bound_exact: false,
        buffers: None,
        running_buffer: None,
        collision_checks: 0,
        tree_nodes: 0,
        expansions: 0,
        error: None,
    };
    match trlb::solve(i, config, seed, &budget) {
        Ok(out) => {
            let st = &out.stats;
            r.status = out.status.as_str().to_string();
            r.time_s = st.time_s;
            r.lower_bound = st.lower_bound;
            r.lower_bound_exact = st.lower_bound_exact;
            r.collision_checks = st.collision_checks;
            r.tree_nodes = st.tree_nodes;
            r.expansions = st.expansions;
            if let Some(plan) = &out.plan {
                r.actions = Some(plan.stats.actions);
                r.buffers = Some(plan.stats.buffers);
                r.running_buffer = Some(plan.stats.running_buffer);
            }
        }
        Err(e) => {
            r.status = "error".into();
            r.time_s = budget.elapsed().as_secs_f64();
            r.error = Some(e.to_string());
        }
    }
    r
}
