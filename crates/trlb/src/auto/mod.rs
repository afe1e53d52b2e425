//! `auto` (ours, not the paper's): the anytime default planner.
//!
//! **First plan.** A portfolio of TRLB configurations (and the `+fallback` search on small
//! instances), chosen from cheap facts of the instance ([`Facts`]: its size, density and
//! largest dependency component), runs in rounds of doubling work caps: round `r` gives every member
//! `FIRST_EXPANSIONS x 2^r` local-planner calls and `(FIRST_CHECKS + FIRST_CHECKS_PER_OBJECT
//! x n) x 2^r` narrow-phase collision tests, so a member that would search for long
//! cannot starve one that finds a plan at once, and the total effort is at most a small
//! multiple of the fastest member's. Every attempt starts afresh with a seed drawn from the
//! run's generator, so the same instance, seed and expansion budget give the same plan.
//! On dense tables with a large dependency component TBM first gets one attempt of its own
//! with larger caps ([`lead`]): its plans there are far shorter than the rounds' first ones.
//! With the `travel` or `time` objective the first plan gets the travel pass at once
//! ([`travel::for_objective`]), so the trace holds an optimised plan early.
//!
//! **Improvement** ([`improve`]). Until the plan meets the lower bound (then it is proven
//! optimal), the budget ends, or [`PlannerConfig::improvement_patience`] rounds in a row find
//! nothing shorter: buffer-visit removal, re-planning a window of the plan between two of its
//! own arrangements, and whole re-plans by the members with fresh seeds. Every candidate is
//! validated before it replaces the incumbent; the statistics keep the trace of improvements.

mod improve;
#[cfg(test)]
mod tests;

use rand::RngExt;

use crate::budget::{Budget, Work};
use crate::config::PlannerConfig;
use crate::execution::Objective;
use crate::finish::{Checked, check_actions, check_moves};
use crate::graph::{Digraph, strongly_connected_components};
use crate::model::Arrangement;
use crate::plan::Move;
use crate::plan::{Action, Improvement};
use crate::primitive::PrimitiveKind;
use crate::rng::rng_from_seed;
use crate::run::{Best, Run, Status, Stop};
use crate::search;
use crate::travel;
use crate::validate::Summary;

/// Expansion cap of every member in the first round.
const FIRST_EXPANSIONS: u64 = 4;
/// Collision-check cap of every member in the first round: this plus
/// [`FIRST_CHECKS_PER_OBJECT`] per object. Checks are the deterministic measure of effort
/// that bounds an attempt whose few expansions are each slow (dense tables).
const FIRST_CHECKS: u64 = 4096;
/// See [`FIRST_CHECKS`].
const FIRST_CHECKS_PER_OBJECT: u64 = 64;
/// The `+fallback` search counts expanded states, far cheaper than a local-planner call:
/// its cap in a round is this many times the round's cap.
const FALLBACK_STATES_PER_EXPANSION: u64 = 256;
/// Below this density TBM leads the portfolio.
const SPARSE: f64 = 0.4;
/// On denser tables, a dependency component at least this large gets a TBM member too
/// (minimum total buffers).
const LARGE_COMPONENT: usize = 24;
/// Collision-test cap of the lead attempt: [`FIRST_CHECKS`] plus this many an object (TBM's
/// first plans on discs at density 0.5 take 140 to 330 an object, on rectangles 1,100 to
/// 3,000).
const LEAD_CHECKS_PER_OBJECT: u64 = 8192;
/// Expansion cap of the lead attempt.
const LEAD_EXPANSIONS: u64 = 32;
/// Share of the time left that the lead attempt may take, so that a short limit still leaves
/// the rounds time for a first plan.
const LEAD_TIME_SHARE: f64 = 0.5;

/// Cheap facts of an instance that order the portfolio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Facts {
    /// Objects.
    pub objects: usize,
    /// Total footprint area over workspace area.
    pub density: f64,
    /// Vertices of the largest strongly connected component of the dependency graph.
    pub largest_component: usize,
}

