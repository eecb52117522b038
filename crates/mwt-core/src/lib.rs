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

/// `impl FromStr` for an enum whose values are named choices of a declared
/// parameter (the names of `mwt/solvers/*.py`):
/// `choices!(Heuristic, "heuristic", { "inverse_distance" => Heuristic::InverseDistance, ... })`.
/// The Python boundary has checked the name; the error is for Rust callers.
macro_rules! choices {
    ($ty:ty, $param:literal, { $($name:literal => $value:expr),+ $(,)? }) => {
        impl std::str::FromStr for $ty {
            type Err = crate::error::MwtError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($name => Ok($value),)+
                    _ => Err(crate::error::MwtError::param(
                        $param,
                        format!("unknown value '{}'; choose one of {}", s, [$($name),+].join(", ")),
                    )),
                }
            }
        }
    };
}

pub mod error;
pub mod geometry;
pub mod index;
pub mod protocol;
pub mod triangulation;

// Solvers: one folder each.
pub mod aco;
pub mod exact;
pub mod flip_search;
pub mod ga;

#[cfg(test)]
pub(crate) mod test_support;

pub use error::{MwtError, MwtResult};
pub use geometry::points::{Edge, Point, PointSet};
pub use geometry::weight::Weight;
