//! Binding of the independent validator: `_core.validate(points, edges) -> dict`.

use crate::convert::{edges_from_array, points_from_array};
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Check that `edges` (m x 2, int64) triangulate `points` (n x 2, float64)
/// with exact predicates. Returns a dict with keys `valid`, `n_points`,
/// `n_edges`, `expected_edges` and `problems` (list of str). Raises
/// ValueError for invalid points or out-of-range edge indices.
#[pyfunction]
pub fn validate<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    edges: PyReadonlyArray2<'py, i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let ps = points_from_array(&points)?;
    let es = edges_from_array(&edges, ps.len())?;
    let rep = py.detach(|| mwt_core::triangulation::validate::validate(&ps, &es));
    let d = PyDict::new(py);
    d.set_item("valid", rep.valid)?;
    d.set_item("n_points", rep.n_points)?;
    d.set_item("n_edges", rep.n_edges)?;
    d.set_item("expected_edges", rep.expected_edges)?;
    let problems: Vec<String> = rep.problems.iter().map(|p| p.to_string()).collect();
    d.set_item("problems", problems)?;
    Ok(d)
}
