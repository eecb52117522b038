//! The binding side of the solver protocol (`mwt_core::protocol`), shared by
//! every iterative solver: the one progress callback, the one conversion
//! of an `Outcome` into the dict `mwt.solvers` builds its `Result` from, and
//! the body of a `<solver>_solve(points, weight, seed, params, progress)`.

use crate::convert::{edges_to_array, points_from_array, to_py_err};
use mwt_core::protocol::{Column, Outcome, Progress, Status, Value};
use mwt_core::{MwtResult, PointSet, Weight};
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Run `solve` with the GIL released, handing it the progress callback of
/// the protocol: at each report it takes the GIL, looks for Ctrl-C, then
/// calls the Python `progress(done, total, best)` if one is given (a false
/// return stops the run; None or no return goes on). Ctrl-C stops the run
/// too (the second value is then true); an exception raised by `progress`
/// stops it and propagates.
pub fn run_observed<T: Send>(
    py: Python<'_>,
    progress: Option<Py<PyAny>>,
    solve: impl FnOnce(&mut dyn FnMut(Status) -> bool) -> T + Send,
) -> PyResult<(T, bool)> {
    let mut failure: Option<PyErr> = None;
    let mut interrupted = false;
    let value = py.detach(|| {
        let mut report = |s: Status| -> bool {
            Python::attach(|py| {
                if let Err(e) = py.check_signals() {
                    if e.is_instance_of::<PyKeyboardInterrupt>(py) {
                        interrupted = true;
                    } else {
                        failure = Some(e);
                    }
                    return false;
                }
                let Some(cb) = &progress else { return true };
                let go_on = cb
                    .call1(py, (s.iteration, s.iterations, s.best))
                    .and_then(|r| Ok(r.is_none(py) || r.is_truthy(py)?));
                go_on.unwrap_or_else(|e| {
                    failure = Some(e);
                    false
                })
            })
        };
        solve(&mut report)
    });
    match failure {
        Some(e) => Err(e),
        None => Ok((value, interrupted)),
    }
}

fn column<'py>(py: Python<'py>, c: Column) -> Bound<'py, PyAny> {
    match c {
        Column::F64(v) => v.into_pyarray(py).into_any(),
        Column::U64(v) => integers(v).into_pyarray(py).into_any(),
    }
}

fn integers(v: Vec<u64>) -> Vec<i64> {
    v.into_iter().map(|x| x as i64).collect()
}

/// `{"edges", "weight", "evaluations", "trace": {iteration, evaluations,
/// seconds, best, <extras>}, "info": {stop_reason, iterations, <extras>},
/// "interrupted"}`.
pub fn outcome_dict<'py>(
    py: Python<'py>,
    o: Outcome,
    interrupted: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let t = o.trace;
    let trace = PyDict::new(py);
    trace.set_item("iteration", integers(t.iteration).into_pyarray(py))?;
    trace.set_item("evaluations", integers(t.evaluations).into_pyarray(py))?;
    trace.set_item("seconds", t.seconds.into_pyarray(py))?;
    trace.set_item("best", t.best.into_pyarray(py))?;
    for (name, c) in t.extras {
        trace.set_item(name, column(py, c))?;
    }
    let info = PyDict::new(py);
    info.set_item("stop_reason", o.stop_reason.name())?;
    info.set_item("iterations", o.iterations)?;
    for (name, v) in o.info {
        match v {
            Value::U64(x) => info.set_item(name, x)?,
            Value::F64(x) => info.set_item(name, x)?,
        }
    }
    let d = PyDict::new(py);
    d.set_item("edges", edges_to_array(py, &o.edges))?;
    d.set_item("weight", o.weight)?;
    d.set_item("evaluations", o.evaluations)?;
    d.set_item("trace", trace)?;
    d.set_item("info", info)?;
    d.set_item("interrupted", interrupted)?;
    Ok(d)
}

/// A `<solver>_solve(points, weight, seed, params, progress)` binding: the
/// points and the weight converted, the core's parameter struct `read` from
/// the facade's dict, `run` with the GIL released under [`run_observed`],
/// the protocol's dict ([`outcome_dict`]).
pub fn solve<'py, P: Sync>(
    py: Python<'py>,
    points: &PyReadonlyArray2<'py, f64>,
    weight: &str,
    params: &Bound<'py, PyDict>,
    read: fn(&Bound<'py, PyDict>) -> PyResult<P>,
    progress: Option<Py<PyAny>>,
    run: impl FnOnce(&PointSet, Weight, &P, Progress) -> MwtResult<Outcome> + Send,
) -> PyResult<Bound<'py, PyDict>> {
    let ps = points_from_array(points)?;
    let w = Weight::parse(weight).map_err(to_py_err)?;
    let params = read(params)?;
    let (outcome, interrupted) = run_observed(py, progress, |report| run(&ps, w, &params, report))?;
    outcome_dict(py, outcome.map_err(to_py_err)?, interrupted)
}

/// Defines `#[pyfunction] <name>(points, weight, seed, params, progress=None)`,
/// the one signature of every iterative solver's binding: `read` turns the
/// facade's dict into the core's parameter struct, `run(points, weight, seed,
/// params, report)` is the core entry point; the body is [`solve`].
macro_rules! observed_solver {
    ($(#[$doc:meta])* $name:ident, $read:path, $run:path) => {
        $(#[$doc])*
        #[pyfunction]
        #[pyo3(signature = (points, weight, seed, params, progress=None))]
        pub fn $name<'py>(
            py: Python<'py>,
            points: numpy::PyReadonlyArray2<'py, f64>,
            weight: &str,
            seed: u64,
            params: &Bound<'py, pyo3::types::PyDict>,
            progress: Option<Py<PyAny>>,
        ) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
            $crate::protocol::solve(py, &points, weight, params, $read, progress, |ps, w, p, report| {
                $run(ps, w, seed, p, report)
            })
        }
    };
}
pub(crate) use observed_solver;
