//! Tiny instances and helpers shared by the unit tests of `search`, `baselines` and
//! `buffers` (test builds only).

use crate::budget::Budget;
use crate::model::{Instance, ObjectSpec, Pose, Shape, Workspace};
use crate::{Outcome, PlannerConfig, solve};

/// A unit disc from `start` to `goal` (angle 0).
pub(crate) fn disc(id: u64, start: (f64, f64), goal: (f64, f64)) -> ObjectSpec {
    disc_of(1.0, id, start, goal)
}

/// A disc of `radius` from `start` to `goal` (angle 0).
pub(crate) fn disc_of(radius: f64, id: u64, (sx, sy): (f64, f64), (gx, gy): (f64, f64)) -> ObjectSpec {
    ObjectSpec {
        id,
        shape: Shape::Disc { radius },
        start: Pose::new(sx, sy, 0.0),
        goal: Pose::new(gx, gy, 0.0),
        weight: 1.0,
    }
}

/// Every paper name: `{RBM,TBM,RO}-{SP,OPT}-{OS,ST,BST}[-PP]`.
pub(crate) fn paper_names() -> Vec<String> {
    let mut names = Vec::new();
    for p in ["RBM", "TBM", "RO"] {
        for b in ["SP", "OPT"] {
            for s in ["OS", "ST", "BST"] {
                for pp in ["", "-PP"] {
                    names.push(format!("{p}-{b}-{s}{pp}"));
                }
            }
        }
    }
    names
}

/// Slot centres of a 3 x 2 grid of unit discs, 2.5 apart, in a 7.5 x 5 workspace (bottom row
/// first).
pub(crate) fn slots() -> Vec<(f64, f64)> {
    let mut s = Vec::new();
    for y in [1.25, 3.75] {
        for x in [1.25, 3.75, 6.25] {
            s.push((x, y));
        }
    }
    s
}

/// Unit discs moving between grid slots: `(start slot, goal slot)` per object.
pub(crate) fn on_slots(moves: &[(usize, usize)]) -> Instance {
    let s = slots();
    let objs = moves
        .iter()
        .enumerate()
        .map(|(i, &(a, b))| disc(i as u64, s[a], s[b]))
        .collect();
    let ws = Workspace {
        width: 7.5,
        height: 5.0,
    };
    Instance::new(None, ws, objs).unwrap()
}

/// A 3-cycle on the bottom row, the top row free: every object needs another moved first;
/// optimum 4 actions.
pub(crate) fn cycle3() -> Instance {
    on_slots(&[(0, 1), (1, 2), (2, 0)])
}

/// Two discs swapping in a row with no room for a buffer: infeasible.
pub(crate) fn packed() -> Instance {
    let ws = Workspace {
        width: 4.2,
        height: 2.0,
    };
    Instance::new(
        None,
        ws,
        vec![disc(0, (1.0, 1.0), (3.2, 1.0)), disc(1, (3.2, 1.0), (1.0, 1.0))],
    )
    .unwrap()
}

/// `solve` with a planner name, panicking on an internal error.
pub(crate) fn solve_with(inst: &Instance, planner: &str, seed: u64, budget: &Budget) -> Outcome {
    let config: PlannerConfig = planner.parse().unwrap();
    solve(inst, &config, seed, budget).unwrap_or_else(|e| panic!("{planner}: {e}"))
}
