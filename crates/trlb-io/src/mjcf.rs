//! The MuJoCo scene of an instance (MJCF, see `docs/formats.md`, "MuJoCo scene"): the table,
//! every object as a free body at its start, its goal as a translucent shadow, and a
//! mocap-driven gripper with one weld per object, inactive until a grasp.
//!
//! Shapes: a disc is a cylinder, a rectangle a box, an ellipse an extruded
//! [`ELLIPSE_SIDES`]-gon inscribed in it (its outline within `1 - cos(pi / 48)`, 0.21 %, of
//! the semi-axis inside the ellipse), a convex polygon an extruded mesh, a concave polygon
//! one extruded mesh per part of the library's exact convex partition (several geoms of one
//! body: MuJoCo collides convex hulls, so a concave mesh would fill its notches).
//!
//! Friction: 0.8 between an object and the table (the table's geom has priority, so its
//! friction is the contact's), 0.1 between two objects: trlb lets objects touch, and the
//! solver's contacts between touching sides are a fraction of a millimetre deep, enough for a
//! lifted object to drag a touching neighbour by millimetres with the table's friction
//! (measured on the corpus's polygons: 5 mm at 0.8, 0.3 mm at 0.1).

use std::fmt::Write as _;

use trlb::motion::{MotionError, grasp_orientation};
use trlb::{Instance, Shape};

use crate::json;

/// Sides of the polygon standing for an ellipse.
pub const ELLIPSE_SIDES: usize = 48;

/// Thickness of the table top slab, as a fraction of the workspace's longer side.
const TABLE_THICKNESS: f64 = 0.04;

