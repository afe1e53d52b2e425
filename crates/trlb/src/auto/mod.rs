//! `auto` (ours, not the paper's): the anytime default planner.
//!
//! **First plan.** A portfolio of TRLB configurations (and the `+fallback` search on small
//! instances), chosen from cheap facts of the instance ([`Facts`]: its size, density and
//! largest dependency component), runs in rounds of doubling work caps: round `r` gives every member
//! `first_expansions x 2^r` local-planner calls and `(first_checks + first_checks_per_object
//! x n) x 2^r` (every tuning constant is a documented field of [`AutoConfig`]) narrow-phase collision tests, so a member that would search for long
//! cannot starve one that finds a plan at once, and the total effort is at most a small
//! multiple of the fastest member's. Every attempt starts afresh with a seed drawn from the
//! run's generator, so the same instance, seed and expansion budget give the same plan.
//! On dense tables with a large dependency component TBM first gets one attempt of its own
//! with larger caps ([`Portfolio::lead`], [`lead_cap`]): its plans there are far shorter than the rounds' first ones.
//! On such tables of mixed sizes that lead is TBM `+small` ([`Portfolio::with_small_lead`]):
//! it buffers the objects that fit in the gaps, where TBM's set of fewest objects is mostly
//! large ones (the most constrained vertices are the large objects) that find no buffer.
//! On the densest tables and on entangled ones ([`dense_schedule`]: density, or one dependency
//! component holding nearly every object) that attempt is slow and a PP attempt
//! succeeds or not by the luck of its seed: there the rounds give PP several fresh seeds each
//! ([`Portfolio::first_seeds`]), the first of them with seed 0 whatever the run's seed (the
//! seed line, [`Portfolio::seed_line`]: PP alone with its default seed, cut at the round's
//! caps), and the lead's attempt comes right after the first plan, as
//! the first candidate of the improvement phase.
//! With the `travel` or `time` objective the first plan gets the travel pass at once
//! ([`travel::for_objective`]), so the trace holds an optimised plan early.
//!
//! **Improvement** ([`improve`]). Until the plan meets the lower bound (then it is proven
//! optimal), the budget ends, or [`AutoConfig::improvement_patience`] rounds in a row find
//! nothing shorter: buffer-visit removal, re-planning a window of the plan between two of its
//! own arrangements, and whole re-plans by the members with fresh seeds. Every candidate is
//! validated before it replaces the incumbent; the statistics keep the trace of improvements.

mod improve;
mod repair;
#[cfg(test)]
mod tests;

use crate::budget::{Budget, Work};
use crate::config::{AutoConfig, BufferMethod, HighLevel, PlannerConfig, TrlbConfig};
use crate::execution::Objective;
use crate::finish::{Checked, check_actions, check_moves};
use crate::graph::{Digraph, strongly_connected_components};
use crate::model::Arrangement;
use crate::plan::Move;
use crate::plan::{Action, Improvement};
use crate::primitive::PrimitiveKind;
use crate::run::{Best, Run, Status, Stop};
use crate::search;
use crate::travel;
use crate::validate::Summary;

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
    Trlb(TrlbConfig),
    /// The `+fallback` discrete search (instances of at most `FALLBACK_MAX_OBJECTS` objects).
    Fallback,
}

