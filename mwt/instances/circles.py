"""Point sets that are hard for exact MWT solvers: points on or near circles.

Keldenich et al. (2025) report that perturbed regular polygons and odd wheels are the
instances on which their solver needs its integer-programming fallback: nearly
cocircular points leave the LMT-skeleton with few certain edges, and a point inside a
ring leaves a face with a hole. Here the holes path is our branch and bound
(docs/exact.md); the manifest's ``holes_faces`` and ``skeleton_share`` show how much
each instance needs it.

All four generators place points by polar coordinates about the origin and perturb
them with ``numpy.random.default_rng(seed)``; ``jitter`` is relative to the local
spacing (the side of the polygon, the gap between ring points), so it means the same
at every n.
"""

from __future__ import annotations

import numpy as np

from mwt.instances.base import Instance
from mwt.instances.generators import (
    check_int,
    check_n_seed,
    check_positive,
    check_range,
    in_general_position,
)
from mwt.instances.kinds import kind

_MAX_ATTEMPTS = 100


def _polygon(k: int, radius: float, phase: float) -> np.ndarray:
    theta = phase + 2.0 * np.pi * np.arange(k) / k
    return np.column_stack([radius * np.cos(theta), radius * np.sin(theta)])


def _disc_offsets(rng: np.random.Generator, k: int, scale: float) -> np.ndarray:
    """``k`` offsets uniform in the disc of radius ``scale``."""
    r = scale * np.sqrt(rng.uniform(0.0, 1.0, size=k))
    t = rng.uniform(0.0, 2.0 * np.pi, size=k)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def _perturbed(rng: np.random.Generator, base: np.ndarray, scale: np.ndarray | float) -> np.ndarray:
    """``base`` plus disc offsets, redrawn until no three points are collinear."""
    scales = np.broadcast_to(np.asarray(scale, dtype=np.float64), (len(base),))
    for _ in range(_MAX_ATTEMPTS):
        pts = base + _disc_offsets(rng, len(base), 1.0) * scales[:, None]
        if in_general_position(pts):
            return pts
    raise ValueError(f"no perturbation in general position in {_MAX_ATTEMPTS} draws")


def _instance(kind_name: str, n: int, seed: int, params: dict, pts: np.ndarray, id: str | None):
    meta = {"generator": kind_name, "n": n, "seed": seed, "params": params}
    return Instance(id or f"{kind_name}-n{n}-s{seed}", pts, meta)


@kind("hard-exact", "a regular n-gon, each vertex moved by up to jitter x its side")
def regular_polygon(
    n: int, seed: int, jitter: float = 0.1, radius: float = 1000.0, *, id: str | None = None
) -> Instance:
    """The regular n-gon of ``radius`` about the origin, each vertex moved uniformly in a
    disc of radius ``jitter`` times the side (0 < jitter <= 1). Small jitter keeps convex
    position; about jitter >= 0.3 pushes some vertices inside the hull."""
    check_n_seed(n, seed)
    jitter = check_range("jitter", jitter, 0.0, 1.0, open_low=True)
    radius = check_positive("radius", radius)
    rng = np.random.default_rng(seed)
    side = 2.0 * radius * np.sin(np.pi / n)
    pts = _perturbed(rng, _polygon(n, radius, 0.0), jitter * side)
    return _instance("regular_polygon", n, seed, {"jitter": jitter, "radius": radius}, pts, id)


@kind("hard-exact", "an odd wheel: a regular (n-1)-gon (n - 1 odd) and its centre, perturbed")
def wheel(
    n: int, seed: int, jitter: float = 1e-3, radius: float = 1000.0, *, id: str | None = None
) -> Instance:
    """The regular (n - 1)-gon of ``radius`` about the origin and the origin (the last
    point), each moved uniformly in a disc of radius ``jitter`` times the side. ``n``
    must be even: the rim is odd, so no rim diagonal passes through the centre."""
    check_n_seed(n, seed)
    if n < 4 or n % 2:
        raise ValueError(f"parameter 'n' must be an even integer >= 4 (odd rim), got {n!r}")
    jitter = check_range("jitter", jitter, 0.0, 1.0, open_low=True)
    radius = check_positive("radius", radius)
    rng = np.random.default_rng(seed)
    side = 2.0 * radius * np.sin(np.pi / (n - 1))
    base = np.vstack([_polygon(n - 1, radius, 0.0), [[0.0, 0.0]]])
    pts = _perturbed(rng, base, jitter * side)
    return _instance("wheel", n, seed, {"jitter": jitter, "radius": radius}, pts, id)


@kind("hard-exact", "points on nested concentric circles (faces with holes)")
def concentric(
    n: int,
    seed: int,
    rings: int = 2,
    jitter: float = 1e-3,
    radius: float = 1000.0,
    *,
    id: str | None = None,
) -> Instance:
    """``rings`` concentric circles of radii ``radius * j / rings`` (j = 1..rings), ring
    j holding about ``n * j / sum(1..rings)`` evenly spaced points (at least 3) at a
    random phase; each point moved uniformly in a disc of radius ``jitter`` times its
    ring's spacing. Point order: ring 1 (innermost) first."""
    check_n_seed(n, seed)
    rings = check_int("rings", rings, 1, max(1, n // 3))
    jitter = check_range("jitter", jitter, 0.0, 1.0, open_low=True)
    radius = check_positive("radius", radius)
    rng = np.random.default_rng(seed)
    counts = _ring_counts(n, rings)
    parts, scales = [], []
    for j, k in enumerate(counts, 1):
        r = radius * j / rings
        parts.append(_polygon(k, r, rng.uniform(0.0, 2.0 * np.pi)))
        scales.append(np.full(k, jitter * 2.0 * r * np.sin(np.pi / k)))
    pts = _perturbed(rng, np.vstack(parts), np.concatenate(scales))
    params = {"rings": rings, "jitter": jitter, "radius": radius}
    return _instance("concentric", n, seed, params, pts, id)


def _ring_counts(n: int, rings: int) -> list[int]:
    """Points per ring, proportional to the radius, at least 3 each, summing to n."""
    weights = np.arange(1, rings + 1, dtype=np.float64)
    counts = np.maximum(3, np.floor(n * weights / weights.sum())).astype(int)
    while counts.sum() > n:  # the minimum of 3 took points from the others
        counts[int(np.argmax(counts))] -= 1
    counts[-1] += n - counts.sum()
    return [int(c) for c in counts]


@kind("hard-exact", "n points at random angles on a circle, radius perturbed by eps")
def near_cocircular(
    n: int, seed: int, eps: float = 1e-6, radius: float = 1000.0, *, id: str | None = None
) -> Instance:
    """``n`` points at independent uniform angles on the circle of ``radius`` about the
    origin, each radius multiplied by ``1 + U(-eps, eps)`` (0 < eps <= 0.1). With small
    eps nearly every quadruple is nearly cocircular."""
    check_n_seed(n, seed)
    eps = check_range("eps", eps, 0.0, 0.1, open_low=True)
    radius = check_positive("radius", radius)
    rng = np.random.default_rng(seed)
    for _ in range(_MAX_ATTEMPTS):
        theta = rng.uniform(0.0, 2.0 * np.pi, size=n)
        r = radius * (1.0 + rng.uniform(-eps, eps, size=n))
        pts = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
        if in_general_position(pts):
            break
    else:  # pragma: no cover - a duplicate angle in 100 draws
        raise ValueError(f"near_cocircular: no draw in general position in {_MAX_ATTEMPTS}")
    return _instance("near_cocircular", n, seed, {"eps": eps, "radius": radius}, pts, id)
