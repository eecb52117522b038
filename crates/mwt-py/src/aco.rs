//! Binding of the ACO (mwt_core::aco): a Python class holding the
//! per-instance precomputation, whose `run` releases the GIL.

use crate::convert::{edges_to_array, points_from_array, to_py_err};
use crate::params::Params;
use crate::protocol::{outcome_dict, run_observed};
use mwt_core::aco::{AcoInstance as CoreInstance, AcoParams, CandidateSet, Criterion, Start};
use mwt_core::Weight;
use numpy::{PyArray2, PyReadonlyArray2};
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

/// The core's parameter struct from the facade's dict.
fn aco_params(params: &Bound<'_, PyDict>) -> PyResult<AcoParams> {
    let d = Params::new("aco", params)?;
    let p = AcoParams {
        alpha: d.get("alpha")?,
        beta: d.get("beta")?,
        rho: d.get("rho")?,
        elitist: d.get("elitist")?,
        elitist_weight: d.get("elitist_weight")?,
        criterion: d.numbered("criterion")?,
        ants: d.get("ants")?,
        cycles: d.get("cycles")?,
        tau0: d.get("tau0")?,
        q: d.get("q")?,
        heuristic: d.choice("heuristic")?,
        local_search: d.choice("local_search")?,
        local_search_scope: d.choice("local_search_scope")?,
        time_limit: d.get("time_limit")?,
        target_weight: d.get("target_weight")?,
        stagnation: d.get("stagnation")?,
        progress_every: d.get("progress_every")?,
    };
    d.finish()?;
    Ok(p)
}

#[pymethods]
impl PyAcoInstance {
    /// The precomputation for the candidate set and the start edges (`start
    /// = "skeleton"` is the LMT-skeleton under `weight`, which it needs).
    #[new]
    #[pyo3(signature = (points, candidates, start, weight = None))]
    fn new(
        py: Python<'_>,
        points: PyReadonlyArray2<'_, f64>,
        candidates: &str,
        start: &str,
        weight: Option<&str>,
    ) -> PyResult<Self> {
        let ps = points_from_array(&points)?;
        let mode: CandidateSet = candidates.parse().map_err(to_py_err)?;
        if start == "skeleton" && weight.is_none() {
            return Err(PyValueError::new_err(
                "start='skeleton' is the LMT-skeleton under one weight: pass weight=",
            ));
        }
        let w = Weight::parse(weight.unwrap_or("euclidean")).map_err(to_py_err)?;
        let start = Start::named(start, w).map_err(to_py_err)?;
        let inner = py
            .detach(|| CoreInstance::new(ps, mode, start))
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
    /// Number of start edges S_0.
    #[getter]
    fn n_start_edges(&self) -> usize {
        self.inner.graph().start.len()
    }
    /// The start edges S_0 (m x 2, int32, sorted).
    #[getter]
    fn start_edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        edges_to_array(py, &self.inner.graph().start)
    }
    /// Bytes held by the precomputation.
    #[getter]
    fn nbytes(&self) -> usize {
        self.inner.bytes()
    }

    /// Build `reps` ants with uniform trails (benchmark of BuildSolution_k).
    #[pyo3(signature = (reps, criterion, seed))]
    fn construct_ants(
        &self,
        py: Python<'_>,
        reps: usize,
        criterion: i64,
        seed: u64,
    ) -> PyResult<()> {
        let crit = Criterion::try_from(criterion).map_err(to_py_err)?;
        let inst = self.inner.clone();
        py.detach(move || inst.construct_uniform(reps, crit, seed));
        Ok(())
    }

    /// One ACO run with the resolved parameters `params` (a dict by the
    /// names of `mwt.solvers.aco`, the instance's `candidates` left out);
    /// `crate::protocol` for the progress callback and the result.
    #[pyo3(signature = (weight, seed, params, progress = None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        weight: &str,
        seed: u64,
        params: &Bound<'py, PyDict>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let w = Weight::parse(weight).map_err(to_py_err)?;
        if !self.inner.start().fits(w) {
            return Err(PyValueError::new_err(format!(
                "these start edges ({:?}) are not for the {weight} weight",
                self.inner.start()
            )));
        }
        let params = aco_params(params)?;
        let inst = self.inner.clone();
        let (outcome, interrupted) =
            run_observed(py, progress, |report| inst.run(&params, w, seed, report))?;
        outcome_dict(py, outcome, interrupted)
    }
}

/// Bytes of the all-pairs crossing table for n points (memory planning). Only
/// `candidates="all"` with `start="none"` (or start edges leaving more than a
/// third of the pairs free) builds it; the limit is `MAX_TABLE_BYTES`.
#[pyfunction]
pub fn crossing_table_bytes(n: usize) -> PyResult<usize> {
    if n < 3 {
        return Err(PyValueError::new_err(format!("n must be >= 3, got {n}")));
    }
    Ok(mwt_core::aco::crossing::CrossingTable::bytes_for(n))
}
