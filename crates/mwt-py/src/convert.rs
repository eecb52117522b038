//! Type conversion between numpy arrays and mwt-core types.

use mwt_core::{Edge, MwtError, Point, PointSet};
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Core errors become ValueError with the core's message (what and where).
pub fn to_py_err(e: MwtError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An (n, 2) float64 array into a validated PointSet.
pub fn points_from_array(a: &PyReadonlyArray2<'_, f64>) -> PyResult<PointSet> {
    let shape = a.shape();
    if shape[1] != 2 {
        return Err(PyValueError::new_err(format!(
            "points must have shape (n, 2), got ({}, {})",
            shape[0], shape[1]
        )));
    }
    let v = a.as_array();
    let pts: Vec<Point> = v
        .rows()
        .into_iter()
        .map(|r| Point::new(r[0], r[1]))
        .collect();
    PointSet::new(pts).map_err(to_py_err)
}

/// An (m, 2) int32 or int64 array into edges, checking the indices against n.
/// Solvers return int32 edges: taking them as they are saves the caller a copy.
pub fn edges_from_any(a: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<Edge>> {
    if let Ok(e) = a.extract::<PyReadonlyArray2<'_, i32>>() {
        return edges_from_array(&e, n);
    }
    edges_from_array(&a.extract::<PyReadonlyArray2<'_, i64>>()?, n)
}

/// An (m, 2) integer array into edges, checking the indices against n.
pub fn edges_from_array<T>(a: &PyReadonlyArray2<'_, T>, n: usize) -> PyResult<Vec<Edge>>
where
    T: numpy::Element + Copy + Into<i64>,
{
    let shape = a.shape();
    if shape[1] != 2 && shape[0] != 0 {
        return Err(PyValueError::new_err(format!(
            "edges must have shape (m, 2), got ({}, {})",
            shape[0], shape[1]
        )));
    }
    let v = a.as_array();
    let mut out = Vec::with_capacity(shape[0]);
    for (k, r) in v.rows().into_iter().enumerate() {
        let (x, y): (i64, i64) = (r[0].into(), r[1].into());
        if x < 0 || y < 0 || x as u64 >= n as u64 || y as u64 >= n as u64 {
            return Err(to_py_err(MwtError::EdgeOutOfRange { k, a: x, b: y, n }));
        }
        if x == y {
            return Err(to_py_err(MwtError::DegenerateEdge { k, a: x as usize }));
        }
        out.push(Edge::new(x as u32, y as u32));
    }
    Ok(out)
}

/// Edges into an (m, 2) int32 array.
pub fn edges_to_array<'py>(py: Python<'py>, es: &[Edge]) -> Bound<'py, PyArray2<i32>> {
    let flat: Vec<i32> = es.iter().flat_map(|e| [e.0 as i32, e.1 as i32]).collect();
    numpy::ndarray::Array2::from_shape_vec((es.len(), 2), flat)
        .expect("edge array shape")
        .into_pyarray(py)
}
