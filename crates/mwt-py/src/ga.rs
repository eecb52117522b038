//! Binding of the GA (mwt_core::ga): converts the arguments, runs the core
//! with the GIL released (progress and Ctrl-C: `crate::protocol`), converts
//! the result.

use crate::params::Params;
use crate::protocol::observed_solver;
use mwt_core::ga::params::GaParams;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The core's parameter struct from the facade's dict (the same names, `C`,
/// `C1`, `C2`, `Pc`, `Pm` lower-cased).
fn ga_params(params: &Bound<'_, PyDict>) -> PyResult<GaParams> {
    let d = Params::new("ga", params)?;
    let p = GaParams {
        popsize: d.get("popsize")?,
        generations: d.get("generations")?,
        c: d.get("C")?,
        c1: d.get("C1")?,
        c2: d.get("C2")?,
        pc: d.get("Pc")?,
        pm: d.get("Pm")?,
        eps: d.get("eps")?,
        init: d.choice("init")?,
        init_flips: d.get("init_flips")?,
        selection: d.choice("selection")?,
        tournament_size: d.get("tournament_size")?,
        mutation: d.choice("mutation")?,
        local_search: d.choice("local_search")?,
        time_limit: d.get("time_limit")?,
        target_weight: d.get("target_weight")?,
        progress_every: d.get("progress_every")?,
    };
    d.finish()?;
    Ok(p)
}

observed_solver!(
    /// Run GMWT with the resolved parameters `params` (a dict by the names of
    /// `mwt.solvers.ga`). Returns the protocol's dict
    /// (`crate::protocol::outcome_dict`); the trace's row 0 is the initial
    /// population.
    ga_solve,
    ga_params,
    mwt_core::ga::run
);