impl Facts {
    pub(crate) fn of(run: &Run, graph: &Digraph) -> Facts {
        let largest_component = strongly_connected_components(graph)
            .iter()
            .map(Vec::len)
            .max()
            .unwrap_or(0);
        Facts {
            objects: run.scene.instance.len(),
            density: run.scene.instance.density(),
            largest_component,
        }
    }
}

/// One method of the portfolio.
#[derive(Debug, Clone)]
pub(crate) enum Member {
    /// A TRLB configuration (BST, PP, TBM, ...).
    Trlb(PlannerConfig),
    /// The `+fallback` discrete search (instances of at most `FALLBACK_MAX_OBJECTS` objects).
    Fallback,
}

impl Member {
    /// The name the improvement trace gives it.
    pub(crate) fn label(&self) -> String {
        match self {
            Member::Trlb(c) => c.name(),
            Member::Fallback => "fallback".to_string(),
        }
    }
}

/// The effort an attempt may spend: local-planner calls and narrow-phase collision tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Effort {
    pub expansions: u64,
    pub checks: u64,
}

impl Effort {
    /// The first round's caps for an instance of `objects` objects.
    fn first(objects: usize) -> Effort {
        Effort {
            expansions: FIRST_EXPANSIONS,
            checks: FIRST_CHECKS + FIRST_CHECKS_PER_OBJECT * objects as u64,
        }
    }

    /// Both caps times `k`.
    pub(crate) fn times(self, k: u64) -> Effort {
        Effort {
            expansions: self.expansions.saturating_mul(k),
            checks: self.checks.saturating_mul(k),
        }
    }

    /// The larger of each cap.
    pub(crate) fn max(self, o: Effort) -> Effort {
        Effort {
            expansions: self.expansions.max(o.expansions),
            checks: self.checks.max(o.checks),
        }
    }
}

/// The members for `facts`, in the order they are tried in each round; `base` carries the
/// effort settings (samples, attempts, state caps) every TRLB member uses, and its objective
/// (`weighted` puts a weighted TBM first). The improvement phase uses them all, and TBM
/// (minimum total buffers) besides when it is not among them.
pub(crate) fn members(facts: &Facts, base: &PlannerConfig) -> Vec<Member> {
    let trlb = |primitive, preprocess| trlb_member(base, primitive, preprocess);
    let bst = trlb(PrimitiveKind::Rbm, false);
    let pp = trlb(PrimitiveKind::Rbm, true);
    let tbm = trlb(PrimitiveKind::Tbm, false);
    // Sparse tables: TBM first, the fastest first plan and the fewest buffers measured there
    // (0.16 ms at 100 discs, 2.5 ms at 1000, density 0.3; docs/RESULTS.md). Denser ones: PP
    // first, its first plans come in a fraction of BST's time (15x at density 0.5, seconds ->
    // milliseconds at 0.6), and the improvement phase recovers its longer plans at once.
    let mut out = if facts.density < SPARSE {
        vec![tbm.clone(), pp, bst]
    } else {
        vec![pp, bst]
    };
    if facts.objects <= search::FALLBACK_MAX_OBJECTS {
        out.push(Member::Fallback);
    }
    if lead(facts).is_some() {
        // TBM leads (its own attempt first, see `lead`), the rounds follow as below.
        out.insert(0, tbm);
    } else if facts.density >= SPARSE && facts.largest_component >= LARGE_COMPONENT {
        out.push(tbm);
    }
    if base.objective == Objective::Weighted {
        // `auto@weighted`: the TBM that buffers a minimum-weight feedback vertex set leads,
        // so the first plan already sends light objects to buffers.
        out.insert(0, weighted_tbm(base));
    }
    out
}

/// The cap of a lead attempt by the portfolio's first member before the rounds, on tables
/// where that member is TBM: density 0.4 or more and a component of [`LARGE_COMPONENT`] or
/// more objects. Measured on discs at density 0.5 (n = 100..10,000, docs/RESULTS.md): TBM's
/// first plans are 5-12 % above the lower bound in 4 ms (n = 100) to 1.1 s (n = 10,000); the
/// rounds' first plans, PP's, 65-78 % above it, and the improvement phase takes seconds to
/// bring them under 15 % (at 10,000 it does not within 10 s).
pub(crate) fn lead(facts: &Facts) -> Option<Effort> {
    let dense = facts.density >= SPARSE && facts.largest_component >= LARGE_COMPONENT;
    dense.then(|| Effort {
        expansions: LEAD_EXPANSIONS,
        checks: FIRST_CHECKS + LEAD_CHECKS_PER_OBJECT * facts.objects as u64,
    })
}

