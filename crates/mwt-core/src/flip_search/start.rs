//! The triangulation a flip search starts from.

use crate::error::{MwtError, MwtResult};
use crate::ga::init::random_insertion;
use crate::geometry::points::PointSet;
use crate::triangulation::delaunay::delaunay;
use crate::triangulation::greedy::greedy;
use crate::triangulation::mesh::Mesh;
use rand_pcg::Pcg64;

/// Largest n for the `random` start: random-order insertion locates each
/// point by a scan of the triangles so far, O(n^2) in all (about 1 s at
/// n = 10,000 on the development machine).
pub const RANDOM_START_MAX_N: usize = 20_000;

/// The start triangulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// The Delaunay triangulation (deterministic).
    Delaunay,
    /// The greedy triangulation, shortest pair first (deterministic).
    Greedy,
    /// A random triangulation: the points inserted in a random order from
    /// the run's RNG, each splitting the triangle (or edge) it falls in or
    /// joined to the hull edges it sees, with no legalisation
    /// ([`crate::ga::init::random_insertion`], the GA's initial strings).
    /// Heavy and varied, but not uniform over triangulations, and not every
    /// triangulation can come out (the last point inserted has degree 3 or
    /// 4, or sees its neighbours as a hull chain).
    Random,
}

choices!(Start, "start", {
    "delaunay" => Start::Delaunay,
    "greedy" => Start::Greedy,
    "random" => Start::Random,
});

impl Start {
    pub fn name(self) -> &'static str {
        match self {
            Start::Delaunay => "delaunay",
            Start::Greedy => "greedy",
            Start::Random => "random",
        }
    }

    /// Refuse what cannot finish in reasonable time, before any work.
    pub fn check_size(self, n: usize) -> MwtResult<()> {
        if self == Start::Random && n > RANDOM_START_MAX_N {
            return Err(MwtError::param(
                "start",
                format!(
                    "start 'random' inserts points in O(n^2) time and is limited to \
                     n <= {RANDOM_START_MAX_N}, got n = {n}; use start 'delaunay' or 'greedy'"
                ),
            ));
        }
        Ok(())
    }

    /// The start triangulation of `ps` (`rng` is used by `Random` only).
    pub fn mesh(self, ps: &PointSet, rng: &mut Pcg64) -> MwtResult<Mesh> {
        self.check_size(ps.len())?;
        match self {
            Start::Delaunay => Mesh::from_edges(ps, &delaunay(ps)?),
            Start::Greedy => Mesh::from_edges(ps, &greedy(ps)),
            Start::Random => Ok(random_insertion(ps.points(), rng)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{lattice, uniform};
    use rand::SeedableRng;

    #[test]
    fn every_start_is_a_triangulation() {
        for ps in [uniform(70, 1), lattice(6)] {
            for s in ["delaunay", "greedy", "random"] {
                let start: Start = s.parse().unwrap();
                assert_eq!(start.name(), s);
                let m = start.mesh(&ps, &mut Pcg64::seed_from_u64(2)).unwrap();
                m.sanity_check(&ps).unwrap();
            }
        }
        assert!("lmt".parse::<Start>().is_err());
        assert!(Start::Random.check_size(RANDOM_START_MAX_N + 1).is_err());
        assert!(Start::Delaunay.check_size(RANDOM_START_MAX_N + 1).is_ok());
    }
}
