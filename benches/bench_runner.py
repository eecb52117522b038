"""Runner benchmarks: orchestration overhead per run, and the joblib speed-up.

1. Overhead: a study whose solver is replaced by a stub returning a prepared
   ACO-sized result (n=160: 471 edges, a 1,000-cycle trace), so what is timed
   is planning (instance loading, parameter checks, keys), the claim, the
   record (JSON, atomic rename) and the progress bar. Target <= 5 ms per run,
   so the 5,760-run dorzan2012 study adds under 30 s.
2. Speed-up: the wall time of the whole ``mwt run`` command on the committed
   ``dorzan2012_smoke`` study (48 ACO runs with the paper's colony), basic
   launcher vs ``-m runner.shards=2 hydra/launcher=local`` (mwt's joblib
   launcher: 2 workers forked from the launching process), and for
   comparison the hydra-joblib-launcher plugin (2 loky workers). Target >= 1.8x.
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

ROOT = Path(__file__).resolve().parents[1]


def _compose(base: Path, overrides: list[str]) -> Any:
    from hydra import compose, initialize_config_dir

    from mwt.runner.config import CONF_DIR, register_configs

    register_configs()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        return compose("config", overrides=[f"base={base}", "runner.progress=true", *overrides])


def _stub_result(n_points: int = 160, cycles: int = 1000) -> Any:
    from mwt.result import Result
    from mwt.validation import ValidationReport

    m = 3 * n_points - 3 - 12
    rng = np.random.default_rng(0)
    edges = np.sort(rng.integers(0, n_points, size=(m, 2)), axis=1).astype(np.int32)
    trace = {"best": rng.uniform(4e6, 5e6, cycles), "iteration_best": rng.uniform(4e6, 6e6, cycles)}
    return Result(
        solver="stub",
        weight_type="squared",
        weight=4.5e6,
        edges=edges,
        seconds=0.0,
        params={},
        seed=0,
        validation=ValidationReport(True, n_points, m, m, []),
        trace=trace,
        evaluations=50_000,
    )


def _overhead_study(runs: int) -> list[str]:
    """A study shaped like dorzan2012: 16 LD instances x 2 settings x seeds."""
    from mwt.solvers.registry import SOLVERS, _load_builtin

    _load_builtin()
    ld = ["instance=collection", "instance.n=[40,80,120,160]", "instance.ids=[1,2,3,4]"]
    repeats = max(1, runs // 32)
    if "aco" in SOLVERS:
        return [*ld, "solver=aco", "+grid.beta=[1.0,5.0]", f"repeats={repeats}"]
    if "ga" in SOLVERS:
        return [*ld, "solver=ga", "+grid.popsize=[30,50]", f"repeats={repeats}"]
    seeds = "[" + ",".join(map(str, range(runs))) + "]"  # one run per generated instance
    return ["solver=delaunay", "instance.n=160", f"instance.seed={seeds}"]


def _clock() -> tuple[float, float]:
    return time.perf_counter(), time.process_time()


def _since(t: tuple[float, float]) -> tuple[float, float]:
    return time.perf_counter() - t[0], time.process_time() - t[1]


def overhead_rows(runs: int) -> list[dict]:
    import mwt.solvers
    from mwt.runner.plan import build_plan
    from mwt.runner.study import run_study
    from mwt.store import load_runs

    stub = _stub_result()
    real = mwt.solvers.solve
    mwt.solvers.solve = lambda *a, **k: stub  # type: ignore[assignment]
    try:
        with tempfile.TemporaryDirectory() as tmp:
            base = Path(tmp)
            cfg = _compose(base, [*_overhead_study(runs), "name=ovh"])
            t = _clock()
            plan = build_plan(cfg)
            plan_wall, plan_cpu = _since(t)
            n = len(plan.runs)
            t = _clock()
            s = run_study(cfg, plan=plan)
            exec_wall, exec_cpu = _since(t)
            assert s.done == n, s.text()
            t = _clock()
            s2 = run_study(cfg, plan=plan)
            skip_wall, _ = _since(t)
            assert s2.skipped == n
            import pandas  # noqa: F401  (its import time is not load_runs' cost)

            t = _clock()
            df = load_runs("ovh", base=base)
            load_wall, _ = _since(t)
            assert len(df) == n
    finally:
        mwt.solvers.solve = real  # type: ignore[assignment]
    ms = 1e3 / n
    wall, cpu = (plan_wall + exec_wall) * ms, (plan_cpu + exec_cpu) * ms

    def row(case: str, value: float, unit: str = "ms/run", target: str = "", met: Any = "") -> dict:
        return {"case": case, "value": value, "unit": unit, "target": target, "met": met}

    return [
        row(
            f"plan: {n} runs of {plan.n_instances} instances ({plan.runs[0].solver})",
            plan_wall * ms,
        ),
        row("execute + record + progress (solver stubbed)", exec_wall * ms),
        row("orchestration overhead per run, wall", wall, target="<= 5", met=wall <= 5.0),
        row(
            "orchestration overhead per run, CPU (what the code costs, load aside)",
            cpu,
            target="<= 5",
            met=cpu <= 5.0,
        ),
        row("resume: skip a stored run", skip_wall * ms),
        row("load_runs", load_wall * ms, unit="ms/record"),
    ]


def _smoke_study(quick: bool) -> tuple[str, list[str]]:
    """The committed dorzan2012_smoke study as it is (``--quick``: 100 cycles, not 1000)."""
    if quick:
        return "dorzan2012_smoke with 100 cycles (--quick)", [
            "+experiment=dorzan2012_smoke",
            "solver.cycles=100",
        ]
    return "dorzan2012_smoke (48 ACO runs, C=1000, K=50)", ["+experiment=dorzan2012_smoke"]


def _steal_seconds() -> float:
    """CPU time the hypervisor gave to other guests, all cores (``/proc/stat``)."""
    try:
        fields = Path("/proc/stat").read_text().split("\n", 1)[0].split()
        return int(fields[8]) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return 0.0


def _timed_cli(base: Path, args: list[str]) -> dict[str, float]:
    """Wall seconds of the command, CPU seconds of all its processes, and the share
    of the machine's CPU time stolen by the hypervisor meanwhile."""
    import resource

    env = {**os.environ, "MWT_EXPERIMENTS": str(base)}
    cmd = [sys.executable, "-m", "mwt.runner.app", "runner.progress=false", *args]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    s0 = _steal_seconds()
    t0 = time.perf_counter()
    out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    elapsed = time.perf_counter() - t0
    stolen = _steal_seconds() - s0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{out.stdout}\n{out.stderr}")
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return {"wall": elapsed, "cpu": cpu, "steal": stolen / (elapsed * (os.cpu_count() or 1))}


