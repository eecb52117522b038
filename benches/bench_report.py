"""Report benchmark: ``mwt report`` of the full dorzan2012 study (5,760 ACO runs).

The runs are synthesised, not solved: the study's real plan (``+experiment=
dorzan2012``: 16 instances x 12 settings x 30 seeds, plus the greedy, Delaunay
and exact baseline parts) is written into a temporary store by the real
writer (``mwt.store.RunStore.write``), each ACO record of the real shape: a
1,000-cycle trace (iteration, evaluations, seconds, best, iteration_best),
the instance's real-sized edge list (its Delaunay edges), the info fields.
The baseline records are real solver results. What is timed is the whole
``mwt report dorzan2012`` command in a subprocess: loading the records,
every table, the statistics, the anytime analysis and every figure (PNG and
SVG). Target: <= 30 s wall and <= 2 GB peak memory.

:func:`synthesise` is also what the analysis tests use for stores of that
shape at a small size.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def compose(base: Path, overrides: list[str]) -> Any:
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir

    from mwt.runner.config import CONF_DIR, register_configs

    register_configs()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        return hydra_compose(
            "config", overrides=[f"base={base}", "runner.progress=false", *overrides]
        )


def _quality(params: dict[str, Any]) -> float:
    """A final gap (percent) that depends on the setting as the paper's results do:
    beta = 5 and the elitist rule are better."""
    gap = 2.5 if params.get("beta", 1.0) < 3 else 1.0
    if not params.get("elitist", False):
        gap *= 1.3
    return gap * (1.0 + 0.2 * params.get("rho", 0.25))


def synthesise(
    base: Path,
    overrides: list[str],
    *,
    seed: int = 0,
    skip: float = 0.0,
) -> tuple[str, int]:
    """Write a synthetic study of the ACO's record shape into ``base``.

    ``overrides`` compose the study (e.g. ``["+experiment=dorzan2012"]``); its
    config is saved as the runner saves it. ``skip`` drops that share of the
    metaheuristic runs (a partial study). Returns (study name, records written).
    """
    from omegaconf import OmegaConf

    import mwt
    from mwt.optima import optimum
    from mwt.runner.execute import provenance
    from mwt.runner.plan import build_plan
    from mwt.solvers import get_solver
    from mwt.store import RunStore
    from mwt.store.records import SCHEMA_VERSION

    cfg = compose(base, overrides)
    plan = build_plan(cfg)
    store = RunStore.for_experiment(plan.experiment, base)
    store.runs_dir.mkdir(parents=True, exist_ok=True)
    (store.root / "study.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    rng = np.random.default_rng(seed)
    prov = provenance()
    cache: dict[tuple[str, str], tuple[np.ndarray, float]] = {}
    written = 0
    for run in plan.runs:
        ck = (run.instance.sha256, run.weight)
        if ck not in cache:
            dt = mwt.solve(run.instance, "delaunay", weight=run.weight)
            cache[ck] = (np.asarray(dt.edges, dtype=np.int32), optimum(run.instance, run.weight))
        edges, opt = cache[ck]
        stochastic = get_solver(run.solver).stochastic
        if stochastic and skip and rng.random() < skip:
            continue
        rec: dict[str, Any] = {
            "schema": SCHEMA_VERSION,
            "key": run.key,
            "solver_version": get_solver(run.solver).fingerprint,
            "experiment": plan.experiment,
            "part": run.part,
            "status": "ok",
            "error": None,
            "instance_id": run.instance.id,
            "instance_sha256": run.instance.sha256,
            "n": run.instance.n,
            "solver": run.solver,
            "params": run.params,
            "seed": run.seed,
            "weight": run.weight,
            "valid": True,
            "problems": [],
        }
        if stochastic:
            cycles = int(run.params.get("cycles", 1000))
            ants = int(run.params.get("ants", 50))
            t = np.arange(1, cycles + 1)
            final = _quality(run.params) * rng.uniform(0.6, 1.4) * (run.instance.n / 80) ** 0.5
            if run.instance.n <= 40 and rng.random() < 0.15:
                final = 0.0  # some runs find the optimum: ties on Best
            tau = cycles * rng.uniform(0.05, 0.3)
            gap = final + (20.0 - final) * np.exp(-t / tau)
            steps = np.floor(gap * 20) / 20  # improvements come in steps
            steps[-1] = final
            best = opt * (1 + np.minimum.accumulate(np.maximum(steps, final)) / 100)
            secs = np.linspace(0.002, 0.002 * cycles * run.instance.n / 40, cycles)
            rec.update(
                best_weight=float(best[-1]),
                trace={
                    "iteration": t.astype(np.int64),
                    "evaluations": (t * ants).astype(np.uint64),
                    "seconds": secs,
                    "best": best,
                    "iteration_best": best * (1 + rng.uniform(0, 0.01, cycles)),
                },
                evaluations=cycles * ants,
                solver_seconds=float(secs[-1]),
                edges=edges,
                info={
                    "stop_reason": "iterations",
                    "iterations": cycles,
                    "best_iteration": int(np.argmin(best)) + 1,
                },
            )
        else:
            res = mwt.solve(run.instance, run.solver, weight=run.weight, **run.params)
            rec.update(
                best_weight=float(res.weight),
                trace={str(k): np.asarray(v) for k, v in res.trace.items()},
                evaluations=int(res.evaluations),
                solver_seconds=float(res.seconds),
                edges=np.asarray(res.edges, dtype=np.int32),
                info=dict(res.info),
            )
        rec.update(wall_seconds=rec["solver_seconds"], cpu_seconds=rec["solver_seconds"])
        rec["start_time"] = "2026-01-01T00:00:00.000+00:00"
        rec.update(prov)
        store.write(rec)
        written += 1
    return plan.experiment, written


def _report(base: Path, name: str, out: Path) -> dict[str, float]:
    """Time ``mwt report NAME`` in a subprocess: wall, CPU and peak memory."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "mwt.cli", "report", name, "--base", str(base), "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise RuntimeError(f"mwt report failed: {proc.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall_s": wall, "cpu_s": cpu, "peak_mb": after.ru_maxrss / 1024}


