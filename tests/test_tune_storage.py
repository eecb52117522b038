"""The one-round-trip storage helpers of the tuning workers, on real SQLite and
journal storages: they must store exactly what Optuna's one-by-one calls store,
with the same checks."""

from __future__ import annotations

import collections
import json
from pathlib import Path
from typing import Any

import optuna
import pytest
from optuna.exceptions import UpdateFinishedTrialError
from optuna.trial import TrialState

from mwt.tuning.storage import StorageTarget, open_storage
from mwt.tuning.trial_writes import one_transaction, set_user_attrs
from mwt.tuning.worker import quiet_optuna
from mwt.tuning.worker_cache import trial_states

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


class _Reads:
    """Counts the full reads of trials an RDBStorage makes (the real calls run)."""

    def __init__(self, monkeypatch, backend) -> None:
        self.n = 0
        for name in ("get_trial", "_get_trials"):
            real = getattr(backend, name)

            def counted(*a, _real=real, **k):
                self.n += 1
                return _real(*a, **k)

            monkeypatch.setattr(backend, name, counted)


def _worker_cache(tmp_path: Path, seed: int = 1) -> tuple[optuna.Study, Any, Any]:
    """A study on a WorkerCachedStorage over a fresh RDBStorage, with mwt's TPE."""
    from mwt.tuning.worker_cache import WorkerCachedStorage

    quiet_optuna()
    backend = open_storage(_target(tmp_path, "sqlite"))
    storage = WorkerCachedStorage(backend)  # type: ignore[arg-type]
    sampler = optuna.samplers.TPESampler(
        seed=seed, multivariate=True, group=True, constant_liar=True, n_startup_trials=2
    )
    study = optuna.create_study(
        study_name="s", storage=storage, sampler=sampler, load_if_exists=True
    )
    return study, storage, backend


def test_the_mirror_of_a_workers_own_trial_is_what_the_database_holds(tmp_path, monkeypatch):
    study, storage, backend = _worker_cache(tmp_path)
    reference = open_storage(_target(tmp_path, "sqlite"))  # reads the database itself
    reads = _Reads(monkeypatch, backend)
    sid = study._study_id

    def same(trial: optuna.Trial) -> None:
        before = reads.n
        assert storage.get_trial(trial._trial_id) == reference.get_trial(trial._trial_id)
        assert storage.get_all_trials(sid) == reference.get_all_trials(sid)
        assert reads.n == before  # answered from the mirror (and light state queries)

    for number, state in enumerate([TrialState.COMPLETE, TrialState.PRUNED, TrialState.COMPLETE]):
        trial = study.ask()
        same(trial)
        with one_transaction(trial, {"worker": "w", "tags": ("a", 1)}):  # a tuple: JSON list
            _suggest(trial)
        same(trial)
        trial.suggest_float("late", 0.0, 1.0, step=0.25)  # a parameter written on its own
        trial.set_user_attr("runs", 3)
        set_user_attrs(trial, {"runs": 4, "mean_gap_pct": 1.5})
        storage.set_trial_system_attr(trial._trial_id, "note", {"x": [1, 2]})
        storage.set_trial_system_attr(trial._trial_id, "tag", 1)
        storage.set_trial_system_attr(trial._trial_id, "tag", [2, "b"])  # replaced
        trial.report(2.5, 0)
        trial.report(float("inf"), 1)  # stored as a flag, read back as inf
        same(trial)
        storage.set_trial_intermediate_value(trial._trial_id, 0, 1.25)  # replaces a report
        same(trial)
        before = reads.n
        told = study.tell(trial, 1.0 + number if state == TrialState.COMPLETE else None, state)
        assert reads.n == before  # neither the check nor the returned trial read it back
        assert told == reference.get_trial(trial._trial_id)  # completion time and all
        assert told.state == state
        same(trial)
    later = study.ask()
    study.tell(later, 5.0)
    assert later._trial_id in storage._own  # mirrored until the next listing
    with pytest.raises(UpdateFinishedTrialError):  # Optuna's check, in the Core write
        storage.set_trial_system_attr(later._trial_id, "tag", 3)
    assert storage.get_trial(later._trial_id) == reference.get_trial(later._trial_id)
    values = [[1.0], [float("inf")], [3.0], [5.0]]
    assert [t.values for t in reference.get_all_trials(sid)] == values
    # a waiting trial popped by this worker: read once (as Trial reads it), then mirrored
    study.enqueue_trial({"a": 1.0})
    queued = study.ask()
    assert queued._cached_frozen_trial == reference.get_trial(queued._trial_id)
    assert queued.suggest_float("a", 0.0, 3.0) == 1.0
    queued.report(0.5, 0)
    same(queued)


