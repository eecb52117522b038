"""GA throughput: generations per second at the declared defaults (popsize 50; issue 4).

Targets: >= 2,000 generations/s at n = 40 and >= 500 at n = 160 on one core.
The GA runs single-threaded in the calling thread (GIL released), so the
rate per CPU second of that thread (``time.thread_time``) is the one-core
figure even on a loaded machine; the wall-clock rate is reported too.
Memory: the bytes held by the two populations and the per-pair tables (the
core's own count), and the growth of the process's peak RSS during the run.
"""

from __future__ import annotations

import dataclasses
import resource
import time

import numpy as np

from mwt import _core
from mwt.solvers.ga import GaParams

TARGETS = {40: 2000.0, 160: 500.0}


def _rate(n: int, generations: int, seed: int = 1) -> dict:
    pts = np.random.default_rng(seed).uniform(0.0, 1000.0, (n, 2))
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    w0, c0 = time.perf_counter(), time.thread_time()
    params = dataclasses.asdict(GaParams(generations=generations))
    out = _core.ga_solve(pts, "euclidean", seed, params)
    cpu, wall = time.thread_time() - c0, time.perf_counter() - w0
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    gens = out["info"]["iterations"]
    target = TARGETS.get(n)
    return {
        "n": n,
        "popsize": params["popsize"],
        "generations": gens,
        "gen/s (cpu)": gens / cpu,
        "gen/s (wall)": gens / wall,
        "target gen/s": target if target is not None else "",
        "met": ("yes" if gens / cpu >= target else "no") if target is not None else "",
        "population MiB": out["info"]["memory_bytes"] / 2**20,
        "peak RSS growth MiB": (rss1 - rss0) / 1024,
    }


def run(quick: bool) -> tuple[str, list[dict]]:
    gens = (
        {12: 2000, 40: 2000, 80: 1000, 160: 500}
        if not quick
        else {12: 200, 40: 200, 80: 100, 160: 50}
    )
    rows = [_rate(n, g) for n, g in gens.items()]
    return "GA (GMWT) generations per second, the declared defaults", rows
