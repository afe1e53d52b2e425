//! `trlb bench`: sweeps instance sets x planners x seeds in parallel, one JSON line per run,
//! resumable; prints a summary table per cell, draws the paper's three-panel plots (SVG) and
//! optionally writes OMPL benchmark logs.
//!
//! Every run is single threaded and bounded by its own [`Budget`] time limit; `--jobs`
//! worker threads pull runs from a shared queue and hand each finished record to the main
//! thread, the only writer.
//!
//! What a sweep consists of (sets, seeds, runs, keys, shards, the record of a run) is
//! `trlb_io::sweep`, shared with the Python runner (`python -m trlb.sweep`), so both write the
//! same lines. `--shard I/N` keeps the runs of one share (a function of the run's key);
//! `--merge` ([`merge`]) joins the files of shards by the rules below.
//!
//! # What an interrupted sweep keeps
//!
//! A sweep killed at any moment (even `SIGKILL`) and resumed with `--resume`, as often as
//! needed, ends with every (instance, planner, seed) run recorded exactly once and every line
//! a complete record:
//!
//! - a record is appended with a single `write` of the whole line and its newline, so a
//!   kill leaves at most one torn line, the last; the next sweep on the file drops it (it is
//!   read as bytes, so a line cut inside a multi-byte character is no obstacle) and that run
//!   is done again. Runs in flight when the process died are simply not in the file yet;
//! - the file is cleaned (torn last line, repeated keys) by writing a temporary file beside
//!   it (`OUTPUT.<pid>.tmp-trlb`), syncing it and renaming it over the old one, before
//!   anything is appended: a kill leaves the old file or the new one, never a mixture (only a
//!   kill during the cleaning can leave that temporary file behind);
//! - each key is kept once when read (the first line wins), so even two sweeps run on the
//!   same file at once by mistake (one at a time is the rule; nothing locks the file) end,
//!   after a resume, with every run once: their lines do not interleave (append mode), the
//!   repeats are dropped, and lines appended to a file the other one replaced are redone;
//! - a complete line that is not a record means the file is not a sweep's output (or was
//!   damaged by something else): the sweep refuses it (exit 2) unless `--overwrite`, rather
//!   than silently dropping data; sets and flags are checked before OUTPUT is touched;
//! - the summary table is computed from the records read and written, each key once; the
//!   plots and OMPL logs are written by temporary file and rename like every file of `trlb`.
//!
//! Data is synced to the disk when the file is cleaned and when the sweep ends, not after
//! every line: after a power failure the last lines may be missing (those runs are done
//! again), which the rules above already cover.

mod anytime;
mod merge;
mod ompl;
mod plot;
pub mod record;

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant, SystemTime};

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use trlb::{Budget, PlannerConfig};

use crate::{Failure, bad_input};
use record::{LineWriter, Record, RunStatus, read_records, rewrite};
use trlb_io::summary;
use trlb_io::sweep::{self as sets, BenchInstance, RunResult, RunSpec, Shard, parse_seeds};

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
    #[arg(short, long, required_unless_present = "merge", conflicts_with = "merge")]
    pub output: Option<PathBuf>,
    /// Do only the runs of share I of N (e.g. 2/8): a partition by the run's key (instance
    /// content, planner, seed), so N processes with their own OUTPUT do disjoint shares whose
    /// union is the sweep; merge their files with --merge.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Merge the files given as arguments (shards, Python runner outputs) into OUT: repeated
    /// runs and torn last lines dropped, foreign files refused; prints the summary (and
    /// --plot, --ompl) of the whole.
    #[arg(long, value_name = "OUT", conflicts_with_all = ["shard", "planners", "seeds", "instances", "time_limit", "first_plan", "jobs", "shapes"])]
    pub merge: Option<PathBuf>,
    /// Planners, comma separated, in the paper's notation.
    #[arg(long, default_value = trlb::DEFAULT_PLANNER, value_delimiter = ',')]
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
    /// Stop every run at its first plan (`auto` skips its improvement phase), as `trlb solve
    /// --first-plan`; recorded in each line, and OUTPUT must not hold runs of the other kind.
    #[arg(long)]
    pub first_plan: bool,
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
    /// Write anytime curves (mean gap to the lower bound of the best plan by each time, per
    /// cell and planner) as SVG.
    #[arg(long)]
    pub anytime_plot: Option<PathBuf>,
    /// Write OMPL benchmark logs (one per class, density and n) into this folder.
    #[arg(long)]
    pub ompl: Option<PathBuf>,
    /// Folder of heteTORO named shapes.
    #[arg(long)]
    pub shapes: Option<PathBuf>,
    /// Objective of every planner: actions (default), travel, time, weighted or makespan; the planner
    /// names (the runs' keys) get @OBJECTIVE.
    #[arg(long)]
    pub objective: Option<String>,
    /// The robot model of every instance (each flag over the instance file's robot).
    #[command(flatten)]
    pub robot: crate::robot::RobotArgs,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