def test_the_worker_cache_reads_other_workers_trials_as_optuna_does(tmp_path, monkeypatch):
    mine, storage, backend = _worker_cache(tmp_path)
    theirs, _, _ = _worker_cache(tmp_path, seed=2)  # another worker
    reference = open_storage(_target(tmp_path, "sqlite"))
    sid = mine._study_id
    other = theirs.ask()
    other.suggest_float("a", 0.0, 3.0)
    assert storage.get_all_trials(sid) == reference.get_all_trials(sid)  # its running trial
    own = mine.ask()
    other.suggest_float("b", 0.0, 3.0)  # written after this worker's last look
    other.set_user_attr("runs", 2)
    got = {t.number: t for t in storage.get_all_trials(sid)}
    assert got[other.number].params.keys() == {"a", "b"}  # re-read: the constant liar sees it
    assert list(got.values()) == reference.get_all_trials(sid)
    theirs.tell(other, 1.0)
    mine.tell(own, 2.0)
    assert storage.get_all_trials(sid) == reference.get_all_trials(sid)
    assert storage.get_trial(other._trial_id) == reference.get_trial(other._trial_id)
    # waiting trials: listed once, then only their state is looked at, until popped
    for a in (0.5, 1.5, 2.5):
        mine.enqueue_trial({"a": a}, user_attrs={"tags": ("x", 1)})
    assert storage.get_all_trials(sid) == reference.get_all_trials(sid)  # read (tags: a list)
    reads = _Reads(monkeypatch, backend)
    assert storage.get_all_trials(sid) == reference.get_all_trials(sid)
    assert reads.n == 0  # still waiting: not read again
    taken = theirs.ask()  # another worker pops the first
    assert taken.suggest_float("a", 0.0, 3.0) == 0.5
    assert storage.get_all_trials(sid) == reference.get_all_trials(sid)  # seen running
    popped = mine.ask()  # this worker pops the second, which is then its own
    assert popped.suggest_float("a", 0.0, 3.0) == 1.5
    assert storage.get_trial(popped._trial_id) == reference.get_trial(popped._trial_id)
    assert storage._stored_state(taken._trial_id) == TrialState.RUNNING
    # another worker's: Optuna's path, which says it is running already
    assert storage.set_trial_state_values(taken._trial_id, TrialState.RUNNING) is False
    mine.tell(popped, 3.0)
    theirs.tell(taken, 4.0)
    assert storage.get_all_trials(sid) == reference.get_all_trials(sid)
    assert [t.state for t in storage.get_all_trials(sid)][-1] == TrialState.WAITING


_FAIL_AS_STALE = """
import sys, optuna
from mwt.tuning.storage import StorageTarget, fail_stale_trials, open_storage
from mwt.tuning.worker import quiet_optuna
quiet_optuna()
target = StorageTarget("sqlite", sys.argv[1], 10, 30, 3)
study = optuna.load_study(study_name="s", storage=open_storage(target))
fail_stale_trials(study)
"""


