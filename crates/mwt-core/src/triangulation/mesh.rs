//! A half-edge triangulation in the spade style: flat `Vec`s and typed index
//! handles, no pointers.
//!
//! Half-edges are grouped by triangle: triangle `t` owns the half-edges
//! `3t, 3t+1, 3t+2`, counter-clockwise, so `next`/`prev` are arithmetic and
//! only `origin` and `twin` are stored. A hull half-edge (interior on its
//! left, the outside on its right) has no twin ([`HalfEdge::NONE`]); there is
//! no explicit outer face. Every orientation test is exact
//! ([`crate::geometry::predicates::orient`]).
//!
//! Operations the GA and the local search need: O(1) [`Mesh::is_flippable`]
//! and [`Mesh::flip`] (a diagonal flip keeps the two triangle slots and puts
//! the new diagonal in the old diagonal's half-edge slots), O(degree)
//! [`Mesh::find_half_edge`], and whole-mesh [`Mesh::edges`] and
//! [`Mesh::sanity_check`].

use crate::error::{MwtError, MwtResult};
use crate::geometry::hull::convex_hull;
use crate::geometry::points::{Edge, Point, PointSet};
use crate::geometry::predicates::{cmp_angle, orient};
use crate::triangulation::incidence::Incidence;
use std::cmp::Ordering;

/// Index of a half-edge: `3 * triangle + corner`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct HalfEdge(pub u32);

/// Index of a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FaceId(pub u32);

impl HalfEdge {
    /// "No half-edge": the missing twin of a hull half-edge.
    pub const NONE: HalfEdge = HalfEdge(u32::MAX);
    #[inline]
    pub fn is_none(self) -> bool {
        self.0 == u32::MAX
    }
    #[inline]
    pub fn idx(self) -> usize {
        self.0 as usize
    }
    /// The triangle this half-edge bounds (on its left).
    #[inline]
    pub fn face(self) -> FaceId {
        FaceId(self.0 / 3)
    }
    /// Next half-edge counter-clockwise in the same triangle.
    #[inline]
    pub fn next(self) -> HalfEdge {
        let c = self.0 % 3;
        HalfEdge(self.0 - c + (c + 1) % 3)
    }
    /// Previous half-edge (next of next) in the same triangle.
    #[inline]
    pub fn prev(self) -> HalfEdge {
        let c = self.0 % 3;
        HalfEdge(self.0 - c + (c + 2) % 3)
    }
}

impl FaceId {
    #[inline]
    pub fn idx(self) -> usize {
        self.0 as usize
    }
    /// The three half-edges of this triangle, counter-clockwise.
    #[inline]
    pub fn half_edges(self) -> [HalfEdge; 3] {
        let b = 3 * self.0;
        [HalfEdge(b), HalfEdge(b + 1), HalfEdge(b + 2)]
    }
}

/// A triangulation of a point set's convex hull as a half-edge structure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mesh {
    /// Vertex each half-edge starts at.
    origin: Vec<u32>,
    /// Opposite half-edge, or `u32::MAX` on the hull.
    twin: Vec<u32>,
    /// One half-edge leaving each vertex.
    out: Vec<u32>,
}

