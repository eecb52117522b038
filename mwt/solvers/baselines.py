"""Deterministic baselines: Delaunay and greedy triangulation."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.registry import SolverSpec, register


@dataclass
class NoParams:
    """The baselines take no parameters."""

    def check(self) -> None:
        return None


def _delaunay(pts: np.ndarray, weight: str, seed: Any, p: Any, progress: Any) -> dict[str, Any]:
    return {"edges": _core.delaunay(pts)}


def _greedy(pts: np.ndarray, weight: str, seed: Any, p: Any, progress: Any) -> dict[str, Any]:
    return {"edges": _core.greedy(pts)}


register(
    SolverSpec("delaunay", NoParams, _delaunay, False, "Delaunay triangulation (spade)", version=1)
)
register(
    SolverSpec(
        "greedy", NoParams, _greedy, False, "greedy triangulation, shortest first", version=1
    )
)
