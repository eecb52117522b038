"""Reading and writing point sets: plain ``x y`` text, CSV, TSPLIB and JSON.

Formats (chosen by ``format=`` or the file suffix; unknown suffixes read as text):

- ``text`` (``.txt``, ``.xy``, ``.dat``, ``.pts``): one point per line, two
  numbers separated by whitespace and/or a comma; ``#`` starts a comment; an
  optional header line of non-numbers (``x y``) before the first point.
  Leading ``# id: NAME`` and ``# metadata: {json}`` comments carry the
  instance's id and provenance (what :func:`write_instance` writes).
- ``csv`` (``.csv``): comma separated; an optional header; with a header
  naming ``x`` and ``y`` those columns are used, other columns ignored.
- ``tsplib`` (``.tsp``): ``KEY : VALUE`` specification lines, then
  ``NODE_COORD_SECTION`` with ``index x y`` lines, ending at ``EOF`` or the end
  of the file. Only ``EDGE_WEIGHT_TYPE : EUC_2D`` is accepted. ``DIMENSION``
  must match the number of coordinate lines.
- ``json`` (``.json``): ``{"id": ..., "points": [[x, y], ...], "metadata": {...}}``.

Every problem raises :class:`InstanceError` (a ValueError) naming the file and
line (or JSON element). Duplicate points are an error naming both lines unless
``dedupe=True``, which keeps the first occurrence and records the dropped ones
in ``metadata["dropped_duplicates"]``. Writes are atomic.
"""

from __future__ import annotations

import io
import json
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mwt import _core
from mwt.atomic import atomic_write_text
from mwt.instances.base import Instance

COORD_LIMIT = _core.COORD_MAX
"""Largest accepted |coordinate|, 2^201 (the core's limit, where the exact predicates hold)."""
COORD_MIN = _core.COORD_MIN
"""Smallest accepted nonzero |coordinate|, 2^-142 (below it the predicates can underflow)."""

SUFFIXES = {
    ".txt": "text",
    ".xy": "text",
    ".dat": "text",
    ".pts": "text",
    ".csv": "csv",
    ".tsp": "tsplib",
    ".json": "json",
}
FORMATS = ("text", "csv", "tsplib", "json")


class InstanceError(ValueError):
    """Bad instance input. The message starts with ``file:line:`` where known."""

    def __init__(self, message: str, path: str | os.PathLike[str] | None = None, line: Any = None):
        self.path = None if path is None else str(path)
        self.line = line
        where = ""
        if self.path is not None:
            where = f"{self.path}:{line}: " if line is not None else f"{self.path}: "
        super().__init__(where + message)


@dataclass
class _Parsed:
    """Raw coordinates with where each came from (a line number or a JSON path)."""

    coords: list[tuple[float, float]] | np.ndarray = field(default_factory=list)
    where: list[Any] | np.ndarray = field(default_factory=list)
    id: str | None = None
    metadata: dict[str, Any] = field(default_factory=dict)

    def array(self) -> np.ndarray:
        """The coordinates as ``float64[k, 2]``."""
        return np.asarray(self.coords, dtype=np.float64).reshape(-1, 2)


def detect_format(path: str | os.PathLike[str], format: str | None = None) -> str:
    """The format name for ``path``: ``format`` if given, else by suffix (default ``text``)."""
    if format is not None:
        if format not in FORMATS:
            raise InstanceError(f"unknown format {format!r}; choose one of {', '.join(FORMATS)}")
        return format
    return SUFFIXES.get(Path(path).suffix.lower(), "text")


