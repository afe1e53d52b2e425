//! `trlb render`: pictures of instances and plans.
//!
//! - `.svg`: hand-written SVG (numbers with at most 3 decimals, so the output is byte-stable
//!   and snapshot-testable). Without a plan: the instance (start footprints filled, goal
//!   footprints dashed in the same colour, ids, optional dependency-graph arrows). With a
//!   plan: the arrangement after `--step K` actions, or a grid of steps.
//! - `.png`: the same picture rasterised with resvg.
//! - `.gif`: the plan animated, each action an object lifting, travelling and landing.
//! - `.html`: a self-contained player (inline CSS/JS, instance and plan embedded as JSON).
//! - `--gantt` (`.svg`, `.png`): the Gantt chart of the plan's schedule over several arms
//!   (`trlb_render::gantt_svg`); the player shows the same chart and colours each action by
//!   its arm.
//!
//! Conventions of every picture (the paper's figures): the current footprint is filled,
//! the goal footprint is dashed in the same colour, an object sitting at a buffer is drawn
//! transparent with a dotted outline. The workspace has y up; pictures flip it.
//!
//! Invariant: this module only draws. It never plans and never changes a plan; a plan that
//! the validator rejects is still drawn (with a warning), since seeing it helps debugging.

mod html;
mod raster;

use std::path::{Path, PathBuf};

use trlb::{Action, Budget, Instance};
use trlb_render::{self as svg, DEFAULT_PANEL_WIDTH, DEFAULT_WIDTH, MAX_PANELS, grid_steps};

pub use html::player_html;

/// Flags of `trlb render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// Instance file, heteTORO file, or START.json+GOAL.json.
    pub instance: String,
    /// Plan file (trlb-plan/1) to draw or animate.
    pub plan: Option<PathBuf>,
    /// Output file; its extension picks the format: .svg, .png, .gif or .html.
    #[arg(short, long)]
    pub output: PathBuf,
    /// With a plan, .svg/.png only: draw the arrangement after K actions (0 = start)
    /// instead of a grid of steps.
    #[arg(long, value_name = "K")]
    pub step: Option<usize>,
    /// With a plan that has a schedule (several arms), .svg/.png only: draw the schedule's
    /// Gantt chart (a row per arm, a bar per action) instead of the arrangement.
    #[arg(long)]
    pub gantt: bool,
    /// Columns of the grid of steps (default: about the square root of the panel count).
    #[arg(long)]
    pub columns: Option<usize>,
    /// Draw the start-to-goal dependency-graph edges as arrows (instance pictures):
    /// an arrow a -> b means a's goal overlaps b's start, so b must move first.
    #[arg(long)]
    pub arrows: bool,
    /// Width of the picture in pixels (default: 800; 300 a panel for grids; 480 for .gif).
    #[arg(long)]
    pub width: Option<u32>,
    /// Frames drawn for each action of an animated .gif (lift, travel, land).
    #[arg(long, default_value_t = 8)]
    pub frames_per_action: usize,
    /// Folder of heteTORO named shapes.
    #[arg(long)]
    pub shapes: Option<PathBuf>,
    /// The unit and robot model the player's headline measures the plan with.
    #[command(flatten)]
    pub robot: crate::robot::RobotArgs,
}

/// Why rendering failed, with the process exit code (2 bad input or usage, 3 internal).
#[derive(Debug)]
pub struct RenderError {
    /// Exit code for the process.
    pub code: u8,
    /// One line for standard error.
    pub message: String,
}

impl RenderError {
    fn bad_input(message: impl std::fmt::Display) -> Self {
        RenderError {
            code: 2,
            message: message.to_string(),
        }
    }

    fn internal(message: impl std::fmt::Display) -> Self {
        RenderError {
            code: 3,
            message: message.to_string(),
        }
    }
}

/// The output formats, chosen by the output file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// A raster picture.
    Png,
    /// An animation of the plan.
    Gif,
    /// A self-contained interactive player.
    Html,
}

