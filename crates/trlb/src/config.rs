//! Planner configurations and their names.
//!
//! A paper name (`RBM-SP-BST`, `TBM-OPT-ST`, `RO-SP-OS-PP`) runs the paper's algorithm as the
//! paper describes it. Our extensions are named options, each a `+name` suffix that appears in
//! the planner's printed name and so in every plan's statistics:
//!
//! | suffix | extension |
//! |---|---|
//! | `+near` | SP draws half its candidate buffer poses near the object's current pose and its target, and among free samples takes the one obstructing the fewest goals filled while the buffer stands; when none is free and obstructs nothing, fresh samples slide out of what they overlap |
//! | `+presample` | OPT first tries one round of sampling, and optimises only when it fails |
//! | `+repair` | when a step of the buffer allocation has no feasible buffers, one live buffer may be relocated (a buffer -> buffer move) before the allocation gives up |
//! | `+small` | TBM buffers a feedback vertex set of least total footprint area (under `@weighted`: area times weight) instead of the fewest objects: on dense tables of mixed sizes the small objects are the ones that fit in the gaps (TBM only) |
//! | `+ppmove` | (with `-PP`) the unlabeled reduction moves every object into the slot it is matched to, also one that blocks no later slot (which the paper's PP leaves where it stands): longer plans, but its start is freed for buffers |
//! | `+room` | (with `-PP`) where filling a slot vacates several objects, the one with the least free room around it (poses clear of the others and of the slot) fills the slot and the others go to buffers, instead of the first by index: on the densest tables the first often has no buffer pose at all |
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

/// The planners the paper compares TRLB with (§V-B), with their own settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Baseline {
    /// `fmRS-BiRRT` (Krontiris and Bekris 2016): bidirectional RRT over arrangements with the
    /// fmRS monotone local planner.
    FmrsBirrt,
    /// `MCTS` (Labbé et al. 2020): UCT over "bring an object to its goal or move its nearest
    /// blocker aside" actions.
    Mcts {
        /// The UCT exploration constant (default 1.0, the value of Labbé et al.).
        exploration: f64,
    },
}

impl Baseline {
    /// `MCTS` with its default exploration constant.
    pub const MCTS: Baseline = Baseline::Mcts { exploration: 1.0 };

    /// The baseline's name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Baseline::FmrsBirrt => "fmRS-BiRRT",
            Baseline::Mcts { .. } => "MCTS",
        }
    }
}

/// With `+fallback`, small instances switch to the discrete best-first search after this
/// many local-planner calls without a plan.
pub const FALLBACK_AFTER_EXPANSIONS: u64 = 2000;

/// A complete planner configuration: which planner, what it optimises and its effort
/// settings. One variant per kind of planner, so a setting exists only where it is used.
/// Limits (time, expansions, nodes, iterations) are not here: they are the
/// [`crate::Budget`]'s.
///
/// Names parse in two steps, like a command line: the text into its parts ([`FromStr`]: base
/// name, extensions, objective), then the parts into a configuration that exists only when
/// they make sense together (`+presample` only with OPT, `+near` and `+repair` only with
/// TRLB buffer allocation, nothing after `auto`); [`fmt::Display`] writes the canonical name
/// back.
///
/// ```
/// use trlb::{PlannerConfig, TrlbConfig};
/// let c: PlannerConfig = "RBM-SP-BST-PP".parse().unwrap();
/// let PlannerConfig::Trlb(t) = &c else { panic!() };
/// assert!(t.preprocess && !t.buffer_repair && !t.near_sampling);
/// assert_eq!(c.to_string(), "RBM-SP-BST-PP");
/// let ours: PlannerConfig = "RBM-SP-BST-FB".parse().unwrap();
/// assert_eq!(ours.to_string(), "RBM-SP-BST+fallback");
/// assert!("RBM-XX-BST".parse::<PlannerConfig>().is_err());
/// ```
// `AutoConfig` (its documented tuning fields) makes this enum a few hundred bytes: a config is
// built once per run and never stored in bulk, so boxing would only add noise to every match.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum PlannerConfig {
    /// A TRLB planner: a paper name, with or without our extensions.
    Trlb(TrlbConfig),
    /// A baseline of the paper's comparison.
    Baseline(BaselineConfig),
    /// `auto` (ours, the default): the anytime portfolio (docs/planners.md).
    Auto(AutoConfig),
    /// `optimal` (ours): weighted A* with weights decreasing to 1 over candidate poses,
    /// refined level by level, for tables of at most 16 objects (docs/planners.md, "optimal").
    Optimal(OptimalConfig),
}

/// `optimal`: what its plan is optimised for beyond its length (the travel pass under
/// `@travel` / `@time`; the search itself always minimises actions).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OptimalConfig {
    /// `@name` in the planner's name unless `actions`.
    pub objective: Objective,
}

