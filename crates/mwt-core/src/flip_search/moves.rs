//! The move both solvers make: flip one interior edge of a triangulation.
//!
//! [`FlipState`] holds the current triangulation (a [`Mesh`]), its running
//! weight, the best triangulation seen so far and the counters. Interior
//! edges are numbered `0..m` once; a random interior edge is one integer
//! draw. A [`Mesh::flip`] keeps the new diagonal in the old diagonal's two
//! slots (so it keeps the old diagonal's number) but moves the four sides
//! of the quadrilateral to other slots of the two triangles, so
//! [`FlipState::apply`] re-labels those four slots from their twins, which
//! lie in untouched triangles.
//!
//! A move's delta is local, O(1): the flip of edge a-b in the quadrilateral
//! (a, b, c, d) changes the total by `w(c, d) - w(a, b)`. It is legal iff the
//! quadrilateral is strictly convex ([`Mesh::is_flippable`], exact
//! orientation predicates). The running weight is a compensated
//! ([`Neumaier`]) sum of the start's edge weights and every flip's two terms,
//! so it stays within a few ulps of the canonical [`total_weight`].

use crate::geometry::points::{Edge, Point};
use crate::geometry::weight::{total_weight, Neumaier, Weight};
use crate::triangulation::mesh::{HalfEdge, Mesh};

/// "Not an interior edge" in [`FlipState`]'s slot-to-edge map.
const HULL: u32 = u32::MAX;

/// A legal flip of interior edge `edge`: it removes an edge of weight `old`
/// and adds one of weight `new`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    pub edge: u32,
    pub old: f64,
    pub new: f64,
}

impl Move {
    /// Change of the total weight if the move is made.
    #[inline]
    pub fn delta(&self) -> f64 {
        self.new - self.old
    }
    /// Strictly lowers the weight (an exact comparison of the two weights).
    #[inline]
    pub fn improves(&self) -> bool {
        self.new < self.old
    }
}

/// The current triangulation, the best so far and the counters of one run.
#[derive(Debug, Clone)]
pub struct FlipState<'a> {
    pts: &'a [Point],
    weight: Weight,
    mesh: Mesh,
    /// A half-edge slot of each interior edge.
    interior: Vec<HalfEdge>,
    /// Slot -> index into `interior` (both slots of an edge), `HULL` on the hull.
    edge_of_slot: Vec<u32>,
    current: Neumaier,
    best: f64,
    /// Holds the best triangulation when `best_saved`; otherwise the best
    /// is the current one.
    best_mesh: Mesh,
    best_saved: bool,
    /// Interior edges examined (legal or not).
    pub evaluations: u64,
    /// Flips made.
    pub flips: u64,
}

impl<'a> FlipState<'a> {
    /// Start from `mesh`, a triangulation of `pts`.
    pub fn new(pts: &'a [Point], weight: Weight, mesh: Mesh) -> Self {
        let mut edge_of_slot = vec![HULL; mesh.num_half_edges()];
        let mut interior = Vec::new();
        for h in mesh.edge_half_edges() {
            if !mesh.is_hull(h) {
                edge_of_slot[h.idx()] = interior.len() as u32;
                edge_of_slot[mesh.twin(h).idx()] = interior.len() as u32;
                interior.push(h);
            }
        }
        let mut current = Neumaier::default();
        current.add(total_weight(pts, &mesh.edges(), weight));
        let best = current.sum();
        FlipState {
            pts,
            weight,
            best_mesh: mesh.clone(),
            mesh,
            interior,
            edge_of_slot,
            current,
            best,
            best_saved: false,
            evaluations: 0,
            flips: 0,
        }
    }

    /// Number of interior edges (the neighbourhood size), m = 3n - 3 - 2h.
    #[inline]
    pub fn num_interior(&self) -> usize {
        self.interior.len()
    }
    /// Running weight of the current triangulation.
    #[inline]
    pub fn current(&self) -> f64 {
        self.current.sum()
    }
    /// Weight of the best triangulation so far (running sums).
    #[inline]
    pub fn best(&self) -> f64 {
        self.best
    }
    #[inline]
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The weights of interior edge `i`'s diagonal and of the other
    /// diagonal of its quadrilateral, and whether the flip is legal.
    #[inline]
    fn quad_weights(&self, i: u32) -> (f64, f64) {
        let (a, b, c, d) = self.mesh.quad(self.interior[i as usize]);
        let p = |v: u32| self.pts[v as usize];
        (self.weight.of(p(a), p(b)), self.weight.of(p(c), p(d)))
    }

