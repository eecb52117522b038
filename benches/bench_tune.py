"""Tuning benchmark: trials per minute of ``mwt tune +tune=aco_ld`` with a reduced
budget (C = 50 cycles, K = 20 ants; 16 LD instances x 2 seeds = 32 runs per
trial), with 1 and 2 worker processes, and the tuning overhead.

Each measurement is the real command (``python -m mwt.tuning.app``) on a fresh
study. For trials per minute the pruner is off, so that every trial does its
32 runs, and both worker counts run the same settings: the bench draws them
once (Optuna's RandomSampler, seed 0, over the study's space) and enqueues
them, so the speed-up compares the same work (each worker's own sampler would
otherwise draw other settings, whose ACO runs differ in cost). The speed-up
is also given corrected by the runs' own CPU seconds, as ``bench_runner``
does. The overhead is measured on a sampled study (sampler included), on the
enqueued ones, with the journal storage and with the shipped Wilcoxon racing
(a report and a pruning check after every run).

- trials per minute: over the span from the first trial's start to the last
  trial's end; in steady state, the sum over the workers of each one's
  trials per minute over its own span (the study's span also holds its
  tail, when one worker runs the last trial and the other has nothing left:
  up to one trial of an idle core, a large share of 12 trials, a small one
  of a real study's hundreds); and over the whole command (start-up and
  outputs included);
- overhead, everything but the solver's time (the solver's time includes the
  per-instance precomputation), two ways:
  - of the wall time (the target's definition): ``1 - sum(solver seconds) /
    (workers x span)``. On a loaded host the solver's and the rest's wall
    times stretch differently, so this moves with the load;
  - of the CPU time (load-independent): ``1 - solver CPU / CPU of the
    trials``, as the command reports it ("workers: ... s CPU in trials, ... s
    of it in the solver"): each worker's process CPU from its first trial on,
    and each run's CPU seconds times its solver share of the run's wall time.
    Start-up (imports, optima, worker processes) and outputs are not in it;
    they are in the trials per minute over the whole command.

Targets: >= 1.8x with 2 workers, overhead <= 5 %. The machine's load average
is in the rows: on a shared 2-core host a second worker only helps when a
core is free, so the speed-up is judged only on a quiet host.
"""

from __future__ import annotations

import os
import re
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
JOURNAL = ["storage.url=journal"]
#: a host whose 1-minute load average is below this before the bench is quiet
QUIET_LOAD = 1.0


#: the command's account of its workers' CPU (mwt.tuning.task.TuneSummary.text)
CPU_LINE = re.compile(r"workers: ([0-9.]+) s CPU in trials, ([0-9.]+) s of it in the solver")


def _settings(n: int) -> list[dict[str, Any]]:
    """``n`` settings of the study's space, drawn by Optuna's RandomSampler (seed 0)."""
    import optuna
    from hydra import compose, initialize_config_dir

    from mwt.runner.config import CONF_DIR
    from mwt.tuning.config import register_configs
    from mwt.tuning.setup import prepare

    register_configs()
    conf = initialize_config_dir(str(CONF_DIR), version_base="1.3")
    with tempfile.TemporaryDirectory() as tmp, conf:
        space = prepare(compose("tuning", overrides=[*STUDY, f"base={tmp}"])).space
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0))
    for _ in range(n):
        trial = study.ask()
        space.suggest(trial)
        study.tell(trial, 0.0)
    return [dict(t.params) for t in study.trials]


