"""Where a tuning study lives: an Optuna storage, its heartbeat, and the
lock that makes ``n_trials`` exact across workers.

``storage.url``:

- null: ``sqlite:///<base>/<name>/optuna.db``, embedded, for the workers of
  one machine;
- ``journal`` or ``journal:PATH``: Optuna's JournalStorage on a file
  (default ``<base>/<name>/journal.log``), for workers on several machines
  sharing a filesystem (NFS), where SQLite's locking is unsafe;
- any SQLAlchemy URL (``postgresql+psycopg://user:pw@host/db``,
  ``mysql+pymysql://...``): an RDB server that workers anywhere can reach.

Every storage has a heartbeat: a running trial's worker records one every
``heartbeat_interval`` seconds, and a trial silent for ``grace_period`` is
failed by the next worker that looks, then retried
(``RetryHeartbeatStaleTrialCallback``, Optuna's ``RetryFailedTrialCallback``).
RDBStorage has this built in; for the journal, :class:`HeartbeatJournalStorage`
adds it through the same Optuna interface.
"""

from __future__ import annotations

import contextlib
import hashlib
import threading
import time
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import optuna
from optuna.exceptions import ExperimentalWarning
from optuna.storages import JournalStorage, RDBStorage, RetryHeartbeatStaleTrialCallback
from optuna.storages._heartbeat import BaseHeartbeat  # the interface RDBStorage implements
from optuna.storages.journal import JournalFileBackend
from optuna.trial import FrozenTrial, TrialState

from mwt.tuning.space import TuneConfigError

#: system attribute holding a journal trial's last heartbeat (seconds since the epoch)
HEARTBEAT_ATTR = "mwt:heartbeat"


@dataclass(frozen=True)
class StorageTarget:
    """A resolved ``storage.url``."""

    kind: str  # "sqlite" | "journal" | "rdb"
    url: str  # the SQLAlchemy URL, or the journal file's path
    heartbeat_interval: int
    grace_period: int
    max_retry: int

    @property
    def file(self) -> Path | None:
        """The storage's file, for the embedded kinds."""
        if self.kind == "journal":
            return Path(self.url)
        if self.kind == "sqlite":
            return Path(self.url.removeprefix("sqlite:///"))
        return None

    def shown(self) -> str:
        """The URL without a password, for messages and reports."""
        if self.kind == "journal":
            return f"journal:{self.url}"
        from sqlalchemy.engine import make_url

        return make_url(self.url).render_as_string(hide_password=True)

    def dashboard(self) -> str:
        """The command that opens the study in optuna-dashboard (run where mwt runs)."""
        file = self.file
        if file is None:
            return f"optuna-dashboard {self.shown()}"
        with contextlib.suppress(ValueError):  # a file outside the working folder
            file = file.resolve().relative_to(Path.cwd().resolve())
        return (
            f"optuna-dashboard {file}"
            if self.kind == "journal"
            else (f"optuna-dashboard sqlite:///{file}")
        )


def resolve(conf: Any, base: Path, name: str) -> StorageTarget:
    """The storage named by the config's ``storage`` node (checked, not opened)."""
    url = conf.get("url")
    interval = conf.get("heartbeat_interval")
    if isinstance(interval, bool) or not isinstance(interval, int) or interval < 1:
        raise TuneConfigError(
            f"storage.heartbeat_interval = {interval!r}: give a whole number of seconds >= 1"
        )
    grace = conf.get("grace_period")
    grace = 2 * interval + 10 if grace is None else grace
    if isinstance(grace, bool) or not isinstance(grace, int) or grace <= interval:
        raise TuneConfigError(
            f"storage.grace_period = {grace!r}: give whole seconds > "
            f"heartbeat_interval ({interval})"
        )
    retry = conf.get("max_retry")
    if isinstance(retry, bool) or not isinstance(retry, int) or retry < 0:
        raise TuneConfigError(f"storage.max_retry = {retry!r}: give an integer >= 0")
    folder = (base / name).resolve()
    if url is None:
        return StorageTarget("sqlite", f"sqlite:///{folder / 'optuna.db'}", interval, grace, retry)
    url = str(url)
    if url == "journal" or url.startswith("journal:"):
        path = url.partition(":")[2] or str(folder / "journal.log")
        return StorageTarget("journal", str(Path(path).resolve()), interval, grace, retry)
    from sqlalchemy.engine import make_url
    from sqlalchemy.exc import ArgumentError

    try:
        parsed = make_url(url)
    except ArgumentError:
        raise TuneConfigError(
            f"storage.url = {url!r}: not an SQLAlchemy URL; use null (SQLite in the study "
            "folder), journal, journal:PATH, or e.g. postgresql+psycopg://user@host/db"
        ) from None
    if parsed.get_backend_name() == "sqlite":
        db = parsed.database
        if not db or db == ":memory:":
            raise TuneConfigError(
                f"storage.url = {url!r}: an in-memory database cannot be shared by workers"
            )
        return StorageTarget("sqlite", f"sqlite:///{Path(db).resolve()}", interval, grace, retry)
    return StorageTarget("rdb", url, interval, grace, retry)


