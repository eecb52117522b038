"""Benchmark driver: runs every ``benches/bench_*.py`` module's ``run()`` and
writes one results table (markdown) per module into ``--out/results.md``.

Each module exposes ``run(quick: bool) -> tuple[str, list[dict]]``: a section
title and rows (one dict per measured case, same keys in every row), or a
list of such pairs for a module that measures several tables. Rows
may carry a ``target`` and a ``met`` column. Benchmarks are measurements,
never pass/fail tests.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import platform
import time
from pathlib import Path

import benches


def _table(rows: list[dict]) -> str:
    if not rows:
        return "(no rows)\n"
    keys = list(rows[0])
    out = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    for r in rows:
        out.append("| " + " | ".join(_fmt(r.get(k, "")) for k in keys) + " |")
    return "\n".join(out) + "\n"


def _fmt(v: object) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import os

    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default="bench-out")
    ap.add_argument("--only", default="", help="comma-separated module names (e.g. bench_aco)")
    ap.add_argument("--quick", action="store_true", help="smaller sizes, for a smoke check")
    args = ap.parse_args()
    only = {s for s in args.only.split(",") if s}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    parts = [f"# mwt benchmarks\n\nMachine: {_machine()}  \nDate: {time.strftime('%Y-%m-%d')}\n"]
    for mod in sorted(m.name for m in pkgutil.iter_modules(benches.__path__)):
        if not mod.startswith("bench_") or (only and mod not in only):
            continue
        m = importlib.import_module(f"benches.{mod}")
        print(f"== {mod}", flush=True)
        t0 = time.perf_counter()
        result = m.run(quick=args.quick)
        tables = result if isinstance(result, list) else [result]
        for title, rows in tables:
            section = f"\n## {title}\n\n{_table(rows)}\n"
            print(section, flush=True)
            parts.append(section)
        parts.append(f"({time.perf_counter() - t0:.1f} s)\n")
    (out / "results.md").write_text("".join(parts))
    print(f"wrote {out / 'results.md'}")


if __name__ == "__main__":
    main()