/// The MJCF text of `inst` with lengths multiplied by `unit_m` (metres per unit): bodies
/// `object_<id>` (free joints of the same name, geoms `object_<id>_<k>`), the mocap body
/// `gripper`, welds `grasp_<id>` (body1 the gripper, body2 the object; inactive), geom
/// `table` (a plane at the table top, drawn as the workspace: MuJoCo's plane contacts cost a
/// fraction of a box's, and every object stands inside it anyway) over a slab drawn below,
/// cameras `overview` and `top`. The gripper's geoms do not collide: the weld
/// holds the object, as a suction cup would.
///
/// ```
/// let inst = trlb_io::instance_from_json(r#"{"format": "trlb-instance/1",
///     "workspace": {"width": 10, "height": 4},
///     "objects": [{"id": 5, "shape": {"kind": "disc", "radius": 1}, "start": [2, 2], "goal": [8, 2]}]}"#).unwrap();
/// let xml = trlb_io::scene_to_mjcf(&inst, 0.01).unwrap();
/// assert!(xml.contains(r#"<body name="object_5" pos="0.02 0.02 0.0""#), "{xml}");
/// assert!(xml.contains(r#"<weld name="grasp_5" body1="gripper" body2="object_5" active="false""#));
/// ```
pub fn scene_to_mjcf(inst: &Instance, unit_m: f64) -> Result<String, MotionError> {
    // The trajectory's checks and heights: the scene is its world.
    let tr = trlb::motion::trajectory(inst, &[], unit_m)?;
    let m = |v: f64| v * unit_m;
    let n = |v: f64| json::num(v);
    let ws = inst.workspace();
    let (w, h) = (m(ws.width), m(ws.height));
    let side = w.max(h);
    let top = tr.table_top_m;
    let smallest = inst
        .objects()
        .iter()
        .map(|o| o.shape.min_size())
        .fold(f64::INFINITY, f64::min);
    let mut assets = String::new();
    let mut bodies = String::new();
    let mut goals = String::new();
    let mut welds = String::new();
    for (i, o) in inst.objects().iter().enumerate() {
        let hgt = m(inst.height(i));
        let rgba = colour(i);
        let name = format!("object_{}", o.id);
        let _ = writeln!(
            bodies,
            "    <body name=\"{name}\" pos=\"{} {} {}\" quat=\"{}\">\n      <freejoint name=\"{name}\"/>",
            n(m(o.start.x)),
            n(m(o.start.y)),
            n(top),
            quat(o.start.theta)
        );
        let _ = writeln!(
            goals,
            "    <body name=\"goal_{}\" pos=\"{} {} {}\" quat=\"{}\">",
            o.id,
            n(m(o.goal.x)),
            n(m(o.goal.y)),
            n(top),
            quat(o.goal.theta)
        );
        // A shadow 1 % of the object's height: visible under and around it, never in contact.
        let shadow = 0.01 * hgt;
        let ghost = format!(
            "rgba=\"{} 0.3\" contype=\"0\" conaffinity=\"0\" group=\"2\"",
            &rgba[..rgba.rfind(' ').unwrap_or(0)]
        );
        let solid = format!("rgba=\"{rgba}\"");
        match &o.shape {
            Shape::Disc { .. } | Shape::Rectangle { .. } => {
                // MuJoCo's sizes: a cylinder's radius, a box's half sides, then half the height.
                let (kind, xy) = match o.shape {
                    Shape::Disc { radius } => ("cylinder", n(m(radius))),
                    Shape::Rectangle { length, width } => {
                        ("box", format!("{} {}", n(m(length) / 2.0), n(m(width) / 2.0)))
                    }
                    _ => unreachable!("matched above"),
                };
                for (out, z, attrs, gname) in [
                    (&mut bodies, hgt, &solid, format!("{name}_0")),
                    (&mut goals, shadow, &ghost, format!("goal_{}_0", o.id)),
                ] {
                    let _ = writeln!(
                        out,
                        "      <geom name=\"{gname}\" type=\"{kind}\" pos=\"0 0 {}\" size=\"{xy} {}\" {attrs}/>",
                        n(z / 2.0),
                        n(z / 2.0)
                    );
                }
            }
            Shape::Ellipse { .. } | Shape::Polygon { .. } => {
                let parts = outlines(inst, i);
                for (k, part) in parts.iter().enumerate() {
                    let pts: Vec<[f64; 2]> = part.iter().map(|p| [m(p[0]), m(p[1])]).collect();
                    for (z, mesh, out, attrs, gname) in [
                        (
                            hgt,
                            format!("mesh_{}_{k}", o.id),
                            &mut bodies,
                            &solid,
                            format!("{name}_{k}"),
                        ),
                        (
                            shadow,
                            format!("shadow_{}_{k}", o.id),
                            &mut goals,
                            &ghost,
                            format!("goal_{}_{k}", o.id),
                        ),
                    ] {
                        let _ = writeln!(
                            assets,
                            "    <mesh name=\"{mesh}\" vertex=\"{}\"/>",
                            prism(&pts, z)
                        );
                        let _ = writeln!(
                            out,
                            "      <geom name=\"{gname}\" type=\"mesh\" mesh=\"{mesh}\" {attrs}/>"
                        );
                    }
                }
            }
        }
        bodies.push_str("    </body>\n");
        goals.push_str("    </body>\n");
        let _ = writeln!(
            welds,
            "    <weld name=\"grasp_{}\" body1=\"gripper\" body2=\"{name}\" active=\"false\" solref=\"0.004 1\"/>",
            o.id
        );
    }
    let cup = m(0.25 * smallest).min(0.02);
    let home = tr.start.position;
    let title = inst
        .name()
        .unwrap_or("trlb instance")
        .replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;");
    let thick = TABLE_THICKNESS * side;
    let mut xml = String::new();
    let _ = write!(
        xml,
        r#"<mujoco model="{title}">
  <!-- Written by trlb export --mjcf: lengths in metres ({unit} m per instance unit). -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" cone="elliptic" impratio="10"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
  </visual>
  <statistic center="{cx} {cy} {top}" extent="{side}"/>
  <default>
    <geom friction="0.1 0.005 0.0001" solref="0.004 1" condim="3"/>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.78 0.70" rgb2="0.78 0.74 0.66" width="300" height="300"/>
    <material name="table" texture="grid" texrepeat="8 8" reflectance="0.05"/>
{assets}  </asset>
  <worldbody>
    <light name="sun" pos="{cx} {cy} {lz}" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <light name="lamp" pos="{cx} {ly} {lz}" dir="0 0.7 -0.7" diffuse="0.4 0.4 0.4"/>
    <camera name="overview" pos="{cx} {oy} {oz}" xyaxes="1 0 0 0 0.669 0.743"/>
    <camera name="top" pos="{cx} {cy} {tz}"/>
    <geom name="table" type="plane" pos="{cx} {cy} {top}" size="{hw} {hh} {ht}" material="table" friction="0.8 0.005 0.0001" priority="1"/>
    <geom name="table_slab" type="box" pos="{cx} {cy} {tcz}" size="{hw} {hh} {ht}" rgba="0.55 0.45 0.35 1" contype="0" conaffinity="0"/>
    <body name="gripper" mocap="true" pos="{hx} {hy} {hz}" quat="{hq}">
      <geom name="gripper_cup" type="cylinder" pos="0 0 {cupz}" size="{cup} {cuph}" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
      <geom name="gripper_arm" type="cylinder" pos="0 0 {armz}" size="{arm} {armh}" rgba="0.6 0.6 0.65 1" contype="0" conaffinity="0" group="1"/>
    </body>
{goals}{bodies}  </worldbody>
  <equality>
{welds}  </equality>
</mujoco>
"#,
        unit = n(unit_m),
        cx = n(w / 2.0),
        cy = n(h / 2.0),
        top = n(top),
        side = n(side),
        lz = n(top + 2.0 * side),
        ly = n(h / 2.0 - side),
        oy = n(h / 2.0 - 1.05 * side),
        oz = n(top + 0.95 * side),
        tz = n(top + 1.3 * side),
        tcz = n(top - thick / 2.0),
        hw = n(w / 2.0),
        hh = n(h / 2.0),
        ht = n(thick / 2.0),
        hx = n(home[0]),
        hy = n(home[1]),
        hz = n(home[2]),
        hq = wxyz(grasp_orientation(0.0)),
        // The tool frame's z points down: the cup hangs just above the tool point (z < 0 in
        // the tool frame is above it), the arm above the cup.
        cupz = n(-cup * 0.5),
        cuph = n(cup * 0.5),
        armz = n(-cup - 0.15 * side),
        arm = n(cup * 0.35),
        armh = n(0.15 * side),
    );
    Ok(xml)
}

