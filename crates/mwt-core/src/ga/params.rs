//! Parameters of GMWT (§2, §5). They are declared, with their defaults and
//! ranges, in `mwt/solvers/ga.py` (under the same names: `C`, `C1`, `C2`,
//! `Pc`, `Pm` are `c`, `c1`, `c2`, `pc`, `pm` here); the Python boundary
//! checks them and passes them down as this plain struct. `Default` is
//! generated from that declaration (`defaults.rs`).

use crate::protocol::Budget;
use crate::triangulation::flips::LocalSearch;

/// How the initial PopuSize triangulations are made (the paper is silent).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Init {
    /// Insert the points in random order into a growing triangulation
    /// (split the triangle or edge hit; connect outside points to the
    /// visible hull edges), no Delaunay legalisation.
    RandomInsertion,
    /// The Delaunay triangulation scrambled by random legal flips.
    DelaunayFlips,
    /// The greedy triangulation scrambled by random legal flips.
    GreedyNoise,
}

/// How the two parents of a crossover are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Selection {
    /// Algorithm 2: two distinct strings uniformly at random.
    Random,
    /// Fitness-proportional on the raw fitness of §2.2.
    Roulette,
    /// Roulette on Goldberg's linearly scaled fitness (§3).
    LinearScaling,
    /// Probability proportional to rank (best = popsize) (§3).
    Rank,
    /// Best of `tournament_size` uniform picks.
    Tournament,
}

/// How P_dm is applied (§2.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MutationMode {
    /// Every interior edge is flipped with probability P_dm (Goldberg's per-bit).
    PerEdge,
    /// With probability P_dm, one random interior edge is flipped.
    PerString,
}

choices!(Init, "init", {
    "random_insertion" => Init::RandomInsertion,
    "delaunay_flips" => Init::DelaunayFlips,
    "greedy_noise" => Init::GreedyNoise,
});
choices!(Selection, "selection", {
    "random" => Selection::Random,
    "roulette" => Selection::Roulette,
    "linear_scaling" => Selection::LinearScaling,
    "rank" => Selection::Rank,
    "tournament" => Selection::Tournament,
});
choices!(MutationMode, "mutation", {
    "per_edge" => MutationMode::PerEdge,
    "per_string" => MutationMode::PerString,
});

/// All GMWT parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GaParams {
    /// PopuSize (>= 2).
    pub popsize: usize,
    /// Maximal number of generations (>= 1).
    pub generations: usize,
    /// The adaptive constant C (§5.2): C1 and C2 where they are not given.
    pub c: f64,
    /// C1 of the crossover probability P_dc (§2.4.1); `None`: C.
    pub c1: Option<f64>,
    /// C2 of the mutation probability P_dm (§2.5); `None`: C.
    pub c2: Option<f64>,
    /// Initial crossover probability P_c.
    pub pc: f64,
    /// Initial mutation probability P_m.
    pub pm: f64,
    /// Stop when (f_max - f_min) <= eps * |f_max| (§2.6.2); `None` disables.
    pub eps: Option<f64>,
    pub init: Init,
    /// Random legal flips per individual for `delaunay_flips` and
    /// `greedy_noise`; `None` = 2 x the number of edges.
    pub init_flips: Option<usize>,
    pub selection: Selection,
    /// Tournament size (>= 1) for `Selection::Tournament`.
    pub tournament_size: usize,
    pub mutation: MutationMode,
    pub local_search: LocalSearch,
    /// Wall-clock budget in seconds (breaks bitwise reproducibility).
    pub time_limit: Option<f64>,
    /// Stop as soon as the best weight is <= this.
    pub target_weight: Option<f64>,
    /// Progress report period in generations (>= 1).
    pub progress_every: usize,
}

impl GaParams {
    /// C1 of P_dc (§2.4.1): `c1`, or C.
    #[inline]
    pub fn crossover_constant(&self) -> f64 {
        self.c1.unwrap_or(self.c)
    }

    /// C2 of P_dm (§2.5): `c2`, or C.
    #[inline]
    pub fn mutation_constant(&self) -> f64 {
        self.c2.unwrap_or(self.c)
    }

    /// The stop rules and the progress period of a run (the convergence
    /// test of §2.6.2, `eps`, is the GA's own).
    pub fn budget(&self) -> Budget {
        Budget {
            iterations: Some(self.generations),
            evaluations: None,
            time_limit: self.time_limit,
            target_weight: self.target_weight,
            stagnation: None,
            progress_every: self.progress_every,
        }
    }

    /// The ranges of mwt/solvers/ga.py's declaration, asserted in debug
    /// builds (the Python boundary checks them, with the error a user reads).
    pub fn debug_check(&self) {
        let unit = |v: f64| (0.0..=1.0).contains(&v);
        debug_assert!(self.popsize >= 2, "popsize >= 2");
        debug_assert!(unit(self.c) && unit(self.pc) && unit(self.pm));
        debug_assert!(unit(self.crossover_constant()) && unit(self.mutation_constant()));
        debug_assert!(
            self.eps.is_none_or(|e| e >= 0.0 && e.is_finite()),
            "eps >= 0"
        );
        debug_assert!((1..=self.popsize).contains(&self.tournament_size));
        self.budget().debug_check();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn names_parse() {
        assert!("random".parse::<Init>().is_err());
        assert_eq!("rank".parse::<Selection>().unwrap(), Selection::Rank);
        GaParams::default().debug_check();
    }
}
