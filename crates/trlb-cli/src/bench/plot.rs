//! The paper's three-panel plots as hand-written SVG: mean time (log scale), success rate and
//! mean actions / n against n, one polyline per planner; one row of panels per (class,
//! density). The n axis is logarithmic when the counts span a factor of [`LOG_N_SPAN`] or more.

use std::collections::BTreeMap;
use std::fmt::Write;

use super::summary::{Cell, CellKey};

pub(super) const PANEL_W: f64 = 300.0;
const PANEL_H: f64 = 210.0;
pub(super) const MARGIN_L: f64 = 58.0;
pub(super) const MARGIN_T: f64 = 34.0;
const GAP_X: f64 = 40.0;
const ROW_H: f64 = PANEL_H + 78.0;
/// Line colours, one per planner (cycled); shared with the anytime curves.
pub(super) const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

type Series = BTreeMap<String, Vec<(usize, f64)>>;

/// One panel's data: per planner, the (n, value) points.
struct Panel {
    title: &'static str,
    log: bool,
    series: Series,
}

/// Text escaped for SVG.
pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The whole figure.
pub fn svg(cells: &BTreeMap<CellKey, Cell>) -> String {
    let mut rows: BTreeMap<(String, u32), Vec<(&CellKey, &Cell)>> = BTreeMap::new();
    for (k, c) in cells {
        rows.entry((k.class.clone(), k.density_pct))
            .or_default()
            .push((k, c));
    }
    let planners: Vec<String> = {
        let mut p: Vec<String> = cells.keys().map(|k| k.planner.clone()).collect();
        p.sort();
        p.dedup();
        p
    };
    let colour = |p: &str| COLOURS[planners.iter().position(|q| q == p).unwrap_or(0) % COLOURS.len()];
    let width = MARGIN_L + 3.0 * (PANEL_W + GAP_X) + 20.0;
    let legend_h = 22.0 * planners.len().div_ceil(3) as f64 + 10.0;
    let height = rows.len() as f64 * ROW_H + legend_h + 10.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for (row, ((class, dpct), cs)) in rows.iter().enumerate() {
        let panels = row_panels(cs);
        let ns: Vec<usize> = cs.iter().map(|(k, _)| k.n).collect();
        let (nmin, nmax) = (*ns.iter().min().unwrap_or(&0), *ns.iter().max().unwrap_or(&1));
        let y0 = row as f64 * ROW_H + MARGIN_T;
        let _ = writeln!(
            s,
            r#"<text x="{MARGIN_L}" y="{:.1}" font-size="13" font-weight="bold">{} D={:.2}</text>"#,
            y0 - 16.0,
            esc(class),
            f64::from(*dpct) / 100.0
        );
        for (col, p) in panels.iter().enumerate() {
            let x0 = MARGIN_L + col as f64 * (PANEL_W + GAP_X);
            draw_panel(&mut s, p, x0, y0, nmin, nmax, &colour);
        }
    }
    legend(&mut s, &planners, rows.len() as f64 * ROW_H + 10.0, &colour);
    s.push_str("</svg>\n");
    s
}

/// The three panels of one (class, density) row.
fn row_panels(cs: &[(&CellKey, &Cell)]) -> [Panel; 3] {
    let mut panels = [
        Panel {
            title: "time (s, mean of solved)",
            log: true,
            series: Series::new(),
        },
        Panel {
            title: "success rate",
            log: false,
            series: Series::new(),
        },
        Panel {
            title: "actions / n (mean of solved)",
            log: false,
            series: Series::new(),
        },
    ];
    for (k, c) in cs {
        if let Some(t) = c.mean_time {
            panels[0]
                .series
                .entry(k.planner.clone())
                .or_default()
                .push((k.n, t.max(1e-6)));
        }
        panels[1]
            .series
            .entry(k.planner.clone())
            .or_default()
            .push((k.n, c.success()));
        if let Some(a) = c.actions_per_object {
            panels[2]
                .series
                .entry(k.planner.clone())
                .or_default()
                .push((k.n, a));
        }
    }
    panels
}

/// One line of colour and name per planner, three a row, from height `ly`.
fn legend(s: &mut String, planners: &[String], ly: f64, colour: &dyn Fn(&str) -> &'static str) {
    for (i, p) in planners.iter().enumerate() {
        let (x, y) = (MARGIN_L + (i % 3) as f64 * 220.0, ly + 22.0 * (i / 3) as f64);
        let _ = writeln!(
            s,
            r#"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="2.5"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            x + 24.0,
            colour(p),
            x + 30.0,
            y + 4.0,
            esc(p)
        );
    }
}

/// Where a panel's points go: its corner, the n range and the value range.
struct Axes {
    x0: f64,
    y0: f64,
    nmin: usize,
    span_n: f64,
    /// n on a log axis: the counts span at least [`LOG_N_SPAN`] (scaling sweeps), so the
    /// time panel is log-log and a power law is a straight line.
    log_n: bool,
    lo: f64,
    hi: f64,
    log: bool,
}

