//! Delaunay triangulation through the `spade` crate (exact predicates via
//! `robust`). Collinear points on the hull are kept as vertices: spade
//! triangulates them as the hull boundary.

use crate::error::{MwtError, MwtResult};
use crate::geometry::points::{Edge, PointSet};
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// Edges of the Delaunay triangulation of `ps`, sorted by index pair.
pub fn delaunay(ps: &PointSet) -> MwtResult<Vec<Edge>> {
    let verts: Vec<Point2<f64>> = ps.points().iter().map(|p| Point2::new(p.x, p.y)).collect();
    let dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::bulk_load_stable(verts)
        .map_err(|e| MwtError::Invalid(format!("Delaunay triangulation failed: {e:?}")))?;
    if dt.num_vertices() != ps.len() {
        return Err(MwtError::Invalid(format!(
            "Delaunay triangulation kept {} of {} points (duplicates?)",
            dt.num_vertices(),
            ps.len()
        )));
    }
    // bulk_load_stable keeps vertex handle i == input index i.
    let mut edges: Vec<Edge> = dt
        .undirected_edges()
        .map(|e| {
            let [a, b] = e.vertices();
            Edge::new(a.index() as u32, b.index() as u32)
        })
        .collect();
    edges.sort_unstable();
    Ok(edges)
}