/// A TRLB planner (paper §IV): primitive plan, buffer generation, high-level planner and PP,
/// our extensions (each off under a paper name) and the effort settings.
#[derive(Debug, Clone, PartialEq)]
pub struct TrlbConfig {
    /// Primitive plan: RBM, TBM or RO.
    pub primitive: PrimitiveKind,
    /// Buffer generation: SP or OPT (with or without `+presample`).
    pub buffers: BufferMethod,
    /// High-level planner: OS, ST or BST.
    pub search: HighLevel,
    /// `PP`: unlabeled running-buffer preprocessing of complex components.
    pub preprocess: bool,
    /// `+near` (ours): biased sampling with soft constraints (see the module's table).
    pub near_sampling: bool,
    /// `+repair` (ours): buffer -> buffer relocations when a step has no feasible buffers.
    pub buffer_repair: bool,
    /// `+fallback` (ours): the discrete search for instances of at most 12 objects.
    pub fallback: bool,
    /// `+small` (ours, TBM only): the set buffered is a feedback vertex set of least total
    /// footprint area, not of fewest objects (see the module's table).
    pub small_buffers: bool,
    /// `+ppmove` (ours, only with `PP`): the reduction moves every matched object into its
    /// slot, also one that blocks no later slot (the paper's PP leaves it where it stands).
    pub pp_move: bool,
    /// `+room` (ours, only with `PP`): where a slot's fill vacates several objects, the one
    /// with the least room around it fills the slot and the others, with more, go to buffers
    /// (the paper's PP, like the authors' code, takes the first; on the densest tables that
    /// one often has no free pose clear of the slot, and the attempt fails there).
    pub pp_room: bool,
    /// What the plan is optimised for (`@name` in the name unless `actions`): with `travel`
    /// or `time` the plan gets the travel pass; with `weighted`, TBM buffers a minimum-weight
    /// feedback vertex set (docs/planners.md, "Objectives").
    pub objective: Objective,
    /// Effort settings.
    pub effort: SearchEffort,
}

/// The effort settings of a TRLB search (the paper's where it gives them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SearchEffort {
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
}

impl Default for SearchEffort {
    fn default() -> Self {
        SearchEffort {
            one_shot_attempts_per_object: 30,
            primitive_max_states: 200_000,
            samples_per_buffer: 64,
            sampling_rounds: 8,
            optimization_starts: 24,
        }
    }
}

/// A baseline run: the baseline, our `+fallback` and the objective.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineConfig {
    /// Which baseline, with its settings.
    pub baseline: Baseline,
    /// `+fallback` (ours): the discrete search for instances of at most 12 objects.
    pub fallback: bool,
    /// What the plan is optimised for: with `travel` or `time` the plan gets the travel pass.
    pub objective: Objective,
}

