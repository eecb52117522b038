"""Edge cases of the inputs and the commands found by the audit of issue 16:
each fails cleanly (a message naming the problem, exit 2 for a user error)."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from runner_helpers import ROOT, cli, record_files

import mwt
from mwt import cli as mwt_cli

SQUARE = "0 0\n1 0\n0 1\n1 1\n"


def run(*args: str, cwd, **kw) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, "-m", "mwt.cli", *args]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120, **kw)


# --- solver inputs ---------------------------------------------------------------


def test_the_ga_refuses_a_size_it_cannot_hold_before_allocating():
    pts = np.random.default_rng(0).random((100_000, 2))
    with pytest.raises(ValueError, match=r"needs about 2\d\d\.\d GiB of memory") as e:
        mwt.solve(pts, "ga", seed=0)
    assert "limit 4.0 GiB" in str(e.value) and "use at most n = " in str(e.value)


QUICK = {"aco": {"cycles": 1, "ants": 1}, "ga": {"generations": 1, "popsize": 2}}


@pytest.mark.parametrize("seed", [1.5, 2.0, "3", -1, 2**64, True])
@pytest.mark.parametrize("solver", ["aco", "ga"])
def test_a_seed_that_is_not_a_non_negative_integer_is_refused(seed, solver):
    pts = np.random.default_rng(0).random((8, 2))
    with pytest.raises(ValueError, match=r"seed must be an integer in \[0, 2\*\*64\)"):
        mwt.solve(pts, solver, seed=seed, **QUICK[solver])


def test_a_numpy_integer_seed_is_the_int_it_holds():
    pts = np.random.default_rng(0).random((8, 2))
    r = mwt.solve(pts, "aco", seed=np.int64(3), cycles=2, ants=2)
    assert r.seed == 3 and type(r.seed) is int


def test_a_huge_seed_is_quoted_in_scientific_notation():
    pts = np.random.default_rng(0).random((8, 2))
    with pytest.raises(ValueError, match=r"got 1\.000e\+300$"):
        mwt.solve(pts, "aco", seed=10**300, cycles=1, ants=1)


def test_a_huge_coordinate_is_quoted_in_scientific_notation():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1e300]])
    with pytest.raises(ValueError, match=r"point 2 at \(0, 1e300\)") as e:
        mwt.solve(pts, "greedy")
    assert len(str(e.value)) < 250


# --- files and commands ------------------------------------------------------------


@pytest.mark.parametrize("suffix", ["txt", "csv"])
def test_a_utf8_byte_order_mark_is_accepted(tmp_path, suffix):
    text = SQUARE if suffix == "txt" else "x,y\n" + SQUARE.replace(" ", ",")
    path = tmp_path / f"bom.{suffix}"
    path.write_bytes(b"\xef\xbb\xbf" + text.encode())
    r = run("solve", path.name, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "edges     5" in r.stdout


def test_an_edge_file_with_a_byte_order_mark_is_accepted(tmp_path):
    (tmp_path / "sq.txt").write_text(SQUARE)
    (tmp_path / "e.txt").write_bytes(b"\xef\xbb\xbf0 1\n1 3\n3 2\n2 0\n0 3\n")
    r = run("validate", "sq.txt", "--edges", "e.txt", cwd=tmp_path)
    assert r.returncode == 0 and "valid triangulation" in r.stdout, r.stderr


def test_json_output_at_an_existing_folder_names_it_and_exits_2(tmp_path):
    (tmp_path / "sq.txt").write_text(SQUARE)
    (tmp_path / "out").mkdir()
    r = run("solve", "sq.txt", "--json", "out", cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("mwt: error: out: is a folder; give a file name"), r.stderr
    assert ".tmp" not in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out", "sq.txt"]
    assert list((tmp_path / "out").iterdir()) == []


def test_generate_into_an_existing_folder_names_it_and_exits_2(tmp_path):
    (tmp_path / "out.txt").mkdir()
    r = run(
        "instances",
        "generate",
        "uniform",
        "--n",
        "5",
        "--seed",
        "1",
        "--out",
        "out.txt",
        cwd=tmp_path,
    )
    assert r.returncode == 2 and r.stderr == "mwt: error: out.txt: is a folder; give a file name\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_instances_list_into_a_closed_pipe_exits_quietly():
    # `mwt instances list | head`, with the reader gone before the first write
    read, write = os.pipe()
    os.close(read)
    try:
        r = subprocess.run(
            [sys.executable, "-m", "mwt.cli", "instances", "list"],
            cwd=ROOT,
            stdout=write,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
        )
    finally:
        os.close(write)
    assert r.stderr == "", r.stderr  # no "Broken pipe", no "Exception ignored"
    assert r.returncode == mwt_cli.EXIT_BROKEN_PIPE


def test_report_of_a_study_with_no_records_says_so(tmp_path, capsys):
    (tmp_path / "empty" / "runs").mkdir(parents=True)
    code = mwt_cli.main(["report", "empty", "--base", str(tmp_path), "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "study 'empty'" in err and "has no run records" in err
    assert "internal error" not in err and "KeyError" not in err


# --- mwt run --------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["..", "../outside", "a/b", "", ".hidden"])
@pytest.mark.parametrize("multirun", [False, True])
def test_a_bad_study_name_is_refused_before_hydra_creates_anything(
    tmp_path, monkeypatch, capsys, name, multirun
):
    from mwt.runner.app import main

    base = tmp_path / "store"
    base.mkdir()
    monkeypatch.setenv("MWT_EXPERIMENTS", str(base))
    extra = ["-m", "runner.shards=2"] if multirun else []
    rc = main(["runner.progress=false", f"name={name}", "solver=delaunay", "instance.n=10", *extra])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert "use a plain folder name" in err and "nothing was run" in err
    assert list(base.iterdir()) == [] and sorted(p.name for p in tmp_path.iterdir()) == ["store"]


def test_a_bad_study_name_exit_status_of_the_real_command(tmp_path):
    base = tmp_path / "store"
    base.mkdir()
    out = cli(base, ["name=../x", "solver=delaunay", "instance.n=10"])
    assert out.returncode == 2 and "Traceback" not in out.stderr, out.stdout + out.stderr
    assert "name='../x' contains a path separator: use a plain folder name" in out.stderr
    assert list(base.iterdir()) == [] and not (tmp_path / "x").exists()


def test_multirun_with_zero_shards_is_refused_like_a_single_run(tmp_path):
    out = cli(tmp_path, ["name=z", "solver=delaunay", "instance.n=10", "-m", "runner.shards=0"])
    assert out.returncode == 1, out.stdout + out.stderr
    assert "need 0 <= shard < shards" in out.stderr and "nothing was run" in out.stderr
    assert record_files(tmp_path, "z") == []
