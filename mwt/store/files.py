"""The embedded results store: one JSON file per run under ``experiments/<name>/runs/``.

Layout::

    experiments/<name>/
        runs/<key[:2]>/<key>.json          a finished run (status "ok")
        runs/<key[:2]>/<key>.failed.json   a failed run (solver error, invalid result)
        runs/.claims                       its bytes are locked while processes execute runs
        runs/<key[:2]>/<key>.lock          ... or, without byte-range locks, these (flock)
        runs/segments/<host>.<pid>.<random>.jsonl   a writer's records, a line each
                                           (``RunStore(root, segments=True)``: mwt.store.segments)
        quarantine/<key>[.failed].json     corrupt records moved aside (the runs are redone)
        configs/<hash>.yaml                the resolved config of every job of the study
        study.yaml                         the last job's config (older studies have only this)
        hydra/...                          Hydra's logs and resolved configs

Why files and not a database: each record is written to a temporary file in
the same directory and renamed over its final name, which POSIX makes atomic,
so a reader sees either no record or a whole one, even when the writer is
SIGKILLed. Writers never touch the same file (one key, one file), so the
processes of a joblib pool and the jobs of a SLURM array on a shared
filesystem need no server and no shared lock; resuming is ``os.path.exists``.
SQLite would need file locking that is unsafe on NFS. See ``docs/runner.md``.

A writer that stores a record every few milliseconds (the tuning worker)
appends them to a segment file of its own instead (:mod:`mwt.store.segments`);
every reader here reads both layouts. When one key has several records,
an ok one beats a failed one, and among those of one status the later run
wins (it ended later: ``start_time`` + ``wall_seconds``; in one segment, the
later line), a segment line winning a tie with a file.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import functools
import hashlib
import json
import os
import re
import socket
import struct
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from mwt.store.codec import (  # (re-exported: the record's JSON was defined here)
    _json_default,  # noqa: F401
    _plain,  # noqa: F401
    decode_array,  # noqa: F401
    dumps,  # noqa: F401
    dumps_bytes,
    encode_array,  # noqa: F401
    loads,
)
from mwt.store.records import SchemaError, migrate
from mwt.store.segments import (
    SEGMENTS,
    BadLine,
    Line,
    SegmentIndex,
    SegmentWriter,
    alive,
    fsync_dir,
    quarantine_line,
    run_end,
    trim_dead_tails,
)

#: Environment variable overriding the base folder of all experiments.
BASE_ENV = "MWT_EXPERIMENTS"

OK_SUFFIX = ".json"
FAILED_SUFFIX = ".failed.json"
LOCK_SUFFIX = ".lock"
#: in ``runs/``: the file whose bytes :meth:`RunStore.claim` locks (it stays empty)
CLAIMS = ".claims"

#: Linux's open-file-description lock command (None elsewhere: claims use lock files)
F_OFD_SETLK: int | None = getattr(fcntl, "F_OFD_SETLK", None)
if struct.calcsize("@q") != 8 or struct.calcsize("@hhqqi") > 32:
    F_OFD_SETLK = None  # a ``struct flock`` layout this module does not pack
#: errors of a filesystem that refuses byte-range locks (claims then use lock files)
NO_RANGE_LOCKS = (errno.EINVAL, errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS, errno.EOVERFLOW)
TMP_SUFFIX = ".tmp"


_VERSION_RE = re.compile(rb'"solver_version":(?:null|"([^"]*)")')


class StoreError(RuntimeError):
    """A store that cannot be read: a corrupt record, or a missing experiment."""


class CorruptRecord(StoreError):
    """A record file that does not parse, or whose key is not its file's."""

    def __init__(self, path: Path, reason: str) -> None:
        super().__init__(f"{path}: corrupt record ({reason})")
        self.path = path
        self.reason = reason


class DiskFullError(StoreError):
    """The filesystem of the store is full (or the user's quota is used up)."""

    def __init__(self, path: Path, err: OSError, note: str = "") -> None:
        what = (err.strerror or str(err)).lower()
        super().__init__(f"{what} while writing {path}" + (f": {note}" if note else ""))
        self.path = path
        self.err = err


#: errno values of a full filesystem or an exhausted quota.
FULL = (errno.ENOSPC, errno.EDQUOT)


