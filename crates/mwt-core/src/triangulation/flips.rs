//! Flip descent: flip diagonals while a flip strictly lowers the weight,
//! ending in a locally minimal triangulation (no single flip improves it).
//!
//! Shared by the ACO's local search and the GA's optional hybrid
//! (`local_search: flip`). Deterministic: a FIFO work queue seeded with
//! every interior edge in slot order; after a flip the four outer edges of
//! the quadrilateral are queued again.

use crate::geometry::points::{Edge, Point, PointSet};
use crate::geometry::weight::Weight;
use crate::triangulation::mesh::{HalfEdge, Mesh};
use std::collections::VecDeque;

/// The optional local search a metaheuristic applies to its solutions (the
/// ACO's daemon action, the GA's hybrid step).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocalSearch {
    None,
    /// Edge-flip descent to a locally minimal triangulation ([`flip_descent`]).
    Flip,
}

choices!(LocalSearch, "local_search", {
    "none" => LocalSearch::None,
    "flip" => LocalSearch::Flip,
});

/// Reusable buffers for [`flip_descent_mesh`] (no allocation per call once warm).
#[derive(Debug, Default, Clone)]
pub struct FlipScratch {
    queue: VecDeque<HalfEdge>,
    queued: Vec<bool>,
}

/// Flip descent on `edges` (a valid triangulation of `ps`): returns the
/// edges of a locally minimal triangulation, sorted.
///
/// # Panics
/// If `edges` is not a triangulation of `ps` (validate first).
pub fn flip_descent(ps: &PointSet, edges: &[Edge], w: Weight) -> Vec<Edge> {
    let mut m = Mesh::from_edges(ps, edges).expect("flip_descent needs a valid triangulation");
    let mut scratch = FlipScratch::default();
    flip_descent_mesh(&mut m, ps.points(), w, &mut scratch, |_, _| {});
    m.edges()
}

/// In-place flip descent on a mesh. Calls `on_flip(removed, added)` after
/// each flip (the GA keeps its edge bitset and weight in step). Returns the
/// number of flips. A flip is taken iff the other diagonal is strictly
/// lighter: `w(c,d) < w(a,b)`.
pub fn flip_descent_mesh(
    m: &mut Mesh,
    pts: &[Point],
    w: Weight,
    scratch: &mut FlipScratch,
    mut on_flip: impl FnMut(Edge, Edge),
) -> usize {
    let nh = m.num_half_edges();
    scratch.queue.clear();
    scratch.queued.clear();
    scratch.queued.resize(nh, false);
    for h in m.edge_half_edges() {
        if !m.is_hull(h) {
            scratch.queue.push_back(h);
            scratch.queued[h.idx()] = true;
        }
    }
    let mut flips = 0;
    while let Some(h) = scratch.queue.pop_front() {
        scratch.queued[h.idx()] = false;
        if m.is_hull(h) {
            continue;
        }
        let (a, b, c, d) = m.quad(h);
        let old = w.of(pts[a as usize], pts[b as usize]);
        let new = w.of(pts[c as usize], pts[d as usize]);
        if new < old && m.is_flippable(pts, h) {
            m.flip(h);
            flips += 1;
            on_flip(Edge::new(a, b), Edge::new(c, d));
            let g = m.twin(h);
            for x in [h.next(), h.prev(), g.next(), g.prev()] {
                // Queue one half-edge per undirected edge.
                let t = m.twin(x);
                if t.is_none() {
                    continue;
                }
                let y = if x.0 < t.0 { x } else { t };
                if !scratch.queued[y.idx()] {
                    scratch.queued[y.idx()] = true;
                    scratch.queue.push_back(y);
                }
            }
        }
    }
    flips
}

/// True iff no flippable edge of `m` has a strictly lighter other diagonal.
pub fn is_locally_minimal(m: &Mesh, pts: &[Point], w: Weight) -> bool {
    m.edge_half_edges().all(|h| {
        if !m.is_flippable(pts, h) {
            return true;
        }
        let (a, b, c, d) = m.quad(h);
        w.of(pts[c as usize], pts[d as usize]) >= w.of(pts[a as usize], pts[b as usize])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::weight::total_weight;
    use crate::test_support::uniform;
    use crate::triangulation::delaunay::delaunay;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// Scramble a Delaunay triangulation with random legal flips.
    fn scrambled(ps: &PointSet, seed: u64, flips: usize) -> Mesh {
        let mut m = Mesh::from_edges(ps, &delaunay(ps).unwrap()).unwrap();
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut done = 0;
        while done < flips {
            let h = HalfEdge(rng.random_range(0..m.num_half_edges() as u32));
            if m.is_flippable(ps.points(), h) {
                m.flip(h);
                done += 1;
            }
        }
        m
    }

    #[test]
    fn descends_to_a_local_minimum() {
        for (seed, w) in [
            (1, Weight::Euclidean),
            (2, Weight::Squared),
            (3, Weight::Euclidean),
        ] {
            let ps = uniform(80, seed);
            let m = scrambled(&ps, seed, 2000);
            let start = m.edges();
            let w0 = total_weight(ps.points(), &start, w);
            let out = flip_descent(&ps, &start, w);
            let w1 = total_weight(ps.points(), &out, w);
            assert!(
                w1 < w0,
                "scrambled triangulation must improve: {w1} vs {w0}"
            );
            let m1 = Mesh::from_edges(&ps, &out).unwrap();
            m1.sanity_check(&ps).unwrap();
            assert!(is_locally_minimal(&m1, ps.points(), w));
            // Deterministic and idempotent.
            assert_eq!(flip_descent(&ps, &start, w), out);
            assert_eq!(flip_descent(&ps, &out, w), out);
        }
    }

    #[test]
    fn callback_tracks_weight() {
        let ps = uniform(50, 9);
        let mut m = scrambled(&ps, 4, 500);
        let w = Weight::Euclidean;
        let w0 = total_weight(ps.points(), &m.edges(), w);
        let mut delta = 0.0;
        let pts = ps.points().to_vec();
        let mut scratch = FlipScratch::default();
        let n = flip_descent_mesh(&mut m, &pts, w, &mut scratch, |old, new| {
            delta += w.of(pts[new.a()], pts[new.b()]) - w.of(pts[old.a()], pts[old.b()]);
        });
        assert!(n > 0);
        let w1 = total_weight(ps.points(), &m.edges(), w);
        assert!((w0 + delta - w1).abs() < 1e-6 * w0);
    }
}
