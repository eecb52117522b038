//! §2.4 Polygon crossover with Algorithm 1.
//!
//! i)   pick at random an edge P_iP_j of M1 XOR M2 (say it lies in
//!      triangulation A, the other parent is B);
//! ii)  the initial polygon is P_iP_j and P_jP_i;
//! iii) push its edges on a stack;
//! iv)  pop an edge e0: if e0 lies in both triangulations it is a boundary
//!      edge of the minimum polygon P_min; otherwise the other two edges of
//!      A's triangle beyond e0 are pushed (the polygon grows by that triangle);
//! vi)  the chromosomes are A's and B's edges inside P_min.
//!
//! The stack holds half-edges of A whose left triangle is already inside the
//! polygon; a triangle is absorbed once (a polygon can close around a
//! vertex, so marks are needed). P_min may have holes, and a common edge can
//! have P_min on both sides; all that is handled because P_min is kept as a
//! set of triangles. B's triangles inside P_min are found by a flood from
//! the boundary edges that never crosses an edge of A.
//!
//! The exchange writes B's triangles of P_min into A's triangle slots of
//! P_min (the counts agree: a triangulation of a region with given vertices
//! has a fixed number of triangles) and relinks the twins across the
//! boundary, so each offspring is a valid triangulation by construction.
//! When P_min = P_max (the whole hull) there is no exchange.

use super::encoding::{Individual, PairIndex};
use super::fitness::Lengths;
use crate::triangulation::mesh::{FaceId, HalfEdge, Mesh};

/// What a crossover attempt did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrossoverOutcome {
    /// The parents are the same triangulation (M1 XOR M2 = 0).
    Identical,
    /// P_min is the whole hull: no exchange.
    WholeHull,
    /// The sub-triangulations were exchanged.
    Exchanged,
}

/// Buffers reused across crossovers (no allocation once warm).
#[derive(Debug, Clone, Default)]
pub struct CrossoverScratch {
    stack: Vec<HalfEdge>,
    in_a: Vec<bool>,
    in_b: Vec<bool>,
    slot_of: Vec<u32>,
    /// P_min as A's triangles.
    pub region_a: Vec<FaceId>,
    /// P_min as B's triangles.
    pub region_b: Vec<FaceId>,
    /// Boundary half-edges of P_min in A (P_min on their left).
    pub boundary_a: Vec<HalfEdge>,
    /// The same directed boundary edges in B.
    pub boundary_b: Vec<HalfEdge>,
    /// Was the chosen edge in the first parent (A = parent 1)?
    pub a_is_first: bool,
}

impl CrossoverScratch {
    fn reset(&mut self, triangles: usize) {
        self.stack.clear();
        self.region_a.clear();
        self.region_b.clear();
        self.boundary_a.clear();
        self.boundary_b.clear();
        if self.in_a.len() != triangles {
            self.in_a = vec![false; triangles];
            self.in_b = vec![false; triangles];
            self.slot_of = vec![u32::MAX; triangles];
        }
    }
    fn clear_marks(&mut self) {
        for f in &self.region_a {
            self.in_a[f.idx()] = false;
        }
        for f in &self.region_b {
            self.in_b[f.idx()] = false;
        }
    }
}

/// Grow P_min around pair `k` (an edge of `a`, not of `b`) with Algorithm 1;
/// fills `s.region_a`, `s.boundary_a`, then finds `s.region_b`, `s.boundary_b`.
pub fn find_polygon(
    a: &Individual,
    b: &Individual,
    pairs: &PairIndex,
    k: usize,
    s: &mut CrossoverScratch,
) {
    let ma = &a.mesh;
    let mb = &b.mesh;
    s.reset(ma.num_triangles());
    let e = pairs.edge(k);
    let h = ma.find_edge(e.0, e.1).expect("XOR edge is in parent A");
    let g = ma.twin(h);
    debug_assert!(!g.is_none(), "a hull edge is in every triangulation");
    // ii)-iii): the initial polygon P_iP_j, P_jP_i; both triangles of the
    // edge are inside since the edge itself is not common.
    for x in [h, g] {
        s.in_a[x.face().idx()] = true;
        s.region_a.push(x.face());
        s.stack.push(x.next());
        s.stack.push(x.prev());
    }
    // iv): pop; common edge -> boundary; otherwise absorb the triangle beyond.
    while let Some(e0) = s.stack.pop() {
        if b.has(pairs, ma.edge(e0)) {
            s.boundary_a.push(e0);
            continue;
        }
        let t = ma.twin(e0);
        let f = t.face();
        if !s.in_a[f.idx()] {
            s.in_a[f.idx()] = true;
            s.region_a.push(f);
            s.stack.push(t.next());
            s.stack.push(t.prev());
        }
    }
    if s.region_a.len() == ma.num_triangles() {
        return;
    }
    // B's side: the same directed boundary edges, then a flood inside P_min
    // that never crosses an edge of A (every common edge in P_min's closure
    // is a boundary edge).
    for &x in &s.boundary_a {
        let y = mb
            .find_half_edge(ma.origin(x), ma.dest(x))
            .expect("boundary edge of P_min is in both parents");
        s.boundary_b.push(y);
        let f = y.face();
        if !s.in_b[f.idx()] {
            s.in_b[f.idx()] = true;
            s.region_b.push(f);
            s.stack.push(y.next());
            s.stack.push(y.prev());
        }
    }
    while let Some(e0) = s.stack.pop() {
        if a.has(pairs, mb.edge(e0)) {
            continue;
        }
        let t = mb.twin(e0);
        let f = t.face();
        if !s.in_b[f.idx()] {
            s.in_b[f.idx()] = true;
            s.region_b.push(f);
            s.stack.push(t.next());
            s.stack.push(t.prev());
        }
    }
    debug_assert_eq!(s.region_a.len(), s.region_b.len());
}

