//! General position of point sets: exact detection of collinear triples and
//! the instance filter of the ACO paper (Dorzán et al., §V "Experimental
//! study": the LD instances "must be pre-processed to guarantee non collinear
//! points").
//!
//! Method: the points `a`, `b` are collinear with `o` iff the lines `o a` and
//! `o b` coincide. Sorting the other points by a floating-point key of that
//! line's angle in `[0, pi)` puts collinear partners within rounding error of
//! each other; the exact `orient` then decides among near-equal keys. One
//! sort per point: O(m log m) per point, O(n^2 log n) for a whole set.

use crate::error::{MwtError, MwtResult};
use crate::geometry::points::{first_duplicate, Point};
use crate::geometry::predicates::orient;
use std::cmp::Ordering;
use std::collections::HashSet;

/// Pseudo-angle in `[0, 2]` of the line through `o` and `a`: the direction
/// is first turned into the upper half-plane (angle in `[0, pi)`), then mapped
/// monotonically by `1 - dx / (|dx| + |dy|)`. The half-plane choice is exact
/// (the sign of a rounded difference is the sign of the exact one); the value
/// is within a few ulps of the exact pseudo-angle.
#[inline]
fn line_key(o: Point, a: Point) -> f64 {
    let (mut dx, mut dy) = (a.x - o.x, a.y - o.y);
    if dy < 0.0 || (dy == 0.0 && dx < 0.0) {
        dx = -dx;
        dy = -dy;
    }
    1.0 - dx / (dx.abs() + dy)
}

/// Keys of collinear partners differ by rounding only (well below this);
/// candidates closer than this are decided by the exact `orient`.
const KEY_TOLERANCE: f64 = 1e-9;

/// Two indices `(j, k)` from `others` whose points are collinear with `o`,
/// if any. `others` must not contain `o` itself or a duplicate of it.
/// Sorting by [`line_key`] brings collinear partners within
/// [`KEY_TOLERANCE`] of each other; the exact `orient` decides.
fn collinear_pair(
    o: Point,
    pts: &[Point],
    others: &[usize],
    keyed: &mut Vec<(f64, usize)>,
) -> Option<(usize, usize)> {
    keyed.clear();
    keyed.extend(others.iter().map(|&j| (line_key(o, pts[j]), j)));
    keyed.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    for (i, &(ki, a)) in keyed.iter().enumerate() {
        for &(kj, b) in &keyed[i + 1..] {
            if kj - ki > KEY_TOLERANCE {
                break;
            }
            if orient(o, pts[a], pts[b]) == Ordering::Equal {
                return Some((a.min(b), a.max(b)));
            }
        }
    }
    None
}

/// A collinear triple `(i, j, k)`, `i < j < k`, where `i` is the smallest
/// index that belongs to any collinear triple; `None` if the set is in
/// general position. Duplicates are an error (they make every triple
/// degenerate). O(n^2 log n).
pub fn first_collinear_triple(pts: &[Point]) -> MwtResult<Option<(usize, usize, usize)>> {
    check_finite(pts)?;
    if let Some((i, j)) = first_duplicate(pts) {
        return Err(MwtError::DuplicatePoint {
            i,
            j,
            x: pts[i].x,
            y: pts[i].y,
        });
    }
    let mut others: Vec<usize> = Vec::with_capacity(pts.len());
    let mut keyed = Vec::with_capacity(pts.len());
    for i in 0..pts.len() {
        others.clear();
        others.extend((i + 1)..pts.len());
        // Partners with a smaller index would have been found at that index.
        if let Some((j, k)) = collinear_pair(pts[i], pts, &others, &mut keyed) {
            return Ok(Some((i, j, k)));
        }
    }
    Ok(None)
}

/// Scan `candidates` in order and accept each one that is not a duplicate of
/// an accepted point and, if `reject_collinear`, forms no collinear triple
/// with two accepted points. Stops after `n` acceptances. Returns the
/// accepted indices in order (fewer than `n` if the candidates ran out).
///
/// This is the rejection step of the instance generators: rejected draws are
/// "redrawn" by the caller supplying more candidates. With
/// `reject_collinear` it costs O(m log m) per candidate (m accepted so far);
/// without, O(1) expected (a hash set of coordinates).
pub fn select_general_position(
    candidates: &[Point],
    n: usize,
    reject_collinear: bool,
) -> MwtResult<Vec<usize>> {
    check_finite(candidates)?;
    let mut seen: HashSet<(u64, u64)> = HashSet::with_capacity(n.min(candidates.len()));
    let mut accepted: Vec<usize> = Vec::with_capacity(n.min(candidates.len()));
    let mut keyed = Vec::with_capacity(n.min(candidates.len()));
    for (c, &p) in candidates.iter().enumerate() {
        if accepted.len() == n {
            break;
        }
        if seen.contains(&coordinate_key(p)) {
            continue;
        }
        if reject_collinear && collinear_pair(p, candidates, &accepted, &mut keyed).is_some() {
            continue;
        }
        seen.insert(coordinate_key(p));
        accepted.push(c);
    }
    Ok(accepted)
}

