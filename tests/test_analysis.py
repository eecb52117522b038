"""Analysis: summary tables and rendered reports over a real (small) study."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from runner_helpers import compose_study

import mwt
from mwt.analysis import summarize, write_report
from mwt.runner.study import run_study

STUDY = [
    "name=an",
    "solver=ga",
    "instance=uniform",
    "instance.n=14",
    "instance.seed=[1,2]",
    "repeats=3",
    "solver.generations=15",
    "solver.popsize=10",
    "+grid.Pc=[0.5,0.6]",
]


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Path:
    base = tmp_path_factory.mktemp("exp")
    summary = run_study(compose_study(base, STUDY))
    assert summary.failed == 0
    return base


def test_summary_matches_the_raw_runs(study: Path) -> None:
    df = mwt.load_runs("an", base=study)
    table = summarize(df)
    # 2 instances x 2 settings, 3 seeds each.
    assert len(table) == 4
    assert set(table["runs"]) == {3}
    assert "param.Pc" in table.columns and "param.popsize" not in table.columns
    for _, row in table.iterrows():
        sub = df[(df["instance_id"] == row["instance_id"]) & (df["param.Pc"] == row["param.Pc"])]
        w = sub["best_weight"].to_numpy()
        assert row["best"] == w.min()
        assert row["average"] == pytest.approx(w.mean())
        assert row["median"] == pytest.approx(np.median(w))
        assert row["std"] == pytest.approx(w.std(ddof=1))


def test_gap_to_optimum(study: Path) -> None:
    df = mwt.load_runs("an", base=study)
    # The optimum from the exact solver would be <= every run; use the best run as a stand-in
    # optimum and check the gap arithmetic against it.
    best = df.groupby("instance_sha256")["best_weight"].min().to_dict()
    table = summarize(df, optima=lambda sha, w: best[sha])
    assert (table["gap_best_pct"] >= 0).all()
    assert (table["gap_best_pct"] == 0).sum() >= 2  # the best setting of each instance
    row = table.iloc[0]
    assert row["gap_avg_pct"] == pytest.approx(100 * (row["average"] / row["optimum"] - 1))


def test_report_files(study: Path, tmp_path: Path) -> None:
    folder = write_report("an", base=study, out=tmp_path, optima=False)
    for name in (
        "tables/summary.csv",
        "tables/summary.md",
        "tables/summary.tex",
        "index.md",
        "index.html",
        "README.md",
        "figures/boxplot.png",
        "figures/boxplot.svg",
        "figures/convergence.png",
    ):
        assert (folder / name).stat().st_size > 0, name
    assert (folder / "figures" / "boxplot.png").read_bytes()[:4] == b"\x89PNG"
    assert "| instance | n |" in (folder / "tables" / "summary.md").read_text()


def test_empty_study_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(Exception, match="no-such-study|no runs|not found"):
        write_report("no-such-study", base=tmp_path, out=tmp_path)


def test_report_cli(study: Path, tmp_path: Path) -> None:
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "mwt.cli", "report", "an", "--base", str(study)]
    ok = subprocess.run([*cmd, "--out", str(tmp_path)], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "an" / "tables" / "summary.csv").exists()
    bad = subprocess.run(
        [sys.executable, "-m", "mwt.cli", "report", "missing", "--base", str(study)],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2
    assert "no study 'missing'" in bad.stderr


def test_best_settings_keeps_the_top_per_instance(study: Path) -> None:
    from mwt.analysis import best_settings

    table = summarize(mwt.load_runs("an", base=study))
    top = best_settings(table, top=1)
    assert len(top) == table["instance_id"].nunique()
    for _, row in top.iterrows():
        assert row["best"] == table[table["instance_id"] == row["instance_id"]]["best"].min()


def test_report_gaps_use_the_certified_optimum_of_generated_instances(study: Path, tmp_path: Path):
    import pandas as pd

    folder = write_report("an", base=study, out=tmp_path)  # optima solved from study.yaml
    table = pd.read_csv(folder / "tables" / "summary.csv")
    assert table["optimum"].notna().all()
    assert (table["gap_best_pct"] >= 0).all()  # the exact optimum is <= every GA run
    assert (study / "an" / "optima.csv").exists()  # cached in the study, not in instances/
    for sha, opt in zip(table["instance_sha256"], table["optimum"], strict=True):
        runs = mwt.load_runs("an", base=study)
        assert runs[runs["instance_sha256"] == sha]["best_weight"].min() >= opt - 1e-9


def test_gaps_survive_a_multirun_instance_sweep(tmp_path: Path) -> None:
    """Each job of `-m instance.seed=1,2` plans one instance; study.yaml keeps only the
    last job's config, so the report must read every job's config to find both."""
    import pandas as pd
    from runner_helpers import cli

    from mwt.analysis import gaps, study_plan

    args = ["-m", "name=sw", "solver=greedy", "instance=uniform", "instance.n=10"]
    done = cli(tmp_path, [*args, "instance.seed=1,2"])
    assert done.returncode == 0, done.stderr
    plan = study_plan("sw", tmp_path)
    assert len(plan.instances) == 2 and len(plan.runs) == 2
    df = gaps("sw", base=tmp_path)
    assert df["optimum"].notna().all() and (df["gap_pct"] >= -1e-9).all()
    folder = write_report("sw", base=tmp_path, out=tmp_path / "rep")
    table = pd.read_csv(folder / "tables" / "summary.csv")
    assert table["optimum"].notna().all() and len(table) == 2
