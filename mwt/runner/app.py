"""``mwt run``: the Hydra app over ``conf/`` (entry point only; the work is in
:func:`mwt.runner.study.run_study`).

Examples::

    mwt run +experiment=dorzan2012_smoke
    mwt run +experiment=dorzan2012 -m runner.shards=2 hydra/launcher=joblib
    mwt run solver=greedy instance.n=[40,80] instance.seed=[0,1,2] experiment=gt
    python -m mwt.runner.app +experiment=qin1997_smoke --force

Exit status: 0 when every run of the study is stored as ok, 1 when a run
failed or the config is invalid (then nothing runs).
"""

from __future__ import annotations

import sys
import warnings
from typing import Any

import hydra
from hydra.errors import CompactHydraException
from omegaconf import DictConfig

from mwt.runner.config import CONF_DIR, register_configs
from mwt.runner.instances import InstanceConfigError
from mwt.runner.plan import PlanError
from mwt.runner.study import run_study
from mwt.store.files import DiskFullError, StoreError

register_configs()

#: Flags accepted before Hydra sees the arguments, with their config override.
FLAGS = {"--force": "runner.force=true", "--dry-run": "runner.dry_run=true"}


class StudyError(CompactHydraException):
    """Printed by Hydra as one message (no traceback); exit status 1."""


#: The errors of an invalid study (raised before any run starts).
INVALID = (PlanError, InstanceConfigError, StoreError)


def invalid(e: Exception) -> StudyError:
    """The message for an invalid study (also raised by the sweeper before launching)."""
    return StudyError(f"mwt run: {e}\nnothing was run.")


def task(cfg: DictConfig) -> dict[str, int]:
    """The Hydra task: one study (or one shard of it) per job."""
    try:
        summary = run_study(cfg)
    except DiskFullError as e:  # some runs are stored; a rerun resumes
        raise StudyError(f"mwt run: {e}") from None
    except INVALID as e:
        raise invalid(e) from None
    print(summary.text(), flush=True)
    if not summary.ok:
        raise StudyError(f"mwt run: {summary.failed} run(s) failed (recorded with their error)")
    return {"done": summary.done, "skipped": summary.skipped, "busy": summary.busy}


hydra_entry = hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")(task)


def _show_warning(message: Warning | str, *args: Any, **kwargs: Any) -> None:
    print(f"mwt run: warning: {message}", file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    """Run the app with ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    args = list(sys.argv[1:] if argv is None else argv)
    args = [FLAGS.get(a, a) for a in args]
    # Hydra's parser wants its flags before the overrides; accept them anywhere.
    multirun = [a for a in args if a in ("-m", "--multirun")]
    args = multirun[:1] + [a for a in args if a not in ("-m", "--multirun")]
    saved = sys.argv
    sys.argv = ["mwt run", *args]
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning  # one line each (corrupt records)
            hydra_entry()
    except SystemExit as e:
        if e.code is None:
            return 0
        return e.code if isinstance(e.code, int) else 1
    finally:
        sys.argv = saved
    return 0


if __name__ == "__main__":
    from mwt.runner.app import main as _main  # the importable module, for pickling

    sys.exit(_main())