def read_instance(
    path: str | os.PathLike[str],
    *,
    format: str | None = None,
    dedupe: bool = False,
    id: str | None = None,
) -> Instance:
    """Read a point set. Raises :class:`InstanceError` naming file and line on bad input.

    Checks: the syntax, every coordinate finite and 0 or ``2^-142 <= |c| <= 2^201``, no
    duplicate points (unless ``dedupe``), at least 3 points, not all collinear.
    """
    fmt = detect_format(path, format)
    parsed = read_raw(path, format=fmt)
    pts, dropped = _check_duplicates(path, parsed, dedupe)
    if len(pts) < 3:
        raise InstanceError(f"{len(pts)} point(s) found; a triangulation needs at least 3", path)
    try:
        _core.check_points(pts)
    except ValueError as exc:  # all collinear (the other cases were checked above)
        raise InstanceError(str(exc), path) from None
    metadata = dict(parsed.metadata)
    metadata["source"] = str(path)
    metadata["format"] = fmt
    if dedupe:
        metadata["dropped_duplicates"] = dropped
    return Instance(id or parsed.id or Path(path).stem, pts, metadata)


def read_raw(path: str | os.PathLike[str], *, format: str | None = None) -> _Parsed:
    """Parse a file into coordinates and their locations, checking syntax and
    that every coordinate is finite and within bounds (not duplicates)."""
    fmt = detect_format(path, format)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")  # a BOM is dropped
    except UnicodeDecodeError as exc:
        raise InstanceError(f"not a UTF-8 text file ({exc.reason})", path) from None
    except OSError as exc:
        raise InstanceError(f"cannot read: {exc.strerror}", path) from None
    parser = {"text": _parse_text, "csv": _parse_csv, "tsplib": _parse_tsplib, "json": _parse_json}
    parsed = parser[fmt](text, path)
    pts = parsed.array()
    bad = ~np.isfinite(pts).all(axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        raise InstanceError(
            f"non-finite coordinate ({pts[i, 0]}, {pts[i, 1]})", path, parsed.where[i]
        )
    size = np.abs(pts)
    out = ((size > COORD_LIMIT) | ((size < COORD_MIN) & (size > 0))).any(axis=1)
    if out.any():
        i = int(np.argmax(out))
        raise InstanceError(
            f"coordinate ({pts[i, 0]}, {pts[i, 1]}) is out of range: each must be 0 "
            "or 2^-142 <= |c| <= 2^201 (about 1.8e-43 to 3.2e60), where the exact predicates "
            "hold; rescale the input",
            path,
            parsed.where[i],
        )
    return parsed


def _check_duplicates(
    path: str | os.PathLike[str], parsed: _Parsed, dedupe: bool
) -> tuple[np.ndarray, list[dict[str, Any]]]:
    """The points without duplicates (first occurrences kept, if ``dedupe``)
    and the dropped ones; without ``dedupe`` the first duplicate is an error."""
    pts = parsed.array()
    if len(pts) == 0:
        return pts, []
    keys = pts + 0.0  # -0.0 and 0.0 are the same point
    order = np.lexsort((keys[:, 1], keys[:, 0]))  # stable: equal points keep file order
    ordered = keys[order]
    run_start = np.r_[True, (ordered[1:] != ordered[:-1]).any(axis=1)]
    first_in_run = order[run_start]
    first_of = np.empty(len(pts), dtype=np.int64)
    first_of[order] = first_in_run[np.cumsum(run_start) - 1]
    is_dup = first_of != np.arange(len(pts))
    if not is_dup.any():
        return pts, []
    dups = np.flatnonzero(is_dup)
    if not dedupe:
        i = int(dups[0])
        x, y = pts[i]
        raise InstanceError(
            f"point ({x}, {y}) duplicates the point at {path}:{parsed.where[first_of[i]]}; "
            "remove it or read with dedupe=True (CLI: --dedupe)",
            path,
            parsed.where[i],
        )
    dropped = [
        {
            "at": _plain(parsed.where[i]),
            "duplicate_of": _plain(parsed.where[first_of[i]]),
            "x": float(pts[i, 0]),
            "y": float(pts[i, 1]),
        }
        for i in dups
    ]
    return pts[~is_dup], dropped


def _plain(where: Any) -> Any:
    return int(where) if isinstance(where, np.integer) else where


# --- text and CSV -----------------------------------------------------------

_BLANK_LINE = re.compile(r"^\s*$", re.MULTILINE)
_TEXT_SPLIT = re.compile(r"[\s,]+")
_CSV_SPLIT = re.compile(r"\s*,\s*")


def _number(token: str) -> float | None:
    try:
        return float(token)
    except ValueError:
        return None


def _parse_text(text: str, path: Any) -> _Parsed:
    return _parse_delimited(text, path, _TEXT_SPLIT, comments=True)


def _parse_csv(text: str, path: Any) -> _Parsed:
    return _parse_delimited(text, path, _CSV_SPLIT, comments=False)


def _parse_delimited(text: str, path: Any, split: re.Pattern[str], comments: bool) -> _Parsed:
    lines = text.splitlines()
    out = _Parsed()
    columns: tuple[int, int] | None = None
    width = 2
    seen_content = False
    for lineno, raw in enumerate(lines, 1):
        if seen_content and width == 2 and columns in (None, (0, 1)):
            fast = _fast_pairs(lines, lineno, comments)
            if fast is not None:
                out.coords = np.concatenate([out.array(), fast[0]])
                out.where = list(out.where) + fast[1].tolist()
                return out
        line = raw
        if comments and "#" in line:
            line, comment = line.split("#", 1)
            if not seen_content:
                _header_comment(comment.strip(), out, path, lineno)
        line = line.strip()
        if not line:
            continue
        tokens = [t for t in split.split(line) if t]
        values = [_number(t) for t in tokens]
        if not seen_content and all(v is None for v in values):
            names = [t.strip().strip('"').lower() for t in tokens]
            if "x" in names and "y" in names:
                columns = (names.index("x"), names.index("y"))
            elif len(names) != 2:
                raise InstanceError(
                    f"header {line!r} has {len(names)} columns and does not name 'x' and 'y'",
                    path,
                    lineno,
                )
            width = len(names)
            seen_content = True
            continue
        seen_content = True
        if len(tokens) != width:
            expected = "2 coordinates 'x y'" if width == 2 else f"{width} columns like the header"
            raise InstanceError(
                f"expected {expected}, got {len(tokens)} field(s): {line!r}", path, lineno
            )
        ix, iy = columns or (0, 1)
        for i in (ix, iy):
            if values[i] is None:
                raise InstanceError(f"not a number: {tokens[i]!r}", path, lineno)
        out.coords.append((values[ix], values[iy]))  # type: ignore[arg-type]
        out.where.append(lineno)
    return out


def _fast_pairs(
    lines: list[str], start: int, comments: bool
) -> tuple[np.ndarray, np.ndarray] | None:
    """Bulk parse of lines ``start..`` (1-based) that hold exactly two numbers
    each (or nothing), with numpy's C parser: ``(points, line numbers)``, or
    None to fall back to the line-by-line parser, which locates any problem."""
    rest = lines[start - 1 :]
    block = "\n".join(rest)
    if comments and "#" in block:
        return None
    if _BLANK_LINE.search(block) is None:  # the common case: no blank line
        nonblank = np.ones(len(rest), dtype=bool)
    else:
        nonblank = np.fromiter((bool(ln.strip()) for ln in rest), dtype=bool, count=len(rest))
    if not nonblank.any():
        return None
    if comments:  # text: whitespace and/or commas separate
        block = block.replace(",", " ")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # e.g. "input contained no data"
            values = np.loadtxt(
                io.StringIO(block),
                dtype=np.float64,
                comments=None,
                delimiter=None if comments else ",",
                ndmin=2,
            )
    except (ValueError, UserWarning):
        return None
    if values.shape != (int(nonblank.sum()), 2):
        return None
    return values, np.flatnonzero(nonblank) + start


def _header_comment(comment: str, out: _Parsed, path: Any, lineno: int) -> None:
    """``# id: NAME`` and ``# metadata: {json}`` before the first point."""
    key, _, value = comment.partition(":")
    key = key.strip().lower()
    if key == "id" and value.strip():
        out.id = value.strip()
    elif key == "metadata":
        try:
            meta = json.loads(value)
        except json.JSONDecodeError as exc:
            raise InstanceError(f"bad metadata JSON in comment: {exc.msg}", path, lineno) from None
        if not isinstance(meta, dict):
            raise InstanceError("metadata comment must be a JSON object", path, lineno)
        out.metadata.update(meta)


# --- TSPLIB -------------------------------------------------------------------

_SUPPORTED_EDGE_WEIGHT_TYPES = ("EUC_2D",)


def _parse_tsplib(text: str, path: Any) -> _Parsed:
    out = _Parsed()
    spec: dict[str, tuple[str, int]] = {}
    in_coords = False
    dimension = 0
    seen_index: dict[int, int] = {}
    last_line = 0
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line:
            continue
        last_line = lineno
        if line == "EOF":
            break
        if in_coords:
            tokens = line.split()
            if tokens[0][0].isalpha():  # another section starts: coordinates are done
                break
            if len(tokens) != 3:
                raise InstanceError(
                    f"expected 'index x y' in NODE_COORD_SECTION, got {len(tokens)} field(s)",
                    path,
                    lineno,
                )
            try:
                index = int(tokens[0])
            except ValueError:
                raise InstanceError(
                    f"node index {tokens[0]!r} is not an integer", path, lineno
                ) from None
            if index in seen_index:
                raise InstanceError(
                    f"node index {index} repeats the one at line {seen_index[index]}", path, lineno
                )
            if len(out.coords) >= dimension:
                raise InstanceError(
                    f"more coordinate lines than DIMENSION = {dimension} "
                    f"(line {spec['DIMENSION'][1]})",
                    path,
                    lineno,
                )
            seen_index[index] = lineno
            x, y = _number(tokens[1]), _number(tokens[2])
            if x is None or y is None:
                bad = tokens[1] if x is None else tokens[2]
                raise InstanceError(f"not a number: {bad!r}", path, lineno)
            out.coords.append((x, y))
            out.where.append(lineno)
            continue
        if line.split()[0].rstrip(":") == "NODE_COORD_SECTION":
            dimension = _check_tsplib_spec(spec, path, lineno)
            in_coords = True
            continue
        key, sep, value = line.partition(":")
        key = key.strip().upper()
        if not sep:
            if key.endswith("_SECTION"):
                raise InstanceError(
                    f"unsupported section {key}; only NODE_COORD_SECTION is read", path, lineno
                )
            raise InstanceError(f"expected 'KEY : VALUE', got {line!r}", path, lineno)
        spec[key] = (value.strip(), lineno)
    if not in_coords:
        raise InstanceError("no NODE_COORD_SECTION found", path, last_line or None)
    if len(out.coords) < dimension:
        raise InstanceError(
            f"truncated: DIMENSION = {dimension} (line {spec['DIMENSION'][1]}) but only "
            f"{len(out.coords)} coordinate line(s) found",
            path,
            last_line,
        )
    if "NAME" in spec:
        out.id = spec["NAME"][0]
    out.metadata = {"tsplib": {k: v for k, (v, _) in spec.items()}}
    return out


def _check_tsplib_spec(spec: dict[str, tuple[str, int]], path: Any, lineno: int) -> int:
    if "EDGE_WEIGHT_TYPE" not in spec:
        raise InstanceError("EDGE_WEIGHT_TYPE missing before NODE_COORD_SECTION", path, lineno)
    ewt, ewt_line = spec["EDGE_WEIGHT_TYPE"]
    if ewt.upper() not in _SUPPORTED_EDGE_WEIGHT_TYPES:
        raise InstanceError(
            f"EDGE_WEIGHT_TYPE {ewt!r} is not supported; only "
            f"{', '.join(_SUPPORTED_EDGE_WEIGHT_TYPES)} (planar coordinates) is",
            path,
            ewt_line,
        )
    if "DIMENSION" not in spec:
        raise InstanceError("DIMENSION missing before NODE_COORD_SECTION", path, lineno)
    dim_text, dim_line = spec["DIMENSION"]
    try:
        dimension = int(dim_text)
    except ValueError:
        raise InstanceError(f"DIMENSION {dim_text!r} is not an integer", path, dim_line) from None
    if dimension < 0:
        raise InstanceError(f"DIMENSION {dimension} is negative", path, dim_line)
    return dimension


# --- JSON ---------------------------------------------------------------------


def _parse_json(text: str, path: Any) -> _Parsed:
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InstanceError(
            f"invalid JSON: {exc.msg} (column {exc.colno})", path, exc.lineno
        ) from None
    if not isinstance(doc, dict) or "points" not in doc:
        raise InstanceError('expected an object {"id": ..., "points": [[x, y], ...]}', path)
    points = doc["points"]
    if not isinstance(points, list):
        raise InstanceError('"points" must be a list of [x, y] pairs', path)
    out = _Parsed()
    for i, p in enumerate(points):
        ok = (
            isinstance(p, list)
            and len(p) == 2
            and all(isinstance(c, int | float) and not isinstance(c, bool) for c in p)
        )
        if not ok:
            raise InstanceError(
                f"expected [x, y] numbers, got {json.dumps(p)[:60]}", path, f"points[{i}]"
            )
        out.coords.append((float(p[0]), float(p[1])))
        out.where.append(f"points[{i}]")
    if "id" in doc:
        if not isinstance(doc["id"], str) or not doc["id"]:
            raise InstanceError('"id" must be a non-empty string', path)
        out.id = doc["id"]
    meta = doc.get("metadata", {})
    if not isinstance(meta, dict):
        raise InstanceError('"metadata" must be an object', path)
    out.metadata = meta
    return out


# --- writing --------------------------------------------------------------------


def _json_default(o: Any) -> Any:
    if isinstance(o, np.integer):
        return int(o)
    if isinstance(o, np.floating):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def format_instance(instance: Instance, format: str) -> str:
    """The file text of ``instance`` in ``format``. Coordinates are written with
    ``repr`` (shortest round-trip form), so reading gives the same float64 bits."""
    pts = instance.points.tolist()
    meta = {k: v for k, v in instance.metadata.items() if k not in ("source", "format")}
    if format == "text":
        lines = [f"# id: {instance.id}", f"# metadata: {json.dumps(meta, default=_json_default)}"]
        lines.append("x y")
        lines += [f"{x!r} {y!r}" for x, y in pts]
    elif format == "csv":
        lines = ["x,y"] + [f"{x!r},{y!r}" for x, y in pts]
    elif format == "tsplib":
        lines = [
            f"NAME : {instance.id}",
            "COMMENT : written by mwt",
            "TYPE : TSP",
            f"DIMENSION : {len(pts)}",
            "EDGE_WEIGHT_TYPE : EUC_2D",
            "NODE_COORD_SECTION",
        ]
        lines += [f"{i} {x!r} {y!r}" for i, (x, y) in enumerate(pts, 1)]
        lines.append("EOF")
    elif format == "json":
        doc = {"id": instance.id, "points": [list(p) for p in pts], "metadata": meta}
        return json.dumps(doc, default=_json_default) + "\n"
    else:
        raise InstanceError(f"unknown format {format!r}; choose one of {', '.join(FORMATS)}")
    return "\n".join(lines) + "\n"


def write_instance(
    instance: Instance, path: str | os.PathLike[str], *, format: str | None = None
) -> Path:
    """Write ``instance`` atomically (temporary file + ``os.replace``)."""
    fmt = detect_format(path, format)
    atomic_write_text(path, format_instance(instance, fmt))
    return Path(path)
