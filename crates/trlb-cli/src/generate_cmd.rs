//! `trlb generate`: seeded random instances written as trlb-instance/1.

use std::path::PathBuf;

use clap::Args;
use trlb::RobotModel;
use trlb::generate::{GenerateError, GeneratorSpec, generate_for};

use crate::{Failure, bad_input, write};

/// Flags of `trlb generate`.
#[derive(Args)]
pub struct GenerateArgs {
    /// Generator spec FAMILY:key=value:..., e.g. discs:n=20:density=0.5, dense-small:n=5,
    /// lattice:n=15, rectangles:n=30:density=0.4:aspect=0.3, polygons:n=20:shapes=L+T+U,
    /// mixed:n=40. Families: discs, rectangles, ellipses, polygons, mixed, dense-small,
    /// lattice. Keys: n, density, seed, sizes=equal|mixed, aspect=A|mixed, shapes=A+B,
    /// gap (lattice, in radii), width, height, placement=packed|uniform (uniform: independent
    /// uniform random placement with rejection).
    pub spec: String,
    /// Seed (overrides the spec's seed=).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Make this many instances, seeds SEED, SEED+1, ...; -o is then a folder.
    #[arg(long, default_value_t = 1)]
    pub count: u64,
    /// Output file (a folder with --count > 1); standard output without it.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The robot model written into every instance; with `--reach` every start and goal is
    /// generated inside the reach; with `--arms two-sided:o=O` the table is the setting's
    /// (the spec's height H, width 2H / (1 + O), the density over it) and every pose is in
    /// some arm's reach.
    #[command(flatten)]
    pub robot: crate::robot::RobotArgs,
}

/// Maps a generator error to the CLI's exit codes: a spec that cannot be met is bad input (2),
/// an invalid generated instance is a bug (3).
pub fn failure(e: GenerateError) -> Failure {
    match e {
        GenerateError::Invalid { .. } => Failure {
            code: 3,
            message: e.to_string(),
        },
        _ => bad_input(e),
    }
}

/// File name of a generated instance in a folder: the spec text with `:` and `=` made safe.
pub fn file_name(spec: &GeneratorSpec) -> String {
    let s: String = spec
        .to_string()
        .chars()
        .map(|c| match c {
            ':' => '_',
            '=' | '+' => '-',
            c => c,
        })
        .collect();
    format!("{s}.json")
}

/// Parses a generator spec (repeated and empty keys are refused by the library's parser).
pub fn parse_spec(spec: &str) -> Result<GeneratorSpec, Failure> {
    spec.parse().map_err(failure)
}

/// Runs `trlb generate`.
pub fn run(args: GenerateArgs) -> Result<(), Failure> {
    let mut spec = parse_spec(&args.spec)?;
    if let Some(seed) = args.seed {
        spec.seed = seed;
    }
    if args.count == 0 {
        return Err(bad_input("--count must be at least 1"));
    }
    if let Some(setting) = args.robot.arms_setting().map_err(bad_input)? {
        // The setting's table: the spec's height, the width the overlap gives.
        let width = setting.width(spec.workspace.height);
        let default = trlb::generate::DEFAULT_SIDE;
        if spec.workspace.width != default && spec.workspace.width != width {
            return Err(bad_input(format!(
                "--arms {}: the two-sided table's width is 2H / (1 + o) = {}; drop width= from the spec",
                args.robot.arms.as_deref().unwrap_or_default(),
                trlb::display_number(width)
            )));
        }
        spec.workspace.width = width;
    }
    let robot = args
        .robot
        .model(RobotModel::default_for(&spec.workspace), spec.workspace)
        .map_err(bad_input)?;
    let generate = |s: &GeneratorSpec| generate_for(s, &robot);
    if args.count == 1 {
        let inst = generate(&spec).map_err(failure)?;
        let text = trlb_io::instance_to_json(&inst);
        return match args.output {
            Some(path) => {
                write(&path, &text)?;
                crate::note!(
                    "wrote {} ({} objects, density {:.4})",
                    path.display(),
                    inst.len(),
                    inst.density()
                );
                Ok(())
            }
            None => crate::out::stdout(text),
        };
    }
    let dir = args
        .output
        .ok_or_else(|| bad_input("--count > 1 needs -o FOLDER"))?;
    if dir.exists() && !dir.is_dir() {
        return Err(bad_input(format!(
            "{}: --count {} writes one file per instance into a folder, but this is an existing file: give a folder (created when missing)",
            dir.display(),
            args.count
        )));
    }
    // Seeds SEED..SEED+K-1 must all be seeds: refused rather than wrapped to 0.
    if spec.seed.checked_add(args.count - 1).is_none() {
        return Err(bad_input(format!(
            "--count {} from seed {} needs seeds beyond the largest, {}: give a smaller seed or count",
            args.count,
            spec.seed,
            u64::MAX
        )));
    }
    std::fs::create_dir_all(&dir)
        .map_err(|e| bad_input(format!("{}: cannot create the folder: {e}", dir.display())))?;
    for k in 0..args.count {
        let s = spec.with_seed(spec.seed + k);
        let inst = generate(&s).map_err(failure)?;
        write(&dir.join(file_name(&s)), &trlb_io::instance_to_json(&inst))?;
    }
    crate::note!("wrote {} instances to {}", args.count, dir.display());
    Ok(())
}