/// Bit pattern of the coordinates, with -0.0 folded onto 0.0 (they are the
/// same point).
#[inline]
fn coordinate_key(p: Point) -> (u64, u64) {
    ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())
}

fn check_finite(pts: &[Point]) -> MwtResult<()> {
    match pts
        .iter()
        .position(|p| !p.x.is_finite() || !p.y.is_finite())
    {
        Some(i) => Err(MwtError::NonFinite {
            i,
            x: pts[i].x,
            y: pts[i].y,
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// Brute force over all triples, for comparison.
    fn brute_has_collinear(pts: &[Point]) -> bool {
        let n = pts.len();
        (0..n).any(|i| {
            ((i + 1)..n)
                .any(|j| ((j + 1)..n).any(|k| orient(pts[i], pts[j], pts[k]) == Ordering::Equal))
        })
    }

    #[test]
    fn finds_collinear_triples_in_every_direction() {
        // Vertical, horizontal, diagonal, and a line through o in both half-planes.
        let cases = [
            vec![p(0.0, 0.0), p(0.0, 1.0), p(0.0, -2.0), p(1.0, 5.0)],
            vec![p(0.0, 0.0), p(3.0, 0.0), p(-1.0, 0.0), p(1.0, 5.0)],
            vec![p(1.0, 1.0), p(5.0, 2.0), p(-3.0, -3.0), p(3.0, 3.0)],
            vec![p(1.0, 5.0), p(2.0, 1.0), p(-4.0, -2.0), p(0.0, 0.0)],
        ];
        for pts in &cases {
            assert!(brute_has_collinear(pts));
            let t = first_collinear_triple(pts)
                .unwrap()
                .expect("collinear triple");
            assert_eq!(orient(pts[t.0], pts[t.1], pts[t.2]), Ordering::Equal);
            assert!(t.0 < t.1 && t.1 < t.2);
        }
    }

    #[test]
    fn general_position_sets_pass() {
        let pts = vec![
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(0.0, 1.0),
            p(2.0, 3.0),
            p(-1.0, 5.0),
        ];
        assert!(!brute_has_collinear(&pts));
        assert_eq!(first_collinear_triple(&pts).unwrap(), None);
    }

    #[test]
    fn matches_brute_force_on_small_grids() {
        // Deterministic pseudo-random points on a 6x6 grid: many collinear triples.
        let mut state: u64 = 12345;
        for _ in 0..300 {
            let mut pts = Vec::new();
            let mut keys = HashSet::new();
            for _ in 0..6 {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let x = ((state >> 33) % 6) as f64;
                let y = ((state >> 45) % 6) as f64;
                if keys.insert((x as i64, y as i64)) {
                    pts.push(p(x, y));
                }
            }
            let fast = first_collinear_triple(&pts).unwrap();
            assert_eq!(fast.is_some(), brute_has_collinear(&pts), "{pts:?}");
        }
    }

    #[test]
    fn matches_brute_force_on_inexact_near_collinear_sets() {
        // Scaled lattice points (0.1 * k is inexact) and points jittered by an
        // ulp off lines: the key filter must defer to the exact predicate.
        let mut state: u64 = 99;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            state >> 33
        };
        for _ in 0..300 {
            let mut pts: Vec<Point> = Vec::new();
            for _ in 0..7 {
                let x = 0.1 * (next() % 5) as f64;
                let mut y = 0.3 * x + 0.1 * (next() % 2) as f64;
                // (Not at y = 0: an ulp there is subnormal, and orient2d's
                // products underflow, so even the "exact" predicate is not.)
                if next() % 3 == 0 && y != 0.0 {
                    y = f64::from_bits(y.to_bits() + 1);
                }
                if !pts.iter().any(|q| q.x == x && q.y == y) {
                    pts.push(p(x, y));
                }
            }
            let fast = first_collinear_triple(&pts).unwrap();
            assert_eq!(fast.is_some(), brute_has_collinear(&pts), "{pts:?}");
        }
    }

    #[test]
    fn select_rejects_duplicates_and_collinear_candidates() {
        let cands = vec![
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(-0.0, 0.0), // duplicate of 0
            p(2.0, 0.0),  // collinear with 0, 1
            p(0.0, 1.0),
            p(1.0, 1.0),
            p(2.0, 2.0), // collinear with 0 and 5
            p(3.0, 7.0),
        ];
        assert_eq!(
            select_general_position(&cands, 10, true).unwrap(),
            vec![0, 1, 4, 5, 7]
        );
        assert_eq!(
            select_general_position(&cands, 10, false).unwrap(),
            vec![0, 1, 3, 4, 5, 6, 7]
        );
        assert_eq!(
            select_general_position(&cands, 3, true).unwrap(),
            vec![0, 1, 4]
        );
    }

    #[test]
    fn duplicates_and_nan_are_errors() {
        let dup = vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0), p(1.0, 0.0)];
        assert!(matches!(
            first_collinear_triple(&dup),
            Err(MwtError::DuplicatePoint { i: 1, j: 3, .. })
        ));
        let nan = vec![p(0.0, 0.0), p(f64::NAN, 0.0)];
        assert!(matches!(
            select_general_position(&nan, 2, true),
            Err(MwtError::NonFinite { i: 1, .. })
        ));
    }
}
