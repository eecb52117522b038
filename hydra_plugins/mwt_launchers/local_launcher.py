"""``hydra/launcher=local``: the jobs of a sweep in parallel worker processes.

Hydra's joblib plugin always uses loky, whose workers are fresh interpreters:
each one imports Hydra, numpy and mwt again (0.4 s) before its job composes
its config. On Linux this launcher forks the workers from the launching
process instead, so they start with everything imported and the jobs start
at once. The pool is the standard library's ``ProcessPoolExecutor`` with the
fork context: it forks all its workers before it starts its own thread, and
if a worker dies (SIGKILL, the OOM killer) it raises ``BrokenProcessPool``
instead of waiting for ever, as joblib's multiprocessing backend does. The
runs that the dead worker finished are stored; a rerun does the rest.

The workers die with the launcher: each asks the kernel for SIGKILL when its
parent dies (``prctl(PR_SET_PDEATHSIG)``, through ctypes: the maintained
Python bindings need libcap headers or are unmaintained), and checks once
after that call that the parent is still the one that forked it (the race
the man page describes). Where prctl is missing, a watchdog thread polls
``os.getppid()`` instead. A killed launcher therefore leaves no worker
finishing the study in the background.

Elsewhere (macOS, where fork is unsafe; Windows, where it does not exist)
or with ``start_method=loky`` it hands the batch to the joblib plugin.

The job itself is what every Hydra launcher runs: compose the job's config
from its overrides, then :func:`hydra.core.utils.run_job`.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import logging
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from hydra.core.hydra_config import HydraConfig
from hydra.core.utils import JobReturn, configure_log, filter_overrides, run_job, setup_globals
from hydra.errors import CompactHydraException
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, open_dict

log = logging.getLogger(__name__)

START_METHODS = ("auto", "fork", "loky")

#: The launcher of the batch being run; forked workers inherit it.
_ACTIVE: LocalLauncher | None = None


class WorkerDied(CompactHydraException):
    """Printed by Hydra as one message; exit status 1."""


class LocalLauncher(Launcher):
    def __init__(self, n_jobs: int | None = None, start_method: str = "auto") -> None:
        if start_method not in START_METHODS:
            raise ValueError(
                f"hydra.launcher.start_method={start_method!r}: use one of {START_METHODS}"
            )
        if n_jobs is not None and n_jobs < 1:
            raise ValueError(
                f"hydra.launcher.n_jobs={n_jobs}: need at least 1 worker (null: one per core)"
            )
        self.n_jobs = n_jobs
        self.start_method = start_method
        self.config: DictConfig | None = None
        self.task_function: TaskFunction | None = None
        self.hydra_context: HydraContext | None = None

    def setup(
        self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig
    ) -> None:
        self.config = config
        self.task_function = task_function
        self.hydra_context = hydra_context

    def workers(self, jobs: int) -> int:
        """``n_jobs``, or one worker per job but no more than the cores (``n_jobs: null``).

        More shards than cores buy nothing (the shards balance themselves), so
        ``runner.shards=64`` on a laptop runs 64 jobs on its cores, in turn.
        """
        limit = self.n_jobs if self.n_jobs is not None else _usable_cores()
        return max(1, min(jobs, limit))

    def forks(self) -> bool:
        """Whether the workers are forked (else loky starts fresh interpreters)."""
        if self.start_method == "auto":
            return sys.platform.startswith("linux")
        return self.start_method == "fork"

    def launch(
        self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int
    ) -> Sequence[JobReturn]:
        workers = self.workers(len(job_overrides))
        if not self.forks():
            from hydra_plugins.hydra_joblib_launcher import _core

            self.joblib = {"n_jobs": workers}  # what the joblib plugin reads
            return _core.launch(self, job_overrides=job_overrides, initial_job_idx=initial_job_idx)
        global _ACTIVE
        assert self.config is not None
        setup_globals()
        configure_log(self.config.hydra.hydra_logging, self.config.hydra.verbose)
        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        log.info(
            f"Launching {len(job_overrides)} jobs in {workers} forked worker process(es), "
            f"sweep output dir: {sweep_dir}"
        )
        for i, overrides in enumerate(job_overrides):
            log.info(f"\t#{initial_job_idx + i} : {' '.join(filter_overrides(overrides))}")
        _ACTIVE = self
        try:
            fork = multiprocessing.get_context("fork")
            with ProcessPoolExecutor(
                workers, mp_context=fork, initializer=die_with_parent, initargs=(os.getpid(),)
            ) as pool:
                futures = [
                    pool.submit(_run_job, initial_job_idx + i, list(overrides))
                    for i, overrides in enumerate(job_overrides)
                ]
                runs = [f.result() for f in futures]
        except BrokenProcessPool:
            raise WorkerDied(
                "mwt run: a worker process died (killed by a signal, or out of memory); the runs "
                "it finished are stored, the one it was running is not. Rerun the same command "
                "to do the rest."
            ) from None
        finally:
            _ACTIVE = None
        return list(runs)


def _usable_cores() -> int:
    """The cores this process may run on (its affinity mask: a SLURM or cgroup limit)."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


#: linux/prctl.h
PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int) -> None:
    """Make this (forked) process die when ``parent``, the launcher, dies.

    ``PR_SET_PDEATHSIG`` asks the kernel to send SIGKILL when the parent
    thread exits, SIGKILL of the launcher included. The pool forks its workers
    from the launching thread (with the fork context it starts them all at
    once, before its own thread), so that thread lives as long as the
    launcher. If the parent died between the fork and this call, the signal
    never comes: the ``getppid`` check covers that. Without prctl (not Linux),
    a daemon thread polls the parent instead.
    """
    if not _set_pdeathsig(signal.SIGKILL):
        threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    if os.getppid() != parent:
        os._exit(1)


def _set_pdeathsig(sig: int) -> bool:
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(parent: int, interval: float = 0.5) -> None:
    while os.getppid() == parent:
        time.sleep(interval)
    os._exit(1)


def _run_job(idx: int, overrides: list[str]) -> Any:
    """One job, in a forked worker: its config from its overrides, then the task."""
    launcher = _ACTIVE
    assert launcher is not None and launcher.hydra_context is not None
    assert launcher.config is not None and launcher.task_function is not None
    config = launcher.hydra_context.config_loader.load_sweep_config(launcher.config, overrides)
    with open_dict(config):
        config.hydra.job.id = f"{config.hydra.job.name}_{idx}"
        config.hydra.job.num = idx
    HydraConfig.instance().set_config(config)
    return run_job(
        hydra_context=launcher.hydra_context,
        config=config,
        task_function=launcher.task_function,
        job_dir_key="hydra.sweep.dir",
        job_subdir_key="hydra.sweep.subdir",
    )
