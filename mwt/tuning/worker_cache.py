"""The worker's cache of an Optuna RDB storage: fewer round trips per trial.

Each Optuna storage call is a round trip: on RDBStorage (SQLAlchemy) about
1 ms of CPU, most of it in the ORM's session around 4-6 SQL statements. A
tuning trial of short runs makes dozens. :class:`WorkerCachedStorage` mirrors
the worker's own trials so that they are never read back, lists the study's
trials with one light query, and makes the hot writes with prebuilt
SQLAlchemy Core statements; :func:`trial_states` counts the trials by state
in one aggregate query. Writing a trial's parameters and attributes in one
round trip is :mod:`mwt.tuning.trial_writes`.

These use Optuna internals, so they are on only with the Optuna releases
they were tested against (:data:`TESTED_OPTUNA`; ``MWT_OPTUNA_FAST=0`` turns
them off): otherwise Optuna's public calls, slower, never wrong.
"""

from __future__ import annotations

import contextlib
import copy
import functools
import os
from collections.abc import Callable, Container, Iterator, Sequence
from typing import Any

import optuna
from optuna.storages import RDBStorage
from optuna.storages._cached_storage import (  # what load_study wraps RDBStorage in
    _CachedStorage,
    _StudyInfo,
)
from optuna.trial import FrozenTrial, TrialState

from mwt.tuning.sqlite_driver import begin, connect

#: The Optuna releases whose internals the fast paths were tested against
#: (tests/test_tune_storage.py compares each with Optuna's public calls on real
#: SQLite and journal storages). Any other release, or ``MWT_OPTUNA_FAST=0``,
#: uses Optuna's public calls: slower, never wrong.
TESTED_OPTUNA = ("5.1.",)


def fast_paths() -> bool:
    """Whether the shortcuts of this module and :mod:`mwt.tuning.trial_writes` may be
    used with this Optuna."""
    if os.environ.get("MWT_OPTUNA_FAST", "1") == "0":
        return False
    return optuna.__version__.startswith(TESTED_OPTUNA)


