"""The ``mwt`` command, run as a subprocess: success paths and every bad-input path
(message on stderr naming what and where, exit code, no output file left behind)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap

import pytest

import mwt
from mwt import cli
from mwt.instances import load_instance, read_instance

TRIANGLE = "0 0\n1 0\n0 1\n"
SQUARE = "0 0\n1 0\n0 1\n1 1\n"


def run(*args: str, cwd) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "mwt.cli", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.fixture
def mwt_main(monkeypatch, capsys):
    """In-process ``mwt`` (same code as the console script, without the
    interpreter start-up); returns (exit code, stdout, stderr)."""

    def call(*args: str, cwd) -> tuple[int, str, str]:
        monkeypatch.chdir(cwd)
        try:
            code = cli.main(list(args))
        except SystemExit as exc:  # argparse usage errors
            code = int(exc.code)
        out = capsys.readouterr()
        return code, out.out, out.err

    return call


def test_generate_then_solve_with_plot_and_json(tmp_path):
    r = run(
        "instances",
        "generate",
        "uniform",
        "--n",
        "40",
        "--seed",
        "3",
        "--out",
        "u.txt",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    inst = read_instance(tmp_path / "u.txt")
    assert inst.n == 40 and inst.metadata["seed"] == 3

    args = ["solve", "u.txt", "--solver", "greedy", "--weight", "squared", "--plot", "g.png"]
    r = run(*args, "--json", "g.json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "valid     yes" in r.stdout
    doc = json.loads((tmp_path / "g.json").read_text())
    expected = mwt.solve(inst, "greedy", weight="squared")
    assert doc["weight"] == expected.weight
    assert doc["edges"] == expected.edges.tolist()
    assert (tmp_path / "g.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    # The JSON's edges feed `mwt validate` and `mwt draw --edges`.
    r = run("validate", "u.txt", "--edges", "g.json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "valid triangulation" in r.stdout
    r = run(
        "draw",
        "u.txt",
        "--edges",
        "g.json",
        "--highlight",
        "g.json",
        "--out",
        "d.png",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "d.png").stat().st_size > 1000


def test_solve_and_draw_a_committed_instance_by_id(tmp_path, mwt_main):
    code, out, err = mwt_main("solve", "LD40-1", "--solver", "delaunay", cwd=tmp_path)
    assert code == 0, err
    assert "LD40-1 (n=40" in out
    code, out, err = mwt_main("draw", "eil51", "--solver", "greedy", "--out", "e.png", cwd=tmp_path)
    assert code == 0, err
    assert (tmp_path / "e.png").read_bytes()[:4] == b"\x89PNG"


def test_instances_list(tmp_path, mwt_main):
    code, out, err = mwt_main("instances", "list", "--collection", "TSPLIB", cwd=tmp_path)
    assert code == 0, err
    assert "a280" in out and "LD40-1" not in out
    code, out, err = mwt_main("instances", "list", "--collection", "XX", cwd=tmp_path)
    assert code == 2 and "unknown collection 'XX'" in err


def test_dedupe_flag(tmp_path, mwt_main):
    (tmp_path / "dup.txt").write_text(SQUARE + "1 0\n")
    code, _, err = mwt_main("solve", "dup.txt", "--json", "o.json", cwd=tmp_path)
    assert code == 2 and "dup.txt:5" in err
    assert not (tmp_path / "o.json").exists()
    code, _, err = mwt_main("solve", "dup.txt", "--dedupe", "--json", "o.json", cwd=tmp_path)
    assert code == 0, err
    assert json.loads((tmp_path / "o.json").read_text())["n"] == 4


def test_a280_from_the_collection_needs_dedupe(tmp_path):
    r = run("solve", "a280", "--solver", "greedy", cwd=tmp_path)
    assert r.returncode == 2
    assert "duplicates" in r.stderr and "--dedupe" in r.stderr
    r = run("solve", "a280", "--solver", "greedy", "--dedupe", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "valid     yes" in r.stdout


TSP = "NAME : t\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : {ewt}\nNODE_COORD_SECTION\n"

BAD_INPUTS = [
    # (file name, content, extra args, exit code, stderr pattern)
    (
        "few.txt",
        "0 0\n1 1\n",
        [],
        2,
        r"few.txt: 2 point\(s\) found; a triangulation needs at least 3",
    ),
    ("line.txt", "0 0\n1 1\n2 2\n3 3\n", [], 2, r"line.txt: all 4 points are collinear"),
    (
        "dup.txt",
        SQUARE + "0 1\n",
        [],
        2,
        r"dup.txt:5: point \(0.0, 1.0\) duplicates the point at dup.txt:3",
    ),
    ("nan.txt", SQUARE + "nan 2\n", [], 2, r"nan.txt:5: non-finite coordinate"),
    ("inf.txt", "0 0\n-inf 1\n0 1\n", [], 2, r"inf.txt:2: non-finite coordinate"),
    ("big.txt", SQUARE + "1e200 1\n", [], 2, r"big.txt:5: coordinate \(1e\+200, 1.0\) is out of"),
    ("bad.txt", SQUARE + "1 two\n", [], 2, r"bad.txt:5: not a number: 'two'"),
    ("short.tsp", TSP.format(ewt="EUC_2D") + "1 0 0\n2 1 0\n", [], 2, r"short.tsp:7: truncated"),
    (
        "geo.tsp",
        TSP.format(ewt="GEO") + "1 0 0\n2 1 0\n3 0 1\n",
        [],
        2,
        r"geo.tsp:4: EDGE_WEIGHT_TYPE 'GEO'",
    ),
    ("cut.json", '{"points": [[0, 0], [1, 0],', [], 2, r"cut.json:1: invalid JSON"),
    ("ok.txt", SQUARE, ["--solver", "simplex"], 2, r"unknown solver 'simplex'; choose one of"),
    (
        "ok.txt",
        SQUARE,
        ["--weight", "cubic"],
        2,
        r"unknown weight 'cubic'; choose one of euclidean, squared",
    ),
    (
        "ok.txt",
        SQUARE,
        ["--param", "alpha=2"],
        2,
        r"unknown parameter\(s\) alpha for solver 'greedy'",
    ),
    ("ok.txt", SQUARE, ["--param", "alpha"], 2, r"--param 'alpha': expected NAME=VALUE"),
    ("missing.txt", None, [], 2, r"missing.txt: no such file, and unknown instance id"),
]


@pytest.mark.parametrize(("name", "content", "extra", "code", "pattern"), BAD_INPUTS)
def test_solve_bad_input(tmp_path, name, content, extra, code, pattern):
    if content is not None:
        (tmp_path / name).write_text(content)
    before = set(os.listdir(tmp_path))
    r = run("solve", name, *extra, "--plot", "out.png", "--json", "out.json", cwd=tmp_path)
    assert r.returncode == code, (r.stdout, r.stderr)
    assert r.stderr.startswith("mwt: error: ")
    assert re.search(pattern, r.stderr), r.stderr
    assert "Traceback" not in r.stderr
    assert set(os.listdir(tmp_path)) == before  # no output, no temporary file


@pytest.mark.parametrize(
    ("edges", "code", "pattern"),
    [
        (
            "0 1\n1 9\n",
            2,
            r"e.txt:2: edge \(1, 9\) references point 9, but the instance has points 0..3",
        ),
        ("0 1\nx y\n", 2, r"e.txt:2: point indices must be integers"),
        ("0 1\n1 2\n", 1, r"not a valid triangulation"),
    ],
)
def test_draw_and_validate_bad_edges(tmp_path, mwt_main, edges, code, pattern):
    (tmp_path / "sq.txt").write_text(SQUARE)
    (tmp_path / "e.txt").write_text(edges)
    r = run("validate", "sq.txt", "--edges", "e.txt", cwd=tmp_path)
    assert r.returncode == code, r.stderr
    assert re.search(pattern, r.stderr), r.stderr
    if code == 2:
        code, _, err = mwt_main(
            "draw", "sq.txt", "--edges", "e.txt", "--out", "o.png", cwd=tmp_path
        )
        assert code == 2
        assert re.search(pattern, err), err
    assert not (tmp_path / "o.png").exists()


def test_generate_errors_leave_no_file(tmp_path, mwt_main):
    cases = [
        (["hexagon", "--n", "10", "--seed", "1"], "unknown instance kind 'hexagon'"),
        (["uniform", "--n", "2", "--seed", "1"], "'n' must be an integer >= 3"),
        (["uniform", "--n", "10"], "needs parameter.*seed"),
        (["uniform", "--n", "10", "--seed", "1", "--param", "sigma=2"], "unknown parameter.*sigma"),
        (["levcopoulos", "--n", "30", "--seed", "1"], "unknown parameter.*seed"),
    ]
    for args, pattern in cases:
        code, _, err = mwt_main("instances", "generate", *args, "--out", "o.txt", cwd=tmp_path)
        assert code == 2, (args, err)
        assert re.search(pattern, err), err
        assert os.listdir(tmp_path) == []


def test_draw_needs_exactly_one_source(tmp_path, mwt_main):
    (tmp_path / "sq.txt").write_text(SQUARE)
    code, _, err = mwt_main("draw", "sq.txt", "--out", "o.png", cwd=tmp_path)
    assert code == 2
    assert "exactly one of --solver NAME or --edges FILE" in err
    assert not (tmp_path / "o.png").exists()


def test_bad_arguments_exit_2(tmp_path, mwt_main):
    r = run("solve", cwd=tmp_path)
    assert r.returncode == 2 and "usage" in r.stderr
    args = ("instances", "generate", "uniform", "--n", "ten", "--out", "o.txt")
    code, _, err = mwt_main(*args, cwd=tmp_path)
    assert code == 2 and "invalid int value" in err


def test_run_and_tune_forward_the_rest_of_the_line(tmp_path, monkeypatch, capsys):
    pkg = tmp_path / "fakerunner"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "app.py").write_text(
        textwrap.dedent(
            """
            SEEN = []
            def main(argv):
                SEEN.append(list(argv))
                return 7
            """
        )
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setitem(cli.FORWARDED, "run", ("fakerunner.app", "a fake runner"))
    assert cli.main(["run", "experiment=x", "--multirun"]) == 7
    import fakerunner.app

    assert fakerunner.app.SEEN == [["experiment=x", "--multirun"]]

    monkeypatch.setitem(cli.FORWARDED, "tune", ("mwt.no_such_tuner.app", "the tuner"))
    assert cli.main(["tune", "study=y"]) == 1
    err = capsys.readouterr().err
    assert "'mwt tune' needs the tuner (mwt.no_such_tuner.app)" in err


def test_a280_file_and_instance_agree(tmp_path, mwt_main):
    inst = load_instance("a280", dedupe=True)
    args = ("solve", "a280", "--dedupe", "--solver", "delaunay", "--json", "a.json")
    code, _, err = mwt_main(*args, cwd=tmp_path)
    assert code == 0, err
    assert json.loads((tmp_path / "a.json").read_text())["instance_sha256"] == inst.sha256
