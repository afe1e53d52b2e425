//! Planner configurations and their names.
//!
//! A paper name (`RBM-SP-BST`, `TBM-OPT-ST`, `RO-SP-OS-PP`) runs the paper's algorithm as the
//! paper describes it. Our extensions are named options, each a `+name` suffix that appears in
//! the planner's printed name and so in every plan's statistics:
//!
//! | suffix | extension |
//! |---|---|
//! | `+near` | SP draws half its candidate buffer poses near the object's current pose and its target, and among free samples takes the one obstructing the fewest goals still to be filled |
//! | `+presample` | OPT first tries one round of sampling, and optimises only when it fails |
//! | `+repair` | when a step of the buffer allocation has no feasible buffers, one live buffer may be relocated (a buffer -> buffer move) before the allocation gives up |
//! | `+fallback` | on instances of at most 12 objects, after [`FALLBACK_AFTER_EXPANSIONS`] local-planner calls without a plan, a discrete best-first search over candidate poses takes over, refining them until the budget is spent (`-FB` is read as `+fallback`) |
//!
//! The baselines (`fmRS-BiRRT`, `MCTS`) are a [`Baseline`] of their own, not a TRLB planner.
//! `auto` (the default, [`DEFAULT_PLANNER`]) is ours too: an anytime portfolio over TRLB
//! configurations with extensions, which names the member behind every plan it keeps in the
//! statistics' improvement trace. So is `optimal` ([`OPTIMAL_PLANNER`]): weighted A* down to
//! weight 1 over candidate poses, the `+fallback` search run to optimality.

use std::fmt;
use std::str::FromStr;

pub use crate::buffers::BufferMethod;
use crate::execution::Objective;
use crate::primitive::PrimitiveKind;

/// The high-level planner of TRLB (paper §IV-B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HighLevel {
    /// `OS`: repeat primitive plan + allocation from the start until one succeeds.
    OneShot,
    /// `ST`: forward search tree of partial plans rooted at the start.
    ForwardTree,
    /// `BST`: bidirectional search trees rooted at start and goal (Algorithm 2).
    BidirectionalTree,
}

/// The planners the paper compares TRLB with (§V-B). Primitive, buffer and PP parts of a
/// configuration are unused by them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Baseline {
    /// `fmRS-BiRRT` (Krontiris and Bekris 2016): bidirectional RRT over arrangements with the
    /// fmRS monotone local planner.
    FmrsBirrt,
    /// `MCTS` (Labbé et al. 2020): UCT over "bring an object to its goal or move its nearest
    /// blocker aside" actions.
    Mcts,
}

impl Baseline {
    /// The baseline's name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Baseline::FmrsBirrt => "fmRS-BiRRT",
            Baseline::Mcts => "MCTS",
        }
    }
}

/// With `+fallback`, small instances switch to the discrete best-first search after this
/// many local-planner calls without a plan.
pub const FALLBACK_AFTER_EXPANSIONS: u64 = 2000;

