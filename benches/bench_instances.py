"""Instances: exact solve time per family, the generation filter and file I/O.

**Exact solve time per family** (the issue-13 benchmark): one instance of every
registered kind (seed 1, default parameters) at n = 100, 1,000 and 10,000, solved
exactly under the Euclidean weight. A kind is measured at the next size only if the
growth measured between n = 100 and n = 200 predicts at most ``CAP`` seconds there;
otherwise the row says "does not scale" with the prediction and the reason is in
docs/instances.md (points in or near convex position keep all pairs as candidates,
with Theta(n^3) empty triangles, and one face of n corners for the DP).
"""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

from mwt import _core
from mwt.instances import read_instance, uniform, write_instance
from mwt.instances.kinds import FAMILIES, KIND_SPECS, make

#: Kinds whose n has constraints of its own (the wheel's rim must be odd).
_N_FIX = {"wheel": lambda n: n if n % 2 == 0 else n + 1}


def _seconds(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def _exact_seconds(kind: str, n: int) -> tuple[float, dict]:
    import mwt

    n = _N_FIX.get(kind, lambda v: v)(n)
    seed = {"seed": 1} if KIND_SPECS[kind].seeded else {}
    inst = make(kind, n=n, **seed)
    t0 = time.process_time()
    res = mwt.solve(inst, "exact")
    cpu = time.process_time() - t0
    assert res.info["optimal"] and res.valid
    return cpu, res.info


def family_rows(sizes: tuple[int, ...], cap: float) -> list[dict]:
    rows = []
    for family in FAMILIES:
        for kind in (k for k, s in KIND_SPECS.items() if s.family == family):
            t100, info = _exact_seconds(kind, 100)
            t200, _ = _exact_seconds(kind, 200)
            exponent = math.log(max(t200, 1e-6) / max(t100, 1e-6), 2)
            row = {"family": family, "kind": kind}
            prev_n, prev_t = 100, t100
            for n in sizes:
                if n == 100:
                    t = t100
                else:
                    predicted = prev_t * (n / prev_n) ** max(exponent, 1.0)
                    if predicted > cap:
                        row[f"n={n}"] = f"does not scale (~{predicted:.3g} s predicted)"
                        prev_n, prev_t = n, predicted
                        continue
                    t, info = _exact_seconds(kind, n)
                row[f"n={n}"] = f"{t:.3g} s"
                prev_n, prev_t = n, t
            row["growth exponent (100->200)"] = round(exponent, 2)
            rows.append(row)
    return rows


def run(quick: bool) -> tuple[str, list[dict]]:
    sizes = (100, 1_000) if quick else (100, 1_000, 10_000)
    rows: list[dict] = family_rows(sizes, cap=10.0 if quick else 120.0)
    io_rows: list[dict] = []
    for n in (1_000, 3_000) if quick else (1_000, 3_000, 10_000):
        t0 = time.perf_counter()
        inst = uniform(n, 1)
        gen = time.perf_counter() - t0
        check = _seconds(lambda pts=inst.points: _core.first_collinear_triple(pts))
        io_rows.append({"case": f"uniform n={n}, general position", "seconds": gen})
        io_rows.append({"case": f"first_collinear_triple n={n}", "seconds": check})
    n_big = 100_000 if quick else 1_000_000
    big = uniform(n_big, 1, general_position=False)
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "big.txt"
        write = _seconds(lambda: write_instance(big, path))
        read = _seconds(lambda: read_instance(path))
    io_rows.append({"case": f"write text n={n_big}", "seconds": write})
    io_rows.append({"case": f"read text n={n_big}", "seconds": read})
    # One table per module: the I/O rows carry the family columns empty.
    keys = list(rows[0])
    out = rows + [
        {k: "" for k in keys} | {"family": r["case"], "kind": f"{r['seconds']:.3g} s"}
        for r in io_rows
    ]
    return "Instances: exact solve CPU seconds per family; generation filter and file I/O", out
