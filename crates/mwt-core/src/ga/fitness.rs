//! §2.2 Fitness: f(M) = sum over all pairs of l_ij (1 - m_ij), i.e. the
//! total length of all n(n-1)/2 segments minus the triangulation's weight.
//! Maximising f is minimising the weight. `l_ij` is the chosen weight of the
//! segment (Euclidean as in the paper, or squared).
//!
//! Incremental and exact: every segment weight is also held as a
//! fixed-point integer (`i128`, scaled by a power of two so that any
//! triangulation's total stays below 2^120), and a string's weight is the
//! integer sum of its edges, updated by +-l at each flip or exchange. Integer
//! sums have no rounding and no order: the same edge set always has the same
//! weight whatever path produced it, with no drift over generations and no
//! re-summation per offspring. Each length is rounded once to 2^-s of the
//! longest total (a relative resolution below 2^-100). The f64 weight
//! reported in the trace is the integer converted back (within an ulp or so
//! of [`crate::geometry::weight::total_weight`]; the final result is re-summed
//! canonically). Since f carries the large constant total, the operators
//! work on weights: (f_max - f) / (f_max - f_min) = (w - w_min) / (w_max - w_min).

use super::encoding::{EdgeBits, PairIndex};
use crate::geometry::points::Point;
use crate::geometry::weight::{Neumaier, Weight};

/// Per-pair segment weights and their total.
#[derive(Debug, Clone)]
pub struct Lengths {
    len: Vec<f64>,
    fixed: Vec<i128>,
    /// Fixed-point exponent: fixed = round(l * 2^shift).
    shift: i32,
    /// 2^-shift as two representable factors (for [`Lengths::to_f64`]).
    unscale: (f64, f64),
    total: f64,
}

/// x * 2^e in two steps, so that 2^e need not be representable.
#[inline]
fn ldexp(x: f64, e: i32) -> f64 {
    let h = e / 2;
    x * 2f64.powi(h) * 2f64.powi(e - h)
}

impl Lengths {
    pub fn new(pts: &[Point], pairs: &PairIndex, w: Weight) -> Self {
        let len: Vec<f64> = (0..pairs.len())
            .map(|k| {
                let e = pairs.edge(k);
                w.of(pts[e.a()], pts[e.b()])
            })
            .collect();
        let mut acc = Neumaier::default();
        for &l in &len {
            acc.add(l);
        }
        // Any triangulation has < 3n edges: 3n * max_len * 2^shift <= 2^120.
        let max_len = len.iter().copied().fold(0.0f64, f64::max);
        let bound = 3.0 * pairs.n() as f64 * max_len;
        let shift = if bound > 0.0 {
            120 - bound.log2().ceil() as i32
        } else {
            0
        };
        let fixed = len
            .iter()
            .map(|&l| ldexp(l, shift).round() as i128)
            .collect();
        let h = -shift / 2;
        Lengths {
            len,
            fixed,
            shift,
            unscale: (2f64.powi(h), 2f64.powi(-shift - h)),
            total: acc.sum(),
        }
    }
    /// The fixed-point exponent s: fixed = round(l * 2^s).
    pub fn shift(&self) -> i32 {
        self.shift
    }
    /// Fixed-point weight of pair k.
    #[inline]
    pub fn fixed_of(&self, k: usize) -> i128 {
        self.fixed[k]
    }
    /// Exact fixed-point weight of the edge set `bits`.
    pub fn fixed_weight(&self, bits: &EdgeBits) -> i128 {
        bits.iter().map(|k| self.fixed[k]).sum()
    }
    /// A fixed-point weight as f64 (correctly rounded conversion, then an
    /// exact power-of-two scaling).
    #[inline]
    pub fn to_f64(&self, fixed: i128) -> f64 {
        fixed as f64 * self.unscale.0 * self.unscale.1
    }
    /// Weight l_ij of pair k.
    #[inline]
    pub fn of(&self, k: usize) -> f64 {
        self.len[k]
    }
    /// Sum of l_ij over all pairs (the constant of §2.2).
    #[inline]
    pub fn total(&self) -> f64 {
        self.total
    }
    /// Weight of the triangulation whose edges are `bits` in f64: canonical
    /// order, compensated, bitwise equal to `total_weight`.
    pub fn weight(&self, bits: &EdgeBits) -> f64 {
        let mut acc = Neumaier::default();
        for (i, &word) in bits.words().iter().enumerate() {
            let mut x = word;
            while x != 0 {
                let t = x.trailing_zeros() as usize;
                acc.add(self.len[i * 64 + t]);
                x &= x - 1;
            }
        }
        acc.sum()
    }
    /// Fitness f(M) = total - weight (§2.2).
    #[inline]
    pub fn fitness(&self, weight: f64) -> f64 {
        self.total - weight
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::points::Point;

    #[test]
    fn fixed_point_is_exact_and_close() {
        for (scale, w) in [
            (1.0, Weight::Euclidean),
            (1e-100, Weight::Euclidean),
            (1e140, Weight::Squared),
        ] {
            let pts: Vec<Point> = (0..30)
                .map(|i| {
                    Point::new(
                        (i as f64 * 0.77).sin() * scale,
                        (i as f64 * 1.31).cos() * scale,
                    )
                })
                .collect();
            let pairs = PairIndex::new(30);
            let l = Lengths::new(&pts, &pairs, w);
            let mut bits = EdgeBits::new(pairs.len());
            for k in (0..pairs.len()).step_by(5) {
                bits.set(k);
            }
            let f = l.fixed_weight(&bits);
            let exact = l.weight(&bits);
            assert!(((l.to_f64(f) - exact) / exact).abs() < 1e-14, "{scale}");
            // Order independence is trivial for integers; +-updates are exact.
            let k = 7;
            let g = f + l.fixed_of(k) - l.fixed_of(k);
            assert_eq!(f, g);
        }
    }
}
