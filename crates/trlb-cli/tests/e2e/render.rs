//! `trlb render`: SVG snapshots, geometry of every shape kind (rotations included) checked
//! on the rasterised picture, PNG and GIF decoded, errors, and the HTML player driven in a
//! real headless Chromium.
//!
//! Snapshots live in `tests/snapshots/render/*.svg`; `UPDATE_SNAPSHOTS=1 cargo test` rewrites
//! them (review the diff before committing).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use resvg::tiny_skia::Pixmap;
use serde_json::Value;

use crate::common::{demo_path, say, stderr, trlb};

/// A fresh folder for one test.
pub(crate) fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-render-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn fixtures() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots/render"))
}

/// The committed demo plan (fixed, so the pictures do not change with the planner).
pub(crate) fn demo_plan() -> PathBuf {
    fixtures().join("demo-plan.json")
}

fn shapes_instance() -> PathBuf {
    fixtures().join("shapes.json")
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Renders with `args` (the output path is added) and returns the file's bytes.
fn render(dir: &Path, name: &str, args: &[&str]) -> Vec<u8> {
    let out = dir.join(name);
    let mut all: Vec<&str> = vec!["render"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["-o", p(&out)]);
    let o = trlb(&all);
    assert_eq!(o.status.code(), Some(0), "trlb {all:?}: {}", stderr(&o));
    std::fs::read(&out).unwrap()
}

#[test]
fn svg_pictures_match_their_snapshots() {
    let dir = scratch("snapshots");
    let demo = demo_path();
    let plan = demo_plan();
    let shapes = shapes_instance();
    let cases: &[(&str, Vec<&str>)] = &[
        ("demo-instance", vec![p(&demo), "--arrows"]),
        ("shapes-instance", vec![p(&shapes), "--width", "600"]),
        ("demo-step-1", vec![p(&demo), p(&plan), "--step", "1"]),
        ("demo-grid", vec![p(&demo), p(&plan), "--columns", "4"]),
    ];
    let update = std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for (name, args) in cases {
        let got = String::from_utf8(render(&dir, &format!("{name}.svg"), args)).unwrap();
        let file = fixtures().join(format!("{name}.svg"));
        if update {
            std::fs::write(&file, &got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&file).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run with UPDATE_SNAPSHOTS=1 to create it)",
                file.display()
            )
        });
        if got != want {
            let at = got.lines().zip(want.lines()).position(|(a, b)| a != b);
            stale.push(format!(
                "{name}: first differing line {at:?}; got written to {}",
                dir.display()
            ));
        }
    }
    assert!(
        stale.is_empty(),
        "snapshots differ (UPDATE_SNAPSHOTS=1 rewrites them):\n{}",
        stale.join("\n")
    );
}

/// Number of elements of `class` in an SVG document.
fn count_class(svg: &str, class: &str) -> usize {
    svg.matches(&format!("class=\"{class}\"")).count()
}

#[test]
fn instance_picture_has_a_filled_start_and_a_dashed_goal_per_object_and_arrows_per_edge() {
    let dir = scratch("classes");
    let svg = String::from_utf8(render(&dir, "d.svg", &[p(&demo_path()), "--arrows"])).unwrap();
    assert_eq!(count_class(&svg, "start"), 5);
    assert_eq!(count_class(&svg, "goal"), 5);
    assert_eq!(count_class(&svg, "label"), 5);
    for id in 0..5 {
        // Start and goal of one object share its colour: the goal's stroke is the start's fill.
        let start = element(&svg, "start", id);
        let goal = element(&svg, "goal", id);
        let fill = attr(&start, "fill");
        assert!(fill.starts_with('#') && fill.len() == 7, "{start}");
        assert_eq!(attr(&goal, "stroke"), fill, "{goal}");
        assert_eq!(attr(&goal, "fill"), "none");
        assert!(!attr(&goal, "stroke-dasharray").is_empty());
    }
    let inspect = trlb(&["inspect", p(&demo_path()), "--json"]);
    let v: Value = serde_json::from_slice(&inspect.stdout).unwrap();
    let edges = v["edges"].as_array().unwrap().len();
    assert!(edges > 0);
    assert_eq!(count_class(&svg, "dependency"), edges);
    let plain = String::from_utf8(render(&dir, "e.svg", &[p(&demo_path())])).unwrap();
    assert_eq!(count_class(&plain, "dependency"), 0);
}