class HeartbeatJournalStorage(JournalStorage, BaseHeartbeat):
    """JournalStorage with Optuna's heartbeat interface (which RDBStorage has built in).

    The heartbeat is a trial system attribute with the worker's wall-clock
    time, so the machines sharing the journal need synchronised clocks (NTP),
    as they would for any file-based lease.
    """

    def __init__(
        self,
        backend: Any,
        *,
        heartbeat_interval: int,
        grace_period: int,
        heartbeat_stale_trial_callback: Callable[[optuna.Study, FrozenTrial], None] | None,
    ) -> None:
        super().__init__(backend)
        self._heartbeat_interval = heartbeat_interval
        self._grace_period = grace_period
        self._stale_callback = heartbeat_stale_trial_callback

    def record_heartbeat(self, trial_id: int) -> None:
        self.set_trial_system_attr(trial_id, HEARTBEAT_ATTR, time.time())

    def _get_stale_trial_ids(self, study_id: int) -> list[int]:
        now = time.time()
        stale = []
        for t in self.get_all_trials(study_id, deepcopy=False, states=(TrialState.RUNNING,)):
            last = t.system_attrs.get(HEARTBEAT_ATTR)
            if last is None and t.datetime_start is not None:
                last = t.datetime_start.timestamp()
            if last is not None and now - float(last) > self._grace_period:
                stale.append(t._trial_id)
        return stale

    def get_heartbeat_interval(self) -> int | None:
        return self._heartbeat_interval

    def get_heartbeat_stale_trial_callback(
        self,
    ) -> Callable[[optuna.Study, FrozenTrial], None] | None:
        return self._stale_callback


