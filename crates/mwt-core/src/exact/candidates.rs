//! Candidate edges: a superset of the edges of every minimum weight
//! triangulation.
//!
//! - Euclidean weight: the diamond test (Drysdale, McElfresh & Snoeyink,
//!   base angle pi/4.6), see [`crate::exact::diamond`].
//! - Squared weight: no diamond-type filter is proven, so all pairs, without
//!   the pairs whose segment passes through a third point (no triangulation
//!   contains those). Quadratic in memory, hence the limit
//!   [`MAX_ALL_PAIRS_N`].

use super::kd_tree::KdTree;
use crate::error::{MwtError, MwtResult};
use crate::exact::diamond::{diamond_in_tree, DIAMOND_ANGLE};
use crate::geometry::hull::convex_hull;
use crate::geometry::points::{Edge, Point, PointSet};
use crate::geometry::predicates::point_in_segment_interior;
use crate::geometry::weight::Weight;
use crate::index::range_grid::RangeGrid;
use rayon::prelude::*;

/// Largest n for the all-pairs candidate set (squared weight): n(n-1)/2
/// edges and the empty triangles on them.
pub const MAX_ALL_PAIRS_N: usize = 1500;

/// How the candidate edges are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CandidateMode {
    /// Diamond test for the Euclidean weight, all pairs for the squared weight.
    Auto,
    /// All pairs, for either weight (a check of the diamond filter).
    AllPairs,
}

impl CandidateMode {
    pub fn parse(s: &str) -> MwtResult<Self> {
        match s {
            "auto" | "diamond" => Ok(CandidateMode::Auto),
            "all" | "all_pairs" => Ok(CandidateMode::AllPairs),
            _ => Err(MwtError::param(
                "candidates",
                format!("unknown candidate mode '{s}'; choose 'auto' or 'all_pairs'"),
            )),
        }
    }
}

/// The candidate edges, sorted by index pair.
pub fn candidate_edges(ps: &PointSet, w: Weight, mode: CandidateMode) -> MwtResult<Vec<Edge>> {
    let tree = KdTree::new(ps.points());
    let hull: Vec<usize> = convex_hull(ps);
    let mut rank = vec![0u32; ps.len()];
    for (k, &i) in tree.order.iter().enumerate() {
        rank[i as usize] = k as u32;
    }
    let hull: Vec<usize> = hull.iter().map(|&i| rank[i] as usize).collect();
    let mut out = candidate_edges_in_tree(&tree, &hull, w, mode)?;
    for e in out.iter_mut() {
        *e = Edge::new(tree.order[e.a()], tree.order[e.b()]);
    }
    out.sort_unstable();
    Ok(out)
}

/// The candidate edges in the indices of `tree` (whose points are the input
/// in tree order), sorted; `hull` is the convex hull in those indices.
pub fn candidate_edges_in_tree(
    tree: &KdTree,
    hull: &[usize],
    w: Weight,
    mode: CandidateMode,
) -> MwtResult<Vec<Edge>> {
    match (w, mode) {
        (Weight::Euclidean, CandidateMode::Auto) => {
            let mut out = diamond_in_tree(tree, DIAMOND_ANGLE);
            for i in 0..hull.len() {
                out.push(Edge::new(hull[i] as u32, hull[(i + 1) % hull.len()] as u32));
            }
            Ok(sorted_by_rows(tree.len(), out))
        }
        _ => {
            let n = tree.len();
            if n > MAX_ALL_PAIRS_N {
                return Err(MwtError::param(
                    "candidates",
                    format!(
                        "all-pairs candidates (used for the squared weight) are limited to n <= {MAX_ALL_PAIRS_N}, got n = {n}"
                    ),
                ));
            }
            Ok(all_pairs_of(&tree.pts))
        }
    }
}

