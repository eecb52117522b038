"""Edge lists on disk: ``i j`` text lines or the JSON that ``mwt solve --json`` writes."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from mwt.instances.io import InstanceError


def read_edges(path: str | os.PathLike[str], n: int) -> np.ndarray:
    """Read ``int64[m, 2]`` edges and check every index is in ``0..n-1``.

    Text: one edge per line, two integers separated by whitespace or a comma,
    ``#`` comments. JSON (``.json``): an object with ``"edges": [[i, j], ...]``
    or a bare list of pairs. Errors name the file and line (or ``edges[k]``).
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")  # a BOM is dropped
    except (OSError, UnicodeDecodeError) as exc:
        raise InstanceError(f"cannot read edges: {exc}", path) from None
    if p.suffix.lower() == ".json":
        pairs, where = _json_edges(text, path)
    else:
        pairs, where = _text_edges(text, path)
    for (a, b), w in zip(pairs, where, strict=True):
        for v in (a, b):
            if not 0 <= v < n:
                raise InstanceError(
                    f"edge ({a}, {b}) references point {v}, but the instance has points 0..{n - 1}",
                    path,
                    w,
                )
        if a == b:
            raise InstanceError(f"edge ({a}, {b}) joins a point to itself", path, w)
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


def _text_edges(text: str, path: Any) -> tuple[list[tuple[int, int]], list[Any]]:
    pairs: list[tuple[int, int]] = []
    where: list[Any] = []
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].replace(",", " ").strip()
        if not line:
            continue
        tokens = line.split()
        if len(tokens) != 2:
            raise InstanceError(f"expected 'i j', got {len(tokens)} field(s)", path, lineno)
        try:
            pairs.append((int(tokens[0]), int(tokens[1])))
        except ValueError:
            raise InstanceError(f"point indices must be integers: {line!r}", path, lineno) from None
        where.append(lineno)
    return pairs, where


def _json_edges(text: str, path: Any) -> tuple[list[tuple[int, int]], list[Any]]:
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InstanceError(f"invalid JSON: {exc.msg}", path, exc.lineno) from None
    edges = doc.get("edges") if isinstance(doc, dict) else doc
    if not isinstance(edges, list):
        raise InstanceError('expected {"edges": [[i, j], ...]} or a list of pairs', path)
    pairs: list[tuple[int, int]] = []
    where: list[Any] = []
    for k, e in enumerate(edges):
        ok = isinstance(e, list) and len(e) == 2
        ok = ok and all(isinstance(v, int) and not isinstance(v, bool) for v in e)
        if not ok:
            raise InstanceError(
                f"expected [i, j] integers, got {json.dumps(e)[:40]}", path, f"edges[{k}]"
            )
        pairs.append((e[0], e[1]))
        where.append(f"edges[{k}]")
    return pairs, where
