//! Per-cell summaries of a sweep (`trlb bench` and the Python runner print the same table): success rate, median and mean time, actions / n, gap to
//! the lower bound, collision checks.

use std::collections::BTreeMap;

use crate::bench::Record;

/// A cell: shape class, density (rounded to 0.01), object count, planner.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CellKey {
    /// Shape class.
    pub class: String,
    /// Density in hundredths.
    pub density_pct: u32,
    /// Objects.
    pub n: usize,
    /// Planner name.
    pub planner: String,
}

impl CellKey {
    /// The cell of a record.
    pub fn of(r: &Record) -> CellKey {
        CellKey {
            class: r.class.clone(),
            density_pct: (r.density * 100.0).round() as u32,
            n: r.n,
            planner: r.stats.plan.planner.clone(),
        }
    }

    /// Density as a number.
    pub fn density(&self) -> f64 {
        f64::from(self.density_pct) / 100.0
    }
}

/// Statistics of one cell. Times, actions and gaps are over solved runs only (as the paper:
/// unfinished trials are left out of the averages).
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Runs.
    pub runs: usize,
    /// Solved runs.
    pub solved: usize,
    /// Median planning time of solved runs, seconds.
    pub median_time: Option<f64>,
    /// Mean planning time of solved runs, seconds.
    pub mean_time: Option<f64>,
    /// Mean actions / n of solved runs.
    pub actions_per_object: Option<f64>,
    /// Mean relative gap (actions - lower bound) / lower bound of solved runs.
    pub gap: Option<f64>,
    /// Mean collision checks of solved runs.
    pub collision_checks: Option<f64>,
    /// Runs that hit an internal error.
    pub errors: usize,
}

impl Cell {
    /// Success rate in [0, 1].
    pub fn success(&self) -> f64 {
        self.solved as f64 / self.runs.max(1) as f64
    }
}

fn mean(xs: &[f64]) -> Option<f64> {
    (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
}

fn median(xs: &[f64]) -> Option<f64> {
    if xs.is_empty() {
        return None;
    }
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    Some(if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    })
}

/// Groups records into cells (sorted by class, density, n, planner). When a key (instance,
/// planner, seed) occurs more than once, the last record counts.
pub fn summarise(records: &[Record]) -> BTreeMap<CellKey, Cell> {
    let mut last: BTreeMap<(String, String, u64), &Record> = BTreeMap::new();
    for r in records {
        last.insert(r.key(), r);
    }
    let mut groups: BTreeMap<CellKey, Vec<&Record>> = BTreeMap::new();
    for r in last.into_values() {
        groups.entry(CellKey::of(r)).or_default().push(r);
    }
    groups
        .into_iter()
        .map(|(k, rs)| {
            let solved: Vec<&&Record> = rs.iter().filter(|r| r.solved()).collect();
            let times: Vec<f64> = solved.iter().map(|r| r.stats.plan.time_s).collect();
            let apo: Vec<f64> = solved.iter().filter_map(|r| r.actions_per_object()).collect();
            let gaps: Vec<f64> = solved
                .iter()
                .filter(|r| r.stats.plan.lower_bound > 0)
                .filter_map(|r| {
                    r.stats.plan.actions.map(|a| {
                        (a as f64 - r.stats.plan.lower_bound as f64) / r.stats.plan.lower_bound as f64
                    })
                })
                .collect();
            let checks: Vec<f64> = solved
                .iter()
                .map(|r| r.stats.plan.collision_checks as f64)
                .collect();
            let cell = Cell {
                runs: rs.len(),
                solved: solved.len(),
                median_time: median(&times),
                mean_time: mean(&times),
                actions_per_object: mean(&apo),
                gap: mean(&gaps),
                collision_checks: mean(&checks),
                errors: rs
                    .iter()
                    .filter(|r| r.status == crate::bench::RunStatus::Error)
                    .count(),
            };
            (k, cell)
        })
        .collect()
}

/// Seconds with three significant digits (`0.000123`, `0.0456`, `12.3`).
pub fn fmt_time(t: f64) -> String {
    if t >= 100.0 {
        format!("{t:.0}")
    } else if t >= 10.0 {
        format!("{t:.1}")
    } else if t >= 1.0 {
        format!("{t:.2}")
    } else if t > 0.0 {
        let digits = (-t.log10()).floor() as usize + 3;
        format!("{t:.digits$}")
    } else {
        "0".into()
    }
}

/// The summary as a Markdown table (one row per cell).
pub fn table(cells: &BTreeMap<CellKey, Cell>) -> String {
    let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map_or("–".to_string(), f);
    let mut s = String::from(
        "| class | D | n | planner | solved | median s | mean s | actions / n | gap to LB | checks |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (k, c) in cells {
        s.push_str(&format!(
            "| {} | {:.2} | {} | {} | {}/{}{} | {} | {} | {} | {} | {} |\n",
            k.class,
            k.density(),
            k.n,
            k.planner,
            c.solved,
            c.runs,
            if c.errors > 0 {
                format!(" ({} errors)", c.errors)
            } else {
                String::new()
            },
            opt(c.median_time, &fmt_time),
            opt(c.mean_time, &fmt_time),
            opt(c.actions_per_object, &|x| format!("{x:.3}")),
            opt(c.gap, &|x| format!("{:.1} %", 100.0 * x)),
            opt(c.collision_checks, &|x| format!("{x:.0}")),
        ));
    }
    s
}