/// The element of `class` with `data-id="id"`.
fn element(svg: &str, class: &str, id: u64) -> String {
    let key = format!("class=\"{class}\" data-id=\"{id}\"");
    let at = svg.find(&key).unwrap_or_else(|| panic!("no {key}"));
    let start = svg[..at].rfind('<').unwrap();
    let end = at + svg[at..].find('>').unwrap();
    svg[start..=end].to_string()
}

fn attr(element: &str, name: &str) -> String {
    let key = format!(" {name}=\"");
    match element.find(&key) {
        Some(i) => {
            let rest = &element[i + key.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        }
        None => String::new(),
    }
}

/// Pixel mapping of a picture, read from its SVG: the workspace rectangle.
struct Frame {
    x: f64,
    y: f64,
    scale: f64,
    height: f64,
}

impl Frame {
    fn of(svg: &str, ws_width: f64, ws_height: f64) -> Frame {
        let at = svg.find("class=\"workspace\"").unwrap();
        let el = &svg[at..at + svg[at..].find('>').unwrap()];
        let num = |n: &str| attr(&format!(" {el}"), n).parse::<f64>().unwrap();
        let scale = num("width") / ws_width;
        assert!((num("height") / ws_height - scale).abs() < 1e-3);
        Frame {
            x: num("x"),
            y: num("y"),
            scale,
            height: ws_height,
        }
    }

    /// The pixel at workspace point (x, y).
    fn pixel(&self, x: f64, y: f64) -> (u32, u32) {
        (
            (self.x + x * self.scale).round() as u32,
            (self.y + (self.height - y) * self.scale).round() as u32,
        )
    }
}

fn rgb(pixmap: &Pixmap, (x, y): (u32, u32)) -> [u8; 3] {
    let c = pixmap.pixel(x, y).unwrap();
    [c.red(), c.green(), c.blue()]
}

/// The workspace background is #fbfbf8; footprints are saturated colours.
fn is_background(c: [u8; 3]) -> bool {
    c.iter().all(|&v| v >= 0xf0)
}

/// World point of local point `(lx, ly)` of an object at pose `(x, y, t)`.
fn place((x, y, t): Pose3, (lx, ly): Local) -> (f64, f64) {
    (x + t.cos() * lx - t.sin() * ly, y + t.sin() * lx + t.cos() * ly)
}

/// A pose `(x, y, theta)` and a point in the object's own frame.
type Pose3 = (f64, f64, f64);
type Local = (f64, f64);

/// Probes of the shapes fixture: each object's id with a local point of its shape, and its
/// start pose. A point placed with the turn applied clockwise instead must miss.
const SHAPE_PROBES: &[(u64, &str, Pose3, Local)] = &[
    (0, "disc", (1.5, 1.5, 0.0), (0.7, 0.0)),
    (1, "rectangle", (5.0, 2.0, 0.5), (1.7, 0.3)),
    (2, "ellipse", (9.5, 2.0, 1.0), (1.2, 0.0)),
    (
        7,
        "polygon foot",
        (8.0, 4.2, std::f64::consts::FRAC_PI_2),
        (1.6, 0.3),
    ),
    (
        7,
        "polygon leg",
        (8.0, 4.2, std::f64::consts::FRAC_PI_2),
        (0.3, 1.6),
    ),
];

/// The polygon's concave notch, which must stay empty.
const NOTCH: (Pose3, Local) = ((8.0, 4.2, std::f64::consts::FRAC_PI_2), (1.4, 1.4));

#[test]
fn every_shape_kind_is_drawn_where_it_is_turned_to() {
    // Each probe is a local point of one object's shape: inside its start footprint only if
    // the turn is applied correctly (counter-clockwise, y up). The mirrored point (the turn
    // applied clockwise) must be background.
    let dir = scratch("shapes");
    let png = render(&dir, "s.png", &[p(&shapes_instance())]);
    let svg = String::from_utf8(render(&dir, "s.svg", &[p(&shapes_instance())])).unwrap();
    let pixmap = Pixmap::decode_png(&png).unwrap();
    let frame = Frame::of(&svg, 12.0, 8.0);
    for &(_, what, pose, local) in SHAPE_PROBES {
        let inside = place(pose, local);
        let c = rgb(&pixmap, frame.pixel(inside.0, inside.1));
        assert!(
            !is_background(c),
            "{what}: {inside:?} should be covered, got {c:?}"
        );
        if pose.2 != 0.0 {
            let mirrored = place((pose.0, pose.1, -pose.2), local);
            let c = rgb(&pixmap, frame.pixel(mirrored.0, mirrored.1));
            assert!(
                is_background(c),
                "{what}: {mirrored:?} should be empty, got {c:?}"
            );
        }
    }
    // The polygon's concave notch is empty.
    let notch = place(NOTCH.0, NOTCH.1);
    assert!(is_background(rgb(&pixmap, frame.pixel(notch.0, notch.1))));
}

#[test]
fn png_decodes_with_the_requested_size_and_is_deterministic() {
    let dir = scratch("png");
    let (demo, plan) = (demo_path(), demo_plan());
    let args = [p(&demo), p(&plan), "--step", "3", "--width", "640"];
    let png = render(&dir, "a.png", &args);
    let pixmap = Pixmap::decode_png(&png).unwrap();
    assert_eq!(pixmap.width(), 640);
    let svg = String::from_utf8(render(&dir, "a.svg", &args)).unwrap();
    let height: f64 = attr(&svg[..svg.find('>').unwrap()], "height").parse().unwrap();
    assert_eq!(pixmap.height() as f64, height);
    assert_eq!(render(&dir, "b.png", &args), png, "same input, same bytes");
    // A grid of all 7 steps in 4 columns has two rows of panels.
    let grid = Pixmap::decode_png(&render(
        &dir,
        "g.png",
        &[p(&demo_path()), p(&demo_plan()), "--columns", "4"],
    ))
    .unwrap();
    assert_eq!(grid.width(), 1200);
    assert!(
        grid.height() > grid.width() / 4,
        "{}x{}",
        grid.width(),
        grid.height()
    );
}

/// Every frame of a GIF, as RGBA, and the logical screen size.
/// One decoded GIF frame composited over the ones before it: its rectangle's size, its
/// delay, and the whole picture's RGBA pixels.
type GifFrame = (u16, u16, u16, Vec<u8>);

/// Every frame of a GIF, composited (the encoder writes only changed rectangles over the
/// kept previous frame), and the logical screen size.
fn decode_gif(bytes: &[u8]) -> (u16, u16, Vec<GifFrame>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(bytes).unwrap();
    let (w, h) = (dec.width(), dec.height());
    let mut canvas = vec![0u8; w as usize * h as usize * 4];
    let mut frames = Vec::new();
    while let Some(f) = dec.read_next_frame().unwrap() {
        assert!(
            f.left + f.width <= w && f.top + f.height <= h,
            "frame inside the screen"
        );
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let src = (y * f.width as usize + x) * 4;
                if f.buffer[src + 3] == 0 {
                    continue;
                }
                let dst = ((f.top as usize + y) * w as usize + f.left as usize + x) * 4;
                canvas[dst..dst + 4].copy_from_slice(&f.buffer[src..src + 4]);
            }
        }
        frames.push((f.width, f.height, f.delay, canvas.clone()));
    }
    (w, h, frames)
}