impl Mesh {
    /// Build from the edge list of a triangulation of `ps`'s convex hull.
    ///
    /// Checks what the structure needs: indices in range, no self-loop or
    /// duplicate, the count 3n-3-h, every bounded face a strictly
    /// counter-clockwise triangle and the outer face the convex hull. Use
    /// `crate::triangulation::validate` for the full independent check.
    pub fn from_edges(ps: &PointSet, edges: &[Edge]) -> MwtResult<Mesh> {
        let pts = ps.points();
        let n = pts.len();
        let hull = convex_hull(ps);
        let expected = 3 * n - 3 - hull.len();
        if edges.len() != expected {
            return Err(MwtError::Invalid(format!(
                "a triangulation of these {n} points has {expected} edges, got {}",
                edges.len()
            )));
        }
        // Directed adjacency in CSR form, each vertex's neighbours sorted by angle.
        for (k, e) in edges.iter().enumerate() {
            if e.b() >= n {
                return Err(MwtError::EdgeOutOfRange {
                    k,
                    a: e.0 as i64,
                    b: e.1 as i64,
                    n,
                });
            }
            if e.0 == e.1 {
                return Err(MwtError::DegenerateEdge { k, a: e.a() });
            }
        }
        let inc = Incidence::new(n, edges);
        let start: Vec<usize> = inc.start.iter().map(|&s| s as usize).collect();
        let mut nbr: Vec<u32> = inc.adj.iter().map(|&(v, _)| v).collect();
        for v in 0..n {
            let s = &mut nbr[start[v]..start[v + 1]];
            if s.is_empty() {
                return Err(MwtError::Invalid(format!("point {v} has no edge")));
            }
            s.sort_unstable_by(|&a, &b| {
                cmp_angle(pts[v], pts[a as usize], pts[b as usize]).then(a.cmp(&b))
            });
            for w in s.windows(2) {
                if w[0] == w[1] {
                    return Err(MwtError::Invalid(format!(
                        "edge ({v}, {}) is listed twice",
                        w[0]
                    )));
                }
                if cmp_angle(pts[v], pts[w[0] as usize], pts[w[1] as usize]) == Ordering::Equal {
                    return Err(MwtError::Invalid(format!(
                        "edges ({v}, {}) and ({v}, {}) overlap",
                        w[0], w[1]
                    )));
                }
            }
        }
        // Position of `u` in v's neighbour list.
        let pos = |v: usize, u: u32| -> usize {
            let s = &nbr[start[v]..start[v + 1]];
            s.iter()
                .position(|&x| x == u)
                .expect("adjacency is symmetric")
        };
        // Trace the face on the left of each directed edge u->v: the next
        // edge is v->w with w the neighbour of v just clockwise of u.
        let dir_count = 2 * edges.len();
        let mut visited = vec![false; dir_count];
        let mut origin: Vec<u32> = Vec::with_capacity(3 * (2 * n));
        // Map directed slot (CSR index of u->v in u's list) -> half-edge.
        let mut he_of = vec![u32::MAX; dir_count];
        let mut outer_faces = 0usize;
        for u in 0..n {
            for k in start[u]..start[u + 1] {
                if visited[k] {
                    continue;
                }
                let mut cycle: Vec<(usize, usize)> = Vec::with_capacity(3);
                let (mut a, mut slot) = (u, k);
                loop {
                    visited[slot] = true;
                    let b = nbr[slot] as usize;
                    cycle.push((a, slot));
                    let p = pos(b, a as u32);
                    let deg_b = start[b + 1] - start[b];
                    let q = start[b] + (p + deg_b - 1) % deg_b;
                    a = b;
                    slot = q;
                    if visited[slot] {
                        break;
                    }
                    if cycle.len() > n + 1 {
                        break;
                    }
                }
                let is_tri = cycle.len() == 3
                    && orient(pts[cycle[0].0], pts[cycle[1].0], pts[cycle[2].0])
                        == Ordering::Greater;
                if is_tri {
                    for &(a, slot) in &cycle {
                        he_of[slot] = origin.len() as u32;
                        origin.push(a as u32);
                    }
                } else {
                    // Must be the outer face: the hull, traversed clockwise.
                    outer_faces += 1;
                    let hn = hull.len();
                    let ok = cycle.len() == hn && {
                        let i0 = hull.iter().position(|&h| h == cycle[0].0);
                        i0.is_some_and(|i0| {
                            cycle
                                .iter()
                                .enumerate()
                                .all(|(j, &(a, _))| hull[(i0 + hn - j) % hn] == a)
                        })
                    };
                    if !ok || outer_faces > 1 {
                        let vs: Vec<usize> = cycle.iter().take(8).map(|c| c.0).collect();
                        return Err(MwtError::Invalid(format!(
                            "the edges do not form a triangulation: face through points {vs:?} \
                             is neither a counter-clockwise triangle nor the convex hull"
                        )));
                    }
                }
            }
        }
        if outer_faces != 1 {
            return Err(MwtError::Invalid(
                "the edges do not bound the convex hull".to_string(),
            ));
        }
        let mut twin = vec![u32::MAX; origin.len()];
        let mut out = vec![u32::MAX; n];
        for u in 0..n {
            for k in start[u]..start[u + 1] {
                let h = he_of[k];
                if h == u32::MAX {
                    continue;
                }
                out[u] = h;
                let v = nbr[k] as usize;
                let back = he_of[start[v] + pos(v, u as u32)];
                twin[h as usize] = back;
            }
        }
        let m = Mesh { origin, twin, out };
        debug_assert_eq!(m.sanity_check(ps), Ok(()));
        Ok(m)
    }

