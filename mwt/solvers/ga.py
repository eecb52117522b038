"""GMWT, the genetic algorithm of Qin, Wang & Gong (solver ``"ga"``).

The algorithm lives in Rust (``crates/mwt-core/src/ga``); this module holds
the parameter declaration and the thin call. See ``docs/ga.md`` for the
interpretation of the paper and docs/parameters.md for the parameters.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.params import ParamSpec, RustStruct, common
from mwt.solvers.progress import progress_callback
from mwt.solvers.registry import SolverSpec, register

#: Ranges the paper uses (section 5): PopuSize 30-60, C 0.1-0.5 (0.4 best,
#: C1 = C2 = C), Pc 0.5-0.6, Pm 0.001-0.1; the defaults are their middle.
PARAMS = (
    ParamSpec("popsize", int, 50, low=2, symbol="PopuSize", doc="population size"),
    ParamSpec(
        "generations",
        int,
        2000,
        low=1,
        tunable=False,
        doc="generations at most (the iteration budget)",
    ),
    ParamSpec(
        "C",
        float,
        0.4,
        low=0.0,
        high=1.0,
        symbol="C",
        doc="adaptive constant; C1 = C2 = C unless they are given (§5.2)",
    ),
    ParamSpec(
        "C1",
        float,
        None,
        low=0.0,
        high=1.0,
        optional=True,
        symbol="C1",
        doc="adaptive constant of the crossover probability P_dc (§2.4.1); null: C",
    ),
    ParamSpec(
        "C2",
        float,
        None,
        low=0.0,
        high=1.0,
        optional=True,
        symbol="C2",
        doc="adaptive constant of the mutation probability P_dm (§2.5); null: C",
    ),
    ParamSpec(
        "Pc", float, 0.55, low=0.0, high=1.0, symbol="P_c", doc="initial crossover probability"
    ),
    ParamSpec(
        "Pm",
        float,
        0.01,
        low=0.0,
        high=1.0,
        log=True,
        symbol="P_m",
        doc="initial mutation probability",
    ),
    ParamSpec(
        "eps",
        float,
        None,
        low=0.0,
        optional=True,
        tunable=False,
        symbol="ε",
        doc="stop when (f_max - f_min) <= ε·|f_max| (§2.6.2); null: never",
    ),
    ParamSpec(
        "init",
        str,
        "random_insertion",
        choices=("random_insertion", "delaunay_flips", "greedy_noise"),
        doc="initial strings: random insertion, or Delaunay / greedy scrambled by random flips",
    ),
    ParamSpec(
        "init_flips",
        int,
        None,
        low=0,
        optional=True,
        doc="random flips per string of the flip-based inits; null: 2 x the number of edges",
    ),
    ParamSpec(
        "selection",
        str,
        "random",
        choices=("random", "roulette", "linear_scaling", "rank", "tournament"),
        doc="parent selection: random (Algorithm 2), roulette, linear scaling, rank, tournament",
    ),
    ParamSpec(
        "tournament_size",
        int,
        2,
        low=1,
        doc="strings per tournament (selection = tournament), at most popsize",
    ),
    ParamSpec(
        "mutation",
        str,
        "per_edge",
        choices=("per_edge", "per_string"),
        doc="P_dm per interior edge (Goldberg's per bit) or per string (§2.5)",
    ),
    ParamSpec(
        "local_search",
        str,
        "none",
        choices=("none", "flip"),
        doc="none, or flip descent on every offspring",
    ),
    common("time_limit"),
    common("target_weight"),
    common("progress_every", key_omit_default=True),
)


def _relations(p: dict[str, Any], weight: str | None, where: str) -> None:
    if p["tournament_size"] > p["popsize"]:
        raise ValueError(
            f"{where}tournament_size = {p['tournament_size']!r}: allowed int in "
            f"[1, popsize = {p['popsize']}]"
        )


def run_ga(
    pts: np.ndarray, weight: str, seed: int | None, p: Any, progress: Any = None
) -> dict[str, Any]:
    """The solver core registered as ``"ga"``."""
    with progress_callback(progress, desc="ga", unit="gen") as callback:
        return _core.ga_solve(pts, weight, seed, dict(vars(p)), progress=callback)


SPEC = register(
    SolverSpec(
        "ga",
        PARAMS,
        run_ga,
        True,
        "GMWT genetic algorithm (Qin, Wang & Gong)",
        version=1,
        relations=_relations,
        rust=RustStruct("crates/mwt-core/src/ga/defaults.rs", "GaParams"),
    )
)
GaParams = SPEC.params_type
