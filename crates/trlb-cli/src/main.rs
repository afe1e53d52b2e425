//! The `trlb` command: a thin front end over the `trlb` library and the `trlb-io` formats.
//!
//! Exit codes: 0 success, 1 a "no" answer (no plan found, invalid plan), 2 bad input or
//! usage, 3 internal failure (a bug: e.g. a planner produced a plan the validator rejects, or
//! an environment failure such as a full disk), 141 standard output closed by its reader
//! (see [`out`]).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use clap::{Parser, Subcommand};
use trlb::{Budget, Instance, PlannerConfig};

mod bench;
mod export;
mod generate_cmd;
mod interrupt;
mod limit;
mod out;
mod render;
mod robot;

use out::write;

/// The example instance bundled with the binary (`trlb demo`).
const DEMO_INSTANCE: &str = include_str!("../../../examples/demo.json");

#[derive(Parser)]
#[command(
    name = "trlb",
    version,
    about = "Tabletop rearrangement with lazy buffers (TRLB, ICRA 2022)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write the instance as trlb-instance/1.
    Convert {
        /// Instance file, heteTORO file, or START.json+GOAL.json (TRLB pair).
        instance: String,
        /// Output file.
        #[arg(short, long)]
        output: PathBuf,
        /// Folder of heteTORO named shapes (default: <root>/shapes beside instances/).
        #[arg(long)]
        shapes: Option<PathBuf>,
        /// Wall-clock limit in seconds for reading and validating the instance (default: none;
        /// exit 1 when hit).
        #[arg(long)]
        time_limit: Option<f64>,
        #[command(flatten)]
        unit: robot::UnitArg,
    },
    /// Objects, dependency graph, components, monotonicity and lower bound.
    Inspect {
        /// Instance file, heteTORO file, or START.json+GOAL.json.
        instance: String,
        /// One JSON object instead of text.
        #[arg(long)]
        json: bool,
        /// Folder of heteTORO named shapes.
        #[arg(long)]
        shapes: Option<PathBuf>,
        /// Wall-clock limit in seconds for reading and validating the instance and for the
        /// lower bound (default: none, the lower bound gets at most 2 s; exit 1 when hit).
        #[arg(long)]
        time_limit: Option<f64>,
        #[command(flatten)]
        unit: robot::UnitArg,
    },
    /// Plan, validate and write trlb-plan/1 (standard output without -o).
    Solve {
        /// Instance file, heteTORO file, or START.json+GOAL.json.
        instance: String,
        /// Planner in the paper's notation, e.g. RBM-SP-BST, TBM-OPT-ST, RO-SP-OS, RBM-SP-BST-PP.
        #[arg(long, default_value = trlb::DEFAULT_PLANNER)]
        planner: String,
        /// Seed: the same instance, planner and seed give the same plan.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Wall-clock limit in seconds.
        #[arg(long, default_value_t = 10.0)]
        time_limit: f64,
        /// Cap on local-planner calls (tree expansions, one-shot attempts).
        #[arg(long)]
        max_expansions: Option<u64>,
        /// Cap on search-tree nodes (memory bound).
        #[arg(long)]
        max_tree_nodes: Option<usize>,
        /// Cap on narrow-phase collision tests of the whole run (status check_limit).
        #[arg(long)]
        max_checks: Option<u64>,
        /// Cap on states of the searches inside local-planner calls (RBM's running-buffer
        /// search, PP's unlabeled search) of the whole run (status state_limit).
        #[arg(long)]
        max_states: Option<u64>,
        /// Stop at the first plan (the anytime planner `auto` skips its improvement phase).
        #[arg(long)]
        first_plan: bool,
        /// What to optimise: actions (default), travel, time, weighted or makespan (the
        /// planner's name gets @OBJECTIVE).
        #[arg(long)]
        objective: Option<String>,
        #[command(flatten)]
        robot: robot::RobotArgs,
        /// Plan file to write.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Folder of heteTORO named shapes.
        #[arg(long)]
        shapes: Option<PathBuf>,
    },
    /// Replay a plan: exit 0 and a summary when valid, 1 and the first violation when not.
    Check {
        /// Instance file, heteTORO file, or START.json+GOAL.json.
        instance: String,
        /// Plan file (trlb-plan/1).
        plan: PathBuf,
        /// Folder of heteTORO named shapes.
        #[arg(long)]
        shapes: Option<PathBuf>,
        /// Wall-clock limit in seconds for reading and validating the instance (default: none;
        /// exit 1 when hit).
        #[arg(long)]
        time_limit: Option<f64>,
        #[command(flatten)]
        robot: robot::RobotArgs,
    },
    /// The main job on the bundled example: inspect, plan, check, write the plan and an HTML player.
    Demo {
        /// Plan file to write.
        #[arg(short, long, default_value = "demo-plan.json")]
        output: PathBuf,
        /// HTML player of the plan to write (default: demo.html beside the plan file).
        #[arg(long)]
        html: Option<PathBuf>,
    },
    /// Draw the instance (start solid, goal dashed) or the plan: .svg, .png, .gif or .html.
    Render(render::RenderArgs),
    /// Make seeded random instances (discs, rectangles, ellipses, polygons, mixes, dense-small, lattice).
    Generate(generate_cmd::GenerateArgs),
    /// Sweep instance sets x planners x seeds in parallel: JSON lines, summary, plots.
    Bench(bench::BenchArgs),
    /// Write a plan's gripper trajectory (--trajectory, metres) and/or the MuJoCo scene (--mjcf).
    Export(export::ExportArgs),
}

