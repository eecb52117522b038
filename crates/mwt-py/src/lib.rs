//! Thin PyO3 bindings: convert numpy arrays to core types, call mwt-core with
//! the GIL released, convert back. No algorithm logic lives here.

mod aco;
mod convert;
mod exact;
mod flip_search;
mod ga;
mod general_position;
mod greedy;
mod params;
mod protocol;
mod validate;

use convert::{edges_from_any, edges_to_array, points_from_array, to_py_err};
use mwt_core::geometry::{hull, weight};
use mwt_core::{PointSet, Weight};
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

/// Check a point array (n x 2, float64); raise ValueError naming the problem.
#[pyfunction]
fn check_points(points: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
    points_from_array(&points)?;
    Ok(())
}

/// Indices of the hull boundary points (collinear ones included), counter-clockwise.
#[pyfunction]
fn convex_hull(py: Python<'_>, points: PyReadonlyArray2<'_, f64>) -> PyResult<Vec<usize>> {
    let ps = points_from_array(&points)?;
    Ok(py.detach(|| hull::convex_hull(&ps)))
}

/// Total weight of `edges` (m x 2, int32 or int64; "euclidean" or "squared"),
/// compensated and order-independent.
#[pyfunction]
fn total_weight(
    py: Python<'_>,
    points: PyReadonlyArray2<'_, f64>,
    edges: &Bound<'_, PyAny>,
    weight: &str,
) -> PyResult<f64> {
    let ps = points_from_array(&points)?;
    let es = edges_from_any(edges, ps.len())?;
    let w = Weight::parse(weight).map_err(to_py_err)?;
    Ok(py.detach(|| weight::total_weight(ps.points(), &es, w)))
}

/// Delaunay triangulation edges (m x 2, int32).
#[pyfunction]
fn delaunay<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<i32>>> {
    let ps: PointSet = points_from_array(&points)?;
    let es = py
        .detach(|| mwt_core::triangulation::delaunay::delaunay(&ps))
        .map_err(to_py_err)?;
    Ok(edges_to_array(py, &es))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("COORD_MAX", mwt_core::geometry::points::COORD_MAX)?;
    m.add("COORD_MIN", mwt_core::geometry::points::COORD_MIN)?;
    m.add_function(wrap_pyfunction!(check_points, m)?)?;
    m.add_function(wrap_pyfunction!(convex_hull, m)?)?;
    m.add_function(wrap_pyfunction!(total_weight, m)?)?;
    m.add_function(wrap_pyfunction!(delaunay, m)?)?;
    m.add_function(wrap_pyfunction!(
        general_position::first_collinear_triple,
        m
    )?)?;
    m.add_function(wrap_pyfunction!(
        general_position::select_general_position,
        m
    )?)?;
    m.add_function(wrap_pyfunction!(validate::validate, m)?)?;
    m.add_function(wrap_pyfunction!(greedy::greedy, m)?)?;
    m.add_function(wrap_pyfunction!(ga::ga_solve, m)?)?;
    m.add_function(wrap_pyfunction!(flip_search::sa_solve, m)?)?;
    m.add_function(wrap_pyfunction!(flip_search::hc_solve, m)?)?;
    m.add_class::<aco::PyAcoInstance>()?;
    m.add_function(wrap_pyfunction!(aco::crossing_table_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(exact::exact_mwt, m)?)?;
    m.add_function(wrap_pyfunction!(exact::diamond_candidates, m)?)?;
    Ok(())
}
