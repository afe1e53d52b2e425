//! The robot-model and objective flags of `solve`, `check` and `bench`: the command line
//! over the instance file's `robot` object over the default (docs/cli.md).

use trlb::{Instance, Objective, PlannerConfig, RobotModel};

use crate::{Failure, bad_input};

/// `--home X,Y --speed V --pick-time S --place-time S`: each replaces one field of the
/// instance's robot model.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RobotArgs {
    /// The end effector's home position X,Y (default: the middle of the workspace's lower
    /// edge, or the instance file's robot.home).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub home: Option<String>,
    /// End-effector speed, length units per second (default 0.5).
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub speed: Option<f64>,
    /// Seconds per pick (default 1).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub pick_time: Option<f64>,
    /// Seconds per place (default 1).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub place_time: Option<f64>,
}

impl RobotArgs {
    /// True when no flag is given.
    pub fn is_empty(&self) -> bool {
        self.home.is_none() && self.speed.is_none() && self.pick_time.is_none() && self.place_time.is_none()
    }

    /// `inst` with the flags given applied to its robot model; a bad value is bad input.
    pub fn apply(&self, inst: Instance) -> Result<Instance, Failure> {
        if self.home.is_none()
            && self.speed.is_none()
            && self.pick_time.is_none()
            && self.place_time.is_none()
        {
            return Ok(inst);
        }
        let mut r: RobotModel = *inst.robot();
        if let Some(h) = &self.home {
            r.home = parse_home(h).map_err(bad_input)?;
        }
        r.speed = self.speed.unwrap_or(r.speed);
        r.pick_s = self.pick_time.unwrap_or(r.pick_s);
        r.place_s = self.place_time.unwrap_or(r.place_s);
        inst.with_robot(r).map_err(bad_input)
    }
}

/// An execution figure for a summary line: one decimal, or scientific notation beyond 1e9
/// (a home far away must not print a 50-digit travel).
pub fn figure(x: f64) -> String {
    if x.abs() < 1e9 {
        format!("{x:.1}")
    } else {
        format!("{x:.3e}")
    }
}

fn parse_home(s: &str) -> Result<(f64, f64), String> {
    let bad = || format!("--home {s:?}: expected X,Y (two numbers, e.g. 0.5,0)");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let x: f64 = x.trim().parse().map_err(|_| bad())?;
    let y: f64 = y.trim().parse().map_err(|_| bad())?;
    Ok((x, y))
}

/// `config` with `--objective` applied: it must not contradict an `@objective` in the
/// planner's name.
pub fn with_objective(config: PlannerConfig, objective: Option<&str>) -> Result<PlannerConfig, Failure> {
    let Some(name) = objective else {
        return Ok(config);
    };
    let o: Objective = name.parse().map_err(bad_input)?;
    if config.objective() != Objective::Actions && config.objective() != o {
        return Err(bad_input(format!(
            "--objective {o} contradicts the planner name {config}"
        )));
    }
    Ok(config.with_objective(o))
}