/// Ratio of the largest to the smallest n from which the n axis is logarithmic.
pub const LOG_N_SPAN: usize = 30;

impl Axes {
    /// The axes of `p` at (`x0`, `y0`), value range rounded out (decades on a log axis).
    fn new(p: &Panel, x0: f64, y0: f64, nmin: usize, nmax: usize) -> Axes {
        let values: Vec<f64> = p.series.values().flatten().map(|&(_, v)| v).collect();
        let (mut lo, mut hi) = if p.title == "success rate" || values.is_empty() {
            (0.0, 1.0)
        } else {
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        };
        if p.log {
            lo = 10f64.powf(lo.max(1e-6).log10().floor());
            hi = 10f64.powf(hi.max(lo * 10.0).log10().ceil());
        } else if p.title != "success rate" {
            lo = lo.min(1.0).floor();
            hi = if hi <= lo {
                lo + 1.0
            } else {
                (hi * 10.0).ceil() / 10.0
            };
        }
        Axes {
            x0,
            y0,
            nmin,
            span_n: (nmax - nmin).max(1) as f64,
            log_n: nmin > 0 && nmax >= LOG_N_SPAN * nmin,
            lo,
            hi,
            log: p.log,
        }
    }

    fn px(&self, n: usize) -> f64 {
        if self.log_n {
            let (a, b) = ((self.nmin as f64).ln(), (self.nmin as f64 + self.span_n).ln());
            return self.x0 + ((n as f64).ln() - a) / (b - a) * PANEL_W;
        }
        self.x0 + (n - self.nmin) as f64 / self.span_n * PANEL_W
    }

    fn py(&self, v: f64) -> f64 {
        let (lo, hi) = (self.lo, self.hi);
        let t = if self.log {
            (v.log10() - lo.log10()) / (hi.log10() - lo.log10())
        } else {
            (v - lo) / (hi - lo)
        };
        self.y0 + PANEL_H - t.clamp(0.0, 1.0) * PANEL_H
    }
}

fn draw_panel(
    s: &mut String,
    p: &Panel,
    x0: f64,
    y0: f64,
    nmin: usize,
    nmax: usize,
    colour: &dyn Fn(&str) -> &'static str,
) {
    let ax = Axes::new(p, x0, y0, nmin, nmax);
    let _ = writeln!(
        s,
        r##"<rect x="{x0:.1}" y="{y0:.1}" width="{PANEL_W}" height="{PANEL_H}" fill="none" stroke="#333"/>"##
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        x0 + PANEL_W / 2.0,
        y0 - 4.0,
        p.title
    );
    y_ticks(s, &ax);
    x_ticks(s, p, &ax);
    for (planner, pts) in &p.series {
        let mut pts = pts.clone();
        pts.sort_by_key(|&(n, _)| n);
        let c = colour(planner);
        let path: Vec<String> = pts
            .iter()
            .map(|&(n, v)| format!("{:.1},{:.1}", ax.px(n), ax.py(v)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="2"/>"#,
            path.join(" ")
        );
        for &(n, v) in &pts {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{c}"><title>{} n={n}: {v:.4}</title></circle>"#,
                ax.px(n),
                ax.py(v),
                esc(planner)
            );
        }
    }
}

/// Grid lines and labels of the value axis: decades on the log axis, five steps otherwise.
fn y_ticks(s: &mut String, ax: &Axes) {
    let (lo, hi, x0) = (ax.lo, ax.hi, ax.x0);
    let ticks: Vec<f64> = if ax.log {
        let (a, b) = (lo.log10().round() as i32, hi.log10().round() as i32);
        (a..=b).map(|e| 10f64.powi(e)).collect()
    } else {
        (0..=5).map(|k| lo + (hi - lo) * k as f64 / 5.0).collect()
    };
    for t in ticks {
        let y = ax.py(t);
        let label = if ax.log {
            format!("1e{}", t.log10().round() as i32)
        } else {
            format!("{t:.2}")
        };
        let _ = writeln!(
            s,
            r##"<line x1="{x0:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{label}</text>"##,
            x0 + PANEL_W,
            x0 - 4.0,
            y + 4.0
        );
    }
}

/// Labels of the n axis (at most about 8) and its title.
fn x_ticks(s: &mut String, p: &Panel, ax: &Axes) {
    let mut ns: Vec<usize> = p.series.values().flatten().map(|&(n, _)| n).collect();
    ns.sort_unstable();
    ns.dedup();
    let step = ns.len().div_ceil(8).max(1);
    for n in ns.iter().step_by(step) {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{n}</text>"#,
            ax.px(*n),
            ax.y0 + PANEL_H + 14.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">n (objects)</text>"#,
        ax.x0 + PANEL_W / 2.0,
        ax.y0 + PANEL_H + 30.0
    );
}