/// A complete planner configuration: the algorithm and its effort settings. Limits (time,
/// expansions, nodes, iterations) are not here: they are the [`crate::Budget`]'s.
///
/// ```
/// let c: trlb::PlannerConfig = "RBM-SP-BST-PP".parse().unwrap();
/// assert!(c.preprocess && !c.buffer_repair && !c.near_sampling);
/// assert_eq!(c.to_string(), "RBM-SP-BST-PP");
/// let ours: trlb::PlannerConfig = "RBM-SP-BST-FB".parse().unwrap();
/// assert_eq!(ours.to_string(), "RBM-SP-BST+fallback");
/// assert!("RBM-XX-BST".parse::<trlb::PlannerConfig>().is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerConfig {
    /// Primitive plan: RBM, TBM or RO.
    pub primitive: PrimitiveKind,
    /// Buffer generation: SP or OPT.
    pub buffers: BufferMethod,
    /// High-level planner: OS, ST or BST.
    pub search: HighLevel,
    /// `PP`: unlabeled running-buffer preprocessing of complex components.
    pub preprocess: bool,
    /// A baseline instead of TRLB: then `primitive`, `buffers`, `search`, `preprocess` and
    /// the buffer extensions are unused.
    pub baseline: Option<Baseline>,
    /// `+near` (ours): biased sampling with soft constraints (see the module's table).
    pub near_sampling: bool,
    /// `+presample` (ours): OPT tries one sampling round before optimising.
    pub presample: bool,
    /// `+repair` (ours): buffer -> buffer relocations when a step has no feasible buffers.
    pub buffer_repair: bool,
    /// `+fallback` (ours): the discrete search for instances of at most 12 objects.
    pub fallback: bool,
    /// `auto` (ours, the default): the anytime planner, a portfolio of TRLB configurations
    /// chosen from the instance, then plan improvement (docs/planners.md). The fields above
    /// are then unused; the effort settings below are its members'.
    pub auto: bool,
    /// `optimal` (ours): weighted A* with weights decreasing to 1 over candidate poses, refined
    /// level by level, for tables of at most 16 objects (docs/planners.md, "optimal"). The
    /// fields above are then unused.
    pub optimal: bool,
    /// What the plan is optimised for (`@name` in the planner's name unless `actions`): `auto`
    /// compares candidate plans by it and runs the travel pass; the other planners' plan gets
    /// the travel pass. With `weighted`, TBM buffers a minimum-weight feedback vertex set and
    /// `auto` leads with such a TBM member (docs/planners.md, "The weighted objective").
    pub objective: Objective,
    /// `auto`: improvement rounds in a row without a shorter plan before it stops early.
    pub improvement_patience: usize,
    /// One-shot attempts per object (the paper: 30).
    pub one_shot_attempts_per_object: usize,
    /// Per-call effort cap of the exact primitive-plan search (states).
    pub primitive_max_states: usize,
    /// SP: fresh samples drawn per buffer per placement round.
    pub samples_per_buffer: usize,
    /// SP: shuffled placement rounds per buffer-generation call.
    pub sampling_rounds: usize,
    /// OPT: relaxation starts per buffer-generation call.
    pub optimization_starts: usize,
    /// MCTS baseline: UCT exploration constant.
    pub mcts_exploration: f64,
}

/// The default planner: `auto`, our anytime planner over the paper's components (a first
/// plan from a portfolio chosen from the instance, then shorter plans until the lower bound,
/// the limit or its patience ends); docs/planners.md says what it runs.
pub const DEFAULT_PLANNER: &str = "auto";

/// Our A* planner over candidate poses for tables of at most 16 objects: the shortest plan
/// among its candidates when it finishes, with what it proved in the statistics.
pub const OPTIMAL_PLANNER: &str = "optimal";

/// The default before `auto`: RBM-SP-BST (the paper's recommendation) with our extensions.
pub const FIXED_PIPELINE_PLANNER: &str = "RBM-SP-BST+near+repair+fallback";

/// One planner of each family: one-shot with SP and with OPT buffers, ST, BST, BST with PP,
/// the fixed pipeline, the default (`auto`), and the two baselines (the planners the limit measurements and tests cover).
pub const PLANNER_FAMILIES: [&str; 9] = [
    "RBM-SP-OS",
    "RBM-OPT-OS",
    "RBM-SP-ST",
    "RBM-SP-BST",
    "RBM-SP-BST-PP",
    FIXED_PIPELINE_PLANNER,
    DEFAULT_PLANNER,
    "fmRS-BiRRT",
    "MCTS",
];

/// The extension suffixes, in the order names print them.
const EXTENSIONS: [&str; 4] = ["near", "presample", "repair", "fallback"];

impl Default for PlannerConfig {
    fn default() -> Self {
        DEFAULT_PLANNER.parse().expect("default planner name parses")
    }
}

