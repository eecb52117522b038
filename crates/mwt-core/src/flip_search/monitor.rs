//! What both flip searches share around the moves: the budget and the stop
//! rules, the trace (one point per iteration) and the progress callback.

use super::moves::FlipState;
use crate::error::{MwtError, MwtResult};
use crate::geometry::points::Edge;
use std::time::Instant;

/// Why a run stopped (the names are the trace/info vocabulary of the
/// Python facade, docs/local_search.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The iteration schedule ended (SA: the last temperature step).
    Iterations,
    /// `max_evaluations` flip evaluations done.
    Evaluations,
    TimeLimit,
    /// The best weight reached `target_weight`.
    Target,
    /// `stagnation` iterations without a new best.
    Stagnation,
    /// The progress callback asked to stop (or Ctrl-C).
    Cancelled,
    /// No legal flip lowers the weight (hill climbing's natural end).
    LocalOptimum,
}

impl StopReason {
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Iterations => "iterations",
            StopReason::Evaluations => "evaluations",
            StopReason::TimeLimit => "time_limit",
            StopReason::Target => "target",
            StopReason::Stagnation => "stagnation",
            StopReason::Cancelled => "cancelled",
            StopReason::LocalOptimum => "local_optimum",
        }
    }
}

/// The budget and the optional stops both solvers accept.
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Stop after this many flip evaluations (>= 1).
    pub max_evaluations: Option<u64>,
    /// Stop after this many wall-clock seconds (> 0). Breaks determinism.
    pub time_limit: Option<f64>,
    /// Stop once the best weight is <= this.
    pub target_weight: Option<f64>,
    /// Progress callback period in iterations (>= 1).
    pub progress_every: usize,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            max_evaluations: None,
            time_limit: None,
            target_weight: None,
            progress_every: 1,
        }
    }
}

impl Budget {
    pub fn validate(&self) -> MwtResult<()> {
        if self.max_evaluations == Some(0) {
            return Err(MwtError::param("max_evaluations", "must be >= 1, got 0"));
        }
        if let Some(t) = self.time_limit {
            if t.is_nan() || t <= 0.0 {
                return Err(MwtError::param(
                    "time_limit",
                    format!("must be > 0 seconds, got {t}"),
                ));
            }
        }
        if self.target_weight.is_some_and(f64::is_nan) {
            return Err(MwtError::param(
                "target_weight",
                "must be a number, got NaN",
            ));
        }
        if self.progress_every < 1 {
            return Err(MwtError::param("progress_every", "must be >= 1, got 0"));
        }
        Ok(())
    }
}

/// What the progress callback sees after every `progress_every` iterations
/// and after the last.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    pub iteration: usize,
    /// Iterations planned (SA: temperature steps); 0 when unknown (HC).
    pub iterations: usize,
    pub best: f64,
}

/// One point per iteration: equal-length series.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// 1-based iteration number.
    pub iteration: Vec<u64>,
    /// Cumulative flip evaluations at the end of the iteration.
    pub evaluations: Vec<u64>,
    /// Seconds since the run started.
    pub seconds: Vec<f64>,
    /// Best-so-far weight (running sum).
    pub best: Vec<f64>,
    /// Weight of the current triangulation (running sum).
    pub current: Vec<f64>,
    /// SA only: the temperature of the iteration (empty for hill climbing).
    pub temperature: Vec<f64>,
}

/// Clock, budget checks and the trace of one run.
pub struct Monitor<'b, 'p> {
    budget: &'b Budget,
    started: Instant,
    planned: usize,
    progress: &'p mut dyn FnMut(Progress) -> bool,
    pub trace: Trace,
    last_improvement: usize,
    best_at_last_point: f64,
}

/// Evaluations between two reads of the clock.
const CLOCK_EVERY: u64 = 256;

impl<'b, 'p> Monitor<'b, 'p> {
    /// `planned`: iterations planned (0 if unknown), for the progress
    /// callback; `st`: the search at its start.
    pub fn new(
        budget: &'b Budget,
        planned: usize,
        st: &FlipState,
        progress: &'p mut dyn FnMut(Progress) -> bool,
    ) -> Self {
        Monitor {
            budget,
            started: Instant::now(),
            planned,
            progress,
            trace: Trace::default(),
            last_improvement: 0,
            best_at_last_point: st.best(),
        }
    }

