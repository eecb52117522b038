"""Exact solver: the issue-15 table, ours before vs after, per phase.

Every case runs the Rust driver ``crates/mwt-core/examples/exact_bench.rs`` in a
fresh process (so the peak resident set, its ``VmHWM``, is the solve's own):

- ``new``: this tree, with 1 thread and with 2 threads;
- ``old``: the solver as it was before issue 15 (commit ``OLD_COMMIT``), built
  once from ``git archive`` into ``bench-out/.exact-old`` with the same driver
  (single threaded). ``MWT_BENCH_EXACT_OLD=0`` skips it (the old figures of
  2026-12-16 are in docs/exact.md); ``MWT_BENCH_EXACT_OLD_TIMEOUT`` (default
  1200 s) stops an old case that runs longer. Every row is also appended to
  ``bench-out/exact_rows.jsonl`` as it is measured.

Sets: uniform points in [0, 1000]^2 (numpy seed 1) at 10^4, 10^5, 10^6; the
TSPLIB files usa13509 and d15112 (duplicates dropped) from the committed
``instances/TSPLIB/``; a clustered set of 10^6 points (100 clusters,
sd 10, seed 1); the squared weight at n = 160. ``quick=True`` stops at 10^5
points. ``same_edges`` compares the edge-set hash with the old build's.
``x/decade`` columns are the growth of each phase from the uniform set 10
times smaller (same build and threads). ``load1`` is the load average when the
case finished: the machine is shared, so wall times include waiting;
``cpu_s`` is the process's CPU time (user + system, all threads).
``MWT_BENCH_EXACT_SETS`` (comma-separated set names, e.g. ``usa13509,d15112``)
runs only those sets.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OLD_COMMIT = "64b59d5"
TSPLIB = ROOT / "instances" / "TSPLIB"
PHASES = ("candidates_s", "triangles_s", "skeleton_s", "faces_s")


def _cargo_example(cwd: Path, target: Path) -> Path:
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "-p", "mwt-core", "--example", "exact_bench"],
        cwd=cwd,
        env={**os.environ, "CARGO_TARGET_DIR": str(target.resolve())},
        check=True,
    )
    return target.resolve() / "release" / "examples" / "exact_bench"


def _old_driver(out: Path) -> Path | None:
    """Build the pre-issue-15 solver with this driver (minus ``threads``)."""
    out = out.resolve()
    src = out / ".exact-old" / "src"
    binary = out / ".exact-old" / "target" / "release" / "examples" / "exact_bench"
    if binary.exists():
        return binary
    try:
        src.mkdir(parents=True, exist_ok=True)
        arch = subprocess.run(
            ["git", "archive", OLD_COMMIT], cwd=ROOT, capture_output=True, check=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(src)], input=arch, check=True)
        driver = (ROOT / "crates/mwt-core/examples/exact_bench.rs").read_text()
        driver = driver.replace("        threads,\n", "").replace(
            "let threads: usize", "let _threads: usize"
        )
        (src / "crates/mwt-core/examples/exact_bench.rs").write_text(driver)
        return _cargo_example(src, out / ".exact-old" / "target")
    except (subprocess.CalledProcessError, OSError) as e:
        print(f"bench_exact: cannot build the old solver ({e}); old rows skipped", file=sys.stderr)
        return None


def _sets(quick: bool, tmp: Path) -> list[tuple[str, str, Path]]:
    from mwt.instances.generators import clustered
    from mwt.instances.io import read_instance

    sets: list[tuple[str, str, np.ndarray]] = []
    for n in (10_000, 100_000) if quick else (10_000, 100_000, 1_000_000):
        sets.append(
            (f"uniform {n:.0e}", "euclidean", np.random.default_rng(1).random((n, 2)) * 1000)
        )
    for name in ("usa13509", "d15112"):
        path = TSPLIB / f"{name}.tsp"  # committed: a missing file is an error, not a skip
        sets.append((name, "euclidean", read_instance(path, dedupe=True).points))
    if not quick:
        pts = clustered(1_000_000, seed=1, k=100, sd=10.0).points
        sets.append(("clustered 1e6", "euclidean", pts))
    sets.append(("uniform 160", "squared", np.random.default_rng(1).random((160, 2)) * 1000))
    only = [x.strip() for x in os.environ.get("MWT_BENCH_EXACT_SETS", "").split(",") if x.strip()]
    if only:
        unknown = sorted(set(only) - {name for name, _, _ in sets})
        if unknown:
            raise SystemExit(f"MWT_BENCH_EXACT_SETS: unknown set(s) {unknown}")
        sets = [s for s in sets if s[0] in only]
    out = []
    for name, w, pts in sets:
        f = tmp / (name.replace(" ", "_") + ".f64")
        np.asarray(pts, dtype="<f8").tofile(f)
        out.append((name, w, f))
    return out


def _run(binary: Path, data: Path, weight: str, threads: int, timeout: float | None) -> dict:
    """One solve in a fresh process; ``{"timeout": s}`` if it ran out of time."""
    proc = subprocess.Popen(
        [str(binary), str(data), weight, str(threads)], stdout=subprocess.PIPE, text=True
    )
    t0 = time.monotonic()
    while True:  # the driver prints one short line, so the pipe never fills
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if timeout is not None and time.monotonic() - t0 > timeout:
            proc.kill()
            os.wait4(proc.pid, 0)
            return {"timeout": timeout}
        time.sleep(0.05)
    proc.returncode = os.waitstatus_to_exitcode(status)
    out = proc.stdout.read() if proc.stdout else ""
    if proc.returncode != 0:
        raise RuntimeError(f"{binary} {data} {weight} {threads}: exit {proc.returncode}")
    r = json.loads(out)
    # The driver's own VmHWM (ru_maxrss would start at this process's size).
    r["peak_mib"] = r["peak_kib"] / 1024
    r["cpu_s"] = usage.ru_utime + usage.ru_stime
    return r


def run(quick: bool = False) -> tuple[str, list[dict]]:
    out = ROOT / "bench-out"
    out.mkdir(exist_ok=True)
    new = _cargo_example(ROOT, ROOT / "target")
    old = _old_driver(out) if os.environ.get("MWT_BENCH_EXACT_OLD", "1") != "0" else None
    # The old solver is slow on clustered points: each old case gets this many seconds.
    old_timeout = float(os.environ.get("MWT_BENCH_EXACT_OLD_TIMEOUT", "1200"))
    rows: list[dict] = []
    prev: dict[tuple[str, int], dict] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, weight, data in _sets(quick, Path(tmp)):
            builds = [("old", old, 1)] if old is not None else []
            builds += [("new", new, 1), ("new", new, 2)]
            old_hash = None
            for build, binary, threads in builds:
                r = _run(binary, data, weight, threads, old_timeout if build == "old" else None)
                if "timeout" in r:
                    rows.append(
                        {
                            "set": name,
                            "weight": weight,
                            "build": build,
                            "threads": threads,
                            "total_s": f"> {r['timeout']:.0f} (stopped)",
                        }
                    )
                    print(f"  {name} {build} t={threads}: stopped after {r['timeout']:.0f} s")
                    continue
                r["total_s"] = r["seconds"]
                if build == "old":
                    old_hash = r["hash"]
                row = {
                    "set": name,
                    "weight": weight,
                    "n": r["n"],
                    "build": build,
                    "threads": threads,
                    "total_s": r["seconds"],
                    "cpu_s": r["cpu_s"],
                    **{p.removesuffix("_s"): r[p] for p in PHASES},
                    # After the faces: final sort, certificate check, weight.
                    "other": r.get("other_s", ""),
                    "peak_MiB": r["peak_mib"],
                    "KiB/pt": r["peak_mib"] * 1024 / r["n"],
                    "cand/n": r["candidate_edges"] / r["n"],
                    "optimal": r["optimal"],
                    "same_edges": "" if old_hash is None else r["hash"] == old_hash,
                    "load1": os.getloadavg()[0],
                }
                key = (build, threads)
                before = prev.get(key)
                for p in ("total_s", *PHASES):
                    col = "x/decade " + p.removesuffix("_s")
                    ok = before and name.startswith("uniform") and r["n"] == 10 * before["n"]
                    row[col] = (r[p] / before[p]) if ok and before[p] > 0 else ""
                if name.startswith("uniform") and weight == "euclidean":
                    prev[key] = r
                rows.append(row)
                with open(out / "exact_rows.jsonl", "a") as f:  # kept if a later case fails
                    f.write(json.dumps(row) + "\n")
                print(
                    f"  {name} {build} t={threads}: {r['seconds']:.2f} s, "
                    f"{r['peak_mib']:.0f} MiB, load {os.getloadavg()[0]:.1f}",
                    flush=True,
                )
    return f"Exact solver, before (old, {OLD_COMMIT}) and after issue 15 (new)", rows


if __name__ == "__main__":
    t0 = time.perf_counter()
    title, rows = run(quick="--quick" in sys.argv)
    print(title)
    for r in rows:
        print(r)
    print(f"({time.perf_counter() - t0:.0f} s)")
