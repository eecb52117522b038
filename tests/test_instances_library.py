"""The benchmark library: every committed instance has its certified optima in the
cache, the manifest's features are what the solvers measure, a sample re-certifies."""

from __future__ import annotations

import json

import numpy as np
import pytest

import mwt
from mwt import _core
from mwt.instances import list_instances, load_instance
from mwt.instances.collection import instances_dir
from mwt.instances.features import FEATURE_COLUMNS, instance_features
from mwt.optima import read_optima

SQUARED_LIMIT = 1500  # the exact solver's all-pairs limit for the squared weight


@pytest.fixture(scope="module")
def manifest():
    return list_instances()


def test_every_committed_instance_has_its_optima_in_the_cache(manifest):
    cache = read_optima()
    for row in manifest.itertuples():
        cert = row.certificate
        assert (row.sha256, "euclidean") in cache, row.id
        assert cache[(row.sha256, "euclidean")] == row.optimum_euclidean, row.id
        assert cert["euclidean"]["optimal"] and cert["euclidean"]["valid"], row.id
        assert float.fromhex(cert["euclidean"]["lower_bound"]) == row.optimum_euclidean
        if row.n <= SQUARED_LIMIT:
            assert cache[(row.sha256, "squared")] == row.optimum_squared, row.id
            assert cert["squared"]["optimal"], row.id
        else:  # recorded as not available, never faked
            assert np.isnan(row.optimum_squared) and (row.sha256, "squared") not in cache
            assert cert["squared"]["available"] is False
            assert "limited to n <= 1500" in cert["squared"]["reason"]


def test_features_are_consistent(manifest):
    for row in manifest.itertuples():
        assert 3 <= row.hull_size <= row.n, row.id
        assert row.delaunay_gap >= 0 and row.greedy_gap >= 0, row.id  # nothing beats the optimum
        assert 0 < row.skeleton_share <= 1, row.id
        assert row.holes_faces >= 0 and row.exact_seconds >= 0, row.id
    convex = manifest[manifest["generator"].isin(["convex", "kirkpatrick", "double_arc"])]
    assert (convex["hull_size"] == convex["n"]).all()
    assert (manifest[manifest["generator"] == "wheel"]["holes_faces"] >= 1).all()
    lev = manifest[(manifest["collection"] == "LEV") & (manifest["n"] >= 49)]
    assert (lev["greedy_gap"] >= 0.3).all()  # the GA paper's claim: greedy >= 1.3 x optimum


#: A sample across the collections, small enough to re-solve in a few seconds.
SAMPLE = (
    "LD40-3",
    "LEV49",
    "eil51",
    "a280",
    "LEV49-j0.01-s1",
    "kirkpatrick-n40-s2",
    "wheel-n40-s1",
    "concentric-n80-s2",
    "grid-n80-s1",
    "convex-n40-s2",
    "evo-greedy-n40",
)


@pytest.mark.parametrize("id", SAMPLE)
def test_a_sample_re_certifies(id, manifest, tmp_path):
    row = manifest.set_index("id").loc[id]
    inst = load_instance(id)
    cache = tmp_path / "optima.csv"  # a fresh cache: everything is solved again
    features = instance_features(inst, optima_path=cache)
    for col in FEATURE_COLUMNS:
        if col == "exact_seconds":  # measured, machine-dependent
            continue
        mine = features[col]
        theirs = row[col]
        if col == "certificate":
            assert json.loads(mine) == theirs, id
        elif mine is None:
            assert np.isnan(theirs), (id, col)
        else:
            assert mine == theirs, (id, col)  # bit for bit
    assert read_optima(cache)[(inst.sha256, "euclidean")] == row["optimum_euclidean"]


def test_recertification_fails_loudly_on_a_wrong_cached_optimum(tmp_path):
    from mwt.optima import store_optimum

    inst = load_instance("LD40-1")
    cache = tmp_path / "optima.csv"
    store_optimum(inst, "euclidean", 1.0, path=cache)
    with pytest.raises(RuntimeError, match="re-certification failed for the euclidean weight"):
        instance_features(inst, optima_path=cache)


