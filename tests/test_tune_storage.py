"""The one-round-trip storage helpers of the tuning workers, on real SQLite and
journal storages: they must store exactly what Optuna's one-by-one calls store,
with the same checks."""

from __future__ import annotations

import collections
from pathlib import Path

import optuna
import pytest
from optuna.exceptions import UpdateFinishedTrialError
from optuna.trial import TrialState

from mwt.tuning.storage import (
    StorageTarget,
    one_transaction,
    open_storage,
    set_user_attrs,
    trial_states,
)
from mwt.tuning.worker import quiet_optuna

KINDS = ["sqlite", "journal"]

#: one parameter of each kind the search spaces make
SETTING = {"a": 0.25, "r": 0.05, "k": 30, "elitist": True, "h": "inverse_weight"}


def _target(tmp_path: Path, kind: str) -> StorageTarget:
    if kind == "sqlite":
        return StorageTarget("sqlite", f"sqlite:///{tmp_path / 'optuna.db'}", 10, 30, 3)
    return StorageTarget("journal", str(tmp_path / "journal.log"), 10, 30, 3)


def _study(tmp_path: Path, kind: str, create: bool = True) -> optuna.Study:
    """The study ``s`` on a fresh storage object (no cache shared with other calls)."""
    quiet_optuna()
    storage = open_storage(_target(tmp_path, kind))
    if create:
        return optuna.create_study(study_name="s", storage=storage, load_if_exists=True)
    return optuna.load_study(study_name="s", storage=storage)


def _suggest(trial: optuna.Trial) -> dict:
    return {
        "a": trial.suggest_float("a", 0.0, 3.0),
        "r": trial.suggest_float("r", 0.01, 1.0, log=True),
        "k": trial.suggest_int("k", 10, 80, step=10),
        "elitist": trial.suggest_categorical("elitist", [False, True]),
        "h": trial.suggest_categorical("h", ["inverse_weight", "inverse_length"]),
    }


@pytest.mark.parametrize("kind", KINDS)
def test_trial_states_count_what_get_trials_reads(tmp_path, kind):
    study = _study(tmp_path, kind)
    assert trial_states(study) == {}
    for state in (TrialState.COMPLETE, TrialState.COMPLETE, TrialState.PRUNED, TrialState.FAIL):
        trial = study.ask()
        study.tell(trial, 1.0 if state == TrialState.COMPLETE else None, state=state)
    study.ask()  # left running
    study.enqueue_trial({"a": 1.0})  # waiting
    expected = collections.Counter(t.state for t in study.get_trials(deepcopy=False))
    assert trial_states(study) == dict(expected)
    assert trial_states(study)[TrialState.COMPLETE] == 2
    assert trial_states(_study(tmp_path, kind, create=False)) == dict(expected)


@pytest.mark.parametrize("kind", KINDS)
def test_one_transaction_stores_what_the_suggestions_store(tmp_path, kind):
    study = _study(tmp_path, kind)
    study.enqueue_trial(SETTING)
    study.enqueue_trial(SETTING)
    batched, plain = study.ask(), study.ask()
    with one_transaction(batched, {"worker": "w1"}):
        got = _suggest(batched)
    assert got == _suggest(plain) == SETTING
    plain.set_user_attr("worker", "w1")
    assert batched.params == plain.params and batched.user_attrs == {"worker": "w1"}
    # read back through another storage object: what is in the file or database
    stored = {t.number: t for t in _study(tmp_path, kind, create=False).get_trials()}
    a, b = stored[batched.number], stored[plain.number]
    assert a.params == b.params == SETTING
    assert a.distributions == b.distributions
    assert a.user_attrs == b.user_attrs == {"worker": "w1"}
    assert a.state == TrialState.RUNNING
    # the trial reads its parameters back as a suggestion does (no second write)
    with one_transaction(batched, {}):
        assert batched.suggest_float("a", 0.0, 3.0) == SETTING["a"]