/// The TBM member of the `weighted` objective: its primitive plans buffer a feedback vertex
/// set of least weight (`search::plan` gives the planner the weights under `@weighted`).
fn weighted_tbm(base: &PlannerConfig) -> Member {
    match trlb_member(base, PrimitiveKind::Tbm, false) {
        Member::Trlb(mut c) => {
            c.objective = Objective::Weighted;
            Member::Trlb(c)
        }
        m => m,
    }
}

/// The members the improvement phase re-plans with: the portfolio, TBM (minimum total
/// buffers, unweighted) added.
pub(crate) fn improvers(portfolio: &[Member], base: &PlannerConfig) -> Vec<Member> {
    let mut out = portfolio.to_vec();
    let has_tbm = out
        .iter()
        .any(|m| matches!(m, Member::Trlb(c) if c.primitive == PrimitiveKind::Tbm && c.objective == Objective::Actions));
    if !has_tbm {
        out.push(trlb_member(base, PrimitiveKind::Tbm, false));
    }
    out
}

/// A BST member with `+near+repair` and `base`'s effort settings.
fn trlb_member(base: &PlannerConfig, primitive: PrimitiveKind, preprocess: bool) -> Member {
    let mut c = base.clone();
    c.auto = false;
    c.objective = Objective::Actions;
    c.baseline = None;
    c.primitive = primitive;
    c.search = crate::config::HighLevel::BidirectionalTree;
    c.preprocess = preprocess;
    c.near_sampling = true;
    c.buffer_repair = true;
    c.fallback = false;
    Member::Trlb(c)
}

/// How one attempt of a member ended.
enum Attempt {
    /// A valid plan.
    Plan(Vec<Action>, Summary),
    /// The attempt used its cap: a larger cap may succeed.
    Capped,
    /// The member cannot succeed with more effort (node cap, proven no plan).
    Done(Status),
}

/// The portfolio's state over one run: the run's own budget, the work of every attempt.
pub(crate) struct Auto<'r, 'a> {
    pub run: &'r mut Run<'a>,
    /// The run's budget; each attempt narrows a copy of it.
    base: Budget,
    pub config: &'r PlannerConfig,
    /// Work summed over all attempts (nodes: the most any attempt held).
    total: Work,
    /// The share of the time left the next attempts may take (the lead attempt); `None`: all.
    time_share: Option<f64>,
}

/// Plans with `auto`: a first plan, then improvement (unless the budget asks for the first
/// plan only). `lower_bound` gives a valid lower bound on the actions of any plan; it is
/// asked once there is a plan (it takes its share of the time then, not before the first).
pub(crate) fn plan(
    run: &mut Run,
    config: &PlannerConfig,
    start: &Arrangement,
    goal: &Arrangement,
    facts: &Facts,
    lower_bound: &mut dyn FnMut() -> crate::graph::LowerBound,
) -> Result<Best, Stop> {
    let base = run.budget.clone();
    let mut auto = Auto {
        run,
        base,
        config,
        total: Work::default(),
        time_share: None,
    };
    let portfolio = members(facts, config);
    let result = auto
        .first_plan(&portfolio, lead(facts), start, goal)
        .and_then(|(best, spent)| {
            // The first plan gets the travel pass at once: a plan optimised for the objective
            // early in the trace, and the incumbent the improvement phase has to beat. Buffer
            // visits go first: reordering stretches their lifetimes, leaving fewer to remove.
            let best = removed_visits_first(&auto, config, best);
            let best = travel::for_objective(&auto.run.scene, config.objective, best, &auto.base)?;
            let bound = improve::Bound {
                actions: lower_bound().value,
                weighted: (config.objective == Objective::Weighted)
                    .then(|| weighted_bound(auto.run, &auto.base, start, goal)),
            };
            if auto.base.first_plan || bound.met(auto.run.scene.instance, &best.actions) {
                return Ok(best);
            }
            let improvers = improvers(&portfolio, config);
            let found = best.trace.len();
            let best = improve::improve(&mut auto, &improvers, best, spent, start, goal, &bound);
            // Candidates had the pass before they were accepted; once more on the final plan
            // (a pass cut short by the budget may have more to gain).
            if best.trace.len() == found {
                return Ok(best);
            }
            travel::for_objective(&auto.run.scene, config.objective, best, &auto.base)
        });
    auto.run.budget = auto.base.clone();
    auto.run.work = auto.total;
    result
}

