//! The protocol every iterative solver follows: one stop vocabulary, one
//! stop rule, one progress and cancel rule, one trace layout and one result
//! type, built in one place ([`Monitor`]).
//!
//! A solver starts a [`Monitor`] with its [`Budget`] and a progress
//! callback, calls [`Monitor::end_iteration`] after every iteration (an ACO
//! cycle, a GA generation, an annealing step) and stops when it returns a
//! [`StopReason`]; [`Monitor::finish`] then builds the [`Outcome`]. A local
//! search, whose iterations are many cheap evaluations, also asks
//! [`Monitor::before_evaluation`] inside an iteration (evaluation budget,
//! target, time limit), and starts from the weight of its start solution
//! ([`Monitor::with_start_weight`]). The names are those of
//! the records (`mwt/solvers/protocol.py`): trace `iteration`, `evaluations`,
//! `seconds`, `best` plus the solver's own series; info `stop_reason` and
//! `iterations` plus the solver's own figures.

use crate::geometry::points::Edge;
use std::time::Instant;

/// Why an iterative solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The iteration budget (cycles, generations) ran out.
    Iterations,
    /// The evaluation budget ran out.
    Evaluations,
    /// The wall-clock budget ran out (not reproducible).
    TimeLimit,
    /// The best weight reached the target.
    Target,
    /// No improvement for the given number of iterations.
    Stagnation,
    /// The solver's own convergence test held (the GA's, §2.6.2).
    Converged,
    /// Ctrl-C, or the progress callback returned false.
    Cancelled,
    /// No improving move is left (local search).
    LocalOptimum,
}

impl StopReason {
    /// The name in the records (`info["stop_reason"]`).
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Iterations => "iterations",
            StopReason::Evaluations => "evaluations",
            StopReason::TimeLimit => "time_limit",
            StopReason::Target => "target",
            StopReason::Stagnation => "stagnation",
            StopReason::Converged => "converged",
            StopReason::Cancelled => "cancelled",
            StopReason::LocalOptimum => "local_optimum",
        }
    }
}

/// The stop rules and the progress period of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Iterations at most (>= 1); None: no iteration budget (hill climbing
    /// runs to a local optimum).
    pub iterations: Option<usize>,
    /// Stop once this many solutions were evaluated.
    pub evaluations: Option<u64>,
    /// Stop once this many seconds have passed (breaks reproducibility).
    pub time_limit: Option<f64>,
    /// Stop once the best weight is <= this.
    pub target_weight: Option<f64>,
    /// Stop after this many iterations (>= 1) without a strict improvement.
    pub stagnation: Option<usize>,
    /// Report progress (and look for Ctrl-C) every this many iterations (>= 1).
    pub progress_every: usize,
}

impl Budget {
    pub fn debug_check(&self) {
        debug_assert!(self.iterations != Some(0), "iterations must be >= 1");
        debug_assert!(self.evaluations != Some(0), "evaluations must be >= 1");
        debug_assert!(self.progress_every >= 1, "progress_every must be >= 1");
        debug_assert!(self.stagnation != Some(0), "stagnation must be >= 1");
        debug_assert!(
            self.time_limit.is_none_or(|t| t > 0.0),
            "time_limit must be > 0"
        );
        debug_assert!(
            self.target_weight.is_none_or(|t| !t.is_nan()),
            "target_weight must be a number"
        );
    }
}

/// What the progress callback sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Status {
    /// Iterations done.
    pub iteration: usize,
    /// The iteration budget (0: none).
    pub iterations: usize,
    /// Best-so-far weight.
    pub best: f64,
}

/// A solver's own trace series.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    F64(Vec<f64>),
    U64(Vec<u64>),
}

impl Column {
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::U64(v) => v.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A solver's own figure in the result's info.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    U64(u64),
    F64(f64),
}

/// One row per iteration (the GA's row 0 is its initial population).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// The iteration of each row: 1, 2, ... (0 for an initial row).
    pub iteration: Vec<u64>,
    /// Solutions evaluated so far.
    pub evaluations: Vec<u64>,
    /// Seconds since the solver started.
    pub seconds: Vec<f64>,
    /// Best-so-far weight.
    pub best: Vec<f64>,
    /// The solver's own series, by name (same length as the others).
    pub extras: Vec<(&'static str, Column)>,
}

impl Trace {
    /// The series called `name` among the extras.
    pub fn extra(&self, name: &str) -> Option<&Column> {
        self.extras.iter().find(|(n, _)| *n == name).map(|(_, c)| c)
    }

