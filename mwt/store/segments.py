"""Per-writer append-only record segments: ``runs/segments/<host>.<pid>.<random>.jsonl``.

A store opened with ``RunStore(root, segments=True)`` (the tuning worker: a
record every ~20 ms) appends each record as one line, ``dumps_bytes(record)
+ b"\\n"``, with one ``os.write`` on an ``O_APPEND`` descriptor opened once,
to a segment file of its own: 9 us per record instead of the ~60-170 us of a
file created, written, closed and renamed. One writer per segment, never
reopened by another process, so lines never interleave, on NFS either.

A record exists once its complete line, newline included, is in the file.
The bytes after a segment's last newline are a line being written, or one
torn by a writer killed (or out of disk space) mid-write: they are never
read as a record. A torn tail of a dead writer on this host (host and pid
are in the segment's name) is moved to ``quarantine/`` and the segment
truncated at its last newline when a worker or study starts
(:func:`trim_dead_tails`). A complete line that is not a record (not JSON,
not an object with a key and a status) is skipped with a warning naming the
segment and byte offset, so its run counts as missing and is redone; it
cannot be cut out of another writer's file, so :func:`quarantine_line`
copies it to ``quarantine/<segment>@<offset>`` and that copy silences later
warnings about it. Which of several records of one key counts: see
:meth:`SegmentIndex.add` and ``docs/runner.md``.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import json
import os
import re
import secrets
import socket
import time
import warnings
import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import orjson

#: the folder of the segments, in ``runs/``
SEGMENTS = "segments"
SUFFIX = ".jsonl"
#: seconds during which the folder is listed again at each query after its mtime
#: was first seen to change: a segment created in the same timestamp tick as the
#: change seen (the kernel's coarse clock: 1-10 ms) leaves the mtime as it was,
#: and such a create is at most a tick later than that change
SETTLE = 0.1
#: bytes read from a segment at once (a study's segments can be large)
CHUNK = 1 << 22

_KEY = re.compile(r"[0-9a-f]{64}")
_HEAD_KEY = re.compile(rb'"key":"([0-9a-f]{64})"')


class Line(NamedTuple):
    """A record's place in a segment: the file, the offset and length of its line
    (without the newline), when its run ended and its ``solver_version``.
    (A tuple: one is made per record written, in the tuning worker's run path.)"""

    segment: str
    offset: int
    length: int
    #: ``start_time`` + ``wall_seconds`` in seconds since the epoch (0.0 without them)
    end: float
    version: str | None

    def __str__(self) -> str:
        return f"{self.segment}@{self.offset}"


@dataclass(frozen=True, slots=True)
class BadLine:
    """A complete line that is not a record: where, why, and its key if legible."""

    segment: str
    offset: int
    length: int
    reason: str
    key: str | None

    def __str__(self) -> str:
        return f"{self.segment}@{self.offset}"


def writer_of(name: str) -> tuple[str, int] | None:
    """The (host, pid) in a segment's file name ``<host>.<pid>.<random>.jsonl``."""
    if not name.endswith(SUFFIX):
        return None
    parts = name[: -len(SUFFIX)].split(".")
    if len(parts) < 3:
        return None
    try:
        return ".".join(parts[:-2]), int(parts[-2])
    except ValueError:
        return None


def run_end(rec: dict) -> float:
    """When a record's run ended: its ``start_time`` plus ``wall_seconds`` (0.0 if unknown)."""
    try:
        return _epoch(rec["start_time"]) + float(rec.get("wall_seconds") or 0.0)
    except (KeyError, TypeError, ValueError):
        return 0.0


#: epoch seconds of the ``YYYY-MM-DDTHH:MM:SS`` prefixes met (a process meets few)
_SECONDS: dict[str, float] = {}


def _epoch(text: str) -> float:
    """An ISO time as seconds since the epoch; the runner's own spelling
    (``...T02:13:05.042+00:00``, mwt.runner.execute.start_time) by its cached
    second (a tenth of ``fromisoformat``'s cost in a cold run path)."""
    if len(text) == 29 and text.endswith("+00:00") and text[19] == ".":
        sec = _SECONDS.get(text[:19])
        if sec is None:
            if len(_SECONDS) > 4096:
                _SECONDS.clear()
            sec = _SECONDS[text[:19]] = dt.datetime.fromisoformat(text[:19] + "+00:00").timestamp()
        return sec + int(text[20:23]) / 1000.0
    return dt.datetime.fromisoformat(text).timestamp()


class SegmentWriter:
    """Appends records to this process's segment, opened at the first record."""

    def __init__(self, folder: str) -> None:
        self.folder = folder
        self.path: str | None = None
        #: ``path`` as a Path, made once (what :meth:`RunStore.write` returns)
        self.file: Path | None = None
        self._fd: int | None = None
        self._size = 0
        self._pid = -1
        #: names of every segment this writer made (its index does not read them back)
        self.names: set[str] = set()

    def append(self, data: bytes, *, fsync: bool = False) -> tuple[str, int]:
        """Append ``data`` (one line, ending in its only newline); its (segment, offset).

        A failed write (a full disk, an interrupt) truncates the segment back to
        its last whole line where it can, and this writer never appends to that
        segment again: the next record opens a new one, so a torn line can never
        be followed by a whole one.
        """
        if self._fd is None or self._pid != os.getpid():  # (a forked child: a segment of its own)
            self._open(fsync)
        assert self._fd is not None and self.path is not None
        fd, offset = self._fd, self._size
        try:
            n = os.write(fd, data)
            while n < len(data):  # a short write (signal, filling disk): finish the line
                n += os.write(fd, memoryview(data)[n:])
            if fsync:
                os.fsync(fd)
        except BaseException:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, offset)
            self.close()
            raise
        self._size = offset + n
        return self.path, offset

    def _open(self, fsync: bool) -> None:
        if self._fd is not None and self._pid == os.getpid():
            self.close()
        self._fd = None  # (a forked parent's descriptor: the parent keeps using it)
        os.makedirs(self.folder, exist_ok=True)
        name = f"{socket.gethostname()}.{os.getpid()}.{secrets.token_hex(4)}{SUFFIX}"
        path = f"{self.folder}/{name}"
        flags = os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC
        self._fd = os.open(path, flags, 0o666)
        self._pid, self._size, self.path, self.file = os.getpid(), 0, path, Path(path)
        self.names.add(name)
        if fsync:  # the new file's entry in its folder
            fsync_dir(self.folder)

    def close(self) -> None:
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.close(self._fd)
            self._fd = None