/// Branch-and-bound nodes of the weighted lower bound's feedback vertex set.
const WEIGHTED_BOUND_NODES: u64 = 20_000;

/// A lower bound on the weighted action count of any plan from `start` to `goal`: the weight
/// of the objects off target plus a bound on a minimum-weight feedback vertex set (computed
/// within a share of the run's time, like the action bound).
fn weighted_bound(run: &Run, base: &Budget, start: &Arrangement, goal: &Arrangement) -> f64 {
    let moving = run.scene.moving(start, goal);
    let g = run.scene.dependency_graph(start, goal, &moving);
    let objects = run.scene.instance.objects();
    let weights: Vec<f64> = moving.iter().map(|&o| objects[o].weight).collect();
    let budget = base.share(WEIGHTED_BOUND_SHARE);
    let set = crate::graph::weighted_fvs_with_limit(&g, &weights, &budget, WEIGHTED_BOUND_NODES);
    weights.iter().sum::<f64>() + set.lower_bound
}

/// Share of the remaining time the weighted bound may take.
const WEIGHTED_BOUND_SHARE: f64 = 0.125;

/// For an objective with a travel pass, `best` after buffer-visit removal when that is
/// valid and shorter (recorded in the trace); `best` itself otherwise.
fn removed_visits_first(auto: &Auto, config: &PlannerConfig, mut best: Best) -> Best {
    if !matches!(config.objective, Objective::Travel | Objective::Time) {
        return best;
    }
    let shorter = improve::polished(auto, best.actions.clone());
    if shorter.len() >= best.actions.len() {
        return best;
    }
    if let Checked::Valid(actions, summary) = check_actions(auto.run.scene.instance, shorter, &auto.base) {
        best.trace.push(Improvement {
            time_s: auto.elapsed_s(),
            actions: summary.actions,
            by: "buffer-visit removal".to_string(),
        });
        best.actions = actions;
        best.summary = summary;
    }
    best
}

impl Auto<'_, '_> {
    /// Seconds since the run began.
    pub(crate) fn elapsed_s(&self) -> f64 {
        self.base.elapsed().as_secs_f64()
    }

    /// The run's own limit over the work of all attempts so far (the nodes of finished
    /// attempts are freed: only a live search's nodes count against the node cap).
    pub(crate) fn limit(&self) -> Option<Status> {
        let done = Work {
            nodes: 0,
            ..self.total
        };
        self.base
            .check(&done, self.run.scene.instance.len())
            .map(Status::from)
    }

    /// With a `lead` cap, one attempt of the first member within it (and a share of the time
    /// left); then, or without one, rounds of doubling caps over `portfolio` until a member
    /// finds a plan: the plan and the effort its attempt used.
    fn first_plan(
        &mut self,
        portfolio: &[Member],
        lead: Option<Effort>,
        start: &Arrangement,
        goal: &Arrangement,
    ) -> Result<(Best, Effort), Stop> {
        let mut order: Vec<&Member> = portfolio.iter().collect();
        if let (Some(cap), Some(member)) = (lead, portfolio.first()) {
            let before = (self.total.expansions, self.run.scene.collision_checks());
            self.time_share = Some(LEAD_TIME_SHARE);
            let attempt = self.attempt(member, start, goal, cap);
            self.time_share = None;
            if let Attempt::Plan(actions, summary) = attempt? {
                return Ok(self.found(member, actions, summary, before));
            }
            // It had its large attempt: in the rounds it comes last (at 10,000 objects even
            // its first-round attempt takes most of a second).
            order.rotate_left(1);
        }
        let portfolio = order;
        let mut alive = vec![true; portfolio.len()];
        let mut ended = Status::AttemptsExhausted;
        let mut cap = Effort::first(self.run.scene.instance.len());
        while alive.iter().any(|&a| a) {
            for (k, member) in portfolio.iter().enumerate() {
                if !alive[k] {
                    continue;
                }
                let before = (self.total.expansions, self.run.scene.collision_checks());
                match self.attempt(member, start, goal, cap)? {
                    Attempt::Plan(actions, summary) => {
                        return Ok(self.found(member, actions, summary, before));
                    }
                    Attempt::Capped => {}
                    Attempt::Done(status) => {
                        alive[k] = false;
                        ended = status;
                    }
                }
            }
            cap = cap.times(2);
        }
        Err(Stop::NoPlan(ended))
    }

