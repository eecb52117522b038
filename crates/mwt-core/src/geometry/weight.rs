//! Edge weights and bitwise-reproducible totals.
//!
//! One weight is chosen per problem and every solver, the validator and the
//! analysis use it: `Euclidean` (the GA paper, the classical MWT) or
//! `Squared` (sum of squared lengths, which the ACO paper's reported weights
//! match; see docs/interpretation.md).

use crate::error::{MwtError, MwtResult};
use crate::geometry::points::{sort_edges, Edge, Point};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Weight {
    #[default]
    Euclidean,
    Squared,
}

impl Weight {
    pub fn parse(s: &str) -> MwtResult<Self> {
        match s {
            "euclidean" => Ok(Weight::Euclidean),
            "squared" => Ok(Weight::Squared),
            _ => Err(MwtError::param(
                "weight",
                format!("unknown weight '{s}'; choose 'euclidean' or 'squared'"),
            )),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Weight::Euclidean => "euclidean",
            Weight::Squared => "squared",
        }
    }
    /// Weight of the segment p-q.
    #[inline]
    pub fn of(self, p: Point, q: Point) -> f64 {
        match self {
            Weight::Euclidean => p.dist(q),
            Weight::Squared => p.dist2(q),
        }
    }
}

/// Neumaier's compensated summation (improved Kahan).
#[derive(Debug, Clone, Copy, Default)]
pub struct Neumaier {
    sum: f64,
    c: f64,
}

impl Neumaier {
    #[inline]
    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.c += (self.sum - t) + x;
        } else {
            self.c += (x - t) + self.sum;
        }
        self.sum = t;
    }
    #[inline]
    pub fn sum(&self) -> f64 {
        self.sum + self.c
    }
}

/// Total weight of `edges`: sorted into a canonical order (by index pair)
/// and summed with compensation, so the same edge set gives the same bits
/// whatever order a solver produced it in.
pub fn total_weight(pts: &[Point], edges: &[Edge], w: Weight) -> f64 {
    let mut es: Vec<Edge> = edges.to_vec();
    sort_edges(pts.len(), &mut es);
    let mut acc = Neumaier::default();
    for e in es {
        acc.add(w.of(pts[e.a()], pts[e.b()]));
    }
    acc.sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn order_independent_total() {
        let pts: Vec<Point> = (0..50)
            .map(|i| Point::new((i as f64 * 0.37).sin() * 1e3, (i as f64 * 1.3).cos() * 1e-3))
            .collect();
        let mut edges: Vec<Edge> = (0..49).map(|i| Edge::new(i, i + 1)).collect();
        let a = total_weight(&pts, &edges, Weight::Euclidean);
        edges.reverse();
        let b = total_weight(&pts, &edges, Weight::Euclidean);
        assert_eq!(a.to_bits(), b.to_bits());
        assert_eq!(Weight::parse("squared").unwrap(), Weight::Squared);
        assert!(Weight::parse("manhattan").is_err());
    }
}
