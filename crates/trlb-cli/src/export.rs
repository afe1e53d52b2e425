//! `trlb export`: what a robot or a simulator needs from an instance and a plan: the plan's
//! gripper trajectory (`--trajectory`, `trlb-trajectory/1`) and the MuJoCo scene (`--mjcf`).
//! No planning: the plan is read, checked by the validator, and turned into motion.

use std::path::PathBuf;

use crate::{Failure, bad_input, out, robot};

/// `trlb export INSTANCE [PLAN] --trajectory OUT.json --mjcf OUT.xml`.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// Instance file, heteTORO file, or START.json+GOAL.json.
    pub instance: String,
    /// Plan file (trlb-plan/1); needed by --trajectory.
    pub plan: Option<PathBuf>,
    /// Write the plan's gripper waypoints (trlb-trajectory/1, metres) to this file.
    #[arg(long, value_name = "OUT.json")]
    pub trajectory: Option<PathBuf>,
    /// Write the MuJoCo scene (MJCF: table, objects, mocap gripper, welds) to this file.
    #[arg(long, value_name = "OUT.xml")]
    pub mjcf: Option<PathBuf>,
    /// Metres per instance length unit (0.001 for an instance in millimetres).
    #[arg(long, value_name = "M", default_value_t = 1.0, allow_hyphen_values = true)]
    pub unit_m: f64,
    /// Folder of heteTORO named shapes.
    #[arg(long)]
    pub shapes: Option<PathBuf>,
    #[command(flatten)]
    pub robot: robot::RobotArgs,
}

/// Runs `trlb export`: exit 2 for bad input (no output asked for, a trajectory without a
/// plan, a bad unit), 1 for an invalid plan.
pub fn run(args: ExportArgs) -> Result<(), Failure> {
    if args.trajectory.is_none() && args.mjcf.is_none() {
        return Err(bad_input(
            "export: nothing to write: give --trajectory OUT.json and/or --mjcf OUT.xml",
        ));
    }
    let mut outputs: Vec<(&str, &std::path::Path)> = Vec::new();
    if let Some(p) = &args.trajectory {
        outputs.push(("--trajectory", p));
    }
    if let Some(p) = &args.mjcf {
        outputs.push(("--mjcf", p));
    }
    out::refuse_same_outputs(&outputs)?;
    let mut inputs = out::instance_files(&args.instance);
    inputs.extend(args.plan.iter().cloned());
    for (_, p) in &outputs {
        out::refuse_inputs(p, &inputs)?;
    }
    let inst = trlb_io::load_instance(&args.instance, args.shapes.as_deref()).map_err(bad_input)?;
    let inst = args.robot.apply(inst)?;
    // The unit is checked before anything is written.
    trlb::motion::trajectory(&inst, &[], args.unit_m).map_err(bad_input)?;
    let trajectory = match (&args.trajectory, &args.plan) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(bad_input(
                "export: --trajectory needs a PLAN file (trlb export INSTANCE PLAN --trajectory OUT.json)",
            ));
        }
        (Some(path), Some(plan)) => {
            let actions = trlb_io::read_plan_file(&inst, plan).map_err(bad_input)?;
            trlb::validate(&inst, &actions).map_err(|v| Failure {
                code: 1,
                message: format!("invalid plan: {v}"),
            })?;
            let tr = trlb::motion::trajectory(&inst, &actions, args.unit_m).map_err(bad_input)?;
            let text = trlb_io::trajectory_to_json(
                &inst,
                &tr,
                Some(&args.instance),
                Some(&plan.display().to_string()),
            );
            Some((path, text, tr))
        }
    };
    if let Some((path, text, tr)) = trajectory {
        out::write(path, &text)?;
        out::stdout_line(format_args!(
            "wrote {}: {} actions, {} waypoints, {}",
            path.display(),
            tr.actions.len(),
            2 + 8 * tr.actions.len(),
            trlb_io::figures::duration(tr.duration_s())
        ))?;
    }
    if let Some(path) = &args.mjcf {
        let xml = trlb_io::scene_to_mjcf(&inst, args.unit_m).map_err(bad_input)?;
        out::write(path, &xml)?;
        out::stdout_line(format_args!(
            "wrote {}: MuJoCo scene of {} objects ({} m per unit)",
            path.display(),
            inst.len(),
            trlb::display_number(args.unit_m)
        ))?;
    }
    Ok(())
}
