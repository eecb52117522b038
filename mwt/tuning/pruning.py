"""Pruners that read the other trials once per trial, not once per run.

Racing asks the pruner after every run. Optuna's WilcoxonPruner reads
``study.best_trial`` on each call (a storage query and a deep copy, about
1 ms on SQLite, as much as a short run's reporting), and the median pruner
reads every complete trial (a query of all unfinished trials). What they read
about the *other* trials changes only when one of them completes, which, with
one worker, happens between this worker's trials. :class:`PerTrialSnapshot`
hands the wrapped Optuna pruner a view of the study whose best trial and
complete trials are read at the trial's first check and again whenever
``max_age`` seconds have passed. So with one worker every decision is the
one the pruner would take on the live study; with several, a trial is
compared with the best trial at most ``max_age`` seconds old.

The trial being pruned is always the live one (its reports so far), and the
wrapped pruner's own code decides: nothing of its test is re-implemented.
"""

from __future__ import annotations

import time
from collections.abc import Container, Sequence
from typing import Any

import optuna
from optuna.pruners import BasePruner
from optuna.trial import FrozenTrial, TrialState

#: seconds a snapshot of the other trials is used at most (several workers)
MAX_AGE = 5.0

_COMPLETE = (TrialState.COMPLETE,)


class _StudyView:
    """A study whose best trial and complete trials come from one snapshot."""

    def __init__(self, study: optuna.Study) -> None:
        self._study = study
        self._best: FrozenTrial | None = None
        self._best_read = False
        self._complete: list[FrozenTrial] | None = None

    @property
    def best_trial(self) -> FrozenTrial:
        if not self._best_read:
            self._best_read = True
            try:
                self._best = self._study.best_trial
            except ValueError:  # no complete trial yet
                self._best = None
        if self._best is None:
            raise ValueError("No trials are completed yet.")
        return self._best

    def get_trials(
        self,
        deepcopy: bool = True,
        states: Container[TrialState] | None = None,
    ) -> list[FrozenTrial]:
        if deepcopy or states is None or tuple(states) != _COMPLETE:  # type: ignore[arg-type]
            return self._study.get_trials(deepcopy=deepcopy, states=states)
        if self._complete is None:
            self._complete = self._study.get_trials(deepcopy=False, states=_COMPLETE)
        return self._complete

    @property
    def trials(self) -> Sequence[FrozenTrial]:
        return self._study.trials

    def __getattr__(self, name: str) -> Any:  # direction, directions, _storage, ...
        return getattr(self._study, name)


class PerTrialSnapshot(BasePruner):
    """``pruner`` deciding on a snapshot of the other trials taken once per trial."""

    def __init__(self, pruner: BasePruner, max_age: float = MAX_AGE) -> None:
        self.pruner = pruner
        self.max_age = max_age
        self._view: _StudyView | None = None
        self._key: tuple[int, int] | None = None  # (study id, trial number)
        self._taken = 0.0

    def prune(self, study: optuna.Study, trial: FrozenTrial) -> bool:
        key = (id(study), trial.number)
        now = time.monotonic()
        if self._view is None or key != self._key or now - self._taken > self.max_age:
            self._view, self._key, self._taken = _StudyView(study), key, now
        return self.pruner.prune(self._view, trial)  # type: ignore[arg-type]
