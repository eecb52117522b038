"""Exports: the run table in Parquet and CSV, long traces and edges, and IOHprofiler
files laid out exactly as the ioh package (IOHexperimenter) writes them."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import mwt
from benches.bench_report import synthesise
from mwt.analysis.export import edge_table, run_table, trace_table, write_iohprofiler

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Path:
    base = tmp_path_factory.mktemp("exp")
    synthesise(
        base,
        ["+experiment=dorzan2012_smoke", "name=ex", "instance.ids=[LD40-1]", "solver.cycles=20"],
    )
    return base


def test_load_runs_table_goes_to_parquet_and_csv(study: Path, tmp_path: Path) -> None:
    df = mwt.load_runs("ex", base=study)
    with pytest.raises(Exception):  # noqa: B017 - the reason for run_table: 2-D edge arrays
        df.to_parquet(tmp_path / "raw.parquet")
    t = run_table(df)
    assert "edges" not in t and "trace" not in t
    t.to_parquet(tmp_path / "runs.parquet")
    back = pd.read_parquet(tmp_path / "runs.parquet")
    assert len(back) == len(df) and set(back["key"]) == set(df["key"])
    assert json.loads(back["params"].iloc[0]) == df["params"].iloc[0]
    assert np.allclose(back["best_weight"], df["best_weight"])
    t.to_csv(tmp_path / "runs.csv", index=False)
    assert len(pd.read_csv(tmp_path / "runs.csv")) == len(df)


def test_traces_and_edges_long_format(study: Path) -> None:
    df = mwt.load_runs("ex", base=study)
    tr = trace_table(df)
    aco = df[df["solver"] == "aco"]
    assert (tr[tr["solver"] == "aco"].groupby("key").size() == 20).all()
    one = aco.iloc[0]
    rows = tr[tr["key"] == one["key"]]
    assert np.array_equal(rows["best"].to_numpy(), one["trace"]["best"])
    assert list(rows["iteration"]) == list(range(1, 21))
    e = edge_table(df)
    assert len(e) == sum(len(x) for x in df["edges"]) and (e["u"] < e["v"]).all()


def test_cli_export_formats(study: Path, tmp_path: Path) -> None:
    for fmt in ("parquet", "csv", "iohprofiler"):
        out = tmp_path / fmt
        p = subprocess.run(
            [
                sys.executable,
                "-m",
                "mwt.cli",
                "export",
                "ex",
                "--base",
                str(study),
                "--format",
                fmt,
                "--out",
                str(out),
                "--edges",
            ],
            capture_output=True,
            text=True,
            cwd=ROOT,
        )
        assert p.returncode == 0, p.stderr
        assert any(out.rglob("*")), fmt
    assert (tmp_path / "parquet" / "edges.parquet").exists()
    bad = subprocess.run(
        [sys.executable, "-m", "mwt.cli", "export", "ex", "--base", str(study), "--format", "xls"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert bad.returncode == 2 and "parquet, csv, iohprofiler" in bad.stderr


def _ioh_reference(tmp: Path, name: str, dim: int, runs: list[list[float]]) -> Path:
    """What ioh's Analyzer writes when an optimiser evaluates ``runs`` (the f value of
    each evaluation, in order) on a problem called ``name``."""
    ioh = pytest.importorskip("ioh")
    values = iter([])

    def f(_x: object) -> float:
        return next(values)

    ioh.wrap_problem(
        f,
        name=name,
        problem_class=ioh.ProblemClass.INTEGER,
        dimension=dim,
        lb=0,
        ub=1,
        optimization_type=ioh.OptimizationType.MIN,
    )
    problem = ioh.get_problem(name, dimension=dim, problem_class=ioh.ProblemClass.INTEGER)
    logger = ioh.logger.Analyzer(root=str(tmp), folder_name="ioh", algorithm_name="alg")
    problem.attach_logger(logger)
    for evals in runs:
        values = iter(evals)
        for _ in evals:
            problem(np.zeros(dim, dtype=int))
        problem.reset()
    logger.close()
    return tmp / "ioh"


def test_iohprofiler_layout_matches_ioh(tmp_path: Path) -> None:
    # Two runs with per-iteration traces; improvements at evaluations 1, 3, 10 and 1, 4;
    # the second run's last evaluation (6) closes it.
    traces = [
        {"evaluations": np.array([1, 3, 6, 10]), "best": np.array([10.0, 9.0, 9.0, 7.25])},
        {"evaluations": np.array([1, 4, 6]), "best": np.array([8.5, 6.0, 6.0])},
    ]
    df = pd.DataFrame(
        {
            "status": "ok",
            "solver": "aco",
            "setting": "5-0.25-1",
            "instance_id": "LD40-1",
            "weight": "squared",
            "n": 40,
            "seed": [0, 1],
            "trace": traces,
            "evaluations": [10, 6],
            "param.beta": 5.0,
        }
    )
    ours = write_iohprofiler(df, tmp_path / "ours", suite="unknown_suite")
    assert len(ours) == 1
    # The same runs evaluation by evaluation: worse values between the improvements.
    seq = [[10, 11, 9, 12, 12, 12, 12, 12, 12, 7.25], [8.5, 9, 9, 6, 7, 6]]
    ref = _ioh_reference(tmp_path, "MWT_LD40-1_squared", 40, seq)
    ref_json = next(ref.glob("IOHprofiler_f*_MWT_LD40-1_squared.json"))
    fid_ref = json.loads(ref_json.read_text())["function_id"]
    mine = json.loads(ours[0].read_text())
    theirs = json.loads(ref_json.read_text())
    assert ours[0].name == "IOHprofiler_f1_MWT_LD40-1_squared.json"
    assert ref_json.name == f"IOHprofiler_f{fid_ref}_MWT_LD40-1_squared.json"
    assert list(mine) == list(theirs)  # same keys in the same order
    for k in ("version", "suite", "function_name", "maximization", "attributes"):
        assert mine[k] == theirs[k], k
    (sm,), (st,) = mine["scenarios"], theirs["scenarios"]
    assert list(sm) == list(st) and sm["dimension"] == st["dimension"] == 40
    assert sm["path"] == "data_f1_MWT_LD40-1_squared/IOHprofiler_f1_DIM40.dat"
    assert st["path"] == f"data_f{fid_ref}_MWT_LD40-1_squared/IOHprofiler_f{fid_ref}_DIM40.dat"
    for a, b in zip(sm["runs"], st["runs"], strict=True):
        assert list(a) == list(b) and list(a["best"]) == list(b["best"])
        assert (a["instance"], a["evals"], a["best"]["evals"]) == (
            b["instance"],
            b["evals"],
            b["best"]["evals"],
        )
        assert a["best"]["y"] == pytest.approx(b["best"]["y"])
    dat_mine = (ours[0].parent / sm["path"]).read_text()
    dat_theirs = (ref / st["path"]).read_text()
    assert dat_mine == dat_theirs
    assert dat_mine.splitlines()[:4] == [
        "evaluations raw_y",
        "1 10.0000000000",
        "3 9.0000000000",
        "10 7.2500000000",
    ]