@dataclass(slots=True)
class _Tail:
    """A segment being followed: its descriptor and the offset of its first unread line."""

    fd: int
    path: str
    offset: int = 0
    #: bytes to read at once (doubled while one line is longer than that)
    want: int = CHUNK
    #: a dead writer's segment read to its end: closed, not looked at again
    done: bool = False


@dataclass(eq=False)
class SegmentIndex:
    """The records in the segments of one store: the latest ok and failed line of
    each key, read incrementally (each :meth:`refresh` reads what was appended
    since the last one, and opens segments that appeared)."""

    folder: str
    quarantine_dir: str
    #: segments not to read (those this process writes; their lines are added directly)
    own: set[str] = field(default_factory=set)
    ok: dict[str, Line] = field(default_factory=dict)
    failed: dict[str, Line] = field(default_factory=dict)
    bad: list[BadLine] = field(default_factory=list)
    _tails: dict[str, _Tail] = field(default_factory=dict)
    _mtime: int = -1
    _mtime_seen: float = 0.0

    def __post_init__(self) -> None:
        _INDEXES.add(self)

    def _forked(self) -> None:
        """In a forked child: the parent's segment is another writer's now."""
        self.own.clear()
        self._mtime = -1  # list the folder again (the parent's segment is in it)

    def refresh(self) -> None:
        """Read the lines appended to the other writers' segments since the last call.

        A few system calls when nothing changed (a stat of the folder, an fstat
        per followed segment): this runs under every run's claim.
        """
        self._list()
        for tail in self._tails.values():
            if not tail.done:
                size = os.fstat(tail.fd).st_size
                if size > tail.offset:
                    self._read(tail, size)

    def _list(self) -> None:
        try:
            mtime = os.stat(self.folder).st_mtime_ns
        except FileNotFoundError:
            return
        now = time.monotonic()
        if mtime != self._mtime:
            self._mtime, self._mtime_seen = mtime, now
        elif now - self._mtime_seen > SETTLE:
            return
        host = socket.gethostname()
        for entry in os.scandir(self.folder):
            name = entry.name
            if name in self._tails or name in self.own or writer_of(name) is None:
                continue
            try:
                fd = os.open(entry.path, os.O_RDONLY | os.O_CLOEXEC)
            except FileNotFoundError:
                continue
            tail = self._tails[name] = _Tail(fd, entry.path)
            who = writer_of(name)
            if who is not None and who[0] == host and not alive(who[1]):
                # a dead writer's segment never grows: read it once, then close it
                self._read(tail, os.fstat(fd).st_size)
                os.close(fd)
                tail.done = True

    def _read(self, tail: _Tail, size: int) -> None:
        while tail.offset < size:
            buf = os.pread(tail.fd, min(size - tail.offset, tail.want), tail.offset)
            if not buf:
                return
            last = buf.rfind(b"\n")
            if last < 0:
                if tail.offset + len(buf) < size:  # a line longer than the chunk
                    tail.want *= 2
                    continue
                return  # a line still being written, or torn: not a record
            pos = 0
            while pos <= last:
                nl = buf.index(b"\n", pos)
                self._line(tail.path, tail.offset + pos, buf[pos:nl])
                pos = nl + 1
            tail.offset += last + 1

    def _line(self, segment: str, offset: int, raw: bytes) -> None:
        try:
            rec = orjson.loads(raw)
        except orjson.JSONDecodeError:
            try:  # the standard library's spellings (NaN, Infinity), which orjson refuses
                rec = json.loads(raw)
            except ValueError as e:
                self._bad(segment, offset, raw, f"not JSON: {e}" if raw.strip() else "empty line")
                return
        reason = _not_a_record(rec)
        if reason is not None:
            self._bad(segment, offset, raw, reason)
            return
        line = Line(segment, offset, len(raw), run_end(rec), rec.get("solver_version"))
        self.add(rec["key"], rec["status"] == "ok", line)

    def add(self, key: str, ok: bool, line: Line) -> None:
        """Make ``line`` the key's ok (or failed) record if it is the later one.

        Later means: in the same segment, further on; else the run that ended
        later (``start_time`` + ``wall_seconds``), then the segment name. A
        rerun starts after the record it replaces was written, so it wins.
        """
        table = self.ok if ok else self.failed
        old = table.get(key)
        if old is None or later(line, old):
            table[key] = line

    def _bad(self, segment: str, offset: int, raw: bytes, reason: str) -> None:
        m = _HEAD_KEY.search(raw[:512])
        bad = BadLine(segment, offset, len(raw), reason, m.group(1).decode() if m else None)
        if os.path.exists(quarantined_as(self.quarantine_dir, bad)):
            return  # reported and copied aside before; still skipped
        self.bad.append(bad)
        warnings.warn(
            f"{bad}: corrupt record line ({reason}); skipped, its run will be redone",
            RuntimeWarning,
            stacklevel=2,
        )

    def read(self, line: Line | BadLine) -> bytes:
        """The bytes of ``line`` (without its newline)."""
        fd = os.open(line.segment, os.O_RDONLY | os.O_CLOEXEC)
        try:
            return os.pread(fd, line.length, line.offset)
        finally:
            os.close(fd)

    def close(self) -> None:
        for tail in self._tails.values():
            if not tail.done:
                with contextlib.suppress(OSError):
                    os.close(tail.fd)
        self._tails.clear()