impl PlannerConfig {
    /// The paper's algorithm from its parts, no extension, default effort settings.
    pub fn new(primitive: PrimitiveKind, buffers: BufferMethod, search: HighLevel, preprocess: bool) -> Self {
        PlannerConfig {
            primitive,
            buffers,
            search,
            preprocess,
            baseline: None,
            near_sampling: false,
            presample: false,
            buffer_repair: false,
            fallback: false,
            auto: false,
            optimal: false,
            objective: Objective::Actions,
            improvement_patience: 32,
            one_shot_attempts_per_object: 30,
            primitive_max_states: 200_000,
            samples_per_buffer: 64,
            sampling_rounds: 8,
            optimization_starts: 24,
            mcts_exploration: 1.0,
        }
    }

    /// `auto`, the anytime planner, with default settings.
    pub fn auto() -> Self {
        PlannerConfig {
            auto: true,
            ..PlannerConfig::new(
                PrimitiveKind::Rbm,
                BufferMethod::Sampling,
                HighLevel::BidirectionalTree,
                false,
            )
        }
    }

    /// `optimal`, the A* planner over candidate poses.
    pub fn optimal() -> Self {
        PlannerConfig {
            optimal: true,
            ..PlannerConfig::new(
                PrimitiveKind::Rbm,
                BufferMethod::Sampling,
                HighLevel::BidirectionalTree,
                false,
            )
        }
    }

    /// A baseline with default settings.
    pub fn baseline(b: Baseline) -> Self {
        PlannerConfig {
            baseline: Some(b),
            ..PlannerConfig::new(
                PrimitiveKind::Rbm,
                BufferMethod::Sampling,
                HighLevel::BidirectionalTree,
                false,
            )
        }
    }

    /// The name: the paper's notation, then the extensions in use.
    pub fn name(&self) -> String {
        self.to_string()
    }

    fn extension(&mut self, name: &str) -> Option<&mut bool> {
        match name {
            "near" => Some(&mut self.near_sampling),
            "presample" => Some(&mut self.presample),
            "repair" => Some(&mut self.buffer_repair),
            "fallback" => Some(&mut self.fallback),
            _ => None,
        }
    }

    /// The extensions that change what runs: `+near` and `+repair` only with TRLB buffer
    /// allocation, `+presample` only with OPT.
    fn extensions_in_use(&self) -> impl Iterator<Item = &'static str> + '_ {
        let trlb = self.baseline.is_none();
        let on = [
            trlb && self.near_sampling,
            trlb && self.presample && self.buffers == BufferMethod::Optimization,
            trlb && self.buffer_repair,
            self.fallback,
        ];
        EXTENSIONS
            .into_iter()
            .zip(on)
            .filter(|(_, on)| *on)
            .map(|(e, _)| e)
    }
}

impl fmt::Display for PlannerConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.auto {
            f.write_str("auto")?;
        } else if self.optimal {
            f.write_str(OPTIMAL_PLANNER)?;
        } else {
            self.write_planner(f)?;
        }
        if self.objective != Objective::Actions {
            write!(f, "@{}", self.objective)?;
        }
        Ok(())
    }
}

impl PlannerConfig {
    fn write_planner(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.baseline {
            Some(b) => f.write_str(b.as_str())?,
            None => {
                let b = match self.buffers {
                    BufferMethod::Sampling => "SP",
                    BufferMethod::Optimization => "OPT",
                };
                let s = match self.search {
                    HighLevel::OneShot => "OS",
                    HighLevel::ForwardTree => "ST",
                    HighLevel::BidirectionalTree => "BST",
                };
                let pp = if self.preprocess { "-PP" } else { "" };
                write!(f, "{}-{b}-{s}{pp}", self.primitive)?;
            }
        }
        for e in self.extensions_in_use() {
            write!(f, "+{e}")?;
        }
        Ok(())
    }
}