/// `edges` (each `Edge::new`-normalised, indices below `n`) sorted and
/// without duplicates: a counting sort by the first index, then each row
/// (short: ~12 edges per point) sorted by the second, in parallel over
/// bands of rows. The same list as a full sort and dedup, in linear time,
/// and its writes go to rows near each other (a point's edges go to points
/// near it in the tree order).
pub fn sorted_by_rows(n: usize, edges: Vec<Edge>) -> Vec<Edge> {
    let mut start = vec![0u32; n + 1];
    for e in &edges {
        start[e.0 as usize + 1] += 1;
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut second = vec![0u32; edges.len()];
    let mut fill = start.clone();
    for e in &edges {
        let a = e.0 as usize;
        second[fill[a] as usize] = e.1;
        fill[a] += 1;
    }
    drop(fill);
    drop(edges);
    // Each row sorted in place, in parallel over bands of rows (a band's
    // rows are contiguous in `second`).
    const BAND: usize = 4096;
    let mut bands = Vec::with_capacity(n.div_ceil(BAND));
    let mut rest = &mut second[..];
    for v0 in (0..n).step_by(BAND) {
        let v1 = (v0 + BAND).min(n);
        let (band, tail) = rest.split_at_mut((start[v1] - start[v0]) as usize);
        bands.push((v0, band));
        rest = tail;
    }
    bands.into_par_iter().for_each(|(v0, band)| {
        let base = start[v0] as usize;
        for v in v0..(v0 + BAND).min(n) {
            band[start[v] as usize - base..start[v + 1] as usize - base].sort_unstable();
        }
    });
    // Written at their final place, duplicates (from the hull edges) once.
    let mut out = Vec::with_capacity(second.len());
    for v in 0..n {
        let row = &second[start[v] as usize..start[v + 1] as usize];
        for (k, &b) in row.iter().enumerate() {
            if k == 0 || row[k - 1] != b {
                out.push(Edge(v as u32, b));
            }
        }
    }
    out
}

/// All pairs whose open segment contains no input point.
pub fn all_pairs(ps: &PointSet) -> Vec<Edge> {
    all_pairs_of(ps.points())
}

/// All pairs of `pts` whose open segment contains no point of `pts`.
pub fn all_pairs_of(pts: &[Point]) -> Vec<Edge> {
    let n = pts.len();
    let grid = RangeGrid::new(pts, 2.0);
    let mut out = Vec::with_capacity(n * (n - 1) / 2);
    for i in 0..n {
        for j in i + 1..n {
            let (p, q) = (pts[i], pts[j]);
            let mut through = false;
            grid.for_each_in_box(
                p.x.min(q.x),
                p.y.min(q.y),
                p.x.max(q.x),
                p.y.max(q.y),
                |k| {
                    let k = k as usize;
                    if through || k == i || k == j {
                        return;
                    }
                    let r = pts[k];
                    // Float filter; only near-collinear points get the exact test.
                    let cross = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
                    let scale = (q.x - p.x).abs().max((q.y - p.y).abs())
                        * (r.x - p.x).abs().max((r.y - p.y).abs());
                    if cross.abs() <= 1e-12 * scale && point_in_segment_interior(p, q, r) {
                        through = true;
                    }
                },
            );
            if !through {
                out.push(Edge(i as u32, j as u32));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// The row-wise counting sort gives the list a full sort and dedup gives,
    /// with duplicates, empty rows and rows longer than a band's average.
    #[test]
    fn sorted_by_rows_is_sort_and_dedup() {
        let mut rng = Pcg64::seed_from_u64(3);
        for n in [1usize, 2, 50, 9000] {
            let edges: Vec<Edge> = (0..n * 7)
                .filter_map(|_| {
                    let a = rng.random_range(0..n as u32);
                    let b = if rng.random::<f64>() < 0.1 {
                        0
                    } else {
                        rng.random_range(0..n as u32)
                    };
                    (a != b).then(|| Edge::new(a, b))
                })
                .collect();
            let mut want = edges.clone();
            want.sort_unstable();
            want.dedup();
            assert_eq!(sorted_by_rows(n, edges), want, "n = {n}");
        }
    }
}
