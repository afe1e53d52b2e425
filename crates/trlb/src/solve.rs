//! The entry point: one planning run from an instance, a configuration, a seed and a budget
//! to a validated plan or a status. It picks the planner (a TRLB search or a baseline), runs
//! the `+fallback` phase when asked, cleans the plan up and has the independent validator
//! check it.

use crate::auto;
use crate::baselines;
use crate::budget::Budget;
use crate::config::{Baseline, BaselineConfig, FALLBACK_AFTER_EXPANSIONS, PlannerConfig, TrlbConfig};
use crate::finish::{Checked, check_moves};
use crate::graph;
use crate::model::{Arrangement, Instance, Side};
use crate::plan::{Improvement, Move, Plan, Stats};
use crate::rng::rng_from_seed;
use crate::run::{Best, Run, Status, Stop};
use crate::scene::Scene;
use crate::search;
use crate::travel;
use crate::validate::Violation;

/// What a planning run produced: a validated plan, or a status saying why there is none.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Solved, or why not.
    pub status: Status,
    /// The plan when solved (always validated).
    pub plan: Option<Plan>,
    /// Statistics of the run (also inside `plan`).
    pub stats: Stats,
}

/// Why `solve` returned no outcome.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// A bug in trlb, never a property of the input: the planner produced a plan that the
    /// independent validator rejects. It is reported, never returned as a plan.
    #[error("internal error: planner {planner} produced an invalid plan (seed {seed}): {violation}")]
    InvalidPlan {
        /// Planner name.
        planner: String,
        /// Seed.
        seed: u64,
        /// What the validator found.
        violation: Violation,
    },
    /// Bad input for this planner: the instance has more objects than it takes (`optimal`:
    /// [`crate::search`]'s state of one candidate index per object, at most 16).
    #[error("planner {planner} takes tables of at most {max} objects; the instance has {objects}")]
    TooLarge {
        /// Planner name.
        planner: String,
        /// Objects of the instance.
        objects: usize,
        /// The planner's largest table.
        max: usize,
    },
    /// The plan cannot be made by the robot's arms (ours, issue 30): a move needing a handoff
    /// with no free pose in the arms' overlap, or no start keeping the arms apart; bad input
    /// unless [`crate::arms::ScheduleError::is_bad_input`] says it is a bug.
    #[error("planner {planner}: the plan cannot be scheduled over the robot's arms: {error}")]
    Unschedulable {
        /// Planner name.
        planner: String,
        /// Why.
        error: crate::arms::ScheduleError,
    },
    /// Bad input for this planner: it optimises execution time (`@time`), which needs the
    /// robot's speed, and the instance has neither a unit (to convert the default 0.5 m/s
    /// into) nor a speed given ([`Instance::execution_time_known`]).
    #[error(
        "planner {planner} optimises execution time, which needs the robot's speed: the instance has no unit and no robot speed (give a unit, e.g. --unit mm, or a speed in its unit per second, e.g. --speed 500)"
    )]
    NeedsSpeed {
        /// Planner name.
        planner: String,
    },
}

impl SolveError {
    /// True when the input is at fault (the instance does not suit the planner), false
    /// for trlb's own bug ([`SolveError::InvalidPlan`]).
    pub fn is_bad_input(&self) -> bool {
        match self {
            SolveError::InvalidPlan { .. } => false,
            SolveError::Unschedulable { error, .. } => error.is_bad_input(),
            _ => true,
        }
    }
}

impl PlannerConfig {
    /// The configuration [`solve`] runs on `instance`: `auto` plans for the makespan
    /// (`auto@makespan`) when the robot has several arms and its speed is known, its candidates
    /// compared by the scheduled makespan; every other configuration, and an objective asked
    /// for, stays. Without a known speed `auto` plans for actions and the plan is still
    /// scheduled. Its [`PlannerConfig::name`] is the planner the run's statistics name.
    pub fn for_instance(&self, instance: &Instance) -> std::borrow::Cow<'_, PlannerConfig> {
        let several = instance.robot().arm_list().len() > 1;
        match self {
            PlannerConfig::Auto(a)
                if several && a.objective == crate::Objective::Actions && instance.execution_time_known() =>
            {
                std::borrow::Cow::Owned(self.clone().with_objective(crate::Objective::Makespan))
            }
            _ => std::borrow::Cow::Borrowed(self),
        }
    }
}