@pytest.mark.parametrize("fast", [True, False])
def test_a_trial_failed_as_stale_by_another_process_is_refused_as_optuna_refuses_it(
    tmp_path, monkeypatch, fast
):
    import subprocess
    import sys

    import sqlalchemy
    from optuna.storages._rdb import models

    from mwt.tuning.worker import tell
    from mwt.tuning.worker_cache import WorkerCachedStorage

    if not fast:
        monkeypatch.setenv("MWT_OPTUNA_FAST", "0")
    quiet_optuna()
    backend = open_storage(_target(tmp_path, "sqlite"))
    storage = WorkerCachedStorage(backend) if fast else backend  # Optuna wraps the latter
    study = optuna.create_study(study_name="s", storage=storage)  # type: ignore[arg-type]
    assert isinstance(study._storage, WorkerCachedStorage) == fast
    first, second, third = study.ask(), study.ask(), study.ask()  # running, this worker's
    for trial in (first, second, third):
        with one_transaction(trial, {"worker": "w"}):
            _suggest(trial)
        trial.report(1.0, 0)
        study._storage.record_heartbeat(trial._trial_id)
    with backend.engine.begin() as conn:  # this worker fell silent a minute ago
        conn.execute(
            sqlalchemy.update(models.TrialHeartbeatModel).values(
                heartbeat=sqlalchemy.text("datetime('now', '-60 seconds')")
            )
        )
    url = _target(tmp_path, "sqlite").url
    subprocess.run([sys.executable, "-c", _FAIL_AS_STALE, url], check=True, timeout=120)
    reference = open_storage(_target(tmp_path, "sqlite"))
    sid = study._study_id
    # the first trial is first read by tell, the second first listed, the third first told
    with pytest.raises(UpdateFinishedTrialError):  # the database's check, in the write
        study._storage.set_trial_state_values(third._trial_id, TrialState.COMPLETE, [1.0])
    assert reference.get_trial(third._trial_id).values is None  # nothing written
    with pytest.raises(ValueError, match="Cannot tell a FAIL trial"):
        study.tell(first, 1.0)
    assert study._storage.get_trial(first._trial_id) == reference.get_trial(first._trial_id)
    assert study.get_trials() == reference.get_all_trials(sid)  # all failed, and retried
    assert [t.state for t in study.get_trials()] == [TrialState.FAIL] * 3 + [TrialState.WAITING] * 3
    with pytest.raises(ValueError, match="Cannot tell a FAIL trial"):
        tell(study, second, 1.0, TrialState.COMPLETE)
    with pytest.raises(UpdateFinishedTrialError):  # the database's check
        second.report(2.0, 1)
    assert study.get_trials() == reference.get_all_trials(sid)


def test_the_worker_cache_skips_only_the_next_look_for_waiting_trials(tmp_path):
    from mwt.tuning.worker_cache import WorkerCachedStorage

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


@pytest.mark.parametrize("kind", [*KINDS, "worker_cache"])
def test_the_workers_tell_stores_and_returns_what_study_tell_does(tmp_path, kind):
    from mwt.tuning.worker import tell

    mirrored = kind == "worker_cache"
    if mirrored:
        study, _, _ = _worker_cache(tmp_path)
        kind = "sqlite"  # read back through Optuna's own storage
    else:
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
        assert told == stored or not mirrored  # the mirror: completion time and all
    with pytest.raises(ValueError, match="Cannot tell a COMPLETE trial"):  # Optuna's check
        tell(study, _asked(study, 0), 1.0, TrialState.COMPLETE)


def _asked(study: optuna.Study, number: int) -> optuna.Trial:
    """The finished trial ``number`` as a Trial object (as a worker would hold it)."""
    return optuna.Trial(study, study.trials[number]._trial_id)


def test_the_worker_cache_records_heartbeats_that_optunas_stale_check_reads(tmp_path):
    import sqlalchemy
    from optuna.storages._rdb import models

    from mwt.tuning.worker_cache import WorkerCachedStorage

    quiet_optuna()
    backend = open_storage(_target(tmp_path, "sqlite"))
    storage = WorkerCachedStorage(backend)  # type: ignore[arg-type]
    study = optuna.create_study(study_name="s", storage=storage)
    trial = study.ask()
    assert storage.heartbeat_recorded(trial._trial_id)  # the ask recorded its first beat
    assert storage._get_stale_trial_ids(study._study_id) == []
    beats = models.TrialHeartbeatModel

    def silent_for_a_minute() -> None:
        with backend.engine.begin() as conn:
            conn.execute(
                sqlalchemy.update(beats).values(
                    heartbeat=sqlalchemy.text("datetime('now', '-60 seconds')")
                )
            )

    silent_for_a_minute()  # the worker died right after its ask
    assert storage._get_stale_trial_ids(study._study_id) == [trial._trial_id]
    storage.record_heartbeat(trial._trial_id)  # a beat updates the row
    assert storage._get_stale_trial_ids(study._study_id) == []
    silent_for_a_minute()  # the worker fell silent a minute ago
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
    from mwt.tuning import trial_writes, worker_cache

    assert worker_cache.fast_paths()  # the pinned release (constraints.txt) is a tested one
    if how == "env":
        monkeypatch.setenv("MWT_OPTUNA_FAST", "0")
    else:
        monkeypatch.setattr(optuna, "__version__", "5.99.0")
    assert not worker_cache.fast_paths()
    study = _study(tmp_path, "sqlite")
    assert trial_writes._writer(study._storage) is None
    study.enqueue_trial(SETTING)
    trial = study.ask()
    with one_transaction(trial, {"worker": "w1"}):
        assert _suggest(trial) == SETTING
    stored = _study(tmp_path, "sqlite", create=False).get_trials()[0]
    assert stored.params == SETTING and stored.user_attrs == {"worker": "w1"}
    assert trial_states(study) == {TrialState.RUNNING: 1}