class StudyNameError(StoreError, ValueError):
    """A study name that is not a plain folder name."""


def check_study_name(name: object) -> str:
    """``name`` if it is a plain folder name (the study's folder under the base).

    Raises:
        StudyNameError: empty, not a string, a path (``/``), hidden or
            relative (starting with ``.``, so ``.`` and ``..`` too).
    """
    if not isinstance(name, str) or not name.strip():
        problem = "is empty"
    elif "/" in name or "\\" in name or "\0" in name:
        problem = "contains a path separator"
    elif name.startswith("."):
        problem = "starts with '.'"
    else:
        return name
    raise StudyNameError(
        f"name={name!r} {problem}: use a plain folder name such as name=mystudy "
        "(the study's records go to <base>/<name>/)"
    )


def experiments_base(base: str | os.PathLike[str] | None = None) -> Path:
    """The folder holding all experiments: ``base``, ``$MWT_EXPERIMENTS`` or ``./experiments``."""
    if base is not None:
        return Path(base)
    return Path(os.environ.get(BASE_ENV, "experiments"))


#: where a record is: its file, or its line in a segment
Location = Path | Line


class RunStore:
    """The run records of one experiment, in ``<base>/<name>/runs/``.

    With ``segments`` this process writes its records as lines of a segment
    file of its own (``runs/segments/``, :mod:`mwt.store.segments`) instead of
    a file each; every store reads both layouts.
    """

    def __init__(self, root: str | os.PathLike[str], *, segments: bool = False) -> None:
        self.root = Path(root)
        self.runs_dir = self.root / "runs"
        #: ``runs_dir`` as a str: the per-run paths are built as strings (a pathlib
        #: join costs more than the system call it names)
        self._runs = os.fspath(self.runs_dir)
        folder = f"{self._runs}/{SEGMENTS}"
        #: this process's segment, if it writes segments
        self._writer = SegmentWriter(folder) if segments else None
        #: the records of the segments, read incrementally by every query
        self._index = SegmentIndex(folder, os.fspath(self.root / "quarantine"))
        if self._writer is not None:
            self._index.own = self._writer.names  # (the same set: its lines are added by write)
        self._made: set[str] = set()
        #: False once :meth:`claim` found that this filesystem has no flock
        self.locking = True
        #: whether :meth:`claim` uses byte-range locks on ``runs/.claims``
        self._range_locks = F_OFD_SETLK is not None

    def _mkdir(self, d: str | os.PathLike[str]) -> None:
        d = os.fspath(d)
        if d not in self._made:
            os.makedirs(d, exist_ok=True)
            self._made.add(d)

    def make_folders(self) -> None:
        """Create ``runs/`` and all 256 key folders now (once per process), so that
        writing a record never creates its folder: a store that takes many runs
        (a tuning study) pays the 256 ``mkdir`` at its start, not in its runs.
        A segment writer needs only ``runs/segments/``."""
        if self._writer is not None:
            self._mkdir(self._writer.folder)
            return
        for i in range(256):
            self._mkdir(self.runs_dir / f"{i:02x}")

    @classmethod
    def for_experiment(
        cls, name: str, base: str | os.PathLike[str] | None = None, *, segments: bool = False
    ) -> RunStore:
        return cls(experiments_base(base) / check_study_name(name), segments=segments)

    # -- paths ------------------------------------------------------------
    def _dir(self, key: str) -> Path:
        return self.runs_dir / key[:2]

    def path(self, key: str, *, failed: bool = False) -> Path:
        return Path(self._file(key, failed))

    def _file(self, key: str, failed: bool = False) -> str:
        """:meth:`path` as a str."""
        return f"{self._runs}/{key[:2]}/{key}{FAILED_SUFFIX if failed else OK_SUFFIX}"

    # -- queries ----------------------------------------------------------
    def scan(self) -> tuple[set[str], set[str]]:
        """Keys of the finished (ok) and of the failed records (failed: those without
        an ok record), from file names and the segments' index."""
        idx = self._segments()
        ok: set[str] = set(idx.ok)
        failed: set[str] = set(idx.failed)
        if not self.runs_dir.is_dir():
            return ok, failed
        for sub in os.scandir(self.runs_dir):
            if not sub.is_dir() or sub.name == SEGMENTS:
                continue
            for entry in os.scandir(sub.path):
                name = entry.name
                if name.startswith("."):
                    continue
                if name.endswith(FAILED_SUFFIX):
                    failed.add(name[: -len(FAILED_SUFFIX)])
                elif name.endswith(OK_SUFFIX):
                    ok.add(name[: -len(OK_SUFFIX)])
        return ok, failed - ok

    def _segments(self) -> SegmentIndex:
        """The segments' index, with what other writers appended since the last query."""
        self._index.refresh()
        return self._index

    def locate(self, key: str, *, failed: bool = False) -> Location | None:
        """Where the stored ok (or failed) record ``key`` is, the later one if both
        layouts hold one (see the module's docstring); None if there is none."""
        return self._locate(self._segments(), key, failed)

    def _locate(self, idx: SegmentIndex, key: str, failed: bool) -> Location | None:
        line = (idx.failed if failed else idx.ok).get(key)
        file = self._file(key, failed)
        if not os.access(file, os.F_OK):
            return line
        if line is None:
            return Path(file)
        try:  # both (a rerun in the other layout): the later run wins, a tie goes to the line
            end = run_end(json.loads(Path(file).read_bytes()))
        except (OSError, ValueError, AttributeError):
            return line  # a corrupt file never wins (resume quarantines it)
        return Path(file) if end > line.end else line

    def in_segments(self, key: str, *, failed: bool = False) -> bool:
        """Whether a segment holds a sound ok (or failed) record of ``key`` (as of the
        last query: no new read)."""
        return key in (self._index.failed if failed else self._index.ok)

    def lookup(self, key: str) -> dict[str, Any] | None:
        """The stored ok record ``key`` (the later one if there are several), or None."""
        where = self.locate(key)
        return None if where is None else self.read(where)

    def written_since(self, key: str, since: float, *, ok: bool) -> bool:
        """Whether a failed record of ``key`` (and, with ``ok``, an ok one) was stored
        at or after ``since`` (seconds since the epoch): a file by its mtime, a
        segment line by its run's end."""
        idx = self._segments()
        for failed in (True, False) if ok else (True,):
            line = (idx.failed if failed else idx.ok).get(key)
            if line is not None and line.end >= since:
                return True
            try:
                if os.stat(self._file(key, failed)).st_mtime >= since:
                    return True
            except FileNotFoundError:
                pass
        return False

    def solver_version(self, key: str) -> str | None:
        """The ``solver_version`` of the stored ok record ``key`` (None if it has none).

        Reads only the head of the file: the writer puts the field right after
        the key. Falls back to parsing the whole record. A segment's record:
        from the index.
        """
        where = self.locate(key)
        if isinstance(where, Line):
            return where.version
        path = self.path(key)
        try:
            with open(path, "rb") as fh:
                head = fh.read(1024)
        except OSError:
            return None
        m = _VERSION_RE.search(head)
        if m is not None:
            return m.group(1).decode() if m.group(1) else None
        try:
            rec = self.read(path)
        except StoreError:
            return None
        return rec.get("solver_version")

    def has(self, key: str) -> bool:
        """Whether an ok record of ``key`` is stored (in either layout)."""
        # os.access, not os.path.exists: a missing record (the common case under a
        # claim) is a False, not a FileNotFoundError raised and caught
        return key in self._segments().ok or os.access(self._file(key), os.F_OK)

    def read(self, path: Location) -> dict[str, Any]:
        """The record in ``path`` (a file, or a segment's line), migrated to the
        current schema.

        Raises:
            CorruptRecord: empty, unreadable, not JSON, not an object, or its
                ``key`` is not the file's.
            StoreError: a schema this mwt cannot read (newer, or no migration).
        """
        if isinstance(path, Line):
            return self._read_line(path)
        try:
            raw = path.read_bytes()
        except OSError as e:
            raise CorruptRecord(path, f"unreadable: {e.strerror or e}") from None
        if not raw.strip():
            raise CorruptRecord(path, "empty file")
        try:
            rec = loads(raw.decode("utf-8"))
        except ValueError as e:  # JSON, UTF-8 or array decoding
            raise CorruptRecord(path, str(e)) from None
        _check_identity(path, rec)
        try:
            return migrate(rec, where=str(path))
        except SchemaError as e:
            raise StoreError(str(e)) from None

    def _read_line(self, line: Line) -> dict[str, Any]:
        where = Path(str(line))
        try:
            raw = self._index.read(line)
            if len(raw) != line.length:
                raise CorruptRecord(where, "the segment was cut short")
            rec = loads(raw.decode("utf-8"))
        except OSError as e:
            raise CorruptRecord(where, f"unreadable: {e.strerror or e}") from None
        except ValueError as e:
            raise CorruptRecord(where, str(e)) from None
        try:
            return migrate(rec, where=str(where))
        except SchemaError as e:
            raise StoreError(str(e)) from None

    def corrupt(self, key: str, *, failed: bool = False) -> str | None:
        """Why the stored record file ``key`` cannot be trusted, or None if it is sound
        (or gone). (A segment's line is checked when it is read: a corrupt one is
        skipped, see :meth:`corrupt_lines`.)

        Parses the whole file (a truncated record can have an intact head), but
        not its arrays: what resume needs is to know the run finished and is
        this key's. About 0.3 ms for an ACO-sized record (benches/bench_store.py).
        """
        path = self.path(key, failed=failed)
        try:
            text = path.read_bytes()
        except FileNotFoundError:
            return None
        except OSError as e:
            return f"unreadable: {e.strerror or e}"
        if not text.strip():
            return "empty file"
        try:
            rec = json.loads(text)
            _check_identity(path, rec)
        except CorruptRecord as e:
            return e.reason
        except ValueError as e:
            return str(e)
        return None

    def quarantine(self, key: str, reason: str, *, failed: bool = False) -> Path | None:
        """Move the record ``key`` to ``<study>/quarantine/`` and warn, naming it.

        Returns the new path, or None if the file was gone (another process
        of the launch moved it first). The run is then missing from the store,
        so a resume executes it again.
        """
        src = self.path(key, failed=failed)
        qdir = self.root / "quarantine"
        qdir.mkdir(parents=True, exist_ok=True)
        dst = qdir / src.name
        i = 1
        while dst.exists():  # keep every quarantined version
            dst = qdir / f"{src.name}.{i}"
            i += 1
        try:
            os.replace(src, dst)
        except FileNotFoundError:
            return None
        warnings.warn(
            f"{src}: corrupt record ({reason}); moved to {dst}, the run will be redone",
            RuntimeWarning,
            stacklevel=2,
        )
        return dst

    def corrupt_lines(self) -> list[BadLine]:
        """The segments' complete lines that are not records (each was warned about
        when read) and are not yet in ``quarantine/``."""
        return list(self._segments().bad)

    def quarantine_line(self, bad: BadLine) -> str | None:
        """Copy the corrupt segment line ``bad`` to ``quarantine/<segment>@<offset>``
        and warn; the line stays in its writer's segment, skipped by every reader
        (the copy silences their warnings). Returns the copy's path, or None if
        it was copied before."""
        with contextlib.suppress(ValueError):  # (not listed: quarantined before)
            self._index.bad.remove(bad)
        try:
            raw = self._index.read(bad)
        except OSError:
            return None
        dst = quarantine_line(os.fspath(self.root / "quarantine"), bad, raw)
        if dst is not None:
            warnings.warn(
                f"{bad}: corrupt record line ({bad.reason}); copied to {dst}, skipped, "
                "the run will be redone",
                RuntimeWarning,
                stacklevel=2,
            )
        return dst

    def record_paths(self) -> list[Location]:
        """Where every record is (ok, and failed ones of keys without an ok record),
        the later one of a key's records in either layout; files first, sorted."""
        ok, failed = self.scan()
        idx = self._index
        found = [self._locate(idx, k, False) for k in ok]
        found += [self._locate(idx, k, True) for k in failed]
        return sorted(
            (w for w in found if w is not None), key=lambda w: (isinstance(w, Line), str(w))
        )

    def records(self, *, skip_corrupt: bool = False) -> Iterator[dict[str, Any]]:
        """Every record; with ``skip_corrupt`` a corrupt one is warned about (naming
        it) and skipped instead of raising :class:`CorruptRecord`."""
        for p in self.record_paths():
            try:
                yield self.read(p)
            except CorruptRecord as e:
                if not skip_corrupt:
                    raise
                warnings.warn(
                    f"{e}; skipped (a rerun of the study moves it to quarantine/ and redoes "
                    "the run)",
                    RuntimeWarning,
                    stacklevel=2,
                )

    # -- writes -----------------------------------------------------------
    def write(self, record: dict[str, Any], *, fsync: bool = False) -> Path:
        """Write ``record`` atomically (temp file in the same folder, then rename).

        A successful record replaces a failed one of the same key. A segment
        writer appends the record's line to its segment instead (and returns the
        segment's path).
        """
        key = record["key"]
        failed = record["status"] != "ok"
        if self._writer is not None:
            return self._append(record, failed, fsync)
        folder = f"{self._runs}/{key[:2]}"
        final = f"{folder}/{key}{FAILED_SUFFIX if failed else OK_SUFFIX}"
        data = dumps_bytes(record)
        tmp = f"{folder}/.{key}.{_host()}.{os.getpid()}{TMP_SUFFIX}"
        try:
            self._mkdir(folder)
            # os-level calls: a run's record is a few KB, and Python's file object
            # costs more system calls (fstat, ioctl, lseek) than the write itself
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_CLOEXEC, 0o666)
            try:
                view = memoryview(data)
                while view:
                    view = view[os.write(fd, view) :]
                if fsync:
                    os.fsync(fd)
            finally:
                os.close(fd)
            os.replace(tmp, final)
            if fsync:  # the rename itself: the folder's entry
                fsync_dir(folder)
        except BaseException as e:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            if isinstance(e, OSError) and e.errno in FULL:
                raise DiskFullError(Path(final), e) from None
            raise
        if not failed:
            stale = f"{folder}/{key}{FAILED_SUFFIX}"
            # looked for first: an unlink of a missing file raises (and the common
            # case is no failed record); one that goes meanwhile is fine too
            if os.access(stale, os.F_OK):
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(stale)
        return Path(final)

    def _append(self, record: dict[str, Any], failed: bool, fsync: bool) -> Path:
        assert self._writer is not None
        data = dumps_bytes(record)  # compact JSON: no newline inside (strings escape theirs)
        try:
            segment, offset = self._writer.append(data + b"\n", fsync=fsync)
        except OSError as e:
            if e.errno in FULL:
                raise DiskFullError(Path(self._writer.path or self._writer.folder), e) from None
            raise
        line = Line(segment, offset, len(data), run_end(record), record.get("solver_version"))
        self._index.add(record["key"], not failed, line)
        assert self._writer.file is not None
        return self._writer.file

    @contextlib.contextmanager
    def claim(self, key: str) -> Iterator[bool]:
        """Hold the run's lock while executing it; yields False if another process has it.

        The lock is a byte-range lock on ``runs/.claims``, one byte per key
        (an open-file-description lock, Linux's ``F_OFD_SETLK``): no file is
        created or removed per run. Where those locks are missing (not Linux,
        or a filesystem that refuses them) it is an ``flock`` on
        ``<key>.lock``. Either way the kernel releases the lock when its holder
        dies, even by SIGKILL, so a crashed run never blocks a rerun, and two
        claims of one key exclude each other even within one process. The
        caller must re-check :meth:`has` after a True claim: another process
        may have finished the run just before.
        """
        if self._range_locks:
            fd = self._claims_fd()
            try:
                held = _range_lock(fd, key)
            except OSError as e:
                os.close(fd)
                if e.errno not in NO_RANGE_LOCKS:
                    raise
                self._range_locks = False  # this filesystem: the lock files below
            else:
                try:
                    yield held
                finally:
                    os.close(fd)  # releases the lock (the only descriptor of its file description)
                return
        with self._claim_file(key) as held:
            yield held

    def _claims_fd(self) -> int:
        path = f"{self._runs}/{CLAIMS}"
        try:
            return os.open(path, os.O_RDWR | os.O_CLOEXEC)
        except FileNotFoundError:
            self._mkdir(self.runs_dir)
            return os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)

    @contextlib.contextmanager
    def _claim_file(self, key: str) -> Iterator[bool]:
        """The claim as an ``flock`` on ``<key>.lock``, created and removed per run."""
        lock = self._dir(key) / (key + LOCK_SUFFIX)
        self._mkdir(lock.parent)
        fd = os.open(lock, os.O_CREAT | os.O_RDWR, 0o644)
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as e:
                if e.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                    yield False
                    return
                if e.errno not in (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS):
                    raise
                # A filesystem without flock (some NFS/Lustre mounts): shards never
                # overlap, so only concurrent unsharded studies can duplicate work,
                # and even then each key is still one atomically written file.
                self.locking = False
                _warn_no_flock(self.runs_dir, e)
            try:
                yield True
            finally:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(lock)
                fcntl.flock(fd, fcntl.LOCK_UN)
        finally:
            os.close(fd)

    def remove_stale_temp(self) -> int:
        """Delete this host's temp files left by dead processes (a SIGKILLed writer),
        and move the torn last lines of dead writers' segments to ``quarantine/``
        (:func:`mwt.store.segments.trim_dead_tails`). Returns how many."""
        if not self.runs_dir.is_dir():
            return 0
        host = socket.gethostname()
        removed = trim_dead_tails(self._index.folder, self._index.quarantine_dir)
        for sub in os.scandir(self.runs_dir):
            if not sub.is_dir() or sub.name == SEGMENTS:
                continue
            for entry in os.scandir(sub.path):
                parts = entry.name.split(".")
                # .<key>.<host...>.<pid>.tmp
                if not (entry.name.startswith(".") and entry.name.endswith(TMP_SUFFIX)):
                    continue
                try:
                    pid = int(parts[-2])
                except (ValueError, IndexError):
                    continue
                if ".".join(parts[2:-2]) != host or alive(pid):
                    continue
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(entry.path)
                    removed += 1
        return removed


