"""Structured point sets: clusters of very different scales, points on a few lines,
integer grids, and points in convex position.

- :func:`multiscale_clusters` and :func:`lines` draw through the general-position
  filter of :mod:`mwt.instances.generators` (no duplicate, no exactly collinear triple).
- :func:`grid` is degenerate on purpose: integer points, many collinear and
  cocircular; only duplicates are excluded.
- :func:`convex` is Valtr's (1995) uniform random convex polygon: every point is a
  hull vertex, so the optimum is the polygon dynamic programme of Gilbert and
  Klincsek, which the tests compute independently.
"""

from __future__ import annotations

import math

import numpy as np

from mwt import _core
from mwt.instances.base import Instance
from mwt.instances.generators import (
    check_int,
    check_interval,
    check_n_seed,
    check_positive,
    generate_filtered,
    in_general_position,
)
from mwt.instances.kinds import kind

_MAX_ATTEMPTS = 100


@kind("structured", "k Gaussian clusters whose sd spans orders of magnitude (log-uniform)")
def multiscale_clusters(
    n: int,
    seed: int,
    k: int = 8,
    lo: float = 0.0,
    hi: float = 1000.0,
    min_sd: float = 0.01,
    max_sd: float = 100.0,
    *,
    general_position: bool | None = None,
    id: str | None = None,
) -> Instance:
    """``k`` centres uniform in ``[lo, hi)^2`` and their standard deviations
    log-uniform in ``[min_sd, max_sd]`` (drawn first); each point picks a cluster
    uniformly and adds N(0, sd^2) noise per coordinate (not clipped)."""
    check_n_seed(n, seed)
    k = check_int("k", k, 1, n)
    lo, hi = check_interval(lo, hi)
    min_sd, max_sd = check_positive("min_sd", min_sd), check_positive("max_sd", max_sd)
    if min_sd > max_sd:
        raise ValueError(f"parameters 'min_sd' <= 'max_sd' required, got {min_sd}, {max_sd}")
    drawn: list[tuple[np.ndarray, np.ndarray]] = []

    def sample(rng: np.random.Generator, size: int) -> np.ndarray:
        if not drawn:
            centres = rng.uniform(lo, hi, size=(k, 2))
            sds = np.exp(rng.uniform(math.log(min_sd), math.log(max_sd), size=k))
            drawn.append((centres, sds))
        centres, sds = drawn[0]
        labels = rng.integers(0, k, size=size)
        return centres[labels] + rng.normal(0.0, 1.0, size=(size, 2)) * sds[labels, None]

    params = {"k": k, "lo": lo, "hi": hi, "min_sd": min_sd, "max_sd": max_sd}
    return generate_filtered(
        "multiscale_clusters", n, seed, params, sample, None, general_position, id
    )


@kind("structured", "points on k random lines across the box with small normal jitter")
def lines(
    n: int,
    seed: int,
    k: int = 4,
    jitter: float = 0.01,
    lo: float = 0.0,
    hi: float = 1000.0,
    *,
    general_position: bool | None = None,
    id: str | None = None,
) -> Instance:
    """``k`` lines, each through two points uniform in ``[lo, hi)^2`` (drawn first);
    each point picks a line uniformly, a position uniform on the segment between its
    two points, and moves off the line by N(0, jitter^2) (``jitter >= 0``)."""
    check_n_seed(n, seed)
    k = check_int("k", k, 1, n)
    lo, hi = check_interval(lo, hi)
    if not isinstance(jitter, int | float) or isinstance(jitter, bool) or not jitter >= 0:
        raise ValueError(f"parameter 'jitter' must be a number >= 0, got {jitter!r}")
    jitter = float(jitter)
    drawn: list[np.ndarray] = []

    def sample(rng: np.random.Generator, size: int) -> np.ndarray:
        if not drawn:
            drawn.append(rng.uniform(lo, hi, size=(k, 2, 2)))
        ends = drawn[0]
        labels = rng.integers(0, k, size=size)
        t = rng.uniform(0.0, 1.0, size=(size, 1))
        a, b = ends[labels, 0], ends[labels, 1]
        d = b - a
        normal = np.column_stack([-d[:, 1], d[:, 0]]) / np.linalg.norm(d, axis=1)[:, None]
        return a + t * d + normal * rng.normal(0.0, jitter, size=(size, 1))

    params = {"k": k, "jitter": jitter, "lo": lo, "hi": hi}
    return generate_filtered("lines", n, seed, params, sample, None, general_position, id)