    /// The trace without the seconds (the part that is reproducible).
    pub fn timeless(&self) -> Trace {
        Trace {
            seconds: Vec::new(),
            ..self.clone()
        }
    }
}

/// The result of one solver run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The best triangulation found, sorted edges.
    pub edges: Vec<Edge>,
    /// Its weight (bitwise equal to `total_weight(edges)`).
    pub weight: f64,
    pub trace: Trace,
    /// Solutions evaluated.
    pub evaluations: u64,
    pub stop_reason: StopReason,
    /// Iterations done.
    pub iterations: usize,
    /// The solver's own figures, by name.
    pub info: Vec<(&'static str, Value)>,
}

impl Outcome {
    /// The figure called `name` in the info.
    pub fn info(&self, name: &str) -> Option<Value> {
        self.info.iter().find(|(n, _)| *n == name).map(|&(_, v)| v)
    }
}

/// The progress callback: called with the [`Status`] every
/// `progress_every` iterations and after the last; returning false cancels
/// the run (at the end of that iteration, keeping the best so far).
pub type Progress<'a> = &'a mut dyn FnMut(Status) -> bool;

/// Evaluations between two reads of the clock in
/// [`Monitor::before_evaluation`].
pub const CLOCK_EVERY: u64 = 256;

/// Keeps the clock, the stop rules, the progress reports and the shared
/// trace series of one run.
pub struct Monitor<'a> {
    budget: Budget,
    /// The budget has a stop that [`Monitor::before_evaluation`] checks.
    stops_within: bool,
    started: Instant,
    progress: Progress<'a>,
    iteration: usize,
    best: f64,
    best_iteration: usize,
    trace: Trace,
}

impl<'a> Monitor<'a> {
    /// Start the clock of a run.
    pub fn start(budget: Budget, progress: Progress<'a>) -> Self {
        budget.debug_check();
        let rows = budget.iterations.unwrap_or(0).min(1 << 16) + 1;
        Monitor {
            budget,
            stops_within: budget.evaluations.is_some()
                || budget.target_weight.is_some()
                || budget.time_limit.is_some(),
            started: Instant::now(),
            progress,
            iteration: 0,
            best: f64::INFINITY,
            best_iteration: 0,
            trace: Trace {
                iteration: Vec::with_capacity(rows),
                evaluations: Vec::with_capacity(rows),
                seconds: Vec::with_capacity(rows),
                best: Vec::with_capacity(rows),
                extras: Vec::new(),
            },
        }
    }

    /// The weight of the solution the search starts from (a local
    /// search's start triangulation): the best before the first iteration,
    /// from which stagnation counts. Not a trace row (the GA's initial
    /// population, which is one, is [`Monitor::record_initial`]).
    pub fn with_start_weight(mut self, weight: f64) -> Self {
        debug_assert_eq!(self.iteration, 0);
        self.best = weight;
        self
    }

    fn push(&mut self, evaluations: u64, best: f64) -> f64 {
        let seconds = self.started.elapsed().as_secs_f64();
        if best < self.best {
            self.best = best;
            self.best_iteration = self.iteration;
        }
        self.trace.iteration.push(self.iteration as u64);
        self.trace.evaluations.push(evaluations);
        self.trace.seconds.push(seconds);
        self.trace.best.push(self.best);
        seconds
    }

    /// Row 0, the state before the first iteration (the GA's initial
    /// population): recorded, with no stop rule and no report.
    pub fn record_initial(&mut self, evaluations: u64, best: f64) {
        debug_assert_eq!(self.iteration, 0);
        self.push(evaluations, best);
    }

    /// Inside an iteration, before the next evaluation (`evaluations` so
    /// far, the best weight so far): the stop that cannot wait for the end
    /// of the iteration, if any. The rules, in this order: evaluations,
    /// target, time limit (the clock is read when `evaluations` is a
    /// multiple of [`CLOCK_EVERY`]). The solver then ends the iteration with
    /// it ([`Monitor::end_iteration`]).
    #[inline]
    pub fn before_evaluation(&self, evaluations: u64, best: f64) -> Option<StopReason> {
        if !self.stops_within {
            return None;
        }
        let b = &self.budget;
        if b.evaluations.is_some_and(|e| evaluations >= e) {
            return Some(StopReason::Evaluations);
        }
        if b.target_weight.is_some_and(|t| best <= t) {
            return Some(StopReason::Target);
        }
        if evaluations.is_multiple_of(CLOCK_EVERY) {
            if let Some(t) = b.time_limit {
                if self.started.elapsed().as_secs_f64() >= t {
                    return Some(StopReason::TimeLimit);
                }
            }
        }
        None
    }