#[test]
fn gif_has_one_frame_for_the_start_and_frames_per_action_for_each_action() {
    let dir = scratch("gif");
    let per_action = 4;
    let gif = render(
        &dir,
        "a.gif",
        &[
            p(&demo_path()),
            p(&demo_plan()),
            "--width",
            "320",
            "--frames-per-action",
            "4",
        ],
    );
    let (w, h, frames) = decode_gif(&gif);
    assert_eq!(w, 320);
    assert_eq!(frames.len(), 1 + 6 * per_action);
    assert_eq!((frames[0].0, frames[0].1), (w, h), "the first frame is whole");
    for (fw, fh, delay, _) in &frames[1..] {
        assert!(*fw <= w && *fh <= h);
        assert!(*delay > 0);
    }
    assert!(
        frames[1..].iter().any(|f| (f.0, f.1) != (w, h)),
        "later frames hold only changes"
    );
    // Same layout as the snapshot at the same width: read the pixel mapping from its SVG.
    let svg = String::from_utf8(render(
        &dir,
        "s.svg",
        &[p(&demo_path()), p(&demo_plan()), "--step", "0", "--width", "320"],
    ))
    .unwrap();
    let frame = Frame::of(&svg, 10.0, 6.0);
    let px = |buf: &[u8], (x, y): (u32, u32)| {
        let i = (y as usize * w as usize + x as usize) * 4;
        [buf[i], buf[i + 1], buf[i + 2]]
    };
    // Action 1 lifts disc 0 from (2, 3) to its buffer at (3.403, 5). Halfway through its
    // frames it is over the midpoint of the path, where nothing was at the start.
    let probe = frame.pixel(2.70 + 0.5, 4.0);
    assert!(
        is_background(px(&frames[0].3, probe)),
        "{:?}",
        px(&frames[0].3, probe)
    );
    let mid = &frames[per_action / 2].3;
    assert!(!is_background(px(mid, probe)), "{:?}", px(mid, probe));
    // After its last frame the disc sits in the buffer, drawn transparent (light but tinted).
    let landed = &frames[per_action].3;
    let c = px(landed, frame.pixel(3.403 + 0.5, 5.0));
    assert!(!is_background(c) && c.iter().all(|&v| v > 0x90), "{c:?}");
    // The last frame shows everything at its goal: the polygon's goal is covered.
    let last = &frames.last().unwrap().3;
    let leg = place((7.5, 5.9, std::f64::consts::PI), (0.3, 1.2));
    assert!(!is_background(px(last, frame.pixel(leg.0, leg.1))));
    assert!(is_background(px(&frames[0].3, frame.pixel(leg.0, leg.1))));
}

