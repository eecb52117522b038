"""Solver ``"sa"``: simulated annealing over edge flips with the geometric
cooling schedule (Rust core, ``mwt_core::flip_search::annealing``). See
docs/local_search.md for the algorithm, the parameters and measured figures.
"""

from __future__ import annotations

from mwt import _core
from mwt.solvers.local_search import BUDGET, core_runner, start
from mwt.solvers.params import ParamSpec, RustStruct, common
from mwt.solvers.registry import SolverSpec, register

PARAMS = (
    start("random"),
    ParamSpec(
        "t0",
        float,
        None,
        low=0.0,
        optional=True,
        symbol="T_0",
        unit="weight",
        tunable=False,
        doc="initial temperature in the run's weight unit; null: from p0; 0: a descent",
    ),
    ParamSpec(
        "p0",
        float,
        0.5,
        low=0.0,
        high=1.0,
        low_open=True,
        high_open=True,
        symbol="p_0",
        doc="acceptance probability of the mean uphill flip at T_0 (when t0 is null)",
    ),
    ParamSpec(
        "alpha",
        float,
        0.95,
        low=0.0,
        high=1.0,
        low_open=True,
        high_open=True,
        symbol="α",
        doc="cooling factor, T_{k+1} = α T_k",
    ),
    ParamSpec(
        "sweeps",
        float,
        1.0,
        low=0.0,
        low_open=True,
        log=True,
        symbol="L/m",
        doc="moves per temperature step, in multiples of the number of interior edges m",
    ),
    ParamSpec(
        "t_final_ratio",
        float,
        1e-3,
        low=0.0,
        high=1.0,
        low_open=True,
        high_open=True,
        log=True,
        symbol="T_K/T_0",
        doc="the last temperature is the last T_k >= t_final_ratio T_0",
    ),
    common("stagnation", doc="stop after this many temperature steps without a new best"),
    *BUDGET,
)


run_sa = core_runner("sa", _core.sa_solve, unit="T", module=__name__)


SPEC = register(
    SolverSpec(
        "sa",
        PARAMS,
        run_sa,
        True,
        "simulated annealing over edge flips",
        version=1,
        rust=RustStruct("crates/mwt-core/src/flip_search/annealing_defaults.rs", "AnnealingParams"),
    )
)
SaParams = SPEC.params_type
