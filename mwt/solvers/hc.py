"""Solver ``"hc"``: hill climbing over edge flips to a local optimum, with
the first-, best- and random-improvement pivot rules (Rust core,
``mwt_core::flip_search::hill_climbing``). See docs/local_search.md.
"""

from __future__ import annotations

from mwt import _core
from mwt.solvers.local_search import BUDGET, core_runner, start
from mwt.solvers.params import ParamSpec, RustStruct
from mwt.solvers.registry import SolverSpec, register

PARAMS = (
    start("delaunay"),
    ParamSpec(
        "variant",
        str,
        "first",
        choices=("first", "best", "random"),
        doc="pivot rule: first improvement (random order per pass), best (steepest), random",
    ),
    *BUDGET,
)


run_hc = core_runner("hc", _core.hc_solve, unit="it", module=__name__)


SPEC = register(
    SolverSpec(
        "hc",
        PARAMS,
        run_hc,
        True,
        "hill climbing over edge flips",
        version=1,
        rust=RustStruct(
            "crates/mwt-core/src/flip_search/hill_climbing_defaults.rs", "HillClimbingParams"
        ),
    )
)
HcParams = SPEC.params_type
