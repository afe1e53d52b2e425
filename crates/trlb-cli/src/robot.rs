//! The robot-model, unit and objective flags of `solve`, `check`, `bench` and `render`
//! (`--unit` also of `convert` and `inspect`): the command line over the instance file's
//! `robot` object and `unit` over the default (docs/cli.md).

use trlb::{Gripper, Instance, Objective, PlannerConfig, Reach, RobotModel, Unit};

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

/// `--unit U --home X,Y --speed V --pick-time S --place-time S --handover-time S --base X,Y --reach R
/// --gripper G --arms A`: the unit, then each robot flag replaces one field of the instance's
/// robot model (`--arms` its arms, for the instance's table).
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
    /// Seconds of a direct hand-to-hand transfer between two arms (default 1; several arms
    /// only).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub handover_time: Option<f64>,
    /// Where the robot stands X,Y: the centre of a radius reach (default: the instance
    /// file's robot.base, else the middle of the workspace's lower edge).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub base: Option<String>,
    /// The end effector's reach: `table` (everything, the default), `MAX` or `MIN,MAX`
    /// (radii around the base), or `polygon:X,Y,X,Y,X,Y,...` (table coordinates).
    #[arg(long, value_name = "REACH", allow_hyphen_values = true)]
    pub reach: Option<String>,
    /// The gripper: `suction` (picks anything, the default) or `parallel:OPENING`.
    #[arg(long, value_name = "GRIPPER")]
    pub gripper: Option<String>,
    /// Several arms: `two-sided:o=O` (Gao and Yu's table: an arm on each side edge, each
    /// reaching an H x H square, the two overlapping in the share O in [0, 1] of the width
    /// W = 2H / (1 + O)). On a loaded instance its table must have that width.
    #[arg(long, value_name = "ARMS")]
    pub arms: Option<String>,
}

/// A parsed `--arms` value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArmsSetting {
    /// `two-sided:o=O`.
    TwoSided {
        /// The overlap's share of the width.
        overlap: f64,
    },
}

impl ArmsSetting {
    /// `two-sided:o=O` (O in [0, 1]).
    pub fn parse(s: &str) -> Result<ArmsSetting, String> {
        let bad = |why: &str| {
            format!("--arms {s:?}: {why} (expected two-sided:o=O with O in [0, 1], e.g. two-sided:o=0.5)")
        };
        let rest = s
            .trim()
            .strip_prefix("two-sided")
            .ok_or_else(|| bad("unknown setting"))?;
        let value = rest
            .strip_prefix(":o=")
            .ok_or_else(|| bad("the overlap o= is missing"))?;
        let overlap: f64 = value.trim().parse().map_err(|_| bad("o is not a number"))?;
        if !(overlap.is_finite() && (0.0..=1.0).contains(&overlap)) {
            return Err(bad("o must lie in [0, 1]"));
        }
        Ok(ArmsSetting::TwoSided { overlap })
    }

    /// The table width for a table of height `height`: `2H / (1 + O)`.
    pub fn width(&self, height: f64) -> f64 {
        match *self {
            ArmsSetting::TwoSided { overlap } => 2.0 * height / (1.0 + overlap),
        }
    }

    /// The arms on `workspace`, which must be this setting's table (its width `2H / (1 + O)`
    /// within a relative 1e-6; the arms are then placed for the table's exact sides).
    pub fn arms_for(&self, workspace: &trlb::Workspace) -> Result<Vec<trlb::Arm>, String> {
        let ArmsSetting::TwoSided { overlap } = *self;
        let want = self.width(workspace.height);
        if (workspace.width - want).abs() > 1e-6 * want {
            return Err(format!(
                "--arms two-sided:o={overlap}: the table is {} x {}, but the two-sided setting of height {} is {} wide (W = 2H / (1 + o)); generate one with trlb generate SPEC --arms two-sided:o={overlap}",
                trlb::display_number(workspace.width),
                trlb::display_number(workspace.height),
                trlb::display_number(workspace.height),
                trlb::display_number(want)
            ));
        }
        let o = trlb::arms::two_sided_overlap(workspace).unwrap_or(overlap);
        let (_, mut arms) = trlb::arms::two_sided(workspace.height, o)?;
        // The right arm on the table's right edge exactly, whatever the rounding of 2H / W.
        let w = workspace.width;
        arms[1].base.0 = w;
        arms[1].home.0 = w;
        arms[1].reach = Reach::Polygon {
            points: vec![
                [w - workspace.height, 0.0],
                [w, 0.0],
                [w, workspace.height],
                [w - workspace.height, workspace.height],
            ],
        };
        Ok(arms)
    }
}

impl RobotArgs {
    /// True when no flag is given.
    pub fn is_empty(&self) -> bool {
        self.unit.unit.is_none() && self.no_robot_flag()
    }