class WorkerCachedStorage(_CachedStorage):
    """Optuna's cache over an RDBStorage (what ``optuna.load_study`` wraps it in)
    that also mirrors the worker's own trials, skips the look for waiting
    trials when the worker has just counted none, and records a heartbeat in
    one or two statements.

    **The mirror.** Optuna's cache reads every unfinished trial back from the
    database whenever it lists the study's trials (``Study.ask``, each TPE
    sampling) and whenever one is asked for (``Study.tell``, ``Trial``): on
    SQLite 6-7 SQL statements through the ORM, about 4-5 ms each time. A
    running trial is written only by the worker running it (its parameters,
    attributes, reports, state); another worker only ever fails it, when its
    heartbeat is stale. So the trials this storage creates (or pops from the
    waiting ones) are *own*: every write to one goes to the database with
    Optuna's rows and checks, and, once it succeeds, into the cached trial
    too, converted as a read-back would convert it (JSON attribute values,
    distributions, stored floats, the times as the row keeps them). An own
    trial is then never read back in full: a read of it looks at its state
    only (one light query) and answers from the mirror if the state is the
    one mirrored, else reads it as Optuna does and stops mirroring it (a
    trial failed as stale by another worker: ``Study.tell`` refuses it as on
    Optuna's path). Listing the trials looks up the ids and states of the
    trials Optuna would re-read in one light query, and reads in full only
    those that are new, or unfinished trials of other workers (the constant
    liar needs their parameters), or whose state changed; a waiting trial is
    read once (nothing writes to it until a worker pops it, which changes its
    state). With one worker and sampled settings, nothing is read in full.

    **The writes** of the hot path are SQLAlchemy Core statements, built once
    (the ORM session reads a row before it writes it): creating the trial
    (Optuna's insert and numbering), popping a waiting one, a report at a new
    step, and finishing the trial (state and completion time set only if it
    is not finished, else Optuna's ``UpdateFinishedTrialError``; its value
    rows). Parameters and attributes go through :func:`one_transaction` and
    :func:`set_user_attrs`, anything else through Optuna's own calls. Any
    failed write stops the mirroring of that trial (the database decides).

    The mirror assumes what mwt guarantees: nothing but the trial's worker
    writes to a running trial except to finish it, and nothing writes to a
    waiting trial but the worker popping it. A write by another process to
    an attribute of such a trial that is not its state is not seen by this
    worker (Optuna's cache keeps a finished trial as it has it, for good).
    """

    def __init__(self, backend: RDBStorage) -> None:
        super().__init__(backend)
        self._fresh: int | None = None
        self._none_waiting = False
        #: ids of the trials whose cached FrozenTrial is the mirror of this worker's writes
        self._own: set[int] = set()
        #: ids of the waiting trials cached as read from the database
        self._read_waiting: set[int] = set()
        #: the system attributes held back by holding_system_attrs, by trial id
        self._holding: dict[int, dict[str, Any]] = {}
        #: ids of the trials whose first heartbeat this storage recorded as it made or
        #: popped them
        self._beaten: set[int] = set()
        self._mirrors = _mirrorable(backend)

    def none_waiting(self) -> None:
        """The caller has just counted no waiting trial, under the trial lock, and
        asks for a trial now: that ask's look for a waiting one (which reads
        them with all their rows) is skipped. It is the next ``get_all_trials``
        call, the first that ``Study.ask`` makes; any call clears the mark.
        Only lock holders make waiting trials during a study (the stale-trial
        retries); one enqueued by hand meanwhile waits for the next ask."""
        self._none_waiting = True

    def heartbeat_recorded(self, trial_id: int) -> bool:
        """Whether the trial's first heartbeat was recorded in the transaction that made
        or popped it (the worker's next beat is then due an interval later).

        Optuna's stale check passes over a running trial without a heartbeat, so
        a worker killed between its ask and a first beat of its own would leave
        a trial that runs for ever; recorded with the trial, it cannot."""
        with self._lock:
            return trial_id in self._beaten

    # -- reads ----------------------------------------------------------------------

    def get_all_trials(
        self,
        study_id: int,
        deepcopy: bool = True,
        states: Container[TrialState] | None = None,
    ) -> list[FrozenTrial]:
        if self._none_waiting and states is not None and tuple(states) == (TrialState.WAITING,):
            self._none_waiting = False
            return []
        self._none_waiting = False
        return super().get_all_trials(study_id, deepcopy=deepcopy, states=states)

    def get_trial(self, trial_id: int) -> FrozenTrial:
        with self._lock:
            if trial_id == self._fresh:  # Trial.__init__ right after the insert
                self._fresh = None
                return _copied(self._cached(trial_id))
            finished = self._get_cached_trial(trial_id)  # Optuna's: cached for good
            if finished is not None:
                return finished
            if trial_id in self._own:
                mirror = self._cached(trial_id)
                if self._stored_state(trial_id) == mirror.state:
                    return _copied(mirror)  # a fresh object, as a read-back is
                self._own.discard(trial_id)  # changed by another worker: read it
        return super().get_trial(trial_id)

    def _read_trials_from_remote_storage(self, study_id: int) -> None:
        if not self._mirrors:
            return super()._read_trials_from_remote_storage(study_id)
        with self._lock:
            if study_id not in self._studies:
                self._studies[study_id] = _StudyInfo()
            study = self._studies[study_id]
            # Optuna re-reads the unfinished trials and those after the last finished one
            last = study.last_finished_trial_id
            rows = self._stored_states(
                study_id, {i for i in study.unfinished_trial_ids if i <= last}, last
            )
            need = {i for i, state in rows.items() if not self._current(i, state)}
            read: list[FrozenTrial] = []
            if need:  # the ids asked for, and trials created since the light query
                # (above the largest id it saw, not above the largest needed: the
                # current trials between them, e.g. enqueued ones still waiting, are
                # not read again in full each time another worker pops or ends one)
                for t in self._full_trials(study_id, need, max(rows)):
                    if t._trial_id in self._own and self._cached(t._trial_id).state == t.state:
                        continue  # created since by this worker: the mirror is newer
                    self._own.discard(t._trial_id)
                    if t.state == TrialState.WAITING:
                        self._read_waiting.add(t._trial_id)
                    else:
                        self._read_waiting.discard(t._trial_id)
                    read.append(t)
                    rows[t._trial_id] = t.state
            self._add_trials_to_cache(study_id, read)
            for trial_id, state in rows.items():  # Optuna's bookkeeping
                if not state.is_finished():
                    study.unfinished_trial_ids.add(trial_id)
                    continue
                study.last_finished_trial_id = max(study.last_finished_trial_id, trial_id)
                study.unfinished_trial_ids.discard(trial_id)
                self._own.discard(trial_id)  # finished: Optuna's cache keeps it as it is

    # -- writes ---------------------------------------------------------------------

    def create_new_trial(self, study_id: int, template_trial: FrozenTrial | None = None) -> int:
        import sqlalchemy.exc

        self._none_waiting = False
        if template_trial is not None or not self._mirrors:
            self._fresh = None
            return super().create_new_trial(study_id, template_trial)
        try:
            trial = self._insert_trial(study_id)
        except sqlalchemy.exc.OperationalError:  # busy, a lost connection: Optuna's retries
            trial = None
        trial_id = super().create_new_trial(study_id) if trial is None else trial._trial_id
        with self._lock:
            if trial is not None:
                self._studies.setdefault(study_id, _StudyInfo())
                self._add_trials_to_cache(study_id, [trial])
                self._beaten.add(trial_id)
            self._fresh = trial_id  # Trial.__init__ reads it next
            self._own.add(trial_id)  # cached as inserted: running, nothing else
        return trial_id

    def _insert_trial(self, study_id: int) -> FrozenTrial:
        """The rows of ``RDBStorage.create_new_trial`` without a template, with SQLAlchemy
        Core: the study row locked (where the database can), the trial inserted
        running, then numbered by the study's trials before it, and its first
        heartbeat (``RDBStorage.record_heartbeat``'s row), in one transaction."""
        import types
        from datetime import datetime

        from optuna.storages._rdb import models

        t, sql = models.TrialModel, _sql()
        row = types.SimpleNamespace()
        vars(t)["datetime_start"].fset(row, datetime.now())  # the model's UTC conversion
        with begin(self._backend.engine) as conn:
            if conn.execute(sql.study_for_update, {"sid": study_id}).first() is None:
                raise KeyError(models.NOT_FOUND_MSG)
            trial_id = conn.execute(
                sql.insert_trial, {"p_sid": study_id, "p_when": row._datetime_start_utc}
            ).inserted_primary_key[0]
            number = conn.execute(sql.count_before, {"sid": study_id, "tid": trial_id}).scalar_one()
            conn.execute(sql.number, {"tid": trial_id, "p_number": number})
            conn.execute(sql.first_beat, {"p_tid": trial_id})  # a new trial has no beat row
            if self._backend.engine.name != "sqlite":  # as kept (MySQL: whole seconds)
                row._datetime_start_utc = conn.execute(sql.started, {"tid": trial_id}).scalar_one()
        return FrozenTrial(
            number=int(number),
            state=TrialState.RUNNING,
            value=None,
            values=None,
            datetime_start=vars(t)["datetime_start"].fget(row),
            datetime_complete=None,
            params={},
            distributions={},
            user_attrs={},
            system_attrs={},
            intermediate_values={},
            trial_id=int(trial_id),
        )

    def set_trial_param(
        self,
        trial_id: int,
        param_name: str,
        param_value_internal: float,
        distribution: Any,
    ) -> None:
        with self._mirror_on_success(trial_id):
            super().set_trial_param(trial_id, param_name, param_value_internal, distribution)
        with self._lock:
            self._mirror_rows(trial_id, [(param_name, param_value_internal, distribution)], {})

    def set_trial_user_attr(self, trial_id: int, key: str, value: Any) -> None:
        with self._mirror_on_success(trial_id):
            super().set_trial_user_attr(trial_id, key, value)
        with self._lock:
            self._mirror_rows(trial_id, [], {key: value})

    @contextlib.contextmanager
    def holding_system_attrs(self, trial_id: int) -> Iterator[dict[str, Any]]:
        """Hold back this process's writes of the trial's system attributes during the
        block, into the dict it yields (:func:`one_transaction` writes them with the
        trial's parameters); the trial's, if it is this worker's own, else nothing
        is held."""
        held: dict[str, Any] = {}
        with self._lock:
            if trial_id in self._own and self._mirrors and trial_id not in self._holding:
                self._holding[trial_id] = held
        try:
            yield held
        finally:
            with self._lock:
                if self._holding.get(trial_id) is held:
                    del self._holding[trial_id]

    def set_trial_system_attr(self, trial_id: int, key: str, value: Any) -> None:
        with self._lock:
            held = self._holding.get(trial_id)
            if held is not None:  # written with the trial's parameters
                held[key] = value
                return
            own = trial_id in self._own and self._mirrors
            fresh = own and key not in self._cached(trial_id).system_attrs
        with self._mirror_on_success(trial_id):
            if own:  # the constant liar's relative parameters: each trial after the startup
                self._write_system_attr(trial_id, key, value, fresh)
            else:
                super().set_trial_system_attr(trial_id, key, value)
        with self._lock:
            self._change(trial_id, lambda t: t.system_attrs.update({key: _as_read(value)}))

    def _write_system_attr(self, trial_id: int, key: str, value: Any, fresh: bool) -> None:
        """The row of ``RDBStorage.set_trial_system_attr`` with its check (the trial exists
        and is updatable), in one transaction of 2-3 prebuilt statements (Optuna's
        ORM session and upsert statement, built per call, take about 3 ms);
        ``fresh``: the trial has no row of ``key`` (the mirror knows)."""
        import json

        from optuna.storages._rdb import models

        sql = _sql()
        with begin(self._backend.engine) as conn:
            state = conn.execute(sql.state, {"tid": trial_id}).scalar_one_or_none()
            if state is None:
                raise KeyError(models.NOT_FOUND_MSG)
            self._backend.check_trial_is_updatable(trial_id, state)
            if not fresh:
                conn.execute(sql.delete_system_attr, {"tid": trial_id, "key": key})
            conn.execute(
                sql.insert_system_attr,
                {"trial_id": trial_id, "key": key, "value_json": json.dumps(value)},
            )

    def set_trial_intermediate_value(
        self, trial_id: int, step: int, intermediate_value: float
    ) -> None:
        from optuna.storages._rdb import models

        with self._lock:
            new = trial_id in self._own and step not in self._cached(trial_id).intermediate_values
        with self._mirror_on_success(trial_id):
            if new:  # a report of this worker's trial at a new step (racing: each run)
                self._insert_report(trial_id, step, intermediate_value)
            else:
                super().set_trial_intermediate_value(trial_id, step, intermediate_value)
        m = models.TrialIntermediateValueModel
        value = m.stored_repr_to_intermediate_value(
            *m.intermediate_value_to_stored_repr(intermediate_value)
        )
        with self._lock:
            self._change(trial_id, lambda t: t.intermediate_values.__setitem__(step, value))

    def _insert_report(self, trial_id: int, step: int, intermediate_value: float) -> None:
        """The row of ``RDBStorage.set_trial_intermediate_value`` at a step the trial
        has none of (the mirror knows), with Optuna's check, in one transaction
        of two statements (the ORM session reads the trial and looks for the row)."""
        from optuna.storages._rdb import models

        m, sql = models.TrialIntermediateValueModel, _sql()
        stored, kind = m.intermediate_value_to_stored_repr(intermediate_value)
        with begin(self._backend.engine) as conn:
            state = conn.execute(sql.state, {"tid": trial_id}).scalar_one_or_none()
            if state is None:
                raise KeyError(models.NOT_FOUND_MSG)
            self._backend.check_trial_is_updatable(trial_id, state)
            conn.execute(
                sql.insert_report,
                {
                    "trial_id": trial_id,
                    "step": step,
                    "intermediate_value": stored,
                    "intermediate_value_type": kind,
                },
            )

    def set_trial_state_values(
        self, trial_id: int, state: TrialState, values: Sequence[float] | None = None
    ) -> bool:
        with self._lock:
            finishing = state.is_finished() and trial_id in self._own
        if finishing:  # Study.tell of this worker's trial: one transaction, then the mirror
            with self._lock:
                had_values = self._cached(trial_id).values is not None
            with self._mirror_on_success(trial_id):
                stored, completed = self._finish_row(trial_id, state, values, had_values)

            def finish(t: FrozenTrial) -> None:
                t.state = state
                if stored is not None:
                    t.values = stored
                t.datetime_complete = completed

            with self._lock:
                self._change(trial_id, finish)
            return True
        if state == TrialState.RUNNING and values is None and self._mirrors:
            with self._lock:
                listed = trial_id in self._read_waiting  # cached as it is in the database
            if listed:  # Study.ask popping a waiting trial it has just listed
                return self._pop(trial_id)
        with self._mirror_on_success(trial_id):
            done = super().set_trial_state_values(trial_id, state, values)
        if not done:  # a conflict: the database decides
            with self._lock:
                self._own.discard(trial_id)
        return done

    def _finish_row(
        self,
        trial_id: int,
        state: TrialState,
        values: Sequence[float] | None,
        had_values: bool = True,
    ) -> tuple[list[float] | None, Any]:
        """The rows of ``RDBStorage.set_trial_state_values`` finishing a trial, with
        SQLAlchemy Core in one transaction (the ORM session reads the trial and
        its value rows first): the state and completion time, set only if the
        trial is not finished (else Optuna's ``UpdateFinishedTrialError``), and
        its value rows (``had_values``: the trial may have some to replace).
        Returns the values and completion time as read back."""
        import types
        from datetime import datetime

        from optuna.storages._rdb import models

        t, v, sql = models.TrialModel, models.TrialValueModel, _sql()
        row = types.SimpleNamespace()
        vars(t)["datetime_complete"].fset(row, datetime.now())  # the model's UTC conversion
        with begin(self._backend.engine) as conn:
            updated = conn.execute(
                sql.finish,
                {"tid": trial_id, "p_state": state, "p_when": row._datetime_complete_utc},
            ).rowcount
            if not updated:  # no such trial, or finished by another worker
                found = conn.execute(sql.state, {"tid": trial_id}).scalar_one_or_none()
                if found is None:
                    raise KeyError(models.NOT_FOUND_MSG)
                self._backend.check_trial_is_updatable(trial_id, found)
                raise AssertionError(f"trial {trial_id} is {found} but could not be updated")
            stored = None
            if values is not None:
                reprs = [v.value_to_stored_repr(x) for x in values]
                if had_values:
                    conn.execute(sql.delete_values, {"tid": trial_id, "n": len(reprs)})
                conn.execute(
                    sql.insert_values,
                    [
                        {"trial_id": trial_id, "objective": i, "value": x, "value_type": kind}
                        for i, (x, kind) in enumerate(reprs)
                    ],
                )
                stored = [v.stored_repr_to_value(x, kind) for x, kind in reprs]
            if self._backend.engine.name != "sqlite":  # as kept (MySQL: whole seconds)
                row._datetime_complete_utc = conn.execute(
                    sql.completed, {"tid": trial_id}
                ).scalar_one()
        return stored, _local_time(row)  # SQLite keeps the microseconds

    def record_heartbeat(self, trial_id: int) -> None:
        """RDBStorage's heartbeat row (the database's time), with SQLAlchemy Core:
        an update, or an insert for the trial's first beat (Optuna's ORM session
        reads the row first). Called from the heartbeat thread: it touches no cache."""
        from optuna.storages._rdb import models

        backend = self._backend
        beats = getattr(models, "TrialHeartbeatModel", None)
        if beats is None or not hasattr(backend, "engine"):
            return super().record_heartbeat(trial_id)
        sql = _sql()
        with begin(backend.engine) as conn:
            if not conn.execute(sql.beat, {"tid": trial_id}).rowcount:
                conn.execute(sql.first_beat, {"p_tid": trial_id})

    # -- the mirror (callers hold self._lock unless said) -------------------------------

    def _cached(self, trial_id: int) -> FrozenTrial:
        study_id, number = self._trial_id_to_study_id_and_number[trial_id]
        return self._studies[study_id].trials[number]

    def _change(self, trial_id: int, change: Callable[[FrozenTrial], Any]) -> None:
        """Apply ``change`` to a copy of the own trial's mirror and cache the copy:
        a cached trial is replaced, never changed in place, so the lists that
        ``get_all_trials(deepcopy=False)`` handed out keep what they were."""
        if trial_id not in self._own:
            return
        copied = _copied(self._cached(trial_id))
        change(copied)
        study_id, number = self._trial_id_to_study_id_and_number[trial_id]
        self._studies[study_id].trials[number] = copied

    def _mirror_rows(
        self,
        trial_id: int,
        params: list[tuple[str, float, Any]],
        attrs: dict[str, Any],
        system: dict[str, Any] | None = None,
    ) -> None:
        """Mirror parameters (internal values), user and system attributes just written."""
        from optuna.distributions import distribution_to_json, json_to_distribution

        def write(t: FrozenTrial) -> None:
            for name, value, dist in params:
                stored = json_to_distribution(distribution_to_json(dist))  # as read back
                t.distributions[name] = stored
                t.params[name] = stored.to_external_repr(float(value))
            for k, v in attrs.items():
                t.user_attrs[k] = _as_read(v)
            for k, v in (system or {}).items():
                t.system_attrs[k] = _as_read(v)

        self._change(trial_id, write)

    @contextlib.contextmanager
    def _mirror_on_success(self, trial_id: int) -> Iterator[None]:
        """A failed write leaves the trial to the database (not mirrored any more)."""
        try:
            yield
        except BaseException:
            with self._lock:
                self._own.discard(trial_id)
            raise

    def _current(self, trial_id: int, state: TrialState) -> bool:
        """Whether the cached trial is what the database holds, given its stored
        state: an own trial in the state mirrored, or a waiting trial still
        waiting (nothing writes to a waiting trial but the worker that pops
        it, and popping changes its state; Optuna re-reads it at every look)."""
        if trial_id in self._own:
            return self._cached(trial_id).state == state
        return state == TrialState.WAITING and trial_id in self._read_waiting

    def _pop(self, trial_id: int) -> bool:
        """``RDBStorage.set_trial_state_values(trial_id, RUNNING)`` of a waiting trial,
        as one conditional update (running from now if it is still waiting; False
        if another worker took it; Optuna's ``UpdateFinishedTrialError`` if it is
        finished), with the trial's first heartbeat; the popped trial is then
        mirrored from the cached waiting one."""
        import types
        from datetime import datetime

        from optuna.storages._rdb import models

        t, sql = models.TrialModel, _sql()
        row = types.SimpleNamespace()
        vars(t)["datetime_start"].fset(row, datetime.now())  # the model's UTC conversion
        with begin(self._backend.engine) as conn:
            popped = conn.execute(
                sql.pop, {"tid": trial_id, "p_when": row._datetime_start_utc}
            ).rowcount
            if not popped:
                found = conn.execute(sql.state, {"tid": trial_id}).scalar_one_or_none()
                if found is None:
                    raise KeyError(models.NOT_FOUND_MSG)
                self._backend.check_trial_is_updatable(trial_id, found)
                return False  # running: another worker popped it
            if not conn.execute(sql.beat, {"tid": trial_id}).rowcount:  # its first beat
                conn.execute(sql.first_beat, {"p_tid": trial_id})
            if self._backend.engine.name != "sqlite":  # as kept (MySQL: whole seconds)
                row._datetime_start_utc = conn.execute(sql.started, {"tid": trial_id}).scalar_one()
        started = vars(t)["datetime_start"].fget(row)
        with self._lock:
            self._beaten.add(trial_id)
            if trial_id in self._read_waiting:  # the cached trial is the waiting one
                self._read_waiting.discard(trial_id)
                self._own.add(trial_id)

                def start(trial: FrozenTrial) -> None:
                    trial.state = TrialState.RUNNING
                    trial.datetime_start = started

                self._change(trial_id, start)
                self._fresh = trial_id  # Trial.__init__ reads it next
        return True

    def _stored_state(self, trial_id: int) -> TrialState | None:
        with connect(self._backend.engine) as conn:
            return conn.execute(_sql().state, {"tid": trial_id}).scalar_one_or_none()

    def _full_trials(self, study_id: int, ids: set[int], above: int) -> list[FrozenTrial]:
        """``RDBStorage._get_trials(study_id, None, ids, above)``: the study's trials with
        an id in ``ids`` or above ``above``, in full, by id; with the Core statements
        of :func:`_sql`, in one read transaction. Optuna's ORM read (a query per
        table through ``selectinload``, a model object per row) takes about 9 ms
        of CPU for three or four trials right after a solver run: with two workers,
        one such read per trial, for the other worker's trials that changed."""
        import json
        import types

        from optuna import distributions
        from optuna.storages._rdb import models as m

        sql = _sql()
        with connect(self._backend.engine) as conn:
            head = conn.execute(
                sql.full_trials, {"sid": study_id, "ids": sorted(ids), "above": above}
            ).all()
            found = [int(row[0]) for row in head]
            tables = {}
            if found:
                for name in ("full_params", "full_values", "full_user", "full_system", "full_iv"):
                    tables[name] = conn.execute(getattr(sql, name), {"ids": found}).all()
        by: dict[str, dict[int, list[Any]]] = {}
        for name, rows in tables.items():
            per = by[name] = {}
            for row in rows:
                per.setdefault(int(row[0]), []).append(row)
        out = []
        for trial_id, number, state, start, complete in head:
            trial_id = int(trial_id)
            stored = by.get("full_values", {}).get(trial_id)
            values: list[float] | None = None
            if stored:
                values = [0.0] * len(stored)
                for _, objective, value, value_type in stored:
                    values[objective] = m.TrialValueModel.stored_repr_to_value(value, value_type)
            params = sorted(by.get("full_params", {}).get(trial_id, []), key=lambda r: r[1])
            dists = {r[2]: distributions.json_to_distribution(r[4]) for r in params}
            row = types.SimpleNamespace(_datetime_start_utc=start, _datetime_complete_utc=complete)
            model = vars(m.TrialModel)
            out.append(
                FrozenTrial(
                    number=number,
                    state=TrialState[state.name],
                    value=None,
                    values=values,
                    datetime_start=model["datetime_start"].fget(row),
                    datetime_complete=model["datetime_complete"].fget(row),
                    params={r[2]: dists[r[2]].to_external_repr(r[3]) for r in params},
                    distributions=dists,
                    user_attrs={
                        r[1]: json.loads(r[2]) for r in by.get("full_user", {}).get(trial_id, [])
                    },
                    system_attrs={
                        r[1]: json.loads(r[2]) for r in by.get("full_system", {}).get(trial_id, [])
                    },
                    intermediate_values={
                        r[1]: m.TrialIntermediateValueModel.stored_repr_to_intermediate_value(
                            r[2], r[3]
                        )
                        for r in by.get("full_iv", {}).get(trial_id, [])
                    },
                    trial_id=trial_id,
                )
            )
        return out

    def _stored_states(self, study_id: int, ids: set[int], above: int) -> dict[int, TrialState]:
        """The states of the study's trials with an id in ``ids`` or above ``above``
        (Optuna's condition for re-reading), in one query (KeyError: no such study)."""
        from optuna.storages._rdb import models

        sql = _sql()
        with connect(self._backend.engine) as conn:
            if ids:
                args = {"sid": study_id, "above": above, "ids": sorted(ids)}
                rows = conn.execute(sql.listing_ids, args).all()
            else:
                rows = conn.execute(sql.listing, {"sid": study_id, "above": above}).all()
        if not rows:
            raise KeyError(models.NOT_FOUND_MSG)  # as Optuna's read of the study
        return {int(i): TrialState[state.name] for _, i, state in rows if i is not None}