/// A failure with its exit code.
#[derive(Debug)]
struct Failure {
    code: u8,
    message: String,
}

fn bad_input(e: impl std::fmt::Display) -> Failure {
    Failure {
        code: 2,
        message: e.to_string(),
    }
}

fn main() -> ExitCode {
    limit::start_clock();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            // `--help` into a closed pipe or a full disk: the same rules as other output.
            return match e.print() {
                Ok(()) => ExitCode::from(code),
                Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => {
                    ExitCode::from(out::BROKEN_PIPE_EXIT)
                }
                Err(_) => ExitCode::from(if code == 0 { 3 } else { code }),
            };
        }
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            if !f.message.is_empty() {
                note!("trlb: {}", f.message);
            }
            ExitCode::from(f.code)
        }
    }
}

fn load(instance: &str, shapes: Option<&Path>) -> Result<Instance, Failure> {
    trlb_io::load_instance(instance, shapes).map_err(bad_input)
}

fn run(command: Command) -> Result<(), Failure> {
    match command {
        Command::Convert {
            instance,
            output,
            shapes,
            time_limit,
            unit,
        } => {
            let deadline = limit::command_deadline(time_limit)?;
            out::refuse_inputs(&output, &out::instance_files(&instance))?;
            let inst = unit.apply(limit::load_within(deadline.as_ref(), &instance, shapes)?)?;
            write(&output, &trlb_io::instance_to_json(&inst))
        }
        Command::Inspect {
            instance,
            json,
            shapes,
            time_limit,
            unit,
        } => {
            let deadline = limit::command_deadline(time_limit)?;
            let inst = unit.apply(limit::load_within(deadline.as_ref(), &instance, shapes)?)?;
            let cap = Duration::from_secs(2);
            let budget = match &deadline {
                Some(d) => d.budget_capped(cap),
                None => Budget::with_time_limit(cap),
            };
            out::stdout(inspect_report(&inst, json, &budget))
        }
        Command::Solve {
            instance,
            planner,
            seed,
            time_limit,
            max_expansions,
            max_tree_nodes,
            max_checks,
            max_states,
            first_plan,
            objective,
            robot,
            output,
            shapes,
        } => {
            let config: PlannerConfig = planner.parse().map_err(bad_input)?;
            let config = robot::with_objective(config, objective.as_deref())?;
            let deadline = limit::Deadline::new(time_limit)?
                .with_caps(max_expansions, max_tree_nodes)
                .with_max_checks(max_checks)
                .with_max_states(max_states)
                .with_first_plan(first_plan);
            if let Some(path) = &output {
                out::refuse_inputs(path, &out::instance_files(&instance))?;
            }
            let planned = deadline
                .load(&instance, shapes)
                .and_then(|inst| robot.apply(inst))
                .and_then(|inst| solve(&inst, &config, seed, deadline, &instance));
            match (planned, output) {
                (Ok(text), Some(path)) => write(&path, &text),
                (Ok(text), None) => out::stdout(text),
                (Err(f), Some(path)) => Err(kept_old_output(f, &path)),
                (Err(f), None) => Err(f),
            }
            .and_then(|()| interrupted("wrote the best plan found before it"))
        }
        Command::Check {
            instance,
            plan,
            shapes,
            time_limit,
            robot,
        } => {
            let deadline = limit::command_deadline(time_limit)?;
            let inst = limit::load_within(deadline.as_ref(), &instance, shapes)?;
            check(inst, &plan, robot)
        }
        Command::Generate(args) => generate_cmd::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Export(args) => export::run(args),
        Command::Render(args) => {
            let summary = render::run(&args).map_err(|e| Failure {
                code: e.code,
                message: e.message,
            })?;
            out::stdout_line(summary)
        }
        Command::Demo { output, html } => demo(&output, html),
    }
}

