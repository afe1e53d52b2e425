//! The robot-model, unit and objective flags of `solve`, `check`, `bench` and `render`
//! (`--unit` also of `convert` and `inspect`): the command line over the instance file's
//! `robot` object and `unit` over the default (docs/cli.md).

use trlb::{Instance, Objective, PlannerConfig, RobotModel, Unit};

use crate::{Failure, bad_input};

/// `--unit U`: the length unit of the instance's coordinates, over the file's `unit`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct UnitArg {
    /// Length unit of the instance's numbers: m, cm, mm, in, or metres per unit (over the
    /// file's "unit"; default: none, so no robot time from the default speed is reported).
    #[arg(long, value_name = "U")]
    pub unit: Option<String>,
}

impl UnitArg {
    /// `inst` in the unit given, if one is; an unknown unit is bad input.
    pub fn apply(&self, inst: Instance) -> Result<Instance, Failure> {
        match &self.unit {
            None => Ok(inst),
            Some(u) => {
                let unit: Unit = u.parse().map_err(|m| bad_input(format!("--unit: {m}")))?;
                Ok(inst.with_unit(Some(unit)))
            }
        }
    }
}

/// `--unit U --home X,Y --speed V --pick-time S --place-time S`: the unit, then each robot
/// flag replaces one field of the instance's robot model.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RobotArgs {
    #[command(flatten)]
    pub unit: UnitArg,
    /// The end effector's home position X,Y (default: the middle of the workspace's lower
    /// edge, or the instance file's robot.home).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub home: Option<String>,
    /// End-effector speed, the instance's length unit per second (default 0.5 m/s in its
    /// unit; without a unit, no execution time is reported).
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
        self.unit.unit.is_none()
            && self.home.is_none()
            && self.speed.is_none()
            && self.pick_time.is_none()
            && self.place_time.is_none()
    }

    /// `inst` in the unit given, with the flags given applied to its robot model; a bad
    /// value is bad input.
    pub fn apply(&self, inst: Instance) -> Result<Instance, Failure> {
        let inst = self.unit.apply(inst)?;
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
        if let Some(v) = self.speed {
            r.speed = v;
            r.speed_given = true;
        }
        r.pick_s = self.pick_time.unwrap_or(r.pick_s);
        r.place_s = self.place_time.unwrap_or(r.place_s);
        inst.with_robot(r).map_err(bad_input)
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
