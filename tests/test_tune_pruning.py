"""The per-trial snapshot of the other trials that racing's pruners read
(mwt.tuning.pruning): the same decisions as Optuna's pruner on the live study."""

from __future__ import annotations

import warnings

import numpy as np
import optuna
import pytest
from optuna.exceptions import ExperimentalWarning

from mwt.tuning.pruning import PerTrialSnapshot
from mwt.tuning.samplers import make_pruner

pytestmark = pytest.mark.filterwarnings("ignore::optuna.exceptions.ExperimentalWarning")
warnings.filterwarnings("ignore", category=ExperimentalWarning)
optuna.logging.set_verbosity(optuna.logging.WARNING)


def _study(tmp_path, values: list[list[float]]) -> optuna.Study:
    """A real SQLite study with one complete trial per row of ``values`` (its reports)."""
    study = optuna.create_study(storage=f"sqlite:///{tmp_path / 'p.db'}", study_name="p")
    for row in values:
        t = study.ask()
        for step, v in enumerate(row):
            t.report(v, step)
        study.tell(t, float(np.mean(row)))
    return study


@pytest.mark.parametrize(
    "live",
    [
        optuna.pruners.WilcoxonPruner(p_threshold=0.1, n_startup_steps=3),
        optuna.pruners.MedianPruner(n_startup_trials=1, n_warmup_steps=2),
    ],
    ids=["wilcoxon", "median"],
)
def test_the_snapshot_decides_as_the_live_pruner(tmp_path, live):
    rng = np.random.default_rng(0)
    good = list(rng.uniform(1.0, 2.0, 16))
    study = _study(tmp_path, [good, list(rng.uniform(1.5, 3.0, 16))])
    snap = PerTrialSnapshot(live)
    for offset, expect_some_prune in ((1.5, True), (-0.5, False)):  # a worse, a better trial
        trial = study.ask()
        decisions = []
        for step in range(16):
            trial.report(good[step] + offset + 0.1 * rng.standard_normal(), step)
            frozen = study._storage.get_trial(trial._trial_id)
            decisions.append(snap.prune(study, frozen))
            assert decisions[-1] == live.prune(study, frozen), f"step {step}"
        assert any(decisions) == expect_some_prune
        study.tell(trial, state=optuna.trial.TrialState.PRUNED)


def test_the_snapshot_is_renewed_per_trial_and_after_max_age(tmp_path):
    study = _study(tmp_path, [[3.0] * 8])
    trial = study.ask()
    for step in range(8):
        trial.report(2.0, step)
    frozen = study._storage.get_trial(trial._trial_id)
    stale = PerTrialSnapshot(optuna.pruners.WilcoxonPruner(n_startup_steps=2), max_age=1e9)
    fresh = PerTrialSnapshot(optuna.pruners.WilcoxonPruner(n_startup_steps=2), max_age=0.0)
    assert not stale.prune(study, frozen) and not fresh.prune(study, frozen)  # better than best
    other = study.ask()  # another worker completes a much better trial meanwhile
    for step in range(8):
        other.report(0.5, step)
    study.tell(other, 0.5)
    assert fresh.prune(study, frozen)  # compared with the new best: worse, pruned
    assert not stale.prune(study, frozen)  # the same trial, a snapshot younger than max_age
    later = study.ask()
    for step in range(8):
        later.report(2.0, step)
    assert stale.prune(study, study._storage.get_trial(later._trial_id))  # a new trial: renewed


def test_make_pruner_wraps_only_the_pruners_that_read_finished_trials():
    for name, wrapped in (("wilcoxon", True), ("median", True), ("successive_halving", False)):
        pruner = make_pruner({"name": name})
        assert isinstance(pruner, PerTrialSnapshot) == wrapped, name
    assert isinstance(make_pruner({"name": "none"}), optuna.pruners.NopPruner)