/// `trlb check`: replays the plan file with the independent checker, and its schedule over
/// the robot's arms, when it has one, with the schedule validator.
fn check(inst: Instance, plan: &Path, robot: robot::RobotArgs) -> Result<(), Failure> {
    let inst = robot.apply(inst)?;
    let (actions, schedule) = trlb_io::read_plan_and_schedule(&inst, plan).map_err(bad_input)?;
    match trlb::validate(&inst, &actions) {
        Ok(s) => {
            let e = trlb::execution::measure(&inst, &actions);
            // Exact figures (a checker's output is for recomputing), with the rounded
            // headline's reading of them after.
            let headline = trlb_io::figures::Headline::of(&inst, &actions, None);
            let time = match e.time_s {
                Some(t) => format!("execution time {} s", trlb::display_number(t)),
                None => trlb_io::figures::UNKNOWN_TIME.replace("robot time", "execution time"),
            };
            let schedule = match &schedule {
                Some(schedule) => check_schedule(&inst, &actions, schedule)?,
                None => String::new(),
            };
            out::stdout_line(format_args!(
                "valid: {} actions, {} to buffers, running buffer {}, objects moved more than once: {:?}\n\
                 travel {}, {time}, weighted actions {}\n{}{schedule}",
                s.actions,
                s.buffers,
                s.running_buffer,
                s.moved_more_than_once,
                trlb::display_number(e.travel),
                trlb::display_number(e.weighted_actions),
                headline.line()
            ))
        }
        Err(v) => Err(Failure {
            code: 1,
            message: format!("invalid plan: {v}"),
        }),
    }
}

/// The schedule of a valid plan checked by [`trlb::arms::validate_schedule`] (the file's
/// `end`s and makespan included): the lines `trlb check` adds (exact figures; idle is the
/// makespan less the arm's busy time), or exit 1 with the first violation.
fn check_schedule(
    inst: &Instance,
    actions: &[trlb::Action],
    schedule: &trlb::arms::Schedule,
) -> Result<String, Failure> {
    let s = trlb::arms::validate_schedule(inst, actions, schedule).map_err(|v| Failure {
        code: 1,
        message: format!("invalid schedule: {v}"),
    })?;
    let mut lines = format!(
        "\nschedule ({}): makespan {} s over {} arms, {} handoff{}",
        schedule.scheduler.as_str(),
        trlb::display_number(s.makespan),
        s.actions_per_arm.len(),
        s.handoffs,
        if s.handoffs == 1 { "" } else { "s" }
    );
    for (arm, (n, busy)) in s.actions_per_arm.iter().zip(&s.busy_s).enumerate() {
        lines.push_str(&format!(
            "\narm {arm}: {n} actions, busy {} s, idle {} s",
            trlb::display_number(*busy),
            trlb::display_number(s.makespan - busy)
        ));
    }
    Ok(lines)
}

