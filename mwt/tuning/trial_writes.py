"""A trial's parameters and attributes written in one round trip.

``Trial.suggest_*`` and ``Trial.set_user_attr`` write each row in a round
trip of its own (on the journal an appended line with an fsync, milliseconds
of wall time on a busy disk). :func:`one_transaction` and
:func:`set_user_attrs` write the same rows (or journal lines), with the same
checks, in one transaction or one append; on any other storage, or an Optuna
release they were not tested with (:func:`mwt.tuning.worker_cache.fast_paths`),
they are Optuna's public calls one by one.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Callable, Iterator
from typing import Any

import optuna
from optuna.storages import JournalStorage, RDBStorage
from optuna.storages._cached_storage import _CachedStorage
from optuna.trial import TrialState

from mwt.tuning.sqlite_driver import begin
from mwt.tuning.worker_cache import WorkerCachedStorage, fast_paths, rdb_backend

#: (trial id, [(parameter, internal value, distribution)], user attributes,
#: system attributes) -> None
Writer = Callable[[int, list[tuple[str, float, Any]], dict[str, Any], dict[str, Any]], None]


def _writer(storage: Any) -> Writer | None:
    """The one-round-trip writer of a trial's rows on ``storage``, or None."""
    if not fast_paths():
        return None
    if isinstance(storage, JournalStorage):
        if all(hasattr(storage, a) for a in ("_thread_lock", "_backend", "_sync_with_backend")):
            return functools.partial(_journal_write, storage)
        return None
    backend = rdb_backend(storage)
    if (
        isinstance(storage, _CachedStorage)
        and backend is not None
        and _rows_writable(backend)
        and all(
            hasattr(storage, a) for a in ("_lock", "_studies", "_trial_id_to_study_id_and_number")
        )
    ):
        return functools.partial(_cached_rdb_write, storage, backend)
    return None


def set_user_attrs(trial: optuna.Trial, attrs: dict[str, Any]) -> None:
    """``trial.set_user_attr(k, v)`` for each item, in one round trip."""
    write = _writer(trial.storage)
    if write is None:
        for k, v in attrs.items():
            trial.set_user_attr(k, v)
        return
    write(trial._trial_id, [], attrs, {})
    trial._cached_frozen_trial.user_attrs.update(attrs)  # what Trial.set_user_attr keeps


class _ParamBuffer:
    """Stands in for a trial's storage while its parameters are suggested: keeps
    the parameter writes, passes every other call (reads too) to the storage."""

    def __init__(self, storage: Any) -> None:
        self._storage = storage
        self.params: list[tuple[str, float, Any]] = []

    def set_trial_param(self, trial_id: int, name: str, value: float, distribution: Any) -> None:
        self.params.append((name, value, distribution))

    def __getattr__(self, name: str) -> Any:
        return getattr(self._storage, name)


@contextlib.contextmanager
def one_transaction(trial: optuna.Trial, attrs: dict[str, Any]) -> Iterator[None]:
    """Write the parameters that ``trial.suggest_*`` calls in the block make, and
    the user attributes ``attrs``, in one round trip at the end of the block.

    ``Trial.suggest_*`` writes each parameter in a round trip of its own;
    here the same rows (or journal lines) are written together, with the
    checks Optuna makes (the trial is updatable, a parameter's distribution
    is compatible with the study's). The samplers still read every stored
    trial during the block: the trial being suggested has no parameter that
    they could read before its first suggestion either way, and each
    parameter is suggested once. If the block raises, nothing of it is
    written but ``attrs``.

    On the worker's cache the system attributes that the sampler writes to
    the trial during the block (the TPE's constant liar: its relative
    parameters, at the first suggestion) are written with the rows too
    (:meth:`WorkerCachedStorage.holding_system_attrs`); if the block raises,
    they are written before ``attrs``.
    """
    storage = trial.storage
    write = _writer(storage)
    if write is None:
        yield
        for k, v in attrs.items():
            trial.set_user_attr(k, v)
        return
    buffer = _ParamBuffer(storage)
    holding = (
        storage.holding_system_attrs(trial._trial_id)
        if isinstance(storage, WorkerCachedStorage)
        else contextlib.nullcontext({})
    )
    trial.storage = buffer  # type: ignore[assignment]  # what Trial._suggest writes through
    try:
        with holding as system:
            yield
    except BaseException:
        trial.storage = storage
        for k, v in system.items():  # as the sampler would have written them
            storage.set_trial_system_attr(trial._trial_id, k, v)
        for k, v in attrs.items():
            trial.set_user_attr(k, v)
        raise
    trial.storage = storage
    write(trial._trial_id, buffer.params, attrs, system)
    trial._cached_frozen_trial.user_attrs.update(attrs)


def _journal_write(
    storage: JournalStorage,
    trial_id: int,
    params: list[tuple[str, float, Any]],
    attrs: dict[str, Any],
    system: dict[str, Any],
) -> None:
    """The journal lines of ``set_trial_param``, ``set_trial_user_attr`` and
    ``set_trial_system_attr``, in one append (one lock, one fsync); replaying
    them makes Optuna's checks."""
    from optuna.distributions import distribution_to_json
    from optuna.storages.journal._storage import JournalOperation

    worker = storage._replay_result.worker_id
    logs: list[dict[str, Any]] = [
        {
            "op_code": JournalOperation.SET_TRIAL_PARAM,
            "worker_id": worker,
            "trial_id": trial_id,
            "param_name": name,
            "param_value_internal": value,
            "distribution": distribution_to_json(dist),
        }
        for name, value, dist in params
    ]
    for op, field, values in (
        (JournalOperation.SET_TRIAL_USER_ATTR, "user_attr", attrs),
        (JournalOperation.SET_TRIAL_SYSTEM_ATTR, "system_attr", system),
    ):
        logs += [
            {"op_code": op, "worker_id": worker, "trial_id": trial_id, field: {k: v}}
            for k, v in values.items()
        ]
    if not logs:
        return
    with storage._thread_lock:
        storage._backend.append_logs(logs)
        storage._sync_with_backend()


