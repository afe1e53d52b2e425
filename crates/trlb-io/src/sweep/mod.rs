//! What a `trlb bench` sweep consists of, shared by the CLI and the Python runner: instance
//! sets (folders of TRLB arrangement pairs or heteTORO files, single instance arguments,
//! generator specs), seed lists, the runs (instance x planner x seed), their keys and shards,
//! and the record of a run.

mod sets;

use sets::fnv1a;
pub use sets::{
    BenchInstance, Loaded, SweepError, class_of, expand_spec, instance_files, instance_hash, load_sets,
    parse_counts,
};

pub use crate::limit::{MAX_TIME_LIMIT_S, check_time_limit};

/// Parses `0,1,2` or `A..B` (B excluded) or `A..=B`; a seed listed twice is refused (it
/// would be one run, not two). The messages speak of the list; callers name their argument
/// (`--seeds` on the command line).
pub fn parse_seeds(s: &str) -> Result<Vec<u64>, String> {
    let seeds = parse_seed_list(s)?;
    let mut seen = std::collections::HashSet::new();
    if let Some(d) = seeds.iter().find(|&&x| !seen.insert(x)) {
        return Err(format!("seed {d} is given twice in {s:?}"));
    }
    Ok(seeds)
}

fn parse_seed_list(s: &str) -> Result<Vec<u64>, String> {
    let num = |x: &str| x.trim().parse::<u64>().map_err(|_| format!("bad seed {x:?}"));
    if let Some((a, b)) = s.split_once("..") {
        let a = num(a)?;
        let b = match b.strip_prefix('=') {
            Some(b) => num(b)?.checked_add(1).ok_or("seed range too large")?,
            None => num(b)?,
        };
        if b <= a {
            return Err(format!("empty seed range {s:?}"));
        }
        Ok((a..b).collect())
    } else {
        s.split(',').map(num).collect()
    }
}

/// One share of a sweep: `index` of `count` (1-based, as written `I/N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which share, 1..=count.
    pub index: u64,
    /// How many shares.
    pub count: u64,
}

/// Parses `I/N`; the message speaks of the text, callers name their argument (`--shard`).
impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("expected I/N with 1 <= I <= N (e.g. 2/8), got {s:?}");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = match (i.trim().parse::<u64>(), n.trim().parse::<u64>()) {
            (Ok(i), Ok(n)) => (i, n),
            _ => return Err(bad()),
        };
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// True when the run with this key ([`crate::bench::Record::key`]) belongs to this share.
    /// The share is FNV-1a of the key's fields modulo `count`: a function of the run alone
    /// (not of the other runs, their order or the machine), so shards of one sweep are
    /// disjoint, their union is the sweep, and a resumed shard does the same runs.
    pub fn holds(&self, key: &(String, String, u64)) -> bool {
        shard_of(key, self.count) + 1 == self.index
    }
}

/// The 0-based share of a run key among `count` shares (see [`Shard::holds`]).
pub fn shard_of(key: &(String, String, u64), count: u64) -> u64 {
    let (id, planner, seed) = key;
    // Fields separated by a byte that occurs in none of them.
    let text = format!("{id}\u{0}{planner}\u{0}{seed}");
    fnv1a(text.as_bytes()) % count.max(1)
}

/// One run of a sweep: indices into the sweep's instances and planners, and the seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSpec {
    /// Index into the instances.
    pub instance: usize,
    /// Index into the planners.
    pub planner: usize,
    /// Planner seed.
    pub seed: u64,
}

/// The runs of a sweep still to do, and how many of the others were left out and why.
#[derive(Debug, Default)]
pub struct Runs {
    /// Runs to do, in sweep order (instances, then planners, then seeds).
    pub todo: Vec<RunSpec>,
    /// Distinct runs of the sweep (all shards).
    pub total: usize,
    /// Runs of this shard already recorded.
    pub already: usize,
    /// Runs that repeat an instance given more than once (equal content): done once.
    pub repeated: usize,
    /// Runs that belong to other shards.
    pub elsewhere: usize,
}

