//! The empty triangles of the candidate graph: triangles whose three sides are
//! candidate edges and whose interior holds no input point. Every face of a
//! minimum weight triangulation is one of them. Each triangle is found once,
//! from its two smallest vertex indices; emptiness is tested exactly
//! (orientation predicates) on the points of the grid cells under its box.

use super::diamond::box_meets_triangle;
use super::graph::CandidateGraph;
use super::kd_tree::KdTree;
use crate::geometry::points::{Edge, Point};
use crate::geometry::predicates::orient;
use crate::index::range_grid::RangeGrid;
use rayon::prelude::*;
use std::cmp::Ordering;

#[derive(Debug, Clone)]
pub struct EmptyTriangles {
    /// Per triangle (ccw v0 v1 v2), its sides (v0 v1), (v1 v2), (v2 v0) as
    /// *slots* 2e + s: edge id e = (a, b), a < b, and s = 0 if the triangle
    /// is on the left of a -> b, 1 on the right. (Vertices are not stored:
    /// 12 bytes per triangle; [`EmptyTriangles::apex`] finds them.)
    slots: Vec<[u32; 3]>,
    /// `start[s]..start[s + 1]` indexes `items`: the triangles at slot s.
    start: Vec<u32>,
    items: Vec<u32>,
}

/// The empty triangles as found, before they are indexed by side
/// ([`EmptyTriangles::scan`], then [`Scanned::index`]): the caller can free
/// the candidate graph's rows in between (memory peak).
pub struct Scanned {
    slots: Vec<[u32; 3]>,
    /// Candidate edges.
    m: usize,
}

impl EmptyTriangles {
    /// [`EmptyTriangles::scan`] and [`Scanned::index`] in one.
    pub fn build(tree: &KdTree, g: &CandidateGraph, grid: &RangeGrid) -> Self {
        Self::scan(tree, g, grid).index()
    }

    /// The empty triangles, listed in the order of their smallest-index
    /// edge (the same order whatever the number of threads).
    pub fn scan(tree: &KdTree, g: &CandidateGraph, grid: &RangeGrid) -> Scanned {
        let pts = &tree.pts[..];
        const CHUNK: usize = 1024;
        let m = g.edges.len();
        let slot = |e: u32, u: usize| 2 * e + u32::from(u != g.edges[e as usize].a());
        let cells = point_cells(grid, pts);
        let chunk = |c: usize, out: &mut Vec<[u32; 3]>| {
            for e_ab in c * CHUNK..((c + 1) * CHUNK).min(m) {
                let e = g.edges[e_ab];
                let (a, b) = (e.a(), e.b());
                let e_ab = e_ab as u32;
                // Common neighbours c > b of a and b: a merge of the two
                // rows (both sorted by neighbour).
                let (ra, rb) = (g.neighbours(a), g.neighbours(b));
                let mut ia = ra.partition_point(|&(c, _)| c as usize <= b);
                let mut ib = rb.partition_point(|&(c, _)| c as usize <= b);
                while ia < ra.len() && ib < rb.len() {
                    let ((ca, e_ac), (cb, e_bc)) = (ra[ia], rb[ib]);
                    // Advance past the smaller (both when equal) without a
                    // branch on the comparison (it is data-dependent).
                    ia += usize::from(ca <= cb);
                    ib += usize::from(cb <= ca);
                    if ca != cb {
                        continue;
                    }
                    let c = ca as usize;
                    let (tri, sd) = match orient(pts[a], pts[b], pts[c]) {
                        Ordering::Equal => continue,
                        Ordering::Greater => ([a, b, c], [e_ab, e_bc, e_ac]),
                        Ordering::Less => ([a, c, b], [e_ac, e_bc, e_ab]),
                    };
                    if is_empty(tree, grid, &cells, tri) {
                        // The triangle is on the left of its ccw side tri[k] -> tri[k + 1].
                        out.push([
                            slot(sd[0], tri[0]),
                            slot(sd[1], tri[1]),
                            slot(sd[2], tri[2]),
                        ]);
                    }
                }
            }
        };
        // Blocks of chunks, appended in order: the parallel parts of one
        // block at a time are held twice (not all triangles), and the list is
        // reserved from the rate seen so far.
        let chunks = m.div_ceil(CHUNK);
        let per_block = chunks.div_ceil(16).max(64);
        let mut slots: Vec<[u32; 3]> = Vec::new();
        for b0 in (0..chunks).step_by(per_block) {
            let b1 = (b0 + per_block).min(chunks);
            // Each chunk into a reused buffer, copied at its exact size (no
            // trail of freed doubling buffers for the allocator to keep).
            let parts: Vec<Vec<[u32; 3]>> = (b0..b1)
                .into_par_iter()
                .map_init(Vec::new, |buf, c| {
                    buf.clear();
                    chunk(c, buf);
                    buf.to_vec()
                })
                .collect();
            let add: usize = parts.iter().map(Vec::len).sum();
            if slots.capacity() < slots.len() + add {
                let done = (b1 * CHUNK).min(m);
                let guess = (slots.len() + add) as f64 * m as f64 / done as f64 * 1.05;
                let more = (guess as usize).max(slots.len() + add) - slots.len();
                slots.reserve(more);
            }
            for part in parts {
                slots.extend(part);
            }
        }
        Scanned { slots, m }
    }
}

