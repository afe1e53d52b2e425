//! Feasible random arrangements of given shapes, dense ones included, by compression and
//! overlap relaxation.
//!
//! Random sequential addition jams near density 0.5 for discs. Instead the shapes are
//! scattered at random (overlaps allowed) in an enlarged workspace where the density is low,
//! and the workspace is shrunk step by step to its true size; after each step overlaps are
//! relaxed by moving both objects of every overlapping pair apart along their minimum
//! translation (half each, Jacobi style), clamped inside the workspace. This is a soft-body
//! compression in the spirit of Lubachevsky–Stillinger; it reaches disc densities well above
//! 0.6 as long as a packing exists with some slack.
//!
//! A sweep finds the overlapping pairs again only around the objects that moved (a grid of
//! box centres, [`Grid`]): late sweeps move few objects, so they cost little even for
//! 100,000 of them. Overlaps the sweeps cannot undo (an object caught in a concave polygon's
//! notch is pushed into one arm, then back into the other) are repaired by moving one object
//! of each such pair to a free spot, a few rounds at most.

use rand::RngExt;

use crate::geometry::grid::{Grid, boxes_overlap};
use crate::geometry::{Aabb, Footprint, ShapeGeometry, all_pairs, overlaps, push_out};
use crate::model::{Pose, Workspace};
use crate::rng::Rng;
use crate::types::RobotModel;

/// Effort settings of [`pack`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct PackOptions {
    /// Restarts from a fresh random scatter before giving up.
    pub attempts: usize,
    /// Density of the enlarged workspace the compression starts from.
    pub start_density: f64,
    /// Compression steps from the start density to the true one.
    pub steps: usize,
    /// Relaxation sweeps after each compression step.
    pub sweeps_per_step: usize,
    /// Relaxation sweeps at the true size before the repairs.
    pub final_sweeps: usize,
    /// Repair rounds when the final sweeps leave overlaps: one object of every overlapping
    /// pair is moved to a free spot, then the sweeps resume.
    pub repairs: usize,
    /// Relaxation sweeps after each repair.
    pub repair_sweeps: usize,
}

impl Default for PackOptions {
    fn default() -> Self {
        PackOptions {
            attempts: 12,
            start_density: 0.25,
            steps: 60,
            sweeps_per_step: 30,
            final_sweeps: 4000,
            repairs: 10,
            repair_sweeps: 400,
        }
    }
}

/// Pair separation beyond exact contact, relative to the workspace size: relaxed pairs end a
/// little apart, far above the validity tolerance (1e-7 x size), so float noise cannot make
/// them overlap.
const SEPARATION: f64 = crate::tolerance::PACKING_SEPARATION;

/// Random spots a repair tries for an object before it takes the one with the fewest
/// overlaps.
const RELOCATION_TRIES: usize = 400;

/// Most overlapping pairs a repair round handles (or 1 % of the objects, if more): beyond,
/// the arrangement is jammed rather than caught, and the attempt fails without the rounds.
const REPAIR_MAX_PAIRS: usize = 8;

/// Below this many objects the pairs come from the one-axis sweep of [`all_pairs`] every
/// sweep (the generator's historical broad phase, kept so small instances stay bit for bit
/// the same; the test order of a pair can differ from the grid's when boxes tie).
const GRID_MIN_OBJECTS: usize = 64;

