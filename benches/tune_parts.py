"""Where a tuning trial's time goes: one 1-worker study of ``aco_ld`` (C = 50,
K = 20, 12 trials x 32 runs, SQLite, pruner off), in process, with a
wall-clock wrapper around each part of the trial loop.

    python -m benches.tune_parts [HYDRA OVERRIDES...]

Prints the command's own overhead line, then milliseconds per trial for each
part (a part's figure includes the parts it calls: ``result`` holds
``execute``, which holds ``spec.solve``, which holds the solver and
``validate``). The wrappers cost a few microseconds per call themselves;
judge a change by the first line (the worker's CPU account), alternating
runs of the old and new code.
"""

from __future__ import annotations

import collections
import functools
import os
import sys
import tempfile
import time
from collections.abc import Callable
from typing import Any

SECONDS: collections.defaultdict[str, float] = collections.defaultdict(float)
CALLS: collections.Counter[str] = collections.Counter()

STUDY = [
    "+tune=aco_ld",
    "budget.cycles=50",
    "budget.ants=20",
    "enqueue=[]",
    "pruner.name=none",
    "name=parts",
    "n_trials=12",
    "n_workers=1",
    "progress=false",
    "outputs.plots=false",
]


def _wrap(owner: Any, name: str, label: str) -> None:
    f: Callable[..., Any] = getattr(owner, name)

    @functools.wraps(f)
    def timed(*args: Any, **kwargs: Any) -> Any:
        t = time.perf_counter()
        try:
            return f(*args, **kwargs)
        finally:
            SECONDS[label] += time.perf_counter() - t
            CALLS[label] += 1

    setattr(owner, name, timed)


def main(overrides: list[str]) -> None:
    import optuna
    from hydra import compose, initialize_config_dir

    import mwt.solvers.registry as registry
    import mwt.store.files as files
    import mwt.tuning.racing as racing
    import mwt.tuning.space as space
    import mwt.tuning.worker as worker
    from mwt.runner.config import CONF_DIR
    from mwt.tuning.config import register_configs
    from mwt.tuning.task import run_tuning

    _wrap(worker, "_run_trial", "trial")
    _wrap(racing.Race, "objective", "objective")
    _wrap(racing.Race, "result", "result")
    _wrap(racing, "execute", "execute")
    _wrap(registry.SolverSpec, "solve", "spec.solve")
    _wrap(registry, "validate_weighed", "validate")
    _wrap(files.RunStore, "write", "store.write")
    _wrap(files, "dumps_bytes", "dumps")
    _wrap(racing.Race, "stored", "stored")  # the lookup under the claim
    if hasattr(files, "SegmentWriter"):  # (records in segments: mwt/store/segments.py)
        _wrap(files.SegmentWriter, "append", "segment.append")
    _wrap(space.SearchSpace, "suggest", "suggest")
    _wrap(worker, "tell", "tell")
    _wrap(optuna.Study, "ask", "ask")
    _wrap(racing, "set_user_attrs", "set_user_attrs")
    _wrap(worker, "counts", "counts")
    register_configs()
    with tempfile.TemporaryDirectory() as tmp, initialize_config_dir(str(CONF_DIR), "1.3"):
        os.environ["MWT_EXPERIMENTS"] = tmp
        cfg = compose(
            "tuning",
            overrides=[
                *STUDY,
                f"outputs.solver_dir={tmp}/tuned",
                f"outputs.reports={tmp}/reports",
                f"base={tmp}",
                *overrides,
            ],
        )
        summary = run_tuning(cfg)
    print(next(line for line in summary.text().splitlines() if line.startswith("workers:")))
    trials = CALLS["trial"]
    per = 1000.0 / trials
    solver = summary.solver_seconds * per
    print(f"{trials} trials: {SECONDS['trial'] * per:.1f} ms per trial, solver {solver:.1f} ms")
    for label in sorted(SECONDS, key=lambda k: -SECONDS[k]):
        each = 1e6 * SECONDS[label] / CALLS[label]
        print(
            f"  {label:15s} {SECONDS[label] * per:8.2f} ms/trial"
            f"  ({CALLS[label]} calls, {each:.0f} us each)"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