    /// Examine interior edge `i` (one evaluation): its flip if legal.
    #[inline]
    pub fn evaluate(&mut self, i: u32) -> Option<Move> {
        self.evaluations += 1;
        if !self.mesh.is_flippable(self.pts, self.interior[i as usize]) {
            return None;
        }
        let (old, new) = self.quad_weights(i);
        Some(Move { edge: i, old, new })
    }

    /// Examine interior edge `i` (one evaluation): its flip if it is legal
    /// and strictly improving. The weights are compared first, so most
    /// non-improving edges need no orientation test.
    #[inline]
    pub fn improving(&mut self, i: u32) -> Option<Move> {
        self.evaluations += 1;
        let (old, new) = self.quad_weights(i);
        (new < old && self.mesh.is_flippable(self.pts, self.interior[i as usize])).then_some(Move {
            edge: i,
            old,
            new,
        })
    }

    /// Make the move (legal, from [`FlipState::evaluate`] or
    /// [`FlipState::improving`] on the current triangulation) and keep the
    /// best so far.
    pub fn apply(&mut self, mv: Move) {
        if !self.best_saved && !mv.improves() {
            // The current triangulation is the best: keep a copy before leaving it.
            self.best_mesh.copy_from(&self.mesh);
            self.best_saved = true;
        }
        let h = self.interior[mv.edge as usize];
        self.mesh.flip(h);
        self.relabel_sides(h);
        self.current.add(-mv.old);
        self.current.add(mv.new);
        self.flips += 1;
        let cur = self.current.sum();
        if !self.best_saved {
            self.best = cur;
        } else if cur < self.best {
            self.best_saved = false;
            self.best = cur;
        }
    }

    /// After the flip of `h`: the slots of the quadrilateral's four sides
    /// take the number of their twin (outside the two triangles, unmoved).
    fn relabel_sides(&mut self, h: HalfEdge) {
        let g = self.mesh.twin(h);
        for x in [h.next(), h.prev(), g.next(), g.prev()] {
            let t = self.mesh.twin(x);
            if t.is_none() {
                self.edge_of_slot[x.idx()] = HULL;
            } else {
                let k = self.edge_of_slot[t.idx()];
                self.edge_of_slot[x.idx()] = k;
                self.interior[k as usize] = t;
            }
        }
    }