/// `auto`, our anytime planner: its objective, its members' effort settings and every tuning
/// constant of its portfolio and improvement phase, each with the measurement that chose it.
/// Work caps are counts (local-planner calls, collision tests, states), never time, so the
/// same seed and caps give the same plan. `n` below is the number of objects.
#[derive(Debug, Clone, PartialEq)]
pub struct AutoConfig {
    /// What candidate plans are compared by (see [`TrlbConfig::objective`]); under `weighted`
    /// a weighted TBM member leads the portfolio.
    pub objective: Objective,
    /// Improvement rounds in a row without a better plan before it stops early (32: chosen
    /// with the phase itself, not tuned by a measurement of its own).
    pub improvement_patience: usize,
    /// The effort settings of every TRLB member.
    pub members: SearchEffort,
    /// Local-planner calls of every member in the first round (4; not measured on its own:
    /// the rounds double it, so it only sets where the doubling starts).
    pub first_expansions: u64,
    /// Collision tests of every member in the first round: this plus
    /// [`first_checks_per_object`](Self::first_checks_per_object) x n (4096 + 64 n; not
    /// measured on their own, doubled per round like the expansions). Checks are the
    /// deterministic measure of effort bounding an attempt whose few expansions are each slow.
    pub first_checks: u64,
    /// See [`first_checks`](Self::first_checks).
    pub first_checks_per_object: u64,
    /// States of the searches inside local-planner calls (RBM's running-buffer search, PP's
    /// unlabeled search: `Budget::max_states`) an attempt may spend per local-planner call
    /// it is allowed (2,000: about what the first round's collision tests allow a call,
    /// (4096 + 64 n) / 4, and as long: an RBM state on a 56-disc component costs about 2 us,
    /// a collision test 0.3-1.4 us. A PP attempt uses 5-6 states a call on discs at density
    /// 0.6, n = 60; one RBM-SP-BST attempt of 3 calls there used 480,000 states and 0.98 s
    /// before the cap, 8,000 and 8 ms with it: `discs:n=60:density=0.6:seed=15`, seed 1).
    pub states_per_expansion: u64,
    /// The `+fallback` member counts expanded states, far cheaper than a local-planner call:
    /// its cap in a round is this many times the round's expansions (256; not measured).
    pub fallback_states_per_expansion: u64,
    /// Below this density TBM leads the portfolio (0.4: TBM's first plans are the fastest
    /// there, 0.16 ms at 100 discs and 2.5 ms at 1000, density 0.3, docs/RESULTS.md); at or
    /// above it PP goes first (first plans 15x faster than BST's at density 0.5).
    pub sparse_density: f64,
    /// On tables at least [`sparse_density`](Self::sparse_density) dense, a dependency
    /// component of at least this many objects gives TBM one lead attempt of its own (24:
    /// discs at density 0.5, n = 100..10,000, where TBM's first plans are 5-12 % above the
    /// lower bound and the rounds' 65-78 %, docs/RESULTS.md).
    pub large_component: usize,
    /// Local-planner calls of the lead attempt (32; with the checks below, it rarely binds).
    pub lead_expansions: u64,
    /// Collision tests of the lead attempt: [`first_checks`](Self::first_checks) plus this
    /// many x n (8192: TBM's first plans take 140-330 an object on discs at density 0.5,
    /// 1,100-3,000 on rectangles, commit "TBM leads ... at any size").
    pub lead_checks_per_object: u64,
    /// Share of the time left the lead attempt may take, so a short limit still leaves the
    /// rounds time for a first plan (0.5; not measured).
    pub lead_time_share: f64,
    /// At or above this density the rounds give their first member (PP) several fresh seeds
    /// each ([`dense_seeds`](Self::dense_seeds)) and the lead's own attempt comes after the
    /// first plan, as the improvement phase's first candidate (0.55, between the densities
    /// measured: at 0.6 TBM's first plans alone take a median 94-383 ms and PP's 2-8 ms,
    /// n = 20..100, seed 0, while at 0.5 `auto`'s TBM-led first plans come in 0.5 ms at
    /// n = 60; docs/RESULTS.md "First plans on dense tables" and "`auto`").
    pub dense_density: f64,
    /// Tables at least [`sparse_density`](Self::sparse_density) dense whose largest
    /// dependency component (at least [`large_component`](Self::large_component) objects)
    /// holds this share of the objects get the schedule of the densest tables too (0.9:
    /// uniform rejection placement at density 0.48, n = 20..100, makes components of
    /// 0.95-1.0 of the table on average, ours at 0.5 0.81-0.92 and at 0.6 0.91-0.97; on 8
    /// tables a cell, seed 0, `auto` with that schedule took a median 3.5-6 ms to its first
    /// plan on the uniform tables at n = 60, 100 against 28-58 ms with TBM's lead first,
    /// docs/RESULTS.md "First plans on dense tables").
    pub dense_component_share: f64,
    /// Attempts (fresh seeds) of the rounds' first member per round on tables at least
    /// [`dense_density`](Self::dense_density) dense (3; not tuned: within the first round's
    /// caps a PP attempt plans for a median 10 % of 20 seeds on 20-disc tables at density
    /// 0.6 and 95-100 % at 40-100 discs, from none to all of them table by table).
    pub dense_seeds: usize,
    /// Branch-and-bound nodes of the weighted lower bound's feedback vertex set under
    /// `weighted` (20,000; not measured on its own, within the bound's time share).
    pub weighted_bound_nodes: u64,
    /// Local-planner calls of a window re-plan (24; not measured on its own); its check cap
    /// is what the first plan used, at least a quarter of
    /// [`min_replan_checks`](Self::min_replan_checks).
    pub window_expansions: u64,
    /// A member's first whole re-plan may use this many times the first plan's effort (4;
    /// not measured on its own); each futile re-plan doubles its cap.
    pub replan_factor: u64,
    /// Smallest expansion cap of a whole re-plan (8; not measured).
    pub min_replan_expansions: u64,
    /// Smallest collision-test cap of a whole re-plan: this plus
    /// [`min_replan_checks_per_object`](Self::min_replan_checks_per_object) x n.
    pub min_replan_checks: u64,
    /// 256: a whole RBM plan at density 0.5 takes 110 (n = 1000) to 290 (n = 10,000) tests an
    /// object, so a first re-plan rarely needs a doubling (final gap in 10 s at density 0.5:
    /// 10.2 % -> 6.0 % at 1000 discs, 22.6 % -> 9.2 % at 3000, against a fixed 20,000).
    pub min_replan_checks_per_object: u64,
    /// Tables of at most this many objects give the improvement phase's time left, once its
    /// steps stop paying (patience), to the `optimal` search (issue 28): 12, where that
    /// search closed 50/50 tables at density 0.3 within 0.2 s and 44/50 at 0.5 within 10 s
    /// (docs/RESULTS.md, "The optimality gap of `auto` on small tables"); 0 turns it off.
    pub optimal_max_objects: usize,
    /// Destroy-and-repair windows of the improvement phase reach this many actions on each
    /// side of their buffer visit before being closed over the buffer visits begun in them,
    /// and count the buffer visits this close to a drawn one as its cluster (6; not tuned:
    /// with it the mean at density 0.6, n = 60 went from 1.658 to 1.496 actions per object
    /// in 10 s, docs/RESULTS.md, "Dense tables: the improvement phase").
    pub repair_span: usize,
    /// A window that closing makes longer than this many actions is repaired as the whole
    /// suffix from its start to the goal instead (48; not measured on its own: on the PP
    /// first plans of density 0.6 most windows close beyond it).
    pub repair_max_len: usize,
    /// Windows drawn per repair step until one whose stretch exceeds its sub-problem's
    /// lower bound (8; not measured on its own: most draws on dense tables qualify).
    pub repair_tries: usize,
    /// Buffer visits drawn per window, the one with the most buffer visits within
    /// [`repair_span`](Self::repair_span) seeding it (4).
    pub repair_draws: usize,
    /// Randomised greedy runs per repair window before its TRLB member (4; not measured on
    /// its own: each run stops once it is no shorter than the stretch).
    pub repair_greedy_restarts: usize,
    /// Blockers the repair's greedy tries, best first, for a free buffer pose; the others only
    /// when none of these has a move that frees a target (8; not measured on its own).
    pub repair_greedy_blockers: usize,
    /// Poses tried per buffer visit when buffer poses are re-chosen to free goals filled
    /// later, and per buffer move of the repair's greedy (64; not measured on its own: a few
    /// hundred collision tests a visit).
    pub rebuffer_samples: usize,
    /// On tables with a lead attempt ([`large_component`](Self::large_component)) whose
    /// largest footprint area is at least this many times the smallest, TBM `+small` leads
    /// (1.5: generated `mixed` tables are 2.8-2.9, equal-size ones 1.0; on
    /// `mixed:n=1000:density=0.5` seeds 0..4 TBM needed 300 local-planner calls to a first
    /// plan on seed 0 and found none within its lead attempt on any seed, TBM `+small` needs
    /// 8-30: docs/RESULTS.md "Scaling to 10,000 objects").
    pub small_lead_area_ratio: f64,
    /// Share of the time left the small lead's own attempt may take (0.9, against
    /// [`lead_time_share`](Self::lead_time_share)'s 0.5: on `mixed:n=1000:density=0.5` no
    /// member of the rounds found a plan within 10 s on any of seeds 0..4, so the time held
    /// back for them is lost; the small lead there takes 0.6-1.3 s of CPU to its plan).
    pub small_lead_time_share: f64,
    /// Local-planner calls of the small lead's own attempt (128, against
    /// [`lead_expansions`](Self::lead_expansions)' 32; its collision-test cap stays: on
    /// `mixed:n=1000:density=0.5` seeds 0..4 it needed 7-30 calls with planner seed 0 and
    /// more than 32 with the seed `auto` drew on seed 1, after which the rounds found nothing
    /// within 10 s).
    pub small_lead_expansions: u64,
    /// Buffer moves in a row of the repair's greedy that neither free a target nor leave fewer
    /// blocked, before it gives up (2: on a draft of the greedy's blocker scan, with none the
    /// shared D=0.5 n=60 pairs' gap at 1 s went from 2.8 % to 3.2 %, with 2 or unbounded it
    /// stayed 2.8 %; unbounded in the old greedy, at D=0.6 n=60 such moves ran it out of moves
    /// on seeds 2, 3, 15: docs/RESULTS.md "Dense tables").
    pub repair_greedy_idle_moves: usize,
    /// On the tables of the dense schedule (see [`dense_seeds`](Self::dense_seeds)) the first
    /// PP attempt of every round runs with this seed instead of one drawn from the run: PP
    /// alone with it, cut at the round's caps, so `auto` is never far behind that member run
    /// alone with its default seed, whatever its own seed (which still draws every other
    /// attempt). `Some(0)`, PP alone's default: over `discs:n=20..100:density=0.6` seeds
    /// 0..19 `auto`'s first plans took up to 16-51x PP alone with seed 0 before, where PP's
    /// seed 0 planned at once and `auto`'s drawn seeds did not (docs/RESULTS.md "First plans
    /// on dense tables"). `None` draws every seed from the run.
    pub seed_line: Option<u64>,
    /// The seed line's attempt gets this many times the round's caps (see
    /// [`seed_line`](Self::seed_line)): with doubling restarts the line alone costs up to 3x
    /// what that member alone needs, and the round's other attempts up to 2 x their number /
    /// this factor times more (4: over `discs:n=20..100:density=0.6` and uniform 0.48, seeds
    /// 0..19 x 0..2, `auto`'s collision tests to a first plan were more than 3x its fastest
    /// member's alone with seed 0 on 83 of 480 runs with 1, 59 with 2, 38 with 4, 35 with 8;
    /// the total fell 23.9 -> 21.2 M tests with 4, while 8 left a run at n = 20 without a plan
    /// in 2 s: docs/RESULTS.md "First plans on dense tables").
    pub seed_line_factor: u64,
}

