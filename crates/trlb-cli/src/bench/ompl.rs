//! OMPL's benchmark log format (read by `ompl_benchmark_statistics.py`, hence Planner Arena):
//! one experiment, i.e. one log file, per (class, density, n), one planner block per planner.

use std::collections::BTreeMap;
use std::fmt::Write;

use super::record::Record;
use super::summary::CellKey;

/// Run properties written for every run, with their OMPL types.
const PROPERTIES: [&str; 10] = [
    "time REAL",
    "memory REAL",
    "solved BOOLEAN",
    "solution length INTEGER",
    "actions per object REAL",
    "buffers INTEGER",
    "lower bound INTEGER",
    "collision checks INTEGER",
    "graph states INTEGER",
    "seed INTEGER",
];

/// `(file name, contents)` of every log, given the records and the start time (seconds since
/// the Unix epoch).
pub fn logs(records: &[Record], started_unix: u64, total_s: f64) -> Vec<(String, String)> {
    let mut groups: BTreeMap<(String, u32, usize), BTreeMap<String, Vec<&Record>>> = BTreeMap::new();
    for r in records {
        let k = CellKey::of(r);
        groups
            .entry((k.class, k.density_pct, k.n))
            .or_default()
            .entry(r.stats.plan.planner.clone())
            .or_default()
            .push(r);
    }
    groups
        .into_iter()
        .map(|((class, dpct, n), planners)| {
            let name = format!("trlb_{class}_D{:.2}_n{n}", f64::from(dpct) / 100.0);
            let limit = planners
                .values()
                .flatten()
                .map(|r| r.time_limit_s)
                .filter(|t| t.is_finite())
                .fold(0.0, f64::max);
            let mut s = String::new();
            let _ = writeln!(s, "trlb version {}", env!("CARGO_PKG_VERSION"));
            let _ = writeln!(s, "Experiment {name}");
            let _ = writeln!(s, "Running on {}", hostname());
            let _ = writeln!(s, "Starting at {}", utc_date(started_unix));
            let _ = writeln!(
                s,
                "<<<|\nTabletop rearrangement, {class} at density {:.2}, {n} objects\n|>>>",
                f64::from(dpct) / 100.0
            );
            let _ = writeln!(s, "<<<|\n|>>>");
            let _ = writeln!(s, "0 is the random seed");
            let _ = writeln!(s, "{limit} seconds per run");
            let _ = writeln!(s, "0 MB per run");
            let _ = writeln!(s, "{total_s:.3} seconds spent to collect the data");
            let _ = writeln!(s, "0 enum types");
            let _ = writeln!(s, "{} planners", planners.len());
            for (planner, runs) in &planners {
                let _ = writeln!(s, "{planner}");
                let _ = writeln!(s, "0 common properties");
                let _ = writeln!(s, "{} properties for each run", PROPERTIES.len());
                for p in PROPERTIES {
                    let _ = writeln!(s, "{p}");
                }
                let _ = writeln!(s, "{} runs", runs.len());
                for r in runs {
                    let opt = |x: Option<usize>| x.map_or(String::new(), |v| v.to_string());
                    let _ = writeln!(
                        s,
                        "{}; {}; {}; {}; {}; {}; {}; {}; {}; {}; ",
                        r.stats.plan.time_s,
                        // OMPL's memory property is in MB (the process's peak, see Record).
                        r.stats.peak_rss_bytes.map_or(String::new(), |b| format!(
                            "{:.1}",
                            b as f64 / f64::from(1u32 << 20)
                        )),
                        u8::from(r.solved()),
                        opt(r.stats.plan.actions),
                        r.actions_per_object().map_or(String::new(), |v| v.to_string()),
                        opt(r.stats.plan.buffers),
                        r.stats.plan.lower_bound,
                        r.stats.plan.collision_checks,
                        r.stats.plan.tree_nodes,
                        r.stats.plan.seed
                    );
                }
                let _ = writeln!(s, ".");
            }
            (format!("{name}.log"), s)
        })
        .collect()
}

fn hostname() -> String {
    std::fs::read_to_string("/etc/hostname")
        .ok()
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty() && !h.contains(char::is_whitespace))
        .unwrap_or_else(|| "localhost".into())
}

/// `YYYY-MM-DDTHH:MM:SS` (UTC) of a Unix time (the civil-from-days algorithm).
pub fn utc_date(t: u64) -> String {
    let days = (t / 86_400) as i64;
    let secs = t % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}
