"""Independent triangulation validator (the Rust core's ``validate``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mwt import _core
from mwt.arrays import as_edge_indices, as_points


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
    return _report(_core.validate(as_points(points), as_edge_indices(edges)))


def validate_weighed(
    points: np.ndarray, edges: np.ndarray, weight: str
) -> tuple[ValidationReport, float]:
    """:func:`validate`, and the total weight of ``edges`` under ``weight``
    (``_core.total_weight``'s value), in one call: what every run needs."""
    rep = _core.validate(as_points(points), as_edge_indices(edges), weight)
    return _report(rep), float(rep["total_weight"])


def _report(rep: dict) -> ValidationReport:
    return ValidationReport(
        valid=bool(rep["valid"]),
        n_points=int(rep["n_points"]),
        n_edges=int(rep["n_edges"]),
        expected_edges=int(rep["expected_edges"]),
        problems=list(rep["problems"]),
    )