@functools.cache
def _sql() -> Any:
    """The SQLAlchemy Core statements of the worker's cache, built once with bound
    parameters (building a statement costs about 0.1 ms, more than running it
    on SQLite)."""
    import types

    import sqlalchemy as sa
    from optuna.storages._rdb import models as m

    t, s, p = m.TrialModel, m.StudyModel, sa.bindparam
    finished = [state for state in TrialState if state.is_finished()]

    def listing(cond: Any) -> Any:
        return (
            sa.select(s.study_id, t.trial_id, t.state)
            .select_from(s)
            .outerjoin(t, sa.and_(t.study_id == s.study_id, cond))
            .where(s.study_id == p("sid"))
        )

    v, beats, system = m.TrialValueModel, m.TrialHeartbeatModel, m.TrialSystemAttributeModel
    return types.SimpleNamespace(
        states=sa.select(t.state, sa.func.count()).where(t.study_id == p("sid")).group_by(t.state),
        study_for_update=sa.select(s.study_id).where(s.study_id == p("sid")).with_for_update(),
        insert_trial=sa.insert(t).values(
            {
                t.study_id: p("p_sid"),
                t.number: None,
                t.state: TrialState.RUNNING,
                t._datetime_start_utc: p("p_when"),
            }
        ),
        count_before=sa.select(sa.func.count(t.trial_id)).where(
            t.study_id == p("sid"), t.trial_id < p("tid")
        ),
        number=sa.update(t).where(t.trial_id == p("tid")).values({t.number: p("p_number")}),
        state=sa.select(t.state).where(t.trial_id == p("tid")),
        started=sa.select(t._datetime_start_utc).where(t.trial_id == p("tid")),
        completed=sa.select(t._datetime_complete_utc).where(t.trial_id == p("tid")),
        finish=sa.update(t)  # not finished: "state != ..." each (no IN list to expand)
        .where(t.trial_id == p("tid"), *(t.state != state for state in finished))
        .values({t.state: p("p_state"), t._datetime_complete_utc: p("p_when")}),
        pop=sa.update(t)
        .where(t.trial_id == p("tid"), t.state == TrialState.WAITING)
        .values({t.state: TrialState.RUNNING, t._datetime_start_utc: p("p_when")}),
        delete_values=sa.delete(v).where(v.trial_id == p("tid"), v.objective < p("n")),
        insert_values=sa.insert(v),
        insert_report=sa.insert(m.TrialIntermediateValueModel),
        delete_system_attr=sa.delete(system).where(
            system.trial_id == p("tid"), system.key == p("key")
        ),
        insert_system_attr=sa.insert(system),
        listing=listing(t.trial_id > p("above")),
        listing_ids=listing(
            sa.or_(t.trial_id.in_(p("ids", expanding=True)), t.trial_id > p("above"))
        ),
        # RDBStorage._get_trials' read, table by table (by primary key, as selectinload)
        full_trials=sa.select(
            t.trial_id, t.number, t.state, t._datetime_start_utc, t._datetime_complete_utc
        )
        .where(
            t.study_id == p("sid"),
            sa.or_(t.trial_id.in_(p("ids", expanding=True)), t.trial_id > p("above")),
        )
        .order_by(t.trial_id),
        full_params=_rows_of(
            m.TrialParamModel, "param_id", "param_name", "param_value", "distribution_json"
        ),
        full_values=_rows_of(v, "objective", "value", "value_type"),
        full_user=_rows_of(m.TrialUserAttributeModel, "key", "value_json"),
        full_system=_rows_of(system, "key", "value_json"),
        full_iv=_rows_of(
            m.TrialIntermediateValueModel, "step", "intermediate_value", "intermediate_value_type"
        ),
        beat=sa.update(beats)
        .where(beats.trial_id == p("tid"))
        .values(heartbeat=sa.func.current_timestamp()),
        first_beat=sa.insert(beats).values(
            trial_id=p("p_tid"), heartbeat=sa.func.current_timestamp()
        ),
    )


