"""Local search over edge flips (solvers ``sa`` and ``hc``, issue 10): flip
evaluations per second at n = 40 and 160, and the final gap to the exact
optimum at an equal evaluation budget, with the ACO and GA defaults beside
them for context.

Rates are per CPU second of the calling thread (``time.thread_time``; the
core runs on it with the GIL released), so they stay meaningful on a shared
machine. The cost of building the start triangulation (and of the Python
call) is measured separately (a run with ``max_evaluations=1``) and
subtracted, so the rate is the search's own; the wall-clock rate beside it
uses the core's own clock (the trace's ``seconds``, which starts after the
start triangulation). An evaluation is one interior edge examined (legality and
O(1) delta); a flip is a move made.

Quality: 3 uniform instances per n (points in [0, 1000]^2, Euclidean
weight), the exact optimum from ``mwt.solve(..., "exact")``. "equal budget"
gives SA ``B`` flip evaluations, B = 50,000 = the evaluations of the ACO's
default run (K = 50 ants x C = 1000 cycles), its schedule stretched to fill
them (sweeps = B / (K_T m)); hill climbing stops at its local optimum, well
inside any budget. The ACO and GA count a whole triangulation as one
evaluation, so their rows show CPU seconds too.
"""

from __future__ import annotations

import math
import time
from functools import partial

import numpy as np

import mwt

BUDGET = 50_000  # evaluations of the ACO's default run (50 ants x 1000 cycles)


def _points(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(0.0, 1000.0, (n, 2))


def _cpu(f):  # type: ignore[no-untyped-def]
    c0, w0 = time.thread_time(), time.perf_counter()
    out = f()
    return out, time.thread_time() - c0, time.perf_counter() - w0


def _rate(n: int, solver: str, params: dict, min_evaluations: int) -> dict:
    """Repeat runs (seed 0, 1, ...) until ``min_evaluations``; rates net of the start."""
    pts = _points(n, 1)
    evals = flips = 0
    cpu = search_wall = start_cpu = 0.0
    seed = 0
    while evals < min_evaluations:
        r, c, _ = _cpu(partial(mwt.solve, pts, solver, seed=seed, **params))
        _, c1, _ = _cpu(
            lambda s=seed: mwt.solve(pts, solver, seed=s, **{**params, "max_evaluations": 1})
        )
        evals += r.evaluations
        flips += r.info["flips"]
        cpu += c
        search_wall += float(r.trace["seconds"][-1])
        start_cpu += c1
        seed += 1
    search = max(cpu - start_cpu, 1e-9)
    label = solver + (f" {params['variant']}" if "variant" in params else "")
    return {
        "n": n,
        "solver": label,
        "start": params.get("start", ""),
        "runs": seed,
        "evaluations": evals,
        "flips": flips,
        "M evals/s (cpu)": evals / search / 1e6,
        "M flips/s (cpu)": flips / search / 1e6,
        "M evals/s (wall, core's clock)": evals / search_wall / 1e6,
    }


def throughput(quick: bool) -> list[dict]:
    rows = []
    target = 300_000 if quick else 3_000_000
    for n in (40, 160):
        # SA: one long schedule (default alpha, p0, ratio), many moves per step.
        m = 3 * n - 3 - 2 * len(mwt._core.convex_hull(_points(n, 1)))
        sweeps = target / (135 * m)
        rows.append(_rate(n, "sa", {"start": "random", "sweeps": sweeps}, target))
        for variant in ("first", "best", "random"):
            rows.append(_rate(n, "hc", {"start": "random", "variant": variant}, target // 10))
    return rows


def quality(quick: bool) -> list[dict]:
    rows = []
    sizes = (40,) if quick else (40, 160)
    for n in sizes:
        instances = [_points(n, 100 + i) for i in range(2 if quick else 3)]
        opt = [mwt.solve(p, "exact").weight for p in instances]
        settings: list[tuple[str, str, dict]] = [
            ("greedy", "", {}),
            ("delaunay", "", {}),
            ("hc", "first, from delaunay", {"start": "delaunay"}),
            ("hc", "best, from delaunay", {"start": "delaunay", "variant": "best"}),
            ("hc", "first, from random", {"start": "random"}),
            ("hc", "random, from random", {"start": "random", "variant": "random"}),
            ("sa", "defaults", {}),
            ("sa", f"equal budget {BUDGET:,}", {"max_evaluations": BUDGET}),
            ("aco", "defaults", {}),
            ("ga", "defaults", {}),
        ]
        if quick:
            settings = [s for s in settings if s[0] not in ("aco", "ga")]
        for solver, label, params in settings:
            gaps, evals, cpus = [], [], []
            seeds = (0, 1) if solver in ("sa", "hc", "aco", "ga") else (0,)
            for pts, w in zip(instances, opt, strict=True):
                p = dict(params)
                if solver == "sa" and "max_evaluations" in p:
                    m = 3 * n - 3 - 2 * len(mwt._core.convex_hull(pts))
                    steps = math.floor(math.log(1e-3) / math.log(0.95)) + 1
                    p["sweeps"] = p["max_evaluations"] / (steps * m)
                for s in seeds:
                    r, c, _ = _cpu(partial(mwt.solve, pts, solver, seed=s, **p))
                    assert r.valid
                    gaps.append(100.0 * (r.weight / w - 1.0))
                    evals.append(r.evaluations)
                    cpus.append(c)
            rows.append(
                {
                    "n": n,
                    "solver": solver,
                    "setting": label,
                    "runs": len(gaps),
                    "mean gap %": float(np.mean(gaps)),
                    "max gap %": float(np.max(gaps)),
                    "mean evaluations": float(np.mean(evals)),
                    "mean cpu s": float(np.mean(cpus)),
                }
            )
    return rows


def run(quick: bool) -> list[tuple[str, list[dict]]]:
    return [
        ("Local search (sa, hc): flip evaluations per CPU second, random start", throughput(quick)),
        ("Local search (sa, hc): gap to the exact optimum, ACO and GA defaults", quality(quick)),
    ]
