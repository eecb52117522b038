//! Exact comparison of squared distances between f64 points.
//!
//! `dx*dx + dy*dy` in floating point rounds (the difference, each square
//! and the sum), so two different squared lengths can compare equal or in
//! the wrong order. [`cmp_dist2`] first compares the rounded values and
//! only when they are within their error bound evaluates the difference
//! exactly, as a floating-point expansion (Shewchuk, "Adaptive precision
//! floating-point arithmetic and fast robust geometric predicates", 1997:
//! Two-Sum, Two-Product with FMA, Grow-Expansion). Exact for all inputs
//! whose products do not underflow (coordinates differences above ~1e-150,
//! which `PointSet` does not otherwise restrict; below that the comparison
//! is still correct whenever the rounded values differ by more than their
//! error bound).

use crate::geometry::points::Point;
use std::cmp::Ordering;

/// Relative error bound of the rounded `dx*dx + dy*dy`: at most
/// (1+u)^4 - 1 ~ 4.45e-16 with u = 2^-53; 1e-15 leaves slack.
pub const DIST2_RELERR: f64 = 1e-15;

/// Rounded squared distance (the fast estimate).
#[inline]
pub fn dist2(p: Point, q: Point) -> f64 {
    let dx = q.x - p.x;
    let dy = q.y - p.y;
    dx * dx + dy * dy
}

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s, err)
}

#[inline]
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// The six exact terms of (x1 - x0)^2 summed over one axis difference.
#[inline]
fn square_terms(x1: f64, x0: f64, out: &mut [f64; 6]) {
    let (h, l) = two_sum(x1, -x0);
    let (a, b) = two_product(h, h);
    let (c, d) = two_product(2.0 * h, l);
    let (e, f) = two_product(l, l);
    *out = [a, b, c, d, e, f];
}

/// Exact sign of the sum of `terms` (Grow-Expansion with zero elimination:
/// the expansion stays non-overlapping with increasing magnitudes, so its
/// last non-zero component carries the sign of the sum).
fn sign_of_sum(terms: &[f64]) -> Ordering {
    let mut e = [0.0f64; 32];
    let mut len = 0usize;
    for &t in terms {
        let mut q = t;
        let mut k = 0usize;
        for i in 0..len {
            let (s, err) = two_sum(q, e[i]);
            if err != 0.0 {
                e[k] = err;
                k += 1;
            }
            q = s;
        }
        if q != 0.0 {
            e[k] = q;
            k += 1;
        }
        len = k;
    }
    if len == 0 {
        Ordering::Equal
    } else {
        e[len - 1].partial_cmp(&0.0).unwrap_or(Ordering::Equal)
    }
}

/// Exact comparison of |p0 p1|^2 with |q0 q1|^2.
pub fn cmp_dist2(p0: Point, p1: Point, q0: Point, q1: Point) -> Ordering {
    let a = dist2(p0, p1);
    let b = dist2(q0, q1);
    let tol = DIST2_RELERR * a.max(b);
    if a < b - tol {
        return Ordering::Less;
    }
    if a > b + tol {
        return Ordering::Greater;
    }
    cmp_dist2_exact(p0, p1, q0, q1)
}

/// The exact comparison without the floating-point filter.
pub fn cmp_dist2_exact(p0: Point, p1: Point, q0: Point, q1: Point) -> Ordering {
    let mut terms = [0.0f64; 24];
    let mut t = [0.0f64; 6];
    square_terms(p1.x, p0.x, &mut t);
    terms[0..6].copy_from_slice(&t);
    square_terms(p1.y, p0.y, &mut t);
    terms[6..12].copy_from_slice(&t);
    square_terms(q1.x, q0.x, &mut t);
    for (d, s) in terms[12..18].iter_mut().zip(t.iter()) {
        *d = -s;
    }
    square_terms(q1.y, q0.y, &mut t);
    for (d, s) in terms[18..24].iter_mut().zip(t.iter()) {
        *d = -s;
    }
    sign_of_sum(&terms)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn equal_and_near_equal_lengths() {
        // Exactly equal by symmetry.
        assert_eq!(
            cmp_dist2(p(0.1, 0.2), p(0.3, 0.7), p(0.0, 0.0), p(0.2, 0.5)),
            cmp_dist2_exact(p(0.1, 0.2), p(0.3, 0.7), p(0.0, 0.0), p(0.2, 0.5))
        );
        assert_eq!(
            cmp_dist2(p(0.0, 0.0), p(3.0, 4.0), p(1.0, 1.0), p(6.0, 1.0)),
            Ordering::Equal
        );
        // 1 + 2^-52 apart: rounded squares collide, exact differs.
        let x = 1.0 + f64::EPSILON;
        assert_eq!(
            cmp_dist2(p(0.0, 0.0), p(x, 0.0), p(0.0, 0.0), p(0.0, 1.0)),
            Ordering::Greater
        );
        // Differences that round: 1e16 + 1 - 1e16.
        assert_eq!(
            cmp_dist2(p(1e16, 0.0), p(1e16 + 2.0, 0.0), p(0.0, 0.0), p(2.0, 0.0)),
            Ordering::Equal
        );
        let a = p(0.1, 0.0);
        let b = p(0.3, 0.0);
        let c = p(0.0, 0.1);
        let d = p(0.0, 0.3);
        // 0.3 - 0.1 along x or y: identical exact lengths.
        assert_eq!(cmp_dist2(a, b, c, d), Ordering::Equal);
    }

    #[test]
    fn matches_rational_arithmetic_on_small_integers() {
        // With integer coordinates below 2^20 the rounded value is exact.
        let pts: Vec<Point> = (0..40)
            .map(|i| p(((i * 7919) % 97) as f64, ((i * 104729) % 89) as f64))
            .collect();
        for w in pts.windows(4) {
            let e = |a: Point, b: Point| (b.x - a.x).powi(2) + (b.y - a.y).powi(2);
            let want = e(w[0], w[1]).partial_cmp(&e(w[2], w[3])).unwrap();
            assert_eq!(cmp_dist2_exact(w[0], w[1], w[2], w[3]), want);
        }
    }
}
