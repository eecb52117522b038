//! Fixtures shared by the unit tests (compiled only for `cargo test`).

use crate::geometry::points::{Edge, Point, PointSet};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// `n` uniform points in [0, 1000]^2 from a seeded `Pcg64`.
pub fn uniform(n: usize, seed: u64) -> PointSet {
    let mut rng = Pcg64::seed_from_u64(seed);
    PointSet::new(
        (0..n)
            .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
            .collect(),
    )
    .unwrap()
}

/// The `k x k` integer lattice (many collinear and cocircular points).
pub fn lattice(k: usize) -> PointSet {
    let pts = (0..k)
        .flat_map(|i| (0..k).map(move |j| Point::new(i as f64, j as f64)))
        .collect();
    PointSet::new(pts).unwrap()
}

/// A point set from coordinate pairs.
pub fn points(xy: &[(f64, f64)]) -> PointSet {
    PointSet::new(xy.iter().map(|&(x, y)| Point::new(x, y)).collect()).unwrap()
}

/// Edges from index pairs.
pub fn edges(pairs: &[(u32, u32)]) -> Vec<Edge> {
    pairs.iter().map(|&(a, b)| Edge::new(a, b)).collect()
}