impl Format {
    /// The format named by `path`'s extension (case-insensitive); an error names the path.
    pub fn from_path(path: &Path) -> Result<Format, RenderError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        match ext.as_str() {
            "svg" => Ok(Format::Svg),
            "png" => Ok(Format::Png),
            "gif" => Ok(Format::Gif),
            "html" | "htm" => Ok(Format::Html),
            _ => Err(RenderError::bad_input(format!(
                "{}: unknown output extension {:?}: use .svg, .png, .gif or .html",
                path.display(),
                ext
            ))),
        }
    }
}

/// Default width of a GIF frame: modest, so files and encoding times stay small.
const DEFAULT_GIF_WIDTH: u32 = 480;

/// Most object drawings in a grid of steps (panels x objects): a grid of a large instance
/// gets fewer panels (at least the start and the end), so a 20,000-object plan draws 2
/// panels (a PNG in seconds) instead of 36 (a 600 MB SVG the rasteriser cannot take).
pub const GRID_MAX_DRAWN: usize = 40_000;

/// Most work in an animated GIF, in frames x (objects + 15): every frame draws every object,
/// plus a fixed cost per frame (background, quantisation, encoding) worth about fifteen
/// objects. At the limit a GIF takes about 30 s at the default width (measured with a release
/// build: 16,001 frames of the 5-object demo in 37.9 s, 137 frames of 1,800 discs in 29.2 s,
/// i.e. about 0.12 ms an object and 1.8 ms a frame). Longer animations are refused with the
/// alternatives (fewer frames per action, pictures of single steps, or the HTML player, which
/// has no such limit).
pub const GIF_MAX_WORK: usize = 250_000;

/// Runs `trlb render`: loads, draws, writes atomically; returns a one-line summary.
pub fn run(args: &RenderArgs) -> Result<String, RenderError> {
    let format = Format::from_path(&args.output)?;
    check_flags(args, format)?;
    let mut inputs = crate::out::instance_files(&args.instance);
    inputs.extend(args.plan.clone());
    crate::out::refuse_inputs(&args.output, &inputs).map_err(RenderError::from)?;
    let inst =
        trlb_io::load_instance(&args.instance, args.shapes.as_deref()).map_err(RenderError::bad_input)?;
    let inst = args.robot.apply(inst).map_err(RenderError::from)?;
    let plan = match &args.plan {
        Some(path) => Some(LoadedPlan::read(&inst, path)?),
        None => None,
    };
    if let Some(p) = &plan {
        match trlb::validate(&inst, &p.actions) {
            Err(v) => crate::note!("trlb: warning: the plan is not valid ({v}); drawing it anyway"),
            Ok(_) => {
                if let Some(s) = &p.schedule
                    && let Err(v) = trlb::arms::validate_schedule(&inst, &p.actions, s)
                {
                    crate::note!("trlb: warning: the schedule is not valid ({v}); drawing it anyway");
                }
            }
        }
    }
    let (bytes, what) = draw(format, &inst, plan.as_ref(), args)?;
    crate::out::write_bytes(&args.output, &bytes).map_err(RenderError::from)?;
    Ok(format!("wrote {} ({what})", args.output.display()))
}

/// The flags' own rules and their combinations with the output format and the plan, before
/// anything is read.
fn check_flags(args: &RenderArgs, format: Format) -> Result<(), RenderError> {
    if let Some(w) = args.width
        && !(64..=8192).contains(&w)
    {
        return Err(RenderError::bad_input(format!(
            "--width must be between 64 and 8192 pixels, got {w}"
        )));
    }
    if !(3..=60).contains(&args.frames_per_action) {
        return Err(RenderError::bad_input(format!(
            "--frames-per-action must be between 3 and 60, got {}",
            args.frames_per_action
        )));
    }
    if args.columns == Some(0) {
        return Err(RenderError::bad_input("--columns must be at least 1"));
    }
    if args.step.is_some() && args.plan.is_none() {
        return Err(RenderError::bad_input("--step needs a PLAN file"));
    }
    if args.step.is_some() && !matches!(format, Format::Svg | Format::Png) {
        return Err(RenderError::bad_input(
            "--step applies to .svg and .png output only",
        ));
    }
    if args.gantt && args.plan.is_none() {
        return Err(RenderError::bad_input("--gantt needs a PLAN file"));
    }
    if args.gantt && !matches!(format, Format::Svg | Format::Png) {
        return Err(RenderError::bad_input(
            "--gantt applies to .svg and .png output only (the .html player shows the chart by itself)",
        ));
    }
    if args.gantt && args.step.is_some() {
        return Err(RenderError::bad_input(
            "--gantt and --step draw different pictures: give one",
        ));
    }
    if format == Format::Gif && args.plan.is_none() {
        return Err(RenderError::bad_input(
            "an animated .gif needs a PLAN file (draw the instance alone as .svg or .png)",
        ));
    }
    Ok(())
}