    /// Assemble from raw arrays (the incremental constructors of the GA's init).
    pub(crate) fn from_raw(origin: Vec<u32>, twin: Vec<u32>, out: Vec<u32>) -> Mesh {
        Mesh { origin, twin, out }
    }

    /// Number of points.
    #[inline]
    pub fn num_vertices(&self) -> usize {
        self.out.len()
    }
    /// Number of triangles (2n - 2 - h).
    #[inline]
    pub fn num_triangles(&self) -> usize {
        self.origin.len() / 3
    }
    /// Number of half-edge slots (3 per triangle).
    #[inline]
    pub fn num_half_edges(&self) -> usize {
        self.origin.len()
    }
    #[inline]
    pub fn origin(&self, h: HalfEdge) -> u32 {
        self.origin[h.idx()]
    }
    #[inline]
    pub fn dest(&self, h: HalfEdge) -> u32 {
        self.origin[h.next().idx()]
    }
    /// The opposite half-edge, [`HalfEdge::NONE`] on the hull.
    #[inline]
    pub fn twin(&self, h: HalfEdge) -> HalfEdge {
        HalfEdge(self.twin[h.idx()])
    }
    #[inline]
    pub fn is_hull(&self, h: HalfEdge) -> bool {
        self.twin[h.idx()] == u32::MAX
    }
    /// The undirected edge of `h`.
    #[inline]
    pub fn edge(&self, h: HalfEdge) -> Edge {
        Edge::new(self.origin(h), self.dest(h))
    }
    /// Vertices of triangle `t`, counter-clockwise.
    #[inline]
    pub fn triangle(&self, t: FaceId) -> [u32; 3] {
        let b = 3 * t.idx();
        [self.origin[b], self.origin[b + 1], self.origin[b + 2]]
    }
    /// One half-edge leaving `v`.
    #[inline]
    pub fn out_edge(&self, v: u32) -> HalfEdge {
        HalfEdge(self.out[v as usize])
    }

    /// The half-edge `a -> b`, if the edge exists and has a triangle on its
    /// left. O(degree of a): rotates around `a` both ways.
    pub fn find_half_edge(&self, a: u32, b: u32) -> Option<HalfEdge> {
        let h0 = self.out_edge(a);
        // Counter-clockwise: a->x, prev = y->a, twin(prev) = a->y.
        let mut h = h0;
        loop {
            if self.dest(h) == b {
                return Some(h);
            }
            let t = self.twin(h.prev());
            if t.is_none() {
                break;
            }
            h = t;
            if h == h0 {
                return None;
            }
        }
        // Clockwise: twin(a->x) = x->a, next = a->z.
        let mut h = h0;
        loop {
            let t = self.twin(h);
            if t.is_none() {
                return None;
            }
            h = t.next();
            if self.dest(h) == b {
                return Some(h);
            }
        }
    }

    /// A half-edge of the undirected edge {a, b}, if present.
    pub fn find_edge(&self, a: u32, b: u32) -> Option<HalfEdge> {
        self.find_half_edge(a, b)
            .or_else(|| self.find_half_edge(b, a))
    }

    /// The vertices `(a, b, c, d)` of the quadrilateral around `h = a->b`:
    /// `c` opposite in h's triangle, `d` opposite in the twin's.
    #[inline]
    pub fn quad(&self, h: HalfEdge) -> (u32, u32, u32, u32) {
        let g = self.twin(h);
        (
            self.origin(h),
            self.dest(h),
            self.origin(h.prev()),
            self.origin(g.prev()),
        )
    }

