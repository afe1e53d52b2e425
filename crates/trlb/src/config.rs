//! Planner configurations, named as in the paper: `RBM-SP-BST`, `TBM-OPT-ST`, `RO-SP-OS-PP`.

use std::fmt;
use std::str::FromStr;

use crate::primitive::PrimitiveKind;

/// How buffer poses are generated inside lazy buffer allocation (paper §IV-A.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BufferMethod {
    /// `SP`: sampling free poses.
    Sampling,
    /// `OPT`: optimisation, relaxing all live buffers out of overlap at once.
    Optimization,
}

/// The high-level planner (paper §IV-B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HighLevel {
    /// `OS`: repeat primitive plan + allocation from the start until one succeeds.
    OneShot,
    /// `ST`: forward search tree of partial plans rooted at the start.
    ForwardTree,
    /// `BST`: bidirectional search trees rooted at start and goal (Algorithm 2).
    BidirectionalTree,
    /// Baseline `fmRS-BiRRT` (Krontiris and Bekris 2016): bidirectional RRT over arrangements
    /// with the fmRS monotone local planner. Primitive, buffer and PP parts are unused.
    FmrsBirrt,
    /// Baseline `MCTS` (Labbé et al. 2020): UCT over "bring an object to its goal or move its
    /// nearest blocker aside" actions. Primitive, buffer and PP parts are unused.
    Mcts,
}

/// A complete planner configuration.
///
/// ```
/// let c: trlb::PlannerConfig = "RBM-SP-BST-PP".parse().unwrap();
/// assert!(c.preprocess);
/// assert_eq!(c.to_string(), "RBM-SP-BST-PP");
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
    /// `FB` (our extension): on instances of at most 12 objects, when the planner has not
    /// found a plan after [`crate::FALLBACK_AFTER_EXPANSIONS`] local-planner calls, switch to a
    /// discrete best-first search over candidate poses for the rest of the time.
    pub fallback: bool,
    /// One-shot attempts per object (the paper: 30).
    pub one_shot_attempts_per_object: usize,
    /// Cap on local-planner calls: tree expansions (ST, BST) and one-shot attempts (OS).
    pub max_expansions: u64,
    /// Cap on nodes kept by a search (memory bound): tree nodes of ST, BST, fmRS-BiRRT and
    /// MCTS, and the states of the `-FB` fallback. The cap in force is at most
    /// [`TREE_POSE_BUDGET`]` / n` for `n` objects (see [`PlannerConfig::node_cap`]), so large
    /// instances stay bounded too.
    pub max_tree_nodes: usize,
    /// Per-call effort cap of the exact primitive-plan search (states).
    pub primitive_max_states: usize,
    /// SP: fresh samples drawn per buffer per placement round.
    pub samples_per_buffer: usize,
    /// SP: shuffled placement rounds per buffer-generation call.
    pub sampling_rounds: usize,
    /// OPT: relaxation starts per buffer-generation call.
    pub optimization_starts: usize,
    /// MCTS baseline: iteration budget.
    pub mcts_iterations: u64,
    /// MCTS baseline: UCT exploration constant.
    pub mcts_exploration: f64,
    /// Lazy allocation may relocate a live buffer (buffer -> buffer move) when a step has no
    /// feasible buffers, instead of stopping there (the authors' "robust sampling", done right).
    pub buffer_repair: bool,
}

/// The default planner name, chosen from measurements (docs/RESULTS.md): RBM-SP-BST with
/// the small-instance fallback solves every shared TRLB disc pair at density 0.5 from 5 to 100
/// objects within 10 s with the same plans as RBM-SP-BST wherever that one succeeds, while
/// RBM-SP-BST alone fails on some dense-small pairs and PP costs ~50 % more actions.
pub const DEFAULT_PLANNER: &str = "RBM-SP-BST-FB";

/// One planner of each family: one-shot with SP and with OPT buffers, ST, BST, BST with PP,
/// BST with the `-FB` fallback, and the two baselines (the planners the limit measurements
/// and tests cover).
pub const PLANNER_FAMILIES: [&str; 8] = [
    "RBM-SP-OS",
    "RBM-OPT-OS",
    "RBM-SP-ST",
    "RBM-SP-BST",
    "RBM-SP-BST-PP",
    "RBM-SP-BST-FB",
    "fmRS-BiRRT",
    "MCTS",
];

impl Default for PlannerConfig {
    fn default() -> Self {
        DEFAULT_PLANNER.parse().expect("default planner name parses")
    }
}

/// Poses that the nodes of one search may hold in all (a pose is 24 bytes: about 480 MB),
/// whatever [`PlannerConfig::max_tree_nodes`] says: a tree node keeps a whole arrangement.
pub const TREE_POSE_BUDGET: usize = 20_000_000;

