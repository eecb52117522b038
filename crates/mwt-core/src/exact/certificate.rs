//! The certificate of an exact solve: what was proven and how.
//!
//! `optimal` holds when every face was solved to completion (DP on simple
//! faces, a finished branch and bound on the others); then `lower_bound`
//! equals the weight up to the double-double tie tolerance. Otherwise
//! `lower_bound` is the skeleton weight plus, per face, the optimum or the
//! smallest bound over the branches left open, and `gap` is
//! (weight - lower_bound) / weight.

use crate::geometry::points::{Edge, Point};

#[derive(Debug, Clone, Default)]
pub struct Certificate {
    pub optimal: bool,
    pub weight: f64,
    pub lower_bound: f64,
    pub gap: f64,
    pub candidate_edges: usize,
    pub empty_triangles: usize,
    pub alive_edges: usize,
    pub skeleton_edges: usize,
    /// Faces solved without search: triangles (already complete).
    pub triangle_faces: usize,
    /// Simple faces solved by the polygon DP (more than 3 corners).
    pub simple_faces: usize,
    /// Faces with holes or isolated points (branch and bound).
    pub nonsimple_faces: usize,
    /// Largest boundary walk among the faces (corners).
    pub largest_face: usize,
    /// Per non-simple face: (components, possible edges, leaves, pruned, optimal).
    pub nonsimple_details: Vec<(usize, usize, usize, usize, bool)>,
    pub lmt_checks: usize,
    /// Seconds per phase: candidates, triangles, skeleton, faces.
    pub seconds: [f64; 4],
}

/// Why [`check_triangulation`] failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckError {
    /// The number of edges (not 3n - 3 - h).
    Count(usize),
    /// Edge `k` of the list crosses or touches another one.
    Crossing(usize),
}

/// Independent sanity checks of a returned triangulation: the edge count of
/// every triangulation (3n - 3 - h) and no two edges crossing or touching.
/// Quadratic-free: uses the crossing test of the skeleton module. The
/// answer does not depend on the numbering of the points.
pub fn check_triangulation(
    pts: &[Point],
    edges: &[Edge],
    expected: usize,
    grid: &crate::index::range_grid::RangeGrid,
) -> Result<(), CheckError> {
    if edges.len() != expected {
        return Err(CheckError::Count(edges.len()));
    }
    let alive = vec![true; edges.len()];
    let free = super::lmt_skeleton::uncrossed(pts, edges, &alive, grid);
    match free.iter().position(|&f| !f) {
        Some(k) => Err(CheckError::Crossing(k)),
        None => Ok(()),
    }
}
