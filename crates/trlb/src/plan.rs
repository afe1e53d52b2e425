//! The result of planning: pick-n-place actions, statistics and a status.

use crate::model::Pose;

/// Whether an action places an object at its goal or somewhere temporary, or hands it
/// over to another arm in the air.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ActionKind {
    /// A temporary pose inside the workspace.
    Buffer,
    /// The object's goal pose.
    Goal,
    /// A direct hand-to-hand transfer (ours, issue 30; only in plans over several arms): the
    /// object is carried to the pose, a transfer point two arms reach, and held there, off
    /// the table, until another arm takes it over; the plan's next action moves the same
    /// object (the taker's). The pose never stands on the table, so it needs no free space
    /// (the validator skips it in collision and containment tests); see `trlb::arms`.
    Handover,
}

impl ActionKind {
    /// The name used in plan files (`buffer`, `goal` or `handover`).
    pub fn as_str(&self) -> &'static str {
        match self {
            ActionKind::Buffer => "buffer",
            ActionKind::Goal => "goal",
            ActionKind::Handover => "handover",
        }
    }
}

/// One overhand pick-n-place: pick object `object` (an index into the instance's objects)
/// wherever it is and place it at `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Action {
    /// Object index (not id).
    pub object: usize,
    /// Pose the object is placed at.
    pub to: Pose,
    /// `Goal` exactly when `to` is the object's goal pose, unless `Handover` (held in the
    /// air at `to`, whatever the pose).
    pub kind: ActionKind,
}

/// A pick-n-place with its origin, the form the searches produce and the clean-up works on
/// (so that a path can be replayed backwards); `finish` turns moves into [`Action`]s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Move {
    pub object: usize,
    pub from: Pose,
    pub to: Pose,
}

/// What planning measured.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Stats {
    /// Planner name in the paper's notation, e.g. `RBM-SP-BST`.
    pub planner: String,
    /// Seed used.
    pub seed: u64,
    /// Wall time of planning, seconds.
    pub time_s: f64,
    /// Number of actions.
    pub actions: usize,
    /// Number of actions of kind buffer.
    pub buffers: usize,
    /// Number of narrow-phase pairwise collision tests made while planning (for `auto`,
    /// summed over its attempts).
    pub collision_checks: u64,
    /// Lower bound on the number of actions of any plan.
    pub lower_bound: usize,
    /// True when `lower_bound` is the exact value of its formula (objects off goal + minimum
    /// feedback vertex set), false when a weaker bound was used within the budget.
    pub lower_bound_exact: bool,
    /// Largest number of objects in buffers at once in the plan.
    pub running_buffer: usize,
    /// The most nodes a search held at once (1 for one-shot planners; for `auto`, the most of
    /// any attempt).
    pub tree_nodes: usize,
    /// Local-planner calls (tree expansions or one-shot attempts; for `auto`, summed over its
    /// attempts).
    pub expansions: u64,
    /// Strongly connected components (of two or more objects) of the dependency graphs the
    /// primitive planner solved, summed over its calls (for `auto`, over all its attempts; 0
    /// for the baselines).
    pub components: usize,
    /// Of `components`, those solved exactly (proven minimum running buffer for RBM, minimum
    /// feedback vertex set for TBM); large components get a heuristic order instead.
    pub components_exact: usize,
    /// Peak resident set size of the whole process, in bytes, read when the run ended
    /// ([`peak_rss_bytes`]); `None` where the platform does not report it.
    ///
    /// It is a process-wide high-water mark, not the run's own figure: it includes whatever
    /// the process did before (earlier runs, the host program) and, in a multi-threaded sweep,
    /// the runs in flight on other threads. It is therefore an upper bound on this run's peak.
    /// Like `time_s` it is a measurement, not a result: two runs with the same seed may report
    /// different values.
    pub peak_rss_bytes: Option<u64>,
    /// True when the plan has as many actions as `lower_bound`: no plan has fewer.
    pub proven_optimal: bool,
    /// `optimal`: true when its A* closed at weight 1 (or searched its level out): no
    /// plan whose placements are all candidate poses of level `candidate_level` has fewer
    /// actions. Not a claim about plans over other poses (`proven_optimal` is). `auto`: true
    /// when its optimal-search step (tables of at most `AutoConfig::optimal_max_objects`)
    /// closed with this plan or searched a level out below this plan's length.
    pub optimal_among_candidates: bool,
    /// `optimal` (and `auto` when `optimal_among_candidates`): the refinement level (0 the
    /// coarsest) that `optimal_among_candidates` and `candidate_lower_bound` are about;
    /// `None` otherwise.
    pub candidate_level: Option<usize>,
    /// `optimal` (and `auto` when `optimal_among_candidates`): no plan over the candidate
    /// poses of `candidate_level` has fewer actions (the plan's length when
    /// `optimal_among_candidates`; else, `optimal` only, the least `g + h` of the A* frontier
    /// when the search ended); `None` otherwise.
    pub candidate_lower_bound: Option<usize>,
    /// End-effector travel of the plan with the instance's robot model, length units
    /// (docs/formats.md, "Execution figures"; 0 without a plan).
    pub travel: f64,
    /// Execution time of the plan with the instance's robot model, seconds; `None` when
    /// its speed is not known ([`crate::Instance::execution_time_known`]: no unit, no speed
    /// given) or without a plan.
    pub execution_time_s: Option<f64>,
    /// Sum of the moved objects' weights over the plan's actions.
    pub weighted_actions: f64,
    /// Every plan that became the best of the run, first to last, each with strictly fewer
    /// actions: one entry for a one-plan planner, the anytime trace for `auto`; with an
    /// objective `travel` or `time`, a `travel pass` entry has as many actions as the one
    /// before (the same actions, a shorter tour): `auto` gives one right after its first plan
    /// (and its buffer-visit removal), and the last entry may be one; with `weighted`, each
    /// entry has a smaller weighted action count (or the same with fewer actions), perhaps
    /// more actions.
    pub improvements: Vec<Improvement>,
    /// The plan's makespan over the robot's arms, seconds (ours, issue 30): set when the robot
    /// has several arms or the objective is `makespan` (with one arm the execution time);
    /// `None` otherwise.
    pub makespan_s: Option<f64>,
    /// Handoffs the schedule inserted (each one action more than the single-arm plan).
    pub handoffs: usize,
    /// The scheduler that made [`crate::Plan::schedule`] (`list`), when one did.
    pub scheduler: Option<String>,
    /// The makespan of the same plan (before handoffs) under the naive baseline
    /// ([`Scheduler::Naive`]), seconds: set beside `makespan_s` when the robot has
    /// several arms and that baseline schedules the plan; `None` otherwise.
    pub naive_makespan_s: Option<f64>,
    /// The same under the stronger baseline [`Scheduler::NaiveParallel`].
    pub naive_parallel_makespan_s: Option<f64>,
}