/// Plans a rearrangement of `instance` with `config`, reproducibly from `seed`, within
/// `budget` (every limit of the run: time, cancellation, expansions, nodes, collision tests,
/// iterations; each run counts its work on a fresh meter, so one budget may serve several
/// runs with its caps in full). Every returned plan has passed [`crate::validate`].
///
/// ```
/// use trlb::{Instance, ObjectSpec, Pose, Shape, Workspace, Budget, PlannerConfig, solve};
/// // Two discs swapping places in a roomy workspace: one of them must use a buffer.
/// let disc = |id, sx: f64, gx: f64| ObjectSpec { id, shape: Shape::Disc { radius: 1.0 },
///     start: Pose::new(sx, 5.0, 0.0), goal: Pose::new(gx, 5.0, 0.0), weight: 1.0 };
/// let ws = Workspace { width: 10.0, height: 10.0 };
/// let inst = Instance::new(None, ws, vec![disc(0, 3.0, 6.0), disc(1, 6.0, 3.0)]).unwrap();
/// let config: PlannerConfig = "RBM-SP-BST".parse().unwrap();
/// let out = solve(&inst, &config, 7, &Budget::unlimited()).unwrap();
/// let plan = out.plan.unwrap();
/// assert_eq!(plan.actions.len(), 3);
/// assert_eq!(plan.stats.buffers, 1);
/// ```
pub fn solve(
    instance: &Instance,
    config: &PlannerConfig,
    seed: u64,
    budget: &Budget,
) -> Result<Outcome, SolveError> {
    let config = &*config.for_instance(instance);
    let mut stats = Stats {
        planner: config.name(),
        seed,
        ..Stats::default()
    };
    if matches!(config, PlannerConfig::Optimal(_)) && instance.len() > search::OPTIMAL_MAX_OBJECTS {
        return Err(SolveError::TooLarge {
            planner: stats.planner,
            objects: instance.len(),
            max: search::OPTIMAL_MAX_OBJECTS,
        });
    }
    if matches!(
        config.objective(),
        crate::Objective::Time | crate::Objective::Makespan
    ) && !instance.execution_time_known()
    {
        return Err(SolveError::NeedsSpeed {
            planner: stats.planner,
        });
    }
    let ended = |mut stats: Stats, status| {
        stats.time_s = budget.elapsed().as_secs_f64();
        stats.peak_rss_bytes = crate::plan::peak_rss_bytes();
        Ok(Outcome {
            status,
            plan: None,
            stats,
        })
    };
    // The set-up below costs O(n log n) on large instances: not begun once time is up.
    if budget.expired_precise() {
        return ended(stats, budget.expiry().into());
    }
    let scene = Scene::new(instance);
    let start = instance.arrangement(Side::Start);
    let goal = instance.arrangement(Side::Goal);
    let moving = scene.moving(&start, &goal);
    stats.lower_bound = moving.len();
    let g = scene.dependency_graph(&start, &goal, &moving);
    if budget.expired_precise() {
        stats.collision_checks = scene.collision_checks();
        return ended(stats, budget.expiry().into());
    }
    let bound = || {
        let lower = graph::action_lower_bound(&g, &budget.share(graph::BOUND_TIME_SHARE));
        graph::tightened(lower, instance, &start, &goal, &moving, &g)
    };
    // Every planner but `auto` waits for the bound, then makes one plan that is cleaned up,
    // checked and given the objective's travel pass.
    let one_plan_run = |stats: &mut Stats| {
        let lower = bound();
        (stats.lower_bound, stats.lower_bound_exact) = (lower.value, lower.exact);
        Run::new(&scene, budget, rng_from_seed(seed))
    };
    let one_plan = |run: &Run, moves: Result<Vec<Move>, Status>, claim| {
        checked(run, config, budget, moves.map_err(Stop::NoPlan))
            .map(|best| Best { claim, ..best })
            .and_then(|best| travel::for_objective(run.scene, config.objective(), best, budget))
    };
    let (result, run) = match config {
        PlannerConfig::Auto(config) => {
            // `auto` needs the bound only once it has a plan to stop improving: its first
            // plan does not wait for the bound's share of the time.
            let mut run = Run::new(&scene, budget, rng_from_seed(seed));
            let facts = auto::Facts::of(&run, &g);
            let mut lower = None;
            let result = auto::plan(&mut run, config, &start, &goal, &facts, &mut || {
                *lower.get_or_insert_with(bound)
            });
            if let Some(l) = lower {
                (stats.lower_bound, stats.lower_bound_exact) = (l.value, l.exact);
            }
            (result, run)
        }
        PlannerConfig::Optimal(_) => {
            let mut run = one_plan_run(&mut stats);
            let mut claim = None;
            let moves = search::optimal(&mut run, &start, &goal).and_then(|found| {
                claim = found.claim;
                // Given no plan to beat, the search returns plans of its own only.
                found.moves.ok_or(Status::AttemptsExhausted)
            });
            (one_plan(&run, moves, claim), run)
        }
        PlannerConfig::Trlb(c) => {
            let mut run = one_plan_run(&mut stats);
            let moves = plan(&mut run, First::Trlb(c), &start, &goal);
            (one_plan(&run, moves, None), run)
        }
        PlannerConfig::Baseline(c) => {
            let mut run = one_plan_run(&mut stats);
            let moves = plan(&mut run, First::Baseline(c), &start, &goal);
            (one_plan(&run, moves, None), run)
        }
    };
    stats.collision_checks = run.scene.collision_checks();
    stats.tree_nodes = run.budget.meter().peak_nodes();
    stats.expansions = run.budget.spent().expansions;
    (stats.components, stats.components_exact) = run.components;
    let best = match result {
        Ok(best) => best,
        Err(Stop::NoPlan(status)) => return ended(stats, status),
        Err(Stop::Invalid(violation, by)) => {
            return Err(SolveError::InvalidPlan {
                planner: if by == stats.planner {
                    by
                } else {
                    format!("{} ({by})", stats.planner)
                },
                seed,
                violation,
            });
        }
    };
    if let Some(c) = best.claim {
        // Clean-up may only shorten a plan; the claims are about the plan returned (a claim
        // is about lengths: no plan over the level's candidates has fewer actions than its
        // bound, so it holds for a plan reordered or shortened since).
        let bound = c.lower_bound.min(best.summary.actions);
        stats.candidate_level = Some(c.level);
        stats.candidate_lower_bound = Some(bound);
        stats.optimal_among_candidates = c.optimal && bound == best.summary.actions;
    }
    scheduled(instance, config, solved(instance, stats, best, budget), budget)
}