/// The convex outlines standing for object `i`'s footprint (object frame, instance units).
fn outlines(inst: &Instance, i: usize) -> Vec<Vec<[f64; 2]>> {
    match inst.objects()[i].shape {
        Shape::Ellipse { length, width } => {
            let (a, b) = (length / 2.0, width / 2.0);
            vec![
                (0..ELLIPSE_SIDES)
                    .map(|k| {
                        let t = std::f64::consts::TAU * k as f64 / ELLIPSE_SIDES as f64;
                        [a * t.cos(), b * t.sin()]
                    })
                    .collect(),
            ]
        }
        _ => inst.shape_geometry(i).convex_parts(),
    }
}

/// The vertices of a prism over `pts` from z = 0 to z = `z`, as MJCF's vertex list.
fn prism(pts: &[[f64; 2]], z: f64) -> String {
    let mut v: Vec<String> = Vec::with_capacity(pts.len() * 2);
    for &zz in &[0.0, z] {
        for p in pts {
            v.push(format!(
                "{} {} {}",
                json::num(p[0]),
                json::num(p[1]),
                json::num(zz)
            ));
        }
    }
    v.join("  ")
}

/// MuJoCo's `w x y z` quaternion of a turn by `theta` about z.
fn quat(theta: f64) -> String {
    let (s, c) = (0.5 * theta).sin_cos();
    format!("{} 0 0 {}", json::num(c), json::num(s))
}

/// MuJoCo's `w x y z` order of an `[x, y, z, w]` quaternion.
fn wxyz(q: [f64; 4]) -> String {
    format!(
        "{} {} {} {}",
        json::num(q[3]),
        json::num(q[0]),
        json::num(q[1]),
        json::num(q[2])
    )
}

/// A distinct colour per object (golden-angle hues), `r g b a`.
fn colour(i: usize) -> String {
    let hue = (i as f64 * 0.618_033_988_749_895).fract();
    let (r, g, b) = hsv(hue, 0.55, 0.9);
    format!("{r:.3} {g:.3} {b:.3} 1")
}

fn hsv(h: f64, s: f64, v: f64) -> (f64, f64, f64) {
    let k = |n: f64| {
        let k = (n + h * 6.0) % 6.0;
        v - v * s * k.min(4.0 - k).clamp(0.0, 1.0)
    };
    (k(5.0), k(3.0), k(1.0))
}