def test_squared_weight_beyond_the_exact_limit_is_recorded_as_not_available(tmp_path):
    pts = np.random.default_rng(1).uniform(0, 1000, size=(SQUARED_LIMIT + 1, 2))
    inst = mwt.instances.Instance("big", pts, {})
    f = instance_features(inst, optima_path=tmp_path / "optima.csv")
    assert f["optimum_squared"] is None and f["greedy_gap_squared"] is None
    cert = json.loads(f["certificate"])
    assert (
        cert["squared"]
        == {
            "available": False,
            "reason": cert["squared"]["reason"],
        }
        and "n <= 1500" in cert["squared"]["reason"]
    )
    assert f["hull_size"] == len(_core.convex_hull(pts))
    assert read_optima(tmp_path / "optima.csv").keys() == {(inst.sha256, "euclidean")}


@pytest.mark.slow
def test_every_collection_but_evo_rebuilds_and_re_certifies():
    from mwt.instances.collection import check

    assert check() == []


# --- the CLI --------------------------------------------------------------------------------


def _mwt(capsys, *args):
    from mwt import cli

    code = cli.main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_lists_collections_and_their_features(capsys):
    code, out, err = _mwt(capsys, "instances", "list")
    assert code == 0, err
    for name in ("LD", "TSPLIB", "GREEDYBAD", "DELAUNAYBAD", "HARDEXACT", "STRUCTURED", "EVO"):
        assert name in out
    code, out, err = _mwt(capsys, "instances", "list", "--collection", "TSPLIB")
    assert code == 0, err
    header = out.splitlines()[0].split()
    assert header[:4] == ["id", "family", "n", "hull_size"] and "skeleton_share" in header
    usa = next(line for line in out.splitlines() if line.startswith("usa13509"))
    assert usa.split()[-1] == "n/a"  # no squared optimum beyond 1,500 points


def test_cli_kinds_lists_every_kind(capsys):
    from mwt.instances.kinds import KIND_SPECS

    code, out, _ = _mwt(capsys, "instances", "kinds")
    assert code == 0
    names = {line.split()[0] for line in out.splitlines() if line and not line.startswith(" ")}
    assert names == set(KIND_SPECS)


def test_cli_evolve_writes_the_instance_and_its_trace(tmp_path, capsys):
    from mwt.instances import read_instance

    out_file, trace = tmp_path / "e.txt", tmp_path / "e.csv"
    args = ["instances", "evolve", "--n", "10", "--steps", "5", "--seed", "2", "--no-progress"]
    code, out, err = _mwt(capsys, *args, "--out", str(out_file), "--trace", str(trace))
    assert code == 0, err
    assert "greedy gap" in out
    inst = read_instance(out_file)
    assert inst.n == 10 and inst.metadata["params"]["steps"] == 5
    assert len(trace.read_text().splitlines()) == 7
    code, _, err = _mwt(
        capsys,
        "instances",
        "evolve",
        "--n",
        "10",
        "--target",
        "gt",
        "--out",
        str(tmp_path / "x.txt"),
    )
    assert code == 2 and "unknown target 'gt'" in err
    assert not (tmp_path / "x.txt").exists()


def test_cli_build_check_reports_a_difference(tmp_path, monkeypatch, capsys):
    import shutil

    root = tmp_path / "instances"
    shutil.copytree(instances_dir(), root)
    f = root / "DELAUNAYBAD" / "kirkpatrick-n20-s1.txt"
    f.write_text(f.read_text() + "\n")
    monkeypatch.setenv("MWT_INSTANCES", str(root))
    code, out, err = _mwt(
        capsys, "instances", "build", "--check", "--no-certify", "--collection", "DELAUNAYBAD"
    )
    assert code == 1
    assert "DELAUNAYBAD/kirkpatrick-n20-s1.txt: differs from the rebuilt file" in out
    f.write_text(f.read_text()[:-1])
    code, out, err = _mwt(
        capsys, "instances", "build", "--check", "--no-certify", "--collection", "DELAUNAYBAD"
    )
    assert code == 0 and "bit for bit" in out