@kind(
    "structured",
    "n distinct points of an integer grid (many collinear and cocircular)",
    general_position=False,
)
def grid(
    n: int, seed: int, density: float = 0.5, spacing: float = 1.0, *, id: str | None = None
) -> Instance:
    """``n`` distinct points drawn without replacement from the ``w x w`` integer grid,
    ``w = ceil(sqrt(n / density))`` (0 < density <= 1; 1 takes the first n cells of
    the smallest square grid at random), times ``spacing``. Not in general position."""
    check_n_seed(n, seed)
    if not isinstance(density, int | float) or isinstance(density, bool) or not 0 < density <= 1:
        raise ValueError(f"parameter 'density' must be in (0, 1], got {density!r}")
    spacing = check_positive("spacing", spacing)
    w = math.ceil(math.sqrt(n / float(density)))
    while w * w < n:
        w += 1
    rng = np.random.default_rng(seed)
    for _ in range(_MAX_ATTEMPTS):
        cells = np.sort(rng.choice(w * w, size=n, replace=False))
        pts = np.column_stack([cells % w, cells // w]).astype(np.float64) * spacing
        if _not_all_collinear(pts):
            break
    else:  # pragma: no cover - only for n = 3 on a tiny grid
        raise ValueError("grid: every draw was collinear")
    params = {"density": float(density), "spacing": spacing}
    meta = {"generator": "grid", "n": n, "seed": seed, "params": params}
    return Instance(id or f"grid-n{n}-s{seed}", pts, meta)


def _not_all_collinear(pts: np.ndarray) -> bool:
    d = pts - pts[0]
    return bool(np.any(d[1:, 0] * d[-1, 1] - d[1:, 1] * d[-1, 0] != 0))


@kind("structured", "Valtr's uniform random convex polygon (every point on the hull)")
def convex(n: int, seed: int, size: float = 1000.0, *, id: str | None = None) -> Instance:
    """``n`` points in strictly convex position (Valtr 1995: random x and y increments
    split into two chains each, paired at random, sorted by angle and chained), scaled
    to fit ``[0, size]^2``. Point order: counter-clockwise. A draw with three
    collinear points (float rounding) is redrawn."""
    check_n_seed(n, seed)
    size = check_positive("size", size)
    rng = np.random.default_rng(seed)
    for _ in range(_MAX_ATTEMPTS):
        pts = _valtr(rng, n)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        pts = (pts - lo) * (size / float((hi - lo).max()))
        if in_general_position(pts) and _strictly_convex_ccw(pts):
            break
    else:  # pragma: no cover
        raise ValueError(f"convex: no draw in strictly convex position in {_MAX_ATTEMPTS}")
    meta = {"generator": "convex", "n": n, "seed": seed, "params": {"size": size}}
    return Instance(id or f"convex-n{n}-s{seed}", pts, meta)


def _valtr(rng: np.random.Generator, n: int) -> np.ndarray:
    """Valtr's algorithm: a convex polygon from two sorted coordinate samples."""
    vectors = []
    for _axis in range(2):
        v = np.sort(rng.uniform(0.0, 1.0, size=n))
        lo, hi = v[0], v[-1]
        inner = v[1:-1]
        side = rng.uniform(size=n - 2) < 0.5
        chain_a = np.concatenate([[lo], inner[side], [hi]])
        chain_b = np.concatenate([[lo], inner[~side], [hi]])
        vectors.append(np.concatenate([np.diff(chain_a), -np.diff(chain_b)]))
    xs, ys = vectors
    rng.shuffle(ys)
    order = np.argsort(np.arctan2(ys, xs), kind="stable")
    steps = np.column_stack([xs[order], ys[order]])
    return np.cumsum(steps, axis=0)


def _strictly_convex_ccw(pts: np.ndarray) -> bool:
    """Every point is a vertex of the (exact) convex hull, in counter-clockwise order."""
    hull = _core.convex_hull(pts)
    if len(hull) != len(pts):
        return False
    start = hull.index(0)
    return hull[start:] + hull[:start] == list(range(len(pts)))