impl BenchArgs {
    /// The file written: OUTPUT, or OUT of --merge.
    fn out(&self) -> &std::path::Path {
        self.output
            .as_deref()
            .or(self.merge.as_deref())
            .expect("clap requires -o or --merge")
    }

    /// Refuses two output files that are one (`-o runs.jsonl --plot runs.jsonl`).
    fn refuse_same_outputs(&self) -> Result<(), Failure> {
        let out_flag = if self.output.is_some() { "-o" } else { "--merge" };
        let mut outputs = vec![(out_flag, self.out())];
        outputs.extend(self.plot.as_deref().map(|p| ("--plot", p)));
        outputs.extend(self.anytime_plot.as_deref().map(|p| ("--anytime-plot", p)));
        crate::out::refuse_same_outputs(&outputs)
    }
}

/// Runs `trlb bench`.
pub fn run(args: BenchArgs) -> Result<(), Failure> {
    if args.merge.is_some() {
        return merge::run(&args);
    }
    let shard: Option<Shard> = args
        .shard
        .as_deref()
        .map(str::parse)
        .transpose()
        .map_err(|e| bad_input(format!("--shard: {e}")))?;
    let configs: Vec<PlannerConfig> = args
        .planners
        .iter()
        .map(|p| {
            p.parse()
                .map_err(bad_input)
                .and_then(|c| crate::robot::with_objective(c, args.objective.as_deref()))
        })
        .collect::<Result<_, _>>()?;
    let seeds = parse_seeds(&args.seeds).map_err(|e| bad_input(format!("--seeds: {e}")))?;
    crate::limit::check_secs(args.time_limit)?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(bad_input("--jobs must be at least 1"));
    }

    if args.sets.is_empty() {
        if shard.is_some() {
            return Err(bad_input("--shard needs sets to run"));
        }
        return summarise_only(&args);
    }
    let mut loaded = load_checked(&args)?;
    if !args.robot.is_empty() {
        for b in &mut loaded.instances {
            b.instance = std::sync::Arc::new(args.robot.apply((*b.instance).clone())?);
            // The robot model is part of what a run measured: part of its key too.
            b.hash = trlb_io::sweep::instance_hash(&b.instance);
        }
    }
    let existing = prepare_output(&args)?;
    if let Some(r) = existing.iter().find(|r| r.first_plan != args.first_plan) {
        let kind = |f: bool| {
            if f {
                "with --first-plan"
            } else {
                "without --first-plan"
            }
        };
        return Err(bad_input(format!(
            "{}: holds runs made {} (e.g. {} seed {}), this sweep is {}: use another output file",
            args.out().display(),
            kind(r.first_plan),
            r.instance,
            r.stats.plan.seed,
            kind(args.first_plan)
        )));
    }
    let (started, started_unix) = (Instant::now(), now_unix());
    let queue = queue_missing(&args, &loaded.instances, &configs, &seeds, shard, &existing);
    let limit = crate::limit::duration(args.time_limit);
    let sweep = Sweep {
        instances: &loaded.instances,
        configs: &configs,
        queue: &queue,
        jobs,
        limit,
        first_plan: args.first_plan,
        host: trlb_io::sweep::host_name(),
    };
    let mut all = existing;
    let internal_errors = sweep.run(&args, &mut all)?;
    finish(&args, &all, internal_errors, Some((started, started_unix)))
}

/// `trlb bench` without sets: the summary of OUTPUT, which is read, never written.
fn summarise_only(args: &BenchArgs) -> Result<(), Failure> {
    if args.overwrite {
        return Err(bad_input(
            "--overwrite needs sets to run: without sets bench only summarises OUTPUT",
        ));
    }
    let c = read_records(args.out())?;
    if c.records.is_empty() {
        return Err(bad_input(format!(
            "no sets given and {} holds no runs to summarise",
            args.out().display()
        )));
    }
    if !c.bad_lines.is_empty() {
        crate::note!(
            "trlb: {}: ignoring {} line(s) that are not records (first: line {})",
            args.out().display(),
            c.bad_lines.len(),
            c.bad_lines[0]
        );
    }
    finish(args, &c.records, 0, None)
}