#: every index of this process, told when it forks
_INDEXES: weakref.WeakSet[SegmentIndex] = weakref.WeakSet()


def _after_fork() -> None:
    for idx in list(_INDEXES):
        idx._forked()


os.register_at_fork(after_in_child=_after_fork)


def later(a: Line, b: Line) -> bool:
    """Whether record line ``a`` replaces ``b`` (see :meth:`SegmentIndex.add`)."""
    if a.segment == b.segment:
        return a.offset >= b.offset
    return (a.end, a.segment) > (b.end, b.segment)


def _not_a_record(rec: object) -> str | None:
    if not isinstance(rec, dict):
        return f"not a JSON object but {type(rec).__name__}"
    key = rec.get("key")
    if not isinstance(key, str) or not _KEY.fullmatch(key):
        return f"its key {key!r} is not a run key"
    if not isinstance(rec.get("status"), str):
        return f"its status {rec.get('status')!r} is not a string"
    return None


def quarantined_as(quarantine_dir: str, bad: BadLine) -> str:
    return f"{quarantine_dir}/{os.path.basename(bad.segment)}@{bad.offset}"


def quarantine_line(quarantine_dir: str, bad: BadLine, raw: bytes) -> str | None:
    """Copy a corrupt line to ``quarantine/<segment>@<offset>`` (once); its path, or
    None if an earlier copy exists. The segment keeps the line (readers skip it)."""
    dst = quarantined_as(quarantine_dir, bad)
    os.makedirs(quarantine_dir, exist_ok=True)
    try:
        fd = os.open(dst, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o666)
    except FileExistsError:
        return None
    try:
        os.write(fd, raw)
    finally:
        os.close(fd)
    return dst


