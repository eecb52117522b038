//! Parameters of ACO-MWT (Dorzán et al., §III "Initialize" and §V) and their
//! validation. Defaults: the paper's alpha = 1, C = 1000, K = 50, and its best
//! setting of Table V (beta = 5, elitist update, criterion 1); rho = 0.25 is
//! the middle of the paper's best range 0.10-0.50.

use crate::error::{MwtError, MwtResult};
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

impl Criterion {
    pub fn from_number(c: i64) -> MwtResult<Self> {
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

impl Heuristic {
    pub fn parse(s: &str) -> MwtResult<Self> {
        match s {
            "inverse_distance" => Ok(Heuristic::InverseDistance),
            "inverse_weight" => Ok(Heuristic::InverseWeight),
            _ => Err(MwtError::param(
                "heuristic",
                format!("unknown heuristic '{s}'; choose 'inverse_distance' or 'inverse_weight'"),
            )),
        }
    }
}

/// Which ants the daemon action improves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocalSearchScope {
    EveryAnt,
    IterationBest,
}

impl LocalSearchScope {
    pub fn parse(s: &str) -> MwtResult<Self> {
        match s {
            "every_ant" => Ok(LocalSearchScope::EveryAnt),
            "iteration_best" => Ok(LocalSearchScope::IterationBest),
            _ => Err(MwtError::param(
                "local_search_scope",
                format!("unknown scope '{s}'; choose 'every_ant' or 'iteration_best'"),
            )),
        }
    }
}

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

impl CandidateSet {
    pub fn parse(s: &str) -> MwtResult<Self> {
        match s {
            "all" => Ok(CandidateSet::All),
            "local" => Ok(CandidateSet::Local),
            "diamond" => Ok(CandidateSet::Diamond),
            _ => Err(MwtError::param(
                "candidates",
                format!("unknown candidate set '{s}'; choose 'all', 'local' or 'diamond'"),
            )),
        }
    }
}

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

impl Default for AcoParams {
    fn default() -> Self {
        AcoParams {
            alpha: 1.0,
            beta: 5.0,
            rho: 0.25,
            elitist: true,
            elitist_weight: 1.0,
            criterion: Criterion::Random,
            ants: 50,
            cycles: 1000,
            tau0: None,
            q: 1.0,
            heuristic: Heuristic::InverseDistance,
            local_search: LocalSearch::None,
            local_search_scope: LocalSearchScope::IterationBest,
            time_limit: None,
            target_weight: None,
            stagnation: None,
            progress_every: 10,
        }
    }
}

fn finite_nonneg(name: &str, v: f64) -> MwtResult<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(MwtError::param(
            name,
            format!("must be a finite number >= 0, got {v}"),
        ))
    }
}

impl AcoParams {
    /// Check every range; the error names the parameter and its allowed range.
    pub fn validate(&self) -> MwtResult<()> {
        finite_nonneg("alpha", self.alpha)?;
        finite_nonneg("beta", self.beta)?;
        if !(self.rho > 0.0 && self.rho <= 1.0) {
            return Err(MwtError::param(
                "rho",
                format!("must be in (0, 1], got {}", self.rho),
            ));
        }
        finite_nonneg("elitist_weight", self.elitist_weight)?;
        if self.ants < 1 {
            return Err(MwtError::param(
                "ants",
                format!("must be >= 1, got {}", self.ants),
            ));
        }
        if self.cycles < 1 {
            return Err(MwtError::param(
                "cycles",
                format!("must be >= 1, got {}", self.cycles),
            ));
        }
        if let Some(t) = self.tau0 {
            if !(t.is_finite() && t > 0.0) {
                return Err(MwtError::param(
                    "tau0",
                    format!("must be a finite number > 0, got {t}"),
                ));
            }
        }
        if !(self.q.is_finite() && self.q > 0.0) {
            return Err(MwtError::param(
                "q",
                format!("must be a finite number > 0, got {}", self.q),
            ));
        }
        MwtError::check_optional_stops(self.time_limit, self.target_weight)?;
        if self.stagnation == Some(0) {
            return Err(MwtError::param("stagnation", "must be >= 1 cycle, got 0"));
        }
        if self.progress_every < 1 {
            return Err(MwtError::param("progress_every", "must be >= 1, got 0"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err_name(p: AcoParams) -> String {
        match p.validate() {
            Err(MwtError::Parameter { name, .. }) => name,
            other => panic!("expected a parameter error, got {other:?}"),
        }
    }

    #[test]
    fn defaults_are_valid_and_bad_values_named() {
        assert!(AcoParams::default().validate().is_ok());
        let d = AcoParams::default;
        assert_eq!(err_name(AcoParams { rho: 0.0, ..d() }), "rho");
        assert_eq!(err_name(AcoParams { rho: 1.5, ..d() }), "rho");
        assert!(AcoParams { rho: 1.0, ..d() }.validate().is_ok());
        assert_eq!(err_name(AcoParams { ants: 0, ..d() }), "ants");
        assert_eq!(err_name(AcoParams { cycles: 0, ..d() }), "cycles");
        assert_eq!(err_name(AcoParams { alpha: -1.0, ..d() }), "alpha");
        assert_eq!(
            err_name(AcoParams {
                beta: f64::NAN,
                ..d()
            }),
            "beta"
        );
        assert_eq!(
            err_name(AcoParams {
                tau0: Some(0.0),
                ..d()
            }),
            "tau0"
        );
        assert_eq!(
            err_name(AcoParams {
                stagnation: Some(0),
                ..d()
            }),
            "stagnation"
        );
        assert!(Criterion::from_number(4).is_err());
        assert!(Heuristic::parse("x").is_err());
        assert!(LocalSearch::parse("2opt").is_err());
        assert!(CandidateSet::parse("some").is_err());
    }
}
