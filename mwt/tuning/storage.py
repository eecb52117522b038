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
import errno
import hashlib
import os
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

    def heartbeat_recorded(self, trial_id: int) -> bool:
        """A running trial's start counts as its first beat (the stale check below), so
        the worker's first beat is due an interval after it (one append less)."""
        return True

    def _get_stale_trial_ids(self, study_id: int) -> list[int]:
        now = time.time()
        stale = []
        for t in self.get_all_trials(study_id, deepcopy=False, states=(TrialState.RUNNING,)):
            # the later of its last beat and its start: a retried trial starts with the
            # failed one's system attributes, its old beat among them
            beats = [] if t.datetime_start is None else [t.datetime_start.timestamp()]
            if t.system_attrs.get(HEARTBEAT_ATTR) is not None:
                beats.append(float(t.system_attrs[HEARTBEAT_ATTR]))
            if beats and now - max(beats) > self._grace_period:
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


class Heartbeat:
    """Records the heartbeat of the trial a worker runs, every interval, from one
    thread that lives as long as the worker (started with its first trial).

    A thread per trial cost its start and join every trial (0.2-2.5 ms of wall
    time: the new thread takes the GIL for its first beat as the trial starts).
    The thread records a beat holding the lock that :meth:`beating` takes to
    change the trial, so no beat of a trial is written once its block has
    ended (a beat in flight is waited for, as joining the thread waited for it).
    """

    def __init__(self, storage: Any) -> None:
        self._storage = storage
        self._interval = float(storage.get_heartbeat_interval())
        self._changed = threading.Condition()
        self._trial: int | None = None
        self._due = 0.0  # time.monotonic() of the trial's next beat
        self._closed = False
        self._thread: threading.Thread | None = None

    @contextlib.contextmanager
    def beating(self, trial_id: int, first_recorded: bool = False) -> Iterator[None]:
        """Record ``trial_id``'s heartbeat every interval while the block runs: the first
        at once, or an interval from now if the storage recorded it when the trial
        started (``first_recorded``)."""
        with self._changed:
            if self._closed:
                raise RuntimeError("the heartbeat is closed")
            self._trial = trial_id
            self._due = time.monotonic() + (self._interval if first_recorded else 0.0)
            if self._thread is None:
                self._thread = threading.Thread(target=self._beat, name="heartbeat", daemon=True)
                self._thread.start()
            self._changed.notify()
        try:
            yield
        finally:
            with self._changed:  # waits for a beat in flight
                self._trial = None

    def close(self) -> None:
        """Stop the thread (after a beat in flight)."""
        with self._changed:
            self._closed = True
            self._trial = None
            self._changed.notify()
        if self._thread is not None:
            self._thread.join()

    def _beat(self) -> None:
        with self._changed:
            while not self._closed:
                if self._trial is None:
                    self._changed.wait()
                    continue
                wait = self._due - time.monotonic()
                if wait > 0:
                    self._changed.wait(wait)
                    continue
                with contextlib.suppress(Exception):  # a missed beat is retried next interval
                    self._storage.record_heartbeat(self._trial)
                self._due = time.monotonic() + self._interval


def fail_stale_trials(study: optuna.Study) -> None:
    """Optuna's ``fail_stale_trials`` (fails silent trials, runs the retry callback)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ExperimentalWarning)
        optuna.storages.fail_stale_trials(study)


# -- the trial lock: makes "count the trials, then ask for one" atomic ---------------


@contextlib.contextmanager
def _file_lock(path: Path) -> Iterator[None]:
    """An exclusive lock on the file ``path`` (created if missing), released by the
    kernel if the holder dies: ``flock``, else what ``filelock`` does there."""
    fd = _flocked(path)
    if fd is None:
        from filelock import FileLock

        with FileLock(str(path)):
            yield
        return
    try:
        yield
    finally:
        os.close(fd)  # releases the lock


def _flocked(path: Path) -> int | None:
    """A descriptor of ``path`` holding an exclusive ``flock`` (waits for it), or None
    where there is no ``flock`` (not a POSIX platform, or a filesystem without it:
    every worker on it is then in the same case).

    ``flock`` itself costs about 10 us, where ``filelock.FileLock`` takes 300-500 us
    per acquisition (its registry and fork bookkeeping) and polls a held lock
    every 50 ms. It locks an open file, so it excludes threads of one process too.
    """
    try:
        import fcntl
    except ImportError:
        path.parent.mkdir(parents=True, exist_ok=True)
        return None
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except FileNotFoundError:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)  # an interrupted wait is retried (PEP 475)
    except OSError as e:
        os.close(fd)
        if e.errno == errno.ENOSYS:
            return None
        raise
    except BaseException:  # Ctrl-C while waiting
        os.close(fd)
        raise
    return fd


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
