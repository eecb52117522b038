//! Binding of the ACO (mwt_core::aco): a Python class holding the
//! per-instance precomputation, whose `run` releases the GIL.

use crate::convert::{edges_to_array, points_from_array, to_py_err};
use mwt_core::aco::{
    AcoInstance as CoreInstance, AcoParams, CandidateSet, Criterion, Heuristic, LocalSearchScope,
    Progress,
};
use mwt_core::triangulation::flips::LocalSearch;
use mwt_core::{MwtError, Weight};
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// The ACO's precomputation for one point set (RNG start, candidate edges,
/// conflicts); reuse it for any number of runs.
#[pyclass(module = "mwt._core", name = "AcoInstance", frozen)]
pub struct PyAcoInstance {
    inner: Arc<CoreInstance>,
}

fn count(name: &str, v: i64) -> PyResult<usize> {
    usize::try_from(v)
        .map_err(|_| to_py_err(MwtError::param(name, format!("must be >= 1, got {v}"))))
}

#[pymethods]
impl PyAcoInstance {
    #[new]
    #[pyo3(signature = (points, candidates = "all"))]
    fn new(py: Python<'_>, points: PyReadonlyArray2<'_, f64>, candidates: &str) -> PyResult<Self> {
        let ps = points_from_array(&points)?;
        let mode = CandidateSet::parse(candidates).map_err(to_py_err)?;
        let inner = py
            .detach(|| CoreInstance::new(ps, mode))
            .map_err(to_py_err)?;
        Ok(PyAcoInstance {
            inner: Arc::new(inner),
        })
    }

    #[getter]
    fn n(&self) -> usize {
        self.inner.points().len()
    }
    /// Number of candidate edges (free after the RNG start).
    #[getter]
    fn n_candidates(&self) -> usize {
        self.inner.graph().len()
    }
    /// Number of RNG (start) edges.
    #[getter]
    fn n_start_edges(&self) -> usize {
        self.inner.graph().start.len()
    }
    /// Bytes held by the precomputation.
    #[getter]
    fn nbytes(&self) -> usize {
        self.inner.bytes()
    }

    /// Build `reps` ants with uniform trails (benchmark of BuildSolution_k).
    #[pyo3(signature = (reps, criterion = 1, seed = 0))]
    fn construct_ants(
        &self,
        py: Python<'_>,
        reps: usize,
        criterion: i64,
        seed: u64,
    ) -> PyResult<()> {
        let crit = Criterion::from_number(criterion).map_err(to_py_err)?;
        let inst = self.inner.clone();
        py.detach(move || inst.construct_uniform(reps, crit, seed));
        Ok(())
    }

    /// One ACO run; see `mwt.solvers.aco.AcoParams` for the parameters.
    /// `progress(cycle, cycles, best)` is called every `progress_every`
    /// cycles (a false return stops the run).
    #[pyo3(signature = (
        weight, seed, *, alpha, beta, rho, elitist, elitist_weight, criterion, ants, cycles,
        tau0, q, heuristic, local_search, local_search_scope, time_limit, target_weight,
        stagnation, progress_every, progress = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &self,
        py: Python<'py>,
        weight: &str,
        seed: u64,
        alpha: f64,
        beta: f64,
        rho: f64,
        elitist: bool,
        elitist_weight: f64,
        criterion: i64,
        ants: i64,
        cycles: i64,
        tau0: Option<f64>,
        q: f64,
        heuristic: &str,
        local_search: &str,
        local_search_scope: &str,
        time_limit: Option<f64>,
        target_weight: Option<f64>,
        stagnation: Option<i64>,
        progress_every: i64,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let w = Weight::parse(weight).map_err(to_py_err)?;
        let params = AcoParams {
            alpha,
            beta,
            rho,
            elitist,
            elitist_weight,
            criterion: Criterion::from_number(criterion).map_err(to_py_err)?,
            ants: count("ants", ants)?,
            cycles: count("cycles", cycles)?,
            tau0,
            q,
            heuristic: Heuristic::parse(heuristic).map_err(to_py_err)?,
            local_search: LocalSearch::parse(local_search).map_err(to_py_err)?,
            local_search_scope: LocalSearchScope::parse(local_search_scope).map_err(to_py_err)?,
            time_limit,
            target_weight,
            stagnation: stagnation.map(|s| count("stagnation", s)).transpose()?,
            progress_every: count("progress_every", progress_every)?,
        };
        params.validate().map_err(to_py_err)?;
        let inst = self.inner.clone();
        let mut failure: Option<PyErr> = None;
        let run = py.detach(|| {
            // Every progress_every cycles: take the GIL briefly for Ctrl-C and the callback.
            let mut on_progress = |p: Progress| -> bool {
                Python::attach(|py| {
                    let outcome = py.check_signals().and_then(|()| match &progress {
                        None => Ok(true),
                        Some(cb) => {
                            let r = cb.call1(py, (p.cycle, p.cycles, p.best))?;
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
            inst.run(&params, w, seed, &mut on_progress)
        });
        if let Some(e) = failure {
            return Err(e);
        }
        let r = run.map_err(to_py_err)?;
        let d = PyDict::new(py);
        d.set_item("edges", edges_to_array(py, &r.edges))?;
        d.set_item("weight", r.weight)?;
        d.set_item("best", r.best_trace.into_pyarray(py))?;
        d.set_item("iteration_best", r.iteration_best_trace.into_pyarray(py))?;
        d.set_item("evaluations", r.evaluations_trace.into_pyarray(py))?;
        d.set_item("seconds", r.seconds_trace.into_pyarray(py))?;
        d.set_item("n_evaluations", r.evaluations)?;
        d.set_item("cycles_done", r.cycles_done)?;
        d.set_item("best_cycle", r.best_cycle)?;
        d.set_item("tau0", r.tau0)?;
        d.set_item("stop_reason", r.stop_reason.name())?;
        d.set_item("completions", r.completions)?;
        d.set_item("select_point_calls", r.select_point_calls)?;
        Ok(d)
    }
}

/// Bytes of the all-pairs crossing table for n points (memory planning).
#[pyfunction]
pub fn crossing_table_bytes(n: usize) -> PyResult<usize> {
    if n < 3 {
        return Err(PyValueError::new_err(format!("n must be >= 3, got {n}")));
    }
    Ok(mwt_core::aco::crossing::CrossingTable::bytes_for(n))
}
