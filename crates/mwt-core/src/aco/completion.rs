//! Completion of a partial solution whose candidates ran out (restricted
//! candidate sets only): the constrained Delaunay triangulation of the points
//! with the partial solution's edges as constraints contains them all and
//! triangulates the remaining faces.

use crate::geometry::points::{Edge, PointSet};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
use std::collections::HashSet;

/// Edges to add to `have` (non-crossing, none through a point) to make a
/// triangulation. Sorted.
pub fn complete_with_cdt(ps: &PointSet, have: &[Edge]) -> Vec<Edge> {
    let verts: Vec<Point2<f64>> = ps.points().iter().map(|p| Point2::new(p.x, p.y)).collect();
    let cons: Vec<[usize; 2]> = have.iter().map(|e| [e.a(), e.b()]).collect();
    // Vertex order is kept (no duplicates in a PointSet): handle i == point i.
    let cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(verts, cons)
        .expect("a validated point set loads into a CDT");
    let present: HashSet<Edge> = have.iter().copied().collect();
    let mut extra: Vec<Edge> = cdt
        .undirected_edges()
        .map(|e| {
            let [a, b] = e.vertices();
            Edge::new(a.index() as u32, b.index() as u32)
        })
        .filter(|e| !present.contains(e))
        .collect();
    extra.sort_unstable();
    extra
}