/// Packs the shapes into `ws` at random: returns one pose per shape, no two footprints
/// overlapping, all inside; `None` when `opts.attempts` restarts all failed. `rotate`: whether
/// orientations are random (uniform in [0, 2 pi)) or 0. Deterministic in `rng`.
///
/// With `reach` (the robot, whose arms' reaches are not the whole table) every reference
/// point also lies in the union of its arms' reaches: the scatter draws inside its bounding box, and every clamp into the workspace also
/// moves a point out of the region onto its nearest point (the region shrinks with the
/// compressed workspace, towards the origin as the positions do); an attempt that ends with
/// a point out of the region fails like one that ends with an overlap.
pub(crate) fn pack(
    geoms: &[ShapeGeometry],
    ws: Workspace,
    reach: Option<&RobotModel>,
    rotate: bool,
    rng: &mut Rng,
    opts: PackOptions,
) -> Option<Vec<Pose>> {
    let area: f64 = geoms.iter().map(|g| g.area()).sum();
    let density = area / ws.area();
    let sep = SEPARATION * ws.width.max(ws.height);
    for _ in 0..opts.attempts {
        let thetas: Vec<f64> = geoms
            .iter()
            .map(|_| {
                if rotate {
                    rng.random_range(0.0..std::f64::consts::TAU)
                } else {
                    0.0
                }
            })
            .collect();
        let ext: Vec<[f64; 4]> = geoms.iter().zip(&thetas).map(|(g, &t)| g.extents(t)).collect();
        if ext
            .iter()
            .any(|e| e[1] - e[0] > ws.width || e[3] - e[2] > ws.height)
        {
            continue;
        }
        let relaxed = Relaxation {
            geoms,
            thetas: &thetas,
            ext: &ext,
            sep,
            ws,
            reach,
        };
        if let Some(xy) = relaxed
            .compress(ws, density, rng, opts)
            .filter(|xy| relaxed.all_reachable(xy))
        {
            return Some(
                xy.iter()
                    .zip(&thetas)
                    .map(|(p, &t)| Pose::new(p[0], p[1], t))
                    .collect(),
            );
        }
    }
    None
}

/// One attempt's fixed data: the shapes, their orientations and extents, the separation.
struct Relaxation<'a> {
    geoms: &'a [ShapeGeometry],
    thetas: &'a [f64],
    ext: &'a [[f64; 4]],
    sep: f64,
    /// The true workspace (the compression's last).
    ws: Workspace,
    /// The robot whose arms' reaches the reference points must lie in.
    reach: Option<&'a RobotModel>,
}

impl Relaxation<'_> {
    /// Keeps a reference point where its footprint (extents `e`) lies inside `virt` (the
    /// workspace scaled by `1 / scale`) and, with a reach, in the reach scaled alike.
    fn confine(&self, p: &mut [f64; 2], e: &[f64; 4], virt: Workspace) {
        clamp(p, e, virt);
        if let Some(robot) = self.reach {
            let k = self.ws.width / virt.width;
            let (x, y) = (p[0] * k, p[1] * k);
            if robot.out_of_reach_by(x, y) > 0.0 {
                let (qx, qy) = robot.nearest_reachable(x, y);
                *p = [qx / k, qy / k];
                clamp(p, e, virt);
            }
        }
    }

    /// A random reference point for extents `e` in `virt`: uniform over the admissible box,
    /// with a reach over its part in the reach's (scaled) bounding box, the first of a few
    /// draws in the reach itself.
    fn scatter(&self, e: &[f64; 4], virt: Workspace, rng: &mut Rng) -> [f64; 2] {
        let mut b = [-e[0], virt.width - e[1], -e[2], virt.height - e[3]];
        let Some(robot) = self.reach else {
            return [rng.random_range(b[0]..=b[1]), rng.random_range(b[2]..=b[3])];
        };
        let k = self.ws.width / virt.width;
        if let Some(r) = robot.reach_bounds() {
            let c = [
                b[0].max(r[0] / k),
                b[1].min(r[1] / k),
                b[2].max(r[2] / k),
                b[3].min(r[3] / k),
            ];
            if c[0] <= c[1] && c[2] <= c[3] {
                b = c;
            }
        }
        let mut p = [0.0; 2];
        for _ in 0..crate::reach::REACH_TRIES {
            p = [rng.random_range(b[0]..=b[1]), rng.random_range(b[2]..=b[3])];
            if robot.out_of_reach_by(p[0] * k, p[1] * k) == 0.0 {
                break;
            }
        }
        p
    }

    /// Every reference point in the reach, up to rounding (1e-9 of the workspace).
    fn all_reachable(&self, xy: &[[f64; 2]]) -> bool {
        let Some(robot) = self.reach else {
            return true;
        };
        let slack = 1e-9 * self.ws.width.max(self.ws.height);
        xy.iter().all(|p| robot.out_of_reach_by(p[0], p[1]) <= slack)
    }

    /// A random scatter in the enlarged workspace, compressed step by step to `ws` with
    /// relaxation sweeps after each step, then repairs: the reference points of a feasible
    /// arrangement, or `None`.
    fn compress(
        &self,
        ws: Workspace,
        density: f64,
        rng: &mut Rng,
        opts: PackOptions,
    ) -> Option<Vec<[f64; 2]>> {
        // Linear scale of the enlarged workspace: its density is `density / scale^2`.
        let mut scale = (density / opts.start_density).sqrt().min(1.0);
        let first = Workspace {
            width: ws.width / scale,
            height: ws.height / scale,
        };
        let mut xy: Vec<[f64; 2]> = self.ext.iter().map(|e| self.scatter(e, first, rng)).collect();
        let steps = if scale < 1.0 { opts.steps } else { 0 };
        let growth = (1.0 / scale).powf(1.0 / steps.max(1) as f64);
        let mut scene: Option<Scene> = None;
        for k in 0..=steps {
            if k > 0 {
                let next = if k == steps {
                    1.0
                } else {
                    (scale * growth).min(1.0)
                };
                let f = scale / next;
                for p in &mut xy {
                    p[0] *= f;
                    p[1] *= f;
                }
                scale = next;
            }
            let virt = Workspace {
                width: ws.width / scale,
                height: ws.height / scale,
            };
            for (p, e) in xy.iter_mut().zip(self.ext) {
                self.confine(p, e, virt);
            }
            // The first workspace is the largest: the scene's grid covers every later one.
            let scene = match &mut scene {
                Some(s) => {
                    s.place_all(&xy, virt);
                    s
                }
                None => scene.insert(Scene::new(self, &xy, virt)),
            };
            if k < steps {
                scene.relax(&mut xy, opts.sweeps_per_step, rng);
                continue;
            }
            let mut done = scene.relax(&mut xy, opts.final_sweeps, rng);
            for _ in 0..opts.repairs {
                if done || !scene.relocate(&mut xy, rng) {
                    break;
                }
                done = scene.relax(&mut xy, opts.repair_sweeps, rng);
            }
            return done.then_some(xy);
        }
        None
    }
}