impl Default for AutoConfig {
    fn default() -> Self {
        AutoConfig {
            objective: Objective::Actions,
            improvement_patience: 32,
            members: SearchEffort::default(),
            first_expansions: 4,
            first_checks: 4096,
            first_checks_per_object: 64,
            states_per_expansion: 2_000,
            fallback_states_per_expansion: 256,
            sparse_density: 0.4,
            large_component: 24,
            lead_expansions: 32,
            lead_checks_per_object: 8192,
            lead_time_share: 0.5,
            dense_density: 0.55,
            dense_component_share: 0.9,
            dense_seeds: 3,
            weighted_bound_nodes: 20_000,
            window_expansions: 24,
            replan_factor: 4,
            min_replan_expansions: 8,
            min_replan_checks: 20_000,
            min_replan_checks_per_object: 256,
            optimal_max_objects: 12,
            repair_span: 6,
            repair_max_len: 48,
            repair_tries: 8,
            repair_draws: 4,
            repair_greedy_restarts: 4,
            repair_greedy_blockers: 8,
            rebuffer_samples: 64,
            small_lead_area_ratio: 1.5,
            small_lead_time_share: 0.9,
            small_lead_expansions: 128,
            repair_greedy_idle_moves: 2,
            seed_line: Some(0),
            seed_line_factor: 4,
        }
    }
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

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig::Auto(AutoConfig::default())
    }
}