def _rows_of(model: Any, *columns: str) -> Any:
    """``SELECT trial_id, <columns> FROM <model's table> WHERE trial_id IN :ids``,
    in primary-key order."""
    import sqlalchemy as sa

    table = model.__table__
    return (
        sa.select(table.c.trial_id, *(table.c[c] for c in columns))
        .where(table.c.trial_id.in_(sa.bindparam("ids", expanding=True)))
        .order_by(*table.primary_key.columns)
    )


def _copied(t: FrozenTrial) -> FrozenTrial:
    """A copy of a mirrored trial as independent as ``copy.deepcopy``'s for what
    changes a trial: new containers (parameters, distributions, attributes,
    reports, values) and deep copies of the attribute values that are not
    scalars; the distributions themselves, values that nothing changes (as
    Optuna's cache shares them between its trials), are not copied. A deep
    copy of a trial of 7 parameters takes about 80 us (its distributions' pickling
    protocol); this, a tenth of it."""

    def attrs(d: dict[str, Any]) -> dict[str, Any]:
        return {
            k: v if v is None or isinstance(v, (str, int, float)) else copy.deepcopy(v)
            for k, v in d.items()
        }

    return FrozenTrial(
        number=t.number,
        state=t.state,
        value=None,
        values=None if t.values is None else list(t.values),
        datetime_start=t.datetime_start,
        datetime_complete=t.datetime_complete,
        params=dict(t.params),
        distributions=dict(t.distributions),
        user_attrs=attrs(t.user_attrs),
        system_attrs=attrs(t.system_attrs),
        intermediate_values=dict(t.intermediate_values),
        trial_id=t._trial_id,
    )


