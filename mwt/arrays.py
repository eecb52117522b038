"""Coercion of user input to the array types the core expects."""

from __future__ import annotations

from typing import Any

import numpy as np


def as_points(points: Any) -> np.ndarray:
    """A C-contiguous ``float64[n, 2]`` array, or ValueError saying what is wrong."""
    pts = getattr(points, "points", points)  # an Instance carries .points
    try:
        arr = np.ascontiguousarray(pts, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"points must be numeric (n, 2) coordinates: {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"points must have shape (n, 2), got {arr.shape}")
    return arr


def as_edges(edges: Any) -> np.ndarray:
    """A C-contiguous ``int64[m, 2]`` array of point indices."""
    arr = np.asarray(edges)
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if not np.issubdtype(arr.dtype, np.integer):
        raise ValueError(f"edges must be integer point indices, got dtype {arr.dtype}")
    arr = np.ascontiguousarray(arr, dtype=np.int64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"edges must have shape (m, 2), got {arr.shape}")
    return arr


def as_edge_indices(edges: Any) -> np.ndarray:
    """:func:`as_edges`, except that an ``int32[m, 2]`` array (what the solvers
    return) is kept as it is: the core's validator reads both, and a run's
    validation then needs no copy."""
    if (
        isinstance(edges, np.ndarray)
        and edges.dtype == np.int32
        and edges.ndim == 2
        and edges.shape[1] == 2
    ):
        return edges
    return as_edges(edges)