/// A planner name that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown planner name {name:?}: expected PRIMITIVE-BUFFERS-SEARCH[-PP] with PRIMITIVE in RBM|TBM|RO, BUFFERS in SP|OPT, SEARCH in OS|ST|BST (e.g. RBM-SP-BST-PP), or a baseline: fmRS-BiRRT, MCTS, or auto (the default), or optimal; then any of our extensions +near, +presample (OPT), +repair, +fallback (-FB), each once; then optionally @OBJECTIVE with OBJECTIVE in actions|travel|time|weighted"
)]
pub struct ConfigError {
    /// The name given.
    pub name: String,
}

impl FromStr for PlannerConfig {
    type Err = ConfigError;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        let err = || ConfigError {
            name: name.to_string(),
        };
        let (planner, objective) = match name.trim().split_once('@') {
            Some((p, o)) => (p, o.parse::<Objective>().map_err(|_| err())?),
            None => (name.trim(), Objective::Actions),
        };
        let mut c = parse_planner(planner).ok_or_else(err)?;
        c.objective = objective;
        Ok(c)
    }
}

/// A planner name without its `@objective`.
fn parse_planner(name: &str) -> Option<PlannerConfig> {
    if name.trim().eq_ignore_ascii_case("auto") {
        return Some(PlannerConfig::auto());
    }
    if name.trim().eq_ignore_ascii_case(OPTIMAL_PLANNER) {
        return Some(PlannerConfig::optimal());
    }
    let mut pieces = name.trim().split('+');
    let base = pieces.next().unwrap_or_default().to_ascii_uppercase();
    let (mut c, fb) = parse_base(&base)?;
    c.fallback = fb;
    for ext in pieces {
        let ext = ext.to_ascii_lowercase();
        let meaningful = match ext.as_str() {
            "presample" => c.baseline.is_none() && c.buffers == BufferMethod::Optimization,
            "near" | "repair" => c.baseline.is_none(),
            _ => true,
        };
        match c.extension(&ext) {
            Some(flag) if !*flag && meaningful => *flag = true,
            _ => return None,
        }
    }
    Some(c)
}