impl TrlbConfig {
    /// The paper's algorithm from its parts, no extension, default effort settings.
    pub fn new(primitive: PrimitiveKind, buffers: BufferMethod, search: HighLevel, preprocess: bool) -> Self {
        TrlbConfig {
            primitive,
            buffers,
            search,
            preprocess,
            near_sampling: false,
            buffer_repair: false,
            fallback: false,
            small_buffers: false,
            pp_move: false,
            pp_room: false,
            objective: Objective::Actions,
            effort: SearchEffort::default(),
        }
    }
}

impl PlannerConfig {
    /// The name: the paper's notation, then the extensions in use, then `@objective`.
    pub fn name(&self) -> String {
        self.to_string()
    }

    /// What the plan is optimised for.
    pub fn objective(&self) -> Objective {
        match self {
            PlannerConfig::Trlb(c) => c.objective,
            PlannerConfig::Baseline(c) => c.objective,
            PlannerConfig::Auto(c) => c.objective,
            PlannerConfig::Optimal(c) => c.objective,
        }
    }

    /// The same planner optimising `objective`.
    pub fn with_objective(mut self, objective: Objective) -> Self {
        match &mut self {
            PlannerConfig::Trlb(c) => c.objective = objective,
            PlannerConfig::Baseline(c) => c.objective = objective,
            PlannerConfig::Auto(c) => c.objective = objective,
            PlannerConfig::Optimal(c) => c.objective = objective,
        }
        self
    }
}

impl fmt::Display for PlannerConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlannerConfig::Auto(_) => f.write_str("auto")?,
            PlannerConfig::Optimal(_) => f.write_str(OPTIMAL_PLANNER)?,
            PlannerConfig::Baseline(c) => {
                f.write_str(c.baseline.as_str())?;
                if c.fallback {
                    f.write_str("+fallback")?;
                }
            }
            PlannerConfig::Trlb(c) => {
                let b = match c.buffers {
                    BufferMethod::Sampling => "SP",
                    BufferMethod::Optimization { .. } => "OPT",
                };
                let s = match c.search {
                    HighLevel::OneShot => "OS",
                    HighLevel::ForwardTree => "ST",
                    HighLevel::BidirectionalTree => "BST",
                };
                let pp = if c.preprocess { "-PP" } else { "" };
                write!(f, "{}-{b}-{s}{pp}", c.primitive)?;
                let presample = c.buffers == BufferMethod::Optimization { presample: true };
                let on = [
                    c.near_sampling,
                    presample,
                    c.buffer_repair,
                    c.small_buffers,
                    c.pp_move,
                    c.pp_room,
                    c.fallback,
                ];
                for (e, _) in Extension::ALL.iter().zip(on).filter(|(_, on)| *on) {
                    write!(f, "+{}", e.as_str())?;
                }
            }
        }
        let objective = self.objective();
        if objective != Objective::Actions {
            write!(f, "@{objective}")?;
        }
        Ok(())
    }
}

/// One of our extensions, a `+name` suffix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Extension {
    Near,
    Presample,
    Repair,
    Small,
    PpMove,
    Room,
    Fallback,
}

impl Extension {
    /// Every extension, in the order names print them.
    const ALL: [Extension; 7] = [
        Extension::Near,
        Extension::Presample,
        Extension::Repair,
        Extension::Small,
        Extension::PpMove,
        Extension::Room,
        Extension::Fallback,
    ];