def test_a_popped_trials_first_heartbeat_is_recorded_with_the_pop(tmp_path):
    import sqlalchemy
    from optuna.storages._rdb import models

    from mwt.tuning.worker_cache import WorkerCachedStorage

    quiet_optuna()
    backend = open_storage(_target(tmp_path, "sqlite"))
    storage = WorkerCachedStorage(backend)  # type: ignore[arg-type]
    study = optuna.create_study(study_name="s", storage=storage)
    study.enqueue_trial({"a": 1.0})  # a retried trial is enqueued so: no beat
    study.get_trials()  # listed (as each ask lists the waiting trials) ...
    popped = study.ask()  # ... then popped by the conditional update
    assert popped.suggest_float("a", 0.0, 3.0) == 1.0
    assert storage.heartbeat_recorded(popped._trial_id)
    with backend.engine.connect() as conn:
        rows = conn.execute(sqlalchemy.select(models.TrialHeartbeatModel.trial_id)).all()
    assert [r.trial_id for r in rows] == [popped._trial_id]


def _beats(tmp_path: Path, trial_id: int) -> list[float]:
    """The heartbeat times of a journal trial recorded so far (read from the file)."""
    from mwt.tuning.storage import HEARTBEAT_ATTR

    journal = (tmp_path / "journal.log").read_text().splitlines()
    return [
        json.loads(line)["system_attr"][HEARTBEAT_ATTR]
        for line in journal
        if HEARTBEAT_ATTR in line and json.loads(line)["trial_id"] == trial_id
    ]


def test_one_heartbeat_thread_beats_for_each_trial_while_it_runs_and_not_after(tmp_path):
    import threading
    import time

    from mwt.tuning.storage import Heartbeat

    target = StorageTarget("journal", str(tmp_path / "journal.log"), 1, 3, 3)  # beat every 1 s
    quiet_optuna()
    study = optuna.create_study(study_name="s", storage=open_storage(target))
    beat = Heartbeat(study._storage)
    first, second = study.ask(), study.ask()
    before = threading.active_count()
    t0 = time.time()
    with beat.beating(first._trial_id):  # a long trial
        time.sleep(2.5)
    ended = time.time()
    thread = beat._thread
    beats = _beats(tmp_path, first._trial_id)
    assert len(beats) == 3 and t0 <= beats[0] < t0 + 0.5  # at once, then every second
    assert all(0.9 < b - a < 1.5 for a, b in zip(beats, beats[1:], strict=False)), beats
    assert beats[-1] <= ended
    with beat.beating(second._trial_id, first_recorded=True):  # next beat in a second
        time.sleep(1.3)
    assert beat._thread is thread and threading.active_count() == before + 1  # the same thread
    time.sleep(1.2)  # both trials ended: no beat for either
    assert _beats(tmp_path, first._trial_id) == beats
    assert len(_beats(tmp_path, second._trial_id)) == 1
    beat.close()
    assert not thread.is_alive()