/// The output file's bytes and what they show (for the summary line).
fn draw(
    format: Format,
    inst: &Instance,
    plan: Option<&LoadedPlan>,
    args: &RenderArgs,
) -> Result<(Vec<u8>, String), RenderError> {
    let labels = match format {
        Format::Svg => svg::Labels::Text,
        _ => svg::Labels::Strokes,
    };
    let drawn = match (format, plan) {
        (Format::Html, _) => {
            let (actions, stats, schedule) = match plan {
                Some(p) => (&p.actions[..], p.stats.as_ref(), p.schedule.as_ref()),
                None => (&[][..], None, None),
            };
            let title = html_title(inst, &args.instance);
            let gantt = if schedule.is_some() { ", a Gantt chart" } else { "" };
            (
                player_html(inst, actions, stats, schedule, &title).into_bytes(),
                format!("HTML player, {} actions{gantt}", actions.len()),
            )
        }
        (Format::Gif, Some(p)) => gif(inst, p, args)?,
        (Format::Gif, None) => unreachable!("check_flags refuses a GIF without a plan"),
        (Format::Svg | Format::Png, _) => {
            let picture = picture_svg(inst, plan, args, labels)?;
            if format == Format::Svg {
                (picture.svg.into_bytes(), picture.what)
            } else {
                let png = raster::png(&picture.svg).map_err(RenderError::internal)?;
                (png, picture.what)
            }
        }
    };
    Ok(drawn)
}

/// The animated GIF of `p`, refused beyond [`GIF_MAX_WORK`].
fn gif(inst: &Instance, p: &LoadedPlan, args: &RenderArgs) -> Result<(Vec<u8>, String), RenderError> {
    let width = args.width.unwrap_or(DEFAULT_GIF_WIDTH);
    let frames = 1 + p.actions.len() * args.frames_per_action;
    let work = frames.saturating_mul(inst.len() + 15);
    if work > GIF_MAX_WORK {
        return Err(RenderError::bad_input(format!(
            "{}: a GIF of {} actions of {} objects at {} frames per action is {frames} frames x ({} objects + 15) = {work} units of drawing; the limit is {GIF_MAX_WORK} (about 30 s): use fewer --frames-per-action (3 at least), draw single steps with --step K as .png, or write the .html player, which has no limit",
            args.output.display(),
            p.actions.len(),
            inst.len(),
            args.frames_per_action,
            inst.len()
        )));
    }
    let gif =
        raster::animate(inst, &p.actions, width, args.frames_per_action).map_err(RenderError::internal)?;
    Ok((
        gif.bytes,
        format!("{} frames of {}x{} px", gif.frames, gif.width, gif.height),
    ))
}

/// A plan file: its actions, its schedule and its free-form `stats` object, if any.
struct LoadedPlan {
    path: PathBuf,
    actions: Vec<Action>,
    schedule: Option<trlb::arms::Schedule>,
    stats: Option<serde_json::Value>,
}

impl LoadedPlan {
    fn read(inst: &Instance, path: &Path) -> Result<LoadedPlan, RenderError> {
        let (actions, schedule) =
            trlb_io::read_plan_and_schedule(inst, path).map_err(RenderError::bad_input)?;
        // read_plan_file has parsed the same text, so this only extracts the stats; only from
        // a regular file (a FIFO cannot be read twice, and its first reading is capped).
        let stats = Some(path)
            .filter(|p| p.is_file())
            .and_then(|p| std::fs::read_to_string(p).ok())
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|mut v| v.get_mut("stats").map(serde_json::Value::take))
            .filter(serde_json::Value::is_object);
        Ok(LoadedPlan {
            path: path.to_path_buf(),
            actions,
            schedule,
            stats,
        })
    }
}