    /// Seconds since the run started.
    pub fn seconds(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// The stop that applies before the next evaluation, if any: the
    /// evaluation budget, the target, and the time limit (the clock is read
    /// every [`CLOCK_EVERY`] evaluations).
    #[inline]
    pub fn before_evaluation(&self, st: &FlipState) -> Option<StopReason> {
        let b = self.budget;
        if b.max_evaluations.is_some_and(|m| st.evaluations >= m) {
            return Some(StopReason::Evaluations);
        }
        if b.target_weight.is_some_and(|t| st.best() <= t) {
            return Some(StopReason::Target);
        }
        if st.evaluations.is_multiple_of(CLOCK_EVERY) {
            if let Some(t) = b.time_limit {
                if self.seconds() >= t {
                    return Some(StopReason::TimeLimit);
                }
            }
        }
        None
    }

    /// Record the end of an iteration (`temperature`: SA's, None for HC).
    pub fn record(&mut self, st: &FlipState, temperature: Option<f64>) -> usize {
        let t = &mut self.trace;
        let it = t.iteration.len() + 1;
        t.iteration.push(it as u64);
        t.evaluations.push(st.evaluations);
        t.seconds.push(self.started.elapsed().as_secs_f64());
        t.best.push(st.best());
        t.current.push(st.current());
        if let Some(temp) = temperature {
            t.temperature.push(temp);
        }
        if st.best() < self.best_at_last_point {
            self.best_at_last_point = st.best();
            self.last_improvement = it;
        }
        it
    }

    /// Iterations since the one that last lowered the best (the start is
    /// iteration 0).
    pub fn iterations_without_improvement(&self) -> usize {
        self.trace.iteration.len() - self.last_improvement
    }

    /// After an iteration: the progress callback (every `progress_every`
    /// iterations and on the last one) and the stops checked per iteration.
    /// `stop` is the stop already decided (None: go on); the result is the
    /// final decision.
    pub fn end_iteration(
        &mut self,
        st: &FlipState,
        stop: Option<StopReason>,
    ) -> Option<StopReason> {
        let it = self.trace.iteration.len();
        let stop = stop.or_else(|| {
            let b = self.budget;
            if b.target_weight.is_some_and(|t| st.best() <= t) {
                Some(StopReason::Target)
            } else if b.max_evaluations.is_some_and(|m| st.evaluations >= m) {
                Some(StopReason::Evaluations)
            } else if b.time_limit.is_some_and(|t| self.seconds() >= t) {
                Some(StopReason::TimeLimit)
            } else {
                None
            }
        });
        if it.is_multiple_of(self.budget.progress_every) || stop.is_some() {
            let go_on = (self.progress)(Progress {
                iteration: it,
                iterations: self.planned,
                best: st.best(),
            });
            if !go_on && stop.is_none() {
                return Some(StopReason::Cancelled);
            }
        }
        stop
    }
}

/// The outcome of one flip-search run.
#[derive(Debug, Clone)]
pub struct FlipRun {
    /// Best triangulation found, sorted edges.
    pub edges: Vec<Edge>,
    /// Its weight (bitwise `total_weight(edges)`).
    pub weight: f64,
    /// Weight of the start triangulation.
    pub start_weight: f64,
    pub trace: Trace,
    pub iterations: usize,
    pub evaluations: u64,
    /// Flips made (accepted moves).
    pub flips: u64,
    pub stop_reason: StopReason,
    /// Interior edges m (the neighbourhood size).
    pub interior_edges: usize,
    /// Bytes held by the search state.
    pub memory_bytes: usize,
}

impl FlipRun {
    pub(crate) fn finish(
        st: &FlipState,
        monitor: Monitor,
        start_weight: f64,
        stop_reason: StopReason,
    ) -> FlipRun {
        let (edges, weight) = st.best_edges();
        FlipRun {
            edges,
            weight,
            start_weight,
            iterations: monitor.trace.iteration.len(),
            trace: monitor.trace,
            evaluations: st.evaluations,
            flips: st.flips,
            stop_reason,
            interior_edges: st.num_interior(),
            memory_bytes: st.bytes(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budget_validation_names_the_parameter() {
        assert!(Budget::default().validate().is_ok());
        let bad = [
            Budget {
                max_evaluations: Some(0),
                ..Budget::default()
            },
            Budget {
                time_limit: Some(0.0),
                ..Budget::default()
            },
            Budget {
                progress_every: 0,
                ..Budget::default()
            },
        ];
        for (b, name) in bad
            .iter()
            .zip(["max_evaluations", "time_limit", "progress_every"])
        {
            match b.validate() {
                Err(MwtError::Parameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("expected a parameter error, got {other:?}"),
            }
        }
        assert_eq!(StopReason::LocalOptimum.name(), "local_optimum");
        assert_eq!(StopReason::Target.name(), "target");
    }
}