def trim_dead_tails(folder: str, quarantine_dir: str) -> int:
    """Move the torn tails of dead writers' segments on this host to ``quarantine/``.

    A segment whose writer (host and pid in its name) is dead and that does not
    end in a newline is truncated after its last one; the bytes cut go to
    ``quarantine/<segment>@<offset>.torn`` first. An empty dead segment is
    removed. Returns how many segments were trimmed or removed.
    """
    if not os.path.isdir(folder):
        return 0
    host = socket.gethostname()
    done = 0
    for entry in os.scandir(folder):
        who = writer_of(entry.name)
        if who is None or who[0] != host or alive(who[1]):
            continue
        try:
            fd = os.open(entry.path, os.O_RDWR | os.O_CLOEXEC)
        except FileNotFoundError:
            continue
        try:
            size = os.fstat(fd).st_size
            if size == 0:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(entry.path)
                done += 1
                continue
            keep = _after_last_newline(fd, size)
            if keep == size:
                continue
            torn = os.pread(fd, size - keep, keep)
            os.makedirs(quarantine_dir, exist_ok=True)
            dst = f"{quarantine_dir}/{entry.name}@{keep}.torn"
            with contextlib.suppress(FileExistsError):  # (another process's start, first)
                out = os.open(dst, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o666)
                try:
                    os.write(out, torn)
                finally:
                    os.close(out)
            os.ftruncate(fd, keep)
            warnings.warn(
                f"{entry.path}: the torn last line of a dead writer ({size - keep} bytes, "
                f"not a record) moved to {dst}",
                RuntimeWarning,
                stacklevel=2,
            )
            done += 1
        finally:
            os.close(fd)
    return done


def _after_last_newline(fd: int, size: int) -> int:
    """The offset just after the last newline of the file (0 if it has none)."""
    end = size
    while end > 0:
        start = max(0, end - 65536)
        buf = os.pread(fd, end - start, start)
        i = buf.rfind(b"\n")
        if i >= 0:
            return start + i + 1
        end = start
    return 0


def fsync_dir(path: str | os.PathLike[str]) -> None:
    """fsync a folder, so that a rename into it (or a new file) survives a power cut."""
    fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def alive(pid: int) -> bool:
    """Whether process ``pid`` exists (on this host)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
