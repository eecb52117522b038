//! Binding of the GA (mwt_core::ga): converts the arguments, runs the core
//! with the GIL released (progress and Ctrl-C: `crate::protocol`), converts
//! the result.

use crate::convert::{points_from_array, to_py_err};
use crate::protocol::{outcome_dict, run_observed};
use mwt_core::ga::params::{GaParams, Init, MutationMode, Selection};
use mwt_core::triangulation::flips::LocalSearch;
use mwt_core::Weight;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Run GMWT. Returns the protocol's dict (`crate::protocol::outcome_dict`);
/// the trace's row 0 is the initial population.
#[pyfunction]
#[pyo3(signature = (
    points, weight, seed, *, popsize, generations, c1, c2, pc, pm, eps, init,
    init_flips, selection, tournament_size, mutation, local_search, time_limit,
    target_weight, progress_every, progress=None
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
    progress_every: usize,
    progress: Option<Py<PyAny>>,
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
        progress_every,
    };
    let (outcome, interrupted) = run_observed(py, progress, |report| {
        mwt_core::ga::run(&ps, w, seed, &params, report)
    })?;
    outcome_dict(py, outcome.map_err(to_py_err)?, interrupted)
}
