//! Parameters of the flip searches. They are declared, with their defaults
//! and ranges, in `mwt/solvers/sa.py` and `mwt/solvers/hc.py` (under the
//! same names); the Python boundary checks them and passes them down as
//! these plain structs. `Default` is generated from those declarations
//! (`annealing_defaults.rs`, `hill_climbing_defaults.rs`).

use super::start::Start;
use crate::error::{MwtError, MwtResult};
use crate::protocol::Budget;

/// The pivot rule of hill climbing: which improving flip to make.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    First,
    Best,
    Random,
}

choices!(Variant, "variant", {
    "first" => Variant::First,
    "best" => Variant::Best,
    "random" => Variant::Random,
});

/// Parameters of simulated annealing.
#[derive(Debug, Clone, PartialEq)]
pub struct AnnealingParams {
    pub start: Start,
    /// Initial temperature T_0 >= 0, in the run's weight unit. None: from `p0`.
    pub t0: Option<f64>,
    /// Initial acceptance probability of the mean uphill move, in (0, 1):
    /// T_0 = -mean(delta > 0) / ln(p0) over
    /// [`T0_SAMPLES`](super::annealing::T0_SAMPLES) random legal uphill
    /// flips of the start (Kirkpatrick's acceptance-ratio rule). Used when
    /// `t0` is None.
    pub p0: f64,
    /// Cooling factor alpha in (0, 1): T_{k+1} = alpha T_k.
    pub alpha: f64,
    /// Moves per temperature, as a multiple of the number of interior edges (> 0).
    pub sweeps: f64,
    /// The schedule ends before the first temperature below
    /// `t_final_ratio * T_0`, in (0, 1).
    pub t_final_ratio: f64,
    /// Optional stop: this many temperature steps (>= 1) without a new best.
    pub stagnation: Option<usize>,
    /// Stop after this many flip evaluations (>= 1).
    pub max_evaluations: Option<u64>,
    /// Wall-clock budget in seconds (breaks reproducibility).
    pub time_limit: Option<f64>,
    /// Stop as soon as the best weight is <= this.
    pub target_weight: Option<f64>,
    /// Progress report period in temperature steps (>= 1).
    pub progress_every: usize,
}

impl AnnealingParams {
    /// The stop rules and the progress period of a run whose schedule has
    /// `steps` temperature steps.
    pub fn budget(&self, steps: usize) -> Budget {
        Budget {
            iterations: Some(steps),
            evaluations: self.max_evaluations,
            time_limit: self.time_limit,
            target_weight: self.target_weight,
            stagnation: self.stagnation,
            progress_every: self.progress_every,
        }
    }

    /// SA's own ranges (the budget's are the protocol's, `Budget::debug_check`).
    pub fn validate(&self) -> MwtResult<()> {
        if let Some(t) = self.t0 {
            if !(t.is_finite() && t >= 0.0) {
                return Err(MwtError::param(
                    "t0",
                    format!("must be a finite number >= 0, got {t}"),
                ));
            }
        }
        let open_unit = |name: &str, v: f64| {
            if v > 0.0 && v < 1.0 {
                Ok(())
            } else {
                Err(MwtError::param(name, format!("must be in (0, 1), got {v}")))
            }
        };
        open_unit("p0", self.p0)?;
        open_unit("alpha", self.alpha)?;
        open_unit("t_final_ratio", self.t_final_ratio)?;
        if !(self.sweeps.is_finite() && self.sweeps > 0.0) {
            return Err(MwtError::param(
                "sweeps",
                format!("must be a finite number > 0, got {}", self.sweeps),
            ));
        }
        if self.stagnation == Some(0) {
            return Err(MwtError::param(
                "stagnation",
                "must be >= 1 temperature step, got 0",
            ));
        }
        Ok(())
    }
}

/// Parameters of hill climbing.
#[derive(Debug, Clone, PartialEq)]
pub struct HillClimbingParams {
    pub start: Start,
    pub variant: Variant,
    /// Stop after this many flip evaluations (>= 1).
    pub max_evaluations: Option<u64>,
    /// Wall-clock budget in seconds (breaks reproducibility).
    pub time_limit: Option<f64>,
    /// Stop as soon as the best weight is <= this.
    pub target_weight: Option<f64>,
    /// Progress report period in iterations (>= 1).
    pub progress_every: usize,
}

impl HillClimbingParams {
    /// The stop rules and the progress period of a run: no iteration
    /// budget (the run ends at a local optimum) and no stagnation (every
    /// iteration but the last improves).
    pub fn budget(&self) -> Budget {
        Budget {
            iterations: None,
            evaluations: self.max_evaluations,
            time_limit: self.time_limit,
            target_weight: self.target_weight,
            stagnation: None,
            progress_every: self.progress_every,
        }
    }
}
