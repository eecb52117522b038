//! Bindings of `mwt_core::geometry::general_position`: the collinear-triple check and
//! the generators' rejection filter.

use crate::convert::to_py_err;
use mwt_core::geometry::general_position;
use mwt_core::Point;
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// An (n, 2) float64 array as points, without the PointSet checks.
fn raw_points(a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<Point>> {
    let shape = a.shape();
    if shape[1] != 2 {
        return Err(PyValueError::new_err(format!(
            "points must have shape (n, 2), got ({}, {})",
            shape[0], shape[1]
        )));
    }
    Ok(a.as_array()
        .rows()
        .into_iter()
        .map(|r| Point::new(r[0], r[1]))
        .collect())
}

/// A collinear triple (i, j, k), i < j < k, with the smallest i, or None.
#[pyfunction]
pub fn first_collinear_triple(
    py: Python<'_>,
    points: PyReadonlyArray2<'_, f64>,
) -> PyResult<Option<(usize, usize, usize)>> {
    let pts = raw_points(&points)?;
    py.detach(|| general_position::first_collinear_triple(&pts))
        .map_err(to_py_err)
}

/// Indices of the candidates accepted in order (no duplicate, and with
/// `reject_collinear` no collinear triple), at most `n` of them.
#[pyfunction]
pub fn select_general_position(
    py: Python<'_>,
    candidates: PyReadonlyArray2<'_, f64>,
    n: usize,
    reject_collinear: bool,
) -> PyResult<Vec<usize>> {
    let pts = raw_points(&candidates)?;
    py.detach(|| general_position::select_general_position(&pts, n, reject_collinear))
        .map_err(to_py_err)
}
