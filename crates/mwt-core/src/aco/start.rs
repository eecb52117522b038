//! The start edges S_0 every ant begins from (Algorithm 2: "S_k <- edges of
//! RNG"), as a switch:
//!
//! - [`Start::Rng`]: the Relative Neighbourhood Graph, the paper's choice
//!   ([`super::rng_graph`]). The paper calls it the 2-skeleton; it is not a
//!   subgraph of every MWT (an RNG edge can be in no MWT, so an ant can then
//!   never build the optimum).
//! - [`Start::Skeleton`]: the LMT-skeleton the exact solver computes under
//!   the run's weight (Dickerson, Keil & Montague 1997): every edge is in
//!   every MWT, so no optimum is excluded.
//! - [`Start::BetaSkeleton`]: the circle-based beta-skeleton with beta =
//!   [`CHENG_XU_BETA`] > 1.1768, a subgraph of every Euclidean MWT (Cheng &
//!   Xu 1996, the bound the paper cites; Keil 1994 proved it for beta >= sqrt 2).
//! - [`Start::Empty`]: no start edge; the ants choose every edge.

use crate::error::MwtResult;
use crate::exact::{solve_exact, ExactOptions};
use crate::geometry::points::{Edge, Point, PointSet};
use crate::geometry::weight::Weight;
use crate::triangulation::delaunay::delaunay;
use crate::triangulation::mesh::{HalfEdge, Mesh};

/// The beta of [`Start::BetaSkeleton`]: just above Cheng and Xu's bound 1.1768.
pub const CHENG_XU_BETA: f64 = 1.1769;

/// Which start edges S_0 the ants begin from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    Rng,
    /// The LMT-skeleton under this weight.
    Skeleton(Weight),
    /// The circle-based beta-skeleton, beta = [`CHENG_XU_BETA`] (Euclidean MWT).
    BetaSkeleton,
    Empty,
}

impl Start {
    /// The declared name (`rng`, `skeleton`, `beta_skeleton`, `none`) under
    /// the run's weight (which only `skeleton` depends on).
    pub fn named(name: &str, weight: Weight) -> MwtResult<Self> {
        match name {
            "rng" => Ok(Start::Rng),
            "skeleton" => Ok(Start::Skeleton(weight)),
            "beta_skeleton" => Ok(Start::BetaSkeleton),
            "none" => Ok(Start::Empty),
            _ => Err(crate::error::MwtError::param(
                "start",
                format!("unknown value '{name}'; choose one of rng, skeleton, beta_skeleton, none"),
            )),
        }
    }

    /// Whether runs under `w` may use these start edges.
    pub fn fits(self, w: Weight) -> bool {
        match self {
            Start::Skeleton(sw) => sw == w,
            Start::BetaSkeleton => w == Weight::Euclidean,
            Start::Rng | Start::Empty => true,
        }
    }

    /// The start edges of `ps`, sorted.
    pub fn edges(self, ps: &PointSet) -> MwtResult<Vec<Edge>> {
        let mut edges = match self {
            Start::Rng => super::rng_graph::relative_neighbourhood_graph(ps)?,
            Start::Skeleton(w) => solve_exact(ps, w, &ExactOptions::default())?.skeleton,
            Start::BetaSkeleton => beta_skeleton(ps, CHENG_XU_BETA)?,
            Start::Empty => Vec::new(),
        };
        edges.sort_unstable();
        Ok(edges)
    }
}

/// Does `r` see the segment pq under an angle above asin(1 / beta), or
/// within a relative 1e-9 of it (so rounding can only drop an edge too
/// many, never keep one)? Then r lies in (or on) one of the two disks of
/// diameter beta |pq| through p and q.
fn sees_wider(p: Point, q: Point, r: Point, beta: f64) -> bool {
    let (ux, uy, vx, vy) = (p.x - r.x, p.y - r.y, q.x - r.x, q.y - r.y);
    let dot = ux * vx + uy * vy;
    let norms = (ux * ux + uy * uy).sqrt() * (vx * vx + vy * vy).sqrt();
    let cos_bound = (1.0 - 1.0 / (beta * beta)).sqrt();
    dot < (cos_bound + 1e-9) * norms
}

/// The circle-based beta-skeleton (beta > 1, Kirkpatrick & Radke): edge pq
/// iff neither open disk of diameter beta |pq| through p and q holds a
/// point, i.e. no point sees pq under an angle above asin(1 / beta). Its
/// edges are Delaunay edges (the disks hold pq's diametral disk), and the
/// apex of the Delaunay triangle on each side of pq is the point of that
/// side seeing pq widest among those the disks could hold (the triangle's
/// circumcircle is empty), so only the two apexes are tested. Sorted.
pub fn beta_skeleton(ps: &PointSet, beta: f64) -> MwtResult<Vec<Edge>> {
    assert!(beta > 1.0, "the circle-based beta-skeleton needs beta > 1");
    let pts = ps.points();
    let mesh = Mesh::from_edges(ps, &delaunay(ps)?)?;
    let mut blocked = std::collections::HashSet::new();
    for h in 0..mesh.num_half_edges() as u32 {
        let h = HalfEdge(h);
        let (a, b, apex) = (mesh.origin(h), mesh.dest(h), mesh.origin(h.prev()));
        if sees_wider(pts[a as usize], pts[b as usize], pts[apex as usize], beta) {
            blocked.insert(Edge::new(a, b));
        }
    }
    let mut out: Vec<Edge> = mesh
        .edge_half_edges()
        .map(|h| mesh.edge(h))
        .filter(|e| !blocked.contains(e))
        .collect();
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::uniform;

    /// By the definition, every pair against every other point: O(n^3).
    fn beta_skeleton_brute_force(ps: &PointSet, beta: f64) -> Vec<Edge> {
        let pts = ps.points();
        let n = pts.len();
        let mut out = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                if (0..n).all(|r| r == a || r == b || !sees_wider(pts[a], pts[b], pts[r], beta)) {
                    out.push(Edge::new(a as u32, b as u32));
                }
            }
        }
        out
    }

    #[test]
    fn apex_test_equals_the_definition() {
        for seed in 0..20 {
            let ps = uniform(40, seed);
            for beta in [1.0001, CHENG_XU_BETA, 1.5, 2.0] {
                assert_eq!(
                    beta_skeleton(&ps, beta).unwrap(),
                    beta_skeleton_brute_force(&ps, beta),
                    "seed {seed}, beta {beta}"
                );
            }
        }
    }

    #[test]
    fn the_skeletons_are_nested_and_in_the_mwt() {
        for seed in 0..10 {
            let ps = uniform(30, 100 + seed);
            let opt = solve_exact(&ps, Weight::Euclidean, &ExactOptions::default()).unwrap();
            let beta = Start::BetaSkeleton.edges(&ps).unwrap();
            let lmt = Start::Skeleton(Weight::Euclidean).edges(&ps).unwrap();
            assert!(beta.iter().all(|e| opt.edges.binary_search(e).is_ok()));
            assert!(lmt.iter().all(|e| opt.edges.binary_search(e).is_ok()));
            // A larger beta, a smaller skeleton.
            let wide = beta_skeleton(&ps, 2.0).unwrap();
            assert!(wide.iter().all(|e| beta.binary_search(e).is_ok()));
        }
    }
}
