//! Geometry: points and validated point sets, exact predicates, exact
//! distance comparison, the convex hull, edge weights, general position.

pub mod exact_dist;
pub mod general_position;
pub mod hull;
pub mod hull_filter;
pub mod points;
pub mod predicates;
pub mod weight;
