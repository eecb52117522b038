//! Double-double arithmetic (about 106 significant bits) for the decisions of
//! the exact solver: edge weights and sums of them are carried as unevaluated
//! pairs `hi + lo` (Dekker; Knuth's TwoSum; FMA-based TwoProduct), so that
//! near-ties between sums of square roots are decided far below the
//! resolution of an f64 total. Two values closer than [`TIE_REL`] (relative)
//! count as equal and the caller breaks the tie by a canonical order.

use crate::geometry::points::Point;
use crate::geometry::weight::Weight;
use std::cmp::Ordering;

/// A double-double number `hi + lo` with |lo| <= ulp(hi) / 2.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

/// Relative difference below which two double-double sums are a tie: well
/// above the accumulated rounding of a sum of up to ~10^8 terms at 2^-104
/// each, far below the 2^-53 resolution of the reported f64 weight.
pub const TIE_REL: f64 = 1e-24;

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    pub const INFINITY: Dd = Dd {
        hi: f64::INFINITY,
        lo: 0.0,
    };

    #[inline]
    pub fn from_f64(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }
    #[inline]
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
    #[inline]
    pub fn is_finite(self) -> bool {
        self.hi.is_finite()
    }

    /// Sum (Bailey's accurate double-double addition).
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn add(self, o: Dd) -> Dd {
        if !self.hi.is_finite() || !o.hi.is_finite() {
            return Dd::from_f64(self.hi + o.hi);
        }
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }

    /// Square root of a non-negative double-double (one Newton step from the
    /// f64 root; error about 2^-104 relative).
    pub fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::ZERO;
        }
        let s = self.hi.sqrt();
        let (p, pe) = two_prod(s, s);
        // residual = self - s^2, computed in double-double
        let r = self.add(Dd { hi: -p, lo: -pe });
        let corr = r.to_f64() / (2.0 * s);
        let (hi, lo) = quick_two_sum(s, corr);
        Dd { hi, lo }
    }

    /// Compare with a relative tie tolerance: `Equal` if |a - b| <=
    /// TIE_REL * max(|a|, |b|).
    #[inline]
    pub fn cmp_tol(self, o: Dd) -> Ordering {
        if self.hi == f64::INFINITY || o.hi == f64::INFINITY {
            return self.hi.partial_cmp(&o.hi).unwrap_or(Ordering::Equal);
        }
        let d = self.add(Dd {
            hi: -o.hi,
            lo: -o.lo,
        });
        let scale = self.hi.abs().max(o.hi.abs());
        let dv = d.to_f64();
        if dv.abs() <= TIE_REL * scale {
            Ordering::Equal
        } else if dv < 0.0 {
            Ordering::Less
        } else {
            Ordering::Greater
        }
    }
}

/// Squared distance of p and q as a double-double (exact differences via
/// TwoSum, exact squares via TwoProduct).
pub fn dist2_dd(p: Point, q: Point) -> Dd {
    let (dx, ex) = two_sum(p.x, -q.x);
    let (dy, ey) = two_sum(p.y, -q.y);
    // (dx + ex)^2 = dx^2 + 2 dx ex + ex^2; the last term is below 2^-106.
    let (xx, xxe) = two_prod(dx, dx);
    let (yy, yye) = two_prod(dy, dy);
    let cross = 2.0 * (dx * ex + dy * ey) + ex * ex + ey * ey;
    Dd { hi: xx, lo: xxe }
        .add(Dd { hi: yy, lo: yye })
        .add(Dd::from_f64(cross))
}

/// The weight of segment p-q as a double-double.
pub fn weight_dd(w: Weight, p: Point, q: Point) -> Dd {
    let d2 = dist2_dd(p, q);
    match w {
        Weight::Euclidean => d2.sqrt(),
        Weight::Squared => d2,
    }
}

/// Sum of edge weights as a double-double.
pub fn sum_dd(ws: impl IntoIterator<Item = Dd>) -> Dd {
    ws.into_iter().fold(Dd::ZERO, Dd::add)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn sqrt_and_ties() {
        let two = Dd::from_f64(2.0).sqrt();
        // sqrt(2)^2 - 2 below 1e-30
        let (p, pe) = two_prod(two.hi, two.hi);
        let sq = Dd { hi: p, lo: pe }.add(Dd::from_f64(2.0 * two.hi * two.lo));
        assert!((sq.to_f64() - 2.0).abs() < 1e-15);
        assert!(sq.add(Dd::from_f64(-2.0)).to_f64().abs() < 1e-30);
        // sqrt(2) + sqrt(8) == 3 sqrt(2): a tie, whatever the f64 rounding says.
        let a = Dd::from_f64(2.0).sqrt().add(Dd::from_f64(8.0).sqrt());
        let b = Dd::from_f64(18.0).sqrt();
        assert_eq!(a.cmp_tol(b), Ordering::Equal);
        // A real difference of 1e-14 relative is seen.
        let c = Dd::from_f64(18.0 * (1.0 + 1e-14)).sqrt();
        assert_eq!(a.cmp_tol(c), Ordering::Less);
        let d = dist2_dd(Point::new(0.1, 0.2), Point::new(0.4, 0.6));
        assert!((d.to_f64() - 0.25).abs() < 1e-16);
    }
}