    fn as_str(self) -> &'static str {
        match self {
            Extension::Near => "near",
            Extension::Presample => "presample",
            Extension::Repair => "repair",
            Extension::Small => "small",
            Extension::PpMove => "ppmove",
            Extension::Room => "room",
            Extension::Fallback => "fallback",
        }
    }
}

/// What is wrong with a planner name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ConfigProblem {
    /// The part before the extensions is no planner.
    #[error("no planner by that name")]
    UnknownBase,
    /// A `+name` that is not an extension.
    #[error("no such extension")]
    UnknownExtension,
    /// An extension given twice (`-FB` counts as `+fallback`).
    #[error("an extension given twice")]
    RepeatedExtension,
    /// An extension that cannot apply to the planner (`+presample` without OPT, `+small`
    /// without TBM, `+ppmove` or `+room` without PP, `+near` or `+repair` on a baseline, anything on
    /// `auto` or `optimal`).
    #[error("an extension that does not apply to this planner")]
    InapplicableExtension,
    /// The part after `@` is no objective.
    #[error("no such objective")]
    UnknownObjective,
    /// An objective the planner cannot optimise: `optimal@weighted` (its search minimises
    /// actions, not their weight; `auto@weighted` does).
    #[error("optimal minimises actions, not weighted actions: use auto@weighted")]
    InapplicableObjective,
}

/// A planner name that does not parse, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown planner name {name:?} ({problem}): expected PRIMITIVE-BUFFERS-SEARCH[-PP] with PRIMITIVE in RBM|TBM|RO, BUFFERS in SP|OPT, SEARCH in OS|ST|BST (e.g. RBM-SP-BST-PP), or a baseline: fmRS-BiRRT, MCTS, or auto (the default), or optimal; then any of our extensions +near, +presample (OPT), +repair, +small (TBM), +ppmove (-PP), +room (-PP), +fallback (-FB), each once; then optionally @OBJECTIVE with OBJECTIVE in actions|travel|time|weighted"
)]
pub struct ConfigError {
    /// The name given.
    pub name: String,
    /// What is wrong with it.
    pub problem: ConfigProblem,
}

/// A planner name split into its parts, nothing checked yet beyond their syntax.
struct RawName<'a> {
    /// The planner without extensions, upper case, the legacy `-FB` removed.
    base: String,
    /// `-FB` was given.
    fb: bool,
    /// The `+name` suffixes, lower case.
    extensions: Vec<String>,
    /// The text after `@`, if any.
    objective: Option<&'a str>,
}

impl<'a> RawName<'a> {
    fn split(name: &'a str) -> RawName<'a> {
        let (planner, objective) = match name.trim().split_once('@') {
            Some((p, o)) => (p, Some(o)),
            None => (name.trim(), None),
        };
        let mut pieces = planner.trim().split('+');
        let base = pieces.next().unwrap_or_default().to_ascii_uppercase();
        let (base, fb) = match base.strip_suffix("-FB") {
            Some(b) => (b.to_string(), true),
            None => (base, false),
        };
        RawName {
            base,
            fb,
            extensions: pieces.map(str::to_ascii_lowercase).collect(),
            objective,
        }
    }

    /// The configuration the parts name, checked for sense.
    fn validate(self) -> Result<PlannerConfig, ConfigProblem> {
        let objective = match self.objective {
            Some(o) => o
                .parse::<Objective>()
                .map_err(|_| ConfigProblem::UnknownObjective)?,
            None => Objective::Actions,
        };
        let mut given = Vec::new();
        if self.fb {
            given.push(Extension::Fallback);
        }
        for e in &self.extensions {
            let e = Extension::ALL
                .into_iter()
                .find(|x| x.as_str() == e)
                .ok_or(ConfigProblem::UnknownExtension)?;
            if given.contains(&e) {
                return Err(ConfigProblem::RepeatedExtension);
            }
            given.push(e);
        }
        let has = |e| given.contains(&e);
        let config = match base_planner(&self.base).ok_or(ConfigProblem::UnknownBase)? {
            Base::Auto if !given.is_empty() => return Err(ConfigProblem::InapplicableExtension),
            Base::Auto => PlannerConfig::Auto(AutoConfig::default()),
            Base::Optimal if !given.is_empty() => return Err(ConfigProblem::InapplicableExtension),
            Base::Optimal if objective == Objective::Weighted => {
                return Err(ConfigProblem::InapplicableObjective);
            }
            Base::Optimal => PlannerConfig::Optimal(OptimalConfig::default()),
            Base::Baseline(_)
                if has(Extension::Near)
                    || has(Extension::Repair)
                    || has(Extension::Presample)
                    || has(Extension::Small)
                    || has(Extension::PpMove)
                    || has(Extension::Room) =>
            {
                return Err(ConfigProblem::InapplicableExtension);
            }
            Base::Baseline(baseline) => PlannerConfig::Baseline(BaselineConfig {
                baseline,
                fallback: has(Extension::Fallback),
                objective,
            }),
            Base::Trlb(mut c) => {
                if has(Extension::Presample) {
                    let BufferMethod::Optimization { presample } = &mut c.buffers else {
                        return Err(ConfigProblem::InapplicableExtension);
                    };
                    *presample = true;
                }
                if (has(Extension::PpMove) || has(Extension::Room)) && !c.preprocess {
                    return Err(ConfigProblem::InapplicableExtension);
                }
                c.near_sampling = has(Extension::Near);
                c.buffer_repair = has(Extension::Repair);
                c.pp_move = has(Extension::PpMove);
                c.pp_room = has(Extension::Room);
                c.fallback = has(Extension::Fallback);
                if has(Extension::Small) && c.primitive != PrimitiveKind::Tbm {
                    return Err(ConfigProblem::InapplicableExtension);
                }
                c.small_buffers = has(Extension::Small);
                PlannerConfig::Trlb(c)
            }
        };
        Ok(config.with_objective(objective))
    }
}

impl FromStr for PlannerConfig {
    type Err = ConfigError;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        RawName::split(name).validate().map_err(|problem| ConfigError {
            name: name.to_string(),
            problem,
        })
    }
}