@pytest.mark.parametrize("kind", KINDS)
def test_one_transaction_checks_the_distributions_as_optuna_does(tmp_path, kind):
    study = _study(tmp_path, kind)
    first = study.ask()
    first.suggest_float("a", 0.0, 3.0)
    # a parameter whose distribution changed kind: Optuna refuses it, from its cache
    # of the study's distributions and (on a fresh storage object) from the storage
    for s in (study, _study(tmp_path, kind, create=False)):
        trial = s.ask()
        with pytest.raises(ValueError), one_transaction(trial, {}):
            trial.suggest_categorical("a", ["x", "y"])
        assert "a" not in _study(tmp_path, kind, create=False).trials[trial.number].params


@pytest.mark.parametrize("kind", KINDS)
def test_a_block_that_raises_stores_only_the_attributes(tmp_path, kind):
    study = _study(tmp_path, kind)
    trial = study.ask()
    with pytest.raises(RuntimeError, match="boom"), one_transaction(trial, {"worker": "w"}):
        trial.suggest_float("a", 0.0, 3.0)
        raise RuntimeError("boom")
    stored = _study(tmp_path, kind, create=False).trials[trial.number]
    assert stored.params == {} and stored.user_attrs == {"worker": "w"}
    assert trial.storage is study._storage  # the trial writes through its storage again


@pytest.mark.parametrize("kind", KINDS)
def test_set_user_attrs_replaces_values_and_refuses_a_finished_trial(tmp_path, kind):
    study = _study(tmp_path, kind)
    trial = study.ask()
    set_user_attrs(trial, {"runs": 3, "mean_gap_pct": 1.5, "worker": "w"})
    set_user_attrs(trial, {"runs": 7, "solver_seconds": 0.25})
    want = {"runs": 7, "mean_gap_pct": 1.5, "worker": "w", "solver_seconds": 0.25}
    assert trial.user_attrs == want
    assert _study(tmp_path, kind, create=False).trials[trial.number].user_attrs == want
    study.tell(trial, 1.0)
    with pytest.raises(UpdateFinishedTrialError):
        set_user_attrs(trial, {"runs": 8})
    later = study.ask()
    study.tell(later, 2.0)
    with pytest.raises(UpdateFinishedTrialError), one_transaction(later, {}):
        later.suggest_float("a", 0.0, 3.0)


def test_the_worker_cache_answers_only_the_first_read_of_a_trial_it_created(tmp_path):
    from optuna.storages import RDBStorage

    from mwt.tuning.storage import WorkerCachedStorage

    quiet_optuna()
    backend = open_storage(_target(tmp_path, "sqlite"))
    assert isinstance(backend, RDBStorage)
    study = optuna.create_study(study_name="s", storage=WorkerCachedStorage(backend))
    other = _study(tmp_path, "sqlite", create=False)  # another worker's view
    trial = study.ask()
    assert trial._cached_frozen_trial == backend.get_trial(trial._trial_id)  # the same trial
    other.trials[0]  # another worker can read it ...
    other._storage.set_trial_user_attr(trial._trial_id, "seen", True)  # ... and write to it
    assert study._storage.get_trial(trial._trial_id).user_attrs == {"seen": True}
    study.enqueue_trial({"a": 1.0})
    queued = study.ask()  # a waiting trial: read from the database, fixed parameters and all
    assert queued._cached_frozen_trial == backend.get_trial(queued._trial_id)
    assert queued.suggest_float("a", 0.0, 3.0) == 1.0


def test_the_worker_cache_skips_only_the_next_look_for_waiting_trials(tmp_path):
    from mwt.tuning.storage import WorkerCachedStorage

    quiet_optuna()
    storage = WorkerCachedStorage(open_storage(_target(tmp_path, "sqlite")))  # type: ignore[arg-type]
    study = optuna.create_study(study_name="s", storage=storage)
    storage.none_waiting()  # the worker counted none: this ask creates a trial without looking
    assert study.ask().number == 0
    storage.none_waiting()
    study.get_trials()  # any other read clears the mark ...
    study.enqueue_trial({"a": 2.0})
    popped = study.ask()  # ... so the waiting trial is found
    assert popped.number == 1 and popped.suggest_float("a", 0.0, 3.0) == 2.0
    study.enqueue_trial({"a": 1.0})  # creating a trial clears it too
    storage.none_waiting()
    storage.create_new_trial(study._study_id)
    assert study.ask().suggest_float("a", 0.0, 3.0) == 1.0


