//! Plan clean-up: drop moves that change nothing and merge consecutive moves of one object,
//! so that action counts are honest. Both rewrites keep every intermediate arrangement one
//! the plan already passed through, so a valid plan stays valid.

use crate::model::Pose;
use crate::plan::Move;

/// Repeats both rewrites until neither applies (runs of three moves of one object merge too;
/// the last move is examined like any other; rotation counts as a change).
/// `same(object, a, b)` says whether two poses of an object are the same placement (a disc's
/// angle does not count, so turning a disc in place is a no-op and is dropped).
pub(crate) fn clean_up(moves: Vec<Move>, same: impl Fn(usize, &Pose, &Pose) -> bool) -> Vec<Move> {
    let mut out: Vec<Move> = Vec::with_capacity(moves.len());
    for m in moves {
        if let Some(last) = out.last_mut()
            && last.object == m.object
        {
            last.to = m.to;
            if same(last.object, &last.from, &last.to) {
                out.pop();
            }
            continue;
        }
        if !same(m.object, &m.from, &m.to) {
            out.push(m);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mv(object: usize, from: (f64, f64, f64), to: (f64, f64, f64)) -> Move {
        Move {
            object,
            from: Pose::new(from.0, from.1, from.2),
            to: Pose::new(to.0, to.1, to.2),
        }
    }

    #[test]
    fn merges_runs_and_drops_no_ops() {
        let moves = vec![
            mv(0, (0., 0., 0.), (1., 0., 0.)),
            mv(0, (1., 0., 0.), (2., 0., 0.)),
            mv(0, (2., 0., 0.), (3., 0., 0.)),
            mv(1, (5., 5., 0.), (5., 5., 0.)),
            mv(2, (7., 7., 0.), (8., 8., 0.)),
            mv(2, (8., 8., 0.), (7., 7., 0.)),
            mv(3, (1., 1., 0.), (1., 1., 0.5)),
        ];
        let out = clean_up(moves, |_, a, b| a.approx_eq(b, 1e-9));
        assert_eq!(
            out,
            vec![
                mv(0, (0., 0., 0.), (3., 0., 0.)),
                mv(3, (1., 1., 0.), (1., 1., 0.5))
            ]
        );
    }

    #[test]
    fn merge_after_drop_joins_neighbours() {
        // Dropping the no-op of object 1 makes the two moves of object 0 adjacent.
        let moves = vec![
            mv(0, (0., 0., 0.), (1., 0., 0.)),
            mv(1, (5., 5., 0.), (5., 5., 0.)),
            mv(0, (1., 0., 0.), (2., 0., 0.)),
        ];
        assert_eq!(
            clean_up(moves, |_, a, b| a.approx_eq(b, 1e-9)),
            vec![mv(0, (0., 0., 0.), (2., 0., 0.))]
        );
    }
}
