//! Binding of the GA (mwt_core::ga): converts the arguments, runs the core
//! with the GIL released, converts the result. The progress callback is
//! called with the GIL re-acquired, at most every `progress_interval`
//! seconds and after the last generation; if it raises, the run stops and
//! the exception propagates.

use crate::convert::{edges_to_array, points_from_array, to_py_err};
use mwt_core::ga::params::{GaParams, Init, MutationMode, Selection};
use mwt_core::triangulation::flips::LocalSearch;
use mwt_core::{MwtError, Weight};
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::time::{Duration, Instant};

/// Run GMWT. Returns a dict: edges (int32 m x 2), weight, trace (dict of
/// float64/int64 arrays, one row per generation, row 0 = initial
/// population), generations, evaluations, stop, memory_bytes.
#[pyfunction]
#[pyo3(signature = (
    points, weight, seed, *, popsize, generations, c1, c2, pc, pm, eps, init,
    init_flips, selection, tournament_size, mutation, local_search, time_limit,
    target_weight, progress=None, progress_interval=0.1
))]
#[allow(clippy::too_many_arguments)]
pub fn ga_solve<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    weight: &str,
    seed: u64,
    popsize: usize,
    generations: usize,
    c1: f64,
    c2: f64,
    pc: f64,
    pm: f64,
    eps: Option<f64>,
    init: &str,
    init_flips: Option<usize>,
    selection: &str,
    tournament_size: usize,
    mutation: &str,
    local_search: &str,
    time_limit: Option<f64>,
    target_weight: Option<f64>,
    progress: Option<Py<PyAny>>,
    progress_interval: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let ps = points_from_array(&points)?;
    let w = Weight::parse(weight).map_err(to_py_err)?;
    let params = GaParams {
        popsize,
        generations,
        c1,
        c2,
        pc,
        pm,
        eps,
        init: Init::parse(init).map_err(to_py_err)?,
        init_flips,
        selection: Selection::parse(selection).map_err(to_py_err)?,
        tournament_size,
        mutation: MutationMode::parse(mutation).map_err(to_py_err)?,
        local_search: LocalSearch::parse(local_search).map_err(to_py_err)?,
        time_limit,
        target_weight,
    };
    let interval = Duration::from_secs_f64(progress_interval.max(0.0));
    let mut callback_error: Option<PyErr> = None;
    let result = py.detach(|| {
        let mut last = Instant::now();
        mwt_core::ga::run(&ps, w, seed, &params, |g, total, best| {
            let Some(cb) = &progress else { return true };
            if g < total && last.elapsed() < interval {
                return true;
            }
            last = Instant::now();
            Python::attach(|py| match cb.call1(py, (g, total, best)) {
                Ok(_) => true,
                Err(e) => {
                    callback_error = Some(e);
                    false
                }
            })
        })
    });
    if let Some(e) = callback_error {
        return Err(e);
    }
    let r = result.map_err(|e: MwtError| to_py_err(e))?;
    let trace = PyDict::new(py);
    let t = r.trace;
    trace.set_item("best_weight", t.best_weight.into_pyarray(py))?;
    trace.set_item("worst_weight", t.worst_weight.into_pyarray(py))?;
    trace.set_item("mean_weight", t.mean_weight.into_pyarray(py))?;
    trace.set_item("best_fitness", t.best_fitness.into_pyarray(py))?;
    trace.set_item("worst_fitness", t.worst_fitness.into_pyarray(py))?;
    trace.set_item("mean_fitness", t.mean_fitness.into_pyarray(py))?;
    trace.set_item("crossovers", t.crossovers.into_pyarray(py))?;
    trace.set_item("mutations", t.mutations.into_pyarray(py))?;
    trace.set_item("evaluations", t.evaluations.into_pyarray(py))?;
    trace.set_item("seconds", t.seconds.into_pyarray(py))?;
    let out = PyDict::new(py);
    out.set_item("edges", edges_to_array(py, &r.edges))?;
    out.set_item("weight", r.weight)?;
    out.set_item("trace", trace)?;
    out.set_item("generations", r.generations)?;
    out.set_item("evaluations", r.evaluations)?;
    out.set_item("stop", r.stop.name())?;
    out.set_item("memory_bytes", r.memory_bytes)?;
    Ok(out)
}