/// Keeps a reference point where its footprint (extents `e`) lies inside `ws`.
fn clamp(p: &mut [f64; 2], e: &[f64; 4], ws: Workspace) {
    p[0] = p[0].clamp(-e[0], ws.width - e[1]);
    p[1] = p[1].clamp(-e[2], ws.height - e[3]);
}

/// The relaxation's state in one workspace: every footprint, the centre grid, and the
/// overlapping pairs, found again each sweep only around the objects that moved (a pair of
/// objects that both stayed put keeps its answer). The pairs are exactly those of a full
/// search, so the result does not depend on how they were found.
struct Scene<'a> {
    data: &'a Relaxation<'a>,
    ws: Workspace,
    fps: Vec<Footprint>,
    /// The footprints' boxes, compact for the broad phase.
    boxes: Vec<Aabb>,
    /// `None` below [`GRID_MIN_OBJECTS`]: then every sweep runs [`all_pairs`].
    grid: Option<Grid>,
    /// Overlapping pairs `(i, j)`, `i < j`, sorted, as of the last [`Scene::find_pairs`].
    pairs: Vec<(usize, usize)>,
    /// Objects moved since the last [`Scene::find_pairs`] (flags and list).
    moved: Vec<bool>,
    moved_list: Vec<usize>,
}

impl<'a> Scene<'a> {
    /// A scene of the objects of `data` at reference points `xy` in `ws`, the largest
    /// workspace it will hold (the grid covers it).
    fn new(data: &'a Relaxation<'a>, xy: &[[f64; 2]], ws: Workspace) -> Self {
        let fps: Vec<Footprint> = xy
            .iter()
            .enumerate()
            .map(|(i, p)| Footprint::new(&data.geoms[i], Pose::new(p[0], p[1], data.thetas[i])))
            .collect();
        let n = fps.len();
        let boxes: Vec<Aabb> = fps.iter().map(|f| f.aabb()).collect();
        let grid = (n >= GRID_MIN_OBJECTS).then(|| {
            // Orientations are fixed within an attempt: so are the boxes' sizes.
            let size = boxes
                .iter()
                .map(|b| (b.max[0] - b.min[0]).max(b.max[1] - b.min[1]))
                .fold(0.0, f64::max);
            Grid::of_boxes(&boxes, [0.0, 0.0], [ws.width, ws.height], size)
        });
        Scene {
            data,
            ws,
            fps,
            boxes,
            grid,
            pairs: Vec::new(),
            moved: vec![true; n],
            moved_list: (0..n).collect(),
        }
    }