    /// Can `h`'s edge be flipped? True iff it is interior and its
    /// quadrilateral is strictly convex (exact; collinear cases are not
    /// flippable), i.e. both triangles of the other diagonal are strictly
    /// counter-clockwise.
    #[inline]
    pub fn is_flippable(&self, pts: &[Point], h: HalfEdge) -> bool {
        if self.is_hull(h) {
            return false;
        }
        let (a, b, c, d) = self.quad(h);
        let (pa, pb, pc, pd) = (
            pts[a as usize],
            pts[b as usize],
            pts[c as usize],
            pts[d as usize],
        );
        orient(pc, pd, pb) == Ordering::Greater && orient(pd, pc, pa) == Ordering::Greater
    }

    /// Replace the diagonal a-b of `h`'s quadrilateral by c-d. The new
    /// diagonal occupies the slots of `h` (now `c -> d`) and its twin (now
    /// `d -> c`). The caller must have checked [`Mesh::is_flippable`].
    pub fn flip(&mut self, h: HalfEdge) {
        let g = self.twin(h);
        debug_assert!(!g.is_none(), "flip of a hull edge");
        let (hn, hp, gn, gp) = (h.next(), h.prev(), g.next(), g.prev());
        let (a, b, c, d) = self.quad(h);
        let (t_hn, t_hp, t_gn, t_gp) = (
            self.twin[hn.idx()],
            self.twin[hp.idx()],
            self.twin[gn.idx()],
            self.twin[gp.idx()],
        );
        // Triangle of h becomes (c, d, b); triangle of g becomes (d, c, a).
        self.origin[h.idx()] = c;
        self.origin[hn.idx()] = d;
        self.origin[hp.idx()] = b;
        self.origin[g.idx()] = d;
        self.origin[gn.idx()] = c;
        self.origin[gp.idx()] = a;
        // d->b was gp, b->c was hn, c->a was hp, a->d was gn.
        self.set_twin(hn, t_gp);
        self.set_twin(hp, t_hn);
        self.set_twin(gn, t_hp);
        self.set_twin(gp, t_gn);
        self.out[a as usize] = gp.0;
        self.out[b as usize] = hp.0;
        self.out[c as usize] = h.0;
        self.out[d as usize] = g.0;
    }

    /// Flip `h` if it is flippable (one quadrilateral lookup for both the
    /// test and the flip). Returns the quadrilateral `(a, b, c, d)`: a-b
    /// was removed, c-d added.
    #[inline]
    pub fn try_flip(&mut self, pts: &[Point], h: HalfEdge) -> Option<(u32, u32, u32, u32)> {
        if self.is_hull(h) {
            return None;
        }
        let (a, b, c, d) = self.quad(h);
        let (pa, pb, pc, pd) = (
            pts[a as usize],
            pts[b as usize],
            pts[c as usize],
            pts[d as usize],
        );
        if orient(pc, pd, pb) == Ordering::Greater && orient(pd, pc, pa) == Ordering::Greater {
            self.flip(h);
            Some((a, b, c, d))
        } else {
            None
        }
    }

    /// The twin array: slot h holds twin(h), `u32::MAX` on the hull (for
    /// branch-free scans).
    #[inline]
    pub fn twin_slots(&self) -> &[u32] {
        &self.twin
    }

    #[inline]
    fn set_twin(&mut self, h: HalfEdge, t: u32) {
        self.twin[h.idx()] = t;
        if t != u32::MAX {
            self.twin[t as usize] = h.0;
        }
    }

    /// Overwrite the origin of slot `h` (the crossover's transplant).
    #[inline]
    pub(crate) fn set_origin(&mut self, h: HalfEdge, v: u32) {
        self.origin[h.idx()] = v;
    }
    /// Set `h`'s twin without the back link (the crossover's transplant).
    #[inline]
    pub(crate) fn set_twin_one_way(&mut self, h: HalfEdge, t: HalfEdge) {
        self.twin[h.idx()] = t.0;
    }
    #[inline]
    pub(crate) fn set_out(&mut self, v: u32, h: HalfEdge) {
        self.out[v as usize] = h.0;
    }

