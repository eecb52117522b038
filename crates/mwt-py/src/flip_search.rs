//! Binding of the flip searches (mwt_core::flip_search): simulated
//! annealing and hill climbing. Each call converts the arguments, runs the
//! core with the GIL released and returns a dict. After every
//! `progress_every` iterations the GIL is taken briefly to check for Ctrl-C
//! and call `progress(iteration, iterations, best)`, as the ACO's binding
//! does: a false return stops the run there with the best so far (reason
//! "cancelled"); Ctrl-C stops it there too and raises KeyboardInterrupt (so
//! a study never stores a run cut short by the user), and an exception
//! raised by the callback propagates the same way.

use crate::convert::{edges_to_array, points_from_array, to_py_err};
use mwt_core::flip_search::{
    hill_climbing, simulated_annealing, AnnealingParams, Budget, FlipRun, HillClimbingParams,
    Progress, Start, Variant,
};
use mwt_core::{MwtError, Weight};
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn count(name: &str, v: i64) -> PyResult<usize> {
    usize::try_from(v)
        .map_err(|_| to_py_err(MwtError::param(name, format!("must be >= 1, got {v}"))))
}

fn budget(
    max_evaluations: Option<i64>,
    time_limit: Option<f64>,
    target_weight: Option<f64>,
    progress_every: i64,
) -> PyResult<Budget> {
    Ok(Budget {
        max_evaluations: max_evaluations
            .map(|m| count("max_evaluations", m).map(|m| m as u64))
            .transpose()?,
        time_limit,
        target_weight,
        progress_every: count("progress_every", progress_every)?,
    })
}

/// Run `solve` without the GIL; the progress closure re-takes it briefly.
fn detached<T: Send>(
    py: Python<'_>,
    progress: Option<Py<PyAny>>,
    solve: impl FnOnce(&mut dyn FnMut(Progress) -> bool) -> Result<T, MwtError> + Send,
) -> PyResult<T> {
    let mut failure: Option<PyErr> = None;
    let out = py.detach(|| {
        let mut on_progress = |p: Progress| -> bool {
            Python::attach(|py| {
                let outcome = py.check_signals().and_then(|()| match &progress {
                    None => Ok(true),
                    Some(cb) => {
                        let r = cb.call1(py, (p.iteration, p.iterations, p.best))?;
                        // None (no return) means go on.
                        Ok(r.is_none(py) || r.is_truthy(py)?)
                    }
                });
                outcome.unwrap_or_else(|e| {
                    failure = Some(e);
                    false
                })
            })
        };
        solve(&mut on_progress)
    });
    if let Some(e) = failure {
        return Err(e);
    }
    out.map_err(to_py_err)
}

/// The parts of the result both solvers share.
fn result_dict<'py>(py: Python<'py>, r: FlipRun) -> PyResult<Bound<'py, PyDict>> {
    let t = r.trace;
    let trace = PyDict::new(py);
    trace.set_item("iteration", t.iteration.into_pyarray(py))?;
    trace.set_item("evaluations", t.evaluations.into_pyarray(py))?;
    trace.set_item("seconds", t.seconds.into_pyarray(py))?;
    trace.set_item("best", t.best.into_pyarray(py))?;
    trace.set_item("current", t.current.into_pyarray(py))?;
    if !t.temperature.is_empty() {
        trace.set_item("temperature", t.temperature.into_pyarray(py))?;
    }
    let d = PyDict::new(py);
    d.set_item("edges", edges_to_array(py, &r.edges))?;
    d.set_item("weight", r.weight)?;
    d.set_item("start_weight", r.start_weight)?;
    d.set_item("trace", trace)?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("evaluations", r.evaluations)?;
    d.set_item("flips", r.flips)?;
    d.set_item("stop_reason", r.stop_reason.name())?;
    d.set_item("interior_edges", r.interior_edges)?;
    d.set_item("memory_bytes", r.memory_bytes)?;
    Ok(d)
}

/// Simulated annealing over edge flips; see `mwt.solvers.sa.SaParams`.
#[pyfunction]
#[pyo3(signature = (
    points, weight, seed, *, start, t0, p0, alpha, sweeps, t_final_ratio, stagnation,
    max_evaluations, time_limit, target_weight, progress_every = 1, progress = None
))]
#[allow(clippy::too_many_arguments)]
pub fn sa_solve<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    weight: &str,
    seed: u64,
    start: &str,
    t0: Option<f64>,
    p0: f64,
    alpha: f64,
    sweeps: f64,
    t_final_ratio: f64,
    stagnation: Option<i64>,
    max_evaluations: Option<i64>,
    time_limit: Option<f64>,
    target_weight: Option<f64>,
    progress_every: i64,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let ps = points_from_array(&points)?;
    let w = Weight::parse(weight).map_err(to_py_err)?;
    let params = AnnealingParams {
        start: Start::parse(start).map_err(to_py_err)?,
        t0,
        p0,
        alpha,
        sweeps,
        t_final_ratio,
        stagnation: stagnation.map(|s| count("stagnation", s)).transpose()?,
        budget: budget(max_evaluations, time_limit, target_weight, progress_every)?,
    };
    params.validate().map_err(to_py_err)?;
    let r = detached(py, progress, |cb| {
        simulated_annealing(&ps, w, seed, &params, cb)
    })?;
    let d = result_dict(py, r.run)?;
    d.set_item("t0", r.t0)?;
    d.set_item("temperature_steps", r.temperature_steps)?;
    d.set_item("moves_per_temperature", r.moves_per_temperature)?;
    d.set_item("accepted_uphill", r.accepted_uphill)?;
    d.set_item("rejected", r.rejected)?;
    d.set_item("illegal", r.illegal)?;
    Ok(d)
}

/// Hill climbing over edge flips; see `mwt.solvers.hc.HcParams`.
#[pyfunction]
#[pyo3(signature = (
    points, weight, seed, *, start, variant, max_evaluations, time_limit, target_weight,
    progress_every = 1, progress = None
))]
#[allow(clippy::too_many_arguments)]
pub fn hc_solve<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    weight: &str,
    seed: u64,
    start: &str,
    variant: &str,
    max_evaluations: Option<i64>,
    time_limit: Option<f64>,
    target_weight: Option<f64>,
    progress_every: i64,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let ps = points_from_array(&points)?;
    let w = Weight::parse(weight).map_err(to_py_err)?;
    let params = HillClimbingParams {
        start: Start::parse(start).map_err(to_py_err)?,
        variant: Variant::parse(variant).map_err(to_py_err)?,
        budget: budget(max_evaluations, time_limit, target_weight, progress_every)?,
    };
    params.budget.validate().map_err(to_py_err)?;
    let r = detached(py, progress, |cb| hill_climbing(&ps, w, seed, &params, cb))?;
    result_dict(py, r)
}
