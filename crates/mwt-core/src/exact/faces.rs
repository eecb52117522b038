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
#[derive(Debug, Clone, Default, PartialEq, Eq)]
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

/// The faces of the skeleton that need solving.
#[derive(Debug, Clone, Default)]
pub struct SkeletonFaces {
    /// Every bounded face but the empty triangles, in the order they are
    /// met in the numbering of `pts` (spatial when that is the tree order).
    pub faces: Vec<Face>,
    /// Indices into `faces` in the canonical order: by the key of the
    /// face's first walk ([`Face::cycles`]), which depends on the input
    /// numbering only.
    pub canonical: Vec<u32>,
    /// Bounded faces that are triangles (one walk of 3 corners, nothing
    /// inside): nothing to solve.
    pub triangles: usize,
}

/// Key of the half-edge u -> v in the input numbering `iu`, `iv`: the
/// edge (min, max), then its direction. Before the faces ran in the tree
/// numbering this was the order of the half-edge ids 2s, 2s + 1 over the
/// sorted edge list s, so the walks, their order and the face order below
/// are those of the input numbering, whatever numbering the points have.
#[inline]
fn half_edge_key(iu: u32, iv: u32) -> u128 {
    (u128::from(iu.min(iv)) << 33) | (u128::from(iu.max(iv)) << 1) | u128::from(iu > iv)
}

