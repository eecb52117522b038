//! Points and validated point sets.

use crate::error::{MwtError, MwtResult};
use crate::geometry::predicates::orient;
use std::cmp::Ordering;

/// A point in the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    #[inline]
    pub fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }
    #[inline]
    pub fn dist2(self, o: Point) -> f64 {
        let dx = self.x - o.x;
        let dy = self.y - o.y;
        dx * dx + dy * dy
    }
    #[inline]
    pub fn dist(self, o: Point) -> f64 {
        self.dist2(o).sqrt()
    }
}

/// The bounding box of a point set: `x0 <= x <= x1`, `y0 <= y <= y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BBox {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl BBox {
    /// The box of `pts` (an empty slice gives an inverted box).
    pub fn of(pts: &[Point]) -> Self {
        let mut b = BBox {
            x0: f64::MAX,
            y0: f64::MAX,
            x1: f64::MIN,
            y1: f64::MIN,
        };
        for p in pts {
            b.x0 = b.x0.min(p.x);
            b.y0 = b.y0.min(p.y);
            b.x1 = b.x1.max(p.x);
            b.y1 = b.y1.max(p.y);
        }
        b
    }
    /// Width and height, at least the smallest positive f64 (so that they divide).
    pub fn extent(&self) -> (f64, f64) {
        (
            (self.x1 - self.x0).max(f64::MIN_POSITIVE),
            (self.y1 - self.y0).max(f64::MIN_POSITIVE),
        )
    }
}

/// An undirected edge between point indices, normalised so that `0 < 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Edge(pub u32, pub u32);

impl Edge {
    #[inline]
    pub fn new(a: u32, b: u32) -> Self {
        if a < b {
            Edge(a, b)
        } else {
            Edge(b, a)
        }
    }
    #[inline]
    pub fn a(self) -> usize {
        self.0 as usize
    }
    #[inline]
    pub fn b(self) -> usize {
        self.1 as usize
    }
}

/// Largest accepted |coordinate|: 2^201 (about 3.2e60), spade's `MAX_ALLOWED_VALUE`.
///
/// Together with [`COORD_MIN`] this is the range in which every predicate is
/// exact: a coordinate in it is a multiple of 2^-194 (its last bit), so the
/// products of up to four coordinate differences that `orient2d` (degree 2)
/// and spade's `incircle` (degree 4) form are multiples of 2^-776 and below
/// 2^808: neither underflows nor overflows, and Shewchuk's expansions stay
/// exact. Squared distances (< 2^405) and weight sums are far from overflow.
pub const COORD_MAX: f64 = spade::MAX_ALLOWED_VALUE;

/// Smallest accepted nonzero |coordinate|: 2^-142 (about 1.8e-43), spade's
/// `MIN_ALLOWED_VALUE`. Below it the predicates can underflow (a triangle with
/// legs of 1e-170 has an orientation determinant of 1e-340, below the
/// smallest f64). Zero is accepted.
pub const COORD_MIN: f64 = spade::MIN_ALLOWED_VALUE;

/// Is `c` a coordinate of the accepted range (0, or COORD_MIN <= |c| <= COORD_MAX)?
#[inline]
pub fn coordinate_in_range(c: f64) -> bool {
    c == 0.0 || (COORD_MIN..=COORD_MAX).contains(&c.abs())
}

/// A point set that passed input validation: at least 3 points, all finite
/// and in the accepted range (0, or [`COORD_MIN`] <= |c| <= [`COORD_MAX`]),
/// no duplicates, not all collinear. Every solver and the validator handle
/// every such set; nothing downstream checks the range again.
#[derive(Debug, Clone)]
pub struct PointSet {
    pts: Vec<Point>,
}

impl PointSet {
    /// Validate and wrap. Errors name the offending point indices.
    pub fn new(pts: Vec<Point>) -> MwtResult<Self> {
        let n = pts.len();
        for (i, p) in pts.iter().enumerate() {
            if !p.x.is_finite() || !p.y.is_finite() {
                return Err(MwtError::NonFinite { i, x: p.x, y: p.y });
            }
            if p.x.abs() > COORD_MAX || p.y.abs() > COORD_MAX {
                return Err(MwtError::TooLarge { i, x: p.x, y: p.y });
            }
            if !coordinate_in_range(p.x) || !coordinate_in_range(p.y) {
                return Err(MwtError::TooSmall { i, x: p.x, y: p.y });
            }
        }
        if n < 3 {
            return Err(MwtError::TooFewPoints { n });
        }
        if let Some((i, j)) = first_duplicate(&pts) {
            return Err(MwtError::DuplicatePoint {
                i,
                j,
                x: pts[i].x,
                y: pts[i].y,
            });
        }
        let a = pts[0];
        let b = pts[1];
        if pts
            .iter()
            .skip(2)
            .all(|&c| orient(a, b, c) == Ordering::Equal)
        {
            return Err(MwtError::AllCollinear { n });
        }
        Ok(PointSet { pts })
    }

    /// From `[x, y]` pairs.
    pub fn from_xy(xy: &[[f64; 2]]) -> MwtResult<Self> {
        Self::new(xy.iter().map(|p| Point::new(p[0], p[1])).collect())
    }

    #[inline]
    pub fn len(&self) -> usize {
        self.pts.len()
    }
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.pts.is_empty()
    }
    #[inline]
    pub fn points(&self) -> &[Point] {
        &self.pts
    }
    #[inline]
    pub fn p(&self, i: usize) -> Point {
        self.pts[i]
    }
}