def test_the_trial_lock_excludes_other_processes(tmp_path):
    import subprocess
    import sys
    import time

    from mwt.tuning.storage import _file_lock

    path = tmp_path / "sub" / "x.lock"  # its folder is made when missing
    script = (
        "import sys, time; from pathlib import Path; from mwt.tuning.storage import _file_lock\n"
        "print('waiting', flush=True)\n"
        "with _file_lock(Path(sys.argv[1])): print(time.time(), flush=True)\n"
    )
    with _file_lock(path):
        other = subprocess.Popen(
            [sys.executable, "-c", script, str(path)], stdout=subprocess.PIPE, text=True
        )
        assert other.stdout is not None
        assert other.stdout.readline() == "waiting\n"
        time.sleep(0.5)
        released = time.time()
    taken = float(other.stdout.readline())
    assert other.wait(timeout=60) == 0
    assert taken >= released


def test_the_samplers_system_attributes_are_written_with_the_parameters(tmp_path):
    study, storage, _ = _worker_cache(tmp_path)
    reference = open_storage(_target(tmp_path, "sqlite"))
    key = "tpe:relative_params:0"  # the constant liar's, after the 2 startup trials
    for value in (1.0, 2.0):
        trial = study.ask()
        with one_transaction(trial, {"worker": "w"}):
            _suggest(trial)
        study.tell(trial, value)
    trial = study.ask()
    with one_transaction(trial, {"worker": "w"}):
        _suggest(trial)
        assert storage._holding[trial._trial_id].keys() == {key}  # held back ...
        assert key not in reference.get_trial(trial._trial_id).system_attrs
    assert key in reference.get_trial(trial._trial_id).system_attrs  # ... written with them
    assert storage.get_trial(trial._trial_id) == reference.get_trial(trial._trial_id)
    study.tell(trial, 3.0)
    failing = study.ask()
    with pytest.raises(RuntimeError, match="boom"), one_transaction(failing, {"worker": "w"}):
        failing.suggest_float("a", 0.0, 3.0)
        raise RuntimeError("boom")
    stored = reference.get_trial(failing._trial_id)  # what Optuna would have written
    assert stored.params == {} and stored.user_attrs == {"worker": "w"}
    assert key in stored.system_attrs
    assert storage.get_trial(failing._trial_id) == stored
    assert not storage._holding
    assert storage.get_all_trials(study._study_id) == reference.get_all_trials(study._study_id)


