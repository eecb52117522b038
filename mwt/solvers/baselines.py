"""Deterministic baselines: Delaunay and greedy triangulation (no parameters)."""

from __future__ import annotations

from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.registry import SolverSpec, register


def _delaunay(pts: np.ndarray, weight: str, seed: Any, p: Any, progress: Any) -> dict[str, Any]:
    return {"edges": _core.delaunay(pts)}


def _greedy(pts: np.ndarray, weight: str, seed: Any, p: Any, progress: Any) -> dict[str, Any]:
    return {"edges": _core.greedy(pts)}


DelaunayParams = register(
    SolverSpec("delaunay", (), _delaunay, False, "Delaunay triangulation (spade)", version=1)
).params_type
GreedyParams = register(
    SolverSpec("greedy", (), _greedy, False, "greedy triangulation, shortest first", version=1)
).params_type