/// Sort edges (every endpoint `< n`) lexicographically, as `sort_unstable`
/// would. When the edges are not much fewer than the points (a triangulation
/// has ~3n), by two stable counting passes, by the second endpoint and then
/// by the first: O(n + m), where a comparison sort of the few hundred edges
/// of a small instance cost more than all of the validator's row checks.
pub fn sort_edges(n: usize, es: &mut [Edge]) {
    if es.is_sorted() {
        return; // as some producers give them (one pass to find out)
    }
    if es.len() < n / 4 {
        es.sort_unstable();
        return;
    }
    let mut count = vec![0u32; n + 1];
    let mut tmp = vec![Edge(0, 0); es.len()];
    for e in es.iter() {
        count[e.b() + 1] += 1;
    }
    for v in 0..n {
        count[v + 1] += count[v];
    }
    for &e in es.iter() {
        tmp[count[e.b()] as usize] = e;
        count[e.b()] += 1;
    }
    count.fill(0);
    for e in &tmp {
        count[e.a() + 1] += 1;
    }
    for v in 0..n {
        count[v + 1] += count[v];
    }
    for &e in &tmp {
        es[count[e.a()] as usize] = e;
        count[e.a()] += 1;
    }
}

/// The lowest-index pair (i < j) of identical points (`==` on both
/// coordinates, so -0.0 and 0.0 are the same), if any. O(n log n).
pub fn first_duplicate(pts: &[Point]) -> Option<(usize, usize)> {
    // Sort integer keys rather than indices through a comparator: several
    // times faster at the sizes every binding call checks. `key` orders as
    // `f64::total_cmp` (the same bit trick); adding 0.0 first turns -0.0
    // into 0.0, so points that compare equal are adjacent in the order.
    let key = |v: f64| {
        let b = (v + 0.0).to_bits() as i64;
        b ^ (((b >> 63) as u64) >> 1) as i64
    };
    let mut idx: Vec<(i64, i64, u32)> = pts
        .iter()
        .enumerate()
        .map(|(i, p)| (key(p.x), key(p.y), i as u32))
        .collect();
    idx.sort_unstable();
    let mut best: Option<(usize, usize)> = None;
    for w in idx.windows(2) {
        let (i, j) = (w[0].2 as usize, w[1].2 as usize);
        if pts[i].x == pts[j].x && pts[i].y == pts[j].y {
            let cand = (i.min(j), i.max(j));
            if best.is_none_or(|b| cand < b) {
                best = Some(cand);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn rejects_bad_sets() {
        let p = |x, y| Point::new(x, y);
        assert!(matches!(
            PointSet::new(vec![p(0.0, 0.0), p(1.0, 0.0)]),
            Err(MwtError::TooFewPoints { n: 2 })
        ));
        assert!(matches!(
            PointSet::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)]),
            Err(MwtError::AllCollinear { n: 3 })
        ));
        assert!(matches!(
            PointSet::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0), p(1.0, 0.0)]),
            Err(MwtError::DuplicatePoint { i: 1, j: 3, .. })
        ));
        assert!(matches!(
            PointSet::new(vec![p(0.0, 0.0), p(f64::NAN, 0.0), p(0.0, 1.0)]),
            Err(MwtError::NonFinite { i: 1, .. })
        ));
        assert!(matches!(
            PointSet::new(vec![p(0.0, 0.0), p(1e200, 0.0), p(0.0, 1.0)]),
            Err(MwtError::TooLarge { i: 1, .. })
        ));
        assert!(matches!(
            PointSet::new(vec![p(0.0, 0.0), p(1e-170, 0.0), p(0.0, 1.0)]),
            Err(MwtError::TooSmall { i: 1, .. })
        ));
        assert!(PointSet::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)]).is_ok());
        // -0.0 == 0.0, even with another point sorting between them.
        assert!(matches!(
            PointSet::new(vec![p(-0.0, 5.0), p(-0.0, 6.0), p(1.0, 0.0), p(0.0, 5.0)]),
            Err(MwtError::DuplicatePoint { i: 0, j: 3, .. })
        ));
    }

    #[test]
    fn sort_edges_is_the_lexicographic_sort_on_both_paths() {
        // Many edges on few points (counting passes) and few on many
        // (comparison sort), duplicates included, both orientations.
        for (n, m) in [(7u32, 60usize), (1000, 30)] {
            let mut es: Vec<Edge> = (0..m as u32)
                .map(|k| Edge::new((k * 7 + 3) % n, (k * k + 1) % n))
                .filter(|e| e.0 != e.1)
                .collect();
            es.push(es[0]);
            let mut want = es.clone();
            want.sort_unstable();
            sort_edges(n as usize, &mut es);
            assert_eq!(es, want, "n={n}");
        }
    }

    #[test]
    fn the_accepted_range_is_spades_and_inclusive() {
        assert_eq!(COORD_MAX, 2f64.powi(201));
        assert_eq!(COORD_MIN, 2f64.powi(-142));
        let p = |x, y| Point::new(x, y);
        let edge = vec![p(0.0, 0.0), p(COORD_MIN, 0.0), p(-COORD_MAX, COORD_MAX)];
        assert!(PointSet::new(edge).is_ok());
        let beyond = f64::from_bits(COORD_MAX.to_bits() + 1);
        assert!(matches!(
            PointSet::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, -beyond)]),
            Err(MwtError::TooLarge { i: 2, .. })
        ));
        let below = f64::from_bits(COORD_MIN.to_bits() - 1);
        assert!(matches!(
            PointSet::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(-below, 1.0)]),
            Err(MwtError::TooSmall { i: 2, .. })
        ));
    }
}