    /// Every object at its reference point `xy[i]`, in workspace `ws` (no larger than the
    /// one the scene was made for); every pair is tested again at the next sweep.
    fn place_all(&mut self, xy: &[[f64; 2]], ws: Workspace) {
        self.ws = ws;
        for (i, &p) in xy.iter().enumerate() {
            self.set_position(i, p);
        }
    }

    /// Object `i`'s reference point is now `p`.
    fn set_position(&mut self, i: usize, p: [f64; 2]) {
        let d = self.data;
        self.fps[i] = Footprint::new(&d.geoms[i], Pose::new(p[0], p[1], d.thetas[i]));
        self.boxes[i] = self.fps[i].aabb();
        if let Some(g) = &mut self.grid {
            g.update(i as u32, &self.boxes[i]);
        }
        if !self.moved[i] {
            self.moved[i] = true;
            self.moved_list.push(i);
        }
    }

    /// Brings `pairs` up to date: the overlapping pairs (tolerance 0) of the current
    /// footprints, sorted. Each pair is tested with the footprint of smaller box `min x`
    /// first, as the sweep of [`all_pairs`] does.
    fn find_pairs(&mut self) {
        let Some(grid) = &self.grid else {
            self.pairs = all_pairs(&self.fps, 0.0).0;
            self.moved_list.clear();
            self.moved.iter_mut().for_each(|m| *m = false);
            return;
        };
        let (fps, boxes, moved, pairs) = (&self.fps, &self.boxes, &self.moved, &mut self.pairs);
        pairs.retain(|&(i, j)| !moved[i] && !moved[j]);
        for &i in &self.moved_list {
            grid.around(&boxes[i], |j| {
                let j = j as usize;
                // A pair of two moved objects is tested once, from its smaller index.
                if j == i || (moved[j] && j < i) {
                    return;
                }
                let (a, b) = (i.min(j), i.max(j));
                let (ba, bb) = (&boxes[a], &boxes[b]);
                if !boxes_overlap(ba, bb) {
                    return;
                }
                let (p, q) = if ba.min[0] <= bb.min[0] { (a, b) } else { (b, a) };
                if overlaps(&fps[p], &fps[q], 0.0) {
                    pairs.push((a, b));
                }
            });
        }
        self.pairs.sort_unstable();
        for &i in &self.moved_list {
            self.moved[i] = false;
        }
        self.moved_list.clear();
    }

    /// Up to `sweeps` relaxation sweeps (Jacobi: every overlapping pair pushed apart along
    /// its minimum translation, half each); true as soon as no pair overlaps.
    fn relax(&mut self, xy: &mut [[f64; 2]], sweeps: usize, rng: &mut Rng) -> bool {
        let mut disp = vec![[0.0f64; 2]; xy.len()];
        let mut touched = Vec::new();
        let mut stuck = 0usize;
        let mut best = usize::MAX;
        for _ in 0..sweeps {
            self.find_pairs();
            if self.pairs.is_empty() {
                return true;
            }
            // A plateau (the same overlaps for a long time) means a jammed cluster: shake it.
            if self.pairs.len() < best {
                best = self.pairs.len();
                stuck = 0;
            } else {
                stuck += 1;
            }
            let shake = stuck > 200;
            if shake {
                stuck = 0;
                best = usize::MAX;
            }
            for &(i, j) in &self.pairs {
                self.push_apart(i, j, xy, &mut disp, shake, rng);
                touched.extend([i, j]);
            }
            // Objects in no pair have no displacement: only the touched ones can move.
            touched.sort_unstable();
            touched.dedup();
            for &i in &touched {
                let old = xy[i];
                let p = &mut xy[i];
                p[0] += disp[i][0];
                p[1] += disp[i][1];
                self.data.confine(p, &self.data.ext[i], self.ws);
                disp[i] = [0.0; 2];
                if p[0].to_bits() != old[0].to_bits() || p[1].to_bits() != old[1].to_bits() {
                    let p = *p;
                    self.set_position(i, p);
                }
            }
            touched.clear();
        }
        false
    }