/// A solved run's plan over the robot's arms when it has several (or the objective is
/// `makespan`): the list schedule (handoffs inserted, the plan re-validated, figures and
/// certificate recomputed) in [`Plan::schedule`] and the statistics.
fn scheduled(
    instance: &Instance,
    config: &PlannerConfig,
    mut out: Outcome,
    budget: &Budget,
) -> Result<Outcome, SolveError> {
    let several = instance.robot().arm_list().len() > 1;
    let Some(plan) = out.plan.as_mut() else {
        return Ok(out);
    };
    if !several {
        // One arm: the makespan is the execution time (the motion model without waits).
        if config.objective() == crate::Objective::Makespan {
            out.stats.makespan_s = out.stats.execution_time_s;
            plan.stats.makespan_s = out.stats.execution_time_s;
        }
        return Ok(out);
    }
    let (actions, schedule) = crate::arms::schedule(instance, &plan.actions, crate::arms::Scheduler::List)
        .map_err(|error| SolveError::Unschedulable {
            planner: out.stats.planner.clone(),
            error,
        })?;
    let stats = &mut out.stats;
    if actions.len() != plan.actions.len() {
        let summary = crate::validate(instance, &actions).map_err(|violation| SolveError::InvalidPlan {
            planner: format!("{} (handoffs)", stats.planner),
            seed: stats.seed,
            violation,
        })?;
        stats.actions = summary.actions;
        stats.buffers = summary.buffers;
        stats.running_buffer = summary.running_buffer;
        stats.proven_optimal = stats.actions == stats.lower_bound;
        let figures = crate::execution::measure(instance, &actions);
        stats.travel = figures.travel;
        stats.execution_time_s = figures.time_s;
        stats.weighted_actions = figures.weighted_actions;
    }
    // Without a unit or a given speed the schedule's times come from the placeholder speed:
    // they order the actions, but no time is reported.
    stats.makespan_s = Some(schedule.makespan).filter(|_| instance.execution_time_known());
    // The baselines on the same plan (validated like the schedule), for comparison only;
    // like the makespan, not reported without a known speed.
    let baseline = |scheduler| {
        instance
            .execution_time_known()
            .then(|| crate::arms::schedule(instance, &plan.actions, scheduler).ok())
            .flatten()
            .map(|(_, s)| s.makespan)
    };
    stats.naive_makespan_s = baseline(crate::arms::Scheduler::Naive);
    stats.naive_parallel_makespan_s = baseline(crate::arms::Scheduler::NaiveParallel);
    stats.handoffs = schedule.handoffs();
    if several {
        stats.scheduler = Some(schedule.scheduler.as_str().to_string());
        plan.schedule = Some(schedule);
    }
    stats.time_s = budget.elapsed().as_secs_f64();
    plan.actions = actions;
    plan.stats = stats.clone();
    Ok(out)
}

