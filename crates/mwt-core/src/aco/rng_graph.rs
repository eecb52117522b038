//! The Relative Neighbourhood Graph (RNG), the "2-skeleton" that every ant of
//! the ACO starts from (Dorzán et al., §IV: "we start with a partial solution
//! composed by the edges of the Relative Neighborhood Graph").
//!
//! Edge (p, q) is kept iff no third point r lies in the open lune of p and q:
//! `max(d(p,r), d(q,r)) < d(p,q)`. The lune is open, so a point at exactly
//! distance d(p,q) from p or q (an equilateral triangle) does not remove the
//! edge.
//!
//! Degenerate inputs. A point r in the relative interior of segment pq is at
//! distance < d(p,q) from both ends, so it lies in the lune and removes pq: in
//! exact arithmetic no RNG edge passes through a third point. Distances are
//! compared in f64 (squared lengths), which could in principle round such a
//! near-tie the wrong way, so the result is additionally filtered with the
//! exact predicate [`point_in_segment_interior`]: an edge through a third input
//! point never enters the RNG, whatever the rounding. With the closed diametral
//! disk of an RNG edge free of other points, every RNG edge is an edge of every
//! Delaunay triangulation, hence RNG ⊆ [`delaunay`]; the fast path uses this.
//!
//! Two implementations: [`rng_brute_force`] (O(n^3), the reference used in
//! tests) and [`relative_neighbourhood_graph`] (Delaunay edges filtered by a
//! uniform-grid lune query, about O(n log n) on uniform inputs).

use crate::error::MwtResult;
use crate::geometry::points::{Edge, Point, PointSet};
use crate::geometry::predicates::point_in_segment_interior;
use crate::index::neighbour_grid::NeighbourGrid;
use crate::triangulation::delaunay::delaunay;

/// Is r strictly inside the lune of p and q (squared distances, f64)?
#[inline]
fn in_open_lune(p: Point, q: Point, r: Point) -> bool {
    let d = p.dist2(q);
    p.dist2(r) < d && q.dist2(r) < d
}

/// RNG by definition, checking every third point for every pair: O(n^3).
/// Sorted edges. The reference implementation for tests and tiny inputs.
pub fn rng_brute_force(ps: &PointSet) -> Vec<Edge> {
    let pts = ps.points();
    let n = pts.len();
    let mut out = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            let (p, q) = (pts[a], pts[b]);
            let blocked = (0..n).any(|r| {
                r != a
                    && r != b
                    && (in_open_lune(p, q, pts[r]) || point_in_segment_interior(p, q, pts[r]))
            });
            if !blocked {
                out.push(Edge::new(a as u32, b as u32));
            }
        }
    }
    out
}

/// The RNG as the subgraph of the Delaunay triangulation whose lunes are
/// empty; lunes are searched in a uniform grid. Sorted edges; equal to
/// [`rng_brute_force`] (tested).
pub fn relative_neighbourhood_graph(ps: &PointSet) -> MwtResult<Vec<Edge>> {
    let pts = ps.points();
    let grid = NeighbourGrid::new(pts);
    let mut out = Vec::new();
    for e in delaunay(ps)? {
        let (a, b) = (e.a(), e.b());
        let (p, q) = (pts[a], pts[b]);
        let d = p.dist(q);
        // The lune lies in the box of the two disks' intersection: within d of
        // both ends (the whole disk box of radius d around the midpoint is a
        // safe superset).
        let m = Point::new(0.5 * (p.x + q.x), 0.5 * (p.y + q.y));
        let lo = Point::new(m.x - d, m.y - d);
        let hi = Point::new(m.x + d, m.y + d);
        let blocked = grid.any_in_box(lo, hi, |r| {
            r != a
                && r != b
                && (in_open_lune(p, q, pts[r]) || point_in_segment_interior(p, q, pts[r]))
        });
        if !blocked {
            out.push(e);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn set(v: &[(f64, f64)]) -> PointSet {
        PointSet::new(v.iter().map(|&(x, y)| Point::new(x, y)).collect()).unwrap()
    }

    #[test]
    fn grid_keeps_only_unit_edges() {
        let mut v = Vec::new();
        for x in 0..4 {
            for y in 0..3 {
                v.push((x as f64, y as f64));
            }
        }
        let ps = set(&v);
        let rng = relative_neighbourhood_graph(&ps).unwrap();
        assert_eq!(rng, rng_brute_force(&ps));
        // 4x3 grid: 3*3 horizontal + 4*2 vertical unit edges.
        assert_eq!(rng.len(), 17);
        for e in &rng {
            assert_eq!(ps.p(e.a()).dist2(ps.p(e.b())), 1.0);
        }
    }

    #[test]
    fn collinear_runs_never_pass_through_points() {
        // Points on a line plus one apex: the long edges through the run are excluded.
        let ps = set(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (1.5, 5.0)]);
        let rng = relative_neighbourhood_graph(&ps).unwrap();
        assert_eq!(rng, rng_brute_force(&ps));
        for e in &rng {
            for r in 0..ps.len() {
                assert!(!point_in_segment_interior(
                    ps.p(e.a()),
                    ps.p(e.b()),
                    ps.p(r)
                ));
            }
        }
        assert!(rng.contains(&Edge(0, 1)) && !rng.contains(&Edge(0, 2)));
    }

    #[test]
    fn lune_boundary_tie_keeps_edges() {
        // |pr| = |pq| = 5 exactly: r is on the lune's boundary, not inside.
        let ps = set(&[(0.0, 0.0), (5.0, 0.0), (3.0, 4.0)]);
        assert_eq!(rng_brute_force(&ps).len(), 3);
        assert_eq!(relative_neighbourhood_graph(&ps).unwrap().len(), 3);
        // One more point just inside the lune of 0-1 removes that edge.
        let ps = set(&[(0.0, 0.0), (5.0, 0.0), (3.0, 3.999)]);
        assert!(!rng_brute_force(&ps).contains(&Edge(0, 1)));
        assert_eq!(
            relative_neighbourhood_graph(&ps).unwrap(),
            rng_brute_force(&ps)
        );
    }

    #[test]
    fn matches_brute_force_on_random_and_clustered() {
        let mut rng = Pcg64::seed_from_u64(7);
        for trial in 0..20 {
            let n = 5 + trial * 7;
            let v: Vec<(f64, f64)> = (0..n)
                .map(|_| {
                    if trial % 2 == 0 {
                        (rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0)
                    } else {
                        // clustered, on a coarse integer lattice (ties, collinear)
                        let c = (rng.random_range(0..3) * 40) as f64;
                        (
                            c + rng.random_range(0..6) as f64,
                            c + rng.random_range(0..6) as f64,
                        )
                    }
                })
                .collect();
            let mut v2 = v.clone();
            v2.sort_by(|a, b| a.partial_cmp(b).unwrap());
            v2.dedup();
            if v2.len() < 3 {
                continue;
            }
            let Ok(ps) = PointSet::new(v2.iter().map(|&(x, y)| Point::new(x, y)).collect()) else {
                continue;
            };
            assert_eq!(
                relative_neighbourhood_graph(&ps).unwrap(),
                rng_brute_force(&ps),
                "trial {trial}"
            );
        }
    }
}
