//! The resolved parameters of a run, as `mwt.solvers` passes them: a dict by
//! the declared names (`mwt/solvers/<solver>.py`), already checked there.
//! Reading converts types only; a name the binding does not read, or one it
//! misses, is an error (the declaration and the core struct disagree).

use mwt_core::MwtError;
use pyo3::conversion::FromPyObjectOwned;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::str::FromStr;

pub struct Params<'py> {
    solver: &'static str,
    dict: Bound<'py, PyDict>,
}

impl<'py> Params<'py> {
    /// A copy of `dict`, read (and emptied) field by field.
    pub fn new(solver: &'static str, dict: &Bound<'py, PyDict>) -> PyResult<Self> {
        Ok(Params {
            solver,
            dict: dict.copy()?,
        })
    }

    /// The value of `name`, converted to `T`.
    pub fn get<T: FromPyObjectOwned<'py>>(&self, name: &str) -> PyResult<T> {
        let Some(v) = self.dict.get_item(name)? else {
            return Err(PyValueError::new_err(format!(
                "{}: parameter '{name}' was not passed to the binding (declaration and core disagree)",
                self.solver
            )));
        };
        self.dict.del_item(name)?;
        v.extract::<T>().map_err(|e| {
            let e: PyErr = e.into();
            PyValueError::new_err(format!("{}: parameter '{name}': {e}", self.solver))
        })
    }

    /// A named choice (`"inverse_distance"`) as the core's enum.
    pub fn choice<T: FromStr<Err = MwtError>>(&self, name: &str) -> PyResult<T> {
        let s: String = self.get(name)?;
        s.parse().map_err(crate::convert::to_py_err)
    }

    /// An integer choice (`criterion = 1`) as the core's enum.
    pub fn numbered<T: TryFrom<i64, Error = MwtError>>(&self, name: &str) -> PyResult<T> {
        T::try_from(self.get::<i64>(name)?).map_err(crate::convert::to_py_err)
    }

    /// Every parameter was read.
    pub fn finish(self) -> PyResult<()> {
        if self.dict.is_empty() {
            return Ok(());
        }
        let left: Vec<String> = self.dict.keys().iter().map(|k| k.to_string()).collect();
        Err(PyValueError::new_err(format!(
            "{}: the binding does not know parameter(s) {} (declaration and core disagree)",
            self.solver,
            left.join(", ")
        )))
    }
}