/// The outcome of a run that found `best`: its figures and the certificate in `stats`.
fn solved(instance: &Instance, mut stats: Stats, best: Best, budget: &Budget) -> Outcome {
    stats.actions = best.summary.actions;
    stats.buffers = best.summary.buffers;
    stats.running_buffer = best.summary.running_buffer;
    stats.proven_optimal = stats.actions == stats.lower_bound;
    let figures = crate::execution::measure(instance, &best.actions);
    stats.travel = figures.travel;
    stats.execution_time_s = figures.time_s;
    stats.weighted_actions = figures.weighted_actions;
    stats.improvements = best.trace;
    stats.time_s = budget.elapsed().as_secs_f64();
    stats.peak_rss_bytes = crate::plan::peak_rss_bytes();
    Outcome {
        status: Status::Solved,
        plan: Some(Plan {
            actions: best.actions,
            stats: stats.clone(),
            schedule: None,
        }),
        stats,
    }
}

/// A configuration other than `auto`: its one plan, cleaned up and checked.
fn checked(
    run: &Run,
    config: &PlannerConfig,
    budget: &Budget,
    moves: Result<Vec<Move>, Stop>,
) -> Result<Best, Stop> {
    let moves = moves?;
    // The check is part of the run: a plan it cannot finish checking in time is not returned.
    match check_moves(run.scene.instance, moves, budget) {
        Checked::Valid(actions, summary) => Ok(Best {
            trace: vec![Improvement {
                time_s: budget.elapsed().as_secs_f64(),
                actions: summary.actions,
                by: config.name(),
            }],
            actions,
            summary,
            claim: None,
        }),
        Checked::Invalid(v) => Err(Stop::Invalid(v, config.name())),
        Checked::TimedOut => Err(Stop::NoPlan(budget.expiry().into())),
    }
}

/// The planners with one plan of their own and an optional `+fallback` phase after it:
/// `auto` and `optimal` have paths of their own in [`solve`], so [`plan`] cannot be asked
/// to run them.
#[derive(Clone, Copy)]
enum First<'c> {
    /// A TRLB search (a paper name, with or without our extensions).
    Trlb(&'c TrlbConfig),
    /// A baseline of the paper's comparison.
    Baseline(&'c BaselineConfig),
}

impl First<'_> {
    /// Whether `+fallback` was asked for.
    fn fallback(self) -> bool {
        match self {
            First::Trlb(c) => c.fallback,
            First::Baseline(c) => c.fallback,
        }
    }

    /// The planner's own search on `run`.
    fn search(self, run: &mut Run, start: &Arrangement, goal: &Arrangement) -> Result<Vec<Move>, Status> {
        match self {
            First::Baseline(c) => match c.baseline {
                Baseline::FmrsBirrt => baselines::fmrs_birrt(run, start, goal),
                Baseline::Mcts { exploration } => baselines::mcts(run, exploration, start, goal),
            },
            First::Trlb(c) => search::plan(run, c, start, goal),
        }
    }
}

/// The planner proper; with `+fallback` on a small instance, its first phase is a
/// [`Run::phase`] on a child budget of [`FALLBACK_AFTER_EXPANSIONS`] expansions of the
/// run's, and the fallback search goes on in `run` itself with the rest.
fn plan(run: &mut Run, first: First, start: &Arrangement, goal: &Arrangement) -> Result<Vec<Move>, Status> {
    if !(first.fallback() && start.len() <= search::FALLBACK_MAX_OBJECTS) {
        return first.search(run, start, goal);
    }
    let mut phase = run.phase(run.budget.child().with_max_expansions(FALLBACK_AFTER_EXPANSIONS));
    let result = first.search(&mut phase, start, goal);
    run.absorb(phase);
    // The phase ended on its own cap (or gave up), not the run's: the fallback goes on with
    // the run's budget, whose meter counts on from the phase's expansions; the trees are gone.
    run.set_nodes(0);
    match result {
        Err(s) if s != Status::TimeLimit && run.limit().is_none() => search::fallback(run, start, goal),
        other => other,
    }
}

#[cfg(test)]
mod tests;