@functools.cache
def _host() -> str:
    """The host name in temp file names (once per process: a system call per run else)."""
    return socket.gethostname()


#: struct flock {short l_type, l_whence; off_t l_start, l_len; pid_t l_pid}, padded to 32 bytes
_FLOCK = struct.Struct("@hhqqi" + "x" * (32 - struct.calcsize("@hhqqi")))


def lock_offset(key: str) -> int:
    """The byte of ``runs/.claims`` that claims ``key``: the first 60 bits of its SHA-256."""
    return int.from_bytes(hashlib.sha256(key.encode()).digest()[:8], "big") >> 4


def _range_lock(fd: int, key: str) -> bool:
    """Lock the byte of ``key`` (60 bits of its hash as the offset) in the open
    file ``fd`` without waiting: True if taken, False if another open file
    description holds it. Two keys share a byte with probability 2**-60; the
    cost of a clash would be a wait, never a duplicated run."""
    assert F_OFD_SETLK is not None
    offset = lock_offset(key)
    try:
        fcntl.fcntl(fd, F_OFD_SETLK, _FLOCK.pack(fcntl.F_WRLCK, os.SEEK_SET, offset, 1, 0))
    except OSError as e:
        if e.errno in (errno.EAGAIN, errno.EACCES):
            return False
        raise
    return True


def _check_identity(path: Path, rec: Any) -> None:
    """A record must be an object whose key (and status) its file name states."""
    if not isinstance(rec, dict):
        raise CorruptRecord(path, f"not a JSON object but {type(rec).__name__}")
    name = path.name
    failed = name.endswith(FAILED_SUFFIX)
    key = name[: -len(FAILED_SUFFIX if failed else OK_SUFFIX)]
    if rec.get("key") != key:
        raise CorruptRecord(path, f"its key is {rec.get('key')!r}, not the file's")
    if not failed and rec.get("status") != "ok":
        raise CorruptRecord(path, f"status {rec.get('status')!r} in an ok record's file")


_WARNED: set[str] = set()


def _warn_no_flock(where: Path, err: OSError) -> None:
    if str(where) not in _WARNED:
        _WARNED.add(str(where))
        warnings.warn(
            f"{where}: no flock on this filesystem ({err.strerror}); runs are not claimed, "
            "so run concurrent studies as shards (runner.shards) of one launch",
            RuntimeWarning,
            stacklevel=3,
        )
