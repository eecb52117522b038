"""Solver ``"hc"``: hill climbing over edge flips to a local optimum, with
the first-, best- and random-improvement pivot rules (Rust core,
``mwt_core::flip_search::hill_climbing``). See docs/local_search.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.local_search import budget_kwargs, check_budget, choice, core_seed, result
from mwt.solvers.progress import progress_callback
from mwt.solvers.registry import SolverSpec, register

VARIANTS = ("first", "best", "random")


@dataclass
class HcParams:
    """Parameters of hill climbing (docs/local_search.md).

    Attributes:
        start: start triangulation, ``"delaunay"``, ``"greedy"`` or ``"random"``
            (random-order insertion, n <= 20,000).
        variant: pivot rule: ``"first"`` (passes in a random order per pass,
            each improving flip made when met), ``"best"`` (steepest: the
            largest decrease), ``"random"`` (uniform among the improving flips).
        max_evaluations: optional budget of flip evaluations (>= 1); without
            it the run ends at a local optimum.
        time_limit: optional wall-clock budget in seconds (> 0).
        target_weight: optional stop once the best weight is <= this.
        progress_every: iterations (passes, or blocks of m evaluations)
            between progress callbacks (>= 1).
    """

    start: str = "delaunay"
    variant: str = "first"
    max_evaluations: int | None = None
    time_limit: float | None = None
    target_weight: float | None = None
    progress_every: int = 1

    def check(self) -> None:
        """Raise ValueError naming the first out-of-range field and its range."""
        choice("variant", self.variant, VARIANTS)
        check_budget(self)


def run_hc(
    pts: np.ndarray, weight: str, seed: int | None, p: HcParams, progress: Any = None
) -> dict[str, Any]:
    """The solver core registered as ``"hc"``."""
    with progress_callback(progress, desc="hc", unit="it") as callback:
        out = _core.hc_solve(
            pts, weight, core_seed(seed), variant=p.variant, progress=callback, **budget_kwargs(p)
        )
    return result(out)


register(SolverSpec("hc", HcParams, run_hc, True, "hill climbing over edge flips", version=1))