/// `trlb demo`: plans the built-in instance, checks the plan and writes it with an HTML player.
fn demo(output: &Path, html: Option<PathBuf>) -> Result<(), Failure> {
    let inst = trlb_io::instance_from_json(DEMO_INSTANCE).map_err(|e| Failure {
        code: 3,
        message: e.to_string(),
    })?;
    let html = html.unwrap_or_else(|| output.with_file_name("demo.html"));
    out::refuse_same_outputs(&[("-o", output), ("--html", &html)])?;
    out::stdout(inspect_report(
        &inst,
        false,
        &Budget::with_time_limit(Duration::from_secs(2)),
    ))?;
    let config = PlannerConfig::default();
    let text = solve(
        &inst,
        &config,
        0,
        limit::Deadline::new(10.0)?,
        "examples/demo.json",
    )?;
    write(output, &text)?;
    let actions = trlb_io::read_plan_file(&inst, output).map_err(bad_input)?;
    let s = trlb::validate(&inst, &actions).map_err(|v| Failure {
        code: 3,
        message: v.to_string(),
    })?;
    out::stdout_line(format_args!(
        "planned with {config}: {} actions, {} buffers; checked valid; wrote {}",
        s.actions,
        s.buffers,
        output.display()
    ))?;
    let stats = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|mut v| v.get_mut("stats").map(serde_json::Value::take));
    write(
        &html,
        &render::player_html(
            &inst,
            &actions,
            stats.as_ref(),
            None,
            inst.name().unwrap_or("trlb demo"),
        ),
    )?;
    out::stdout_line(format_args!(
        "wrote the HTML player {} (open it in a browser)",
        html.display()
    ))
}

/// A failed `solve -o PATH` does not touch `PATH`; when it holds an earlier file, the message
/// says so, so that an older plan is not taken for the result of this run.
fn kept_old_output(mut f: Failure, path: &Path) -> Failure {
    if f.code != out::BROKEN_PIPE_EXIT && path.is_file() {
        f.message.push_str(&format!(
            "; {} was not written and still holds an earlier file",
            path.display()
        ));
    }
    f
}

fn solve(
    inst: &Instance,
    config: &PlannerConfig,
    seed: u64,
    deadline: limit::Deadline,
    label: &str,
) -> Result<String, Failure> {
    let budget = deadline.budget(inst);
    let out = trlb::solve(inst, config, seed, &budget).map_err(|e| Failure {
        // An instance too large for the planner is bad input; an invalid plan is our bug.
        code: if e.is_bad_input() { 2 } else { 3 },
        message: e.to_string(),
    })?;
    let st = &out.stats;
    match &out.plan {
        Some(plan) => {
            note!(
                "trlb: {}{} with {config} seed {seed}: {:.3} s{}, {} expansions, {} tree nodes{}",
                report_figures(inst, st),
                weighted_note(config, st),
                st.time_s,
                first_plan_note(st),
                st.expansions,
                st.tree_nodes,
                peak_memory(st)
            );
            Ok(trlb_io::plan_to_json(inst, plan, Some(label)))
        }
        None => Err(Failure {
            code: if out.status == trlb::Status::Cancelled {
                interrupt::INTERRUPTED_EXIT
            } else {
                1
            },
            message: format!(
                "no plan: {} ({} with seed {}, {:.3} s, {} expansions, {} tree nodes{})",
                out.status.describe(),
                config,
                seed,
                st.time_s,
                st.expansions,
                st.tree_nodes,
                peak_memory(st)
            ),
        }),
    }
}

/// Exit 130 (with `what` was done) when SIGINT or SIGTERM stopped the command's planning.
fn interrupted(what: &str) -> Result<(), Failure> {
    if interrupt::requested() {
        return Err(Failure {
            code: interrupt::INTERRUPTED_EXIT,
            message: format!("interrupted (SIGINT or SIGTERM): {what}"),
        });
    }
    Ok(())
}

/// The plan's headline as the player writes it, with the lower bound before the
/// certificate: `72 actions (9 to buffers), lower bound 70, gap 2.9 %, robot ≈ 2 min 31 s,
/// travel 51.5 m` (trlb_io::figures rounds every number).
fn report_figures(inst: &Instance, st: &trlb::Stats) -> String {
    let h = trlb_io::figures::Headline {
        actions: st.actions,
        buffers: st.buffers,
        lower_bound: Some(st.lower_bound),
        time_s: st.execution_time_s,
        travel: st.travel,
        unit: inst.unit(),
    };
    let mut parts = h.parts();
    parts.insert(1, format!("lower bound {}", st.lower_bound));
    parts.join(", ")
}

/// `, weighted actions 14` when the planner optimises the weighted action count.
fn weighted_note(config: &PlannerConfig, st: &trlb::Stats) -> String {
    if config.objective() != trlb::Objective::Weighted {
        return String::new();
    }
    format!(", weighted actions {}", trlb::display_number(st.weighted_actions))
}