#: The launchers compared: the basic one, mwt's local launcher (workers forked from
#: the launching process) and the hydra-joblib-launcher plugin (loky: fresh workers).
LAUNCHERS = {
    "basic": [],
    "local": ["-m", "runner.shards=2", "hydra/launcher=local"],
    "joblib": ["-m", "runner.shards=2", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
}

#: Above this share of stolen CPU time a wall-clock comparison measures the host.
QUIET = 0.05


def speedup_rows(quick: bool, repeats: int) -> list[dict]:
    """Each launcher ``repeats`` times, interleaved (so that a burst of load hits all
    three alike); the speed-up is of the fastest times."""
    label, study = _smoke_study(quick)
    got: dict[str, list[dict[str, float]]] = {k: [] for k in LAUNCHERS}
    from mwt.store import load_runs

    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(repeats):
            for name, args in LAUNCHERS.items():
                m = _timed_cli(Path(tmp), [*study, f"name={name}{rep}", *args])
                # The CPU seconds of the runs themselves: the same work every time, so
                # their ratio is how fast the (shared, throttled) host was meanwhile.
                m["work"] = float(load_runs(f"{name}{rep}", base=tmp)["cpu_seconds"].sum())
                got[name].append(m)
    best = {k: min(v, key=lambda m: m["wall"]) for k, v in got.items()}
    quiet = all(best[k]["steal"] < QUIET for k in ("basic", "local"))

    def row(case: str, value: float, unit: str = "s", target: str = "", met: Any = "") -> dict:
        return {"case": case, "value": value, "unit": unit, "target": target, "met": met}

    def times(name: str) -> str:
        each = ", ".join(f"{m['wall']:.1f} s ({m['steal']:.0%} stolen)" for m in got[name])
        return f"best of {repeats}: {each}"

    def paired(name: str) -> float:
        """Median over the repetitions of basic / launcher, each corrected for the
        host's speed: (wall_basic / wall) x (work / work_basic)."""
        ratios = [
            (b["wall"] / m["wall"]) * (m["work"] / b["work"])
            for b, m in zip(got["basic"], got[name], strict=True)
        ]
        return float(np.median(ratios))

    local = best["basic"]["wall"] / best["local"]["wall"]
    plugin = best["basic"]["wall"] / best["joblib"]["wall"]
    return [
        row(f"basic launcher, {label}; {times('basic')}", best["basic"]["wall"]),
        row(f"hydra/launcher=local, 2 forked workers; {times('local')}", best["local"]["wall"]),
        row(
            "speed-up of 2 workers over basic (hydra/launcher=local)",
            local,
            unit="x",
            target=">= 1.8",
            met=(local >= 1.8) if quiet else f"host busy (> {QUIET:.0%} stolen)",
        ),
        row(
            f"hydra/launcher=joblib, the plugin's 2 loky workers; {times('joblib')}",
            best["joblib"]["wall"],
        ),
        row("speed-up of 2 workers over basic (hydra/launcher=joblib, loky)", plugin, unit="x"),
        row(
            "the same, hydra/launcher=local, median over repetitions, corrected for the "
            "host's speed by the runs' own CPU seconds",
            paired("local"),
            unit="x",
        ),
        row("the same, hydra/launcher=joblib", paired("joblib"), unit="x"),
        row(
            "CPU seconds of the runs themselves, basic, per repetition",
            got["basic"][0]["work"],
            unit="s (" + ", ".join(f"{m['work']:.1f}" for m in got["basic"]) + ")",
        ),
        row("CPU seconds, basic (all processes)", best["basic"]["cpu"]),
        row("CPU seconds, hydra/launcher=local (all processes)", best["local"]["cpu"]),
        row("CPU seconds, hydra/launcher=joblib (all processes)", best["joblib"]["cpu"]),
    ]


def run(quick: bool) -> tuple[str, list[dict]]:
    rows = overhead_rows(100 if quick else 500)
    rows += speedup_rows(quick, repeats=1 if quick else 3)
    return "Runner: orchestration overhead and joblib speed-up", rows


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    title, rows = run(ap.parse_args().quick)
    print(title)
    for r in rows:
        print(r)