def _cached_rdb_write(
    storage: Any,
    backend: RDBStorage,
    trial_id: int,
    params: list[tuple[str, float, Any]],
    attrs: dict[str, Any],
    system: dict[str, Any],
) -> None:
    """:func:`_write_rows` with the distributions ``_CachedStorage`` has checked."""
    with storage._lock:
        study_id, _ = storage._trial_id_to_study_id_and_number[trial_id]
        known = storage._studies[study_id].param_distribution
        fresh = None  # the user and system attribute keys the trial is known not to have
        if isinstance(storage, WorkerCachedStorage) and trial_id in storage._own:
            mirror = storage._cached(trial_id)
            fresh = (set(attrs) - set(mirror.user_attrs), set(system) - set(mirror.system_attrs))
        try:
            _write_rows(backend, trial_id, params, attrs, known, fresh, system)
        except BaseException:
            if isinstance(storage, WorkerCachedStorage):
                storage._own.discard(trial_id)  # the database decides
            raise
        for name, _, dist in params:
            known.setdefault(name, dist)
        if isinstance(storage, WorkerCachedStorage):
            storage._mirror_rows(trial_id, params, attrs, system)


def _rows_writable(backend: RDBStorage) -> bool:
    """Whether this Optuna's RDBStorage has what :func:`_write_rows` uses."""
    try:
        from optuna.storages._rdb import models
    except ImportError:
        return False
    tables = (
        "TrialModel",
        "TrialParamModel",
        "TrialUserAttributeModel",
        "TrialSystemAttributeModel",
    )
    return (
        hasattr(backend, "engine")
        and hasattr(backend, "check_trial_is_updatable")
        and all(hasattr(models, m) for m in tables)
    )


def _write_rows(
    backend: RDBStorage,
    trial_id: int,
    params: list[tuple[str, float, Any]],
    attrs: dict[str, Any],
    known: dict[str, Any],
    fresh: tuple[set[str], set[str]] | None = None,
    system: dict[str, Any] | None = None,
) -> None:
    """Insert a trial's parameter rows and upsert its user (and ``system``) attribute
    rows in one transaction: the rows and checks of ``RDBStorage.set_trial_param``,
    ``set_trial_user_attr`` and ``set_trial_system_attr`` (the trial exists and
    is updatable; a parameter's distribution is compatible with the study's
    earlier one, ``known`` holding those already checked; ``fresh``, the user
    and system attribute keys the trial has no row of: the mirror of a
    worker's own trial knows), in 2-5 statements instead of 4-6 per row."""
    import json

    import sqlalchemy
    from optuna import distributions
    from optuna.storages._rdb import models

    trials, rows = models.TrialModel, models.TrialParamModel
    sql = _rows_sql()
    with begin(backend.engine) as conn:
        found = conn.execute(sql.trial, {"tid": trial_id}).one_or_none()
        if found is None:
            raise KeyError(f"No trial with trial_id {trial_id} exists.")
        backend.check_trial_is_updatable(trial_id, TrialState[found.state.name])
        new = []
        for name, value, dist in params:
            previous = known.get(name)
            if previous is None:
                stored = conn.execute(
                    sqlalchemy.select(rows.distribution_json)
                    .join(trials, rows.trial_id == trials.trial_id)
                    .where(trials.study_id == found.study_id, rows.param_name == name)
                    .limit(1)
                ).scalar()
                if stored is not None:
                    previous = distributions.json_to_distribution(stored)
            if previous is not None:
                distributions.check_distribution_compatibility(previous, dist)
            new.append(
                {
                    "trial_id": trial_id,
                    "param_name": name,
                    "param_value": value,
                    "distribution_json": distributions.distribution_to_json(dist),
                }
            )
        if new:
            conn.execute(sql.insert_params, new)
        for which, rows_of, delete, insert in (
            (0, attrs, sql.delete_attrs, sql.insert_attrs),
            (1, system or {}, sql.delete_system_attrs, sql.insert_system_attrs),
        ):
            if not rows_of:
                continue
            replaced = [k for k in rows_of if fresh is None or k not in fresh[which]]
            if replaced:
                conn.execute(delete, {"tid": trial_id, "keys": replaced})
            conn.execute(
                insert,
                [
                    {"trial_id": trial_id, "key": k, "value_json": json.dumps(v)}
                    for k, v in rows_of.items()
                ],
            )


@functools.cache
def _rows_sql() -> Any:
    """The Core statements of :func:`_write_rows`, built once."""
    import types

    import sqlalchemy as sa
    from optuna.storages._rdb import models as m

    t, user, system, p = (
        m.TrialModel,
        m.TrialUserAttributeModel,
        m.TrialSystemAttributeModel,
        sa.bindparam,
    )
    return types.SimpleNamespace(
        trial=sa.select(t.state, t.study_id).where(t.trial_id == p("tid")),
        insert_params=sa.insert(m.TrialParamModel),
        delete_attrs=sa.delete(user).where(
            user.trial_id == p("tid"), user.key.in_(p("keys", expanding=True))
        ),
        insert_attrs=sa.insert(user),
        delete_system_attrs=sa.delete(system).where(
            system.trial_id == p("tid"), system.key.in_(p("keys", expanding=True))
        ),
        insert_system_attrs=sa.insert(system),
    )