/// ` (first plan 0.004 s, 3 improvements)` when the run improved on its first plan.
fn first_plan_note(st: &trlb::Stats) -> String {
    match st.improvements.as_slice() {
        [first, _, ..] => format!(
            " (first plan {} actions at {:.3} s, {} improvements)",
            first.actions,
            first.time_s,
            st.improvements.len() - 1
        ),
        _ => String::new(),
    }
}

/// `, peak memory 12.3 MiB` (the process's peak resident set size), or nothing where the
/// platform does not report it.
fn peak_memory(st: &trlb::Stats) -> String {
    st.peak_rss_bytes.map_or_else(String::new, |b| {
        format!(", peak memory {:.1} MiB", b as f64 / MIB)
    })
}

/// Bytes in a mebibyte.
const MIB: f64 = (1u64 << 20) as f64;

/// `workspace: 1 m x 1 m (unit mm), robot speed 0.5 m/s`, or without a unit the plain
/// numbers and how to give one.
fn units_line(inst: &Instance) -> String {
    let ws = inst.workspace();
    let unit = inst.unit();
    let side = |x: f64| match unit {
        Some(u) => trlb_io::figures::length(x, Some(u)),
        None => trlb_io::figures::significant(x, 4),
    };
    let sides = format!("workspace: {} x {}", side(ws.width), side(ws.height));
    let speed = inst.robot().speed;
    match unit {
        Some(u) => format!(
            "{sides} (unit {u}), robot speed {} m/s",
            trlb_io::figures::significant(speed * u.metres(), 3)
        ),
        None if inst.robot().speed_given => format!(
            "{sides} (no unit), robot speed {} units/s",
            trlb_io::figures::significant(speed, 3)
        ),
        None => format!("{sides} (no unit: --unit m, cm, mm or in gives robot times and lengths)"),
    }
}

/// With several arms, `\narms: 2, each reaching x 0 to 1000, y 0 to 1000; ...` (the box of
/// each arm's reach) and the separation; empty for a single arm.
fn arms_line(inst: &Instance) -> String {
    let robot = inst.robot();
    if robot.arms.is_empty() {
        return String::new();
    }
    let n = |x: f64| trlb_io::figures::significant(x, 4);
    let reach: Vec<String> = robot
        .arms
        .iter()
        .enumerate()
        .map(|(k, a)| match a.reach.bounds(a.base) {
            None => format!("arm {k} the whole table"),
            Some(b) => format!(
                "arm {k} x {} to {}, y {} to {}",
                n(b[0]),
                n(b[1]),
                n(b[2]),
                n(b[3])
            ),
        })
        .collect();
    format!(
        "\narms: {}, reaching {}; separation {}",
        robot.arms.len(),
        reach.join("; "),
        n(robot.arm_separation)
    )
}

fn inspect_report(inst: &Instance, json: bool, budget: &Budget) -> String {
    let r = trlb::inspect(inst, budget);
    if json {
        let v = serde_json::json!({
            "objects": r.objects,
            "moving": r.moving,
            "edges": r.edges,
            "scc_sizes": r.scc_sizes(),
            "components": r.components,
            "monotone": r.monotone,
            "lower_bound": r.lower_bound.value,
            "lower_bound_exact": r.lower_bound.exact,
            "density": inst.density(),
            "unit": inst.unit().map(|u| u.to_string()),
            "metres_per_unit": inst.unit().map(|u| u.metres()),
        });
        format!(
            "{}\n",
            serde_json::to_string_pretty(&v).expect("JSON values serialise")
        )
    } else {
        let mut sizes = r.scc_sizes();
        sizes.sort_unstable_by(|a, b| b.cmp(a));
        format!(
            "objects: {} ({} not at goal), density {:.3}\n{}\ndependency graph: {} edges; {} strongly connected components, largest {:?}\nmonotone: {}\nlower bound on actions: {}{}\n",
            r.objects,
            r.moving,
            inst.density(),
            units_line(inst) + &arms_line(inst),
            r.edges.len(),
            sizes.len(),
            &sizes[..sizes.len().min(5)],
            r.monotone,
            r.lower_bound.value,
            if r.lower_bound.exact {
                " (exact)"
            } else {
                " (weaker bound: exact value not computed within budget)"
            }
        )
    }
}