    /// Record the iteration just done (`evaluations` so far, the best
    /// weight so far, the stop the solver itself decided, if any: the GA's
    /// convergence test, a local optimum, a stop met inside the iteration)
    /// and decide whether the run stops here. The rules, in this order: the
    /// solver's own stop, target, stagnation, evaluations, time limit,
    /// iterations; then the progress report (every `progress_every`
    /// iterations and after the last), whose false return cancels the run.
    pub fn end_iteration(
        &mut self,
        evaluations: u64,
        best: f64,
        own: Option<StopReason>,
    ) -> Option<StopReason> {
        self.iteration += 1;
        let seconds = self.push(evaluations, best);
        let b = &self.budget;
        let mut stop = if own.is_some() {
            own
        } else if b.target_weight.is_some_and(|t| self.best <= t) {
            Some(StopReason::Target)
        } else if b
            .stagnation
            .is_some_and(|s| self.iteration - self.best_iteration >= s)
        {
            Some(StopReason::Stagnation)
        } else if b.evaluations.is_some_and(|e| evaluations >= e) {
            Some(StopReason::Evaluations)
        } else if b.time_limit.is_some_and(|t| seconds >= t) {
            Some(StopReason::TimeLimit)
        } else if b.iterations.is_some_and(|i| self.iteration >= i) {
            Some(StopReason::Iterations)
        } else {
            None
        };
        if self.iteration.is_multiple_of(b.progress_every) || stop.is_some() {
            let go_on = (self.progress)(Status {
                iteration: self.iteration,
                iterations: b.iterations.unwrap_or(0),
                best: self.best,
            });
            if !go_on && stop.is_none() {
                stop = Some(StopReason::Cancelled);
            }
        }
        stop
    }

    /// Iterations done.
    pub fn iterations(&self) -> usize {
        self.iteration
    }

    /// The iteration of the last strict improvement of the best (0: before
    /// the first iteration).
    pub fn best_iteration(&self) -> usize {
        self.best_iteration
    }