impl Scanned {
    /// The triangles indexed by side: the triangles on each side of each
    /// edge, in the order of the list.
    pub fn index(self) -> EmptyTriangles {
        let Scanned { slots, m } = self;
        // Triangle lists per slot (counting sort).
        let mut start = vec![0u32; 2 * m + 1];
        for t in &slots {
            for &s in t {
                start[s as usize + 1] += 1;
            }
        }
        for i in 0..2 * m {
            start[i + 1] += start[i];
        }
        let mut fill: Vec<u32> = start[..2 * m].to_vec();
        let mut items = vec![0u32; 3 * slots.len()];
        for (t, sl) in slots.iter().enumerate() {
            for &s in sl {
                items[fill[s as usize] as usize] = t as u32;
                fill[s as usize] += 1;
            }
        }
        EmptyTriangles {
            slots,
            start,
            items,
        }
    }
}

impl EmptyTriangles {
    pub fn len(&self) -> usize {
        self.slots.len()
    }
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }
    /// Edge ids of the sides (v0 v1), (v1 v2), (v2 v0) of triangle `t`.
    #[inline]
    pub fn sides(&self, t: usize) -> [u32; 3] {
        self.slots[t].map(|s| s >> 1)
    }
    /// Triangles on the left (side 0) or right (side 1) of edge `e` = (a, b), a < b.
    #[inline]
    pub fn on_side(&self, e: usize, side: usize) -> &[u32] {
        let s = 2 * e + side;
        &self.items[self.start[s] as usize..self.start[s + 1] as usize]
    }
    /// The vertex of triangle `t` opposite its side `e`. The sides are
    /// (v0 v1), (v1 v2), (v2 v0); if `e` is side k, the apex v(k+2) is the
    /// first vertex of side k + 2, which its slot's bit names (0: the
    /// edge's smaller end).
    #[inline]
    pub fn apex(&self, g: &CandidateGraph, t: usize, e: u32) -> u32 {
        let sl = self.slots[t];
        let k = sl
            .iter()
            .position(|&s| s >> 1 == e)
            .expect("side of triangle");
        let s = sl[(k + 2) % 3];
        let Edge(a, b) = g.edges[(s >> 1) as usize];
        if s & 1 == 0 {
            a
        } else {
            b
        }
    }
}

/// The grid cell (column, row) of every point, as the grid files it.
fn point_cells(grid: &RangeGrid, pts: &[Point]) -> Vec<[u32; 2]> {
    pts.par_iter()
        .with_min_len(4096)
        .map(|&p| [grid.ix(p.x) as u32, grid.iy(p.y) as u32])
        .collect()
}