#[test]
fn bad_render_requests_are_exit_2_with_a_reason() {
    let dir = scratch("errors");
    let out = |n: &str| dir.join(n).to_str().unwrap().to_string();
    let demo = p(&demo_path()).to_string();
    let plan = p(&demo_plan()).to_string();
    let bad_plan = dir.join("bad-plan.json");
    std::fs::write(
        &bad_plan,
        r#"{"format": "trlb-plan/1", "actions": [{"object": 99, "to": [1, 1, 0], "kind": "buffer"}]}"#,
    )
    .unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![demo.clone(), "-o".into(), out("x.jpg")],
            "unknown output extension",
        ),
        (
            vec![
                demo.clone(),
                plan.clone(),
                "--step".into(),
                "7".into(),
                "-o".into(),
                out("x.svg"),
            ],
            "out of range",
        ),
        (
            vec![
                demo.clone(),
                "--step".into(),
                "1".into(),
                "-o".into(),
                out("x.svg"),
            ],
            "needs a PLAN",
        ),
        (vec![demo.clone(), "-o".into(), out("x.gif")], "needs a PLAN"),
        (
            vec![
                demo.clone(),
                plan.clone(),
                "--step".into(),
                "1".into(),
                "-o".into(),
                out("x.gif"),
            ],
            "--step",
        ),
        (
            vec![
                demo.clone(),
                "--width".into(),
                "5".into(),
                "-o".into(),
                out("x.png"),
            ],
            "--width",
        ),
        (
            vec!["no-such-file.json".into(), "-o".into(), out("x.svg")],
            "no-such-file.json",
        ),
        (
            vec![demo.clone(), p(&bad_plan).into(), "-o".into(), out("x.svg")],
            "99",
        ),
    ];
    for (args, reason) in cases {
        let mut all = vec!["render"];
        all.extend(args.iter().map(String::as_str));
        let o = trlb(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(reason),
            "{all:?}: expected {reason:?} in {}",
            stderr(&o)
        );
    }
    assert!(
        std::fs::read_dir(&dir).unwrap().count() == 1,
        "nothing but the bad plan is written"
    );
}

