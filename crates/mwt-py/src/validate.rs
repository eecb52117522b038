//! Binding of the independent validator: `_core.validate(points, edges) -> dict`.

use crate::convert::{edges_from_any, points_from_array, to_py_err};
use mwt_core::geometry::weight;
use mwt_core::Weight;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Check that `edges` (m x 2, int32 or int64) triangulate `points` (n x 2,
/// float64) with exact predicates. Returns a dict with keys `valid`,
/// `n_points`, `n_edges`, `expected_edges` and `problems` (list of str), and
/// with `weight` ("euclidean" or "squared") also `total_weight`, the edges'
/// total weight (as `total_weight` computes it: one call where a run needs
/// both). Raises ValueError for invalid points or out-of-range edge indices.
#[pyfunction]
#[pyo3(signature = (points, edges, weight=None))]
pub fn validate<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    edges: &Bound<'py, PyAny>,
    weight: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let ps = points_from_array(&points)?;
    let es = edges_from_any(edges, ps.len())?;
    let w = weight.map(Weight::parse).transpose().map_err(to_py_err)?;
    // One release of the GIL for both (each release and re-acquire costs).
    let (rep, total) = py.detach(|| {
        let rep = mwt_core::triangulation::validate::validate(&ps, &es);
        (rep, w.map(|w| weight::total_weight(ps.points(), &es, w)))
    });
    let d = PyDict::new(py);
    d.set_item("valid", rep.valid)?;
    d.set_item("n_points", rep.n_points)?;
    d.set_item("n_edges", rep.n_edges)?;
    d.set_item("expected_edges", rep.expected_edges)?;
    let problems: Vec<String> = rep.problems.iter().map(|p| p.to_string()).collect();
    d.set_item("problems", problems)?;
    if let Some(total) = total {
        d.set_item("total_weight", total)?;
    }
    Ok(d)
}
