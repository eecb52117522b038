"""GMWT, the genetic algorithm of Qin, Wang & Gong (solver ``"ga"``).

The algorithm lives in Rust (``crates/mwt-core/src/ga``); this module holds
the parameter dataclass (defaults, ranges, ``check()``) and the thin call.
See ``docs/ga.md`` for the interpretation of the paper.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers import protocol
from mwt.solvers.progress import progress_callback
from mwt.solvers.registry import SolverSpec, register

INITS = ("random_insertion", "delaunay_flips", "greedy_noise")
SELECTIONS = ("random", "roulette", "linear_scaling", "rank", "tournament")
MUTATIONS = ("per_edge", "per_string")
LOCAL_SEARCHES = ("none", "flip")


def _unit(name: str, v: float) -> None:
    if not (isinstance(v, int | float) and 0.0 <= v <= 1.0):
        raise ValueError(f"{name} must be in [0, 1], got {v!r}")


def _choice(name: str, v: str, allowed: tuple[str, ...]) -> None:
    if v not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(allowed)}; got {v!r}")


@dataclass
class GaParams:
    """Parameters of GMWT (paper §2, §5).

    Attributes:
        popsize: PopuSize, >= 2 (paper: 30-60).
        generations: maximal number of generations, >= 1.
        C: adaptive constant, sets C1 = C2 (§5.2; paper: 0.1-0.5, 0.4 best), in [0, 1].
        C1: crossover adaptive constant; overrides C when given.
        C2: mutation adaptive constant; overrides C when given.
        Pc: initial crossover probability in [0, 1] (paper: 0.5-0.6).
        Pm: initial mutation probability in [0, 1] (paper: 0.001-0.1).
        eps: stop when (f_max - f_min) <= eps * |f_max| (§2.6.2); None disables.
        init: random_insertion | delaunay_flips | greedy_noise.
        init_flips: random flips per string for the flip-based inits
            (None = 2 x the number of edges).
        selection: random (Algorithm 2) | roulette | linear_scaling | rank | tournament.
        tournament_size: for selection="tournament", in [1, popsize].
        mutation: per_edge (P_dm per interior edge) | per_string.
        local_search: none | flip (flip descent on every offspring).
        time_limit: wall-clock budget in seconds (> 0) or None.
        target_weight: stop once the best weight is <= this, or None.
    """

    popsize: int = 50
    generations: int = 2000
    C: float = 0.4
    C1: float | None = None
    C2: float | None = None
    Pc: float = 0.55
    Pm: float = 0.01
    eps: float | None = None
    init: str = "random_insertion"
    init_flips: int | None = None
    selection: str = "random"
    tournament_size: int = 2
    mutation: str = "per_edge"
    local_search: str = "none"
    time_limit: float | None = None
    target_weight: float | None = None

    def check(self) -> None:
        """Raise ValueError naming the first out-of-range field and its range."""
        if not isinstance(self.popsize, int) or self.popsize < 2:
            raise ValueError(f"popsize must be an integer >= 2, got {self.popsize!r}")
        if not isinstance(self.generations, int) or self.generations < 1:
            raise ValueError(f"generations must be an integer >= 1, got {self.generations!r}")
        _unit("C", self.C)
        for name in ("C1", "C2"):
            v = getattr(self, name)
            if v is not None:
                _unit(name, v)
        _unit("Pc", self.Pc)
        _unit("Pm", self.Pm)
        if self.eps is not None and not (
            isinstance(self.eps, int | float) and self.eps >= 0 and math.isfinite(self.eps)
        ):
            raise ValueError(f"eps must be a finite number >= 0 or None, got {self.eps!r}")
        _choice("init", self.init, INITS)
        if self.init_flips is not None and (
            not isinstance(self.init_flips, int) or self.init_flips < 0
        ):
            raise ValueError(f"init_flips must be an integer >= 0 or None, got {self.init_flips!r}")
        _choice("selection", self.selection, SELECTIONS)
        if not isinstance(self.tournament_size, int) or not (
            1 <= self.tournament_size <= self.popsize
        ):
            raise ValueError(
                f"tournament_size must be an integer in [1, popsize={self.popsize}], "
                f"got {self.tournament_size!r}"
            )
        _choice("mutation", self.mutation, MUTATIONS)
        _choice("local_search", self.local_search, LOCAL_SEARCHES)
        if self.time_limit is not None and not (
            isinstance(self.time_limit, int | float) and self.time_limit > 0
        ):
            raise ValueError(f"time_limit must be > 0 seconds or None, got {self.time_limit!r}")
        if self.target_weight is not None and (
            not isinstance(self.target_weight, int | float) or math.isnan(self.target_weight)
        ):
            raise ValueError(f"target_weight must be a number or None, got {self.target_weight!r}")

    @property
    def c1(self) -> float:
        return self.C if self.C1 is None else self.C1

    @property
    def c2(self) -> float:
        return self.C if self.C2 is None else self.C2


def run_ga(
    pts: np.ndarray, weight: str, seed: int | None, p: GaParams, progress: Any = None
) -> dict[str, Any]:
    """The solver core registered as ``"ga"``."""
    with progress_callback(progress, desc="ga", unit="gen") as callback:
        out = _core.ga_solve(
            pts,
            weight,
            int(seed or 0),
            popsize=p.popsize,
            generations=p.generations,
            c1=float(p.c1),
            c2=float(p.c2),
            pc=float(p.Pc),
            pm=float(p.Pm),
            eps=p.eps,
            init=p.init,
            init_flips=p.init_flips,
            selection=p.selection,
            tournament_size=p.tournament_size,
            mutation=p.mutation,
            local_search=p.local_search,
            time_limit=p.time_limit,
            target_weight=p.target_weight,
            progress=callback,
        )
    t = out["trace"]
    return {
        "edges": out["edges"],
        # Row 0 is the initial population (generation 0). With the elitist rule
        # (section 2.3) the population's best is the best so far.
        "trace": protocol.trace(
            iteration=np.arange(len(t["best_weight"])),
            evaluations=t["evaluations"],
            seconds=t["seconds"],
            best=np.minimum.accumulate(t["best_weight"]),
            population_mean=t["mean_weight"],
            population_worst=t["worst_weight"],
            crossovers=t["crossovers"],
            mutations=t["mutations"],
        ),
        "evaluations": out["evaluations"],
        "info": {
            "stop_reason": protocol.stop_reason(str(out["stop"])),
            "iterations": int(out["generations"]),
            "memory_bytes": out["memory_bytes"],
            "core_weight": out["weight"],
        },
    }


register(
    SolverSpec("ga", GaParams, run_ga, True, "GMWT genetic algorithm (Qin, Wang & Gong)", version=1)
)
