"""The JSON of a run record: numpy arrays as base64 bytes, written by orjson
when every value is plain JSON (else by the standard library), read by the
standard library. (Split from :mod:`mwt.store.files`, which re-exports it.)"""

from __future__ import annotations

import base64
import json
import math
from typing import Any

import numpy as np
import orjson


def encode_array(a: np.ndarray) -> dict[str, Any]:
    """A numeric array as JSON: dtype, shape and the little-endian bytes in base64.

    Bit-exact (a float round-trips bitwise) and about 50x cheaper to write and
    read than a JSON list of numbers, which keeps the per-run overhead small.
    """
    arr = np.ascontiguousarray(a)
    arr = arr.astype(arr.dtype.newbyteorder("<"), copy=False)
    return {
        "__ndarray__": arr.dtype.str,
        "shape": list(arr.shape),
        "data": base64.b64encode(arr.tobytes()).decode("ascii"),
    }


def decode_array(d: dict[str, Any]) -> np.ndarray:
    raw = base64.b64decode(d["data"])
    return np.frombuffer(raw, dtype=np.dtype(d["__ndarray__"])).reshape(d["shape"]).copy()


def _json_default(value: Any) -> Any:
    # Called by json only for what it cannot encode itself.
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "biuf":
            return encode_array(value)
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, tuple | set):
        return list(value)
    return str(value)


def _object_hook(d: dict[str, Any]) -> Any:
    return decode_array(d) if "__ndarray__" in d else d


def dumps(record: dict[str, Any]) -> str:
    """The JSON text of a record (numpy arrays encoded by :func:`encode_array`)."""
    return dumps_bytes(record).decode("utf-8")


def dumps_bytes(record: dict[str, Any]) -> bytes:
    """:func:`dumps` as UTF-8 bytes, what a record file holds.

    A record of plain values (str keys, finite floats, numeric arrays: every
    record the runner makes) is written by orjson, 3x faster than the standard
    library; it reads back the same values. Anything else falls back to the
    standard library, whose output it has always been: orjson would write a
    NaN or an infinity as null (the standard library writes ``NaN``, read back
    as NaN), refuses integers beyond 64 bits and non-str keys, and encodes
    some types (enums, dataclasses) otherwise than :func:`_json_default`.
    """
    if _plain(record):
        try:
            return orjson.dumps(record, default=_json_default)
        except orjson.JSONEncodeError:
            pass  # an integer beyond 64 bits, nesting too deep, ...: the standard library
    return json.dumps(record, separators=(",", ":"), default=_json_default).encode("utf-8")


#: types orjson writes as the standard library does (exact types: subclasses are checked)
_LEAVES = frozenset({str, int, bool, type(None)})


def _plain(value: Any) -> bool:
    """Whether orjson writes ``value`` as the standard library does (up to spelling):
    str-keyed dicts, lists and tuples of str, int, bool, None, finite floats,
    numeric arrays and finite numpy scalars. (Exact types first: this runs on
    every record.)"""
    t = type(value)
    if t is dict:
        for k, v in value.items():
            if type(k) is not str:
                return False
            tv = type(v)
            if tv in _LEAVES:
                continue
            # the record's common values inline (a call each costs more than the test)
            if tv is float:
                if v - v != 0.0:  # inf - inf and NaN - NaN are NaN
                    return False
            elif tv is np.ndarray:
                if v.dtype.kind not in "biuf":
                    return False
            elif not _plain(v):
                return False
        return True
    if t is float:
        return math.isfinite(value)
    if t is list or t is tuple:
        return all(type(v) in _LEAVES or _plain(v) for v in value)
    if t is np.ndarray:
        return value.dtype.kind in "biuf"  # written by encode_array, bit-exact
    if t in _LEAVES:
        return True
    if isinstance(value, np.generic):
        return value.dtype.kind in "biu" or _plain(value.item())
    return False  # anything else (subclasses included): the standard library


def loads(text: str) -> Any:
    return json.loads(text, object_hook=_object_hook)
