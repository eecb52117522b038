"""Solver facade: one entry point, :func:`solve`, over a registry of solvers.

Each solver module declares its parameters once (:mod:`mwt.solvers.params`)
and registers a :class:`SolverSpec` with a core function calling the Rust
core; the parameter dataclass, the Hydra schema of ``conf/solver/`` and the
docs table derive from the declaration. Adding a solver: docs/architecture.md.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from mwt.result import Result

# The registered solvers: one module each, registering itself on import.
from mwt.solvers import aco, baselines, exact, ga, hc, sa  # noqa: E402, F401, I001
from mwt.solvers.params import ParamSpec
from mwt.solvers.protocol import SolverInterrupted
from mwt.solvers.registry import SOLVERS, SolverSpec, get_solver

WEIGHTS = ("euclidean", "squared")


def solve(
    points_or_instance: Any,
    solver: str,
    *,
    weight: str = "euclidean",
    seed: int | None = None,
    progress: Callable[[int, int, float], None] | bool | None = None,
    **params: Any,
) -> Result:
    """Run ``solver`` on points (``float64[n, 2]``) or an Instance.

    Args:
        points_or_instance: coordinates or an :class:`mwt.instances.Instance`.
        solver: a name in :data:`SOLVERS`.
        weight: ``"euclidean"`` or ``"squared"``; used by the solver, the
            validator's report and the reported total.
        seed: seed of the solver's RNG (stochastic solvers only).
        progress: ``True`` for a progress bar, or a callback
            ``(done, total, best_weight)`` for long runs.
        **params: solver parameters; unknown names and out-of-range values
            raise ValueError naming the parameter and its range.
    """
    if weight not in WEIGHTS:
        raise ValueError(f"unknown weight {weight!r}; choose one of {', '.join(WEIGHTS)}")
    spec = get_solver(solver)
    return spec.solve(points_or_instance, weight=weight, seed=seed, progress=progress, **params)


__all__ = [
    "SOLVERS",
    "ParamSpec",
    "SolverInterrupted",
    "SolverSpec",
    "WEIGHTS",
    "get_solver",
    "solve",
]
