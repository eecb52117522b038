"""A cache of certified optimal MWT weights per (instance sha256, weight).

Analysis reports the gap to the optimum without re-solving: :func:`optimum`
looks the value up in ``instances/optima.csv`` and solves (and stores) it on a
miss; :func:`fill_optima` does that for a whole collection. Writes are atomic
(temporary file + ``os.replace``) under an exclusive ``flock`` on a lock file
beside the cache, so concurrent workers never lose or corrupt entries. Only
certified optima (``info["optimal"]``) are stored.
"""

from __future__ import annotations

import csv
import fcntl
import io
import os
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from mwt.atomic import atomic_write_text
from mwt.instances.base import Instance, points_sha256

FIELDS = ("sha256", "weight_type", "optimum", "n", "instance_id")
WEIGHTS = ("euclidean", "squared")


def default_cache_path() -> Path:
    """``$MWT_OPTIMA`` if set, else ``instances/optima.csv`` of the repository."""
    env = os.environ.get("MWT_OPTIMA")
    if env:
        return Path(env)
    return Path(__file__).resolve().parent.parent / "instances" / "optima.csv"


@contextmanager
def _locked(path: Path) -> Iterator[None]:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_name(path.name + ".lock"), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def read_optima(path: str | os.PathLike[str] | None = None) -> dict[tuple[str, str], float]:
    """All cached optima as ``{(sha256, weight_type): optimum}``."""
    p = Path(path) if path is not None else default_cache_path()
    if not p.exists():
        return {}
    out: dict[tuple[str, str], float] = {}
    with open(p, newline="") as f:
        for row in csv.DictReader(f):
            out[(row["sha256"], row["weight_type"])] = float.fromhex(row["optimum"])
    return out


def _write(p: Path, rows: dict[tuple[str, str], tuple[float, int, str]]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(FIELDS)
    for (sha, wt), (opt, n, iid) in sorted(rows.items()):
        w.writerow([sha, wt, float(opt).hex(), n, iid])
    atomic_write_text(p, buf.getvalue())


def _store(p: Path, sha: str, weight: str, value: float, n: int, iid: str) -> None:
    with _locked(p):
        rows: dict[tuple[str, str], tuple[float, int, str]] = {}
        if p.exists():
            with open(p, newline="") as f:
                for row in csv.DictReader(f):
                    rows[(row["sha256"], row["weight_type"])] = (
                        float.fromhex(row["optimum"]),
                        int(row["n"]),
                        row["instance_id"],
                    )
        rows[(sha, weight)] = (value, n, iid)
        _write(p, rows)


def _points_and_id(instance_or_points: Any) -> tuple[np.ndarray, str, str]:
    if isinstance(instance_or_points, Instance):
        return instance_or_points.points, instance_or_points.sha256, instance_or_points.id
    pts = np.ascontiguousarray(instance_or_points, dtype=np.float64)
    return pts, points_sha256(pts), ""


def optimum(
    instance_or_points: Any,
    weight: str = "euclidean",
    *,
    path: str | os.PathLike[str] | None = None,
    time_limit: float | None = None,
) -> float:
    """The certified optimal weight, from the cache or solved (and cached).

    Raises RuntimeError if the exact solver could not certify the optimum
    within ``time_limit`` (nothing is cached then).
    """
    if weight not in WEIGHTS:
        raise ValueError(f"unknown weight {weight!r}; choose one of {', '.join(WEIGHTS)}")
    p = Path(path) if path is not None else default_cache_path()
    pts, sha, iid = _points_and_id(instance_or_points)
    hit = read_optima(p).get((sha, weight))
    if hit is not None:
        return hit
    from mwt.solvers import solve

    res = solve(pts, "exact", weight=weight, time_limit=time_limit)
    if not res.info.get("optimal", False):
        raise RuntimeError(
            f"exact solver did not certify the optimum of {iid or sha[:12]} ({weight}) "
            f"within time_limit={time_limit}: gap {res.info.get('gap')}"
        )
    _store(p, sha, weight, res.weight, int(pts.shape[0]), iid)
    return res.weight


def store_optimum(
    instance_or_points: Any,
    weight: str,
    value: float,
    *,
    path: str | os.PathLike[str] | None = None,
) -> None:
    """Cache ``value`` as the certified optimum of ``instance_or_points`` under ``weight``.

    For callers that ran the exact solver themselves and checked ``info["optimal"]``
    (e.g. :func:`mwt.instances.features.instance_features`, which needs the certificate).
    """
    if weight not in WEIGHTS:
        raise ValueError(f"unknown weight {weight!r}; choose one of {', '.join(WEIGHTS)}")
    p = Path(path) if path is not None else default_cache_path()
    pts, sha, iid = _points_and_id(instance_or_points)
    _store(p, sha, weight, float(value), int(pts.shape[0]), iid)


def fill_optima(
    instances: Iterable[Instance],
    weights: Iterable[str] = WEIGHTS,
    *,
    path: str | os.PathLike[str] | None = None,
    time_limit: float | None = None,
) -> dict[tuple[str, str], float]:
    """Make sure every (instance, weight) optimum is cached; returns them by (id, weight)."""
    out: dict[tuple[str, str], float] = {}
    ws = list(weights)
    for inst in instances:
        for w in ws:
            out[(inst.id, w)] = optimum(inst, w, path=path, time_limit=time_limit)
    return out
