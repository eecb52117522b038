//! Convex hull for large sets: Akl and Toussaint's throw-away heuristic in
//! front of the monotone chain of [`crate::geometry::hull::hull_of`].
//!
//! S. G. Akl and G. T. Toussaint, "A fast convex hull algorithm",
//! Information Processing Letters 7(5), 1978: every point strictly inside
//! the quadrilateral of the four axis-extreme points is strictly inside the
//! hull, so it can be dropped before sorting. For uniform points almost all
//! are dropped with four exact `orient` tests each.

use crate::geometry::hull::hull_of;
use crate::geometry::points::Point;
use crate::geometry::predicates::orient;
use std::cmp::Ordering;

/// Exactly the list of [`hull_of`] (all boundary points, collinear ones
/// included, counter-clockwise from the lexicographically smallest point).
pub fn hull_of_filtered(pts: &[Point]) -> Vec<usize> {
    let lex = |i: usize, j: usize| {
        pts[i]
            .x
            .total_cmp(&pts[j].x)
            .then(pts[i].y.total_cmp(&pts[j].y))
    };
    let yx = |i: usize, j: usize| {
        pts[i]
            .y
            .total_cmp(&pts[j].y)
            .then(pts[i].x.total_cmp(&pts[j].x))
    };
    let n = pts.len();
    let (mut l, mut r, mut b, mut t) = (0, 0, 0, 0);
    for i in 1..n {
        if lex(i, l) == Ordering::Less {
            l = i;
        }
        if lex(i, r) == Ordering::Greater {
            r = i;
        }
        if yx(i, b) == Ordering::Less {
            b = i;
        }
        if yx(i, t) == Ordering::Greater {
            t = i;
        }
    }
    // Counter-clockwise: leftmost, bottom, rightmost, top; repeats dropped.
    let mut quad: Vec<usize> = Vec::with_capacity(4);
    for v in [l, b, r, t] {
        if quad.last() != Some(&v) && quad.first() != Some(&v) {
            quad.push(v);
        }
    }
    if quad.len() < 3 {
        return hull_of(pts);
    }
    // The quadrilateral's sides, once (no index arithmetic per point).
    let k = quad.len();
    let mut sides = [(Point::new(0.0, 0.0), Point::new(0.0, 0.0)); 4];
    for e in 0..k {
        sides[e] = (pts[quad[e]], pts[quad[(e + 1) % k]]);
    }
    let sides = &sides[..k];
    let strictly_inside = |p: Point| {
        sides
            .iter()
            .all(|&(a, b)| orient(a, b, p) == Ordering::Greater)
    };
    let keep: Vec<usize> = (0..n).filter(|&i| !strictly_inside(pts[i])).collect();
    let sub: Vec<Point> = keep.iter().map(|&i| pts[i]).collect();
    hull_of(&sub).into_iter().map(|j| keep[j]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_as_monotone_chain() {
        // Integer grid (many collinear boundary points) and a scattered set.
        let mut grid = Vec::new();
        for i in 0..9 {
            for j in 0..7 {
                grid.push(Point::new(i as f64, j as f64));
            }
        }
        let scattered: Vec<Point> = (0..500)
            .map(|i| {
                let t = i as f64 * 0.7;
                Point::new(t.sin() * (1 + i % 17) as f64, t.cos() * (1 + i % 13) as f64)
            })
            .collect();
        let diamond = vec![
            Point::new(0.0, 1.0),
            Point::new(1.0, 0.0),
            Point::new(2.0, 1.0),
            Point::new(1.0, 2.0),
            Point::new(1.0, 1.0),
        ];
        for pts in [grid, scattered, diamond] {
            assert_eq!(hull_of_filtered(&pts), hull_of(&pts));
        }
    }
}
