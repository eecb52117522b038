"""The features of an instance that a study needs, and its certified optima.

:func:`instance_features` solves the instance exactly under both weights (through
:mod:`mwt.optima`, so the optima cache is filled and checked) and measures:

- ``hull_size``: points on the convex hull (exact hull, collinear points excluded);
- ``delaunay_gap``, ``greedy_gap``: weight / optimum - 1 of the two baselines
  (Euclidean), and ``*_gap_squared`` under the squared weight where its optimum exists;
- ``skeleton_share``: the share of the optimal triangulation's edges that the
  LMT-skeleton already fixed (``info["skeleton_edges"]`` / edges of the optimum);
- ``holes_faces``: faces the exact solver had to solve by its branch and bound on faces
  with holes (``info["nonsimple_faces"]``);
- ``exact_seconds``: the Euclidean exact solve, wall seconds on the machine that built
  the manifest (the one measured, machine-dependent column);
- ``optimum_euclidean``, ``optimum_squared`` and ``certificate`` (JSON): per weight,
  ``optimal``, ``lower_bound`` (float hex) and ``gap`` from the exact solver and
  ``valid`` from the independent validator, or ``available: false`` with the reason
  (the exact solver proves no squared-weight filter beyond 1,500 points).

Everything but ``exact_seconds`` is a deterministic function of the coordinates.
"""

from __future__ import annotations

import json
import time
from typing import Any

from mwt import _core
from mwt.instances.base import Instance

#: The manifest columns :func:`instance_features` fills, in order.
FEATURE_COLUMNS = (
    "hull_size",
    "optimum_euclidean",
    "optimum_squared",
    "delaunay_gap",
    "greedy_gap",
    "delaunay_gap_squared",
    "greedy_gap_squared",
    "skeleton_share",
    "holes_faces",
    "exact_seconds",
    "certificate",
)


def instance_features(
    inst: Instance, *, optima_path: Any = None, time_limit: float | None = None
) -> dict[str, Any]:
    """The features of ``inst`` (see the module doc); fills the optima cache.

    Raises RuntimeError if the exact solver does not certify the Euclidean optimum,
    and when a cached optimum disagrees with the one solved now (a re-certification
    failure: the cache or the solver is wrong).
    """
    import mwt
    from mwt.optima import read_optima, store_optimum

    cache = read_optima(optima_path)
    out: dict[str, Any] = {"hull_size": len(_core.convex_hull(inst.points))}
    certificate: dict[str, Any] = {}
    for weight in ("euclidean", "squared"):
        t0 = time.perf_counter()
        try:
            res = mwt.solve(inst, "exact", weight=weight, time_limit=time_limit)
        except ValueError as e:  # the squared weight beyond the all-pairs limit
            certificate[weight] = {"available": False, "reason": str(e)}
            out[f"optimum_{weight}"] = None
            continue
        seconds = time.perf_counter() - t0
        info = res.info
        if not (info.get("optimal") and res.valid):
            raise RuntimeError(
                f"{inst.id}: the exact solver did not certify the {weight} optimum "
                f"(optimal={info.get('optimal')}, valid={res.valid}, gap={info.get('gap')})"
            )
        cached = cache.get((inst.sha256, weight))
        if cached is not None and cached != res.weight:
            raise RuntimeError(
                f"{inst.id}: re-certification failed for the {weight} weight: the cache "
                f"says {cached!r}, the exact solver now {res.weight!r}"
            )
        if cached is None:
            store_optimum(inst, weight, res.weight, path=optima_path)
        certificate[weight] = {
            "optimal": True,
            "lower_bound": float(info["lower_bound"]).hex(),
            "gap": float(info["gap"]),
            "valid": bool(res.valid),
        }
        out[f"optimum_{weight}"] = res.weight
        suffix = "" if weight == "euclidean" else "_squared"
        for baseline in ("delaunay", "greedy"):
            w = mwt.solve(inst, baseline, weight=weight).weight
            out[f"{baseline}_gap{suffix}"] = w / res.weight - 1.0
        if weight == "euclidean":
            out["skeleton_share"] = info["skeleton_edges"] / len(res.edges)
            out["holes_faces"] = int(info["nonsimple_faces"])
            out["exact_seconds"] = float(f"{seconds:.3g}")
    for baseline in ("delaunay", "greedy"):
        out.setdefault(f"{baseline}_gap_squared", None)
    out["certificate"] = json.dumps(certificate, sort_keys=True)
    return {k: out[k] for k in FEATURE_COLUMNS}