/// Write `src`'s triangles `src_faces` (inside P_min) into `dst` (a copy of
/// `dst_orig`) at the slots `dst_faces`, and relink the twins across the
/// boundary: `src_boundary[i]` (in src) and `dst_boundary[i]` (in dst_orig)
/// are the same directed edge with P_min on the left.
#[allow(clippy::too_many_arguments)]
fn transplant(
    dst: &mut Mesh,
    dst_orig: &Mesh,
    dst_faces: &[FaceId],
    dst_boundary: &[HalfEdge],
    src: &Mesh,
    src_faces: &[FaceId],
    src_boundary: &[HalfEdge],
    slot_of: &mut [u32],
) {
    for (f, s) in src_faces.iter().zip(dst_faces) {
        slot_of[f.idx()] = s.0;
    }
    let map = |slot_of: &[u32], h: HalfEdge| HalfEdge(3 * slot_of[h.face().idx()] + h.0 % 3);
    for f in src_faces {
        for hs in f.half_edges() {
            let hd = map(slot_of, hs);
            let v = src.origin(hs);
            dst.set_origin(hd, v);
            dst.set_out(v, hd);
            let t = src.twin(hs);
            if !t.is_none() && slot_of[t.face().idx()] != u32::MAX {
                dst.set_twin_one_way(hd, map(slot_of, t));
            }
        }
    }
    for (&gs, &gd) in src_boundary.iter().zip(dst_boundary) {
        let t = src.twin(gs);
        if !t.is_none() && slot_of[t.face().idx()] != u32::MAX {
            continue; // P_min on both sides: linked above
        }
        let hd = map(slot_of, gs);
        let outside = dst_orig.twin(gd);
        dst.set_twin_one_way(hd, outside);
        if !outside.is_none() {
            dst.set_twin_one_way(outside, hd);
        }
    }
    for f in src_faces {
        slot_of[f.idx()] = u32::MAX;
    }
}

/// Polygon crossover of `p1` and `p2` on pair `k` of M1 XOR M2, writing the
/// two offspring into `c1` (p1 outside P_min, p2 inside) and `c2` (the
/// converse), bits, mesh and weight.
#[allow(clippy::too_many_arguments)]
pub fn polygon_crossover(
    p1: &Individual,
    p2: &Individual,
    pairs: &PairIndex,
    lengths: &Lengths,
    k: usize,
    c1: &mut Individual,
    c2: &mut Individual,
    s: &mut CrossoverScratch,
) -> CrossoverOutcome {
    c1.copy_from(p1);
    c2.copy_from(p2);
    s.a_is_first = p1.bits.get(k);
    let (a, b) = if s.a_is_first { (p1, p2) } else { (p2, p1) };
    find_polygon(a, b, pairs, k, s);
    if s.region_b.is_empty() {
        s.clear_marks();
        return CrossoverOutcome::WholeHull;
    }
    let (ca, cb) = if s.a_is_first { (c1, c2) } else { (c2, c1) };
    // Offspring of A: A outside, B inside.
    transplant(
        &mut ca.mesh,
        &a.mesh,
        &s.region_a,
        &s.boundary_a,
        &b.mesh,
        &s.region_b,
        &s.boundary_b,
        &mut s.slot_of,
    );
    transplant(
        &mut cb.mesh,
        &b.mesh,
        &s.region_b,
        &s.boundary_b,
        &a.mesh,
        &s.region_a,
        &s.boundary_a,
        &mut s.slot_of,
    );
    // Bits: the chromosomes (edges of P_min not common) change hands, and
    // the weights by the exchanged lengths (exact, fixed point).
    let (mut sum_a, mut sum_b) = (0i128, 0i128);
    for f in &s.region_a {
        for x in f.half_edges() {
            let kx = pairs.index(a.mesh.edge(x));
            if !b.bits.get(kx) && ca.bits.get(kx) {
                ca.bits.clear(kx);
                cb.bits.set(kx);
                sum_a += lengths.fixed_of(kx);
            }
        }
    }
    for f in &s.region_b {
        for x in f.half_edges() {
            let kx = pairs.index(b.mesh.edge(x));
            if !a.bits.get(kx) && cb.bits.get(kx) {
                cb.bits.clear(kx);
                ca.bits.set(kx);
                sum_b += lengths.fixed_of(kx);
            }
        }
    }
    ca.add_weight(sum_b - sum_a, lengths);
    cb.add_weight(sum_a - sum_b, lengths);
    s.clear_marks();
    CrossoverOutcome::Exchanged
}
