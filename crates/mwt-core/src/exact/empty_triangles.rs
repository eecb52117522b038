//! The empty triangles of the candidate graph: triangles whose three sides are
//! candidate edges and whose interior holds no input point. Every face of a
//! minimum weight triangulation is one of them. Each triangle is found once,
//! from its two smallest vertex indices; emptiness is tested exactly
//! (orientation predicates) on the points of the grid cells under its box.

use super::graph::CandidateGraph;
use crate::index::range_grid::RangeGrid;
use crate::geometry::points::Point;
use crate::geometry::predicates::orient;
use rayon::prelude::*;
use std::cmp::Ordering;

#[derive(Debug, Clone)]
pub struct EmptyTriangles {
    /// Vertices, counter-clockwise.
    pub verts: Vec<[u32; 3]>,
    /// Edge ids of the sides (v0 v1), (v1 v2), (v2 v0).
    pub sides: Vec<[u32; 3]>,
    /// For edge id e = (a, b), a < b: triangles on its left (`2e`) and right (`2e + 1`).
    start: Vec<u32>,
    items: Vec<u32>,
}

impl EmptyTriangles {
    /// The triangles are listed in the order of their smallest-index edge
    /// (the same order whatever the number of threads).
    pub fn build(pts: &[Point], g: &CandidateGraph, grid: &RangeGrid) -> Self {
        const CHUNK: usize = 1024;
        let m = g.edges.len();
        let parts: Vec<(Vec<[u32; 3]>, Vec<[u32; 3]>)> = (0..m.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let (mut verts, mut sides) = (Vec::new(), Vec::new());
                for e_ab in c * CHUNK..((c + 1) * CHUNK).min(m) {
                    let e = g.edges[e_ab];
                    let (a, b) = (e.a(), e.b());
                    for &(c, e_ac) in g.neighbours(a) {
                        let c = c as usize;
                        if c <= b {
                            continue;
                        }
                        let Some(e_bc) = g.edge_id(b, c) else {
                            continue;
                        };
                        let o = orient(pts[a], pts[b], pts[c]);
                        let (tri, sd) = match o {
                            Ordering::Equal => continue,
                            Ordering::Greater => ([a, b, c], [e_ab as u32, e_bc, e_ac]),
                            Ordering::Less => ([a, c, b], [e_ac, e_bc, e_ab as u32]),
                        };
                        if is_empty(pts, grid, tri) {
                            verts.push([tri[0] as u32, tri[1] as u32, tri[2] as u32]);
                            sides.push(sd);
                        }
                    }
                }
                (verts, sides)
            })
            .collect();
        let total: usize = parts.iter().map(|p| p.0.len()).sum();
        let mut verts = Vec::with_capacity(total);
        let mut sides = Vec::with_capacity(total);
        for (v, s) in parts {
            verts.extend(v);
            sides.extend(s);
        }
        // Side lists.
        let mut start = vec![0u32; 2 * m + 1];
        let side_of = |t: usize, k: usize| -> usize {
            let e = sides[t][k] as usize;
            let (u, _) = (verts[t][k], verts[t][(k + 1) % 3]);
            // The triangle is on the left of its ccw side u -> next. For the
            // edge stored as (a, b) with a < b, that is its left iff u == a.
            2 * e + usize::from(u != g.edges[e].0)
        };
        for t in 0..verts.len() {
            for k in 0..3 {
                start[side_of(t, k) + 1] += 1;
            }
        }
        for i in 0..2 * m {
            start[i + 1] += start[i];
        }
        let mut fill: Vec<u32> = start[..2 * m].to_vec();
        let mut items = vec![0u32; 3 * verts.len()];
        for t in 0..verts.len() {
            for k in 0..3 {
                let s = side_of(t, k);
                items[fill[s] as usize] = t as u32;
                fill[s] += 1;
            }
        }
        EmptyTriangles {
            verts,
            sides,
            start,
            items,
        }
    }

    pub fn len(&self) -> usize {
        self.verts.len()
    }
    pub fn is_empty(&self) -> bool {
        self.verts.is_empty()
    }
    /// Triangles on the left (side 0) or right (side 1) of edge `e` = (a, b), a < b.
    #[inline]
    pub fn on_side(&self, e: usize, side: usize) -> &[u32] {
        let s = 2 * e + side;
        &self.items[self.start[s] as usize..self.start[s + 1] as usize]
    }
    /// The vertex of triangle `t` opposite its side `e`.
    #[inline]
    pub fn apex(&self, t: usize, e: u32) -> u32 {
        let k = self.sides[t]
            .iter()
            .position(|&s| s == e)
            .expect("side of triangle");
        self.verts[t][(k + 2) % 3]
    }
}

/// Does the ccw triangle `tri` contain no input point in its interior? Its
/// sides are candidate edges, which pass through no point, and its vertices
/// are excluded, so only strict interiority matters. Exact.
fn is_empty(pts: &[Point], grid: &RangeGrid, tri: [usize; 3]) -> bool {
    let [a, b, c] = tri.map(|i| pts[i]);
    let mut empty = true;
    grid.for_each_in_box(
        a.x.min(b.x).min(c.x),
        a.y.min(b.y).min(c.y),
        a.x.max(b.x).max(c.x),
        a.y.max(b.y).max(c.y),
        |k| {
            let k = k as usize;
            if !empty || k == tri[0] || k == tri[1] || k == tri[2] {
                return;
            }
            let p = pts[k];
            if orient(a, b, p) == Ordering::Greater
                && orient(b, c, p) == Ordering::Greater
                && orient(c, a, p) == Ordering::Greater
            {
                empty = false;
            }
        },
    );
    empty
}