    /// Adds to `disp` the push separating overlapping pair `(i, j)`, and a random kick of a
    /// fifth of their mean radius to both when `shake`.
    fn push_apart(
        &self,
        i: usize,
        j: usize,
        xy: &[[f64; 2]],
        disp: &mut [[f64; 2]],
        shake: bool,
        rng: &mut Rng,
    ) {
        let (d, u) = match push_out(&self.fps[i], &self.fps[j]) {
            Some(m) => m,
            // Reported by the broad phase with depth at the noise level: separate along
            // the line between the reference points.
            None => {
                let (dx, dy) = (xy[j][0] - xy[i][0], xy[j][1] - xy[i][1]);
                let l = dx.hypot(dy).max(f64::MIN_POSITIVE);
                (0.0, [dx / l, dy / l])
            }
        };
        let m = 0.5 * d + self.data.sep;
        disp[i][0] -= u[0] * m;
        disp[i][1] -= u[1] * m;
        disp[j][0] += u[0] * m;
        disp[j][1] += u[1] * m;
        if shake {
            let g = self.data.geoms;
            let r = 0.5 * (g[i].bounding_radius() + g[j].bounding_radius()) * 0.2;
            for k in [i, j] {
                disp[k][0] += rng.random_range(-r..r);
                disp[k][1] += rng.random_range(-r..r);
            }
        }
    }

    /// The repair: moves one object of every overlapping pair to a random spot where it
    /// overlaps nothing (or, failing that after [`RELOCATION_TRIES`] spots, the fewest). The
    /// relaxation leaves such pairs when an object is caught in a concave polygon's notch: the
    /// deepest part pair's push sends it into the other arm, and back. The object moved is
    /// the pair's convex one if the other is concave, else the smaller (then the later).
    /// Returns false, moving nothing, when more than [`REPAIR_MAX_PAIRS`] (or 1 % of the
    /// objects) pairs overlap: a jam, which random moves do not undo.
    fn relocate(&mut self, xy: &mut [[f64; 2]], rng: &mut Rng) -> bool {
        self.find_pairs();
        if self.pairs.len() > REPAIR_MAX_PAIRS.max(self.fps.len() / 100) {
            return false;
        }
        let g = self.data.geoms;
        let key = |i: usize| (g[i].num_parts() == 1, std::cmp::Reverse(g[i].area().to_bits()), i);
        let mut movers: Vec<usize> = self
            .pairs
            .iter()
            .map(|&(i, j)| if key(i) > key(j) { i } else { j })
            .collect();
        movers.sort_unstable();
        movers.dedup();
        for i in movers {
            let p = self.free_spot(i, rng);
            xy[i] = p;
            self.set_position(i, p);
        }
        true
    }