/// The runs (instance x planner x seed, each distinct key once) of this `shard` not in
/// `existing`. `planners` are planner names as recorded ([`trlb::PlannerConfig::name`]).
/// Runs are keyed by the instance's content hash; lines written before hashes were recorded
/// are matched by the instance's label, as they were keyed then.
pub fn runs<'a>(
    instances: impl IntoIterator<Item = &'a BenchInstance>,
    planners: &[String],
    seeds: &[u64],
    shard: Option<Shard>,
    existing: &[crate::bench::Record],
) -> Runs {
    use std::collections::HashSet;
    let done: HashSet<(String, String, u64)> = existing.iter().map(|r| r.key()).collect();
    let done_by_label: HashSet<(String, String, u64)> = existing
        .iter()
        .filter(|r| r.instance_hash.is_none())
        .map(|r| {
            (
                r.instance.clone(),
                r.stats.plan.planner.clone(),
                r.stats.plan.seed,
            )
        })
        .collect();
    let mut out = Runs::default();
    let mut seen = HashSet::new();
    for (i, inst) in instances.into_iter().enumerate() {
        for (p, name) in planners.iter().enumerate() {
            let name = &run_name(inst, name);
            for &seed in seeds {
                let key = (inst.hash.clone(), name.clone(), seed);
                let label_key = (inst.label.clone(), name.clone(), seed);
                if !seen.insert(key.clone()) {
                    out.repeated += 1;
                } else if shard.is_some_and(|s| !s.holds(&key)) {
                    out.elsewhere += 1;
                } else if done.contains(&key) || done_by_label.contains(&label_key) {
                    out.already += 1;
                } else {
                    out.todo.push(RunSpec {
                        instance: i,
                        planner: p,
                        seed,
                    });
                }
            }
        }
    }
    out.total = seen.len();
    out
}

/// The name under which `planner` runs on `inst` and is recorded: the name of the
/// configuration `trlb::solve` runs there ([`trlb::PlannerConfig::for_instance`]: `auto` on a
/// table with several arms and a known speed is `auto@makespan`), so a run's key and its
/// record agree; a name that does not parse stays as given.
pub fn run_name(inst: &BenchInstance, planner: &str) -> String {
    match planner.parse::<trlb::PlannerConfig>() {
        Ok(config) => config.for_instance(&inst.instance).name(),
        Err(_) => planner.to_string(),
    }
}

/// The host name of this machine (`/proc/sys/kernel/hostname`, else `$HOSTNAME`), for
/// [`crate::bench::Record::host`]; `None` when neither says.
pub fn host_name() -> Option<String> {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
}

/// How a run ended, for [`record`]: the planner's outcome, or an internal error with the
/// seconds spent before it.
pub enum RunResult<'a> {
    /// `trlb::solve` returned.
    Planned(&'a trlb::Outcome),
    /// `trlb::solve` failed (a planner bug): the message and the time spent.
    Failed {
        /// The error's message.
        error: String,
        /// Wall seconds until the failure.
        time_s: f64,
    },
}

