"""The Instance type and its content hash."""

from __future__ import annotations

import functools
import hashlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np


def points_sha256(points: np.ndarray) -> str:
    """SHA-256 of the coordinates as little-endian float64, row-major (x0 y0 x1 y1 ...)."""
    arr = np.ascontiguousarray(points, dtype="<f8")
    return hashlib.sha256(arr.tobytes()).hexdigest()


@dataclass(frozen=True)
class Instance:
    """A point set to triangulate.

    Attributes:
        id: a stable name such as ``"LD40-1"``.
        points: ``float64[n, 2]`` coordinates (read-only).
        metadata: provenance: generator, its parameters and seed, source file.
    """

    id: str
    points: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        pts = np.ascontiguousarray(self.points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ValueError(
                f"instance {self.id!r}: points must have shape (n, 2), got {pts.shape}"
            )
        if pts.base is not None:  # a view: its base may stay writable, so keep a copy
            pts = pts.copy()
        pts.setflags(write=False)
        object.__setattr__(self, "points", pts)

    @property
    def n(self) -> int:
        return int(self.points.shape[0])

    @functools.cached_property
    def checked_points(self) -> np.ndarray:
        """The points, once the core's input check (``check_points``) accepted
        them: checked on the first use only, as they cannot change. ValueError
        (each time) if they are not a valid point set."""
        from mwt import _core

        _core.check_points(self.points)
        return self.points

    @functools.cached_property
    def sha256(self) -> str:
        """:func:`points_sha256` of the points, computed once (they are read-only:
        the array is the instance's own, or shared with another instance)."""
        return points_sha256(self.points)