def test_the_sqlite_driver_runs_the_prebuilt_statements_as_sqlalchemy_does(tmp_path):
    import sqlite3
    from datetime import datetime

    import sqlalchemy

    from mwt.tuning import sqlite_driver
    from mwt.tuning.trial_writes import _rows_sql
    from mwt.tuning.worker_cache import _sql

    study = _study(tmp_path, "sqlite")
    for value in (1.0, None):
        trial = study.ask()
        _suggest(trial)
        trial.set_user_attr("runs", 3)
        study.tell(trial, value, state=TrialState.COMPLETE if value else TrialState.PRUNED)
    study.ask()
    study.enqueue_trial({"a": 1.0})
    (tmp_path / "b").mkdir()
    with sqlite3.connect(tmp_path / "b" / "optuna.db") as copy:  # a copy with its WAL's rows
        sqlite3.connect(tmp_path / "optuna.db").backup(copy)
    engines = [open_storage(_target(p, "sqlite")).engine for p in (tmp_path, tmp_path / "b")]
    sql, rows, when = _sql(), _rows_sql(), datetime(2026, 12, 24, 3, 4, 5, 678901)
    steps: list[tuple[Any, Any]] = [
        (sql.states, {"sid": 1}),
        (sql.study_for_update, {"sid": 1}),
        (sql.insert_trial, {"p_sid": 1, "p_when": when}),
        (sql.count_before, {"sid": 1, "tid": 5}),
        (sql.number, {"tid": 5, "p_number": 4}),
        (sql.first_beat, {"p_tid": 5}),
        (sql.beat, {"tid": 5}),
        (sql.state, {"tid": 3}),
        (sql.started, {"tid": 1}),
        (sql.listing, {"sid": 1, "above": 1}),
        (sql.listing_ids, {"sid": 1, "above": 3, "ids": [1, 3]}),
        (sql.pop, {"tid": 4, "p_when": when}),
        (sql.pop, {"tid": 4, "p_when": when}),  # not waiting any more: no row
        (sql.finish, {"tid": 3, "p_state": TrialState.FAIL, "p_when": when}),
        (sql.finish, {"tid": 1, "p_state": TrialState.FAIL, "p_when": when}),  # finished
        (
            sql.insert_values,
            [{"trial_id": 3, "objective": 0, "value": 2.5, "value_type": "FINITE"}],
        ),
        (sql.delete_values, {"tid": 3, "n": 1}),
        (
            sql.insert_report,
            {
                "trial_id": 5,
                "step": 0,
                "intermediate_value": 0.5,
                "intermediate_value_type": "FINITE",
            },
        ),
        (rows.trial, {"tid": 2}),
        (rows.insert_attrs, [{"trial_id": 5, "key": k, "value_json": "1"} for k in "xy"]),
        (rows.delete_attrs, {"tid": 5, "keys": ["x", "y", "z"]}),
        (rows.insert_system_attrs, [{"trial_id": 5, "key": "s", "value_json": '"v"'}]),
        (rows.delete_system_attrs, {"tid": 5, "keys": ["s"]}),
        (sql.insert_system_attr, {"trial_id": 5, "key": "t", "value_json": "[1]"}),
        (sql.delete_system_attr, {"tid": 5, "key": "t"}),
    ]
    for statement, params in steps:
        with engines[0].begin() as conn:
            theirs = conn.execute(statement, params)
            want = (theirs.all() if theirs.returns_rows else [], theirs.rowcount)
            if statement is sql.insert_trial:
                want_id = theirs.inserted_primary_key[0]
        with sqlite_driver.begin(engines[1]) as conn:
            ours = conn.execute(statement, params)
            got = (ours.all(), ours.rowcount)
            if statement is sql.insert_trial:
                assert ours.inserted_primary_key[0] == want_id == 5
        assert [tuple(r) for r in got[0]] == [tuple(r) for r in want[0]], statement
        assert got[1] == want[1] or not isinstance(params, dict), statement
    # raised as SQLAlchemy raises it, and rolled back
    with pytest.raises(sqlalchemy.exc.IntegrityError), sqlite_driver.begin(engines[1]) as conn:
        conn.execute(sql.insert_system_attr, {"trial_id": 5, "key": "u", "value_json": "1"})
        conn.execute(sql.insert_system_attr, {"trial_id": 5, "key": "u", "value_json": "2"})
    dumps = [list(sqlite3.connect(p / "optuna.db").iterdump()) for p in (tmp_path, tmp_path / "b")]
    assert dumps[0] == dumps[1]  # the same rows, the same values (the failed block rolled back)


def test_a_mirrored_trial_is_handed_out_as_a_copy(tmp_path):
    study, storage, _ = _worker_cache(tmp_path)
    reference = open_storage(_target(tmp_path, "sqlite"))
    trial = study.ask()
    with one_transaction(trial, {"tags": ["a", 1], "worker": "w"}):
        _suggest(trial)
    trial.report(0.5, 0)
    got = storage.get_trial(trial._trial_id)  # from the mirror
    assert got == reference.get_trial(trial._trial_id)
    got.user_attrs["tags"].append("changed")  # what a caller may change of its copy
    got.user_attrs["runs"] = 1
    got.params["a"] = -1.0
    got.intermediate_values[1] = 2.0
    got.system_attrs["x"] = {"y": 1}
    assert storage.get_trial(trial._trial_id) == reference.get_trial(trial._trial_id)
    assert trial.user_attrs["tags"] == ["a", 1]


_ASK_AND_DIE = """
import os, signal, sys, optuna
from mwt.tuning.storage import StorageTarget, open_storage
from mwt.tuning.worker import quiet_optuna
from mwt.tuning.worker_cache import WorkerCachedStorage
quiet_optuna()
target = StorageTarget("sqlite", sys.argv[1], 1, 2, 3)
study = optuna.load_study(study_name="s", storage=WorkerCachedStorage(open_storage(target)))
study.ask()
os.kill(os.getpid(), signal.SIGKILL)  # before any heartbeat of the worker's own
"""


