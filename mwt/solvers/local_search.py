"""What the two flip-based local searches (``"sa"``, ``"hc"``) share: the
start triangulations, the budget checks, the seed and the result layout.
The algorithms are in Rust (``crates/mwt-core/src/flip_search``); see
docs/local_search.md."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from mwt.solvers import protocol

#: Start triangulations: Delaunay, greedy, or a random-order insertion.
STARTS = ("delaunay", "greedy", "random")


def number(name: str, v: Any) -> float:
    """``v`` as a float; ValueError naming ``name`` if it is not a number."""
    if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating):
        raise ValueError(f"{name} must be a number, got {v!r}")
    return float(v)


def integer(name: str, v: Any) -> int:
    """``v`` as an int; ValueError naming ``name`` if it is not an integer."""
    if isinstance(v, bool) or not isinstance(v, int | np.integer):
        raise ValueError(f"{name} must be an integer, got {v!r}")
    return int(v)


def choice(name: str, v: Any, allowed: tuple[str, ...]) -> None:
    if v not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(allowed)}, got {v!r}")


def check_budget(p: Any) -> None:
    """The fields every flip search has: start, the budget, the optional stops."""
    choice("start", p.start, STARTS)
    if p.max_evaluations is not None and integer("max_evaluations", p.max_evaluations) < 1:
        raise ValueError(
            f"max_evaluations must be None or an integer >= 1, got {p.max_evaluations!r}"
        )
    if p.time_limit is not None and not number("time_limit", p.time_limit) > 0:
        raise ValueError(f"time_limit must be None or > 0 seconds, got {p.time_limit!r}")
    if p.target_weight is not None and math.isnan(number("target_weight", p.target_weight)):
        raise ValueError("target_weight must be None or a number, got NaN")
    if integer("progress_every", p.progress_every) < 1:
        raise ValueError(f"progress_every must be an integer >= 1, got {p.progress_every!r}")


def budget_kwargs(p: Any) -> dict[str, Any]:
    """The budget fields as the core takes them."""
    return {
        "start": p.start,
        "max_evaluations": None if p.max_evaluations is None else int(p.max_evaluations),
        "time_limit": None if p.time_limit is None else float(p.time_limit),
        "target_weight": None if p.target_weight is None else float(p.target_weight),
        "progress_every": int(p.progress_every),
    }


def core_seed(seed: int | None) -> int:
    seed = 0 if seed is None else int(seed)
    if not 0 <= seed < 2**64:
        raise ValueError(f"seed must be an integer in [0, 2**64), got {seed}")
    return seed


#: Result keys of the core that go to ``info`` (besides ``stop_reason`` and ``iterations``).
_INFO = ("flips", "start_weight", "interior_edges", "memory_bytes")


def result(out: dict[str, Any], extra_info: tuple[str, ...] = ()) -> dict[str, Any]:
    """The core's dict in the solver-core layout (edges, trace, evaluations, info)."""
    info: dict[str, Any] = {
        "stop_reason": protocol.stop_reason(str(out["stop_reason"])),
        "iterations": int(out["iterations"]),
    }
    for key in _INFO + extra_info:
        v = out[key]
        info[key] = float(v) if isinstance(v, float) else int(v)
    return {
        "edges": out["edges"],
        "trace": protocol.trace(**out["trace"]),
        "evaluations": int(out["evaluations"]),
        "info": info,
    }
