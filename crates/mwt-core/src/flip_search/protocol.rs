//! The flip searches' side of the solver protocol (`crate::protocol`):
//! the [`Monitor`] fed from a [`FlipState`], the `current` series both
//! searches trace, and the figures both report.

use super::moves::FlipState;
use crate::protocol::{Budget, Column, Monitor, Outcome, Progress, StopReason, Value};

/// A [`Monitor`] that reads the search state, and the weight of the current
/// triangulation at the end of each iteration (trace series `current`).
pub struct FlipMonitor<'a> {
    monitor: Monitor<'a>,
    current: Vec<f64>,
    start_weight: f64,
}

impl<'a> FlipMonitor<'a> {
    /// Start the clock; `st` is the search at its start.
    pub fn start(budget: Budget, progress: Progress<'a>, st: &FlipState) -> Self {
        FlipMonitor {
            monitor: Monitor::start(budget, progress).with_start_weight(st.best()),
            current: Vec::new(),
            start_weight: st.current(),
        }
    }

    /// [`Monitor::before_evaluation`].
    #[inline]
    pub fn before_evaluation(&self, st: &FlipState) -> Option<StopReason> {
        self.monitor.before_evaluation(st.evaluations, st.best())
    }

    /// [`Monitor::end_iteration`], `own` the search's own stop.
    pub fn end_iteration(&mut self, st: &FlipState, own: Option<StopReason>) -> Option<StopReason> {
        self.current.push(st.current());
        self.monitor.end_iteration(st.evaluations, st.best(), own)
    }

    /// The result: the best triangulation, the trace with `current` and
    /// the search's own series, and the figures both searches report
    /// (`flips`, `start_weight`, `interior_edges`, `memory_bytes`) then its own.
    pub fn finish(
        self,
        st: &FlipState,
        stop: StopReason,
        extras: Vec<(&'static str, Column)>,
        info: Vec<(&'static str, Value)>,
    ) -> Outcome {
        let (edges, weight) = st.best_edges();
        let mut series = vec![("current", Column::F64(self.current))];
        series.extend(extras);
        let mut figures = vec![
            ("flips", Value::U64(st.flips)),
            ("start_weight", Value::F64(self.start_weight)),
            ("interior_edges", Value::U64(st.num_interior() as u64)),
            ("memory_bytes", Value::U64(st.bytes() as u64)),
        ];
        figures.extend(info);
        self.monitor
            .finish(edges, weight, st.evaluations, stop, series, figures)
    }
}

/// Reading an [`Outcome`] in the tests.
#[cfg(test)]
pub(crate) mod read {
    use crate::protocol::{Column, Outcome, Value};

    /// The integer figure `name` of the info.
    pub fn count(o: &Outcome, name: &str) -> u64 {
        match o.info(name) {
            Some(Value::U64(v)) => v,
            other => panic!("info {name}: {other:?}"),
        }
    }

    /// The float figure `name` of the info.
    pub fn figure(o: &Outcome, name: &str) -> f64 {
        match o.info(name) {
            Some(Value::F64(v)) => v,
            other => panic!("info {name}: {other:?}"),
        }
    }

    /// The float series `name` of the trace.
    pub fn series<'o>(o: &'o Outcome, name: &str) -> &'o [f64] {
        match o.trace.extra(name) {
            Some(Column::F64(v)) => v,
            other => panic!("trace {name}: {other:?}"),
        }
    }
}
