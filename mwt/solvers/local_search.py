"""What the two flip-based local searches (``"sa"``, ``"hc"``) share: the
declarations of the start and of the budget. The algorithms are in Rust
(``crates/mwt-core/src/flip_search``); see docs/local_search.md."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from mwt.solvers.params import ParamSpec, common
from mwt.solvers.progress import progress_callback

#: Start triangulations: Delaunay, greedy, or a random-order insertion.
STARTS = ("delaunay", "greedy", "random")


def start(default: str) -> ParamSpec:
    return ParamSpec(
        "start",
        str,
        default,
        choices=STARTS,
        doc="start triangulation: Delaunay, greedy, or random-order insertion (n <= 20,000)",
    )


#: The budget parameters of both searches (the core's ``protocol::Budget``).
BUDGET = (
    ParamSpec(
        "max_evaluations",
        int,
        None,
        low=1,
        optional=True,
        tunable=False,
        doc="stop after this many flip evaluations",
    ),
    common("time_limit"),
    common("target_weight"),
    common("progress_every", default=1),
)


def core_runner(
    name: str, core: Callable[..., dict[str, Any]], unit: str, module: str
) -> Callable[..., Any]:
    """The solver core registered as ``name``: ``core`` is its binding
    (``_core.sa_solve``, ``_core.hc_solve``), ``unit`` the progress bar's unit,
    ``module`` the solver's module (where its parameters are declared).
    ``vars(p)``, the fields as a dict (the binding reads a copy), costs far
    less than ``dataclasses.asdict`` on short runs."""

    def run(
        pts: np.ndarray, weight: str, seed: int | None, p: Any, progress: Any = None
    ) -> dict[str, Any]:
        with progress_callback(progress, desc=name, unit=unit) as callback:
            return core(pts, weight, int(seed or 0), vars(p), progress=callback)

    run.__name__ = run.__qualname__ = f"run_{name}"
    run.__module__ = module
    return run
