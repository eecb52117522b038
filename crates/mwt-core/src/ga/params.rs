//! Parameters of GMWT (§2, §5) with validation. Ranges the paper uses:
//! popsize 30-60, C 0.1-0.5 (0.4 best), Pc 0.5-0.6, Pm 0.001-0.1 (§5).

use crate::error::{MwtError, MwtResult};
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
        }
    }
}

fn in_unit(name: &str, v: f64) -> MwtResult<()> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(MwtError::param(name, format!("must be in [0, 1], got {v}")))
    }
}

impl GaParams {
    /// Check every range; the error names the parameter and its range.
    pub fn validate(&self) -> MwtResult<()> {
        if self.popsize < 2 {
            return Err(MwtError::param(
                "popsize",
                format!("must be >= 2, got {}", self.popsize),
            ));
        }
        if self.generations < 1 {
            return Err(MwtError::param("generations", "must be >= 1, got 0"));
        }
        in_unit("C1", self.c1)?;
        in_unit("C2", self.c2)?;
        in_unit("Pc", self.pc)?;
        in_unit("Pm", self.pm)?;
        if let Some(e) = self.eps {
            if !(e >= 0.0 && e.is_finite()) {
                return Err(MwtError::param(
                    "eps",
                    format!("must be >= 0 and finite, got {e}"),
                ));
            }
        }
        if self.tournament_size < 1 || self.tournament_size > self.popsize {
            return Err(MwtError::param(
                "tournament_size",
                format!(
                    "must be in [1, popsize={}], got {}",
                    self.popsize, self.tournament_size
                ),
            ));
        }
        MwtError::check_optional_stops(self.time_limit, self.target_weight)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn bad_params_are_named() {
        let bad = |f: fn(&mut GaParams), name: &str| {
            let mut p = GaParams::default();
            f(&mut p);
            match p.validate() {
                Err(MwtError::Parameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("expected error on {name}, got {other:?}"),
            }
        };
        bad(|p| p.popsize = 1, "popsize");
        bad(|p| p.generations = 0, "generations");
        bad(|p| p.pc = 1.5, "Pc");
        bad(|p| p.pm = -0.1, "Pm");
        bad(|p| p.c1 = f64::NAN, "C1");
        bad(|p| p.eps = Some(-1.0), "eps");
        bad(|p| p.tournament_size = 0, "tournament_size");
        assert!(GaParams::default().validate().is_ok());
        assert!(Init::parse("random").is_err());
        assert_eq!(Selection::parse("rank").unwrap(), Selection::Rank);
    }
}
