//! Bindings of the exact solver and the diamond-test candidates.

use crate::convert::{edges_to_array, points_from_array, to_py_err};
use mwt_core::exact::candidates::CandidateMode;
use mwt_core::exact::{solve_exact, ExactOptions};
use mwt_core::Weight;
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Diamond-test candidate edges (m x 2, int32), hull edges included.
#[pyfunction]
pub fn diamond_candidates<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<i32>>> {
    let ps = points_from_array(&points)?;
    let es = py.detach(|| mwt_core::exact::diamond::diamond_candidates(&ps));
    Ok(edges_to_array(py, &es))
}

/// Exact MWT: (edges m x 2 int32, certificate dict).
#[pyfunction]
#[pyo3(signature = (points, weight, time_limit=None, candidates="auto", threads=0))]
pub fn exact_mwt<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    weight: &str,
    time_limit: Option<f64>,
    candidates: &str,
    threads: usize,
) -> PyResult<(Bound<'py, PyArray2<i32>>, Bound<'py, PyDict>)> {
    let ps = points_from_array(&points)?;
    let w = Weight::parse(weight).map_err(to_py_err)?;
    let mode = CandidateMode::parse(candidates).map_err(to_py_err)?;
    let opt = ExactOptions {
        time_limit,
        candidates: mode,
        threads,
    };
    let sol = py.detach(|| solve_exact(&ps, w, &opt)).map_err(to_py_err)?;
    let c = &sol.certificate;
    let d = PyDict::new(py);
    d.set_item("optimal", c.optimal)?;
    d.set_item("weight", c.weight)?;
    d.set_item("lower_bound", c.lower_bound)?;
    d.set_item("gap", c.gap)?;
    d.set_item("candidate_edges", c.candidate_edges)?;
    d.set_item("empty_triangles", c.empty_triangles)?;
    d.set_item("alive_edges", c.alive_edges)?;
    d.set_item("skeleton_edges", c.skeleton_edges)?;
    d.set_item("triangle_faces", c.triangle_faces)?;
    d.set_item("simple_faces", c.simple_faces)?;
    d.set_item("nonsimple_faces", c.nonsimple_faces)?;
    d.set_item("largest_face", c.largest_face)?;
    d.set_item("lmt_checks", c.lmt_checks)?;
    let details: Vec<Bound<'py, PyDict>> = c
        .nonsimple_details
        .iter()
        .map(|&(comps, opt_edges, leaves, pruned, optimal)| {
            let f = PyDict::new(py);
            f.set_item("method", "branch_and_bound")?;
            f.set_item("components", comps)?;
            f.set_item("possible_edges", opt_edges)?;
            f.set_item("leaves", leaves)?;
            f.set_item("pruned", pruned)?;
            f.set_item("optimal", optimal)?;
            Ok(f)
        })
        .collect::<PyResult<_>>()?;
    d.set_item("nonsimple_details", details)?;
    d.set_item("seconds_candidates", c.seconds[0])?;
    d.set_item("seconds_triangles", c.seconds[1])?;
    d.set_item("seconds_skeleton", c.seconds[2])?;
    d.set_item("seconds_faces", c.seconds[3])?;
    d.set_item("skeleton", edges_to_array(py, &sol.skeleton))?;
    Ok((edges_to_array(py, &sol.edges), d))
}