/// The record of one run of `inst` by `planner` with `seed` under a time limit of `limit`:
/// the one place where a run becomes a line, for `trlb bench` and the Python runner.
/// [`SweepError::NotThisRun`] when a planned `result` is of another planner or seed than
/// named ([`run_name`]; a record of one run under the key of another would be skipped on
/// resume).
pub fn record(
    inst: &BenchInstance,
    planner: &str,
    seed: u64,
    limit: std::time::Duration,
    result: RunResult<'_>,
    host: Option<String>,
) -> Result<crate::bench::Record, SweepError> {
    use crate::RunStats;
    use crate::bench::RunStatus;
    let planner = &run_name(inst, planner);
    let (status, stats, error) = match result {
        RunResult::Planned(out) => {
            if out.stats.planner != *planner || out.stats.seed != seed {
                return Err(SweepError::NotThisRun {
                    planner: planner.to_string(),
                    seed,
                    ran_planner: out.stats.planner.clone(),
                    ran_seed: out.stats.seed,
                });
            }
            (RunStatus::Planned(out.status), RunStats::from(out), None)
        }
        RunResult::Failed { error, time_s } => {
            let failed = trlb::Stats {
                planner: planner.to_string(),
                seed,
                time_s,
                peak_rss_bytes: trlb::peak_rss_bytes(),
                ..trlb::Stats::default()
            };
            let mut stats = RunStats::from(&failed);
            stats.plan = stats.plan.without_plan();
            (RunStatus::Error, stats, Some(error))
        }
    };
    let i = &inst.instance;
    Ok(crate::bench::Record {
        instance: inst.label.clone(),
        instance_hash: Some(inst.hash.clone()),
        set: inst.set.clone(),
        n: i.len(),
        density: i.density(),
        class: inst.class.clone(),
        status,
        time_limit_s: limit.as_secs_f64(),
        stats,
        error,
        host,
        first_plan: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition_keys() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "1/0", "3", "a/b", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let shards: Vec<Shard> = (1..=3).map(|i| Shard { index: i, count: 3 }).collect();
        let mut sizes = [0usize; 3];
        for h in 0..50 {
            for seed in 0..4 {
                let key = (format!("{h:016x}"), "RBM-SP-BST".to_string(), seed);
                let owners: Vec<usize> = (0..3).filter(|&s| shards[s].holds(&key)).collect();
                assert_eq!(owners.len(), 1, "{key:?} in exactly one shard");
                sizes[owners[0]] += 1;
            }
        }
        assert!(sizes.iter().all(|&s| s > 40), "shares roughly even: {sizes:?}");
        // A fixed value: the partition must not change between versions or machines.
        assert_eq!(
            shard_of(&("47cbdcc2c65ef68c".into(), "RBM-SP-BST".into(), 0), 1000),
            FIXED
        );
    }

    // FNV-1a of "47cbdcc2c65ef68c\0RBM-SP-BST\00", modulo 1000 (computed independently).
    const FIXED: u64 = 860;

    #[test]
    fn runs_skip_recorded_keys_repeated_instances_and_other_shards() {
        let sets = [
            "discs:n=5:density=0.3".to_string(),
            "discs:n=5:density=0.3".to_string(),
        ];
        let loaded = load_sets(&sets, Some(2), None).unwrap();
        assert_eq!(loaded.instances.len(), 4, "the set twice: its instances twice");
        let planners = ["RBM-SP-BST".to_string(), "RO-SP-OS".to_string()];
        let all = runs(&loaded.instances, &planners, &[0, 1], None, &[]);
        assert_eq!((all.todo.len(), all.total, all.repeated), (8, 8, 8));
        assert!(
            all.todo.iter().all(|r| r.instance < 2),
            "the first of equal instances runs"
        );

        // A recorded run (and an old line keyed by label) is not done again.
        let limit = std::time::Duration::from_secs(5);
        let recorded = |i: usize, p: usize, seed: u64| {
            let out = trlb::solve(
                &loaded.instances[i].instance,
                &planners[p].parse().unwrap(),
                seed,
                &trlb::Budget::with_time_limit_secs(5.0),
            )
            .unwrap();
            record(
                &loaded.instances[i],
                &planners[p],
                seed,
                limit,
                RunResult::Planned(&out),
                None,
            )
            .unwrap()
        };
        let done = recorded(0, 0, 1);
        assert_eq!(done.time_limit_s, 5.0);
        let mut old = recorded(1, 1, 0);
        assert_eq!(
            (old.stats.plan.planner.as_str(), old.stats.plan.seed),
            (planners[1].as_str(), 0)
        );
        old.instance_hash = None;
        let rest = runs(&loaded.instances, &planners, &[0, 1], None, &[done, old]);
        assert_eq!((rest.todo.len(), rest.already), (6, 2));

        let shares: Vec<Runs> = (1..=3)
            .map(|i| {
                runs(
                    &loaded.instances,
                    &planners,
                    &[0, 1],
                    Some(Shard { index: i, count: 3 }),
                    &[],
                )
            })
            .collect();
        assert_eq!(shares.iter().map(|s| s.todo.len()).sum::<usize>(), 8);
        assert!(shares.iter().all(|s| s.todo.len() + s.elsewhere == 8));
    }

    #[test]
    fn a_record_refuses_the_outcome_of_another_run() {
        let loaded = load_sets(&["discs:n=4:density=0.3".to_string()], Some(1), None).unwrap();
        let inst = &loaded.instances[0];
        let out = trlb::solve(
            &inst.instance,
            &"RBM-SP-BST".parse().unwrap(),
            1,
            &trlb::Budget::unlimited(),
        )
        .unwrap();
        let limit = std::time::Duration::from_secs(5);
        let rec = |planner: &str, seed| record(inst, planner, seed, limit, RunResult::Planned(&out), None);
        let r = rec("RBM-SP-BST", 1).unwrap();
        assert_eq!(
            (r.stats.plan.planner.as_str(), r.stats.plan.seed),
            ("RBM-SP-BST", 1)
        );
        for (planner, seed) in [("RO-SP-OS", 1), ("RBM-SP-BST", 0)] {
            let e = rec(planner, seed).unwrap_err().to_string();
            assert!(
                e.contains("is of planner RBM-SP-BST with seed 1")
                    && e.contains(&format!("(planner {planner}, seed {seed})")),
                "{e}"
            );
        }
    }

    #[test]
    fn auto_on_two_arms_is_keyed_and_recorded_as_it_runs() {
        // `auto` on a two-arm table in millimetres runs as `auto@makespan`: the key of the run
        // and its record name that, so the record is accepted and found again on resume.
        let (ws, arms) = trlb::arms::two_sided(1000.0, 0.5).unwrap();
        let spec = format!("discs:n=6:density=0.2:width={}:height={}", ws.width, ws.height);
        let loaded = load_sets(&[spec], Some(1), None).unwrap();
        let mut inst = loaded.instances.into_iter().next().unwrap();
        let mut robot = inst.instance.robot().clone();
        robot.arms = arms;
        let two = (*inst.instance).clone().with_unit(Some(trlb::Unit::MILLIMETRE));
        inst.instance = std::sync::Arc::new(two.with_robot(robot).unwrap());
        assert_eq!(run_name(&inst, "auto"), "auto@makespan");
        assert_eq!(run_name(&inst, "RBM-SP-BST"), "RBM-SP-BST");
        let config: trlb::PlannerConfig = "auto".parse().unwrap();
        let limit = std::time::Duration::from_secs(5);
        let budget = trlb::Budget::with_time_limit(limit).with_first_plan_only();
        let out = trlb::solve(&inst.instance, &config, 0, &budget).unwrap();
        let r = record(&inst, "auto", 0, limit, RunResult::Planned(&out), None).unwrap();
        assert_eq!(r.stats.plan.planner, "auto@makespan");
        let todo = runs([&inst], &["auto".to_string()], &[0], None, &[r]);
        assert_eq!(
            (todo.todo.len(), todo.already),
            (0, 1),
            "the recorded run is found"
        );
    }

    #[test]
    fn seeds_parse() {
        assert_eq!(parse_seeds("0..3"), Ok(vec![0, 1, 2]));
        assert_eq!(parse_seeds("2..=3"), Ok(vec![2, 3]));
        assert_eq!(parse_seeds("5,1"), Ok(vec![5, 1]));
        assert!(parse_seeds("1,1").is_err() && parse_seeds("3..3").is_err());
    }
}
