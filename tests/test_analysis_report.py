"""The rendered report of an ACO-shaped study: every table recomputed from the raw
records by an independent path (a plain groupby) must equal the CSV; figures are
real images; partial, empty and unknown studies."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from PIL import Image

import mwt
from benches.bench_report import synthesise
from mwt.analysis import write_report
from mwt.optima import read_optima

ROOT = Path(__file__).resolve().parents[1]

SHAPE = [
    "+experiment=dorzan2012",
    "name=syn",
    "instance.ids=[LD40-1,LD40-2,LD80-1]",
    "repeats=6",
    "solver.cycles=60",
    "grid.rho=[0.1,0.5]",
]


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    base = tmp_path_factory.mktemp("exp")
    name, written = synthesise(base, SHAPE)
    assert name == "syn" and written == 3 * 8 * 6 + 3 * 3  # + greedy, Delaunay, exact
    out = tmp_path_factory.mktemp("rep")
    write_report("syn", base=base, out=out)
    return base, out / "syn"


def _runs(base: Path) -> pd.DataFrame:
    df = mwt.load_runs("syn", base=base)
    return df[df["solver"] == "aco"]


def _optima(df: pd.DataFrame) -> pd.Series:
    cache = read_optima()
    return pd.Series(
        [cache[(s, w)] for s, w in zip(df["instance_sha256"], df["weight"], strict=True)],
        index=df.index,
    )


def test_summary_csv_equals_a_plain_groupby(study: tuple[Path, Path]) -> None:
    base, folder = study
    runs = _runs(base)
    got = pd.read_csv(folder / "tables" / "summary.csv")
    got = got[got["solver"] == "aco"]
    keys = ["instance_id", "param.beta", "param.rho", "param.elitist"]
    want = runs.groupby(keys)["best_weight"].agg(["size", "mean", "median", "min", "max", "std"])
    assert len(got) == len(want) == 3 * 8
    for _, row in got.iterrows():
        w = want.loc[
            (row["instance_id"], row["param.beta"], row["param.rho"], row["param.elitist"])
        ]
        assert row["runs"] == w["size"] == row["planned"] == 6
        assert row["average"] == pytest.approx(w["mean"], rel=1e-12)
        assert row["median"] == pytest.approx(w["median"], rel=1e-12)
        assert row["best"] == w["min"] and row["worst"] == w["max"]
        assert row["std"] == pytest.approx(w["std"], rel=1e-9)
    opt = dict(zip(runs["instance_id"], _optima(runs), strict=True))
    gap = 100 * (got["best"] - got["instance_id"].map(opt)) / got["instance_id"].map(opt)
    assert np.allclose(got["gap_best_pct"], gap)


def test_best_settings_and_table_v_follow_the_papers_rule(study: tuple[Path, Path]) -> None:
    base, folder = study
    runs = _runs(base)
    per = runs.groupby(["instance_id", "param.beta", "param.rho", "param.elitist"])
    best = per["best_weight"].min().rename("best").reset_index()
    rows = []
    for _, g in best.groupby("instance_id"):
        cut = g["best"].sort_values().iloc[3]
        rows.append(g[g["best"] <= cut])  # the four best by Best, ties at the 4th kept
    want = pd.concat(rows)
    tables = sorted((folder / "tables").glob("table*_best_n*.csv"))
    assert [p.name for p in tables] == ["table1_best_n40.csv", "table2_best_n80.csv"]
    got = pd.concat([pd.read_csv(p) for p in tables])
    assert len(got) == len(want)
    assert sorted(zip(got["instance_id"], got["best"], strict=True)) == sorted(
        zip(want["instance_id"], want["best"], strict=True)
    )
    shares = pd.read_csv(folder / "tables" / "table5_shares_by_best.csv")
    beta = shares[shares["parameter"] == "beta"].set_index("value")["share_pct"]
    beta.index = beta.index.astype(float)  # the value column mixes numbers and bools
    for value, count in want["param.beta"].value_counts().items():
        assert beta[float(value)] == pytest.approx(100 * count / len(want))
    assert (folder / "tables" / "table5_shares_by_average.csv").exists()


def test_table_vi_uses_the_baseline_runs_and_the_optimum(study: tuple[Path, Path]) -> None:
    base, folder = study
    df = mwt.load_runs("syn", base=base)
    t = pd.read_csv(folder / "tables" / "table6_references.csv").set_index("instance_id")
    for iid, g in df.groupby("instance_id"):
        by = g.groupby("solver")["best_weight"].min()
        assert t.loc[iid, "delaunay"] == by["delaunay"]
        assert t.loc[iid, "greedy"] == by["greedy"]
        assert t.loc[iid, "aco"] == by["aco"]
        assert t.loc[iid, "optimum"] == pytest.approx(by["exact"], rel=1e-12)
        assert t.loc[iid, "gap_aco_pct"] >= 0
    assert list(t.index) == ["LD40-1", "LD40-2", "LD80-1"]  # natural order


def test_report_files_figures_and_html(study: tuple[Path, Path]) -> None:
    _, folder = study
    md = (folder / "index.md").read_text()
    for heading in ("Best settings per instance", "Table VI", "Statistics", "Anytime", "Box"):
        assert heading in md
    html = (folder / "index.html").read_text()
    assert "<img src='data:image/png;base64," in html and "src='figures/" not in html
    tex = (folder / "tables" / "table6_references.tex").read_text()
    assert "\\toprule" in tex and "\\bottomrule" in tex
    for stem in ("boxplot", "convergence", "ecdf", "cd_diagram"):
        png, svg = folder / "figures" / f"{stem}.png", folder / "figures" / f"{stem}.svg"
        with Image.open(png) as im:
            w, h = im.size
            assert w > 300 and h > 150, stem
            assert len(np.unique(np.asarray(im.convert("L")))) > 10, f"{stem} looks blank"
        assert svg.read_text().lstrip().startswith("<?xml") and svg.stat().st_size > 5000
    with Image.open(folder / "figures" / "boxplot.png") as im:
        assert im.size[0] > im.size[1]  # three panels side by side


def test_ert_and_statistics_tables(study: tuple[Path, Path]) -> None:
    _, folder = study
    ert = pd.read_csv(folder / "tables" / "ert_long.csv")
    assert set(ert["target_pct"]) == {5.0, 1.0, 0.1, 0.0}
    assert (ert["success_rate"].between(0, 1)).all()
    done = ert[ert["successes"] == ert["runs"]]
    assert (done["ert_evaluations"] <= 60 * 50).all()
    pc = pd.read_csv(folder / "tables" / "paired_tests.csv")
    assert len(pc) == 3 * 7 and pc["p_holm"].ge(pc["p"]).all()
    ranks = pd.read_csv(folder / "tables" / "friedman_ranks.csv")
    assert len(ranks) == 8 and ranks["mean_rank"].is_monotonic_increasing


def test_where_filter_and_partial_study(tmp_path: Path) -> None:
    base = tmp_path / "exp"
    synthesise(base, [*SHAPE, "name=part", "instance.ids=[LD40-1,LD40-2]"], skip=0.3, seed=3)
    folder = write_report("part", base=base, out=tmp_path / "rep")
    md = (folder / "index.md").read_text()
    assert "not run yet" in md and "Missing runs" in md
    summary = pd.read_csv(folder / "tables" / "summary.csv")
    short = summary[summary["runs"] < summary["planned"]]
    assert len(short) and "*" in (folder / "tables" / "summary.md").read_text()
    missing = pd.read_csv(folder / "tables" / "missing.csv")
    assert missing["missing_runs"].sum() == (summary["planned"] - summary["runs"]).sum()
    sub = write_report("part", base=base, out=tmp_path / "rep", where="beta == 5")
    assert sub == tmp_path / "rep" / "part" / "beta=5"
    t = pd.read_csv(sub / "tables" / "summary.csv")
    # beta no longer varies: settings are rho-elit, 4 per instance
    assert "param.beta" not in t and (t["solver"] == "aco").sum() == 2 * 4
    with pytest.raises(ValueError, match="gamma"):
        write_report("part", base=base, out=tmp_path / "rep", where="gamma == 1")
    named = write_report("part", base=base, out=tmp_path / "rep", where="beta == 5", label="b5")
    assert named == tmp_path / "rep" / "part" / "b5" and (named / "index.md").is_file()
    for bad, words in (("../up", "folder name"), ("b 5", "folder name")):
        with pytest.raises(ValueError, match=words):
            write_report("part", base=base, out=tmp_path / "rep", where="beta == 5", label=bad)
    with pytest.raises(ValueError, match="give --where"):
        write_report("part", base=base, out=tmp_path / "rep", label="b5")


def test_cli_errors_exit_2(tmp_path: Path) -> None:
    (tmp_path / "empty" / "runs").mkdir(parents=True)
    cmd = [sys.executable, "-m", "mwt.cli", "report"]
    for name, words in (("missing", "no study 'missing'"), ("empty", "no run records")):
        p = subprocess.run(
            [*cmd, name, "--base", str(tmp_path), "--out", str(tmp_path / "r")],
            capture_output=True,
            text=True,
            cwd=ROOT,
        )
        assert p.returncode == 2, p.stderr
        assert words in p.stderr
    help_text = subprocess.run([*cmd, "--help"], capture_output=True, text=True, cwd=ROOT).stdout
    assert "$MWT_EXPERIMENTS" in help_text


def test_report_does_not_touch_committed_files(study: tuple[Path, Path]) -> None:
    status = subprocess.run(
        # Committed files only: a developer's own untracked reports are not the test's.
        ["git", "status", "--porcelain", "--untracked-files=no", "instances", "reports"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert status.stdout.strip() == ""
