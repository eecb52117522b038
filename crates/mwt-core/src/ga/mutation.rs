//! §2.5 Mutation: a legal flip of the diagonal of a convex quadrilateral
//! (two adjacent triangles). m_ij goes 1 -> 0 and m_ks 0 -> 1 together;
//! an illegal flip (non-convex or degenerate quadrilateral) is not done.
//!
//! Per edge (default, Goldberg's per-bit convention): every interior edge of
//! the string at the start of mutation is chosen independently with
//! probability P_dm (geometric skipping: one random number per chosen edge),
//! and chosen edges are flipped in the order drawn (mesh slot order) if
//! legal at that moment (a flip removes only its own diagonal, so every chosen edge
//! still exists when its turn comes; new diagonals are not candidates).
//! Per string: with probability P_dm one uniformly chosen interior edge is
//! flipped if legal.

use super::encoding::{Individual, PairIndex};
use super::fitness::Lengths;
use super::params::MutationMode;
use crate::geometry::points::{Edge, Point};
use crate::triangulation::mesh::HalfEdge;
use rand::Rng;
use rand_pcg::Pcg64;

/// Flip `h` in `ind` if legal, keeping the bits and the exact weight
/// `ind.fixed` in step (call [`Individual::refresh_weight`] afterwards). Returns the removed
/// and added edges.
#[inline]
pub fn try_flip(
    ind: &mut Individual,
    pts: &[Point],
    pairs: &PairIndex,
    lengths: &Lengths,
    h: HalfEdge,
) -> Option<(Edge, Edge)> {
    let (a, b, c, d) = ind.mesh.try_flip(pts, h)?;
    let (old, new) = (Edge::new(a, b), Edge::new(c, d));
    let (ko, kn) = (pairs.index(old), pairs.index(new));
    ind.bits.clear(ko);
    ind.bits.set(kn);
    // Exact; `ind.weight` (f64) is refreshed by the caller after mutation.
    ind.fixed += lengths.fixed_of(kn) - lengths.fixed_of(ko);
    Some((old, new))
}

/// Failures before the first success of Bernoulli(p) trials, with
/// `ln_q = ln(1 - p)` (inverse transform; saturates for p -> 0, 0 for p = 1).
#[inline]
fn geometric(rng: &mut Pcg64, ln_q: f64) -> usize {
    let u = 1.0 - rng.random::<f64>(); // (0, 1]
                                       // `as` saturates (p -> 0 gives a huge skip); p = 1 gives ln_q = -inf -> 0.
    (u.ln() / ln_q) as usize
}

/// Mutate `ind` with probability `p` (P_dm). Returns the number of flips
/// performed. `chosen` is scratch.
#[allow(clippy::too_many_arguments)]
pub fn mutate(
    ind: &mut Individual,
    p: f64,
    mode: MutationMode,
    pts: &[Point],
    pairs: &PairIndex,
    lengths: &Lengths,
    chosen: &mut Vec<(HalfEdge, Edge)>,
    rng: &mut Pcg64,
) -> usize {
    if p <= 0.0 {
        return 0;
    }
    match mode {
        MutationMode::PerEdge => {
            // Draw the chosen interior edges first (slot order, one slot
            // per edge: the lower of the two), then flip. Geometric
            // skipping: `left` counts the edges still to pass before the
            // next chosen one, so the scan is branch-free except at the
            // chosen edges, and one random number is drawn per chosen edge.
            chosen.clear();
            let ln_q = (-p.min(1.0)).ln_1p();
            let mut left = geometric(rng, ln_q).saturating_add(1);
            let twins = ind.mesh.twin_slots();
            for (h, &t) in twins.iter().enumerate() {
                // Interior (t != MAX) and h < t, in one unsigned compare.
                let is_edge = t.wrapping_add(1) > (h as u32).wrapping_add(1);
                left -= usize::from(is_edge);
                if left == 0 {
                    let he = HalfEdge(h as u32);
                    chosen.push((he, ind.mesh.edge(he)));
                    left = geometric(rng, ln_q).saturating_add(1);
                }
            }
            let mut flips = 0;
            for &(h, e) in chosen.iter() {
                // An earlier flip may have moved the edge to another slot.
                let h = if ind.mesh.edge(h) == e {
                    h
                } else {
                    ind.mesh
                        .find_edge(e.0, e.1)
                        .expect("a flip removes only its own diagonal")
                };
                if try_flip(ind, pts, pairs, lengths, h).is_some() {
                    flips += 1;
                }
            }
            ind.refresh_weight(lengths);
            flips
        }
        MutationMode::PerString => {
            if !rng.random_bool(p.min(1.0)) {
                return 0;
            }
            let nh = ind.mesh.num_half_edges() as u32;
            // Uniform over interior half-edges = uniform over interior edges.
            for _ in 0..64 {
                let h = HalfEdge(rng.random_range(0..nh));
                if !ind.mesh.is_hull(h) {
                    let flipped = try_flip(ind, pts, pairs, lengths, h).is_some();
                    ind.refresh_weight(lengths);
                    return usize::from(flipped);
                }
            }
            0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ga::GaInstance;
    use crate::geometry::points::PointSet;
    use rand::SeedableRng;

    #[test]
    fn each_interior_edge_is_chosen_with_probability_p() {
        let mut rng = Pcg64::seed_from_u64(1);
        let pts: Vec<Point> = (0..40)
            .map(|_| Point::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)))
            .collect();
        let ps = PointSet::new(pts).unwrap();
        let prob = GaInstance::new(&ps, crate::geometry::weight::Weight::Euclidean);
        let mut ind = prob.individual(super::super::init::random_insertion(ps.points(), &mut rng));
        // p = 0 flips nothing; p = 1 chooses every interior edge once.
        let mut chosen = Vec::new();
        assert_eq!(
            mutate(
                &mut ind,
                0.0,
                MutationMode::PerEdge,
                ps.points(),
                &prob.pairs,
                &prob.lengths,
                &mut chosen,
                &mut rng
            ),
            0
        );
        mutate(
            &mut ind,
            1.0,
            MutationMode::PerEdge,
            ps.points(),
            &prob.pairs,
            &prob.lengths,
            &mut chosen,
            &mut rng,
        );
        let interior = ind
            .mesh
            .edge_half_edges()
            .filter(|&h| !ind.mesh.is_hull(h))
            .count();
        assert_eq!(chosen.len(), interior);
        // p = 0.2: the number chosen averages 0.2 x interior edges.
        let trials = 2000;
        let mut total = 0;
        for _ in 0..trials {
            mutate(
                &mut ind,
                0.2,
                MutationMode::PerEdge,
                ps.points(),
                &prob.pairs,
                &prob.lengths,
                &mut chosen,
                &mut rng,
            );
            total += chosen.len();
        }
        let mean = total as f64 / trials as f64;
        let expect = 0.2 * interior as f64;
        assert!((mean - expect).abs() < 0.05 * expect, "{mean} vs {expect}");
        check(&ind, &prob, &ps);
    }

    fn check(ind: &Individual, prob: &GaInstance, ps: &PointSet) {
        ind.mesh.sanity_check(ps).unwrap();
        assert!(ind.is_consistent(&prob.pairs));
        assert_eq!(ind.fixed, prob.lengths.fixed_weight(&ind.bits));
    }
}
