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
    /// Metres per instance length unit (0.001 for an instance in millimetres), over the
    /// instance's unit (its "unit" or --unit); one of them is needed.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub unit_m: Option<f64>,
    /// Folder of heteTORO named shapes.
    #[arg(long)]
    pub shapes: Option<PathBuf>,
    #[command(flatten)]
    pub robot: robot::RobotArgs,
}

/// Runs `trlb export`: exit 2 for bad input (no output asked for, a trajectory without a
/// plan, no unit or a bad one, a trajectory without a known speed), 1 for an invalid plan.
pub fn run(args: ExportArgs) -> Result<(), Failure> {
    if args.trajectory.is_none() && args.mjcf.is_none() {
        return Err(bad_input(
            "export: nothing to write: give --trajectory OUT.json and/or --mjcf OUT.xml",
        ));
    }
    if args.trajectory.is_some() && args.plan.is_none() {
        return Err(bad_input(
            "export: --trajectory needs a PLAN file (trlb export INSTANCE PLAN --trajectory OUT.json)",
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
    let unit_m = metres_per_unit(args.unit_m, &inst)?;
    // The unit is checked before anything is written.
    trlb::motion::trajectory(&inst, &[], unit_m).map_err(bad_input)?;
    let trajectory = match (&args.trajectory, &args.plan) {
        (Some(path), Some(plan)) => {
            if !inst.execution_time_known() {
                // The placeholder speed orders plans but is no speed: no invented times.
                return Err(bad_input(
                    "export: --trajectory needs the robot's speed to time the motion, and the instance has neither a unit nor a speed: give --unit U (the default speed is then 0.5 m/s) or --speed V",
                ));
            }
            let actions = trlb_io::read_plan_file(&inst, plan).map_err(bad_input)?;
            trlb::validate(&inst, &actions).map_err(|v| Failure {
                code: 1,
                message: format!("invalid plan: {v}"),
            })?;
            let tr = trlb::motion::trajectory(&inst, &actions, unit_m).map_err(bad_input)?;
            let text = trlb_io::trajectory_to_json(
                &inst,
                &tr,
                Some(&args.instance),
                Some(&plan.display().to_string()),
            );
            Some((path, text, tr))
        }
        // No trajectory asked for (one without a plan was refused above).
        _ => None,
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
        let xml = trlb_io::scene_to_mjcf(&inst, unit_m).map_err(bad_input)?;
        out::write(path, &xml)?;
        out::stdout_line(format_args!(
            "wrote {}: MuJoCo scene of {} objects ({} m per unit)",
            path.display(),
            inst.len(),
            trlb::display_number(unit_m)
        ))?;
    }
    Ok(())
}

/// Metres per instance unit: `--unit-m` when given, else the instance's unit (its `unit` or
/// `--unit`); neither is bad input (no guessed scale: a table in millimetres read as metres
/// would be a kilometre wide).
fn metres_per_unit(unit_m: Option<f64>, inst: &trlb::Instance) -> Result<f64, Failure> {
    match (unit_m, inst.unit()) {
        (Some(m), _) => Ok(m),
        (None, Some(u)) => Ok(u.metres()),
        (None, None) => Err(bad_input(
            "export: the instance has no unit: give --unit U (m, cm, mm, in or metres per unit) or --unit-m M (metres per unit)",
        )),
    }
}
