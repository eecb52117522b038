"""Hydra callbacks of ``mwt run``."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from mwt.store.files import RunStore, StudyNameError, check_study_name

#: Exit status of a rejected study name (a user error).
EXIT_BAD_INPUT = 2


class CheckStudyName(Callback):
    """Reject a bad ``name`` before Hydra creates its folders, which are under
    ``<base>/<name>/hydra/``: ``name=../x`` would otherwise write outside the store.

    Hydra calls these hooks before it resolves ``hydra.run.dir`` or
    ``hydra.sweep.dir``, and it reports (then swallows) a callback's
    ``Exception``, so the rejection is a ``SystemExit``: one line on stderr,
    exit status 2, nothing created.
    """

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        _check_name(config)

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        _check_name(config)


def _check_name(config: DictConfig) -> None:
    try:
        check_study_name(config.get("name"))
    except StudyNameError as e:
        print(f"mwt run: {e}\nnothing was run.", file=sys.stderr, flush=True)
        raise SystemExit(EXIT_BAD_INPUT) from None


class StudySummary(Callback):
    """After a multirun (joblib, submitit: jobs print to their own logs), say what
    the store of the study holds now, in the launching terminal."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        store = RunStore.for_experiment(str(config.name), Path(str(config.base)).resolve())
        ok, failed = store.scan()
        print(
            f"study {config.name}: the store holds {len(ok)} ok and {len(failed)} failed "
            f"run records in {store.runs_dir}/ (job logs: {config.hydra.sweep.dir}/)",
            flush=True,
        )
