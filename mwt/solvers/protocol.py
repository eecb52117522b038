"""One result vocabulary for every solver: stop reasons, trace and info names.

Every solver's ``Result.trace`` is a dict of equal-length arrays, one entry
per iteration (an ACO cycle, a GA generation, an annealing step):

==================  ==========================================================
``iteration``       the solver's iteration index (the GA's row 0 is the
                    initial population; the ACO counts cycles from 1)
``evaluations``     solutions evaluated so far (cumulative)
``seconds``         seconds since the solver started
``best``            best-so-far weight under the run's weight
==================  ==========================================================

plus the solver's own series under documented names (:data:`EXTRA_SERIES`).
``Result.info["stop_reason"]`` is one of :data:`STOP_REASONS` and
``info["iterations"]`` the number of iterations done.
"""

from __future__ import annotations

from typing import Any

import numpy as np

#: Why an iterative solver stopped.
STOP_REASONS = (
    "iterations",  # the iteration budget (cycles, generations) ran out
    "evaluations",  # the evaluation budget ran out
    "time_limit",  # the time budget ran out
    "target",  # the best weight reached target_weight
    "stagnation",  # no improvement for the given number of iterations
    "converged",  # the population converged (GA, section 2.6.2)
    "cancelled",  # Ctrl-C, or the progress callback returned False
    "local_optimum",  # no improving move is left (local search)
)

#: Series every iterative solver's trace carries.
TRACE_SERIES = ("iteration", "evaluations", "seconds", "best")

#: Each solver's own series, by solver name.
EXTRA_SERIES: dict[str, tuple[str, ...]] = {
    "aco": ("iteration_best",),
    "ga": ("population_mean", "population_worst", "crossovers", "mutations"),
    "sa": ("current", "temperature"),
    "hc": ("current",),
}

# The core's own stop names, mapped to the shared vocabulary.
_CORE_STOP = {
    "cycles": "iterations",
    "generations": "iterations",
    "target_weight": "target",
}


def stop_reason(core_name: str) -> str:
    """The shared stop reason for a core's stop name (raises on an unknown one)."""
    name = _CORE_STOP.get(core_name, core_name)
    if name not in STOP_REASONS:
        raise ValueError(f"unknown stop reason {core_name!r} from the core")
    return name


def trace(
    *,
    iteration: Any,
    evaluations: Any,
    seconds: Any,
    best: Any,
    **extras: Any,
) -> dict[str, np.ndarray]:
    """A trace dict in the shared layout; every series must have the same length."""
    out = {
        "iteration": np.asarray(iteration, dtype=np.int64),
        "evaluations": np.asarray(evaluations, dtype=np.int64),
        "seconds": np.asarray(seconds, dtype=np.float64),
        "best": np.asarray(best, dtype=np.float64),
    }
    out.update({k: np.asarray(v) for k, v in extras.items()})
    lengths = {k: len(v) for k, v in out.items()}
    if len(set(lengths.values())) > 1:
        raise ValueError(f"trace series of different lengths: {lengths}")
    return out