/// What a base name (no extensions, upper case) names.
enum Base {
    Auto,
    Optimal,
    Baseline(Baseline),
    Trlb(TrlbConfig),
}

/// `auto`, a baseline name or `RBM-SP-BST[-PP]`.
fn base_planner(base: &str) -> Option<Base> {
    match base {
        "AUTO" => return Some(Base::Auto),
        "OPTIMAL" => return Some(Base::Optimal),
        "FMRS-BIRRT" | "BIRRT(FMRS)" | "FMRS" => return Some(Base::Baseline(Baseline::FmrsBirrt)),
        "MCTS" => return Some(Base::Baseline(Baseline::MCTS)),
        _ => {}
    }
    let parts: Vec<&str> = base.split('-').collect();
    if !(3..=4).contains(&parts.len()) {
        return None;
    }
    let primitive: PrimitiveKind = parts[0].parse().ok()?;
    let buffers = match parts[1] {
        "SP" => BufferMethod::Sampling,
        "OPT" => BufferMethod::Optimization { presample: false },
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
    Some(Base::Trlb(TrlbConfig::new(
        primitive, buffers, search, preprocess,
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every name the grammar accepts, in canonical form.
    fn every_name() -> Vec<String> {
        let mut names = vec!["auto".to_string(), OPTIMAL_PLANNER.to_string()];
        for b in ["fmRS-BiRRT", "MCTS"] {
            names.push(b.to_string());
            names.push(format!("{b}+fallback"));
        }
        for p in ["RBM", "TBM", "RO"] {
            for b in ["SP", "OPT"] {
                for s in ["OS", "ST", "BST"] {
                    for x in ["", "-PP"] {
                        for n in ["", "+near"] {
                            for pr in ["", "+presample"] {
                                if b == "SP" && !pr.is_empty() {
                                    continue;
                                }
                                for r in ["", "+repair"] {
                                    for sm in ["", "+small"] {
                                        if p != "TBM" && !sm.is_empty() {
                                            continue;
                                        }
                                        for m in ["", "+ppmove", "+room", "+ppmove+room"] {
                                            if x.is_empty() && !m.is_empty() {
                                                continue;
                                            }
                                            for fb in ["", "+fallback"] {
                                                names.push(format!("{p}-{b}-{s}{x}{n}{pr}{r}{sm}{m}{fb}"));
                                            }
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        let with_objectives: Vec<String> = names
            .iter()
            .flat_map(|n| {
                Objective::ALL.into_iter().map(move |o| match o {
                    Objective::Actions => n.clone(),
                    o => format!("{n}@{o}"),
                })
            })
            // `optimal` counts actions, not their weight (refused, see below).
            .filter(|n| n != &format!("{OPTIMAL_PLANNER}@weighted"))
            .collect();
        with_objectives
    }

    #[test]
    fn every_name_round_trips() {
        let names = every_name();
        // Per TRLB base (RBM, TBM, TBM+small, RO; OS, ST, BST): 3 buffer variants x near x
        // repair x fallback = 24 names without PP, four times that (with and without +ppmove,
        // with and without +room) with PP; each with one of five objectives.
        assert_eq!(names.len(), (2 + 4 + 4 * 3 * 3 * 2 * 2 * (1 + 4) * 2) * 5 - 1);
        for name in names {
            let c: PlannerConfig = name.parse().unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(c.to_string(), name);
            assert_eq!(c.name().to_lowercase().parse::<PlannerConfig>().unwrap(), c);
        }
        let PlannerConfig::Trlb(d) = FIXED_PIPELINE_PLANNER.parse().unwrap() else {
            panic!("the fixed pipeline is a TRLB planner")
        };
        assert!(d.fallback && d.buffer_repair && d.near_sampling);
        let a: PlannerConfig = "Auto".parse().unwrap();
        assert!(matches!(a, PlannerConfig::Auto(_)) && a == PlannerConfig::default());
        assert_eq!(a.to_string(), DEFAULT_PLANNER);
        let e = "auto+repair".parse::<PlannerConfig>().unwrap_err();
        assert_eq!(e.problem, ConfigProblem::InapplicableExtension);
        let o: PlannerConfig = "Optimal".parse().unwrap();
        assert!(matches!(o, PlannerConfig::Optimal(_)) && o.to_string() == OPTIMAL_PLANNER);
        let e = "optimal+fallback".parse::<PlannerConfig>().unwrap_err();
        assert_eq!(e.problem, ConfigProblem::InapplicableExtension);
        // Its search counts actions, whatever they weigh: `@weighted` would be a false name.
        let e = "optimal@weighted".parse::<PlannerConfig>().unwrap_err();
        assert_eq!(e.problem, ConfigProblem::InapplicableObjective);
        assert!(
            e.to_string()
                .contains("optimal minimises actions, not weighted actions"),
            "{e}"
        );
        assert!("optimal@travel".parse::<PlannerConfig>().is_ok());
    }

    #[test]
    fn objectives_are_part_of_the_name() {
        let c: PlannerConfig = "auto@TRAVEL".parse().unwrap();
        assert!(matches!(&c, PlannerConfig::Auto(a) if a.objective == Objective::Travel));
        // The default objective is not printed.
        assert_eq!(
            "RBM-SP-BST@actions".parse::<PlannerConfig>().unwrap().to_string(),
            "RBM-SP-BST"
        );
        for bad in ["auto@", "auto@speed", "@travel", "auto@travel@time"] {
            assert!(bad.parse::<PlannerConfig>().is_err(), "{bad}");
        }
        let c = PlannerConfig::default().with_objective(Objective::Time);
        assert_eq!(
            (c.objective(), c.to_string().as_str()),
            (Objective::Time, "auto@time")
        );
    }

    #[test]
    fn paper_names_carry_no_extension_and_fb_is_fallback() {
        let PlannerConfig::Trlb(c) = "RBM-SP-BST".parse().unwrap() else {
            panic!()
        };
        assert!(!(c.near_sampling || c.buffer_repair || c.fallback));
        let PlannerConfig::Trlb(fb) = "RBM-SP-BST-PP-FB".parse().unwrap() else {
            panic!()
        };
        assert!(fb.fallback && fb.preprocess);
        assert_eq!(PlannerConfig::Trlb(fb).to_string(), "RBM-SP-BST-PP+fallback");
        // Extensions in any order print in one order.
        let c: PlannerConfig = "RBM-OPT-ST+repair+presample+near".parse().unwrap();
        assert_eq!(c.to_string(), "RBM-OPT-ST+near+presample+repair");
        let PlannerConfig::Baseline(m) = "mcts".parse().unwrap() else {
            panic!()
        };
        assert_eq!(m.baseline, Baseline::Mcts { exploration: 1.0 });
    }

    #[test]
    fn bad_names_are_refused_with_the_grammar_and_the_problem() {
        use ConfigProblem::*;
        for (bad, problem) in [
            ("", UnknownBase),
            ("RBM", UnknownBase),
            ("RBM-SP", UnknownBase),
            ("RBM-SP-XX", UnknownBase),
            ("XBM-SP-BST", UnknownBase),
            ("RBM-SP-BST-PP-PP", UnknownBase),
            ("RBM-SP-BST-FB-PP", UnknownBase),
            ("RBM-SP-BST-QQ", UnknownBase),
            ("RBM-SP-BST+near+near", RepeatedExtension),
            ("RBM-SP-BST+fast", UnknownExtension),
            ("RBM-SP-BST+presample", InapplicableExtension),
            ("RBM-SP-BST+ppmove", InapplicableExtension),
            ("fmRS-BiRRT+ppmove", InapplicableExtension),
            ("RBM-SP-BST-FB+fallback", RepeatedExtension),
            ("MCTS+repair", InapplicableExtension),
            ("RBM-SP-BST+small", InapplicableExtension),
            ("MCTS+small", InapplicableExtension),
            ("TBM-SP-BST+small+small", RepeatedExtension),
            ("RBM-SP-BST+", UnknownExtension),
            ("auto-FB", InapplicableExtension),
            ("auto@speed", UnknownObjective),
        ] {
            let e = bad.parse::<PlannerConfig>().unwrap_err();
            assert!(e.to_string().contains("PRIMITIVE-BUFFERS-SEARCH"), "{bad}: {e}");
            assert_eq!(e.problem, problem, "{bad}");
        }
    }
}
