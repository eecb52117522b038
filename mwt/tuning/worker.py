"""A tuning worker: ask for a trial, race it, tell the result, until the study
has ``n_trials``.

``n_trials`` is the study's total, whichever workers, launches or machines
ran them: a worker asks for a new trial only while the trials that count
(complete, pruned, running, waiting) are fewer, and counting and asking
happen under one lock (:class:`mwt.tuning.storage.TrialLock`), so
concurrent workers never overshoot. Failed trials do not count: a trial
whose worker died (its heartbeat stopped) is failed by the next worker that
looks and re-queued with the same parameters (a waiting trial, which the
next ask takes); a trial stopped by Ctrl-C is failed and replaced. A worker
with nothing to ask for waits while other workers' trials run, since one of
them may die and come back as a retry.

Worker processes of a local launch run ``python -m mwt.tuning.worker INDEX``
with the resolved config (JSON) on stdin.
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime
from typing import Any

import optuna
from optuna.exceptions import ExperimentalWarning
from optuna.storages import RDBStorage
from optuna.trial import FrozenTrial, TrialState

from mwt.solvers.cache import instance_cache
from mwt.tuning.racing import Race, TrialError
from mwt.tuning.samplers import make_pruner, make_sampler
from mwt.tuning.setup import TuneSetup
from mwt.tuning.storage import Heartbeat, TrialLock, fail_stale_trials, open_storage
from mwt.tuning.worker_cache import WorkerCachedStorage, fast_paths, trial_states

log = logging.getLogger(__name__)

#: the trial states that count towards n_trials
COUNTED = (TrialState.COMPLETE, TrialState.PRUNED, TrialState.RUNNING, TrialState.WAITING)
FINISHED = (TrialState.COMPLETE, TrialState.PRUNED)

#: a worker gives up after this many failed trials in a row (a solver bug, not a setting)
MAX_CONSECUTIVE_FAILURES = 5


class WorkerError(RuntimeError):
    """A worker that cannot go on (every trial fails)."""


@dataclass
class Counts:
    finished: int
    running: int
    waiting: int
    failed: int

    @property
    def counted(self) -> int:
        return self.finished + self.running + self.waiting


def counts(study: optuna.Study | list[FrozenTrial]) -> Counts:
    """The study's trials by state (``study``: the study, or its trials just read)."""
    if isinstance(study, list):
        n: dict[TrialState, int] = {}
        for t in study:
            n[t.state] = n.get(t.state, 0) + 1
    else:
        n = trial_states(study)
    return Counts(
        finished=sum(n.get(s, 0) for s in FINISHED),
        running=n.get(TrialState.RUNNING, 0),
        waiting=n.get(TrialState.WAITING, 0),
        failed=n.get(TrialState.FAIL, 0),
    )


def quiet_optuna() -> None:
    """Optuna's per-trial log lines and experimental warnings off (mwt prints its own)."""
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=ExperimentalWarning)
    # We run the heartbeat ourselves around study.ask/tell (see _run_trial).
    warnings.filterwarnings("ignore", message="Heartbeat of storage is supposed to be used")


def load(setup: TuneSetup, worker: int) -> optuna.Study:
    """The study, with this worker's sampler and the pruner."""
    storage = open_storage(setup.storage)
    if isinstance(storage, RDBStorage) and fast_paths():
        storage = WorkerCachedStorage(storage)  # what load_study would wrap it in, and more
    return optuna.load_study(
        study_name=setup.name,
        storage=storage,
        sampler=make_sampler(setup.sampler, setup.space, worker),
        pruner=make_pruner(setup.pruner),
    )


@dataclass
class WorkerReport:
    trials: int = 0
    failed: int = 0
    solver_seconds: float = 0.0
    wall_seconds: float = 0.0
    executed: int = 0
    reused: int = 0
    #: CPU seconds of this worker process from its first trial on (all of it: the
    #: solver, records, storage, sampler, pruner, heartbeat), and the solver's part
    cpu_seconds: float = 0.0
    solver_cpu_seconds: float = 0.0


