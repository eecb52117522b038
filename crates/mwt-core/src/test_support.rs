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

/// `n` points uniform in [0, w) x [0, h), drawn from `rng` (x then y).
pub fn uniform_box(rng: &mut Pcg64, n: usize, w: f64, h: f64) -> Vec<Point> {
    (0..n)
        .map(|_| Point::new(rng.random::<f64>() * w, rng.random::<f64>() * h))
        .collect()
}

/// `n` points uniform in the square of side `side` at corner (`x0`, `y0`),
/// drawn from `rng` (x then y): a dense cluster.
pub fn square_cluster(rng: &mut Pcg64, n: usize, x0: f64, y0: f64, side: f64) -> Vec<Point> {
    (0..n)
        .map(|_| {
            Point::new(
                x0 + rng.random::<f64>() * side,
                y0 + rng.random::<f64>() * side,
            )
        })
        .collect()
}

/// The `nx x ny` integer grid, x outer (many collinear and cocircular points).
pub fn grid(nx: usize, ny: usize) -> Vec<Point> {
    (0..nx)
        .flat_map(|i| (0..ny).map(move |j| Point::new(i as f64, j as f64)))
        .collect()
}