/// The cells [ax, bx, ay, by] (inclusive) that can hold a point of the
/// triangle `tri`: the columns and rows from the smallest to the largest of
/// its corners' (`cells`, [`point_cells`]). A point inside lies between
/// the corners' smallest and largest x (and y), and the grid's column
/// (row) of a coordinate never decreases as it grows (a subtraction, a
/// division by a positive constant and a truncation, each monotone in
/// floating point), so its cell is among these; no margin is needed.
#[inline]
fn triangle_cells(cells: &[[u32; 2]], tri: [usize; 3]) -> [usize; 4] {
    let [p, q, r] = tri.map(|v| cells[v]);
    [
        p[0].min(q[0]).min(r[0]) as usize,
        p[0].max(q[0]).max(r[0]) as usize,
        p[1].min(q[1]).min(r[1]) as usize,
        p[1].max(q[1]).max(r[1]) as usize,
    ]
}

/// Does the ccw triangle `tri` contain no input point in its interior? Its
/// sides are candidate edges, which pass through no point, and its vertices
/// are excluded, so only strict interiority matters. Exact. The points are
/// those of the grid cells under its box, or, where those cells hold many
/// points (clusters), of the tree nodes that meet the triangle.
fn is_empty(tree: &KdTree, grid: &RangeGrid, cells: &[[u32; 2]], tri: [usize; 3]) -> bool {
    let span = triangle_cells(cells, tri);
    let [ax, bx, ay, by] = span;
    let count: usize = (ay..=by).map(|iy| grid.row_items(iy, ax, bx).len()).sum();
    if count > TREE_FROM {
        is_empty_in_tree(tree, tri)
    } else {
        is_empty_in_cells(tree, grid, tri, span)
    }
}

/// Is point `k` strictly inside the ccw triangle `tri` (not one of its corners)?
#[inline]
fn strictly_inside(pts: &[Point], tri: [usize; 3], k: usize) -> bool {
    if k == tri[0] || k == tri[1] || k == tri[2] {
        return false;
    }
    let [a, b, c] = tri.map(|i| pts[i]);
    let p = pts[k];
    orient(a, b, p) == Ordering::Greater
        && orient(b, c, p) == Ordering::Greater
        && orient(c, a, p) == Ordering::Greater
}

/// [`is_empty`] over the grid cells under the triangle's box, with a
/// floating-point filter in front of the exact orientation tests
/// ([`InsideTest`]).
#[cfg(test)]
fn is_empty_in_grid(tree: &KdTree, grid: &RangeGrid, cells: &[[u32; 2]], tri: [usize; 3]) -> bool {
    is_empty_in_cells(tree, grid, tri, triangle_cells(cells, tri))
}

/// [`is_empty_in_grid`] over the cells `span` = [ax, bx, ay, by] (inclusive)
/// already computed: one slice of points per row of cells.
#[inline]
fn is_empty_in_cells(tree: &KdTree, grid: &RangeGrid, tri: [usize; 3], span: [usize; 4]) -> bool {
    let pts = &tree.pts;
    let test = InsideTest::new(pts, tri);
    let [ax, bx, ay, by] = span;
    (ay..=by).all(|iy| {
        grid.row_items(iy, ax, bx)
            .iter()
            .all(|&k| !test.strictly_inside(pts, k as usize))
    })
}

/// Strict interiority in one ccw triangle for many points: each
/// orientation is first evaluated in floating point with the error bound
/// of `robust::orient2d`'s own filter (the same products of rounded
/// coordinate differences), and only when that is inconclusive exactly.
/// Decides exactly as [`strictly_inside`].
struct InsideTest {
    tri: [usize; 3],
    v: [Point; 3],
    /// Side vectors v[k + 1] - v[k].
    e: [(f64, f64); 3],
}

