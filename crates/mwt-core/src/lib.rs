//! mwt-core: the pure-Rust core of the mwt experiment framework.
//!
//! Geometry with exact predicates (Shewchuk's adaptive orientation through the
//! `robust` crate), validated point sets, weight functions, baseline
//! triangulations, candidate-edge structures and the solvers (ACO, GA, exact).
//! No Python here: the PyO3 bindings live in `crates/mwt-py`.

// Geometry: points, exact predicates, hull, weights, spatial indexes.
pub mod bucket_queue;
pub mod error;
pub mod exact_dist;
pub mod general_position;
pub mod grid;
pub mod hull;
pub mod hull_filter;
pub mod incidence;
pub mod neighbour_grid;
pub mod point_grid;
pub mod points;
pub mod predicates;
pub mod weight;

// Triangulations: baselines, the half-edge mesh, flips, the validator.
pub mod delaunay;
pub mod greedy;
pub mod local_search;
pub mod mesh;
pub mod validate;

// Edge sets the solvers share.
pub mod crossing;
pub mod diamond;
pub mod rng_graph;

// Solvers: one folder each.
pub mod aco;
pub mod exact;
pub mod flip_search;
pub mod ga;

#[cfg(test)]
pub(crate) mod test_support;

pub use error::{MwtError, MwtResult};
pub use points::{Edge, Point, PointSet};
pub use weight::Weight;