/// An SVG picture and a description for the summary line.
struct Picture {
    svg: String,
    what: String,
}

fn picture_svg(
    inst: &Instance,
    plan: Option<&LoadedPlan>,
    args: &RenderArgs,
    labels: svg::Labels,
) -> Result<Picture, RenderError> {
    let Some(plan) = plan else {
        let edges = if args.arrows {
            // The same graph `trlb inspect` prints; the budget only bounds the lower bound,
            // which is not drawn.
            let budget = Budget::with_time_limit(std::time::Duration::from_millis(200));
            trlb::inspect(inst, &budget).edges
        } else {
            Vec::new()
        };
        let width = args.width.unwrap_or(DEFAULT_WIDTH);
        return Ok(Picture {
            svg: svg::instance_svg(inst, &edges, width, labels),
            what: format!("instance, {} objects, {} arrows", inst.len(), edges.len()),
        });
    };
    let n = plan.actions.len();
    if args.gantt {
        let Some(schedule) = &plan.schedule else {
            return Err(RenderError::bad_input(format!(
                "{}: --gantt needs a plan with a schedule, and this plan file has none (plans for a robot with several arms have one: docs/formats.md, \"Plan\")",
                plan.path.display()
            )));
        };
        let width = args.width.unwrap_or(DEFAULT_WIDTH);
        let arms = trlb_render::arm_rows(inst, schedule);
        return Ok(Picture {
            svg: svg::gantt_svg(inst, &plan.actions, schedule, width, labels),
            what: format!(
                "Gantt chart of {n} actions over {arms} arms, makespan {}",
                trlb_io::figures::duration(schedule.makespan)
            ),
        });
    }
    if let Some(k) = args.step {
        if k > n {
            return Err(RenderError::bad_input(format!(
                "--step {k} is out of range: the plan has {n} actions, so K is 0..={n}"
            )));
        }
        let width = args.width.unwrap_or(DEFAULT_WIDTH);
        return Ok(Picture {
            svg: svg::snapshot_svg(inst, &plan.actions, k, width, labels),
            what: format!("step {k} of {n}"),
        });
    }
    let panels = (GRID_MAX_DRAWN / inst.len()).clamp(2, MAX_PANELS);
    let steps = grid_steps(n, panels);
    let columns = args
        .columns
        .unwrap_or_else(|| trlb_render::default_columns(steps.len()))
        .min(steps.len());
    let width = args.width.unwrap_or(DEFAULT_PANEL_WIDTH * columns as u32);
    Ok(Picture {
        svg: svg::grid_svg(inst, &plan.actions, &steps, columns, width, labels),
        what: if panels < MAX_PANELS {
            format!(
                "grid of {} steps of {n}; at most {panels} panels for {} objects",
                steps.len(),
                inst.len()
            )
        } else {
            format!("grid of {} steps of {n}", steps.len())
        },
    })
}

fn html_title(inst: &Instance, arg: &str) -> String {
    match inst.name() {
        Some(name) if !name.is_empty() => name.to_string(),
        _ => arg.to_string(),
    }
}

impl From<crate::Failure> for RenderError {
    fn from(f: crate::Failure) -> Self {
        RenderError {
            code: f.code,
            message: f.message,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension() {
        for (p, f) in [
            ("a.svg", Format::Svg),
            ("a.PNG", Format::Png),
            ("x/y.gif", Format::Gif),
            ("p.html", Format::Html),
        ] {
            assert_eq!(Format::from_path(Path::new(p)).unwrap(), f);
        }
        for p in ["a.jpg", "a", "svg"] {
            let e = Format::from_path(Path::new(p)).unwrap_err();
            assert_eq!(e.code, 2);
            assert!(e.message.contains("unknown output extension"), "{}", e.message);
        }
    }
}
