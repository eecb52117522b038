//! mwt-core: the pure-Rust core of the mwt experiment framework.
//!
//! Geometry with exact predicates (Shewchuk's adaptive orientation through the
//! `robust` crate), validated point sets, weight functions, baseline
//! triangulations, candidate-edge structures and the solvers (ACO, GA, exact).
//! No Python here: the PyO3 bindings live in `crates/mwt-py`.
//!
//! The folders are the layers, each using only those above it in this list:
//! [`geometry`] (points, exact predicates, hull, weights), [`index`] (spatial
//! grids), [`triangulation`] (baselines, the half-edge mesh, flips, the
//! validator) and one folder per solver ([`aco`], [`ga`], [`exact`]), each
//! holding what only it uses.

pub mod error;
pub mod geometry;
pub mod index;
pub mod triangulation;

// Solvers: one folder each.
pub mod aco;
pub mod exact;
pub mod ga;

#[cfg(test)]
pub(crate) mod test_support;

pub use error::{MwtError, MwtResult};
pub use geometry::points::{Edge, Point, PointSet};
pub use geometry::weight::Weight;