impl PlannerConfig {
    /// The node cap in force for an instance of `objects` objects:
    /// `min(max_tree_nodes, TREE_POSE_BUDGET / objects)`, at least 1.
    ///
    /// ```
    /// let config = trlb::PlannerConfig::default();
    /// assert_eq!(config.node_cap(5), 2_000_000);
    /// assert_eq!(config.node_cap(100), 200_000);
    /// assert_eq!(config.node_cap(20_000), 1_000);
    /// ```
    pub fn node_cap(&self, objects: usize) -> usize {
        self.max_tree_nodes.min(TREE_POSE_BUDGET / objects.max(1)).max(1)
    }

    /// A configuration from its parts with default effort settings.
    pub fn new(primitive: PrimitiveKind, buffers: BufferMethod, search: HighLevel, preprocess: bool) -> Self {
        PlannerConfig {
            primitive,
            buffers,
            search,
            preprocess,
            fallback: false,
            one_shot_attempts_per_object: 30,
            max_expansions: 1_000_000,
            max_tree_nodes: 2_000_000,
            primitive_max_states: 200_000,
            samples_per_buffer: 64,
            sampling_rounds: 8,
            optimization_starts: 24,
            mcts_iterations: 100_000,
            mcts_exploration: 1.0,
            buffer_repair: true,
        }
    }

    /// The name in the paper's notation.
    pub fn name(&self) -> String {
        self.to_string()
    }
}

impl fmt::Display for PlannerConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = match self.buffers {
            BufferMethod::Sampling => "SP",
            BufferMethod::Optimization => "OPT",
        };
        let s = match self.search {
            HighLevel::OneShot => "OS",
            HighLevel::ForwardTree => "ST",
            HighLevel::BidirectionalTree => "BST",
            HighLevel::FmrsBirrt => return f.write_str("fmRS-BiRRT"),
            HighLevel::Mcts => return f.write_str("MCTS"),
        };
        write!(
            f,
            "{}-{b}-{s}{}{}",
            self.primitive,
            if self.preprocess { "-PP" } else { "" },
            if self.fallback { "-FB" } else { "" }
        )
    }
}

/// A planner name that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown planner name {name:?}: expected PRIMITIVE-BUFFERS-SEARCH[-PP][-FB] with PRIMITIVE in RBM|TBM|RO, BUFFERS in SP|OPT, SEARCH in OS|ST|BST (e.g. RBM-SP-BST-PP), or a baseline: fmRS-BiRRT, MCTS"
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
        let baseline = |search| PlannerConfig::new(PrimitiveKind::Rbm, BufferMethod::Sampling, search, false);
        match name.trim().to_ascii_uppercase().as_str() {
            "FMRS-BIRRT" | "BIRRT(FMRS)" | "FMRS" => return Ok(baseline(HighLevel::FmrsBirrt)),
            "MCTS" => return Ok(baseline(HighLevel::Mcts)),
            _ => {}
        }
        let parts: Vec<String> = name.trim().split('-').map(|p| p.to_ascii_uppercase()).collect();
        if !(3..=5).contains(&parts.len()) {
            return Err(err());
        }
        let primitive: PrimitiveKind = parts[0].parse().map_err(|_| err())?;
        let buffers = match parts[1].as_str() {
            "SP" => BufferMethod::Sampling,
            "OPT" => BufferMethod::Optimization,
            _ => return Err(err()),
        };
        let search = match parts[2].as_str() {
            "OS" => HighLevel::OneShot,
            "ST" => HighLevel::ForwardTree,
            "BST" => HighLevel::BidirectionalTree,
            _ => return Err(err()),
        };
        let mut preprocess = false;
        let mut fallback = false;
        for extra in &parts[3..] {
            match extra.as_str() {
                "PP" if !preprocess && !fallback => preprocess = true,
                "FB" if !fallback => fallback = true,
                _ => return Err(err()),
            }
        }
        let mut c = PlannerConfig::new(primitive, buffers, search, preprocess);
        c.fallback = fallback;
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_round_trips() {
        let mut names = vec!["fmRS-BiRRT".to_string(), "MCTS".to_string()];
        for p in ["RBM", "TBM", "RO"] {
            for b in ["SP", "OPT"] {
                for s in ["OS", "ST", "BST"] {
                    for x in ["", "-PP", "-FB", "-PP-FB"] {
                        names.push(format!("{p}-{b}-{s}{x}"));
                    }
                }
            }
        }
        for name in names {
            let c: PlannerConfig = name.parse().unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(c.to_string(), name);
            assert_eq!(c.name().to_lowercase().parse::<PlannerConfig>().unwrap(), c);
        }
        assert!(DEFAULT_PLANNER.parse::<PlannerConfig>().unwrap().fallback);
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
        ] {
            let e = bad.parse::<PlannerConfig>().unwrap_err();
            assert!(e.to_string().contains("PRIMITIVE-BUFFERS-SEARCH"), "{bad}: {e}");
        }
    }
}