impl Member {
    /// The name the improvement trace gives it.
    pub(crate) fn label(&self) -> String {
        match self {
            Member::Trlb(c) => PlannerConfig::Trlb(c.clone()).name(),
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
    fn first(config: &AutoConfig, objects: usize) -> Effort {
        Effort {
            expansions: config.first_expansions,
            checks: config.first_checks + config.first_checks_per_object * objects as u64,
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

/// The portfolio's members by role.
#[derive(Debug, Clone)]
pub(crate) struct Portfolio {
    /// The member tried first: TBM on sparse tables and on dense ones with a large component,
    /// the weighted TBM under `weighted`; `None` when PP goes first.
    pub lead: Option<Member>,
    /// The lead's own attempt before the rounds ([`lead_cap`]); then it comes last in the
    /// rounds, else first.
    pub lead_cap: Option<Effort>,
    /// The members of the rounds after (or before) the lead, in order.
    pub others: Vec<Member>,
    /// The members of the improvement phase: the lead, the others, and the unweighted TBM
    /// (minimum total buffers) when not among them.
    pub improvers: Vec<Member>,
    /// Attempts, each with a fresh seed, of the rounds' first member per round: 1, or
    /// [`AutoConfig::dense_seeds`] on the densest tables.
    pub first_seeds: usize,
    /// The lead's own attempt comes after the first plan (the densest tables), not before
    /// the rounds.
    pub lead_after_first: bool,
    /// On the densest tables, the seed of the first attempt of the rounds' first member (PP)
    /// in every round ([`AutoConfig::seed_line`]): that member alone with this seed, cut at
    /// each round's caps; `None`: every attempt draws its seed from the run.
    pub seed_line: Option<u64>,
    /// Share of the time left the lead's own attempt may take:
    /// [`AutoConfig::lead_time_share`], or [`AutoConfig::small_lead_time_share`] for the small
    /// lead ([`Portfolio::with_small_lead`]).
    pub lead_time_share: f64,
}

impl Portfolio {
    /// The portfolio for `facts` under `config` (its objective and its members' effort).
    pub(crate) fn new(facts: &Facts, config: &AutoConfig) -> Portfolio {
        let trlb = |primitive, preprocess| Member::Trlb(trlb_member(config, primitive, preprocess));
        let tbm = trlb(PrimitiveKind::Tbm, false);
        let sparse = facts.density < config.sparse_density;
        let lead_cap = lead_cap(facts, config);
        // Sparse tables: TBM first, the fastest first plan and the fewest buffers measured
        // there; denser ones: PP first, its first plans come in a fraction of BST's time, and
        // the improvement phase recovers its longer plans at once (see `AutoConfig`).
        let mut others = vec![trlb(PrimitiveKind::Rbm, true), trlb(PrimitiveKind::Rbm, false)];
        if facts.objects <= search::FALLBACK_MAX_OBJECTS {
            others.push(Member::Fallback);
        }
        let lead = if config.objective == Objective::Weighted {
            // The TBM that buffers a minimum-weight feedback vertex set leads, so the first
            // plan already sends light objects to buffers; the unweighted TBM follows it
            // (sparse) or comes last (dense), never before it.
            if sparse {
                others.insert(0, tbm.clone());
            } else if lead_cap.is_some() {
                others.push(tbm.clone());
            }
            let Member::Trlb(mut w) = tbm.clone() else {
                unreachable!("TBM is a TRLB member")
            };
            w.objective = Objective::Weighted;
            Some(Member::Trlb(w))
        } else {
            (sparse || lead_cap.is_some()).then(|| tbm.clone())
        };
        let mut improvers: Vec<Member> = lead.iter().chain(&others).cloned().collect();
        let has_tbm = improvers
            .iter()
            .any(|m| matches!(m, Member::Trlb(c) if c.primitive == PrimitiveKind::Tbm && c.objective == Objective::Actions));
        if !has_tbm {
            improvers.push(tbm);
        }
        // The weighted lead keeps its place: its first plan is the one the objective wants.
        let densest = dense_schedule(facts, config) && config.objective != Objective::Weighted;
        Portfolio {
            lead,
            lead_cap,
            others,
            improvers,
            first_seeds: if densest { config.dense_seeds.max(1) } else { 1 },
            lead_after_first: densest && lead_cap.is_some(),
            seed_line: config.seed_line.filter(|_| densest),
            lead_time_share: config.lead_time_share,
        }
    }

    /// With a lead attempt of its own on a table whose largest footprint area is at least
    /// [`AutoConfig::small_lead_area_ratio`] times its smallest, TBM `+small` leads (in its
    /// attempt, with [`AutoConfig::small_lead_expansions`] local-planner calls and
    /// [`AutoConfig::small_lead_time_share`] of the time, and last in the rounds), and the
    /// plain TBM stays among the improvers. Under
    /// `weighted` the weighted lead keeps its place.
    pub(crate) fn with_small_lead(mut self, area_ratio: f64, config: &AutoConfig) -> Portfolio {
        let mixed = area_ratio >= config.small_lead_area_ratio;
        if !mixed || self.lead_cap.is_none() || config.objective == Objective::Weighted {
            return self;
        }
        let Some(Member::Trlb(lead)) = &mut self.lead else {
            return self;
        };
        let tbm = Member::Trlb(lead.clone());
        lead.small_buffers = true;
        self.lead_time_share = config.small_lead_time_share;
        self.lead_cap = self.lead_cap.map(|c| Effort {
            expansions: c.expansions.max(config.small_lead_expansions),
            ..c
        });
        self.improvers = self.lead.iter().chain(&self.others).cloned().collect();
        self.improvers.push(tbm);
        self
    }

    /// On a table of several shapes the schedule of the densest tables ([`dense_schedule`]) is
    /// off: it gives PP seeds because PP's plans there come by the luck of a seed, but PP
    /// reduces only components of one shape, so on such tables its attempts are RBM-BST's,
    /// slow at scale. Measured with that schedule against the lead first, density 0.5,
    /// instance seeds 0..1 (rectangles and mixed shapes have components of 0.88-0.95 of the
    /// table, so they were "entangled"): 1.2-4.3 s against 0.12-0.25 s to a first plan at
    /// n = 100, none in 30 s against 0.9-1.9 s at n = 1000 (docs/RESULTS.md "Scaling").
    pub(crate) fn for_shapes(mut self, one_shape: bool) -> Portfolio {
        if !one_shape {
            self.first_seeds = 1;
            self.lead_after_first = false;
        }
        self
    }

    /// The members of the rounds, in order: with a lead attempt of its own (before or after
    /// the first plan) the lead comes last (at 10,000 objects even its first-round attempt
    /// takes most of a second).
    pub(crate) fn rounds(&self) -> Vec<&Member> {
        let lead = self.lead.iter();
        match self.lead_cap {
            Some(_) => self.others.iter().chain(lead).collect(),
            None => lead.chain(&self.others).collect(),
        }
    }
}

/// The cap of the lead's own attempt before the rounds, on tables at least
/// `sparse_density` dense with a dependency component of `large_component` or more objects
/// (see [`AutoConfig::large_component`] for the measurement).
pub(crate) fn lead_cap(facts: &Facts, config: &AutoConfig) -> Option<Effort> {
    let dense = facts.density >= config.sparse_density && facts.largest_component >= config.large_component;
    dense.then(|| Effort {
        expansions: config.lead_expansions,
        checks: config.first_checks + config.lead_checks_per_object * facts.objects as u64,
    })
}

/// Whether the rounds give PP [`AutoConfig::dense_seeds`] seeds each and the lead's attempt
/// follows the first plan: on tables at least [`AutoConfig::dense_density`] dense, and on
/// those where the dependency graph is one entangled whole, a component of at least
/// [`AutoConfig::large_component`] objects holding [`AutoConfig::dense_component_share`] of
/// them on a table at least [`AutoConfig::sparse_density`] dense (uniform rejection placement
/// makes such tables below 0.5, where TBM's lead is as slow as on ours at 0.6).
pub(crate) fn dense_schedule(facts: &Facts, config: &AutoConfig) -> bool {
    let entangled = facts.density >= config.sparse_density
        && facts.largest_component >= config.large_component
        && facts.largest_component as f64 >= config.dense_component_share * facts.objects as f64;
    facts.density >= config.dense_density || entangled
}

/// The largest footprint area of the run's instance over its smallest (1 for one size).
fn area_ratio(run: &Run) -> f64 {
    let inst = run.scene.instance;
    let areas = (0..inst.len()).map(|o| inst.shape_geometry(o).area());
    let (lo, hi) = areas.fold((f64::INFINITY, 0.0f64), |(lo, hi), a| (lo.min(a), hi.max(a)));
    if lo > 0.0 && lo.is_finite() { hi / lo } else { 1.0 }
}

/// Whether every object of the run's instance has the same shape (PP's reduction applies).
fn one_shape(run: &Run) -> bool {
    let objects = run.scene.instance.objects();
    objects.iter().all(|o| o.shape == objects[0].shape)
}

/// A BST member with `+near+repair` (and `+room` with PP) and `config`'s member effort
/// settings.
fn trlb_member(config: &AutoConfig, primitive: PrimitiveKind, preprocess: bool) -> TrlbConfig {
    TrlbConfig {
        near_sampling: true,
        buffer_repair: true,
        pp_room: preprocess,
        effort: config.members,
        ..TrlbConfig::new(
            primitive,
            BufferMethod::Sampling,
            HighLevel::BidirectionalTree,
            preprocess,
        )
    }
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

/// One attempt of the first-plan schedule, as [`Auto::tried`] records it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Tried {
    /// The member's label.
    pub member: String,
    /// The attempt's caps.
    pub cap: Effort,
    /// The attempt's own seed on the seed line ([`Portfolio::seed_line`]); `None`: drawn
    /// from the run.
    pub seed: Option<u64>,
    /// Whether it found the plan.
    pub found: bool,
}

/// The portfolio's state over one run: the run, whose budget's meter counts the work of
/// every attempt.
pub(crate) struct Auto<'r, 'a> {
    pub run: &'r mut Run<'a>,
    /// The run's budget; each attempt runs within a child of it.
    base: Budget,
    pub config: &'r AutoConfig,
    /// The share of the time left the next attempts may take (the lead attempt); `None`: all.
    time_share: Option<f64>,
    /// The next attempt's own seed (the seed line); `None`: drawn from the run.
    seed: Option<u64>,
    /// The first-plan schedule's attempts so far, in order (what the tests of the schedule
    /// read: the seeds are the run's draws, so the same seed and caps give the same list).
    pub tried: Vec<Tried>,
}

/// Plans with `auto`: a first plan, then improvement (unless the budget asks for the first
/// plan only). `lower_bound` gives a valid lower bound on the actions of any plan; it is
/// asked once there is a plan (it takes its share of the time then, not before the first).
pub(crate) fn plan(
    run: &mut Run,
    config: &AutoConfig,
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
        time_share: None,
        seed: None,
        tried: Vec::new(),
    };
    let portfolio = Portfolio::new(facts, config)
        .with_small_lead(area_ratio(auto.run), config)
        .for_shapes(one_shape(auto.run));
    auto.first_plan(&portfolio, start, goal)
        .and_then(|(best, spent)| match auto.base.first_plan {
            true => Ok((best, spent)),
            false => auto
                .lead_after_first(&portfolio, best, start, goal)
                .map(|best| (best, spent)),
        })
        .and_then(|(best, spent)| {
            // The first plan gets the travel pass at once: a plan optimised for the objective
            // early in the trace, and the incumbent the improvement phase has to beat. Buffer
            // visits go first: reordering stretches their lifetimes, leaving fewer to remove.
            let best = removed_visits_first(&auto, config, best);
            let best = travel::for_objective(auto.run.scene, config.objective, best, &auto.base)?;
            // The action bound is asked under every objective: it is the run's certificate.
            let actions = lower_bound().value;
            let bound = match config.objective {
                Objective::Actions => improve::Bound::Actions(actions),
                Objective::Weighted => {
                    improve::Bound::Weighted(weighted_bound(auto.run, &auto.base, config, start, goal))
                }
                Objective::Travel | Objective::Time | Objective::Makespan => improve::Bound::Unknown,
            };
            if auto.base.first_plan || bound.met(auto.run.scene.instance, &best.actions) {
                return Ok(best);
            }
            let found = best.trace.len();
            let best = improve::improve(&mut auto, &portfolio.improvers, best, spent, start, goal, &bound)?;
            // Candidates had the pass before they were accepted; once more on the final plan
            // (a pass cut short by the budget may have more to gain).
            if best.trace.len() == found {
                return Ok(best);
            }
            travel::for_objective(auto.run.scene, config.objective, best, &auto.base)
        })
}

/// A lower bound on the weighted action count of any plan from `start` to `goal`: the weight
/// of the objects off target plus a bound on a minimum-weight feedback vertex set (computed
/// within a share of the run's time, like the action bound).
fn weighted_bound(
    run: &Run,
    base: &Budget,
    config: &AutoConfig,
    start: &Arrangement,
    goal: &Arrangement,
) -> f64 {
    let moving = run.scene.moving(start, goal);
    let g = run.scene.dependency_graph(start, goal, &moving);
    let objects = run.scene.instance.objects();
    let weights: Vec<f64> = moving.iter().map(|&o| objects[o].weight).collect();
    let budget = base.share(crate::graph::BOUND_TIME_SHARE);
    let set = crate::graph::weighted_fvs_with_limit(&g, &weights, &budget, config.weighted_bound_nodes);
    weights.iter().sum::<f64>() + set.lower_bound
}

/// For an objective with a travel pass, `best` after buffer-visit removal when that is
/// valid and shorter (recorded in the trace); `best` itself otherwise.
fn removed_visits_first(auto: &Auto, config: &AutoConfig, mut best: Best) -> Best {
    if !matches!(
        config.objective,
        Objective::Travel | Objective::Time | Objective::Makespan
    ) {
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
    /// attempts are freed: [`Auto::search`] sets the count of nodes held back to 0).
    pub(crate) fn limit(&self) -> Option<Status> {
        self.base.check(self.run.scene.instance.len()).map(Status::from)
    }

    /// With a lead cap, one attempt of the lead within it (and a share of the time left);
    /// then, or without one, rounds of doubling caps over the portfolio's rounds until a
    /// member finds a plan: the plan and the effort its attempt used.
    fn first_plan(
        &mut self,
        portfolio: &Portfolio,
        start: &Arrangement,
        goal: &Arrangement,
    ) -> Result<(Best, Effort), Stop> {
        if let (Some(cap), Some(member), false) =
            (portfolio.lead_cap, &portfolio.lead, portfolio.lead_after_first)
        {
            let before = self.base.spent();
            let share = portfolio.lead_time_share;
            if let Attempt::Plan(actions, summary) = self.lead_attempt(member, start, goal, cap, share)? {
                return Ok(self.found(member, actions, summary, before));
            }
        }
        let rounds = portfolio.rounds();
        let mut alive = vec![true; rounds.len()];
        let mut ended = Status::AttemptsExhausted;
        let mut cap = Effort::first(self.config, self.run.scene.instance.len());
        while alive.iter().any(|&a| a) {
            for (k, member) in rounds.iter().enumerate() {
                // The first member's attempts of a round each draw a fresh seed; on the
                // densest tables the first of them is the seed line's.
                let seeds = if k == 0 { portfolio.first_seeds } else { 1 };
                for i in 0..seeds {
                    if !alive[k] {
                        break;
                    }
                    let before = self.base.spent();
                    self.seed = portfolio.seed_line.filter(|_| k == 0 && i == 0);
                    let cap = match self.seed {
                        Some(_) => cap.times(self.config.seed_line_factor.max(1)),
                        None => cap,
                    };
                    let attempt = self.attempt(member, start, goal, cap);
                    self.seed = None;
                    match attempt? {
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
            }
            cap = cap.times(2);
        }
        Err(Stop::NoPlan(ended))
    }

    /// The lead's own attempt within `cap` and a `share` of the time left.
    fn lead_attempt(
        &mut self,
        member: &Member,
        start: &Arrangement,
        goal: &Arrangement,
        cap: Effort,
        share: f64,
    ) -> Result<Attempt, Stop> {
        self.time_share = Some(share);
        let attempt = self.attempt(member, start, goal, cap);
        self.time_share = None;
        attempt
    }

    /// Where the lead's attempt comes after the first plan ([`Portfolio::lead_after_first`]):
    /// `best`, or the lead's plan when the improvement phase would accept it (shorter for the
    /// objective, validated; recorded in the trace). A time limit that ends the attempt
    /// keeps `best`.
    fn lead_after_first(
        &mut self,
        portfolio: &Portfolio,
        best: Best,
        start: &Arrangement,
        goal: &Arrangement,
    ) -> Result<Best, Stop> {
        let (Some(cap), Some(member), true) =
            (portfolio.lead_cap, &portfolio.lead, portfolio.lead_after_first)
        else {
            return Ok(best);
        };
        let actions = match self.lead_attempt(member, start, goal, cap, portfolio.lead_time_share) {
            Ok(Attempt::Plan(actions, _)) => actions,
            // A plan the validator rejects is our bug: reported, never dropped.
            Err(e @ Stop::Invalid(..)) => return Err(e),
            Ok(_) | Err(Stop::NoPlan(_)) => return Ok(best),
        };
        let Some((actions, summary)) = improve::accept(self, actions, &best.actions, &member.label())? else {
            return Ok(best);
        };
        let mut trace = best.trace;
        trace.push(Improvement {
            time_s: self.elapsed_s(),
            actions: summary.actions,
            by: member.label(),
        });
        // A claim is about the plan it was made for: a shorter plan carries none yet.
        Ok(Best {
            actions,
            summary,
            trace,
            claim: None,
        })
    }

    /// The first plan, by `member`, and the effort spent since `before` (expansions, checks).
    fn found(&self, member: &Member, actions: Vec<Action>, summary: Summary, before: Work) -> (Best, Effort) {
        let trace = vec![Improvement {
            time_s: self.elapsed_s(),
            actions: summary.actions,
            by: member.label(),
        }];
        let since = self.base.spent().since(&before);
        let spent = Effort {
            expansions: since.expansions,
            checks: since.checks,
        };
        (
            Best {
                actions,
                summary,
                trace,
                claim: None,
            },
            spent,
        )
    }

    /// One fresh attempt of `member` from `from` to `to` within `cap` (the fallback: its
    /// expansions times `fallback_states_per_expansion` states) and a seed drawn from the
    /// run. Stops the whole run (`Err`) when the run's own budget is spent.
    fn attempt(
        &mut self,
        member: &Member,
        from: &Arrangement,
        to: &Arrangement,
        cap: Effort,
    ) -> Result<Attempt, Stop> {
        let moves = self.search(member, from, to, cap);
        let found = matches!(moves, Ok(Ok(_)));
        self.tried.push(Tried {
            member: member.label(),
            cap,
            seed: self.seed,
            found,
        });
        let moves = match moves? {
            Ok(m) => m,
            Err(Status::ExpansionLimit | Status::CheckLimit | Status::StateLimit) => {
                return Ok(Attempt::Capped);
            }
            Err(s) => return Ok(Attempt::Done(s)),
        };
        match check_moves(self.run.scene.instance, moves, &self.base) {
            Checked::Valid(actions, summary) => Ok(Attempt::Plan(actions, summary)),
            Checked::Invalid(v) => Err(Stop::Invalid(v, member.label())),
            Checked::TimedOut => Err(Stop::NoPlan(self.base.expiry().into())),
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
            Member::Fallback => cap
                .expansions
                .saturating_mul(self.config.fallback_states_per_expansion),
        };
        let within = match self.time_share {
            Some(f) => self.base.share(f),
            None => self.base.clone(),
        };
        // A fresh run for the attempt: a child budget (its caps counted from now, within
        // what is left of the run's) on the same meter, a seed drawn from the run. The
        // searches inside its local-planner calls (RBM's, PP's unlabeled one) get states in
        // proportion to its calls, so one call cannot spend what the attempt was not given.
        let budget = within
            .child()
            .with_max_expansions(expansions)
            .with_max_checks(cap.checks)
            .with_max_states(cap.expansions.saturating_mul(self.config.states_per_expansion));
        // On the seed line the attempt has its own seed and leaves the run's draws alone.
        let mut attempt = match self.seed {
            Some(seed) => self.run.attempt_with_seed(budget, seed),
            None => self.run.attempt(budget),
        };
        let result = match member {
            Member::Trlb(c) => search::plan(&mut attempt, c, from, to),
            Member::Fallback => search::fallback(&mut attempt, from, to),
        };
        // The attempt's trees are gone.
        attempt.set_nodes(0);
        match self.seed {
            Some(_) => self.run.absorb_work(attempt),
            None => self.run.absorb(attempt),
        }
        if let Some(s) = self.limit() {
            return Err(Stop::NoPlan(s));
        }
        Ok(result)
    }
}