def run_worker(
    setup: TuneSetup,
    refs: dict[str, float],
    worker: int,
    on_trial: Callable[[optuna.Study, FrozenTrial | None], None] | None = None,
    poll: float = 1.0,
) -> WorkerReport:
    """Work on the study until it has ``setup.n_trials`` finished trials.

    ``on_trial(study, trial)`` is called after each trial this worker
    finishes, and with ``None`` while it waits for other workers.
    """
    t0 = time.perf_counter()
    quiet_optuna()
    study = load(setup, worker)
    lock = TrialLock(setup.storage, setup.folder, setup.name)
    race = Race(setup, refs)
    report = WorkerReport()
    failures = 0
    cpu0 = time.process_time()
    # A trial is stale only after its grace period (by default two heartbeat
    # intervals) without a beat, so looking for stale trials once per interval
    # finds each at most one interval later than looking before every ask would
    # (a dead worker's trial keeps counting, so the others wait meanwhile).
    stale_every = float(setup.storage.heartbeat_interval)
    stale_looked = -math.inf
    # Every trial cycles over all training instances: keep all their precomputations
    # (else each run of a short budget would rebuild its instance). One heartbeat
    # thread beats for whichever trial the worker runs.
    with (
        instance_cache([setup.solver.name], setup.cache_size),
        contextlib.closing(Heartbeat(study._storage)) as beat,
    ):
        while True:
            with lock.held():
                c = counts(study)
                # a stale trial is a running one: else there is nothing to fail
                if c.running and time.monotonic() - stale_looked >= stale_every:
                    stale_looked = time.monotonic()
                    fail_stale_trials(study)
                    c = counts(study)
                trial = None
                if c.counted < setup.n_trials or c.waiting:
                    if not c.waiting and isinstance(study._storage, WorkerCachedStorage):
                        study._storage.none_waiting()  # this ask need not look for one
                    trial = study.ask()
            if trial is None:
                if c.running == 0:
                    break
                if on_trial is not None:
                    on_trial(study, None)
                time.sleep(poll)  # others' trials run; one may die and come back as a retry
                continue
            frozen = _run_trial(study, trial, race, beat)
            report.trials += 1
            if frozen.state == TrialState.FAIL:
                report.failed += 1
                failures += 1
                log.warning("trial %d failed: %s", frozen.number, frozen.user_attrs.get("error"))
                if failures >= MAX_CONSECUTIVE_FAILURES:
                    last = frozen.user_attrs.get("error")
                    raise WorkerError(f"{failures} trials failed in a row; the last: {last}")
            else:
                failures = 0
            if on_trial is not None:
                on_trial(study, frozen)
    report.solver_seconds = race.solver_seconds
    report.cpu_seconds = time.process_time() - cpu0
    report.solver_cpu_seconds = race.solver_cpu_seconds
    report.executed, report.reused = race.executed, race.reused
    report.wall_seconds = time.perf_counter() - t0
    return report


def _run_trial(
    study: optuna.Study, trial: optuna.Trial, race: Race, beat: Heartbeat
) -> FrozenTrial:
    """Race one trial under its heartbeat and tell its outcome."""
    storage = study._storage  # the storage the study was loaded with
    # the worker's cache records the first beat with the trial (the ask made or popped
    # it); the journal's stale check counts the trial's start as one
    recorded = getattr(storage, "heartbeat_recorded", None)
    first_recorded = recorded is not None and recorded(trial._trial_id)
    value: float | None = None
    with beat.beating(trial._trial_id, first_recorded=first_recorded):
        try:
            value = race.objective(trial)
            state = TrialState.COMPLETE
        except optuna.TrialPruned:
            state = TrialState.PRUNED
        except TrialError as e:
            trial.set_user_attr("error", str(e))
            state = TrialState.FAIL
        except BaseException:  # Ctrl-C, SIGTERM, a bug: fail the trial, then stop
            study.tell(trial, state=TrialState.FAIL)
            raise
    return tell(study, trial, value if state == TrialState.COMPLETE else None, state)


def tell(
    study: optuna.Study, trial: optuna.Trial, value: float | None, state: TrialState
) -> FrozenTrial:
    """``study.tell(trial, value, state=state)``, without its read-back of the trial.

    ``Study.tell`` checks and stores the outcome (Optuna's ``_tell_with_warning``),
    then reads the whole trial back from the storage and returns a deep copy.
    On an RDB storage the worker's cache mirrors its own trials
    (:class:`WorkerCachedStorage`): both reads are answered from the mirror,
    and this returns the storage's finished trial itself (Optuna's cache keeps
    it for good), not a copy. On the others this returns the trial as this
    worker knows it instead: its number, parameters, attributes and reports,
    and the state and values told (the completion time is this process's
    clock). The worker only reads it (its log and the progress bar).
    """
    try:
        from optuna.study._tell import _tell_with_warning
    except ImportError:  # another Optuna: its public call
        return study.tell(trial, value, state=state)
    if not fast_paths():
        return study.tell(trial, value, state=state)
    told, values, _ = _tell_with_warning(
        study=study, trial=trial, value_or_values=value, state=state
    )
    if isinstance(study._storage, WorkerCachedStorage):
        return study._storage.get_trial(trial._trial_id)  # what Study.tell deep-copies
    known = trial._cached_frozen_trial
    return FrozenTrial(
        number=trial.number,
        state=told,
        value=None,
        values=values,
        datetime_start=known.datetime_start,
        datetime_complete=datetime.now(),
        params=dict(trial.params),
        distributions=dict(trial.distributions),
        user_attrs=dict(trial.user_attrs),
        system_attrs={},
        intermediate_values=dict(known.intermediate_values),
        trial_id=trial._trial_id,
    )


def main(argv: list[str] | None = None) -> int:
    """``python -m mwt.tuning.worker INDEX`` with the resolved config on stdin."""
    import signal

    from mwt.tuning.racing import references
    from mwt.tuning.setup import prepare

    args = sys.argv[1:] if argv is None else argv
    worker = int(args[0])

    def terminate(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt  # the running trial is failed (and replaced), then exit

    signal.signal(signal.SIGTERM, terminate)
    setup = prepare(json.load(sys.stdin))
    try:
        report = run_worker(setup, references(setup), worker)
    except KeyboardInterrupt:
        return 130
    except WorkerError as e:
        print(f"mwt tune worker {worker}: {e}", file=sys.stderr)
        return 1
    json.dump(report.__dict__, sys.stdout)
    return 0


if __name__ == "__main__":
    from mwt.tuning.worker import main as _main

    sys.exit(_main())
