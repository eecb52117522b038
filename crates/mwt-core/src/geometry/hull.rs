//! Convex hull (Andrew's monotone chain with exact orientation), keeping the
//! collinear points on the hull boundary: they are hull vertices of every
//! triangulation, and they count in h for the edge count 3n - 3 - h.

use crate::geometry::points::{Edge, Point, PointSet};
use crate::geometry::predicates::orient;
use std::cmp::Ordering;

/// Indices of all points on the hull boundary, counter-clockwise, starting
/// at the lexicographically smallest point (x, then y). Collinear boundary
/// points are included in boundary order.
pub fn convex_hull(ps: &PointSet) -> Vec<usize> {
    hull_of(ps.points())
}

/// As [`convex_hull`], on raw points (no duplicates, not all collinear).
pub fn hull_of(pts: &[Point]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    idx.sort_by(|&i, &j| lex_cmp(pts[i], pts[j]));
    hull_of_sorted(pts, &idx)
}

/// Lexicographic order of points (x, then y): the order [`hull_of_sorted`] wants.
#[inline]
pub fn lex_cmp(p: Point, q: Point) -> Ordering {
    p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y))
}

/// As [`hull_of`], given `idx`: all point indices sorted by [`lex_cmp`]
/// (callers may sort them in parallel).
pub fn hull_of_sorted(pts: &[Point], idx: &[usize]) -> Vec<usize> {
    let n = pts.len();
    debug_assert_eq!(idx.len(), n);
    // Lower chain: pop only on a strict right turn, so collinear points stay.
    let mut lower: Vec<usize> = Vec::with_capacity(n);
    for &i in idx {
        while lower.len() >= 2
            && orient(
                pts[lower[lower.len() - 2]],
                pts[lower[lower.len() - 1]],
                pts[i],
            ) == Ordering::Less
        {
            lower.pop();
        }
        lower.push(i);
    }
    let mut upper: Vec<usize> = Vec::with_capacity(n);
    for &i in idx.iter().rev() {
        while upper.len() >= 2
            && orient(
                pts[upper[upper.len() - 2]],
                pts[upper[upper.len() - 1]],
                pts[i],
            ) == Ordering::Less
        {
            upper.pop();
        }
        upper.push(i);
    }
    // With collinear points kept, interior points on the segment between the
    // extreme points of a degenerate chain can appear in both chains only if
    // the whole set is collinear, which PointSet excludes.
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The hull's boundary edges (between consecutive boundary points), in
/// boundary order: part of every triangulation.
pub fn hull_edges(ps: &PointSet) -> Vec<Edge> {
    let h = convex_hull(ps);
    (0..h.len())
        .map(|i| Edge::new(h[i] as u32, h[(i + 1) % h.len()] as u32))
        .collect()
}

/// Number of points on the hull boundary (h in 3n - 3 - h).
pub fn hull_size(ps: &PointSet) -> usize {
    convex_hull(ps).len()
}

/// Number of edges of every triangulation of `ps`: 3n - 3 - h.
pub fn triangulation_edge_count(ps: &PointSet) -> usize {
    3 * ps.len() - 3 - hull_size(ps)
}

/// Twice the hull area, summed exactly enough for validation (shoelace with
/// compensated summation).
pub fn hull_area2(ps: &PointSet) -> f64 {
    let h = convex_hull(ps);
    let pts = ps.points();
    let mut acc = crate::geometry::weight::Neumaier::default();
    let o = pts[h[0]];
    for w in 1..h.len().saturating_sub(1) {
        acc.add(crate::geometry::predicates::orient_value(
            o,
            pts[h[w]],
            pts[h[w + 1]],
        ));
    }
    acc.sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn square_with_collinear_boundary_points() {
        let pts: Vec<Point> = [
            (0.0, 0.0),
            (1.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (2.0, 2.0),
            (1.0, 2.0),
            (0.0, 2.0),
            (0.0, 1.0),
            (1.0, 1.0),
        ]
        .iter()
        .map(|&(x, y)| Point::new(x, y))
        .collect();
        let ps = PointSet::new(pts).unwrap();
        let h = convex_hull(&ps);
        assert_eq!(h, vec![0, 1, 2, 3, 4, 5, 6, 7]);
        assert_eq!(triangulation_edge_count(&ps), 3 * 9 - 3 - 8);
        assert_eq!(hull_area2(&ps), 8.0);
    }
}