impl Stats {
    /// The certificate's gap, `(actions - lower_bound) / lower_bound` (0 when both are 0):
    /// how far above optimal the plan can be at most, as a fraction. It is about actions
    /// whatever the objective (`weighted_actions` is not bounded here).
    pub fn gap(&self) -> f64 {
        if self.lower_bound == 0 {
            if self.actions == 0 { 0.0 } else { f64::INFINITY }
        } else {
            (self.actions as f64 - self.lower_bound as f64) / self.lower_bound as f64
        }
    }
}

/// One better plan found during a run: when, how long, and by which method.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Improvement {
    /// Seconds since the run began.
    pub time_s: f64,
    /// Actions of the plan.
    pub actions: usize,
    /// The method that found it (a planner name, `buffer-visit removal`, `window re-plan (...)`).
    pub by: String,
}

/// A validated plan and its statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Actions, executed in order.
    pub actions: Vec<Action>,
    /// Measurements of the planning run.
    pub stats: Stats,
    /// The actions over the robot's arms, when it has several (`RobotModel::arms`;
    /// ours, issue 30); `None` for a single arm.
    pub schedule: Option<Schedule>,
}

/// When and by which arm one action of a plan is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Index of the arm in the robot's arm list (`RobotModel::arm_list`).
    pub arm: usize,
    /// Time the arm leaves for the pick, seconds from the schedule's start.
    pub start: f64,
    /// Time the place ends (see the motion model of `trlb::arms`).
    pub end: f64,
    /// True when the action is the first half of a handoff: it places its object in the
    /// overlap of two reach regions for another arm to take it on (a buffer placement), or
    /// holds it there for a direct transfer ([`ActionKind::Handover`], always marked). For a
    /// transfer, `end` is when the giver lets go: both arms hold the object at the transfer
    /// point during the robot's `handover_s` before it (see `trlb::arms`).
    pub handoff: bool,
    /// True when the arm retreats after this action: it returns to its home (a straight line
    /// at its speed) and waits there; its next action starts from home, no earlier than this
    /// action's `end` plus the return time. Set by the schedulers where an arm waiting at its
    /// place point would block another arm (a handoff's buffer), see `trlb::arms`.
    pub retreat: bool,
}