/// Loads the sets and refuses outputs that are also inputs: everything that can be refused
/// is checked before OUTPUT is touched.
fn load_checked(args: &BenchArgs) -> Result<sets::Loaded, Failure> {
    args.refuse_same_outputs()?;
    let loaded =
        sets::load_sets(&args.sets, args.instances, args.shapes.as_deref()).map_err(sweep_failure)?;
    for (file, reason) in &loaded.skipped {
        crate::note!("trlb: skipped {file}: {reason}");
    }
    let inputs: Vec<PathBuf> = loaded
        .instances
        .iter()
        .flat_map(|i| i.files.iter().cloned())
        .collect();
    crate::out::refuse_inputs(args.out(), &inputs)?;
    for plot in args.plot.iter().chain(&args.anytime_plot) {
        crate::out::refuse_inputs(plot, &inputs)?;
    }
    if loaded.instances.is_empty() {
        return Err(bad_input("the sets hold no usable instance"));
    }
    Ok(loaded)
}

/// The exit code of a set that cannot be expanded: a generated instance the library rejects
/// is a bug (3), everything else bad input (2).
fn sweep_failure(e: sets::SweepError) -> Failure {
    match e {
        sets::SweepError::Generate(g) => crate::generate_cmd::failure(g),
        e => bad_input(e),
    }
}

/// Reads OUTPUT, refuses it unless it may be continued or replaced, and cleans it (torn last
/// line, repeated keys) before anything is appended; returns the runs kept.
fn prepare_output(args: &BenchArgs) -> Result<Vec<Record>, Failure> {
    let contents = read_records(args.out())?;
    let mut existing = contents.records.clone();
    if let Some(why) = contents.refusal(&args.out().display().to_string(), args.resume, args.overwrite) {
        return Err(bad_input(why));
    }
    if args.overwrite {
        existing.clear();
        rewrite(args.out(), &existing)?;
    } else if contents.needs_cleaning() {
        if contents.torn_tail {
            // A sweep killed while writing a line: that run is done again.
            crate::note!("trlb: {}: dropping an incomplete last line", args.out().display());
        }
        if contents.duplicates > 0 {
            crate::note!(
                "trlb: {}: dropping {} repeated run(s) (the first line of each is kept)",
                args.out().display(),
                contents.duplicates
            );
        }
        rewrite(args.out(), &existing)?;
    }
    Ok(existing)
}

/// The runs (instance x planner x seed) of this shard not in `existing`, each once.
fn queue_missing(
    args: &BenchArgs,
    instances: &[BenchInstance],
    configs: &[PlannerConfig],
    seeds: &[u64],
    shard: Option<Shard>,
    existing: &[Record],
) -> Vec<RunSpec> {
    let names: Vec<String> = configs.iter().map(PlannerConfig::name).collect();
    let runs = sets::runs(instances, &names, seeds, shard, existing);
    if let Some(s) = shard {
        crate::note!(
            "trlb: shard {}/{}: {} of {} runs (the others belong to other shards)",
            s.index,
            s.count,
            runs.total - runs.elsewhere,
            runs.total
        );
    }
    if runs.already > 0 {
        crate::note!(
            "trlb: {} runs already in {}: skipped",
            runs.already,
            args.out().display()
        );
    }
    if runs.repeated > 0 {
        crate::note!(
            "trlb: {} runs repeat an instance given more than once (same content): done once",
            runs.repeated
        );
    }
    runs.todo
}

/// The runs to do and how: `jobs` worker threads, each run bounded by `limit`.
struct Sweep<'a> {
    instances: &'a [BenchInstance],
    configs: &'a [PlannerConfig],
    queue: &'a [RunSpec],
    jobs: usize,
    limit: Duration,
    /// `--first-plan`: every run stops at its first plan.
    first_plan: bool,
    /// This machine, recorded in every line.
    host: Option<String>,
}

