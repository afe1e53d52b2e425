//! Per-cell summaries of a sweep (`trlb bench` and the Python runner print the same table): success rate, median and mean time, actions / n, gap to
//! the lower bound, collision checks, end-effector travel and execution time.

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
    /// Median time to the first plan of solved runs (the first entry of the improvement
    /// trace; the planning time when a record has no trace), seconds.
    pub median_first_time: Option<f64>,
    /// Solved runs whose plan is proven optimal (actions = lower bound).
    pub proven_optimal: usize,
    /// Mean end-effector travel of solved runs that recorded it (length units).
    pub travel: Option<f64>,
    /// Mean execution time of solved runs that recorded it, seconds.
    pub execution_time: Option<f64>,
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
            let first: Vec<f64> = solved
                .iter()
                .map(|r| {
                    r.stats
                        .plan
                        .improvements
                        .first()
                        .map_or(r.stats.plan.time_s, |i| i.time_s)
                })
                .collect();
            let travel: Vec<f64> = solved.iter().filter_map(|r| r.stats.plan.travel).collect();
            let exec: Vec<f64> = solved
                .iter()
                .filter_map(|r| r.stats.plan.execution_time_s)
                .collect();
            let cell = Cell {
                travel: mean(&travel),
                execution_time: mean(&exec),
                runs: rs.len(),
                solved: solved.len(),
                median_time: median(&times),
                mean_time: mean(&times),
                actions_per_object: mean(&apo),
                gap: mean(&gaps),
                collision_checks: mean(&checks),
                median_first_time: median(&first),
                proven_optimal: solved.iter().filter(|r| r.stats.plan.proven_optimal).count(),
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

/// Fitted exponents of the median time against n: per (class, density, planner) with solved
/// runs at three or more counts, the least-squares slope of log(median time) on log(n), with
/// the count range. A slope near 1 is linear scaling.
pub fn exponents(cells: &BTreeMap<CellKey, Cell>) -> Vec<(String, u32, String, f64, usize, usize)> {
    exponents_of(cells, |c| c.median_time)
}

/// [`exponents`] of the median time of the first plan (an anytime planner's first answer).
pub fn first_plan_exponents(
    cells: &BTreeMap<CellKey, Cell>,
) -> Vec<(String, u32, String, f64, usize, usize)> {
    exponents_of(cells, |c| c.median_first_time)
}

/// [`exponents`] of the time `time` picks from each cell.
fn exponents_of(
    cells: &BTreeMap<CellKey, Cell>,
    time: impl Fn(&Cell) -> Option<f64>,
) -> Vec<(String, u32, String, f64, usize, usize)> {
    let mut series: BTreeMap<(String, u32, String), Vec<(f64, f64)>> = BTreeMap::new();
    for (k, c) in cells {
        if let Some(t) = time(c).filter(|&t| t > 0.0 && c.solved == c.runs) {
            series
                .entry((k.class.clone(), k.density_pct, k.planner.clone()))
                .or_default()
                .push(((k.n as f64).ln(), t.ln()));
        }
    }
    let mut out = Vec::new();
    for ((class, d, planner), pts) in series {
        if pts.len() < 3 {
            continue;
        }
        let m = pts.len() as f64;
        let (mx, my) = (
            pts.iter().map(|p| p.0).sum::<f64>() / m,
            pts.iter().map(|p| p.1).sum::<f64>() / m,
        );
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let lo = pts
            .iter()
            .map(|p| p.0)
            .fold(f64::INFINITY, f64::min)
            .exp()
            .round() as usize;
        let hi = pts
            .iter()
            .map(|p| p.0)
            .fold(f64::NEG_INFINITY, f64::max)
            .exp()
            .round() as usize;
        out.push((class, d, planner, sxy / sxx, lo, hi));
    }
    out
}

/// The fitted exponents as lines after the table (empty without any series of 3 counts).
pub fn exponent_lines(cells: &BTreeMap<CellKey, Cell>) -> String {
    let mut s = String::new();
    let first: BTreeMap<_, _> = first_plan_exponents(cells)
        .into_iter()
        .map(|(class, d, planner, e, _, _)| ((class, d, planner), e))
        .collect();
    for (class, d, planner, e, lo, hi) in exponents(cells) {
        let first = first
            .get(&(class.clone(), d, planner.clone()))
            .map_or(String::new(), |f| format!(", first plan ~ n^{f:.2}"));
        s.push_str(&format!(
            "scaling: {class} D={:.2} {planner}: median time ~ n^{e:.2}{first} (n = {lo}..{hi}, all runs solved)\n",
            f64::from(d) / 100.0
        ));
    }
    s
}

/// The summary as a Markdown table (one row per cell).
pub fn table(cells: &BTreeMap<CellKey, Cell>) -> String {
    let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map_or("–".to_string(), f);
    let mut s = String::from(
        "| class | D | n | planner | solved | first plan s | median s | mean s | actions / n | gap to LB | proven optimal | checks | travel | execution s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (k, c) in cells {
        s.push_str(&format!(
            "| {} | {:.2} | {} | {} | {}/{}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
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
            opt(c.median_first_time, &fmt_time),
            opt(c.median_time, &fmt_time),
            opt(c.mean_time, &fmt_time),
            opt(c.actions_per_object, &|x| format!("{x:.3}")),
            opt(c.gap, &|x| format!("{:.1} %", 100.0 * x)),
            c.proven_optimal,
            opt(c.collision_checks, &|x| format!("{x:.0}")),
            opt(c.travel, &|x| if x >= 100.0 {
                format!("{x:.0}")
            } else {
                format!("{x:.3}")
            }),
            opt(c.execution_time, &|x| format!("{x:.1}")),
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(time: f64, solved: usize) -> Cell {
        Cell {
            runs: 5,
            solved,
            median_time: Some(time),
            mean_time: Some(time),
            actions_per_object: Some(1.0),
            gap: Some(0.0),
            collision_checks: Some(0.0),
            median_first_time: Some(time),
            proven_optimal: 0,
            travel: None,
            execution_time: None,
            errors: 0,
        }
    }

    fn key(n: usize, planner: &str) -> CellKey {
        CellKey {
            class: "discs".into(),
            density_pct: 30,
            n,
            planner: planner.into(),
        }
    }

    #[test]
    fn the_exponent_is_the_slope_of_log_time_on_log_n() {
        let mut cells = BTreeMap::new();
        for n in [100, 1000, 10000] {
            cells.insert(key(n, "A"), cell(2e-6 * (n as f64).powf(1.5), 5));
            // Two counts only, or an unsolved run: no fit.
            if n != 100 {
                cells.insert(key(n, "B"), cell(1e-3 * n as f64, 5));
            }
            cells.insert(key(n, "C"), cell(1e-3 * n as f64, if n == 1000 { 4 } else { 5 }));
        }
        let fits = exponents(&cells);
        assert_eq!(fits.len(), 1, "{fits:?}");
        let (class, d, planner, e, lo, hi) = &fits[0];
        assert_eq!(
            (class.as_str(), *d, planner.as_str(), *lo, *hi),
            ("discs", 30, "A", 100, 10000)
        );
        assert!((e - 1.5).abs() < 1e-9, "{e}");
        assert!(exponent_lines(&cells).contains("median time ~ n^1.50, first plan ~ n^1.50 (n = 100..10000"));
        // The first plan's own exponent: a first plan at a constant 1 ms.
        for n in [100, 1000, 10000] {
            cells.get_mut(&key(n, "A")).unwrap().median_first_time = Some(1e-3);
        }
        assert!(exponent_lines(&cells).contains("median time ~ n^1.50, first plan ~ n^0.00"));
    }
}
