//! Parameters of ACO-MWT (Dorzán et al., §III "Initialize" and §V). They are
//! declared, with their defaults and ranges, in `mwt/solvers/aco.py`; the
//! Python boundary checks them and passes them down as this plain struct.
//! `Default` is generated from that declaration (`defaults.rs`).

use crate::error::{MwtError, MwtResult};
use crate::protocol::Budget;
use crate::triangulation::flips::LocalSearch;

/// SelectPoint's rule when the current point has no feasible point (§IV).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// 1: a point chosen uniformly among those with a feasible point.
    Random = 1,
    /// 2: the point with the most feasible points (ties: lowest index).
    MostFeasible = 2,
    /// 3: the point with the fewest (but at least one) feasible points (ties: lowest index).
    FewestFeasible = 3,
}

impl TryFrom<i64> for Criterion {
    type Error = MwtError;
    fn try_from(c: i64) -> MwtResult<Self> {
        match c {
            1 => Ok(Criterion::Random),
            2 => Ok(Criterion::MostFeasible),
            3 => Ok(Criterion::FewestFeasible),
            _ => Err(MwtError::param(
                "criterion",
                format!("must be 1 (random), 2 (most feasible) or 3 (fewest feasible), got {c}"),
            )),
        }
    }
}

/// The heuristic eta_ij of equation 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Heuristic {
    /// eta = 1/d_ij, d the Euclidean length (the paper).
    InverseDistance,
    /// eta = 1/w_ij, w the problem's edge weight (1/d^2 for `squared`).
    InverseWeight,
}

choices!(Heuristic, "heuristic", {
    "inverse_distance" => Heuristic::InverseDistance,
    "inverse_weight" => Heuristic::InverseWeight,
});

/// Which ants the daemon action improves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocalSearchScope {
    EveryAnt,
    IterationBest,
}

choices!(LocalSearchScope, "local_search_scope", {
    "every_ant" => LocalSearchScope::EveryAnt,
    "iteration_best" => LocalSearchScope::IterationBest,
});

/// Candidate edges the ants choose from (see `candidates.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CandidateSet {
    /// Every pair of points, with the exact all-pairs crossing table.
    All,
    /// Delaunay edges plus each point's k nearest neighbours; sparse conflict
    /// lists; a constrained-Delaunay completion when an ant gets stuck.
    Local,
    /// The diamond-test survivors (Euclidean MWT filter) plus Delaunay
    /// edges; sparse, with the same completion.
    Diamond,
}

choices!(CandidateSet, "candidates", {
    "all" => CandidateSet::All,
    "local" => CandidateSet::Local,
    "diamond" => CandidateSet::Diamond,
});

/// All run parameters but the instance, the weight and the seed.
#[derive(Debug, Clone, PartialEq)]
pub struct AcoParams {
    /// Exponent of the pheromone in equation 1 (>= 0).
    pub alpha: f64,
    /// Exponent of the heuristic in equation 1 (>= 0).
    pub beta: f64,
    /// Evaporation rate rho of equation 2, in (0, 1].
    pub rho: f64,
    /// Elitist update: the best-so-far solution deposits an extra e*Q/L_best.
    pub elitist: bool,
    /// e, the weight of the elitist deposit (>= 0).
    pub elitist_weight: f64,
    pub criterion: Criterion,
    /// K >= 1.
    pub ants: usize,
    /// C >= 1.
    pub cycles: usize,
    /// Initial trail; `None`: K*Q / W(Delaunay).
    pub tau0: Option<f64>,
    /// Deposit constant Q > 0.
    pub q: f64,
    pub heuristic: Heuristic,
    pub local_search: LocalSearch,
    pub local_search_scope: LocalSearchScope,
    /// Optional stop: wall-clock budget in seconds (> 0). Breaks determinism.
    pub time_limit: Option<f64>,
    /// Optional stop: best-so-far weight <= target.
    pub target_weight: Option<f64>,
    /// Optional stop: this many cycles without improving the best (>= 1).
    pub stagnation: Option<usize>,
    /// Progress callback period in cycles (>= 1).
    pub progress_every: usize,
}

impl AcoParams {
    /// The stop rules and the progress period of a run.
    pub fn budget(&self) -> Budget {
        Budget {
            iterations: Some(self.cycles),
            evaluations: None,
            time_limit: self.time_limit,
            target_weight: self.target_weight,
            stagnation: self.stagnation,
            progress_every: self.progress_every,
        }
    }

    /// The ranges of mwt/solvers/aco.py's declaration, asserted in debug
    /// builds (the Python boundary checks them, with the error a user reads).
    pub fn debug_check(&self) {
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        debug_assert!(nonneg(self.alpha) && nonneg(self.beta) && nonneg(self.elitist_weight));
        debug_assert!(self.rho > 0.0 && self.rho <= 1.0, "rho in (0, 1]");
        debug_assert!(self.ants >= 1, "ants >= 1");
        debug_assert!(
            self.tau0.is_none_or(|t| t.is_finite() && t > 0.0),
            "tau0 > 0"
        );
        debug_assert!(self.q.is_finite() && self.q > 0.0, "q > 0");
        self.budget().debug_check();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_names_are_named() {
        assert!(Criterion::try_from(4).is_err());
        assert!("x".parse::<Heuristic>().is_err());
        assert!("2opt".parse::<LocalSearch>().is_err());
        assert!("some".parse::<CandidateSet>().is_err());
        assert_eq!(
            "local".parse::<CandidateSet>().unwrap(),
            CandidateSet::Local
        );
        AcoParams::default().debug_check();
    }
}