def open_storage(target: StorageTarget) -> optuna.storages.BaseStorage:
    """The Optuna storage of ``target`` (tables or journal file created if missing)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ExperimentalWarning)
        retry = RetryHeartbeatStaleTrialCallback(max_retry=target.max_retry)
        if target.kind == "journal":
            path = Path(target.url)
            path.parent.mkdir(parents=True, exist_ok=True)
            return HeartbeatJournalStorage(
                JournalFileBackend(str(path)),
                heartbeat_interval=target.heartbeat_interval,
                grace_period=target.grace_period,
                heartbeat_stale_trial_callback=retry,
            )
        engine_kwargs: dict[str, Any] = {}
        if target.kind == "sqlite":
            assert target.file is not None
            target.file.parent.mkdir(parents=True, exist_ok=True)
            engine_kwargs = {"creator": _sqlite_connector(target.file)}
        else:
            engine_kwargs = {"pool_pre_ping": True}
        try:
            return RDBStorage(
                target.url,
                engine_kwargs=engine_kwargs,
                heartbeat_interval=target.heartbeat_interval,
                grace_period=target.grace_period,
                heartbeat_stale_trial_callback=retry,
            )
        except ModuleNotFoundError as e:
            raise TuneConfigError(
                f"storage.url {target.shown()}: the database driver {e.name!r} is not installed "
                f"(pip install {'psycopg[binary]' if 'psycopg' in str(e.name) else e.name})"
            ) from None


def _sqlite_connector(path: Path) -> Callable[[], Any]:
    """Connections to the study's SQLite file in WAL mode with synchronous=NORMAL.

    Optuna commits after every call (a parameter, a reported value): with
    SQLite's default rollback journal each commit is an fsync, tens of
    milliseconds on a busy disk, which made the storage most of a short
    trial's time. In WAL mode a commit is an append, fsynced at checkpoints;
    a power cut can lose the last commits but never corrupts the file. Workers
    wait up to two minutes for each other's write transactions.
    """
    import sqlite3

    def connect() -> sqlite3.Connection:
        con = sqlite3.connect(str(path), timeout=120, check_same_thread=False)
        con.execute("PRAGMA journal_mode=WAL")
        con.execute("PRAGMA synchronous=NORMAL")
        return con

    return connect


@contextlib.contextmanager
def heartbeat(storage: Any, trial_id: int) -> Iterator[None]:
    """Record the trial's heartbeat every interval while the block runs (a thread)."""
    interval = storage.get_heartbeat_interval()
    stop = threading.Event()

    def beat() -> None:
        while True:
            with contextlib.suppress(Exception):  # a missed beat is retried next interval
                storage.record_heartbeat(trial_id)
            if stop.wait(interval):
                return

    thread = threading.Thread(target=beat, name=f"heartbeat-{trial_id}", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


def fail_stale_trials(study: optuna.Study) -> None:
    """Optuna's ``fail_stale_trials`` (fails silent trials, runs the retry callback)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ExperimentalWarning)
        optuna.storages.fail_stale_trials(study)


# -- the trial lock: makes "count the trials, then ask for one" atomic ---------------


@contextlib.contextmanager
def _file_lock(path: Path) -> Iterator[None]:
    from filelock import FileLock

    path.parent.mkdir(parents=True, exist_ok=True)
    with FileLock(str(path)):  # flock: released by the kernel if the holder dies
        yield


def _lock_key(name: str) -> int:
    return int.from_bytes(hashlib.sha256(f"mwt-tune:{name}".encode()).digest()[:8], "big") >> 1


@contextlib.contextmanager
def _rdb_lock(url: str, name: str) -> Iterator[None]:
    import sqlalchemy

    engine = sqlalchemy.create_engine(url, poolclass=sqlalchemy.pool.NullPool)
    backend = engine.url.get_backend_name()
    try:
        with engine.connect() as conn:
            if backend == "postgresql":
                conn.execute(sqlalchemy.text("SELECT pg_advisory_lock(:k)"), {"k": _lock_key(name)})
                try:
                    yield
                finally:
                    conn.execute(
                        sqlalchemy.text("SELECT pg_advisory_unlock(:k)"), {"k": _lock_key(name)}
                    )
            else:  # mysql / mariadb
                conn.execute(sqlalchemy.text("SELECT GET_LOCK(:n, 600)"), {"n": f"mwt-{name}"[:64]})
                try:
                    yield
                finally:
                    conn.execute(
                        sqlalchemy.text("SELECT RELEASE_LOCK(:n)"), {"n": f"mwt-{name}"[:64]}
                    )
    finally:
        engine.dispose()


class TrialLock:
    """Held while a worker counts the study's trials and asks for a new one.

    File storages lock a file beside the storage (``flock``, released when a
    holder dies); PostgreSQL and MySQL take a server-side advisory lock, so
    workers on any machine agree; other servers fall back to a file lock in
    the study folder (workers on other machines then need that folder shared).
    """

    def __init__(self, target: StorageTarget, study_folder: Path, name: str) -> None:
        self.target = target
        self.name = name
        if target.file is not None:
            self.kind, self.path = "file", target.file.with_name(target.file.name + ".trials.lock")
        elif target.url.split("+")[0].split(":")[0] in ("postgresql", "mysql", "mariadb"):
            self.kind, self.path = "rdb", None
        else:
            self.kind, self.path = "file", study_folder / ".trials.lock"

    @contextlib.contextmanager
    def held(self) -> Iterator[None]:
        if self.kind == "file":
            assert self.path is not None
            with _file_lock(self.path):
                yield
        else:
            with _rdb_lock(self.target.url, self.name):
                yield
