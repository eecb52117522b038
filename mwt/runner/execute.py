"""Execute one planned run and turn its outcome into a store record."""

from __future__ import annotations

import functools
import os
import platform
import socket
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np

from mwt import solvers  # (solvers.solve: looked up per run, as tests replace it)
from mwt.runner.plan import Run
from mwt.store.records import SCHEMA_VERSION

#: Packages whose versions each record carries (they can change a result or its analysis).
PACKAGES = ("numpy", "scipy", "pandas", "hydra-core", "optuna")


@functools.cache
def provenance() -> dict[str, Any]:
    """Package versions, git commit and state, Python and host, computed once per process."""
    from importlib import metadata

    import mwt

    versions = {}
    for pkg in PACKAGES:
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    return {
        "mwt_version": mwt.__version__,
        "git_commit": git_commit(),
        "git_dirty": git_dirty(),
        "python": platform.python_version(),
        "versions": versions,
        "host": socket.gethostname(),
        "pid": os.getpid(),
    }


def _git(*args: str) -> str | None:
    src = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", *args], cwd=src, capture_output=True, text=True, timeout=10, check=False
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout if out.returncode == 0 else None


def git_dirty() -> bool | None:
    """Whether tracked files of the source tree differ from HEAD (None outside git)."""
    out = _git("status", "--porcelain", "--untracked-files=no")
    return None if out is None else bool(out.strip())


def git_commit() -> str:
    """``git rev-parse HEAD`` of the source tree, or ``"unknown"`` outside a repository."""
    sha = (_git("rev-parse", "HEAD") or "").strip()
    return sha or "unknown"


def start_time() -> str:
    """Now in UTC as ``datetime.now(UTC).isoformat(timespec="milliseconds")`` writes it
    (``2026-12-24T02:13:05.042+00:00``), a quarter of its cost: the part up to the
    seconds is formatted once per second (this runs once per run, right after the
    previous one, when Python's caches are cold)."""
    global _second
    sec, ns = divmod(time.time_ns(), 1_000_000_000)
    if sec != _second[0]:
        _second = (sec, time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(sec)))
    return f"{_second[1]}.{ns // 1_000_000:03d}+00:00"


#: (the second, its formatted prefix) of the last :func:`start_time`
_second: tuple[int, str] = (-1, "")


def execute(run: Run, experiment: str) -> dict[str, Any]:
    """Run the solver and build the record; a solver error becomes a failed record."""
    start = start_time()
    wall0 = time.perf_counter()
    cpu0 = time.process_time()
    rec: dict[str, Any] = {
        "schema": SCHEMA_VERSION,
        "key": run.key,
        "solver_version": solvers.get_solver(run.solver).fingerprint,
        "experiment": experiment,
        "part": run.part,
        "status": "failed",
        "error": None,
        "instance_id": run.instance.id,
        "instance_sha256": run.instance.sha256,
        "n": run.instance.n,
        "solver": run.solver,
        "params": run.params,
        "seed": run.seed,
        "weight": run.weight,
        "best_weight": None,
        "trace": {},
        "evaluations": 0,
        "solver_seconds": None,
        "valid": False,
        "problems": [],
        "edges": [],
        "info": {},
    }
    try:
        res = solvers.solve(
            run.instance, run.solver, weight=run.weight, seed=run.seed, **run.params
        )
    except Exception as e:  # a solver error is recorded, not raised
        rec["error"] = f"{type(e).__name__}: {e}"
    else:
        # (assignments to the keys above: the record's key order stays that of the dict)
        report = res.validation
        rec["best_weight"] = float(res.weight)
        rec["trace"] = dict(res.trace)  # arrays already (protocol.checked_trace)
        rec["evaluations"] = int(res.evaluations)
        rec["solver_seconds"] = float(res.seconds)
        rec["valid"] = valid = bool(report.valid)
        rec["problems"] = list(report.problems)
        rec["edges"] = np.asarray(res.edges, dtype=np.int32)
        rec["info"] = dict(res.info)
        if valid:
            rec["status"] = "ok"
        else:
            shown = "; ".join(report.problems[:3])
            rec["error"] = f"invalid triangulation: {shown}"
    rec["wall_seconds"] = time.perf_counter() - wall0
    rec["cpu_seconds"] = time.process_time() - cpu0
    rec["start_time"] = start
    rec.update(provenance())
    return rec
