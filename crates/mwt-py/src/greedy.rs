//! Binding of the greedy triangulation: `_core.greedy(points) -> int32[m, 2]`.

use crate::convert::{edges_to_array, points_from_array};
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

/// Greedy triangulation edges (m x 2, int32, sorted by index pair): shortest
/// pair first (exact squared length, ties by index pair), kept unless it
/// crosses or touches a kept edge.
#[pyfunction]
pub fn greedy<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<i32>>> {
    let ps = points_from_array(&points)?;
    let es = py.detach(|| mwt_core::triangulation::greedy::greedy(&ps));
    Ok(edges_to_array(py, &es))
}
