"""Seeded random point sets: ``uniform``, ``normal`` and ``clustered``.

Every generator follows the ACO paper's pre-processing (Dorzán et al., §V:
the LD instances "must be pre-processed to guarantee non collinear points"):
points are drawn one after another from ``numpy.random.default_rng(seed)``
and a draw that duplicates an accepted point, or that would form an exactly
collinear triple with two accepted points, is rejected and redrawn. The exact
test runs in the Rust core (``_core.select_general_position``, O(n^2 log n)).

Coordinates are float64 as drawn (CGAL's generator, which the paper used,
also produces doubles); ``decimals`` rounds them first (``decimals=0`` gives
an integer grid), and the filter then sees the rounded values.

The collinear filter costs O(n^2 log n): it is on by default for
``n <= GENERAL_POSITION_AUTO_LIMIT`` and off above (duplicates are still
redrawn). Pass ``general_position=True/False`` to choose; the choice made is
recorded in ``metadata["params"]["general_position"]``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from mwt import _core
from mwt.instances.base import Instance
from mwt.instances.kinds import kind

GENERAL_POSITION_AUTO_LIMIT = 10_000
"""Largest n for which the collinear filter is on by default."""

_MAX_ROUNDS = 200

Sampler = Callable[[np.random.Generator, int], np.ndarray]


@kind("random", "uniform in [lo, hi)^2 (the ACO paper's LD recipe)")
def uniform(
    n: int,
    seed: int,
    lo: float = 0.0,
    hi: float = 1000.0,
    *,
    decimals: int | None = None,
    general_position: bool | None = None,
    id: str | None = None,
) -> Instance:
    """``n`` points uniform in ``[lo, hi)^2`` (the ACO paper's LD instances use [0, 1000]^2)."""
    check_n_seed(n, seed)
    lo, hi = check_interval(lo, hi)

    def sample(rng: np.random.Generator, size: int) -> np.ndarray:
        return rng.uniform(lo, hi, size=(size, 2))

    params = {"lo": lo, "hi": hi, "decimals": decimals}
    return generate_filtered("uniform", n, seed, params, sample, decimals, general_position, id)


@kind("random", "both coordinates N(mean, sd^2), not clipped")
def normal(
    n: int,
    seed: int,
    mean: float = 500.0,
    sd: float = 150.0,
    *,
    decimals: int | None = None,
    general_position: bool | None = None,
    id: str | None = None,
) -> Instance:
    """``n`` points with both coordinates independent N(mean, sd^2) (not clipped)."""
    check_n_seed(n, seed)
    mean = check_finite("mean", mean)
    sd = check_positive("sd", sd)

    def sample(rng: np.random.Generator, size: int) -> np.ndarray:
        return rng.normal(mean, sd, size=(size, 2))

    params = {"mean": mean, "sd": sd, "decimals": decimals}
    return generate_filtered("normal", n, seed, params, sample, decimals, general_position, id)


@kind("random", "k Gaussian clusters of one scale sd round uniform centres")
def clustered(
    n: int,
    seed: int,
    k: int = 5,
    lo: float = 0.0,
    hi: float = 1000.0,
    sd: float = 30.0,
    *,
    decimals: int | None = None,
    general_position: bool | None = None,
    id: str | None = None,
) -> Instance:
    """``k`` cluster centres uniform in ``[lo, hi)^2`` (drawn first); each point
    picks a centre uniformly and adds N(0, sd^2) noise per coordinate (not clipped)."""
    check_n_seed(n, seed)
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or not 1 <= k <= n:
        raise ValueError(f"parameter 'k' must be an integer in [1, n={n}], got {k!r}")
    lo, hi = check_interval(lo, hi)
    sd = check_positive("sd", sd)
    centres: list[np.ndarray] = []

    def sample(rng: np.random.Generator, size: int) -> np.ndarray:
        if not centres:
            centres.append(rng.uniform(lo, hi, size=(int(k), 2)))
        labels = rng.integers(0, int(k), size=size)
        return centres[0][labels] + rng.normal(0.0, sd, size=(size, 2))

    params = {"k": int(k), "lo": lo, "hi": hi, "sd": sd, "decimals": decimals}
    return generate_filtered("clustered", n, seed, params, sample, decimals, general_position, id)


def generate_filtered(
    kind: str,
    n: int,
    seed: int,
    params: dict[str, Any],
    sample: Sampler,
    decimals: int | None,
    general_position: bool | None,
    id: str | None,
) -> Instance:
    if decimals is not None and (
        isinstance(decimals, bool) or not isinstance(decimals, int) or not -6 <= decimals <= 15
    ):
        raise ValueError(
            f"parameter 'decimals' must be None or an integer in [-6, 15], got {decimals!r}"
        )
    if general_position is None:
        general_position = n <= GENERAL_POSITION_AUTO_LIMIT
    rng = np.random.default_rng(seed)
    pool = np.zeros((0, 2))
    batch = n
    for _ in range(_MAX_ROUNDS):
        draws = sample(rng, batch)
        if decimals is not None:
            draws = np.round(draws, decimals) + 0.0  # + 0.0 folds -0.0 onto 0.0
        pool = np.concatenate([pool, draws])
        keep = _core.select_general_position(pool, n, general_position)
        pool = pool[keep]  # accepted points stay accepted when rescanned
        if len(keep) == n:
            break
        batch = max(16, 2 * (n - len(keep)))
    else:
        raise ValueError(
            f"{kind}: could not draw {n} points in general position in {_MAX_ROUNDS} rounds "
            f"(got {len(pool)}); widen the region or use more decimals"
        )
    metadata = {
        "generator": kind,
        "n": n,
        "seed": seed,
        "params": {**params, "general_position": bool(general_position)},
    }
    return Instance(id or f"{kind}-n{n}-s{seed}", pool, metadata)


def check_n_seed(n: Any, seed: Any) -> None:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 3:
        raise ValueError(f"parameter 'n' must be an integer >= 3, got {n!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"parameter 'seed' must be an integer >= 0, got {seed!r}")


def check_finite(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"parameter {name!r} must be a finite number, got {value!r}") from None
    if not np.isfinite(v) or abs(v) > 1e150:
        raise ValueError(
            f"parameter {name!r} must be a finite number in [-1e150, 1e150], got {value!r}"
        )
    return v


def check_positive(name: str, value: Any) -> float:
    v = check_finite(name, value)
    if v <= 0:
        raise ValueError(f"parameter {name!r} must be > 0, got {value!r}")
    return v


def check_interval(lo: Any, hi: Any) -> tuple[float, float]:
    lo_f, hi_f = check_finite("lo", lo), check_finite("hi", hi)
    if not lo_f < hi_f:
        raise ValueError(f"parameters 'lo' < 'hi' required, got lo={lo!r}, hi={hi!r}")
    return lo_f, hi_f


def check_int(name: str, value: Any, low: int, high: int | None = None) -> int:
    """``value`` as an int in ``[low, high]`` (``high=None``: no upper bound)."""
    ok = not isinstance(value, bool) and isinstance(value, int | np.integer)
    if not ok or value < low or (high is not None and value > high):
        allowed = f"[{low}, {high}]" if high is not None else f">= {low}"
        raise ValueError(f"parameter {name!r} must be an integer {allowed}, got {value!r}")
    return int(value)


def check_range(name: str, value: Any, low: float, high: float, *, open_low: bool = False) -> float:
    """``value`` as a float in ``[low, high]`` (``(low, high]`` with ``open_low``)."""
    v = check_finite(name, value)
    if v < low or v > high or (open_low and v == low):
        left = "(" if open_low else "["
        raise ValueError(f"parameter {name!r} must be in {left}{low:g}, {high:g}], got {value!r}")
    return v


def in_general_position(points: np.ndarray) -> bool:
    """No duplicate and no three exactly collinear points (the core's exact test)."""
    try:
        return _core.first_collinear_triple(points) is None
    except ValueError:  # duplicates
        return False
