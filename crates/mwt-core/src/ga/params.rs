//! Parameters of GMWT (§2, §5) with validation. Ranges the paper uses:
//! popsize 30-60, C 0.1-0.5 (0.4 best), Pc 0.5-0.6, Pm 0.001-0.1 (§5).

use crate::error::{MwtError, MwtResult};
use crate::protocol::Budget;
use crate::triangulation::flips::LocalSearch;

/// How the initial PopuSize triangulations are made (the paper is silent).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Init {
    /// Insert the points in random order into a growing triangulation
    /// (split the triangle or edge hit; connect outside points to the
    /// visible hull edges), no Delaunay legalisation.
    #[default]
    RandomInsertion,
    /// The Delaunay triangulation scrambled by random legal flips.
    DelaunayFlips,
    /// The greedy triangulation scrambled by random legal flips.
    GreedyNoise,
}

/// How the two parents of a crossover are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Selection {
    /// Algorithm 2: two distinct strings uniformly at random.
    #[default]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MutationMode {
    /// Every interior edge is flipped with probability P_dm (Goldberg's per-bit).
    #[default]
    PerEdge,
    /// With probability P_dm, one random interior edge is flipped.
    PerString,
}

macro_rules! parse_enum {
    ($ty:ident, $name:literal, { $($s:literal => $v:expr),+ $(,)? }) => {
        impl $ty {
            pub fn parse(s: &str) -> MwtResult<Self> {
                match s {
                    $($s => Ok($v),)+
                    _ => Err(MwtError::param(
                        $name,
                        format!("unknown value '{}'; choose one of {}", s, [$($s),+].join(", ")),
                    )),
                }
            }
        }
    };
}
parse_enum!(Init, "init", {
    "random_insertion" => Init::RandomInsertion,
    "delaunay_flips" => Init::DelaunayFlips,
    "greedy_noise" => Init::GreedyNoise,
});
parse_enum!(Selection, "selection", {
    "random" => Selection::Random,
    "roulette" => Selection::Roulette,
    "linear_scaling" => Selection::LinearScaling,
    "rank" => Selection::Rank,
    "tournament" => Selection::Tournament,
});
parse_enum!(MutationMode, "mutation", {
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
    /// Adaptive constant of crossover, C1 in P_dc (§2.4.1).
    pub c1: f64,
    /// Adaptive constant of mutation, C2 in P_dm (§2.5).
    pub c2: f64,
    /// Initial crossover probability Pc.
    pub pc: f64,
    /// Initial mutation probability Pm.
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

impl Default for GaParams {
    fn default() -> Self {
        GaParams {
            popsize: 50,
            generations: 2000,
            c1: 0.4,
            c2: 0.4,
            pc: 0.55,
            pm: 0.01,
            eps: None,
            init: Init::default(),
            init_flips: None,
            selection: Selection::default(),
            tournament_size: 2,
            mutation: MutationMode::default(),
            local_search: LocalSearch::default(),
            time_limit: None,
            target_weight: None,
            progress_every: 10,
        }
    }
}

impl GaParams {
    /// The stop rules and the progress period of a run (the convergence
    /// test of §2.6.2, `eps`, is the GA's own).
    pub fn budget(&self) -> Budget {
        Budget {
            iterations: self.generations,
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
        debug_assert!(unit(self.c1) && unit(self.c2) && unit(self.pc) && unit(self.pm));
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
        assert!(Init::parse("random").is_err());
        assert_eq!(Selection::parse("rank").unwrap(), Selection::Rank);
        GaParams::default().debug_check();
    }
}
