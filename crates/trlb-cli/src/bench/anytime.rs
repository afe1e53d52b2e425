//! Anytime curves as hand-written SVG: per cell (class, density, n), one step line per planner
//! of the mean gap to the lower bound, `(actions - LB) / LB`, of the best plan found by time
//! `t` (log scale), over the runs that have a plan by then. A one-plan planner is one step;
//! `auto`'s improvement trace makes the staircase.

use std::collections::BTreeMap;
use std::fmt::Write;

use trlb_io::bench::Record;

use super::plot::{COLOURS, MARGIN_L, MARGIN_T, PANEL_W, esc};

const PANEL_H: f64 = 180.0;
const GAP_X: f64 = 40.0;
const ROW_H: f64 = PANEL_H + 70.0;
const COLS: usize = 3;
/// Points per curve on the log time axis.
const SAMPLES: usize = 48;

/// A panel: (class, density in hundredths, n).
type PanelKey = (String, u32, usize);
/// Per planner, every run's improvement steps `(time_s, gap)`.
type Runs = BTreeMap<String, Vec<Vec<(f64, f64)>>>;

/// The steps of a solved record with a positive lower bound: its trace, or its one plan.
fn steps(r: &Record) -> Option<Vec<(f64, f64)>> {
    let p = &r.stats.plan;
    let lb = p.lower_bound as f64;
    if !r.solved() || lb <= 0.0 {
        return None;
    }
    let gap = |a: usize| (a as f64 - lb) / lb;
    let mut s: Vec<(f64, f64)> = p
        .improvements
        .iter()
        .filter(|i| i.time_s.is_finite())
        .map(|i| (i.time_s.max(1e-6), gap(i.actions)))
        .collect();
    if s.is_empty() {
        s.push((p.time_s.max(1e-6), gap(p.actions?)));
    }
    Some(s)
}

/// Mean over `runs` of the gap of the best plan by `t`, among runs with a plan by then.
fn mean_gap_at(runs: &[Vec<(f64, f64)>], t: f64) -> Option<f64> {
    let got: Vec<f64> = runs
        .iter()
        .filter_map(|s| s.iter().take_while(|&&(ts, _)| ts <= t).last().map(|&(_, g)| g))
        .collect();
    (!got.is_empty()).then(|| got.iter().sum::<f64>() / got.len() as f64)
}

/// The figure for `records` (the last record of each key counts, like the summary).
pub fn svg(records: &[Record]) -> String {
    let mut last: BTreeMap<(String, String, u64), &Record> = BTreeMap::new();
    for r in records {
        last.insert(r.key(), r);
    }
    let mut panels: BTreeMap<PanelKey, Runs> = BTreeMap::new();
    for r in last.into_values() {
        if let Some(s) = steps(r) {
            let key = (r.class.clone(), (r.density * 100.0).round() as u32, r.n);
            panels
                .entry(key)
                .or_default()
                .entry(r.stats.plan.planner.clone())
                .or_default()
                .push(s);
        }
    }
    let mut planners: Vec<String> = panels.values().flat_map(|p| p.keys().cloned()).collect();
    planners.sort();
    planners.dedup();
    let colour = |p: &str| COLOURS[planners.iter().position(|q| q == p).unwrap_or(0) % COLOURS.len()];
    let rows = panels.len().div_ceil(COLS).max(1);
    let width = MARGIN_L + COLS as f64 * (PANEL_W + GAP_X) + 20.0;
    let legend_y = rows as f64 * ROW_H + 10.0;
    let height = legend_y + 22.0 * planners.len() as f64 + 10.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for (k, (key, runs)) in panels.iter().enumerate() {
        let x0 = MARGIN_L + (k % COLS) as f64 * (PANEL_W + GAP_X);
        let y0 = (k / COLS) as f64 * ROW_H + MARGIN_T;
        panel(&mut s, key, runs, x0, y0, &colour);
    }
    for (i, p) in planners.iter().enumerate() {
        let y = legend_y + 22.0 * i as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{MARGIN_L}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="3"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            MARGIN_L + 24.0,
            colour(p),
            MARGIN_L + 30.0,
            y + 4.0,
            esc(p)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn panel(
    s: &mut String,
    key: &PanelKey,
    runs: &Runs,
    x0: f64,
    y0: f64,
    colour: &dyn Fn(&str) -> &'static str,
) {
    let times = runs.values().flatten().flatten().map(|&(t, _)| t);
    let (tmin, tmax) = times.fold((f64::INFINITY, 0.0f64), |(a, b), t| (a.min(t), b.max(t)));
    let (lt0, lt1) = (
        tmin.log10().floor(),
        tmax.log10().ceil().max(tmin.log10().floor() + 1.0),
    );
    let gmax = runs
        .values()
        .flatten()
        .flatten()
        .map(|&(_, g)| g)
        .fold(0.0f64, f64::max);
    let ghi = if gmax > 0.0 { gmax * 1.1 } else { 0.1 };
    let px = |t: f64| x0 + (t.log10() - lt0) / (lt1 - lt0) * PANEL_W;
    let py = |g: f64| y0 + PANEL_H - (g / ghi).clamp(0.0, 1.0) * PANEL_H;
    let _ = writeln!(
        s,
        r##"<rect x="{x0:.1}" y="{y0:.1}" width="{PANEL_W}" height="{PANEL_H}" fill="none" stroke="#333"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{} D={:.2} n={}: gap to LB over time</text>"##,
        x0 + PANEL_W / 2.0,
        y0 - 6.0,
        esc(&key.0),
        f64::from(key.1) / 100.0,
        key.2
    );
    for e in lt0 as i32..=lt1 as i32 {
        let x = px(10f64.powi(e));
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{y0:.1}" x2="{x:.1}" y2="{:.1}" stroke="#eee"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">1e{e} s</text>"##,
            y0 + PANEL_H,
            y0 + PANEL_H + 14.0
        );
    }
    for k in 0..=4 {
        let g = ghi * f64::from(k) / 4.0;
        let y = py(g);
        let _ = writeln!(
            s,
            r##"<line x1="{x0:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{:.0} %</text>"##,
            x0 + PANEL_W,
            x0 - 4.0,
            y + 4.0,
            100.0 * g
        );
    }
    for (planner, rs) in runs {
        let pts: Vec<String> = (0..=SAMPLES)
            .filter_map(|i| {
                let t = 10f64.powf(lt0 + (lt1 - lt0) * i as f64 / SAMPLES as f64);
                mean_gap_at(rs, t).map(|g| format!("{:.1},{:.1}", px(t), py(g)))
            })
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="2"><title>{} ({} runs)</title></polyline>"#,
            pts.join(" "),
            colour(planner),
            esc(planner),
            rs.len()
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mean_gap_follows_the_best_plan_found_by_each_time() {
        let runs = vec![vec![(0.01, 0.5), (0.1, 0.2)], vec![(0.05, 0.1)]];
        assert_eq!(mean_gap_at(&runs, 0.001), None);
        assert_eq!(mean_gap_at(&runs, 0.02), Some(0.5));
        assert!((mean_gap_at(&runs, 0.06).unwrap() - 0.3).abs() < 1e-12);
        assert!((mean_gap_at(&runs, 1.0).unwrap() - 0.15).abs() < 1e-12);
    }
}
