//! The faces of the skeleton: the regions the certain edges cut the convex
//! hull into, each with the remaining (possible) edges inside it.
//!
//! Half-edges of the skeleton are walked with the face on their left
//! (next(u->v) is the edge at v clockwise after v->u). A *corner* is a
//! half-edge h = v->w: the angular gap at v from h counter-clockwise to the
//! next skeleton edge at v. Each possible edge leaves its endpoints through
//! one corner each (or from a point with no skeleton edge); union-find over
//! corners, boundary cycles and possible edges groups everything into faces.
//! A face is *simple* if it has one boundary walk and no isolated point; it
//! may still be weakly simple (a vertex visited twice, a dangling edge).

use crate::geometry::points::{Edge, Point};
use crate::geometry::predicates::{cmp_angle, orient};
use crate::triangulation::incidence::Incidence;
use rayon::prelude::*;
use std::cmp::Ordering;

/// One face of the skeleton (never the unbounded one).
#[derive(Debug, Clone, Default)]
pub struct Face {
    /// Boundary walks: vertex sequences with the face on the left; the
    /// boundary edges are consecutive pairs (cyclically).
    pub cycles: Vec<Vec<u32>>,
    /// Points inside the face with no skeleton edge.
    pub isolated: Vec<u32>,
    /// Possible edges inside the face.
    pub optional: Vec<Edge>,
}

impl Face {
    pub fn is_simple(&self) -> bool {
        self.cycles.len() == 1 && self.isolated.is_empty()
    }
}

/// Is direction v->t strictly inside the counter-clockwise sector from v->a
/// to v->b? `a == b` means the full turn minus that direction.
pub fn in_ccw_sector(v: Point, a: Point, b: Point, t: Point) -> bool {
    if a == b {
        return !(orient(v, a, t) == Ordering::Equal && cmp_angle(v, a, t) == Ordering::Equal);
    }
    if orient(v, a, b) == Ordering::Greater {
        orient(v, a, t) == Ordering::Greater && orient(v, t, b) == Ordering::Greater
    } else {
        // Reflex (or straight) sector: t is inside iff not in the closed
        // complementary sector from b to a.
        !(orient(v, b, t) != Ordering::Less && orient(v, t, a) != Ordering::Less)
    }
}

/// Corner of walk `w` at position i: the sector from w[i+1] ccw to w[i-1].
/// A walk of length 1 is an isolated point (full turn).
pub fn corner_contains(pts: &[Point], w: &[u32], i: usize, t: u32) -> bool {
    let k = w.len();
    if k == 1 {
        return true;
    }
    let v = pts[w[i] as usize];
    let next = pts[w[(i + 1) % k] as usize];
    let prev = pts[w[(i + k - 1) % k] as usize];
    in_ccw_sector(v, next, prev, pts[t as usize])
}

/// Position in walk `w` of the corner at vertex `u` through which edge u->t
/// leaves, if `u` is on the walk.
pub fn corner_of(pts: &[Point], w: &[u32], u: u32, t: u32) -> Option<usize> {
    let mut found = None;
    let mut count = 0;
    for (i, &x) in w.iter().enumerate() {
        if x == u {
            count += 1;
            found = Some(i);
        }
    }
    if count <= 1 {
        return found;
    }
    (0..w.len()).find(|&i| w[i] == u && corner_contains(pts, w, i, t))
}

struct UnionFind(Vec<u32>);
impl UnionFind {
    fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] as usize != x {
            let p = self.0[x] as usize;
            self.0[x] = self.0[p];
            x = p;
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.0[ra.max(rb)] = ra.min(rb) as u32;
        }
    }
}