    /// The interior edges whose quadrilateral the flip of `i` changed: `i`
    /// itself and the interior ones among the four outer sides.
    pub fn neighbours(&self, i: u32) -> impl Iterator<Item = u32> + '_ {
        let h = self.interior[i as usize];
        let g = self.mesh.twin(h);
        [h, h.next(), h.prev(), g.next(), g.prev()]
            .into_iter()
            .map(|x| self.edge_of_slot[x.idx()])
            .filter(|&e| e != HULL)
    }

    /// The best triangulation so far: its sorted edges and canonical weight.
    pub fn best_edges(&self) -> (Vec<Edge>, f64) {
        let m = if self.best_saved {
            &self.best_mesh
        } else {
            &self.mesh
        };
        let edges = m.edges();
        let w = total_weight(self.pts, &edges, self.weight);
        (edges, w)
    }

    /// Bytes held: the mesh, the best copy and the per-edge arrays.
    pub fn bytes(&self) -> usize {
        let mesh = self.mesh.num_half_edges() * 8 + self.mesh.num_vertices() * 4;
        2 * mesh + self.edge_of_slot.len() * 4 + self.interior.len() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{lattice, uniform};
    use crate::triangulation::delaunay::delaunay;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    #[test]
    fn delta_is_the_change_of_the_total_weight() {
        for (seed, w) in [(1, Weight::Euclidean), (2, Weight::Squared)] {
            let ps = uniform(60, seed);
            let mesh = Mesh::from_edges(&ps, &delaunay(&ps).unwrap()).unwrap();
            let mut st = FlipState::new(ps.points(), w, mesh);
            let mut rng = Pcg64::seed_from_u64(seed);
            let m = st.num_interior() as u32;
            let hull = st
                .mesh()
                .edge_half_edges()
                .filter(|&h| st.mesh().is_hull(h))
                .count();
            assert_eq!(m as usize + hull, st.mesh().edges().len());
            let mut made = 0;
            for _ in 0..2000 {
                let i = rng.random_range(0..m);
                let before = total_weight(ps.points(), &st.mesh().edges(), w);
                if let Some(mv) = st.evaluate(i) {
                    st.apply(mv);
                    made += 1;
                    let after = total_weight(ps.points(), &st.mesh().edges(), w);
                    assert!(((after - before) - mv.delta()).abs() <= 1e-9 * before);
                }
            }
            assert!(made > 500);
            assert_eq!(st.evaluations, 2000);
            assert_eq!(st.flips, made);
            st.mesh().sanity_check(&ps).unwrap();
            let exact = total_weight(ps.points(), &st.mesh().edges(), w);
            assert!((st.current() - exact).abs() <= 1e-12 * exact);
        }
    }

    #[test]
    fn interior_numbering_survives_flips() {
        let ps = uniform(40, 3);
        let mesh = Mesh::from_edges(&ps, &delaunay(&ps).unwrap()).unwrap();
        let mut st = FlipState::new(ps.points(), Weight::Euclidean, mesh);
        let mut rng = Pcg64::seed_from_u64(3);
        for _ in 0..500 {
            let i = rng.random_range(0..st.num_interior() as u32);
            if let Some(mv) = st.evaluate(i) {
                st.apply(mv);
            }
        }
        // Every interior edge is named exactly once, by a non-hull slot.
        let mut named: Vec<Edge> = st
            .interior
            .iter()
            .map(|&h| {
                assert!(!st.mesh().is_hull(h));
                st.mesh().edge(h)
            })
            .collect();
        named.sort_unstable();
        let mut interior: Vec<Edge> = st
            .mesh()
            .edge_half_edges()
            .filter(|&h| !st.mesh().is_hull(h))
            .map(|h| st.mesh().edge(h))
            .collect();
        interior.sort_unstable();
        assert_eq!(named, interior);
        // Each slot knows its edge's number.
        let m = st.mesh();
        for x in 0..m.num_half_edges() as u32 {
            let x = HalfEdge(x);
            let k = st.edge_of_slot[x.idx()];
            if m.is_hull(x) {
                assert_eq!(k, HULL);
            } else {
                assert_eq!(m.edge(st.interior[k as usize]), m.edge(x));
            }
        }
    }

    #[test]
    fn collinear_quadrilaterals_are_illegal_and_improving_agrees() {
        let ps = lattice(5);
        let mesh = Mesh::from_edges(&ps, &delaunay(&ps).unwrap()).unwrap();
        let mut st = FlipState::new(ps.points(), Weight::Euclidean, mesh);
        let mut illegal = 0;
        for i in 0..st.num_interior() as u32 {
            match st.evaluate(i) {
                None => illegal += 1,
                Some(mv) => assert_eq!(st.improving(i), mv.improves().then_some(mv)),
            }
        }
        assert!(illegal > 0, "axis-parallel lattice edges cannot flip");
    }

    #[test]
    fn best_is_kept_across_uphill_moves() {
        let ps = uniform(50, 5);
        let mesh = Mesh::from_edges(&ps, &delaunay(&ps).unwrap()).unwrap();
        let w = Weight::Euclidean;
        let mut st = FlipState::new(ps.points(), w, mesh);
        let mut rng = Pcg64::seed_from_u64(5);
        let mut lowest = st.current();
        for _ in 0..3000 {
            let i = rng.random_range(0..st.num_interior() as u32);
            if let Some(mv) = st.evaluate(i) {
                st.apply(mv);
                lowest = lowest.min(st.current());
            }
        }
        assert_eq!(st.best(), lowest);
        let (edges, bw) = st.best_edges();
        assert!((bw - lowest).abs() <= 1e-12 * bw);
        assert_eq!(total_weight(ps.points(), &edges, w), bw);
        Mesh::from_edges(&ps, &edges).unwrap();
        // A neighbour of an edge is an interior edge of its quadrilateral.
        for i in 0..st.num_interior() as u32 {
            let ns: Vec<u32> = st.neighbours(i).collect();
            assert!(ns.contains(&i) && ns.len() <= 5);
        }
    }
}
