//! Candidate edges: a superset of the edges of every minimum weight
//! triangulation.
//!
//! - Euclidean weight: the diamond test (Drysdale, McElfresh & Snoeyink,
//!   base angle pi/4.6), see [`crate::exact::diamond`].
//! - Squared weight: no diamond-type filter is proven, so all pairs, without
//!   the pairs whose segment passes through a third point (no triangulation
//!   contains those). Quadratic in memory, hence the limit
//!   [`MAX_ALL_PAIRS_N`].

use crate::error::{MwtError, MwtResult};
use crate::exact::diamond::diamond_candidates;
use crate::geometry::points::{Edge, PointSet};
use crate::geometry::predicates::point_in_segment_interior;
use crate::geometry::weight::Weight;
use crate::index::range_grid::RangeGrid;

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
    match (w, mode) {
        (Weight::Euclidean, CandidateMode::Auto) => Ok(diamond_candidates(ps)),
        _ => {
            let n = ps.len();
            if n > MAX_ALL_PAIRS_N {
                return Err(MwtError::param(
                    "candidates",
                    format!(
                        "all-pairs candidates (used for the squared weight) are limited to n <= {MAX_ALL_PAIRS_N}, got n = {n}"
                    ),
                ));
            }
            Ok(all_pairs(ps))
        }
    }
}

/// All pairs whose open segment contains no input point.
pub fn all_pairs(ps: &PointSet) -> Vec<Edge> {
    let pts = ps.points();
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
