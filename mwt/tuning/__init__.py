"""Optuna tuning studies of the solvers' parameters (``mwt tune``, docs/tuning.md).

- :mod:`mwt.tuning.config`: the typed config (``conf/tuning.yaml``, ``conf/tune/``);
- :mod:`mwt.tuning.space`: the search space, checked against the solver's declaration;
- :mod:`mwt.tuning.setup`: every check before the first trial;
- :mod:`mwt.tuning.racing`: the objective (runs raced over instance x seed, stored);
- :mod:`mwt.tuning.worker`: the ask/tell loop of one worker (exact n_trials, heartbeat);
- :mod:`mwt.tuning.storage`: SQLite / journal / RDB storages and the trial lock;
- :mod:`mwt.tuning.worker_cache`: the worker's cache of an RDB storage (its own trials mirrored);
- :mod:`mwt.tuning.trial_writes`: a trial's parameters and attributes in one round trip;
- :mod:`mwt.tuning.samplers`: samplers and pruners;
- :mod:`mwt.tuning.task`: one launch (workers, progress, outputs);
- :mod:`mwt.tuning.outputs`: tuned solver config, report and plots;
- :mod:`mwt.tuning.validation`: tuned vs the papers vs the defaults on held-out instances.
"""

from __future__ import annotations

from typing import Any

from mwt.tuning.space import TuneConfigError


def run_tuning(cfg: Any) -> Any:
    """Run a tuning study from a composed config (see :func:`mwt.tuning.task.run_tuning`)."""
    from mwt.tuning.task import run_tuning as _run

    return _run(cfg)


__all__ = ["TuneConfigError", "run_tuning"]
