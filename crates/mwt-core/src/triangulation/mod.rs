//! Triangulations: the Delaunay and greedy baselines, the half-edge mesh,
//! flip descent, the vertex-edge incidence and the independent validator.

pub mod delaunay;
pub mod flips;
pub mod greedy;
pub mod incidence;
pub mod mesh;
pub mod validate;