impl InsideTest {
    fn new(pts: &[Point], tri: [usize; 3]) -> Self {
        let v = tri.map(|i| pts[i]);
        let e = [0, 1, 2].map(|k| {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            (b.x - a.x, b.y - a.y)
        });
        InsideTest { tri, v, e }
    }
    #[inline]
    fn strictly_inside(&self, pts: &[Point], k: usize) -> bool {
        if k == self.tri[0] || k == self.tri[1] || k == self.tri[2] {
            return false;
        }
        let p = pts[k];
        // The three filtered signs without early exits (the outcomes are
        // data-dependent: branches on them would be mispredicted).
        let (mut pos, mut neg) = (true, false);
        let mut det = [0.0; 3];
        let mut bound = [0.0; 3];
        for s in 0..3 {
            let a = self.v[s];
            let (ex, ey) = self.e[s];
            let t1 = ex * (p.y - a.y);
            let t2 = ey * (p.x - a.x);
            det[s] = t1 - t2;
            // robust::orient2d's bound (Ozaki et al.), valid for this form
            // too: two products of rounded differences of input coordinates.
            bound[s] = 3.330_669_062_177_372_2e-16 * (t1 + t2).abs();
            pos &= det[s] > bound[s];
            neg |= det[s] < -bound[s];
        }
        if neg {
            return false;
        }
        if pos {
            return true;
        }
        // Some sign is uncertain, none certainly negative: exactly.
        (0..3).all(|s| {
            det[s] > bound[s] || orient(self.v[s], self.v[(s + 1) % 3], p) == Ordering::Greater
        })
    }
}

/// [`is_empty`] over the tree nodes that meet the triangle (grown by a margin).
fn is_empty_in_tree(tree: &KdTree, tri: [usize; 3]) -> bool {
    let pts = &tree.pts;
    let t = tri.map(|i| pts[i]);
    let eps = 1e-9
        * (t[0].x.max(t[1].x).max(t[2].x) - t[0].x.min(t[1].x).min(t[2].x)
            + t[0].y.max(t[1].y).max(t[2].y)
            - t[0].y.min(t[1].y).min(t[2].y));
    !tree.any_in_nodes(
        |nd| box_meets_triangle(nd, &t, eps),
        |k| strictly_inside(pts, tri, k),
    )
}

/// Triangles whose box holds more grid points than this are scanned over the tree.
const TREE_FROM: usize = 48;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{square_cluster, uniform_box};
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// The grid scan and the tree scan agree on every triangle, on dense
    /// clusters in a sparse background (where the tree path is taken).
    #[test]
    fn grid_and_tree_scans_agree() {
        let mut rng = Pcg64::seed_from_u64(5);
        let mut xy = Vec::new();
        for _ in 0..4 {
            let (cx, cy) = (rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0);
            xy.extend(square_cluster(&mut rng, 500, cx, cy, 5.0));
        }
        xy.extend(uniform_box(&mut rng, 200, 1000.0, 1000.0));
        // Integer points too: many collinear triples and points on sides.
        for x in 0..20 {
            for y in 0..20 {
                xy.push(Point::new(500.0 + x as f64, 500.0 + y as f64));
            }
        }
        let tree = KdTree::new(&xy);
        let grid = RangeGrid::new(&tree.pts, 1.0);
        let cells = point_cells(&grid, &tree.pts);
        let n = xy.len();
        let (mut crowded, mut empty) = (0, 0);
        for _ in 0..20_000 {
            let i = rng.random_range(0..n);
            // Mostly near neighbours in the tree order, some far.
            let j = if rng.random::<f64>() < 0.8 {
                (i + rng.random_range(1..40)) % n
            } else {
                rng.random_range(0..n)
            };
            let k = if rng.random::<f64>() < 0.8 {
                (i + rng.random_range(1..40)) % n
            } else {
                rng.random_range(0..n)
            };
            if i == j || j == k || i == k {
                continue;
            }
            let tri = match orient(tree.pts[i], tree.pts[j], tree.pts[k]) {
                Ordering::Equal => continue,
                Ordering::Greater => [i, j, k],
                Ordering::Less => [i, k, j],
            };
            let g = is_empty_in_grid(&tree, &grid, &cells, tri);
            assert_eq!(g, is_empty_in_tree(&tree, tri), "triangle {tri:?}");
            let [a, b, c] = tri.map(|v| tree.pts[v]);
            crowded += usize::from(
                grid.count_in_box(
                    a.x.min(b.x).min(c.x),
                    a.y.min(b.y).min(c.y),
                    a.x.max(b.x).max(c.x),
                    a.y.max(b.y).max(c.y),
                ) > TREE_FROM,
            );
            empty += usize::from(g);
        }
        // Both paths and both answers occur.
        assert!(
            crowded > 1000 && empty > 1000,
            "crowded {crowded}, empty {empty}"
        );
    }
}
