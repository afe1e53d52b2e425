//! Hand-written SVG for instances, plan snapshots, grids of steps and animation frames.
//!
//! Everything is computed in pixel coordinates (the workspace's y axis flipped), numbers are
//! written with at most 3 decimals ([`num`]), so the same input gives the same bytes.
//! Elements carry a `class` (`start`, `goal`, `buffer`, `at-goal`, `moving`, `previous`,
//! `dependency`) and `data-id`, so tests and people can find them.

use std::f64::consts::PI;
use std::fmt::Write;

use trlb::{Action, ActionKind, Instance, Pose, Shape};

use crate::digits;
use crate::number::num;
use crate::state::{State, action_label};

/// How ids and captions are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Labels {
    /// SVG `<text>` (for .svg files, read by browsers with fonts).
    Text,
    /// Stroked digit paths (for rasterising without fonts); captions keep only numbers.
    Strokes,
}

/// Text made safe for XML content and attributes: markup characters escaped, and the
/// characters XML 1.0 cannot hold at all (control characters other than tab, newline and
/// carriage return, and U+FFFE/U+FFFF) dropped, so any instance name gives well-formed SVG.
pub(crate) fn xml_escape(s: &str) -> String {
    s.chars()
        .filter(|&c| (c >= ' ' || matches!(c, '\t' | '\n' | '\r')) && !matches!(c, '\u{fffe}' | '\u{ffff}'))
        .collect::<String>()
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Per-object drawing facts, computed once per instance.
pub struct Look {
    /// Fill colour of each object, `#rrggbb`.
    pub fill: Vec<String>,
    /// Darker outline colour of each object.
    pub stroke: Vec<String>,
    /// Label position in the object's own frame (inside the shape).
    pub anchor: Vec<[f64; 2]>,
    /// Median equivalent radius `sqrt(area / pi)` of the objects, in workspace units.
    pub median_radius: f64,
}

impl Look {
    /// Colours by object index (golden-angle hues), label anchors, sizes.
    pub fn new(inst: &Instance) -> Look {
        let n = inst.len();
        let hue = |i: usize| (i as f64 * 137.507_764).rem_euclid(360.0);
        let mut radii: Vec<f64> = inst
            .objects()
            .iter()
            .map(|o| (area(&o.shape) / PI).sqrt())
            .collect();
        radii.sort_by(f64::total_cmp);
        Look {
            fill: (0..n).map(|i| hsl(hue(i), 0.62, 0.58)).collect(),
            stroke: (0..n).map(|i| hsl(hue(i), 0.65, 0.30)).collect(),
            anchor: inst.objects().iter().map(|o| anchor(&o.shape)).collect(),
            median_radius: radii.get(n / 2).copied().unwrap_or(1.0),
        }
    }
}

/// `#rrggbb` of a hue in degrees, saturation and lightness in [0, 1].
fn hsl(h: f64, s: f64, l: f64) -> String {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h / 60.0;
    let x = c * (1.0 - (hp.rem_euclid(2.0) - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    format!("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b))
}

/// Area of a shape in its own frame.
pub(crate) fn area(shape: &Shape) -> f64 {
    match shape {
        Shape::Disc { radius } => PI * radius * radius,
        Shape::Rectangle { length, width } => length * width,
        Shape::Ellipse { length, width } => PI * length * width / 4.0,
        Shape::Polygon { points } => shoelace(points).abs(),
    }
}

fn shoelace(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

/// A point well inside the shape for its label: the origin for the symmetric shapes, and
/// for polygons the inside point farthest from the boundary on a 24 x 24 grid (the area
/// centroid can lie outside a concave polygon, e.g. an L).
pub(crate) fn anchor(shape: &Shape) -> [f64; 2] {
    let Shape::Polygon { points } = shape else {
        return [0.0, 0.0];
    };
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    const N: usize = 24;
    let mut best = (f64::NEG_INFINITY, points[0]);
    for i in 0..N {
        for j in 0..N {
            let q = [
                lo[0] + (hi[0] - lo[0]) * (i as f64 + 0.5) / N as f64,
                lo[1] + (hi[1] - lo[1]) * (j as f64 + 0.5) / N as f64,
            ];
            if inside(points, q) {
                let d = boundary_distance(points, q);
                if d > best.0 {
                    best = (d, q);
                }
            }
        }
    }
    best.1
}

/// Even-odd point-in-polygon test.
fn inside(points: &[[f64; 2]], q: [f64; 2]) -> bool {
    let n = points.len();
    let mut c = false;
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        if (a[1] > q[1]) != (b[1] > q[1]) && q[0] < a[0] + (q[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]) {
            c = !c;
        }
    }
    c
}

fn boundary_distance(points: &[[f64; 2]], q: [f64; 2]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            ((a[0] + t * dx - q[0]).powi(2) + (a[1] + t * dy - q[1]).powi(2)).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Maps workspace coordinates (y up) to pixels (y down).
#[derive(Debug, Clone, Copy)]
struct View {
    /// Pixels per workspace unit.
    scale: f64,
    /// Pixel position of the workspace's corner (0, height).
    ox: f64,
    oy: f64,
    /// Workspace height.
    height: f64,
}

impl View {
    fn pt(&self, x: f64, y: f64) -> (f64, f64) {
        (self.ox + x * self.scale, self.oy + (self.height - y) * self.scale)
    }

    /// Pixel position of local point `p` of an object at `pose`, the shape scaled by `k`
    /// about its local point `about` (used to draw a lifted object slightly larger).
    fn local(&self, pose: Pose, p: [f64; 2], k: f64, about: [f64; 2]) -> (f64, f64) {
        let (s, c) = pose.theta.sin_cos();
        let lx = about[0] + k * (p[0] - about[0]);
        let ly = about[1] + k * (p[1] - about[1]);
        self.pt(pose.x + c * lx - s * ly, pose.y + s * lx + c * ly)
    }
}

/// One board (a workspace and its objects) placed in a document.
struct Board<'a> {
    inst: &'a Instance,
    look: &'a Look,
    view: View,
    labels: Labels,
    /// Pixel size unit: 1 for an 800 px wide board.
    u: f64,
    /// Label height in pixels.
    font: f64,
    /// Board size in pixels.
    width: f64,
    height: f64,
}

/// An object in the air during an animation frame.
pub struct Moving {
    /// Object index.
    pub object: usize,
    /// Its pose now.
    pub pose: Pose,
    /// 0 on the table, 1 fully lifted.
    pub lift: f64,
    /// Where it is going, and whether that is a buffer.
    pub to: Pose,
    /// Kind of the action under way.
    pub kind: ActionKind,
}

/// What is drawn on top of an arrangement.
#[derive(Default)]
struct Overlay<'a> {
    /// The action just executed: (object, pose it left), drawn as a ghost and an arrow.
    previous: Option<(usize, Pose)>,
    /// The object in the air (animation frames).
    moving: Option<Moving>,
    /// Dependency-graph edges by id (instance pictures).
    edges: &'a [(u64, u64)],
}

impl<'a> Board<'a> {
    /// A board `width` pixels wide whose top-left corner is at `(x, y)`.
    fn new(inst: &'a Instance, look: &'a Look, labels: Labels, width: f64, x: f64, y: f64) -> Board<'a> {
        let ws = inst.workspace();
        let u = width / 800.0;
        let margin = (0.025 * width).max(4.0);
        let scale = (width - 2.0 * margin) / ws.width;
        let height = (ws.height * scale + 2.0 * margin).ceil();
        let view = View {
            scale,
            ox: x + margin,
            oy: y + margin,
            height: ws.height,
        };
        let font = (0.75 * look.median_radius * scale).clamp(7.0, (15.0 * u).max(9.0));
        Board {
            inst,
            look,
            view,
            labels,
            u,
            font,
            width,
            height,
        }
    }

    fn stroke_width(&self) -> f64 {
        (1.5 * self.u).max(0.7)
    }

    /// Writes the element for object `i`'s shape at `pose`, with extra attributes `attrs`.
    fn shape(&self, out: &mut String, i: usize, pose: Pose, k: f64, attrs: &str) {
        let o = &self.inst.objects()[i];
        let a = self.look.anchor[i];
        let v = &self.view;
        match &o.shape {
            Shape::Disc { radius } => {
                let (cx, cy) = v.local(pose, [0.0, 0.0], k, a);
                let _ = writeln!(
                    out,
                    r#"<circle cx="{}" cy="{}" r="{}" {attrs}/>"#,
                    num(cx),
                    num(cy),
                    num(k * radius * v.scale)
                );
            }
            Shape::Ellipse { length, width } => {
                let (cx, cy) = v.local(pose, [0.0, 0.0], k, a);
                // Screen y points down, so a counter-clockwise turn is a negative SVG rotation.
                let deg = -pose.theta.to_degrees();
                let _ = writeln!(
                    out,
                    r#"<ellipse cx="{0}" cy="{1}" rx="{2}" ry="{3}" transform="rotate({4} {0} {1})" {attrs}/>"#,
                    num(cx),
                    num(cy),
                    num(k * length / 2.0 * v.scale),
                    num(k * width / 2.0 * v.scale),
                    num(deg)
                );
            }
            Shape::Rectangle { length, width } => {
                let (l, w) = (length / 2.0, width / 2.0);
                self.polygon(out, &[[-l, -w], [l, -w], [l, w], [-l, w]], pose, k, a, attrs);
            }
            Shape::Polygon { points } => self.polygon(out, points, pose, k, a, attrs),
        }
    }

    fn polygon(&self, out: &mut String, points: &[[f64; 2]], pose: Pose, k: f64, a: [f64; 2], attrs: &str) {
        let mut pts = String::new();
        for (j, p) in points.iter().enumerate() {
            let (x, y) = self.view.local(pose, *p, k, a);
            let sep = if j == 0 { "" } else { " " };
            let _ = write!(pts, "{sep}{},{}", num(x), num(y));
        }
        let _ = writeln!(out, r#"<polygon points="{pts}" {attrs}/>"#);
    }

    /// Pixel position of object `i`'s label at `pose`.
    fn label_at(&self, i: usize, pose: Pose) -> (f64, f64) {
        self.view
            .local(pose, self.look.anchor[i], 1.0, self.look.anchor[i])
    }

    /// A label centred at `(x, y)`, `size` pixels high.
    fn label(&self, out: &mut String, text: &str, (x, y): (f64, f64), size: f64, colour: &str, class: &str) {
        match self.labels {
            Labels::Text => {
                let _ = writeln!(
                    out,
                    r##"<text class="{class}" x="{}" y="{}" font-size="{}" font-family="DejaVu Sans, Arial, sans-serif" font-weight="bold" text-anchor="middle" dominant-baseline="central" fill="{colour}" stroke="#ffffff" stroke-width="{}" stroke-opacity="0.85" paint-order="stroke">{}</text>"##,
                    num(x),
                    num(y),
                    num(size),
                    num(size / 4.0),
                    xml_escape(text)
                );
            }
            Labels::Strokes => {
                let h = 0.8 * size;
                let d = digits::path_data(text, x - digits::width(text, h) / 2.0, y - h / 2.0, h);
                let _ = writeln!(
                    out,
                    r##"<path class="{class}" d="{d}" fill="none" stroke="#ffffff" stroke-opacity="0.85" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round"/>"##,
                    num(h * 0.36)
                );
                let _ = writeln!(
                    out,
                    r#"<path class="{class}" d="{d}" fill="none" stroke="{colour}" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round"/>"#,
                    num(h * 0.16)
                );
            }
        }
    }

    /// An arrow from `(ax, ay)` to `(bx, by)`, bent to the left by `bend` of its length and
    /// shortened by `gap` pixels at both ends so it does not cover the labels.
    fn arrow(&self, out: &mut String, a: (f64, f64), b: (f64, f64), bend: f64, gap: f64, class: &str) {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt();
        if len < 2.5 * gap || len == 0.0 {
            return;
        }
        let c = ((a.0 + b.0) / 2.0 + bend * dy, (a.1 + b.1) / 2.0 - bend * dx);
        let toward = |p: (f64, f64)| {
            let (ex, ey) = (c.0 - p.0, c.1 - p.1);
            let l = (ex * ex + ey * ey).sqrt().max(1e-9);
            (p.0 + gap * ex / l, p.1 + gap * ey / l)
        };
        let (a, b) = (toward(a), toward(b));
        let _ = writeln!(
            out,
            r##"<path class="{class}" d="M{} {}Q{} {} {} {}" fill="none" stroke="#222222" stroke-width="{}" stroke-opacity="0.8" marker-end="url(#arrowhead)"/>"##,
            num(a.0),
            num(a.1),
            num(c.0),
            num(c.1),
            num(b.0),
            num(b.1),
            num(self.stroke_width())
        );
    }

    /// Draws the arrangement `state` and the overlay, in layers from the bottom up: the
    /// workspace, goal outlines, the buffer target, resting footprints, the last move,
    /// dependency arrows, the object in flight, and the labels on top.
    fn draw(&self, out: &mut String, state: &State, overlay: &Overlay<'_>) {
        self.draw_workspace(out);
        let dash = format!("{} {}", num(5.0 * self.u.max(0.5)), num(3.5 * self.u.max(0.5)));
        let dots = format!("{} {}", num(0.1), num(3.0 * self.u.max(0.5)));
        self.draw_goals(out, state, &dash);
        if let Some(m) = &overlay.moving
            && m.kind == ActionKind::Buffer
        {
            let attrs = format!(
                r##"class="buffer-target" data-id="{}" fill="none" stroke="#222222" stroke-width="{}" stroke-dasharray="{dots}" stroke-linecap="round""##,
                self.inst.objects()[m.object].id,
                num(self.stroke_width())
            );
            self.shape(out, m.object, m.to, 1.0, &attrs);
        }
        let moving = overlay.moving.as_ref().map(|m| m.object);
        self.draw_resting(out, state, moving, &dots);
        if let Some((i, from)) = overlay.previous {
            self.draw_previous(out, state, i, from);
        }
        for &(a, b) in overlay.edges {
            let (Some(ia), Some(ib)) = (self.inst.index_of(a), self.inst.index_of(b)) else {
                continue;
            };
            let pa = self.label_at(ia, state.poses[ia]);
            let pb = self.label_at(ib, state.poses[ib]);
            self.arrow(out, pa, pb, 0.12, 0.8 * self.font, "dependency");
        }
        if let Some(m) = &overlay.moving {
            self.draw_in_flight(out, m);
        }
        self.draw_labels(out, state, overlay.moving.as_ref());
    }

    /// The workspace's rectangle.
    fn draw_workspace(&self, out: &mut String) {
        let ws = self.inst.workspace();
        let (x0, y0) = self.view.pt(0.0, ws.height);
        let _ = writeln!(
            out,
            r##"<rect class="workspace" x="{}" y="{}" width="{}" height="{}" fill="#fbfbf8" stroke="#444444" stroke-width="{}"/>"##,
            num(x0),
            num(y0),
            num(ws.width * self.view.scale),
            num(ws.height * self.view.scale),
            num(self.stroke_width())
        );
    }

    /// Goal outlines (dashed) of the objects not at their goal, below every footprint.
    fn draw_goals(&self, out: &mut String, state: &State, dash: &str) {
        let sw = self.stroke_width();
        for i in 0..self.inst.len() {
            if !state.at_goal(self.inst, i) {
                let attrs = format!(
                    r#"class="goal" data-id="{}" fill="none" stroke="{}" stroke-width="{}" stroke-dasharray="{dash}""#,
                    self.inst.objects()[i].id,
                    self.look.fill[i],
                    num(sw)
                );
                self.shape(out, i, self.inst.objects()[i].goal, 1.0, &attrs);
            }
        }
    }

    /// Every object at rest (all but `moving`): faint and dotted in a buffer, solid at its
    /// start or goal.
    fn draw_resting(&self, out: &mut String, state: &State, moving: Option<usize>, dots: &str) {
        let sw = self.stroke_width();
        for i in 0..self.inst.len() {
            if Some(i) == moving {
                continue;
            }
            let o = &self.inst.objects()[i];
            let pose = state.poses[i];
            let (class, opacity, extra) = if state.at_buffer[i] {
                (
                    "buffer",
                    "0.25",
                    format!(r#" stroke-dasharray="{dots}" stroke-linecap="round""#),
                )
            } else if state.at_goal(self.inst, i) {
                ("at-goal", "0.85", String::new())
            } else {
                ("start", "0.85", String::new())
            };
            let attrs = format!(
                r#"class="{class}" data-id="{}" fill="{}" fill-opacity="{opacity}" stroke="{}" stroke-width="{}"{extra}"#,
                o.id,
                self.look.fill[i],
                self.look.stroke[i],
                num(sw)
            );
            self.shape(out, i, pose, 1.0, &attrs);
        }
    }

    /// The last move: object `i`'s outline where it came `from` and an arrow to where it is.
    fn draw_previous(&self, out: &mut String, state: &State, i: usize, from: Pose) {
        let attrs = format!(
            r#"class="previous" data-id="{}" fill="none" stroke="{}" stroke-width="{}" stroke-opacity="0.7" stroke-dasharray="{}""#,
            self.inst.objects()[i].id,
            self.look.stroke[i],
            num(self.stroke_width()),
            num(2.0 * self.u.max(0.5))
        );
        self.shape(out, i, from, 1.0, &attrs);
        let a = self.label_at(i, from);
        let b = self.label_at(i, state.poses[i]);
        self.arrow(out, a, b, 0.0, 0.8 * self.font, "last-move");
    }

    /// The object in flight, lifted: enlarged, over a shadow offset by the lift.
    fn draw_in_flight(&self, out: &mut String, m: &Moving) {
        let i = m.object;
        let k = 1.0 + 0.12 * m.lift;
        let off = 5.0 * self.u.max(0.4) * m.lift;
        let _ = writeln!(out, r#"<g transform="translate({} {})">"#, num(off), num(off));
        let attrs = format!(
            r##"class="shadow" fill="#000000" fill-opacity="{}""##,
            num(0.25 * m.lift)
        );
        self.shape(out, i, m.pose, k, &attrs);
        out.push_str("</g>\n");
        let attrs = format!(
            r#"class="moving" data-id="{}" fill="{}" fill-opacity="0.9" stroke="{}" stroke-width="{}""#,
            self.inst.objects()[i].id,
            self.look.fill[i],
            self.look.stroke[i],
            num(self.stroke_width() * k)
        );
        self.shape(out, i, m.pose, k, &attrs);
    }

    /// Labels, above every footprint: goal ids in the object's colour, current ids dark.
    fn draw_labels(&self, out: &mut String, state: &State, moving: Option<&Moving>) {
        let n = self.inst.len();
        for i in 0..n {
            let o = &self.inst.objects()[i];
            if !state.at_goal(self.inst, i) && moving.map(|m| m.object) != Some(i) {
                let (x, y) = self.label_at(i, o.goal);
                self.label(
                    out,
                    &o.id.to_string(),
                    (x, y),
                    0.8 * self.font,
                    &self.look.stroke[i],
                    "goal-label",
                );
            }
        }
        for i in 0..n {
            let o = &self.inst.objects()[i];
            let pose = match moving {
                Some(m) if m.object == i => m.pose,
                _ => state.poses[i],
            };
            let (x, y) = self.label_at(i, pose);
            self.label(out, &o.id.to_string(), (x, y), self.font, "#111111", "label");
        }
    }
}

/// Height of the caption band above a board `width` pixels wide.
fn caption_height(width: f64) -> f64 {
    (0.05 * width).clamp(14.0, 28.0).ceil()
}

/// Writes a caption into the band whose top-left corner is `(x, y)`. With stroked labels
/// only the numbers (`k/n`) are drawn.
fn caption(out: &mut String, labels: Labels, text: &str, numbers: &str, x: f64, y: f64, width: f64) {
    let h = caption_height(width);
    let size = 0.55 * h;
    match labels {
        Labels::Text => {
            let _ = writeln!(
                out,
                r##"<text class="caption" x="{}" y="{}" font-size="{}" font-family="DejaVu Sans, Arial, sans-serif" fill="#222222">{}</text>"##,
                num(x + 0.025 * width),
                num(y + 0.72 * h),
                num(size),
                xml_escape(text)
            );
        }
        Labels::Strokes => {
            let _ = writeln!(
                out,
                r##"<path class="caption" d="{}" fill="none" stroke="#222222" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round"/>"##,
                digits::path_data(numbers, x + 0.025 * width, y + 0.25 * h, size),
                num(size * 0.14)
            );
        }
    }
}

/// Opens a document `width` x `height` pixels with a white background and the arrowhead.
pub(crate) fn open(out: &mut String, width: f64, height: f64, title: &str) {
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}">"#,
        num(width),
        num(height)
    );
    let _ = writeln!(out, "<title>{}</title>", xml_escape(title));
    out.push_str(concat!(
        r##"<defs><marker id="arrowhead" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="5" "##,
        r##"markerHeight="5" orient="auto"><path d="M0 0L10 5L0 10z" fill="#222222"/></marker></defs>"##,
        "\n"
    ));
    let _ = writeln!(
        out,
        r##"<rect class="background" x="0" y="0" width="{}" height="{}" fill="#ffffff"/>"##,
        num(width),
        num(height)
    );
}

fn title(inst: &Instance) -> String {
    inst.name().unwrap_or("trlb instance").to_string()
}

/// The instance: start footprints filled, goal footprints dashed in the same colour, ids,
/// and `edges` (dependency-graph edges by id) as arrows.
pub fn instance_svg(inst: &Instance, edges: &[(u64, u64)], width: u32, labels: Labels) -> String {
    let look = Look::new(inst);
    let board = Board::new(inst, &look, labels, width as f64, 0.0, 0.0);
    let mut out = String::new();
    open(&mut out, board.width, board.height, &title(inst));
    let overlay = Overlay {
        edges,
        ..Overlay::default()
    };
    board.draw(&mut out, &State::start(inst), &overlay);
    out.push_str("</svg>\n");
    out
}

/// Short caption numbers for step `k` of `n`.
fn step_numbers(k: usize, n: usize) -> String {
    format!("{k}/{n}")
}

/// The overlay showing the action that led to step `k` (none at the start).
fn previous_move(inst: &Instance, actions: &[Action], k: usize) -> Option<(usize, Pose)> {
    let a = actions.get(k.checked_sub(1)?)?;
    Some((a.object, State::after(inst, actions, k - 1).poses[a.object]))
}

/// The arrangement after the first `k` actions of the plan, with a caption naming action k.
pub fn snapshot_svg(inst: &Instance, actions: &[Action], k: usize, width: u32, labels: Labels) -> String {
    let look = Look::new(inst);
    let w = width as f64;
    let ch = caption_height(w);
    let board = Board::new(inst, &look, labels, w, 0.0, ch);
    let mut out = String::new();
    open(&mut out, w, board.height + ch, &title(inst));
    let text = action_label(inst, actions, k);
    caption(
        &mut out,
        labels,
        &text,
        &step_numbers(k, actions.len()),
        0.0,
        0.0,
        w,
    );
    let overlay = Overlay {
        previous: previous_move(inst, actions, k),
        ..Overlay::default()
    };
    board.draw(&mut out, &State::after(inst, actions, k), &overlay);
    out.push_str("</svg>\n");
    out
}

/// A grid of the arrangements after each of `steps`, `columns` panels a row, `width` pixels
/// in all.
pub fn grid_svg(
    inst: &Instance,
    actions: &[Action],
    steps: &[usize],
    columns: usize,
    width: u32,
    labels: Labels,
) -> String {
    let look = Look::new(inst);
    let w = width as f64;
    let columns = columns.max(1);
    let rows = steps.len().div_ceil(columns);
    let gap = (0.01 * w).clamp(4.0, 12.0).round();
    let panel = ((w - gap * (columns as f64 + 1.0)) / columns as f64).floor();
    let ch = caption_height(panel);
    let board_h = Board::new(inst, &look, labels, panel, 0.0, 0.0).height;
    let height = gap + rows as f64 * (ch + board_h + gap);
    let mut out = String::new();
    open(&mut out, w, height, &title(inst));
    for (j, &k) in steps.iter().enumerate() {
        let x = gap + (j % columns) as f64 * (panel + gap);
        let y = gap + (j / columns) as f64 * (ch + board_h + gap);
        let text = if k == 0 {
            "start".to_string()
        } else {
            let a = &actions[k - 1];
            format!(
                "{k}/{}: {} to {}",
                actions.len(),
                inst.objects()[a.object].id,
                a.kind.as_str()
            )
        };
        let _ = writeln!(out, r#"<g class="panel" data-step="{k}">"#);
        caption(
            &mut out,
            labels,
            &text,
            &step_numbers(k, actions.len()),
            x,
            y,
            panel,
        );
        let board = Board::new(inst, &look, labels, panel, x, y + ch);
        let overlay = Overlay {
            previous: previous_move(inst, actions, k),
            ..Overlay::default()
        };
        board.draw(&mut out, &State::after(inst, actions, k), &overlay);
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

/// One animation frame: the arrangement `state` after `done` actions, with `moving` in the air.
pub fn frame_svg(
    inst: &Instance,
    look: &Look,
    state: &State,
    done: usize,
    total: usize,
    moving: Option<Moving>,
    width: u32,
) -> String {
    let w = width as f64;
    let ch = caption_height(w);
    let board = Board::new(inst, look, Labels::Strokes, w, 0.0, ch);
    let mut out = String::new();
    open(&mut out, w, board.height + ch, &title(inst));
    caption(
        &mut out,
        Labels::Strokes,
        "",
        &step_numbers(done, total),
        0.0,
        0.0,
        w,
    );
    let overlay = Overlay {
        moving,
        ..Overlay::default()
    };
    board.draw(&mut out, state, &overlay);
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaped_text_holds_no_character_xml_forbids() {
        assert_eq!(
            xml_escape("a\u{1}b\u{1b}[31m\t<&>\"\u{ffff}\u{85}"),
            "ab[31m\t&lt;&amp;&gt;&quot;\u{85}"
        );
    }

    #[test]
    fn colours_are_hex_and_distinct_for_neighbours() {
        assert_eq!(hsl(0.0, 1.0, 0.5), "#ff0000");
        assert_eq!(hsl(120.0, 1.0, 0.5), "#00ff00");
        assert_eq!(hsl(240.0, 1.0, 0.5), "#0000ff");
        let a: Vec<String> = (0..8)
            .map(|i| hsl((i as f64 * 137.507_764) % 360.0, 0.62, 0.58))
            .collect();
        for i in 1..8 {
            assert_ne!(a[i], a[i - 1]);
        }
    }

    #[test]
    fn polygon_anchor_lies_inside_a_concave_l() {
        let l = vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 0.6],
            [0.6, 0.6],
            [0.6, 2.0],
            [0.0, 2.0],
        ];
        let a = anchor(&Shape::Polygon { points: l.clone() });
        assert!(inside(&l, a), "{a:?}");
        assert!(boundary_distance(&l, a) > 0.2, "{a:?}");
        assert!((area(&Shape::Polygon { points: l }) - (2.0 * 0.6 + 0.6 * 1.4)).abs() < 1e-12);
    }

    #[test]
    fn view_flips_y_and_turns_counter_clockwise() {
        let v = View {
            scale: 10.0,
            ox: 0.0,
            oy: 0.0,
            height: 6.0,
        };
        assert_eq!(v.pt(0.0, 6.0), (0.0, 0.0));
        assert_eq!(v.pt(1.0, 0.0), (10.0, 60.0));
        // Local +x turned by 90 degrees points along world +y, which is up on screen.
        let (x, y) = v.local(Pose::new(3.0, 3.0, PI / 2.0), [1.0, 0.0], 1.0, [0.0, 0.0]);
        assert!((x - 30.0).abs() < 1e-9 && (y - 20.0).abs() < 1e-9, "{x} {y}");
    }
}
