"""Tuning benchmark: trials per minute of ``mwt tune +tune=aco_ld`` with a reduced
budget (C = 50 cycles, K = 20 ants; 16 LD instances x 2 seeds = 32 runs per
trial), with 1 and 2 worker processes, and the tuning overhead.

Each measurement is the real command (``python -m mwt.tuning.app``) on a fresh
SQLite study. The pruner is off so that every trial does its 32 runs and the
trials of the two cases are the same amount of work per trial (TPE still
chooses different settings, whose ACO runs differ in cost, so the speed-up is
also given corrected by the runs' own CPU seconds, as ``bench_runner`` does).
One more case runs the shipped Wilcoxon pruner, whose racing reports every
run to the storage, for its overhead.

- trials per minute: over the span from the first trial's start to the last
  trial's end (steady state), and over the whole command (start-up included);
- overhead: everything but the solver's time (which includes the per-instance
  precomputation), as a share of the workers' wall time over the span,
  ``1 - sum(solver seconds) / (workers x span)``. Targets: >= 1.8x with 2
  workers, overhead <= 5 %. The machine's load average is in the rows: on a
  shared 2-core host a second worker only helps when a core is free.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from benches.bench_runner import QUIET, _steal_seconds

ROOT = Path(__file__).resolve().parents[1]

STUDY = ["+tune=aco_ld", "budget.cycles=50", "budget.ants=20", "enqueue=[]"]
NO_PRUNER = ["pruner.name=none"]


def _measure(
    base: Path, name: str, trials: int, workers: int, extra: list[str] = NO_PRUNER
) -> dict[str, float]:
    import optuna

    from mwt.store import load_runs

    args = [
        *STUDY,
        *extra,
        f"name={name}",
        f"n_trials={trials}",
        f"n_workers={workers}",
        "progress=false",
        "outputs.plots=false",
        f"outputs.solver_dir={base}/tuned",
        f"outputs.reports={base}/reports",
    ]
    env = {**os.environ, "MWT_EXPERIMENTS": str(base)}
    s0 = _steal_seconds()
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-m", "mwt.tuning.app", *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    wall = time.perf_counter() - t0
    stolen = (_steal_seconds() - s0) / (wall * (os.cpu_count() or 1))
    if out.returncode != 0:
        raise RuntimeError(f"mwt tune failed:\n{out.stdout}\n{out.stderr}")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(study_name=name, storage=f"sqlite:///{base / name / 'optuna.db'}")
    done = study.get_trials(deepcopy=False)
    start = min(t.datetime_start for t in done)
    end = max(t.datetime_complete for t in done)
    span = (end - start).total_seconds()
    runs = load_runs(name, base=base)
    solver = float(runs["solver_seconds"].sum())
    return {
        "wall": wall,
        "span": span,
        "tpm": 60.0 * len(done) / span,
        "tpm_wall": 60.0 * len(done) / wall,
        "overhead": 1.0 - solver / (workers * span),
        "work": float(runs["cpu_seconds"].sum()),
        "runs": float(len(runs)),
        "steal": stolen,
        "load": os.getloadavg()[0],
    }


def rows_for(quick: bool, repeats: int) -> list[dict]:
    trials = 4 if quick else 12
    got: dict[int, list[dict[str, float]]] = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(repeats):  # interleaved, so that a burst of load hits both
            for workers in (1, 2):
                got[workers].append(_measure(Path(tmp), f"w{workers}r{rep}", trials, workers))
        # the shipped pruner (Wilcoxon): each run is reported to the storage
        raced = _measure(Path(tmp), "raced", trials, 1, extra=[])
    best = {w: max(v, key=lambda m: m["tpm"]) for w, v in got.items()}
    quiet = all(best[w]["steal"] < QUIET for w in best)

    def row(case: str, value: float, unit: str, target: str = "", met: Any = "") -> dict:
        return {"case": case, "value": value, "unit": unit, "target": target, "met": met}

    def each(w: int, key: str, fmt: str) -> str:
        return ", ".join(fmt.format(m[key]) for m in got[w])

    speedup = best[2]["tpm"] / best[1]["tpm"]
    corrected = float(
        np.median(
            [
                (b["span"] / m["span"]) * (m["work"] / b["work"])
                for b, m in zip(got[1], got[2], strict=True)
            ]
        )
    )
    rows = []
    for w in (1, 2):
        rows.append(
            row(
                f"{w} worker(s): trials/min, first trial start to last end "
                f"({trials} trials x 32 runs; best of {repeats}: {each(w, 'tpm', '{:.1f}')}; "
                f"stolen CPU {each(w, 'steal', '{:.0%}')}; load average "
                f"{each(w, 'load', '{:.1f}')})",
                best[w]["tpm"],
                "trials/min",
            )
        )
        rows.append(
            row(
                f"{w} worker(s): trials/min over the whole command (start-up, outputs)",
                best[w]["tpm_wall"],
                "trials/min",
            )
        )
        rows.append(
            row(
                f"{w} worker(s): overhead, 1 - solver seconds / (workers x span) "
                f"({each(w, 'overhead', '{:.1%}')})",
                100.0 * best[w]["overhead"],
                "%",
                "<= 5",
                best[w]["overhead"] <= 0.05,
            )
        )
    rows.append(
        row(
            "1 worker, the shipped Wilcoxon pruner (a report per run; trials pruned): overhead",
            100.0 * raced["overhead"],
            "%",
            "<= 5",
            raced["overhead"] <= 0.05,
        )
    )
    rows.append(
        row(
            "speed-up of 2 workers (trials/min)",
            speedup,
            "x",
            ">= 1.8",
            (speedup >= 1.8) if quiet else f"host busy (> {QUIET:.0%} stolen)",
        )
    )
    rows.append(
        row(
            "the same, median over repetitions, corrected by the runs' own CPU seconds",
            corrected,
            "x",
        )
    )
    return rows


def run(quick: bool) -> tuple[str, list[dict]]:
    return (
        "Tuning: aco_ld trials per minute (C=50, K=20) with 1 and 2 workers, overhead",
        rows_for(quick, repeats=1 if quick else 2),
    )


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    title, rows = run(ap.parse_args().quick)
    print(title)
    for r in rows:
        print(r)