#[test]
fn demo_also_writes_an_html_player_of_its_plan() {
    let dir = scratch("demo");
    let plan = dir.join("demo-plan.json");
    let o = trlb(&["demo", "-o", p(&plan)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = std::fs::read_to_string(dir.join("demo.html")).expect("demo.html beside the plan");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    let n = v["actions"].as_array().unwrap().len();
    assert!(
        html.contains(&format!("Action {n}/{n}: object ")),
        "the player holds the plan"
    );
    let planner = format!(r#""planner":"{}""#, trlb::DEFAULT_PLANNER);
    assert!(html.contains(&planner), "and its stats");
}

// ---- the HTML player in a real browser ----

/// The Chromium binary: `$TRLB_CHROMIUM`, else `chromium` or `chromium-browser` on PATH.
/// When there is none, `test` prints one line saying it is skipped, and returns `None`; under
/// `TRLB_REQUIRE_BROWSER=1` (set by `.ci/run` after installing Chromium) that is a failure.
pub(crate) fn chromium(test: &str) -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("TRLB_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser"] {
            if dir.join(name).is_file() {
                return Some(dir.join(name));
            }
        }
    }
    let why = "no Chromium found (chromium or chromium-browser on PATH, or $TRLB_CHROMIUM); \
               install Debian's package `chromium` to run it";
    assert!(
        std::env::var("TRLB_REQUIRE_BROWSER").map_or(true, |v| v != "1"),
        "{test}: TRLB_REQUIRE_BROWSER=1 but {why}"
    );
    say(&format!("skipped: {test} in a real browser: {why}"));
    None
}

/// Runs headless Chromium on `url` with `extra` flags; returns its standard output.
pub(crate) fn run_chromium(browser: &Path, dir: &Path, url: &str, extra: &[&str]) -> String {
    let profile = dir.join(format!("profile-{}", extra.len()));
    let mut cmd = Command::new(browser);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .args(extra)
    .arg(url)
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("chromium starts");
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("chromium did not finish within 120 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Text content of the element `<tag id="id" ...>` in serialised HTML.
pub(crate) fn element_text(dom: &str, tag: &str, id: &str) -> Option<String> {
    let at = dom.find(&format!("<{tag} id=\"{id}\""))?;
    let open_end = at + dom[at..].find('>')? + 1;
    let close = open_end + dom[open_end..].find(&format!("</{tag}>"))?;
    Some(
        dom[open_end..close]
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&nbsp;", "\u{a0}")
            .replace("&amp;", "&"),
    )
}

/// What the player must show at step `k` of the fixture plan: the label's start and each
/// object's state class (replayed here independently of the page).
fn expected_at(plan: &Value, goals: &[[f64; 3]], starts: &[[f64; 3]], k: usize) -> (String, Vec<String>) {
    let actions = plan["actions"].as_array().unwrap();
    let n = actions.len();
    let label = if k == 0 {
        "Start arrangement".to_string()
    } else {
        let a = &actions[k - 1];
        format!(
            "Action {k}/{n}: object {} to {} at (",
            a["object"],
            a["kind"].as_str().unwrap()
        )
    };
    let mut pose: Vec<[f64; 3]> = starts.to_vec();
    let mut buffer = vec![false; starts.len()];
    for a in &actions[..k] {
        let i = a["object"].as_u64().unwrap() as usize;
        let to = a["to"].as_array().unwrap();
        pose[i] = [
            to[0].as_f64().unwrap(),
            to[1].as_f64().unwrap(),
            to[2].as_f64().unwrap(),
        ];
        buffer[i] = a["kind"] == "buffer";
    }
    let classes = (0..starts.len())
        .map(|i| {
            let at_goal = (0..3).all(|j| (pose[i][j] - goals[i][j]).abs() < 1e-9);
            let c = if buffer[i] {
                "buffer"
            } else if at_goal {
                "at-goal"
            } else {
                "start"
            };
            format!("body {c}")
        })
        .collect();
    (label, classes)
}

#[test]
fn html_player_plays_and_steps_in_headless_chromium() {
    let Some(browser) = chromium("html_player_plays_and_steps_in_headless_chromium") else {
        return;
    };
    let dir = scratch("browser");
    let html_path = dir.join("player.html");
    let html = String::from_utf8(render(&dir, "player.html", &[p(&demo_path()), p(&demo_plan())])).unwrap();
    // Self-contained: the only address in the page is the SVG namespace name.
    assert_eq!(
        html.matches("http").count(),
        html.matches("http://www.w3.org/2000/svg").count()
    );

    let url = format!("file://{}#selftest", html_path.display());
    let dom = run_chromium(
        &browser,
        &dir,
        &url,
        &["--virtual-time-budget=30000", "--dump-dom"],
    );
    let errors = element_text(&dom, "pre", "errors").expect("the page has #errors");
    assert_eq!(errors.trim(), "", "script errors in the player");
    assert!(
        dom.contains("data-selftest=\"done\""),
        "the self-test did not finish:\n{dom}"
    );
    let log: Value = serde_json::from_str(&element_text(&dom, "pre", "test-log").unwrap()).unwrap();
    assert_eq!(log["errors"], Value::Array(vec![]));

    let plan: Value = serde_json::from_str(&std::fs::read_to_string(demo_plan()).unwrap()).unwrap();
    let inst: Value = serde_json::from_str(&std::fs::read_to_string(demo_path()).unwrap()).unwrap();
    let pose = |v: &Value| -> [f64; 3] {
        let a = v.as_array().unwrap();
        [
            a[0].as_f64().unwrap(),
            a[1].as_f64().unwrap(),
            a[2].as_f64().unwrap(),
        ]
    };
    let objects = inst["objects"].as_array().unwrap();
    let starts: Vec<[f64; 3]> = objects.iter().map(|o| pose(&o["start"])).collect();
    let goals: Vec<[f64; 3]> = objects.iter().map(|o| pose(&o["goal"])).collect();
    let n = plan["actions"].as_array().unwrap().len() as u64;
    assert_eq!(log["n"], n);

    let check = |key: &str| -> u64 {
        let s = &log[key];
        let step = s["step"].as_u64().unwrap_or_else(|| panic!("{key}: {s}"));
        assert_eq!(s["slider"], step, "{key}: slider follows the step");
        let (label, classes) = expected_at(&plan, &goals, &starts, step as usize);
        let text = s["text"].as_str().unwrap();
        assert!(
            text.starts_with(&label),
            "{key}: shown {text:?}, expected {label:?}..."
        );
        let shown: Vec<String> = s["classes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap().into())
            .collect();
        assert_eq!(shown, classes, "{key} at step {step}");
        step
    };
    assert_eq!(check("initial"), 0);
    assert_eq!(log["playingAfterClick"], true, "play starts playing");
    let played = check("afterPlay");
    assert!(played >= 2, "playing advanced to {played}");
    assert_eq!(log["afterPlay"]["playing"], false, "the second click pauses");
    assert_eq!(check("afterNext"), played + 1);
    assert_eq!(check("afterBack"), played - 1);
    assert_eq!(check("afterSlider"), n);
    // One arm, no schedule: no Gantt chart and no arm legend (the page as it always was).
    assert_eq!(log["ganttBars"], 0);
    assert_eq!(log["armLegend"], Value::Null);

    // A screenshot of the page: the requested size, and really drawn (many colours).
    let shot = dir.join("shot.png");
    run_chromium(
        &browser,
        &dir,
        &url,
        &[
            "--virtual-time-budget=5000",
            "--window-size=1200,800",
            &format!("--screenshot={}", shot.display()),
        ],
    );
    let pixmap = Pixmap::load_png(&shot).expect("chromium wrote a PNG screenshot");
    assert_eq!((pixmap.width(), pixmap.height()), (1200, 800));
    let mut colours: Vec<u32> = pixmap
        .pixels()
        .iter()
        .map(|c| u32::from_be_bytes([c.red(), c.green(), c.blue(), 0]))
        .collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 50,
        "only {} colours in the screenshot",
        colours.len()
    );
}

#[test]
fn html_player_draws_every_shape_kind_where_it_is_turned_to() {
    // The browser hit-tests the player's own SVG at the probe points (instance alone, no plan).
    let Some(browser) = chromium("html_player_draws_every_shape_kind_where_it_is_turned_to") else {
        return;
    };
    let dir = scratch("browser-shapes");
    render(&dir, "shapes.html", &[p(&shapes_instance())]);
    let mut points = Vec::new();
    let mut want = Vec::new();
    for &(id, _, pose, local) in SHAPE_PROBES {
        points.push(place(pose, local));
        want.push(Value::from(id));
        if pose.2 != 0.0 {
            points.push(place((pose.0, pose.1, -pose.2), local));
            want.push(Value::Null);
        }
    }
    points.push(place(NOTCH.0, NOTCH.1));
    want.push(Value::Null);
    let probe: Vec<String> = points.iter().map(|(x, y)| format!("{x:.4},{y:.4}")).collect();
    let url = format!(
        "file://{}#selftest&probe={}",
        dir.join("shapes.html").display(),
        probe.join(";")
    );
    let dom = run_chromium(
        &browser,
        &dir,
        &url,
        &[
            "--virtual-time-budget=10000",
            "--window-size=1200,900",
            "--dump-dom",
        ],
    );
    assert_eq!(
        element_text(&dom, "pre", "errors").unwrap().trim(),
        "",
        "script errors"
    );
    let log: Value =
        serde_json::from_str(&element_text(&dom, "pre", "test-log").expect("self-test log")).unwrap();
    assert_eq!(log["n"], 0);
    assert_eq!(log["probes"], Value::Array(want), "probes at {probe:?}");
    assert!(
        log["afterSlider"]["text"]
            .as_str()
            .unwrap()
            .starts_with("Start arrangement")
    );
}

/// The player's panel in a real browser: `#headline`, the anytime chart's points and the
/// `execution_time_s` row of the details, from the page's own self-test log and DOM.
fn player_panel(browser: &Path, dir: &Path, instance: &str, plan: &Path, name: &str) -> (Value, String) {
    let inst = dir.join(format!("{name}.json"));
    std::fs::write(&inst, instance).unwrap();
    render(dir, &format!("{name}.html"), &[p(&inst), p(plan)]);
    let url = format!("file://{}#selftest", dir.join(format!("{name}.html")).display());
    let dom = run_chromium(browser, dir, &url, &["--virtual-time-budget=30000", "--dump-dom"]);
    assert_eq!(
        element_text(&dom, "pre", "errors").unwrap().trim(),
        "",
        "script errors"
    );
    let log: Value =
        serde_json::from_str(&element_text(&dom, "pre", "test-log").expect("self-test log")).unwrap();
    let details = element_text(&dom, "table", "stats").expect("the details table");
    (log, details)
}

#[test]
fn html_player_headline_reads_like_a_report_in_headless_chromium() {
    let Some(browser) = chromium("html_player_headline_reads_like_a_report_in_headless_chromium") else {
        return;
    };
    let dir = scratch("browser-headline");
    let plan = dir.join("swap-plan.json");
    std::fs::write(&plan, crate::units::SWAP_PLAN).unwrap();
    // In millimetres: 3077 mm at 500 mm/s + 6 s of picks and places = 12.2 s.
    let (log, details) = player_panel(&browser, &dir, crate::units::SWAP_MM, &plan, "mm");
    assert_eq!(
        log["headline"],
        "3 actions (1 to buffers) · proven optimal · robot ≈ 12 s · travel 3.08 m"
    );
    assert_eq!(log["chartPoints"], 2, "one point per improvement");
    assert!(details.contains("execution_time_s"), "{details}");
    // Without a unit: no seconds the page cannot know, not even the plan file's own figure.
    let plain = crate::units::SWAP_MM.replace(r#""unit": "mm","#, "");
    let (log, details) = player_panel(&browser, &dir, &plain, &plan, "none");
    let headline = log["headline"].as_str().unwrap();
    assert_eq!(
        headline,
        "3 actions (1 to buffers) · proven optimal · robot time unknown (no unit or speed) · travel 3077 units"
    );
    assert!(
        !details.contains("99999"),
        "an unknowable time is shown: {details}"
    );
    assert!(details.contains("not known (no unit or speed)"), "{details}");
}
