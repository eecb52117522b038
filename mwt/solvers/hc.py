"""Solver ``"hc"``: hill climbing over edge flips to a local optimum, with
the first-, best- and random-improvement pivot rules (Rust core,
``mwt_core::flip_search::hill_climbing``). See docs/local_search.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.local_search import BUDGET, start
from mwt.solvers.params import ParamSpec, RustStruct
from mwt.solvers.progress import progress_callback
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


def run_hc(
    pts: np.ndarray, weight: str, seed: int | None, p: Any, progress: Any = None
) -> dict[str, Any]:
    """The solver core registered as ``"hc"``. ``vars(p)``, the fields as a dict (the
    binding reads a copy), costs far less than ``dataclasses.asdict`` on short runs."""
    with progress_callback(progress, desc="hc", unit="it") as callback:
        return _core.hc_solve(pts, weight, int(seed or 0), vars(p), progress=callback)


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