/// The bounded faces of the skeleton `certain` (which contains the hull
/// edges), with the possible edges `optional` assigned to them.
/// `hull` is the ccw hull boundary (collinear points included).
pub fn skeleton_faces(
    pts: &[Point],
    certain: &[Edge],
    optional: &[Edge],
    hull: &[usize],
) -> Result<Vec<Face>, String> {
    let n = pts.len();
    // Outgoing half-edges per vertex, ccw. Half-edge 2s = a->b, 2s+1 = b->a.
    let head = |h: usize| -> usize {
        let e = certain[h / 2];
        if h.is_multiple_of(2) {
            e.b()
        } else {
            e.a()
        }
    };
    let tail = |h: usize| -> usize {
        let e = certain[h / 2];
        if h.is_multiple_of(2) {
            e.a()
        } else {
            e.b()
        }
    };
    let inc = Incidence::new(n, certain);
    let out_start: Vec<usize> = inc.start.iter().map(|&s| s as usize).collect();
    let mut out = vec![0usize; 2 * certain.len()];
    for v in 0..n {
        for slot in inc.range(v) {
            let id = inc.adj[slot].1 as usize;
            out[slot] = 2 * id + usize::from(certain[id].a() != v); // the half-edge leaving v
        }
    }
    // Each vertex's half-edges in ccw order (the rows sorted in parallel),
    // and the position of each half-edge in its tail's list.
    {
        let mut rows: Vec<(usize, &mut [usize])> = Vec::with_capacity(n);
        let mut rest = &mut out[..];
        for v in 0..n {
            let (r, tail_rows) = rest.split_at_mut(out_start[v + 1] - out_start[v]);
            rows.push((v, r));
            rest = tail_rows;
        }
        rows.par_iter_mut().with_min_len(1024).for_each(|(v, row)| {
            let v = *v;
            row.sort_by(|&h1, &h2| cmp_angle(pts[v], pts[head(h1)], pts[head(h2)]));
        });
    }
    let mut pos = vec![0usize; 2 * certain.len()];
    for v in 0..n {
        for (k, &h) in out[out_start[v]..out_start[v + 1]].iter().enumerate() {
            pos[h] = k;
        }
    }
    let row = |v: usize| &out[out_start[v]..out_start[v + 1]];
    let next = |h: usize| -> usize {
        // At v = head(h), the edge clockwise after v -> tail(h).
        let twin = h ^ 1;
        let v = head(h);
        let r = row(v);
        r[(pos[twin] + r.len() - 1) % r.len()]
    };
    // Union-find nodes: half-edges, then one node per point (isolated points).
    let nh = 2 * certain.len();
    let mut uf = UnionFind((0..(nh + n) as u32).collect());
    let mut cycle_of = vec![u32::MAX; nh];
    let mut cycles: Vec<Vec<usize>> = Vec::new();
    for h0 in 0..nh {
        if cycle_of[h0] != u32::MAX {
            continue;
        }
        let id = cycles.len() as u32;
        let mut c = Vec::new();
        let mut h = h0;
        loop {
            cycle_of[h] = id;
            c.push(h);
            uf.union(h0, h);
            h = next(h);
            if h == h0 {
                break;
            }
            if c.len() > nh {
                return Err("skeleton face walk does not close".into());
            }
        }
        cycles.push(c);
    }
    // The corner (half-edge) of vertex u through which edge u->t leaves.
    let corner = |u: usize, t: usize| -> usize {
        let r = row(u);
        if r.is_empty() {
            return nh + u;
        }
        if r.len() == 1 {
            return r[0];
        }
        for k in 0..r.len() {
            let a = pts[head(r[k])];
            let b = pts[head(r[(k + 1) % r.len()])];
            if in_ccw_sector(pts[u], a, b, pts[t]) {
                return r[k];
            }
        }
        r[0]
    };
    // The corners of the possible edges (in parallel), then their unions.
    let corners: Vec<(usize, usize)> = optional
        .par_iter()
        .with_min_len(1024)
        .map(|e| (corner(e.a(), e.b()), corner(e.b(), e.a())))
        .collect();
    let mut opt_node = Vec::with_capacity(optional.len());
    for &(cu, cv) in &corners {
        uf.union(cu, cv);
        opt_node.push(cu);
    }
    drop(corners);
    // The unbounded face: the cycle of hull[1] -> hull[0].
    let outer_root = {
        let (a, b) = (hull[1], hull[0]);
        let h = row(a)
            .iter()
            .copied()
            .find(|&h| head(h) == b)
            .ok_or("hull edge missing from the skeleton")?;
        uf.find(h)
    };
    // Face number per union-find root, in the order the roots are first met.
    let mut face_of_root = vec![u32::MAX; nh + n];
    let mut faces: Vec<Face> = Vec::new();
    let mut get = |root: usize, faces: &mut Vec<Face>| -> usize {
        if face_of_root[root] == u32::MAX {
            face_of_root[root] = faces.len() as u32;
            faces.push(Face::default());
        }
        face_of_root[root] as usize
    };
    for c in &cycles {
        let root = uf.find(c[0]);
        if root == outer_root {
            continue;
        }
        let f = get(root, &mut faces);
        faces[f]
            .cycles
            .push(c.iter().map(|&h| tail(h) as u32).collect());
    }
    for v in 0..n {
        if out_start[v] == out_start[v + 1] {
            let root = uf.find(nh + v);
            if root == outer_root {
                return Err(format!("point {v} is outside the hull"));
            }
            let f = get(root, &mut faces);
            faces[f].isolated.push(v as u32);
        }
    }
    for (k, e) in optional.iter().enumerate() {
        let root = uf.find(opt_node[k]);
        if root == outer_root {
            return Err(format!(
                "possible edge ({}, {}) lies outside the hull",
                e.0, e.1
            ));
        }
        let f = get(root, &mut faces);
        faces[f].optional.push(*e);
    }
    Ok(faces)
}