    /// The first plan, by `member`, and the effort spent since `before` (expansions, checks).
    fn found(
        &self,
        member: &Member,
        actions: Vec<Action>,
        summary: Summary,
        before: (u64, u64),
    ) -> (Best, Effort) {
        let trace = vec![Improvement {
            time_s: self.elapsed_s(),
            actions: summary.actions,
            by: member.label(),
        }];
        let spent = Effort {
            expansions: self.total.expansions - before.0,
            checks: self.run.scene.collision_checks() - before.1,
        };
        (
            Best {
                actions,
                summary,
                trace,
            },
            spent,
        )
    }

    /// One fresh attempt of `member` from `from` to `to` within `cap` (the fallback: its
    /// expansions times `FALLBACK_STATES_PER_EXPANSION` states) and a seed drawn from the
    /// run. Stops the whole run (`Err`) when the run's own budget is spent.
    fn attempt(
        &mut self,
        member: &Member,
        from: &Arrangement,
        to: &Arrangement,
        cap: Effort,
    ) -> Result<Attempt, Stop> {
        let moves = self.search(member, from, to, cap)?;
        let moves = match moves {
            Ok(m) => m,
            Err(Status::ExpansionLimit) => return Ok(Attempt::Capped),
            Err(s) => return Ok(Attempt::Done(s)),
        };
        match check_moves(self.run.scene.instance, moves, &self.base) {
            Checked::Valid(actions, summary) => Ok(Attempt::Plan(actions, summary)),
            Checked::Invalid(v) => Err(Stop::Invalid(v, member.label())),
            Checked::TimedOut => Err(Stop::NoPlan(Status::TimeLimit)),
        }
    }

    /// Runs `member` once from `from` to `to` within `cap`: its moves or its status; `Err`
    /// when the run's own budget is spent.
    pub(crate) fn search(
        &mut self,
        member: &Member,
        from: &Arrangement,
        to: &Arrangement,
        cap: Effort,
    ) -> Result<Result<Vec<Move>, Status>, Stop> {
        if let Some(s) = self.limit() {
            return Err(Stop::NoPlan(s));
        }
        let expansions = match member {
            Member::Trlb(_) => cap.expansions,
            Member::Fallback => cap.expansions.saturating_mul(FALLBACK_STATES_PER_EXPANSION),
        };
        let left = self
            .base
            .max_expansions
            .map_or(u64::MAX, |m| m - self.total.expansions.min(m));
        let within = match self.time_share {
            Some(f) => self.base.share(f),
            None => self.base.clone(),
        };
        self.run.budget = within.with_max_expansions(expansions.min(left));
        let scene = &self.run.scene;
        scene.set_check_cap(Some(scene.collision_checks().saturating_add(cap.checks)));
        self.run.work = Work::default();
        self.run.rng = rng_from_seed(self.run.rng.random());
        let result = match member {
            Member::Trlb(c) => search::plan(self.run, c, from, to),
            Member::Fallback => search::fallback(self.run, from, to),
        };
        self.run.scene.set_check_cap(None);
        self.total.expansions += self.run.work.expansions;
        self.total.iterations += self.run.work.iterations;
        self.total.nodes = self.total.nodes.max(self.run.work.nodes);
        if let Some(s) = self.limit() {
            return Err(Stop::NoPlan(s));
        }
        Ok(result)
    }
}