/// The bounded faces of the skeleton `certain` (which contains the hull
/// edges), with the possible edges `optional` assigned to them.
/// `hull` is the ccw hull boundary (collinear points included); `input[v]`
/// is the input index of point v (faces, walks and lists are in the
/// numbering of `pts`; their order and the walks' first corners follow the
/// input numbering, as the tie rules of the DP and the branch and bound
/// refer to it):
///
/// - each walk starts at its half-edge of smallest [`half_edge_key`];
/// - a face's walks are sorted by the key of their first half-edge, its
///   isolated points by input index, its possible edges by input edge;
/// - [`SkeletonFaces::canonical`] sorts the faces by their first walk's key.
pub fn skeleton_faces(
    pts: &[Point],
    certain: &[Edge],
    optional: &[Edge],
    hull: &[usize],
    input: &[u32],
) -> Result<SkeletonFaces, String> {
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
    drop(inc);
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
    let mut pos = vec![0u32; 2 * certain.len()];
    for v in 0..n {
        for (k, &h) in out[out_start[v]..out_start[v + 1]].iter().enumerate() {
            pos[h] = k as u32;
        }
    }
    let row = |v: usize| &out[out_start[v]..out_start[v + 1]];
    let next = |h: usize| -> usize {
        // At v = head(h), the edge clockwise after v -> tail(h).
        let twin = h ^ 1;
        let v = head(h);
        let r = row(v);
        r[(pos[twin] as usize + r.len() - 1) % r.len()]
    };
    // The boundary walks, each from its half-edge of smallest key: walk c
    // is walk_items[walk_start[c]..walk_start[c + 1]] (half-edges).
    let nh = 2 * certain.len();
    let mut cycle_of = vec![u32::MAX; nh];
    let mut walk_start: Vec<usize> = vec![0];
    let mut walk_items: Vec<usize> = Vec::with_capacity(nh);
    for h0 in 0..nh {
        if cycle_of[h0] != u32::MAX {
            continue;
        }
        let id = walk_start.len() as u32 - 1;
        let from = walk_items.len();
        let mut h = h0;
        let mut best = (u128::MAX, from);
        loop {
            cycle_of[h] = id;
            let key = half_edge_key(input[tail(h)], input[head(h)]);
            if key < best.0 {
                best = (key, walk_items.len());
            }
            walk_items.push(h);
            h = next(h);
            if h == h0 {
                break;
            }
            if walk_items.len() - from > nh {
                return Err("skeleton face walk does not close".into());
            }
        }
        walk_items[from..].rotate_left(best.1 - from);
        walk_start.push(walk_items.len());
    }
    let walks = walk_start.len() - 1;
    // Union-find nodes: walks, then one node per point (isolated points).
    let mut uf = UnionFind((0..(walks + n) as u32).collect());
    // The node (walk of the corner) of vertex u through which edge u->t leaves.
    let corner = |u: usize, t: usize| -> usize {
        let r = row(u);
        if r.is_empty() {
            return walks + u;
        }
        if r.len() == 1 {
            return cycle_of[r[0]] as usize;
        }
        for k in 0..r.len() {
            let a = pts[head(r[k])];
            let b = pts[head(r[(k + 1) % r.len()])];
            if in_ccw_sector(pts[u], a, b, pts[t]) {
                return cycle_of[r[k]] as usize;
            }
        }
        cycle_of[r[0]] as usize
    };
    // The corners of the possible edges (in parallel), then their unions.
    let opt_node: Vec<(u32, u32)> = optional
        .par_iter()
        .with_min_len(1024)
        .map(|e| (corner(e.a(), e.b()) as u32, corner(e.b(), e.a()) as u32))
        .collect();
    for &(cu, cv) in &opt_node {
        uf.union(cu as usize, cv as usize);
    }
    // The unbounded face: the walk of hull[1] -> hull[0].
    let outer_root = {
        let (a, b) = (hull[1], hull[0]);
        let h = row(a)
            .iter()
            .copied()
            .find(|&h| head(h) == b)
            .ok_or("hull edge missing from the skeleton")?;
        uf.find(cycle_of[h] as usize)
    };
    // Per root, the members: 1 for a walk of 3 corners, 2 for anything
    // else, so a face is an empty triangle iff its count is 1.
    let root_of: Vec<u32> = (0..walks + n).map(|x| uf.find(x) as u32).collect();
    drop(uf);
    let mut members = vec![0u32; walks + n];
    for c in 0..walks {
        let len = walk_start[c + 1] - walk_start[c];
        members[root_of[c] as usize] += if len == 3 { 1 } else { 2 };
    }
    for v in 0..n {
        if out_start[v] == out_start[v + 1] {
            members[root_of[walks + v] as usize] += 2;
        }
    }
    for &(cu, _) in &opt_node {
        members[root_of[cu as usize] as usize] += 2;
    }
    // Face number per root, in the order the roots are first met.
    let mut face_of_root = vec![u32::MAX; walks + n];
    let mut faces: Vec<Face> = Vec::new();
    let mut triangles = 0;
    let mut get = |root: usize, faces: &mut Vec<Face>| -> usize {
        if face_of_root[root] == u32::MAX {
            face_of_root[root] = faces.len() as u32;
            faces.push(Face::default());
        }
        face_of_root[root] as usize
    };
    for c in 0..walks {
        let root = root_of[c] as usize;
        if root == outer_root {
            continue;
        }
        if members[root] == 1 {
            triangles += 1;
            continue;
        }
        let f = get(root, &mut faces);
        let walk = &walk_items[walk_start[c]..walk_start[c + 1]];
        faces[f]
            .cycles
            .push(walk.iter().map(|&h| tail(h) as u32).collect());
    }
    drop((walk_items, walk_start, cycle_of));
    for v in 0..n {
        if out_start[v] == out_start[v + 1] {
            let root = root_of[walks + v] as usize;
            if root == outer_root {
                return Err(format!("point {} is outside the hull", input[v]));
            }
            let f = get(root, &mut faces);
            faces[f].isolated.push(v as u32);
        }
    }
    for (k, e) in optional.iter().enumerate() {
        let root = root_of[opt_node[k].0 as usize] as usize;
        if root == outer_root {
            return Err(format!(
                "possible edge ({}, {}) lies outside the hull",
                input[e.a()],
                input[e.b()]
            ));
        }
        let f = get(root, &mut faces);
        faces[f].optional.push(*e);
    }
    // The canonical order of each face's lists (see above).
    let key_of_walk = |w: &[u32]| half_edge_key(input[w[0] as usize], input[w[1] as usize]);
    let in_edge = |e: &Edge| Edge::new(input[e.a()], input[e.b()]);
    faces.par_iter_mut().with_min_len(256).for_each(|f| {
        if f.cycles.len() > 1 {
            f.cycles.sort_by_key(|w| key_of_walk(w));
        }
        if f.isolated.len() > 1 {
            f.isolated.sort_by_key(|&v| input[v as usize]);
        }
        if f.optional.len() > 1 {
            f.optional.sort_by_key(in_edge);
        }
    });
    let mut canonical: Vec<u32> = (0..faces.len() as u32).collect();
    canonical.par_sort_by_cached_key(|&f| {
        faces[f as usize]
            .cycles
            .first()
            .map_or(u128::MAX, |w| key_of_walk(w))
    });
    Ok(SkeletonFaces {
        faces,
        canonical,
        triangles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::holes::solve_face_with_holes;
    use crate::exact::polygon_dp::triangulate_walk;
    use crate::geometry::hull::convex_hull;
    use crate::geometry::points::PointSet;
    use crate::geometry::predicates::{edges_conflict, point_in_segment_interior};
    use crate::geometry::weight::Weight;
    use crate::test_support::{lattice, uniform};
    use crate::triangulation::delaunay::delaunay;
    use rand::{seq::SliceRandom, Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// A skeleton on `ps`: the hull and a random part of the Delaunay edges
    /// as certain edges (so some faces have holes and isolated points), and
    /// as possible edges every other segment that meets no certain edge.
    fn skeleton(ps: &PointSet, keep: f64, seed: u64) -> (Vec<Edge>, Vec<Edge>, Vec<usize>) {
        let pts = ps.points();
        let mut rng = Pcg64::seed_from_u64(seed);
        let hull = convex_hull(ps);
        let mut certain: Vec<Edge> = (0..hull.len())
            .map(|i| Edge::new(hull[i] as u32, hull[(i + 1) % hull.len()] as u32))
            .collect();
        // Points 3, 10, 17, ... off the hull lose all their edges (isolated).
        let isolated = |v: usize| v % 7 == 3 && !hull.contains(&v);
        certain.extend(
            delaunay(ps)
                .unwrap()
                .into_iter()
                .filter(|e| !isolated(e.a()) && !isolated(e.b()))
                .filter(|_| rng.random::<f64>() < keep),
        );
        certain.sort_unstable();
        certain.dedup();
        let n = pts.len() as u32;
        let conflict = |e: Edge, f: Edge| edges_conflict(pts, e, f);
        let optional = (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| Edge(a, b)))
            .filter(|e| certain.binary_search(e).is_err())
            .filter(|e| {
                !(0..pts.len()).any(|k| {
                    k != e.a()
                        && k != e.b()
                        && point_in_segment_interior(pts[e.a()], pts[e.b()], pts[k])
                })
            })
            .filter(|&e| certain.iter().all(|&f| !conflict(e, f)))
            .collect();
        (certain, optional, hull)
    }

    /// The faces and their solutions, in the input numbering, listed in the
    /// canonical order, computed with the points renumbered by `perm`
    /// (point k of the new numbering is input point perm[k]).
    fn faces_renumbered(
        ps: &PointSet,
        (certain, optional, hull): &(Vec<Edge>, Vec<Edge>, Vec<usize>),
        perm: &[u32],
    ) -> (usize, Vec<(Face, Vec<Edge>)>) {
        let pts = ps.points();
        let mut rank = vec![0u32; perm.len()];
        for (k, &i) in perm.iter().enumerate() {
            rank[i as usize] = k as u32;
        }
        let to_new = |e: &Edge| Edge::new(rank[e.a()], rank[e.b()]);
        let to_input = |e: &Edge| Edge::new(perm[e.a()], perm[e.b()]);
        let qts: Vec<Point> = perm.iter().map(|&i| pts[i as usize]).collect();
        let mut c2: Vec<Edge> = certain.iter().map(to_new).collect();
        let mut o2: Vec<Edge> = optional.iter().map(to_new).collect();
        c2.sort_unstable();
        o2.sort_unstable();
        let h2: Vec<usize> = hull.iter().map(|&v| rank[v] as usize).collect();
        let sf = skeleton_faces(&qts, &c2, &o2, &h2, perm).unwrap();
        assert_eq!(sf.canonical.len(), sf.faces.len());
        let solved = sf
            .canonical
            .iter()
            .map(|&k| {
                let f = &sf.faces[k as usize];
                let mut sol: Vec<Edge> = if f.is_simple() {
                    triangulate_walk(&qts, &f.cycles[0], &f.optional, Weight::Euclidean)
                        .unwrap()
                        .1
                } else {
                    solve_face_with_holes(&qts, perm, f, Weight::Euclidean, None)
                        .unwrap()
                        .edges
                };
                sol = sol.iter().map(to_input).collect();
                sol.sort_unstable();
                let face = Face {
                    cycles: f
                        .cycles
                        .iter()
                        .map(|w| w.iter().map(|&v| perm[v as usize]).collect())
                        .collect(),
                    isolated: f.isolated.iter().map(|&v| perm[v as usize]).collect(),
                    optional: f.optional.iter().map(to_input).collect(),
                };
                (face, sol)
            })
            .collect();
        (sf.triangles, solved)
    }

    /// The faces, their lists, the walks' first corners, their order and
    /// the solutions of the DP and the branch and bound (ties included: the
    /// lattice has many equally heavy diagonals) are those of the input
    /// numbering, whatever numbering the points are processed in.
    #[test]
    fn faces_and_their_solutions_do_not_depend_on_the_numbering() {
        for (ps, keep) in [(lattice(6), 0.75), (uniform(40, 3), 0.6)] {
            let n = ps.len();
            let sk = skeleton(&ps, keep, 5);
            let identity: Vec<u32> = (0..n as u32).collect();
            let (tri, base) = faces_renumbered(&ps, &sk, &identity);
            assert!(
                base.iter().any(|(f, _)| !f.is_simple()),
                "no face with holes"
            );
            assert!(base.iter().any(|(f, _)| f.is_simple()), "no simple face");
            // Walks start at their smallest half-edge, faces in that order.
            let key = |w: &[u32]| half_edge_key(w[0], w[1]);
            for (f, _) in &base {
                for w in &f.cycles {
                    let k = w.len();
                    assert!((0..k).all(|i| key(w) <= half_edge_key(w[i], w[(i + 1) % k])));
                }
            }
            assert!(base
                .windows(2)
                .all(|p| key(&p[0].0.cycles[0]) < key(&p[1].0.cycles[0])));
            for seed in 0..3 {
                let mut perm = identity.clone();
                perm.shuffle(&mut Pcg64::seed_from_u64(seed));
                let (tri2, other) = faces_renumbered(&ps, &sk, &perm);
                assert_eq!(tri, tri2);
                assert_eq!(base, other, "numbering {seed}");
            }
        }
    }
}