def _as_read(value: Any) -> Any:
    """An attribute value as the database gives it back (stored as JSON)."""
    import json

    return json.loads(json.dumps(value))


def _mirrorable(backend: Any) -> bool:
    """Whether this Optuna's RDBStorage has what the mirror's light queries use."""
    try:
        from optuna.storages._rdb import models
    except ImportError:
        return False
    return (
        hasattr(backend, "engine")
        and hasattr(backend, "_get_trials")
        and hasattr(models, "NOT_FOUND_MSG")
        and hasattr(models, "TrialHeartbeatModel")
        and all(
            hasattr(models, m)
            for m in ("TrialModel", "StudyModel", "TrialValueModel", "TrialSystemAttributeModel")
        )
        and hasattr(models.TrialIntermediateValueModel, "stored_repr_to_intermediate_value")
        and all(hasattr(models.TrialModel, f"_datetime_{w}_utc") for w in ("start", "complete"))
        and all(
            isinstance(vars(models.TrialModel).get(f"datetime_{w}"), property)
            for w in ("start", "complete")
        )
    )


def _local_time(row: Any) -> Any:
    """``TrialModel.datetime_complete`` of an object with the model's column value."""
    from optuna.storages._rdb import models

    return vars(models.TrialModel)["datetime_complete"].fget(row)


def rdb_backend(storage: Any) -> RDBStorage | None:
    """The RDBStorage under ``storage`` (Optuna wraps it in a ``_CachedStorage``), if any."""
    backend = getattr(storage, "_backend", storage)
    return backend if isinstance(backend, RDBStorage) else None


def trial_states(study: optuna.Study) -> dict[TrialState, int]:
    """How many trials of ``study`` are in each state.

    On an RDB storage one ``GROUP BY`` query (Optuna's ``get_trials`` reads
    every unfinished trial with its parameters and attributes: 6 queries).
    """
    backend = rdb_backend(study._storage)
    if backend is not None and hasattr(backend, "engine") and fast_paths():
        query = _sql().states
        with connect(backend.engine) as conn:
            return {
                TrialState[s.name]: int(n) for s, n in conn.execute(query, {"sid": study._study_id})
            }
    out: dict[TrialState, int] = {}
    for t in study.get_trials(deepcopy=False):
        out[t.state] = out.get(t.state, 0) + 1
    return out