/// How a schedule was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scheduler {
    /// The baseline a user would write, the "naive parallelization": each action to
    /// the arm whose home is nearest its pick point among those reaching both its points, the
    /// plan's order kept strictly: an action's pick does not begin before the previous
    /// action's place has ended (its arm may leave for the pick earlier, and waits for its
    /// own previous action and the arms' separation).
    Naive,
    /// A stronger baseline (ours): the arms as [`Scheduler::Naive`] assigns them, each arm's
    /// actions in the plan's order, but an action waits only for its arm and for the end of
    /// every earlier action it does not commute with (the plan's partial order), so actions
    /// of different arms overlap.
    NaiveParallel,
    /// List scheduling over the plan's partial order: every action as early as its
    /// predecessors and an arm allow, on the arm that ends it first, then local search.
    List,
}

impl Scheduler {
    /// Every scheduler, baselines first.
    pub const ALL: [Scheduler; 3] = [Scheduler::Naive, Scheduler::NaiveParallel, Scheduler::List];

    /// The name in plan files and statistics (`naive`, `naive-parallel`, `list`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Scheduler::Naive => "naive",
            Scheduler::NaiveParallel => "naive-parallel",
            Scheduler::List => "list",
        }
    }
}

impl std::fmt::Display for Scheduler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Scheduler {
    type Err = String;

    /// One of the names of [`Scheduler::as_str`].
    fn from_str(s: &str) -> Result<Scheduler, String> {
        Scheduler::ALL
            .into_iter()
            .find(|x| x.as_str() == s)
            .ok_or_else(|| format!("unknown scheduler {s:?} (expected naive, naive-parallel or list)"))
    }
}

/// A plan's actions over the robot's arms.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// One timing per action of the plan, in the plan's order.
    pub timing: Vec<Timing>,
    /// When the last arm is back home, seconds.
    pub makespan: f64,
    /// How it was made.
    pub scheduler: Scheduler,
}

impl Schedule {
    /// Number of handoffs (actions marked [`Timing::handoff`]).
    pub fn handoffs(&self) -> usize {
        self.timing.iter().filter(|t| t.handoff).count()
    }
}

/// The peak resident set size of this process so far, in bytes: `VmHWM` of
/// `/proc/self/status` on Linux; `None` on other platforms or when it cannot be read.
///
/// This is the library's one read outside its inputs (like the clock behind `Budget`, a
/// measurement that never influences planning): it only fills [`Stats::peak_rss_bytes`].
pub fn peak_rss_bytes() -> Option<u64> {
    #[cfg(target_os = "linux")]
    {
        std::fs::read_to_string("/proc/self/status")
            .ok()
            .and_then(|s| parse_vm_hwm(&s))
    }
    #[cfg(not(target_os = "linux"))]
    {
        None
    }
}

/// `VmHWM:   1234 kB` in a `/proc/<pid>/status` text, in bytes.
#[cfg_attr(not(target_os = "linux"), allow(dead_code))]
fn parse_vm_hwm(status: &str) -> Option<u64> {
    let line = status.lines().find_map(|l| l.strip_prefix("VmHWM:"))?;
    let mut parts = line.split_whitespace();
    let value: u64 = parts.next()?.parse().ok()?;
    // The kernel writes kB (meaning KiB) for every memory field.
    if parts.next()? != "kB" {
        return None;
    }
    value.checked_mul(1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vm_hwm_is_parsed_in_bytes() {
        let status = "Name:\ttrlb\nVmPeak:\t  20000 kB\nVmHWM:\t    5120 kB\nVmRSS:\t 4096 kB\n";
        assert_eq!(parse_vm_hwm(status), Some(5120 * 1024));
        assert_eq!(parse_vm_hwm("VmRSS:\t 4096 kB\n"), None);
        assert_eq!(parse_vm_hwm("VmHWM:\t lots kB\n"), None);
        assert_eq!(parse_vm_hwm("VmHWM:\t 12 pages\n"), None);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn this_process_has_a_peak() {
        let before = peak_rss_bytes().expect("Linux reports VmHWM");
        // Touch 16 MiB: the high-water mark covers it afterwards.
        let block = std::hint::black_box(vec![1u8; 16 << 20]);
        let after = peak_rss_bytes().unwrap();
        assert!(after >= before && after >= 16 << 20, "{before} -> {after}");
        drop(std::hint::black_box(block));
    }
}
