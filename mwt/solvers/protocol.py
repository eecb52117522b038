"""One result vocabulary for every solver: stop reasons, trace and info names.

The core builds every iterative solver's result in one place
(``crates/mwt-core/src/protocol.rs``, ``Monitor``), under these names.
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

Progress and cancel, the same for every solver: the core reports every
``progress_every`` iterations and after the last one; at each report the
binding looks for Ctrl-C and calls the ``progress`` callback
``(done, total, best)``. A callback returning False stops the run there
(``stop_reason == "cancelled"``, the best so far is the result); Ctrl-C
stops it there too and raises :class:`SolverInterrupted`, which carries that
result.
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


class SolverInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a solver at the end of an iteration; ``result`` holds
    the best triangulation found so far (``info["stop_reason"] ==
    "cancelled"``). A KeyboardInterrupt, so a study stops as before."""

    def __init__(self, result: Any) -> None:
        super().__init__(
            f"{result.solver} interrupted after {result.info.get('iterations')} iterations"
        )
        self.result = result


def checked_trace(trace: dict[str, Any], solver: str) -> dict[str, np.ndarray]:
    """The core's trace as arrays, checked: the shared series first, all of one length."""
    if not trace:
        return {}
    out = {k: np.asarray(v) for k, v in trace.items()}
    # the check of every run, kept cheap; the message is built only when it fails
    if len({len(v) for v in out.values()}) > 1 or not _SHARED.issubset(out):
        missing = [k for k in TRACE_SERIES if k not in out]
        lengths = {k: len(v) for k, v in out.items()}
        raise ValueError(f"{solver}: malformed trace (missing {missing}, lengths {lengths})")
    return out


_SHARED = frozenset(TRACE_SERIES)
