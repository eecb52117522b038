"""ACO-MWT speed: per-ant construction, full paper runs (C=1000, K=50), the
projected wall time of the paper's campaign, and memory.

Times are the CPU time of the calling thread (``time.thread_time``; the Rust
core runs on it with the GIL released), which stays meaningful on a shared
machine; wall times are shown beside them.
"""

from __future__ import annotations

import dataclasses
import os
import resource
import time

import numpy as np

from mwt import _core
from mwt.solvers.aco import INSTANCE_PARAMS, AcoParams

PER_ANT_TARGET_US = 50.0  # at n = 160
FULL_RUN_TARGET_S = 3.0  # at n = 160, C = 1000, K = 50
CAMPAIGN_TARGET_H = 2.0  # 16 instances x 12 settings x 30 seeds on 2 cores


def _points(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(0, 1000, size=(n, 2))


def _timed(f):  # type: ignore[no-untyped-def]
    c0, w0 = time.thread_time(), time.perf_counter()
    out = f()
    return out, time.thread_time() - c0, time.perf_counter() - w0


def _run_params(**over: object) -> dict:
    """The declared defaults with ``over``, as the facade passes them to a run."""
    p = dataclasses.asdict(AcoParams(**over))
    return {k: v for k, v in p.items() if k not in INSTANCE_PARAMS}


def _rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def run(quick: bool) -> tuple[str, list[dict]]:
    rows: list[dict] = []
    cycles = 100 if quick else 1000
    reps = 500 if quick else 3000
    run_cpu: dict[int, float] = {}
    for n in (40, 80, 120, 160, 200):
        pts = _points(n, n)
        inst, build_cpu, _ = _timed(lambda pts=pts: _core.AcoInstance(pts, "all", "rng"))
        _, ant_cpu, ant_wall = _timed(lambda inst=inst: inst.construct_ants(reps, 1, 0))
        # Full paper run at the paper's best setting, and beta = 1 (the other
        # half of its 12 settings) for the campaign projection.
        out, cpu5, wall5 = _timed(
            lambda inst=inst: inst.run("squared", 1, _run_params(cycles=cycles))
        )
        short = max(1, cycles // 5)
        _, cpu1, _ = _timed(
            lambda inst=inst, short=short: inst.run(
                "squared", 1, _run_params(cycles=short, beta=1.0)
            )
        )
        scale = 1000 / cycles
        full5, full1 = cpu5 * scale, cpu1 * 1000 / short
        run_cpu[n] = 0.5 * (full5 + full1)
        per_ant_us = ant_cpu / reps * 1e6
        row = {
            "n": n,
            "candidates": "all",
            "free edges": inst.n_candidates,
            "build s (cpu)": round(build_cpu, 3),
            "per ant us (cpu)": round(per_ant_us, 1),
            "per ant us (wall)": round(ant_wall / reps * 1e6, 1),
            "run C=1000 K=50 s (cpu)": round(full5, 2),
            "run s (wall)": round(wall5 * scale, 2),
            "run beta=1 s (cpu)": round(full1, 2),
            "table MB (start=none only)": round(_core.crossing_table_bytes(n) / 2**20, 1),
            "instance MB": round(inst.nbytes / 2**20, 2),
            "target": "",
            "met": "",
        }
        if n == 160:
            row["target"] = f"<= {PER_ANT_TARGET_US:g} us/ant, <= {FULL_RUN_TARGET_S:g} s/run"
            row["met"] = (
                f"per ant {per_ant_us <= PER_ANT_TARGET_US}, run {full5 <= FULL_RUN_TARGET_S}"
            )
        rows.append(row)
        assert out["info"]["stop_reason"] == "iterations"
    # The paper's campaign: 4 instances of each n in 40..160, 12 settings
    # (beta in {1,5} x rho x elit; half the runs per beta), 30 seeds, 2 cores.
    campaign_s = sum(4 * 12 * 30 * run_cpu[n] for n in (40, 80, 120, 160)) / 2
    rows.append(
        {
            "n": "40..160",
            "candidates": "all",
            "free edges": "",
            "build s (cpu)": "",
            "per ant us (cpu)": "",
            "per ant us (wall)": "",
            "run C=1000 K=50 s (cpu)": "",
            "run s (wall)": "",
            "run beta=1 s (cpu)": "",
            "table MB (start=none only)": "",
            "instance MB": "",
            "target": f"campaign 5760 runs on 2 cores <= {CAMPAIGN_TARGET_H:g} h: "
            f"projected {campaign_s / 3600:.2f} h",
            "met": str(campaign_s / 3600 <= CAMPAIGN_TARGET_H),
        }
    )
    # Restricted candidates for large n.
    for n in (1000,) if quick else (1000, 10_000):
        pts = _points(n, n)
        for cand in ("local", "diamond"):
            inst, build_cpu, _ = _timed(
                lambda pts=pts, cand=cand: _core.AcoInstance(pts, cand, "rng")
            )
            k = 20 if n <= 1000 else 3
            _, ant_cpu, ant_wall = _timed(lambda inst=inst, k=k: inst.construct_ants(k, 1, 0))
            rows.append(
                {
                    "n": n,
                    "candidates": cand,
                    "free edges": inst.n_candidates,
                    "build s (cpu)": round(build_cpu, 3),
                    "per ant us (cpu)": round(ant_cpu / k * 1e6, 1),
                    "per ant us (wall)": round(ant_wall / k * 1e6, 1),
                    "run C=1000 K=50 s (cpu)": "",
                    "run s (wall)": "",
                    "run beta=1 s (cpu)": "",
                    "table MB (start=none only)": "",
                    "instance MB": round(inst.nbytes / 2**20, 2),
                    "target": "<= 1024 MB" if n == 10_000 else "",
                    "met": str(_rss_mb() <= 1024) if n == 10_000 else "",
                }
            )
    load = " ".join(f"{v:.1f}" for v in os.getloadavg())
    rows.append(
        {k: "" for k in rows[0]}
        | {"n": "process", "target": f"max RSS {_rss_mb():.0f} MB; load average {load}"}
    )
    title = "ACO-MWT (criterion 1, beta=5, rho=0.25, elitist, squared weight)"
    if quick:
        title += f" [quick: C={cycles}, scaled to 1000]"
    return title, rows


if __name__ == "__main__":
    t, r = run(quick=False)
    print(t)
    for row in r:
        print(row)