/// `RBM-SP-BST[-PP][-FB]` or a baseline name, upper case: the configuration and whether the
/// legacy `-FB` suffix was given.
fn parse_base(base: &str) -> Option<(PlannerConfig, bool)> {
    let (base, fb) = match base.strip_suffix("-FB") {
        Some(b) => (b, true),
        None => (base, false),
    };
    match base {
        "FMRS-BIRRT" | "BIRRT(FMRS)" | "FMRS" => {
            return Some((PlannerConfig::baseline(Baseline::FmrsBirrt), fb));
        }
        "MCTS" => return Some((PlannerConfig::baseline(Baseline::Mcts), fb)),
        _ => {}
    }
    let parts: Vec<&str> = base.split('-').collect();
    if !(3..=4).contains(&parts.len()) {
        return None;
    }
    let primitive: PrimitiveKind = parts[0].parse().ok()?;
    let buffers = match parts[1] {
        "SP" => BufferMethod::Sampling,
        "OPT" => BufferMethod::Optimization,
        _ => return None,
    };
    let search = match parts[2] {
        "OS" => HighLevel::OneShot,
        "ST" => HighLevel::ForwardTree,
        "BST" => HighLevel::BidirectionalTree,
        _ => return None,
    };
    let preprocess = match parts.get(3) {
        None => false,
        Some(&"PP") => true,
        Some(_) => return None,
    };
    Some((PlannerConfig::new(primitive, buffers, search, preprocess), fb))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_round_trips() {
        let mut names = vec![
            "fmRS-BiRRT".to_string(),
            "MCTS".to_string(),
            "MCTS+fallback".to_string(),
        ];
        for p in ["RBM", "TBM", "RO"] {
            for b in ["SP", "OPT"] {
                for s in ["OS", "ST", "BST"] {
                    for x in ["", "-PP"] {
                        for e in ["", "+near", "+repair+fallback", "+near+repair+fallback"] {
                            names.push(format!("{p}-{b}-{s}{x}{e}"));
                        }
                    }
                    names.push(format!("{p}-OPT-{s}+presample"));
                }
            }
        }
        for name in names {
            let c: PlannerConfig = name.parse().unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(c.to_string(), name);
            assert_eq!(c.name().to_lowercase().parse::<PlannerConfig>().unwrap(), c);
        }
        let d: PlannerConfig = FIXED_PIPELINE_PLANNER.parse().unwrap();
        assert!(d.fallback && d.buffer_repair && d.near_sampling);
        let a: PlannerConfig = "Auto".parse().unwrap();
        assert!(a.auto && a == PlannerConfig::default());
        assert_eq!(a.to_string(), DEFAULT_PLANNER);
        assert!("auto+repair".parse::<PlannerConfig>().is_err());
        let o: PlannerConfig = "Optimal".parse().unwrap();
        assert!(o.optimal && !o.auto && o.to_string() == OPTIMAL_PLANNER);
        assert_eq!(
            "optimal@travel".parse::<PlannerConfig>().unwrap().to_string(),
            "optimal@travel"
        );
        assert!("optimal+fallback".parse::<PlannerConfig>().is_err());
    }

    #[test]
    fn objectives_are_part_of_the_name() {
        for name in ["auto@travel", "RBM-SP-BST-PP+near@time", "MCTS@weighted", "auto"] {
            let c: PlannerConfig = name.parse().unwrap();
            assert_eq!(c.to_string(), name);
        }
        let c: PlannerConfig = "auto@TRAVEL".parse().unwrap();
        assert!(c.auto && c.objective == Objective::Travel);
        // The default objective is not printed.
        assert_eq!(
            "RBM-SP-BST@actions".parse::<PlannerConfig>().unwrap().to_string(),
            "RBM-SP-BST"
        );
        for bad in ["auto@", "auto@speed", "@travel", "auto@travel@time"] {
            assert!(bad.parse::<PlannerConfig>().is_err(), "{bad}");
        }
    }

    #[test]
    fn paper_names_carry_no_extension_and_fb_is_fallback() {
        let c: PlannerConfig = "RBM-SP-BST".parse().unwrap();
        assert!(!(c.near_sampling || c.presample || c.buffer_repair || c.fallback));
        let fb: PlannerConfig = "RBM-SP-BST-PP-FB".parse().unwrap();
        assert!(fb.fallback && fb.preprocess);
        assert_eq!(fb.to_string(), "RBM-SP-BST-PP+fallback");
        // Extensions in any order print in one order.
        let c: PlannerConfig = "RBM-OPT-ST+repair+presample+near".parse().unwrap();
        assert_eq!(c.to_string(), "RBM-OPT-ST+near+presample+repair");
        // A library user's flag that cannot matter is not printed.
        let mut mcts = PlannerConfig::baseline(Baseline::Mcts);
        mcts.buffer_repair = true;
        assert_eq!(mcts.to_string(), "MCTS");
    }

    #[test]
    fn bad_names_are_refused_with_the_grammar() {
        for bad in [
            "",
            "RBM",
            "RBM-SP",
            "RBM-SP-XX",
            "XBM-SP-BST",
            "RBM-SP-BST-PP-PP",
            "RBM-SP-BST-FB-PP",
            "RBM-SP-BST-QQ",
            "RBM-SP-BST+near+near",
            "RBM-SP-BST+fast",
            "RBM-SP-BST+presample",
            "RBM-SP-BST-FB+fallback",
            "MCTS+repair",
            "RBM-SP-BST+",
        ] {
            let e = bad.parse::<PlannerConfig>().unwrap_err();
            assert!(e.to_string().contains("PRIMITIVE-BUFFERS-SEARCH"), "{bad}: {e}");
        }
    }
}