    /// True when no flag of the robot model is given (`--unit` aside).
    fn no_robot_flag(&self) -> bool {
        self.home.is_none()
            && self.speed.is_none()
            && self.pick_time.is_none()
            && self.place_time.is_none()
            && self.handover_time.is_none()
            && self.base.is_none()
            && self.reach.is_none()
            && self.gripper.is_none()
            && self.arms.is_none()
    }

    /// The `--arms` setting given, parsed.
    pub fn arms_setting(&self) -> Result<Option<ArmsSetting>, String> {
        self.arms.as_deref().map(ArmsSetting::parse).transpose()
    }

    /// `inst` in the unit given, with the flags given applied to its robot model; a bad
    /// value is bad input.
    pub fn apply(&self, inst: Instance) -> Result<Instance, Failure> {
        let inst = self.unit.apply(inst)?;
        if self.no_robot_flag() {
            return Ok(inst);
        }
        let r = self
            .model(inst.robot().clone(), inst.workspace())
            .map_err(bad_input)?;
        inst.with_robot(r).map_err(bad_input)
    }

    /// `r`, the robot of a table `workspace`, with the flags given replacing its fields (not
    /// checked yet: `Instance::with_robot` does).
    pub fn model(&self, mut r: RobotModel, workspace: trlb::Workspace) -> Result<RobotModel, String> {
        if let Some(h) = &self.home {
            r.home = parse_point("--home", h)?;
        }
        if let Some(v) = self.speed {
            r.speed = v;
            r.speed_given = true;
        }
        r.pick_s = self.pick_time.unwrap_or(r.pick_s);
        r.place_s = self.place_time.unwrap_or(r.place_s);
        r.handover_s = self.handover_time.unwrap_or(r.handover_s);
        if let Some(b) = &self.base {
            r.base = parse_point("--base", b)?;
        }
        if let Some(reach) = &self.reach {
            r.reach = parse_reach(reach)?;
        }
        if let Some(g) = &self.gripper {
            r.gripper = parse_gripper(g)?;
        }
        if let Some(setting) = self.arms_setting()? {
            for (flag, given) in [("--base", self.base.is_some()), ("--reach", self.reach.is_some())] {
                if given {
                    return Err(format!(
                        "{flag} cannot go with --arms: with several arms each arm has its own base and reach"
                    ));
                }
            }
            r.arms = setting.arms_for(&workspace)?;
            // The single arm's base and reach are unused with arms: back to the defaults, so
            // that the instance is written as the file format wants it.
            let d = RobotModel::default_for(&workspace);
            (r.base, r.reach) = (d.base, d.reach);
        }
        Ok(r)
    }
}

/// `--reach table | MAX | MIN,MAX | polygon:X,Y,X,Y,X,Y,...`.
fn parse_reach(s: &str) -> Result<Reach, String> {
    let bad = || {
        format!(
            "--reach {s:?}: expected table, MAX, MIN,MAX or polygon:X,Y,X,Y,X,Y,... (e.g. 700, 100,700 or polygon:0,0,600,0,600,600)"
        )
    };
    if s.trim() == "table" {
        return Ok(Reach::Table);
    }
    if let Some(rest) = s.trim().strip_prefix("polygon:") {
        let xs = numbers(rest).ok_or_else(bad)?;
        if xs.len() < 6 || xs.len() % 2 == 1 {
            return Err(bad());
        }
        return Ok(Reach::Polygon {
            points: xs.chunks(2).map(|p| [p[0], p[1]]).collect(),
        });
    }
    match numbers(s).ok_or_else(bad)?[..] {
        [max] => Ok(Reach::Radius { min: 0.0, max }),
        [min, max] => Ok(Reach::Radius { min, max }),
        _ => Err(bad()),
    }
}

/// `--gripper suction | parallel:OPENING`.
fn parse_gripper(s: &str) -> Result<Gripper, String> {
    let bad = || format!("--gripper {s:?}: expected suction or parallel:OPENING (e.g. parallel:80)");
    match s.trim() {
        "suction" => Ok(Gripper::Suction),
        g => {
            let w = g.strip_prefix("parallel:").ok_or_else(bad)?;
            let opening = w.trim().parse().map_err(|_| bad())?;
            Ok(Gripper::Parallel { opening })
        }
    }
}

/// Comma-separated numbers, `None` when one is not a number.
fn numbers(s: &str) -> Option<Vec<f64>> {
    s.split(',').map(|x| x.trim().parse().ok()).collect()
}

/// `X,Y` of the flag `flag`.
fn parse_point(flag: &str, s: &str) -> Result<(f64, f64), String> {
    let bad = || format!("{flag} {s:?}: expected X,Y (two numbers, e.g. 0.5,0)");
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
