//! Spatial indexes over a point set. They only narrow searches; every
//! decision is made by the exact predicates of [`crate::geometry`].

pub mod neighbour_grid;
pub mod range_grid;
pub mod segment_grid;
