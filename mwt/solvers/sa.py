"""Solver ``"sa"``: simulated annealing over edge flips with the geometric
cooling schedule (Rust core, ``mwt_core::flip_search::annealing``). See
docs/local_search.md for the algorithm, the parameters and measured figures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.local_search import (
    budget_kwargs,
    check_budget,
    core_seed,
    integer,
    number,
    result,
)
from mwt.solvers.progress import progress_callback
from mwt.solvers.registry import SolverSpec, register


@dataclass
class SaParams:
    """Parameters of simulated annealing (docs/local_search.md).

    Attributes:
        start: start triangulation, ``"delaunay"``, ``"greedy"`` or ``"random"``
            (random-order insertion, n <= 20,000).
        t0: initial temperature T_0 >= 0 in the run's weight unit; None
            derives it from ``p0``; 0 makes the run a random-sampling descent.
        p0: initial acceptance probability in (0, 1): T_0 = -mean(delta) / ln(p0)
            over 100 random legal uphill flips of the start (used when t0 is None).
        alpha: cooling factor in (0, 1), T_{k+1} = alpha * T_k.
        sweeps: moves per temperature step as a multiple of the number of
            interior edges m (> 0).
        t_final_ratio: the schedule's last temperature is the last
            T_k >= t_final_ratio * T_0, in (0, 1); with alpha it fixes the
            number of temperature steps, floor(ln(ratio) / ln(alpha)) + 1.
        stagnation: optional stop after this many temperature steps (>= 1)
            without a new best.
        max_evaluations: optional budget of flip evaluations (>= 1).
        time_limit: optional wall-clock budget in seconds (> 0); breaks
            reproducibility when it triggers.
        target_weight: optional stop once the best weight is <= this.
        progress_every: temperature steps between progress callbacks (>= 1).
    """

    start: str = "random"
    t0: float | None = None
    p0: float = 0.5
    alpha: float = 0.95
    sweeps: float = 1.0
    t_final_ratio: float = 1e-3
    stagnation: int | None = None
    max_evaluations: int | None = None
    time_limit: float | None = None
    target_weight: float | None = None
    progress_every: int = 1

    def check(self) -> None:
        """Raise ValueError naming the first out-of-range field and its range."""
        check_budget(self)
        if self.t0 is not None:
            t0 = number("t0", self.t0)
            if not (math.isfinite(t0) and t0 >= 0):
                raise ValueError(f"t0 must be None or a finite number >= 0, got {self.t0!r}")
        for name in ("p0", "alpha", "t_final_ratio"):
            v = number(name, getattr(self, name))
            if not 0 < v < 1:
                raise ValueError(f"{name} must be in (0, 1), got {v!r}")
        sweeps = number("sweeps", self.sweeps)
        if not (math.isfinite(sweeps) and sweeps > 0):
            raise ValueError(f"sweeps must be a finite number > 0, got {self.sweeps!r}")
        if self.stagnation is not None and integer("stagnation", self.stagnation) < 1:
            raise ValueError(f"stagnation must be None or an integer >= 1, got {self.stagnation!r}")


def run_sa(
    pts: np.ndarray, weight: str, seed: int | None, p: SaParams, progress: Any = None
) -> dict[str, Any]:
    """The solver core registered as ``"sa"``."""
    with progress_callback(progress, desc="sa", unit="T") as callback:
        out = _core.sa_solve(
            pts,
            weight,
            core_seed(seed),
            t0=None if p.t0 is None else float(p.t0),
            p0=float(p.p0),
            alpha=float(p.alpha),
            sweeps=float(p.sweeps),
            t_final_ratio=float(p.t_final_ratio),
            stagnation=None if p.stagnation is None else int(p.stagnation),
            progress=callback,
            **budget_kwargs(p),
        )
    return result(
        out,
        (
            "t0",
            "temperature_steps",
            "moves_per_temperature",
            "accepted_uphill",
            "rejected",
            "illegal",
        ),
    )


register(SolverSpec("sa", SaParams, run_sa, True, "simulated annealing over edge flips", version=1))