def _enqueue(settings: list[dict[str, Any]]) -> str:
    """The Hydra override that enqueues ``settings``."""

    def value(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        return f"'{v}'" if isinstance(v, str) else repr(v)

    entries = ("{" + ",".join(f"{k}:{value(v)}" for k, v in s.items()) + "}" for s in settings)
    return "enqueue=[" + ",".join(entries) + "]"


def _command(base: Path, name: str, trials: int, workers: int, extra: list[str]) -> list[str]:
    return [
        sys.executable,
        "-m",
        "mwt.tuning.app",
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


def _run(base: Path, cmd: list[str]) -> tuple[float, float, float]:
    """Run ``cmd``; its wall seconds and its workers' CPU seconds in trials and in the solver."""
    env = {**os.environ, "MWT_EXPERIMENTS": str(base)}
    t0 = time.perf_counter()
    out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    found = CPU_LINE.search(out.stdout)
    if out.returncode != 0 or found is None:
        raise RuntimeError(f"mwt tune failed:\n{out.stdout}\n{out.stderr}")
    return wall, float(found[1]), float(found[2])


def _trials(base: Path, name: str, extra: list[str]) -> list[Any]:
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    if extra == JOURNAL or "storage.url=journal" in extra:
        from optuna.storages import JournalStorage
        from optuna.storages.journal import JournalFileBackend

        storage: Any = JournalStorage(JournalFileBackend(str(base / name / "journal.log")))
    else:
        storage = f"sqlite:///{base / name / 'optuna.db'}"
    return optuna.load_study(study_name=name, storage=storage).get_trials(deepcopy=False)


def _measure(
    base: Path, name: str, trials: int, workers: int, extra: list[str]
) -> dict[str, float]:
    from mwt.store import load_runs

    s0, load0 = _steal_seconds(), os.getloadavg()[0]
    wall, cpu, solver_cpu = _run(base, _command(base, name, trials, workers, extra))
    stolen = (_steal_seconds() - s0) / (wall * (os.cpu_count() or 1))
    done = _trials(base, name, extra)
    start = min(t.datetime_start for t in done)
    end = max(t.datetime_complete for t in done)
    span = (end - start).total_seconds()
    runs = load_runs(name, base=base)
    solver = float(runs["solver_seconds"].sum())
    busy = _busy(done)
    return {
        "wall": wall,
        "span": span,
        "tpm": 60.0 * len(done) / span,
        "tpm_steady": sum(60.0 * n / b for n, b in busy),
        "tpm_wall": 60.0 * len(done) / wall,
        "overhead": 1.0 - solver / (workers * span),
        "overhead_steady": 1.0 - solver / sum(b for _, b in busy),
        "cpu_overhead": 1.0 - solver_cpu / cpu,
        "work": float(runs["cpu_seconds"].sum()),
        "runs": float(len(runs)),
        "steal": stolen,
        "load": max(load0, os.getloadavg()[0]),
    }


def _busy(done: list[Any]) -> list[tuple[int, float]]:
    """Per worker (the trials' ``worker`` attribute): its trials and the seconds
    from its first trial's start to its last trial's end.

    The sum of the workers' rates is the study's rate in steady state: the
    span of the whole study also holds its tail, where one worker has taken
    the last trial and the other has nothing left (up to a trial's time of
    one idle core, a large share of a 12-trial study, a small one of the
    hundreds of trials of a real one).
    """
    by: dict[str, list[Any]] = {}
    for t in done:
        by.setdefault(str(t.user_attrs.get("worker")), []).append(t)
    out = []
    for ts in by.values():
        start = min(t.datetime_start for t in ts)
        end = max(t.datetime_complete for t in ts)
        out.append((len(ts), (end - start).total_seconds()))
    return out


def rows_for(quick: bool, repeats: int) -> list[dict]:
    trials = 4 if quick else 12
    load_before = os.getloadavg()[0]
    got: dict[int, list[dict[str, float]]] = {1: [], 2: []}
    same = [*NO_PRUNER, _enqueue(_settings(trials))]
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp)
        for rep in range(repeats):  # interleaved, so that a burst of load hits both
            for workers in (1, 2):
                got[workers].append(_measure(base, f"w{workers}r{rep}", trials, workers, same))
        sampled = _measure(base, "sampled", trials, 1, NO_PRUNER)
        journal = _measure(base, "journal", trials, 1, [*NO_PRUNER, *JOURNAL])
        raced = _measure(base, "raced", trials, 1, [])  # the shipped Wilcoxon racing
    best = {w: max(v, key=lambda m: m["tpm"]) for w, v in got.items()}
    quiet = load_before < QUIET_LOAD and all(best[w]["steal"] < QUIET for w in best)

    def row(case: str, value: float, unit: str, target: str = "", met: Any = "") -> dict:
        return {"case": case, "value": value, "unit": unit, "target": target, "met": met}

    def each(ms: list[dict[str, float]], key: str, fmt: str) -> str:
        return ", ".join(fmt.format(m[key]) for m in ms)

    def load(ms: list[dict[str, float]]) -> str:
        return f"load average {each(ms, 'load', '{:.1f}')}"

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
                f"{w} worker(s), SQLite: trials/min, first trial start to last end "
                f"({trials} trials x 32 runs, the same enqueued settings, pruner off; "
                f"best of {repeats}: "
                f"{each(got[w], 'tpm', '{:.1f}')}; {load(got[w])})",
                best[w]["tpm"],
                "trials/min",
            )
        )
    rows.append(
        row(
            f"speed-up of 2 workers (trials/min; load average {load_before:.1f} before the bench)",
            speedup,
            "x",
            ">= 1.8",
            (speedup >= 1.8) if quiet else f"host busy (load {load_before:.1f})",
        )
    )
    rows.append(
        row("the same, median over repetitions, corrected by the runs' CPU seconds", corrected, "x")
    )
    steady = {w: max(v, key=lambda m: m["tpm_steady"]) for w, v in got.items()}
    rows.append(
        row(
            "2 worker(s), SQLite: trials/min in steady state, the sum of each worker's "
            "trials / (its first trial's start to its last trial's end), without the "
            f"study's tail (best of {repeats}: {each(got[2], 'tpm_steady', '{:.1f}')})",
            steady[2]["tpm_steady"],
            "trials/min",
        )
    )
    speedup_steady = steady[2]["tpm_steady"] / steady[1]["tpm_steady"]
    rows.append(
        row(
            "speed-up of 2 workers in steady state (the rate a study of many trials has)",
            speedup_steady,
            "x",
            ">= 1.8",
            (speedup_steady >= 1.8) if quiet else f"host busy (load {load_before:.1f})",
        )
    )
    for w in (1, 2):
        rows.append(
            row(
                f"{w} worker(s): trials/min over the whole command (start-up, outputs: "
                f"{each(got[w], 'wall', '{:.1f}')} s)",
                best[w]["tpm_wall"],
                "trials/min",
            )
        )
    cases = [
        ("1 worker, SQLite (the default storage), pruner off", [sampled]),
        ("1 worker, SQLite, pruner off, the enqueued settings (no sampling)", got[1]),
        ("2 workers, SQLite, pruner off, the enqueued settings", got[2]),
        ("1 worker, journal storage, pruner off", [journal]),
        ("1 worker, SQLite, the shipped Wilcoxon racing (a report + check per run)", [raced]),
    ]
    for label, ms in cases:
        steady_label = "2 workers" in label
        m = min(ms, key=lambda m: m["cpu_overhead"])
        rows.append(
            row(
                f"{label}: overhead, share of the CPU time of the trials "
                f"({each(ms, 'cpu_overhead', '{:.1%}')}; {load(ms)})",
                100.0 * m["cpu_overhead"],
                "%",
                "<= 5",
                m["cpu_overhead"] <= 0.05,
            )
        )
        m = min(ms, key=lambda m: m["overhead"])
        rows.append(
            row(
                f"{label}: overhead, share of the wall time, 1 - solver s / (workers x span) "
                f"({each(ms, 'overhead', '{:.1%}')})",
                100.0 * m["overhead"],
                "%",
                "<= 5",
                (m["overhead"] <= 0.05) if quiet else f"host busy (load {load_before:.1f})",
            )
        )
        if steady_label:
            m = min(ms, key=lambda m: m["overhead_steady"])
            rows.append(
                row(
                    f"{label}: overhead, share of the workers' busy time (steady state, "
                    f"without the tail: {each(ms, 'overhead_steady', '{:.1%}')})",
                    100.0 * m["overhead_steady"],
                    "%",
                    "<= 5",
                    (m["overhead_steady"] <= 0.05)
                    if quiet
                    else f"host busy (load {load_before:.1f})",
                )
            )
    return rows


def run(quick: bool) -> tuple[str, list[dict]]:
    return (
        "Tuning: aco_ld trials per minute (C=50, K=20) with 1 and 2 workers, overhead",
        rows_for(quick, repeats=1 if quick else 3),
    )


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    title, rows = run(ap.parse_args().quick)
    print(title)
    for r in rows:
        print(r)