    /// A random reference point for object `i` inside the workspace: the first of up to
    /// [`RELOCATION_TRIES`] where `i` overlaps no other object, else the one with the fewest
    /// overlaps.
    fn free_spot(&self, i: usize, rng: &mut Rng) -> [f64; 2] {
        let (d, e, ws) = (self.data, self.data.ext[i], self.ws);
        let mut best = ([0.0; 2], usize::MAX);
        let mut near = Vec::new();
        for _ in 0..RELOCATION_TRIES {
            let mut p = d.scatter(&e, ws, rng);
            d.confine(&mut p, &e, ws);
            let fp = Footprint::new(&d.geoms[i], Pose::new(p[0], p[1], d.thetas[i]));
            near.clear();
            match &self.grid {
                Some(grid) => grid.around(&fp.aabb(), |j| near.push(j)),
                None => near.extend(0..self.fps.len() as u32),
            }
            let hits = near
                .iter()
                .filter(|&&j| j as usize != i && overlaps(&fp, &self.fps[j as usize], 0.0))
                .count();
            if hits < best.1 {
                best = (p, hits);
                if hits == 0 {
                    break;
                }
            }
        }
        best.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Shape;

    /// The pairs the scene keeps up to date as objects move are those of the sweep over all
    /// footprints, on random scenes of mixed shapes (overlaps on purpose: about as many
    /// objects as fit, scattered), below and above the grid's threshold.
    #[test]
    fn scene_pairs_equal_the_sweep_pairs_as_objects_move() {
        let mut rng = crate::rng::rng_from_seed(5);
        for round in 0..16 {
            let n = 20 + 40 * round;
            let side = (n as f64).sqrt() * if round % 2 == 0 { 1.5 } else { 4.0 };
            let ws = Workspace {
                width: side,
                height: side,
            };
            let geoms: Vec<ShapeGeometry> = (0..n)
                .map(|k| {
                    let shape = match k % 4 {
                        0 => Shape::Disc {
                            radius: rng.random_range(0.2..1.0),
                        },
                        1 => Shape::Rectangle {
                            length: rng.random_range(0.3..2.5),
                            width: rng.random_range(0.1..0.8),
                        },
                        2 => Shape::Ellipse {
                            length: rng.random_range(0.4..2.4),
                            width: rng.random_range(0.2..1.0),
                        },
                        _ => {
                            let k = rng.random_range(0.5..1.5);
                            let unit = super::super::library_polygon("U").unwrap();
                            Shape::Polygon {
                                points: unit.iter().map(|p| [p[0] * k, p[1] * k]).collect(),
                            }
                        }
                    };
                    ShapeGeometry::new(&shape).unwrap()
                })
                .collect();
            let thetas: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..6.3)).collect();
            let ext: Vec<[f64; 4]> = geoms.iter().zip(&thetas).map(|(g, &t)| g.extents(t)).collect();
            let mut xy: Vec<[f64; 2]> = (0..n)
                .map(|_| [rng.random_range(0.0..side), rng.random_range(0.0..side)])
                .collect();
            let data = Relaxation {
                geoms: &geoms,
                thetas: &thetas,
                ext: &ext,
                sep: 0.0,
                ws,
                reach: None,
            };
            let mut scene = Scene::new(&data, &xy, ws);
            for step in 0..4 {
                scene.find_pairs();
                let expected = all_pairs(&scene.fps, 0.0).0;
                assert_eq!(scene.pairs, expected, "round {round} step {step}");
                assert!(!expected.is_empty());
                // Move a fifth of the objects, some far, some a little.
                for i in (0..n).filter(|i| (i + step) % 5 == 0) {
                    let p = if i % 2 == 0 {
                        [rng.random_range(0.0..side), rng.random_range(0.0..side)]
                    } else {
                        [
                            xy[i][0] + rng.random_range(-0.3..0.3),
                            xy[i][1] + rng.random_range(-0.3..0.3),
                        ]
                    };
                    xy[i] = p;
                    scene.set_position(i, p);
                }
            }
        }
    }

    /// A repair moves an object out of every overlap it can: after `relocate` on a scene
    /// with room to spare, no pair overlaps.
    #[test]
    fn relocation_finds_free_spots() {
        let mut rng = crate::rng::rng_from_seed(3);
        let n = 100;
        let ws = Workspace {
            width: 100.0,
            height: 100.0,
        };
        let geoms: Vec<ShapeGeometry> = (0..n)
            .map(|_| ShapeGeometry::new(&Shape::Disc { radius: 2.0 }).unwrap())
            .collect();
        let thetas = vec![0.0; n];
        let ext: Vec<[f64; 4]> = geoms.iter().map(|g| g.extents(0.0)).collect();
        // Ten stacks of ten discs on one spot each, along the top.
        let mut xy: Vec<[f64; 2]> = (0..n).map(|i| [5.0 + 9.0 * (i / 10) as f64, 97.0]).collect();
        let data = Relaxation {
            geoms: &geoms,
            thetas: &thetas,
            ext: &ext,
            sep: 0.0,
            ws,
            reach: None,
        };
        let mut scene = Scene::new(&data, &xy, ws);
        // 450 pairs: too many for a repair (a jam). Spread all but four pairs on a grid below:
        // four pairs, which the repair separates.
        assert!(!scene.relocate(&mut xy, &mut rng));
        for i in (0..n).filter(|&i| i % 10 > 1 || i >= 40) {
            xy[i] = [5.0 + 9.0 * (i % 10) as f64, 5.0 + 9.0 * (i / 10) as f64];
            scene.set_position(i, xy[i]);
        }
        scene.find_pairs();
        assert_eq!(scene.pairs.len(), 4);
        assert!(scene.relocate(&mut xy, &mut rng));
        scene.find_pairs();
        assert!(scene.pairs.is_empty(), "{:?}", scene.pairs);
        let again = Scene::new(&data, &xy, ws);
        assert!(all_pairs(&again.fps, 0.0).0.is_empty());
    }
}
