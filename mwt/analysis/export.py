"""Exports of a study: the tidy run table, long traces, edges and IOHprofiler files.

- :func:`run_table`: one row per run, every record field except the edge list
  and the trace, nested fields (params, info, problems, versions) as JSON
  text, so the table writes to Parquet and CSV as it is (``mwt.load_runs``
  keeps ``edges`` as ``int32[m, 2]`` arrays, which Parquet cannot hold).
- :func:`trace_table`: the traces in long format, one row per run and iteration.
- :func:`edge_table`: the edge lists in long format (``key, u, v``).
- :func:`write_iohprofiler`: the IOHprofiler format that IOHanalyzer reads,
  written exactly as the ``ioh`` package (IOHexperimenter) writes it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from mwt.analysis.labels import add_setting, is_reference, natural_sorted, setting_label
from mwt.atomic import atomic_write_text

FORMATS = ("parquet", "csv", "iohprofiler")

#: The ioh (IOHexperimenter) release whose file layout :func:`write_iohprofiler`
#: reproduces; tests/test_export.py compares our files with what it writes.
IOH_VERSION = "0.4.2"

_NESTED = ("params", "info", "problems", "versions")


def _json(v: Any) -> str | None:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return None
    return json.dumps(
        v, sort_keys=True, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o)
    )


def run_table(df: pd.DataFrame) -> pd.DataFrame:
    """The runs of ``df`` (``mwt.load_runs``) as a flat table Parquet and CSV accept.

    Drops ``edges`` and ``trace`` (see :func:`edge_table`, :func:`trace_table`);
    nested fields become JSON text; a ``param.*`` column whose values mix types
    (a number for one solver, text for another) becomes text.
    """
    out = df.drop(columns=[c for c in ("edges", "trace") if c in df.columns]).copy()
    for c in out.columns:
        if c in _NESTED or out[c].map(lambda v: isinstance(v, dict | list)).any():
            out[c] = out[c].map(_json)
        elif out[c].dtype == object:
            kinds = {type(v) for v in out[c] if v is not None and not _nan(v)}
            if len(kinds) > 1 and not kinds <= {int, float}:
                out[c] = out[c].map(lambda v: None if v is None or _nan(v) else str(v))
    return out


def _nan(v: Any) -> bool:
    return isinstance(v, float) and math.isnan(v)


def trace_table(df: pd.DataFrame) -> pd.DataFrame:
    """The traces in long format: ``key, instance_id, solver, seed, step`` (0-based
    row of the trace) and one column per trace series (``iteration, evaluations,
    seconds, best, ...``; a series a solver does not record is empty)."""
    frames = []
    for rec in df[["key", "instance_id", "solver", "seed", "trace"]].itertuples(index=False):
        trace = rec.trace
        if not isinstance(trace, dict) or not trace:
            continue
        length = min(len(v) for v in trace.values())
        cols = {k: np.asarray(v)[:length] for k, v in trace.items()}
        f = pd.DataFrame(cols)
        f.insert(0, "step", np.arange(length))
        f.insert(0, "seed", rec.seed)
        f.insert(0, "solver", rec.solver)
        f.insert(0, "instance_id", rec.instance_id)
        f.insert(0, "key", rec.key)
        frames.append(f)
    if not frames:
        return pd.DataFrame(columns=["key", "instance_id", "solver", "seed", "step"])
    return pd.concat(frames, ignore_index=True)


def edge_table(df: pd.DataFrame) -> pd.DataFrame:
    """The edge list of every run, long format: ``key, u, v`` (``u < v``)."""
    keys, us, vs = [], [], []
    for key, edges in zip(df["key"], df["edges"], strict=True):
        e = np.asarray(edges, dtype=np.int32).reshape(-1, 2)
        keys.append(np.full(len(e), key, dtype=object))
        us.append(e[:, 0])
        vs.append(e[:, 1])
    if not keys:
        return pd.DataFrame(columns=["key", "u", "v"])
    return pd.DataFrame(
        {"key": np.concatenate(keys), "u": np.concatenate(us), "v": np.concatenate(vs)}
    )


# --- IOHprofiler ----------------------------------------------------------------------


def _improvements(trace: dict) -> tuple[np.ndarray, np.ndarray] | None:
    best = trace.get("best")
    evals = trace.get("evaluations")
    if best is None or evals is None or len(best) == 0 or len(evals) != len(best):
        return None
    best = np.minimum.accumulate(np.asarray(best, dtype=float))
    evals = np.asarray(evals, dtype=np.int64)
    keep = np.ones(len(best), dtype=bool)
    keep[1:] = best[1:] < best[:-1]
    return evals[keep], best[keep]


def _safe(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name)


def write_iohprofiler(df: pd.DataFrame, folder: str | Path, *, suite: str = "mwt") -> list[Path]:
    """Write the runs of ``df`` in the IOHprofiler format (ioh's ``Analyzer``
    logger layout, which IOHanalyzer reads; one folder per algorithm):

    ``<folder>/<algorithm>/IOHprofiler_f<fid>_<function>.json`` and
    ``<folder>/<algorithm>/data_f<fid>_<function>/IOHprofiler_f<fid>_DIM<n>.dat``.

    A *function* is an instance under one weight (``fid`` numbers them in
    natural order, ``MWT_<instance>_<weight>``), its *dimension* the number of
    points; an *algorithm* is a solver setting (``<solver>_<label>``). Each
    run is a block of the ``.dat`` file: the header ``evaluations raw_y``,
    then one line per improvement of the best-so-far weight (minimised), at
    the cumulative evaluation count of the iteration that found it (the
    traces are per iteration, so an improvement is dated to the end of its
    iteration), and a last line at the run's final evaluation, as ioh closes a
    run (ioh prints that evaluation's own value, a trace only the best so
    far). Runs without a trace with evaluations are skipped.
    Returns the JSON files written.
    """
    folder = Path(folder)
    ok = df[df["status"] == "ok"] if "status" in df else df
    ok = ok[~ok["solver"].map(lambda s: is_reference(str(s)))]
    if ok.empty:
        return []
    ok = add_setting(ok) if "setting" not in ok else ok
    functions = natural_sorted(
        {(str(i), str(w)) for i, w in zip(ok["instance_id"], ok["weight"], strict=True)}
    )
    fids = {f: k + 1 for k, f in enumerate(functions)}
    params = [c for c in ok.columns if c.startswith("param.")]
    written: list[Path] = []
    for (solver, label), runs in ok.groupby(["solver", "setting"], sort=False):
        algorithm = _safe(f"{solver}_{label}" if label != solver else str(solver))
        info = setting_label(runs.iloc[0], [p for p in params if runs[p].notna().all()])
        for (iid, weight), sub in runs.groupby(["instance_id", "weight"], sort=False):
            fid = fids[(str(iid), str(weight))]
            fname = _safe(f"MWT_{iid}_{weight}")
            dim = int(sub["n"].iloc[0])
            rel = f"data_f{fid}_{fname}/IOHprofiler_f{fid}_DIM{dim}.dat"
            lines: list[str] = []
            meta_runs = []
            for rec in sub.sort_values("seed", kind="stable").itertuples(index=False):
                imp = _improvements(rec.trace) if isinstance(rec.trace, dict) else None
                if imp is None:
                    continue
                evals, best = imp
                total = int(max(int(rec.evaluations or 0), int(evals[-1])))
                lines.append("evaluations raw_y")
                lines += [f"{e} {b:.10f}" for e, b in zip(evals, best, strict=True)]
                if total > evals[-1]:  # ioh closes a run with its last evaluation
                    lines.append(f"{total} {best[-1]:.10f}")
                meta_runs.append(
                    {
                        "instance": 1,
                        "evals": total,
                        "best": {"evals": int(evals[-1]), "y": float(best[-1])},
                    }
                )
            if not meta_runs:
                continue
            base = folder / algorithm
            atomic_write_text(base / rel, "\n".join(lines) + "\n")
            meta = _ioh_json(suite, fid, fname, str(algorithm), info, dim, rel, meta_runs)
            path = base / f"IOHprofiler_f{fid}_{fname}.json"
            atomic_write_text(path, meta)
            written.append(path)
    return written


def _ioh_json(
    suite: str,
    fid: int,
    fname: str,
    algorithm: str,
    info: str,
    dim: int,
    rel: str,
    runs: list[dict[str, Any]],
) -> str:
    """The JSON meta file, laid out line by line as ioh writes it."""
    run_lines = ",\n".join(
        "\t\t\t"
        + json.dumps(
            {
                "instance": r["instance"],
                "evals": r["evals"],
                "best": {"evals": r["best"]["evals"], "y": r["best"]["y"], "x": []},
            },
            separators=(", ", ": "),
        )
        for r in runs
    )
    return (
        "{\n"
        f'\t"version": "{IOH_VERSION}", \n'
        f'\t"suite": {json.dumps(suite)}, \n'
        f'\t"function_id": {fid}, \n'
        f'\t"function_name": {json.dumps(fname)}, \n'
        '\t"maximization": false, \n'
        f'\t"algorithm": {{"name": {json.dumps(algorithm)}, "info": {json.dumps(info)}}},\n'
        '\t"attributes": ["evaluations", "raw_y"],\n'
        '\t"scenarios": [\n'
        f'\t\t{{"dimension": {dim},\n'
        f'\t\t"path": {json.dumps(rel)},\n'
        '\t\t"runs": [\n'
        f"{run_lines}\n"
        "\t\t]}\n"
        "\t]\n"
        "}"
    )


def export(
    name: str,
    *,
    fmt: str = "parquet",
    base: str | Path | None = None,
    out: str | Path | None = None,
    edges: bool = False,
) -> list[Path]:
    """Export study ``name``: ``fmt`` ``parquet`` or ``csv`` writes ``runs.<ext>``
    (:func:`run_table`) and ``traces.<ext>`` (:func:`trace_table`), with
    ``edges`` also ``edges.<ext>``; ``iohprofiler`` writes
    :func:`write_iohprofiler` files. Default folder ``exports/<name>/<fmt>/``.
    Returns the files written."""
    from mwt.store import experiments_base, load_runs

    if fmt not in FORMATS:
        raise ValueError(f"--format {fmt!r}: choose one of {', '.join(FORMATS)}")
    root = experiments_base(None if base is None else str(base))
    df = load_runs(name, base=root)
    if df.empty:
        raise ValueError(f"study {name!r} has no run records to export")
    folder = Path(out) if out is not None else Path("exports") / name / fmt
    folder.mkdir(parents=True, exist_ok=True)
    if fmt == "iohprofiler":
        return write_iohprofiler(df, folder, suite=name)
    tables = {"runs": run_table(df), "traces": trace_table(df)}
    if edges:
        tables["edges"] = edge_table(df)
    written = []
    for stem, t in tables.items():
        path = folder / f"{stem}.{fmt}"
        tmp = path.with_name(f".{path.name}.tmp")
        if fmt == "parquet":
            t.to_parquet(tmp, index=False)
        else:
            t.to_csv(tmp, index=False)
        tmp.replace(path)
        written.append(path)
    return written