    /// Copy `other`'s contents into `self`, reusing the allocations.
    #[inline]
    pub fn copy_from(&mut self, other: &Mesh) {
        self.origin.clone_from(&other.origin);
        self.twin.clone_from(&other.twin);
        self.out.clone_from(&other.out);
    }

    /// Iterate over one half-edge per undirected edge (the lower-indexed
    /// one for interior edges, the only one for hull edges), in slot order.
    pub fn edge_half_edges(&self) -> impl Iterator<Item = HalfEdge> + '_ {
        (0..self.origin.len() as u32)
            .map(HalfEdge)
            .filter(move |&h| {
                let t = self.twin[h.idx()];
                t == u32::MAX || h.0 < t
            })
    }

    /// The undirected edges, sorted by index pair.
    pub fn edges(&self) -> Vec<Edge> {
        let mut es: Vec<Edge> = self.edge_half_edges().map(|h| self.edge(h)).collect();
        es.sort_unstable();
        es
    }

    /// Check every structural invariant; `Err` says which one failed where.
    /// Twins are mutual and reversed, every triangle is strictly
    /// counter-clockwise, `out` is consistent, the hull half-edges form the
    /// convex hull, and the edge count is 3n-3-h.
    pub fn sanity_check(&self, ps: &PointSet) -> Result<(), String> {
        let pts = ps.points();
        let n = pts.len();
        if self.out.len() != n {
            return Err(format!("{} vertex slots for {n} points", self.out.len()));
        }
        if !self.origin.len().is_multiple_of(3) || self.twin.len() != self.origin.len() {
            return Err("half-edge arrays have inconsistent lengths".into());
        }
        for t in 0..self.num_triangles() {
            let [a, b, c] = self.triangle(FaceId(t as u32));
            if a as usize >= n || b as usize >= n || c as usize >= n {
                return Err(format!("triangle {t} has a vertex out of range"));
            }
            if orient(pts[a as usize], pts[b as usize], pts[c as usize]) != Ordering::Greater {
                return Err(format!(
                    "triangle {t} = ({a}, {b}, {c}) is not strictly counter-clockwise"
                ));
            }
        }
        let mut hull_next = vec![u32::MAX; n];
        let mut hull_count = 0usize;
        for i in 0..self.origin.len() {
            let h = HalfEdge(i as u32);
            let t = self.twin(h);
            if t.is_none() {
                hull_count += 1;
                let a = self.origin(h) as usize;
                if hull_next[a] != u32::MAX {
                    return Err(format!("vertex {a} starts two hull half-edges"));
                }
                hull_next[a] = self.dest(h);
                continue;
            }
            if t.idx() >= self.origin.len() || self.twin(t) != h {
                return Err(format!("twin of half-edge {i} is not mutual"));
            }
            if self.origin(t) != self.dest(h) || self.dest(t) != self.origin(h) {
                return Err(format!("half-edge {i} and its twin are not reversed"));
            }
        }
        for v in 0..n {
            let o = self.out[v];
            if o as usize >= self.origin.len() || self.origin[o as usize] != v as u32 {
                return Err(format!("out-edge of vertex {v} does not start at it"));
            }
        }
        let hull = convex_hull(ps);
        if hull_count != hull.len() {
            return Err(format!(
                "{hull_count} hull half-edges, the convex hull has {} points",
                hull.len()
            ));
        }
        for (i, &a) in hull.iter().enumerate() {
            let b = hull[(i + 1) % hull.len()];
            if hull_next[a] != b as u32 {
                return Err(format!("hull edge {a} -> {b} missing"));
            }
        }
        let edges = self.edge_half_edges().count();
        if edges != 3 * n - 3 - hull.len() {
            return Err(format!(
                "{edges} edges, expected {}",
                3 * n - 3 - hull.len()
            ));
        }
        let mut es = self.edges();
        let m = es.len();
        es.dedup();
        if es.len() != m {
            return Err("an edge appears twice".into());
        }
        Ok(())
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
    fn from_delaunay_round_trips() {
        for seed in 0..20 {
            let ps = uniform(5 + seed as usize * 7, seed);
            let es = delaunay(&ps).unwrap();
            let m = Mesh::from_edges(&ps, &es).unwrap();
            m.sanity_check(&ps).unwrap();
            assert_eq!(m.edges(), es);
            for e in &es {
                let h = m.find_edge(e.0, e.1).expect("edge found");
                assert_eq!(m.edge(h), *e);
            }
        }
    }

    #[test]
    fn grid_with_collinear_points() {
        let ps = lattice(5);
        let es = delaunay(&ps).unwrap();
        let m = Mesh::from_edges(&ps, &es).unwrap();
        m.sanity_check(&ps).unwrap();
        // A grid has many collinear quadrilaterals: every flip that is
        // allowed must keep all triangles strictly counter-clockwise, and an
        // axis-parallel interior edge is never flippable (its quad has a
        // straight angle at a grid point).
        let mut refused = 0;
        for h in m.edge_half_edges() {
            if m.is_flippable(ps.points(), h) {
                let mut m2 = m.clone();
                m2.flip(h);
                m2.sanity_check(&ps).unwrap();
            } else if !m.is_hull(h) {
                refused += 1;
            }
        }
        assert!(refused > 0);
    }

    #[test]
    fn collinear_quad_is_not_flippable() {
        // Triangles (0,1,3) and (1,2,3): the other diagonal 0-2 would pass
        // through point 1.
        let ps = PointSet::from_xy(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [1.0, 1.0]]).unwrap();
        let es = vec![
            Edge::new(0, 1),
            Edge::new(1, 2),
            Edge::new(0, 3),
            Edge::new(1, 3),
            Edge::new(2, 3),
        ];
        let m = Mesh::from_edges(&ps, &es).unwrap();
        let h = m.find_edge(1, 3).unwrap();
        assert!(
            !m.is_flippable(ps.points(), h),
            "diagonal 0-2 passes through point 1"
        );
    }

    #[test]
    fn rejects_non_triangulations() {
        let ps = PointSet::from_xy(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
        // Both diagonals, no side: wrong count / crossing.
        let bad = vec![
            Edge::new(0, 1),
            Edge::new(1, 2),
            Edge::new(2, 3),
            Edge::new(0, 2),
            Edge::new(1, 3),
        ];
        assert!(Mesh::from_edges(&ps, &bad).is_err());
        let short = vec![
            Edge::new(0, 1),
            Edge::new(1, 2),
            Edge::new(2, 3),
            Edge::new(0, 3),
        ];
        assert!(Mesh::from_edges(&ps, &short).is_err());
        let good = vec![
            Edge::new(0, 1),
            Edge::new(1, 2),
            Edge::new(2, 3),
            Edge::new(0, 3),
            Edge::new(0, 2),
        ];
        assert!(Mesh::from_edges(&ps, &good).is_ok());
    }

    #[test]
    fn random_flips_keep_validity() {
        let ps = uniform(60, 7);
        let es = delaunay(&ps).unwrap();
        let mut m = Mesh::from_edges(&ps, &es).unwrap();
        let mut rng = Pcg64::seed_from_u64(1);
        let mut flips = 0;
        for _ in 0..3000 {
            let h = HalfEdge(rng.random_range(0..m.num_half_edges() as u32));
            if m.is_flippable(ps.points(), h) {
                let (a, b, c, d) = m.quad(h);
                m.flip(h);
                flips += 1;
                assert_eq!(m.edge(h), Edge::new(c, d));
                assert!(m.find_edge(a, b).is_none());
                assert!(m.find_edge(c, d).is_some());
            }
        }
        assert!(flips > 500);
        m.sanity_check(&ps).unwrap();
        // Rebuilding from the edge list gives the same edge set.
        let m2 = Mesh::from_edges(&ps, &m.edges()).unwrap();
        assert_eq!(m2.edges(), m.edges());
    }
}
