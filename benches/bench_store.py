"""Store benchmark: what ``runner.fsync`` costs per run, and what resume's record check costs.

Writes ACO-sized records (n = 160: 471 edges and a 1,000-cycle trace, as in
bench_runner) through ``RunStore.write`` into a temporary study folder on the
filesystem of the experiments folder (``$MWT_EXPERIMENTS`` or
``./experiments``: the disk the records really go to, not a tmpfs), one
record after another as a study does, with and without fsync of the record
and of its folder. Interleaved rounds; the headline is the median per round.
Also times ``RunStore.corrupt``, the check resume makes of every stored
record before trusting it, and a tuning run's store path (claim, lookup
under the claim, write) for a tuning-sized record (50 iterations) with a
file per record and with a segment (``RunStore(segments=True)``, what the
tuning worker uses), in interleaved rounds.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np


def _record(i: int, rng: np.random.Generator, iterations: int = 1000) -> dict[str, Any]:
    from mwt.store.records import REQUIRED_FIELDS, SCHEMA_VERSION, run_key

    ident = {"instance_sha256": "ab" * 32, "solver": "aco", "params": {"i": i}}
    key = run_key(**ident, seed=i, weight="squared")
    rec: dict[str, Any] = {f: None for f in REQUIRED_FIELDS}
    rec.update(
        schema=SCHEMA_VERSION,
        key=key,
        status="ok",
        edges=np.sort(rng.integers(0, 160, size=(471, 2)), axis=1).astype(np.int32),
        trace={
            "iteration": np.arange(1, iterations + 1),
            "evaluations": np.arange(1, iterations + 1) * 50,
            "seconds": rng.uniform(0, 10, iterations),
            "best": rng.uniform(4e6, 5e6, iterations),
            "iteration_best": rng.uniform(4e6, 6e6, iterations),
        },
        params={"i": i},
        problems=[],
        info={},
    )
    return rec


def _fs_type(path: Path) -> str:
    """The filesystem type of ``path`` (from /proc/mounts), for the table."""
    best, kind = "", "?"
    try:
        for line in Path("/proc/mounts").read_text().splitlines():
            _, mnt, fs, *_ = line.split()
            if str(path.resolve()).startswith(mnt) and len(mnt) > len(best):
                best, kind = mnt, fs
    except OSError:
        pass
    return kind


def run(quick: bool) -> tuple[str, list[dict]]:
    from mwt.store.files import RunStore, experiments_base

    n, rounds = (50, 3) if quick else (200, 5)
    rng = np.random.default_rng(0)
    records = [_record(i, rng) for i in range(n)]
    base = experiments_base().resolve()
    base.mkdir(parents=True, exist_ok=True)
    per: dict[str, list[float]] = {"no fsync": [], "fsync record + folder": []}
    check: list[float] = []
    with tempfile.TemporaryDirectory(dir=base, prefix=".bench-store-") as tmp:
        for r in range(rounds):
            for case in per:
                store = RunStore(Path(tmp) / f"{r}-{case[:2]}")
                sync = case != "no fsync"
                t = time.perf_counter()
                for rec in records:
                    store.write(rec, fsync=sync)
                per[case].append((time.perf_counter() - t) / n * 1e3)
            t = time.perf_counter()
            assert all(store.corrupt(rec["key"]) is None for rec in records)
            check.append((time.perf_counter() - t) / n * 1e3)
        size = os.path.getsize(store.path(records[0]["key"])) / 1024
    tune = _tuning_path(base, rounds, n)
    plain = statistics.median(per["no fsync"])
    synced = statistics.median(per["fsync record + folder"])
    where = f"{base} ({_fs_type(base)})"

    def row(case: str, value: float, unit: str = "ms/run") -> dict:
        return {"case": case, "value": value, "unit": unit, "where": where}

    return "Store: fsync cost per run, resume's record check", [
        row(f"write a record ({size:.0f} KB), no fsync", plain),
        row("write a record, fsync of the record and its folder", synced),
        row("fsync cost per run", synced - plain),
        row("fsync, each round: " + ", ".join(f"{v:.2f}" for v in per["fsync record + folder"]), 0),
        row("resume: check a stored record before trusting it", statistics.median(check)),
        *(row(f"tuning run: claim, lookup, write ({case})", v * 1e3, "us/run") for case, v in tune),
    ]


def _tuning_path(base: Path, rounds: int, n: int) -> list[tuple[str, float]]:
    """A tuning run's store calls per record (claim, lookup under it, write), a
    file per record vs a segment; medians of interleaved rounds, in ms."""
    from mwt.store.files import RunStore

    rng = np.random.default_rng(1)
    per: dict[str, list[float]] = {"file per record": [], "segment": []}
    with tempfile.TemporaryDirectory(dir=base, prefix=".bench-store-") as tmp:
        for r in range(rounds):
            records = [_record(r * n + i, rng, iterations=50) for i in range(n)]
            for case in per:
                store = RunStore(Path(tmp) / f"{r}-{case[:4]}", segments=case == "segment")
                store.make_folders()
                t = time.perf_counter()
                for rec in records:
                    with store.claim(rec["key"]) as claimed:
                        assert claimed and store.lookup(rec["key"]) is None
                        store.write(rec)
                per[case].append((time.perf_counter() - t) / n * 1e3)
    return [(case, statistics.median(v)) for case, v in per.items()]


if __name__ == "__main__":
    title, rows = run(quick=False)
    print(title)
    for r in rows:
        print(r)