@pytest.mark.parametrize("kind", KINDS)
def test_the_workers_tell_stores_and_returns_what_study_tell_does(tmp_path, kind):
    from mwt.tuning.worker import tell

    study = _study(tmp_path, kind)
    cases = [(TrialState.COMPLETE, 1.5), (TrialState.PRUNED, None), (TrialState.FAIL, None)]
    for state, value in cases:
        trial = study.ask()
        _suggest(trial)
        trial.set_user_attr("runs", 3)
        trial.report(2.5, 0)
        trial.report(0.75, 1)
        told = tell(study, trial, value, state)
        stored = _study(tmp_path, kind, create=False).trials[trial.number]
        assert told.state == stored.state == state
        assert told.values == stored.values  # a pruned trial's: its last report
        for field in ("number", "params", "distributions", "user_attrs", "intermediate_values"):
            assert getattr(told, field) == getattr(stored, field), field
        assert told.datetime_start == stored.datetime_start
        assert stored.datetime_complete is not None and told.datetime_complete is not None
    with pytest.raises(ValueError, match="Cannot tell a COMPLETE trial"):  # Optuna's check
        tell(study, _asked(study, 0), 1.0, TrialState.COMPLETE)


def _asked(study: optuna.Study, number: int) -> optuna.Trial:
    """The finished trial ``number`` as a Trial object (as a worker would hold it)."""
    return optuna.Trial(study, study.trials[number]._trial_id)


def test_the_worker_cache_records_heartbeats_that_optunas_stale_check_reads(tmp_path):
    import sqlalchemy
    from optuna.storages._rdb import models

    from mwt.tuning.storage import WorkerCachedStorage

    quiet_optuna()
    backend = open_storage(_target(tmp_path, "sqlite"))
    storage = WorkerCachedStorage(backend)  # type: ignore[arg-type]
    study = optuna.create_study(study_name="s", storage=storage)
    trial = study.ask()
    assert storage._get_stale_trial_ids(study._study_id) == []  # no beat yet: never stale
    storage.record_heartbeat(trial._trial_id)  # the first beat inserts the row
    assert storage._get_stale_trial_ids(study._study_id) == []
    beats = models.TrialHeartbeatModel
    with backend.engine.begin() as conn:  # the worker fell silent a minute ago
        conn.execute(
            sqlalchemy.update(beats).values(
                heartbeat=sqlalchemy.text("datetime('now', '-60 seconds')")
            )
        )
    assert storage._get_stale_trial_ids(study._study_id) == [trial._trial_id]
    storage.record_heartbeat(trial._trial_id)  # a later beat updates it
    assert storage._get_stale_trial_ids(study._study_id) == []
    with backend.engine.connect() as conn:
        assert (
            conn.execute(sqlalchemy.select(sqlalchemy.func.count()).select_from(beats)).scalar()
            == 1
        )


@pytest.mark.parametrize("how", ["env", "untested_release"])
def test_the_fast_paths_are_off_for_an_untested_optuna_and_the_public_calls_store_the_same(
    tmp_path, monkeypatch, how
):
    from mwt.tuning import storage as storage_module

    assert storage_module.fast_paths()  # the pinned release (constraints.txt) is a tested one
    if how == "env":
        monkeypatch.setenv("MWT_OPTUNA_FAST", "0")
    else:
        monkeypatch.setattr(optuna, "__version__", "5.99.0")
    assert not storage_module.fast_paths()
    study = _study(tmp_path, "sqlite")
    assert storage_module._writer(study._storage) is None
    study.enqueue_trial(SETTING)
    trial = study.ask()
    with one_transaction(trial, {"worker": "w1"}):
        assert _suggest(trial) == SETTING
    stored = _study(tmp_path, "sqlite", create=False).get_trials()[0]
    assert stored.params == SETTING and stored.user_attrs == {"worker": "w1"}
    assert trial_states(study) == {TrialState.RUNNING: 1}
