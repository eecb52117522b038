"""Independent triangulation validator (the Rust core's ``validate``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mwt import _core
from mwt.arrays import as_edges, as_points


@dataclass(frozen=True)
class ValidationReport:
    """What the validator found. ``valid`` is True only when ``problems`` is empty."""

    valid: bool
    n_points: int
    n_edges: int
    expected_edges: int
    problems: list[str] = field(default_factory=list)


def validate(points: np.ndarray, edges: np.ndarray) -> ValidationReport:
    """Check that ``edges`` triangulate ``points`` using exact predicates.

    Checks: indices in range, no duplicate edge, no two edges crossing or
    overlapping, no edge through a third point, edge count 3n-3-h, every
    bounded face a triangle, triangle areas summing to the hull area.
    """
    pts = as_points(points)
    es = as_edges(edges)
    rep = _core.validate(pts, es)
    return ValidationReport(
        valid=bool(rep["valid"]),
        n_points=int(rep["n_points"]),
        n_edges=int(rep["n_edges"]),
        expected_edges=int(rep["expected_edges"]),
        problems=list(rep["problems"]),
    )