impl Sweep<'_> {
    /// Does the queued runs, appending each record to OUTPUT (and to `all`) as it arrives;
    /// returns the number of internal errors.
    fn run(&self, args: &BenchArgs, all: &mut Vec<Record>) -> Result<usize, Failure> {
        let mut output = LineWriter::append(args.out())?;
        let bar = progress(self.queue.len() as u64, args.quiet);
        let next = AtomicUsize::new(0);
        let (tx, rx) = mpsc::channel::<Record>();
        let mut internal_errors = 0usize;
        let mut io_error = None;
        let cancel = crate::interrupt::token();
        let recorded_before = all.len();
        std::thread::scope(|scope| {
            for _ in 0..self.jobs.min(self.queue.len()) {
                let tx = tx.clone();
                let next = &next;
                scope.spawn(move || {
                    // After SIGINT/SIGTERM no run starts, and a run it stopped is not recorded
                    // (its figures are cut short): a resume does it again.
                    while !cancel.is_cancelled() {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some(job) = self.queue.get(k) else { break };
                        let config = &self.configs[job.planner];
                        let Some(r) = run_one(
                            &self.instances[job.instance],
                            config,
                            job.seed,
                            self.limit,
                            self.first_plan,
                            &self.host,
                            cancel,
                        ) else {
                            break;
                        };
                        if tx.send(r).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            for r in rx {
                if r.status == RunStatus::Error {
                    internal_errors += 1;
                    bar.suspend(|| {
                        crate::note!(
                            "trlb: internal error on {}: {}",
                            r.instance,
                            r.error.as_deref().unwrap_or("")
                        )
                    });
                }
                // Only this thread writes, one line at a time; after a failed write nothing
                // more is written (a torn line stays last, for the next resume to drop).
                if io_error.is_none()
                    && let Err(e) = output.write(&r)
                {
                    io_error = Some(e);
                }
                let status = r.status.as_str();
                bar.set_message(format!(
                    "{} {status} {}",
                    r.stats.plan.planner,
                    short(&r.instance)
                ));
                bar.inc(1);
                all.push(r);
            }
        });
        bar.finish_and_clear();
        if let Some(e) = io_error.or_else(|| output.sync().err()) {
            return Err(bad_input(format!("{}: cannot write: {e}", args.out().display())));
        }
        if cancel.is_cancelled() {
            return Err(Failure {
                code: crate::interrupt::INTERRUPTED_EXIT,
                message: format!(
                    "interrupted (SIGINT or SIGTERM): {} of {} runs recorded in {}; the same command resumes",
                    all.len() - recorded_before,
                    self.queue.len(),
                    args.out().display()
                ),
            });
        }
        Ok(internal_errors)
    }
}

/// The summary table, plots and OMPL logs of `all`, then the exit status.
fn finish(
    args: &BenchArgs,
    all: &[Record],
    internal_errors: usize,
    started: Option<(Instant, u64)>,
) -> Result<(), Failure> {
    let cells = summary::summarise(all);
    crate::out::stdout(summary::table(&cells))?;
    let fits = summary::exponent_lines(&cells);
    if !fits.is_empty() {
        crate::out::stdout(format!("\n{fits}"))?;
    }
    if let Some(path) = &args.plot {
        crate::write(path, &plot::svg(&cells))?;
        crate::note!("wrote {}", path.display());
    }
    if let Some(path) = &args.anytime_plot {
        crate::write(path, &anytime::svg(all))?;
        crate::note!("wrote {}", path.display());
    }
    if let Some(dir) = &args.ompl {
        std::fs::create_dir_all(dir)
            .map_err(|e| bad_input(format!("{}: cannot create: {e}", dir.display())))?;
        let (unix, secs) = match started {
            Some((t, unix)) => (unix, t.elapsed().as_secs_f64()),
            None => (now_unix(), 0.0),
        };
        let logs = ompl::logs(all, unix, secs);
        for (name, text) in &logs {
            crate::write(&dir.join(name), text)?;
        }
        crate::note!("wrote {} OMPL logs to {}", logs.len(), dir.display());
    }
    if internal_errors > 0 {
        return Err(Failure {
            code: 3,
            message: format!("{internal_errors} runs hit an internal error (recorded with status \"error\")"),
        });
    }
    Ok(())
}

/// Seconds since the Unix epoch.
fn now_unix() -> u64 {
    SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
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

fn run_one(
    inst: &BenchInstance,
    config: &PlannerConfig,
    seed: u64,
    limit: Duration,
    first_plan: bool,
    host: &Option<String>,
    cancel: &trlb::CancelToken,
) -> Option<Record> {
    let mut budget = Budget::with_time_limit(limit).with_cancel(cancel.clone());
    if first_plan {
        budget = budget.with_first_plan_only();
    }
    let name = config.name();
    let host = host.clone();
    let solved = trlb::solve(&inst.instance, config, seed, &budget);
    if cancel.is_cancelled() {
        return None;
    }
    // A planner error, or (a bug) an outcome of another run: recorded as an internal error.
    let planned = solved.map_err(|e| e.to_string()).and_then(|out| {
        let run = RunResult::Planned(&out);
        sets::record(inst, &name, seed, limit, run, host.clone()).map_err(|e| e.to_string())
    });
    let mut record = planned.unwrap_or_else(|error| {
        let failed = RunResult::Failed {
            error,
            time_s: budget.elapsed().as_secs_f64(),
        };
        sets::record(inst, &name, seed, limit, failed, host).expect("a failed run is never of another run")
    });
    record.first_plan = first_plan;
    Some(record)
}