    /// The result: the best triangulation, its weight, the trace with the
    /// solver's own series (`extras`, one value per row) and figures.
    pub fn finish(
        self,
        edges: Vec<Edge>,
        weight: f64,
        evaluations: u64,
        stop_reason: StopReason,
        extras: Vec<(&'static str, Column)>,
        info: Vec<(&'static str, Value)>,
    ) -> Outcome {
        let mut trace = self.trace;
        debug_assert!(extras.iter().all(|(_, c)| c.len() == trace.iteration.len()));
        trace.extras = extras;
        Outcome {
            edges,
            weight,
            trace,
            evaluations,
            stop_reason,
            iterations: self.iteration,
            info,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Budget {
        /// An iteration budget alone, reporting every 10 iterations.
        fn iterations(iterations: usize) -> Self {
            Budget {
                iterations: Some(iterations),
                evaluations: None,
                time_limit: None,
                target_weight: None,
                stagnation: None,
                progress_every: 10,
            }
        }
    }

    /// Drive a monitor with the given best weight per iteration.
    fn drive(
        budget: Budget,
        bests: &[f64],
        cancel_at: Option<usize>,
    ) -> (usize, StopReason, Vec<usize>) {
        let mut reports = Vec::new();
        let mut progress = |s: Status| {
            reports.push(s.iteration);
            Some(s.iteration) != cancel_at
        };
        let mut m = Monitor::start(budget, &mut progress);
        let mut stop = None;
        for (i, &b) in bests.iter().enumerate() {
            stop = m.end_iteration(10 * (i as u64 + 1), b, None);
            if stop.is_some() {
                break;
            }
        }
        let done = m.iterations();
        drop(m);
        (done, stop.expect("stopped"), reports)
    }

    #[test]
    fn each_rule_stops_the_run() {
        let bests: Vec<f64> = vec![9.0, 8.0, 8.0, 8.0, 7.0, 7.0, 7.0, 7.0, 7.0, 7.0];
        let b = Budget::iterations(10);
        assert_eq!(
            drive(b, &bests, None),
            (10, StopReason::Iterations, vec![10])
        );
        let t = Budget {
            target_weight: Some(7.5),
            ..b
        };
        assert_eq!(drive(t, &bests, None).0, 5);
        assert_eq!(drive(t, &bests, None).1, StopReason::Target);
        let s = Budget {
            stagnation: Some(3),
            ..b
        };
        // Best improves at 1, 2 and 5; three iterations without: stop after 8.
        assert_eq!(drive(s, &bests, None).0, 8);
        assert_eq!(drive(s, &bests, None).1, StopReason::Stagnation);
        let e = Budget {
            evaluations: Some(35),
            ..b
        };
        assert_eq!(
            drive(e, &bests, None),
            (4, StopReason::Evaluations, vec![4])
        );
    }

    #[test]
    fn progress_every_and_cancel() {
        let bests = vec![1.0; 20];
        let b = Budget {
            progress_every: 3,
            ..Budget::iterations(20)
        };
        let (done, stop, reports) = drive(b, &bests, None);
        assert_eq!((done, stop), (20, StopReason::Iterations));
        assert_eq!(reports, vec![3, 6, 9, 12, 15, 18, 20]);
        let (done, stop, reports) = drive(b, &bests, Some(9));
        assert_eq!(
            (done, stop, reports),
            (9, StopReason::Cancelled, vec![3, 6, 9])
        );
        // A false return on the last iteration changes nothing.
        assert_eq!(drive(b, &bests, Some(20)).1, StopReason::Iterations);
    }

    #[test]
    fn trace_rows_and_best_so_far() {
        let mut go = |_: Status| true;
        let mut m = Monitor::start(Budget::iterations(3), &mut go);
        m.record_initial(4, 5.0);
        assert_eq!(m.end_iteration(8, 6.0, None), None);
        assert_eq!(m.end_iteration(12, 3.0, None), None);
        let converged = Some(StopReason::Converged);
        assert_eq!(m.end_iteration(16, 3.0, converged), converged);
        assert_eq!(m.best_iteration(), 2);
        let extras = vec![("current", Column::F64(vec![5.0, 6.0, 3.0, 3.0]))];
        let out = m.finish(
            Vec::new(),
            3.0,
            16,
            StopReason::Converged,
            extras,
            Vec::new(),
        );
        assert_eq!(out.trace.iteration, vec![0, 1, 2, 3]);
        assert_eq!(out.trace.evaluations, vec![4, 8, 12, 16]);
        assert_eq!(out.trace.best, vec![5.0, 5.0, 3.0, 3.0]);
        assert!(out.trace.seconds.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!(out.iterations, 3);
        assert!(out.trace.extra("current").is_some());
    }

    #[test]
    fn in_iteration_stops_start_weight_and_no_iteration_budget() {
        let b = Budget {
            iterations: None,
            evaluations: Some(100),
            target_weight: Some(2.0),
            stagnation: Some(2),
            ..Budget::iterations(1)
        };
        let mut totals = Vec::new();
        let mut progress = |s: Status| {
            totals.push(s.iterations);
            true
        };
        let mut m = Monitor::start(b, &mut progress).with_start_weight(5.0);
        assert_eq!(m.before_evaluation(99, 3.0), None);
        assert_eq!(m.before_evaluation(100, 3.0), Some(StopReason::Evaluations));
        assert_eq!(m.before_evaluation(10, 2.0), Some(StopReason::Target));
        // No improvement on the start weight: stagnation counts from it.
        assert_eq!(m.end_iteration(10, 5.0, None), None);
        assert_eq!(m.end_iteration(20, 5.0, None), Some(StopReason::Stagnation));
        assert_eq!(m.best_iteration(), 0);
        // The solver's own stop comes first.
        let own = Some(StopReason::LocalOptimum);
        assert_eq!(m.end_iteration(100, 1.0, own), own);
        drop(m);
        assert_eq!(totals, vec![0, 0], "no iteration budget: 0 planned");
        let mut go = |_: Status| true;
        let t = Budget {
            time_limit: Some(1e-9),
            ..Budget::iterations(1)
        };
        let m = Monitor::start(t, &mut go);
        std::thread::sleep(std::time::Duration::from_millis(1));
        assert_eq!(
            m.before_evaluation(CLOCK_EVERY + 1, 1.0),
            None,
            "clock not read"
        );
        assert_eq!(
            m.before_evaluation(CLOCK_EVERY, 1.0),
            Some(StopReason::TimeLimit)
        );
    }
}