def test_a_worker_killed_right_after_its_ask_leaves_a_trial_that_goes_stale(tmp_path):
    import subprocess
    import sys
    import time

    from mwt.tuning.storage import fail_stale_trials

    target = StorageTarget("sqlite", f"sqlite:///{tmp_path / 'optuna.db'}", 1, 2, 3)
    quiet_optuna()
    study = optuna.create_study(study_name="s", storage=open_storage(target))
    killed = subprocess.run([sys.executable, "-c", _ASK_AND_DIE, target.url], timeout=120)
    assert killed.returncode == -9
    assert [t.state for t in study.get_trials()] == [TrialState.RUNNING]
    time.sleep(3.2)  # the grace period (2 s) after the beat its ask recorded
    fail_stale_trials(study)  # what the next worker does
    assert [t.state for t in study.get_trials()] == [TrialState.FAIL, TrialState.WAITING]


def test_the_journals_stale_check_counts_a_trials_start_as_a_beat(tmp_path):
    import time

    from optuna.distributions import FloatDistribution

    from mwt.tuning.storage import HEARTBEAT_ATTR

    target = StorageTarget("journal", str(tmp_path / "journal.log"), 1, 1, 3)  # grace 1 s
    quiet_optuna()
    study = optuna.create_study(study_name="s", storage=open_storage(target))
    storage = study._storage
    # a retried trial starts with the failed one's system attributes: its old beat too
    old = time.time() - 60
    study.add_trial(
        optuna.trial.create_trial(
            state=TrialState.WAITING,
            params={"a": 1.0},
            distributions={"a": FloatDistribution(0.0, 3.0)},
            system_attrs={HEARTBEAT_ATTR: old, "failed_trial": 0},
        )
    )
    retried = study.ask()  # popped: started now
    assert storage.get_trial(retried._trial_id).system_attrs[HEARTBEAT_ATTR] == old
    fresh = study.ask()  # no beat at all
    assert storage.heartbeat_recorded(retried._trial_id)  # the start counts as one
    assert storage._get_stale_trial_ids(study._study_id) == []
    storage.record_heartbeat(fresh._trial_id)
    time.sleep(1.3)  # the grace period after both starts, and after the beat
    assert sorted(storage._get_stale_trial_ids(study._study_id)) == [
        retried._trial_id,
        fresh._trial_id,
    ]
    storage.record_heartbeat(retried._trial_id)
    assert storage._get_stale_trial_ids(study._study_id) == [fresh._trial_id]


def test_the_worker_caches_full_read_is_optunas(tmp_path):
    """The Core read of trials in full (other workers' changed trials) gives what
    ``RDBStorage._get_trials`` gives, for trials of every state and every kind of row."""
    study, storage, backend = _worker_cache(tmp_path)
    sid = study._study_id
    for number, state in enumerate(
        [TrialState.COMPLETE, TrialState.PRUNED, TrialState.FAIL, TrialState.COMPLETE]
    ):
        trial = study.ask()
        _suggest(trial)
        trial.suggest_categorical("c", [None, 1, 2.5, "x", True])
        trial.suggest_float("s", 0.0, 1.0, step=0.25)
        trial.set_user_attr("tags", ["a", {"b": 1}])
        trial.set_user_attr("gap", 1.5 + number)
        storage.set_trial_system_attr(trial._trial_id, "note", {"x": [1, 2]})
        for step, value in enumerate([2.5, float("inf"), float("-inf"), float("nan"), 0.5]):
            trial.report(value, step)
        value = [1.0, None, None, float("inf")][number]
        study.tell(trial, value, state=state)
    study.enqueue_trial({"a": 1.0}, user_attrs={"q": 1})
    study.ask()  # left running, with no parameter
    ids = {t._trial_id for t in backend.get_all_trials(sid)}
    for want, above in ((ids, -1), ({min(ids)}, max(ids) - 2), (set(), max(ids) - 1)):
        mine = storage._full_trials(sid, want, above)
        theirs = backend._get_trials(sid, None, want, above)
        assert [t._trial_id for t in mine] == [t._trial_id for t in theirs]
        assert mine  # (each case reads some)
        for a, b in zip(mine, theirs, strict=True):
            # repr: a NaN report equals itself (and the other NaN) only so
            assert repr(a.intermediate_values) == repr(b.intermediate_values)
            assert repr(b.intermediate_values).count("nan") == (b.number < 4)
            a.intermediate_values, b.intermediate_values = {}, {}
            assert a == b
            assert list(a.params) == list(b.params)  # in the parameters' order
            assert a.datetime_start == b.datetime_start and a.datetime_start is not None
