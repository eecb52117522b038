//! Binding of the flip searches (mwt_core::flip_search): simulated
//! annealing and hill climbing. Each reads the core's parameter struct from
//! the facade's dict and runs the core with the GIL released, returning the
//! protocol's dict (`crate::protocol::solve`: progress, Ctrl-C, the result).

use crate::params::Params;
use crate::protocol::observed_solver;
use mwt_core::flip_search::{
    hill_climbing, simulated_annealing, AnnealingParams, HillClimbingParams,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// SA's parameter struct from the facade's dict (`mwt.solvers.sa`).
fn sa_params(params: &Bound<'_, PyDict>) -> PyResult<AnnealingParams> {
    let d = Params::new("sa", params)?;
    let p = AnnealingParams {
        start: d.choice("start")?,
        t0: d.get("t0")?,
        p0: d.get("p0")?,
        alpha: d.get("alpha")?,
        sweeps: d.get("sweeps")?,
        t_final_ratio: d.get("t_final_ratio")?,
        stagnation: d.get("stagnation")?,
        max_evaluations: d.get("max_evaluations")?,
        time_limit: d.get("time_limit")?,
        target_weight: d.get("target_weight")?,
        progress_every: d.get("progress_every")?,
    };
    d.finish()?;
    Ok(p)
}

/// Hill climbing's parameter struct from the facade's dict (`mwt.solvers.hc`).
fn hc_params(params: &Bound<'_, PyDict>) -> PyResult<HillClimbingParams> {
    let d = Params::new("hc", params)?;
    let p = HillClimbingParams {
        start: d.choice("start")?,
        variant: d.choice("variant")?,
        max_evaluations: d.get("max_evaluations")?,
        time_limit: d.get("time_limit")?,
        target_weight: d.get("target_weight")?,
        progress_every: d.get("progress_every")?,
    };
    d.finish()?;
    Ok(p)
}

observed_solver!(
    /// Simulated annealing with the resolved parameters `params` (a dict by the
    /// names of `mwt.solvers.sa`). Returns the protocol's dict
    /// (`crate::protocol::outcome_dict`).
    sa_solve,
    sa_params,
    simulated_annealing
);

observed_solver!(
    /// Hill climbing with the resolved parameters `params` (a dict by the names
    /// of `mwt.solvers.hc`). Returns the protocol's dict.
    hc_solve,
    hc_params,
    hill_climbing
);