def run(quick: bool = False) -> tuple[str, list[dict]]:
    overrides = ["+experiment=dorzan2012"]
    if quick:
        overrides += ["instance.ids=[LD40-1,LD80-1]", "repeats=5"]
    with tempfile.TemporaryDirectory(prefix="mwt-bench-report-") as tmp:
        base = Path(tmp) / "exp"
        t0 = time.perf_counter()
        name, records = synthesise(base, overrides)
        synth = time.perf_counter() - t0
        size = sum(p.stat().st_size for p in (base / name / "runs").rglob("*.json"))
        load = os.getloadavg()[0]
        m = _report(base, name, Path(tmp) / "reports")
    return (
        "Report of the dorzan2012 study (synthesised records, real writer; `mwt report`)",
        [
            {
                "records": records,
                "store_mb": round(size / 2**20, 1),
                "synthesis_s": round(synth, 1),
                "report_wall_s": round(m["wall_s"], 1),
                "report_cpu_s": round(m["cpu_s"], 1),
                "peak_mb": round(m["peak_mb"]),
                "load_avg": round(load, 1),
                "target": "<= 30 s, <= 2048 MB",
                "met": m["wall_s"] <= 30 and m["peak_mb"] <= 2048,
                # On a shared machine (load above the 2 cores) wall time is mostly
                # waiting: the CPU time is the figure a free machine would show.
                "met_cpu": m["cpu_s"] <= 30 and m["peak_mb"] <= 2048,
            }
        ],
    )


if __name__ == "__main__":  # pragma: no cover
    title, rows = run(quick="--quick" in sys.argv)
    print(title)
    for r in rows:
        print(r)
