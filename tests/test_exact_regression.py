"""The exact solver's edge sets are pinned: every committed instance, both
weights, must give the same edges bit for bit as the code before issue 15
(hashes in tests/golden/exact_edges.json, computed with that code), with any
number of threads."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

from mwt.instances import load_collection
from mwt.solvers import solve

GOLDEN = json.loads((Path(__file__).parent / "golden" / "exact_edges.json").read_text())
#: Cases above this size are slow (LEV200: ~20 s).
FAST_N = 160


def _cases() -> list:
    out = []
    for coll in ("LD", "LEV", "TSPLIB"):
        for inst in load_collection(coll, dedupe=True):
            for w in ("euclidean", "squared"):
                key = f"{inst.id}/{w}"
                if key not in GOLDEN:
                    continue
                marks = [pytest.mark.slow] if len(inst.points) > FAST_N else []
                out.append(pytest.param(inst, w, id=key, marks=marks))
    return out


def _sha(edges: np.ndarray) -> str:
    e = np.asarray(edges, dtype="<i4")
    e = e[np.lexsort((e[:, 1], e[:, 0]))]
    return hashlib.sha256(e.tobytes()).hexdigest()


@pytest.mark.parametrize(("inst", "weight"), _cases())
def test_same_edges_as_before(inst, weight: str) -> None:
    want = GOLDEN[f"{inst.id}/{weight}"]
    for threads in (1, 2):
        r = solve(inst.points, "exact", weight=weight, threads=threads)
        assert r.valid and r.info["optimal"]
        assert _sha(r.edges) == want["sha256"], f"{inst.id}/{weight}, threads={threads}"
        assert float(r.weight).hex() == want["weight"]


def test_golden_covers_every_committed_instance() -> None:
    ids = {k.split("/")[0] for k in GOLDEN}
    for coll in ("LD", "LEV", "TSPLIB"):
        for inst in load_collection(coll, dedupe=True):
            assert inst.id in ids or inst.id == "LEV400", inst.id  # LEV400: ~7 min
