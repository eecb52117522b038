"""Instance generators, the Levcopoulos set and the committed collections."""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mwt
from mwt import _core
from mwt.instances import (
    InstanceError,
    clustered,
    levcopoulos,
    list_instances,
    load_collection,
    load_instance,
    make,
    normal,
    read_instance,
    regenerate,
    uniform,
)
from mwt.instances.collection import (
    LD_COUNT,
    LD_SIZES,
    MANIFEST_COLUMNS,
    instances_dir,
    ld_seed,
)


def exact_collinear_triples(pts: np.ndarray) -> list[tuple[int, int, int]]:
    """Brute force with exact rational arithmetic (independent of the core)."""
    q = [(Fraction(x), Fraction(y)) for x, y in pts.tolist()]
    out = []
    for i, j, k in itertools.combinations(range(len(q)), 3):
        (ax, ay), (bx, by), (cx, cy) = q[i], q[j], q[k]
        if (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) == 0:
            out.append((i, j, k))
    return out


# --- the exact collinear check ---------------------------------------------------------


@settings(max_examples=150, deadline=None)
@given(
    st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=3, max_size=9, unique=True)
)
def test_first_collinear_triple_matches_exact_brute_force(coords):
    pts = np.array(coords, dtype=np.float64)
    brute = exact_collinear_triples(pts)
    found = _core.first_collinear_triple(pts)
    assert (found is None) == (not brute)
    if found is not None:
        assert found in brute
        assert found[0] == min(t[0] for t in brute)  # the smallest index in any triple


def test_first_collinear_triple_rejects_duplicates():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]])
    with pytest.raises(ValueError, match="points 1 and 3 are duplicates"):
        _core.first_collinear_triple(pts)


# --- generators ------------------------------------------------------------------------------


@pytest.mark.parametrize("gen", [uniform, normal, clustered])
def test_generators_are_reproducible_and_recorded(gen):
    a, b, c = gen(80, 7), gen(80, 7), gen(80, 8)
    assert a.n == 80
    assert a.sha256 == b.sha256
    assert a.sha256 != c.sha256
    assert a.metadata["generator"] == gen.__name__
    assert a.metadata["seed"] == 7
    assert a.metadata["params"]["general_position"] is True
    assert _core.first_collinear_triple(a.points) is None
    assert make(gen.__name__, n=80, seed=7, **a.metadata["params"]).sha256 == a.sha256


def test_uniform_stays_in_its_square():
    inst = uniform(500, 3, lo=-5.0, hi=5.0)
    assert inst.points.min() >= -5.0 and inst.points.max() < 5.0


def test_collinear_filter_rejects_what_plain_drawing_keeps():
    # A 30x30 integer grid: 40 plain draws almost surely hold collinear triples
    # (and duplicates are redrawn either way).
    plain = uniform(40, 5, hi=30.0, decimals=0, general_position=False)
    filtered = uniform(40, 5, hi=30.0, decimals=0)
    assert len(np.unique(plain.points, axis=0)) == 40
    assert exact_collinear_triples(plain.points)
    assert not exact_collinear_triples(filtered.points)
    assert np.array_equal(filtered.points, np.round(filtered.points))


def test_duplicates_are_redrawn_without_the_filter():
    inst = uniform(20, 1, hi=5.0, decimals=0, general_position=False)  # 25 grid cells
    assert len(np.unique(inst.points, axis=0)) == 20


def test_generator_fails_clearly_when_general_position_is_impossible():
    # At most 2n points of an n x n grid are in general position (no-three-in-line).
    with pytest.raises(ValueError, match="could not draw 20 points in general position"):
        uniform(20, 1, hi=4.0, decimals=0)


def test_clustered_points_gather_round_k_centres():
    from scipy.sparse.csgraph import connected_components

    pts = clustered(300, 2, k=3, sd=5.0).points
    near = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2) < 40.0
    n_groups, _ = connected_components(near, directed=False)
    assert 1 <= n_groups <= 3
    spread, _ = connected_components(
        np.linalg.norm(uniform(300, 2).points[:, None] - uniform(300, 2).points[None], axis=2)
        < 40.0,
        directed=False,
    )
    assert spread > 3  # the same test tells uniform points apart


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: uniform(2, 1), "'n' must be an integer >= 3"),
        (lambda: uniform(10, -1), "'seed' must be an integer >= 0"),
        (lambda: uniform(10, 1, lo=5.0, hi=5.0), "'lo' < 'hi'"),
        (lambda: uniform(10, 1, hi=float("inf")), "'hi' must be a finite number"),
        (lambda: normal(10, 1, sd=0.0), "'sd' must be > 0"),
        (lambda: clustered(10, 1, k=0), r"'k' must be an integer in \[1, n=10\]"),
        (lambda: uniform(10, 1, decimals=99), "'decimals' must be None or an integer"),
        (lambda: levcopoulos(4), "'n' must be an integer >= 5"),
    ],
)
def test_out_of_range_parameters_name_the_parameter(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_make_dispatches_and_reports_bad_kinds_and_params():
    assert make("uniform", n=10, seed=1).sha256 == uniform(10, 1).sha256
    assert make("levcopoulos", n=30).id == "LEV30"
    with pytest.raises(ValueError, match="unknown instance kind 'hexagon'; choose one of uniform"):
        make("hexagon", n=10)
    with pytest.raises(ValueError, match="unknown parameter.*sigma.*allowed: n, seed, mean, sd"):
        make("normal", n=10, seed=1, sigma=3.0)
    with pytest.raises(ValueError, match="needs parameter.*seed"):
        make("uniform", n=10)


# --- Levcopoulos -------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [5, 10, 49, 50, 200])
def test_levcopoulos_structure(n):
    inst = levcopoulos(n)
    s = math.isqrt(n)
    roles = inst.metadata["roles"]
    pts = inst.points
    assert inst.n == n
    assert len(roles["pulling"]) == s and len(roles["crowd"]) == n - s - 1
    assert tuple(pts[roles["sink"]]) == (0.0, -1.0)
    assert tuple(pts[roles["blocking"]]) == (1.0, 1.0)
    assert tuple(pts[roles["lowest_pulling"]]) == (0.0, -float(s))
    assert tuple(pts[roles["highest_crowd"]]) == (4.0, 4.0)
    pull, crowd = pts[roles["pulling"]], pts[roles["crowd"]]
    assert np.array_equal(pull[:, 1], -np.arange(1, s + 1))  # y unchanged
    assert (pull[:, 0] >= 0).all() and (pull[1:-1, 0] > 0).all()  # bulge towards +x
    assert np.allclose(np.diff(crowd[:, 0]), 1.0 / (n - s - 2))  # x evenly spaced in [3, 4]
    assert (crowd[:-1, 1] < crowd[:-1, 0]).all()  # below the diagonal
    assert _core.first_collinear_triple(pts) is None  # perturbed into general position


def test_levcopoulos_arcs_are_tangent_as_described():
    n = 49
    inst = levcopoulos(n)
    r = inst.metadata["roles"]
    pts = inst.points
    # The pulling arc is tangent at P_l to the line P_l P_b: every pulling
    # vertex lies on the same side of it (or on it, for P_l itself).
    p_l, p_b, p_s, p_u = (
        pts[r[k]] for k in ("lowest_pulling", "blocking", "sink", "highest_crowd")
    )

    def side(a, b, c):
        return np.sign((b[0] - a[0]) * (c[:, 1] - a[1]) - (b[1] - a[1]) * (c[:, 0] - a[0]))

    pull_sides = side(p_l, p_b, pts[r["pulling"][:-1]])
    assert len(set(pull_sides)) == 1
    crowd_sides = side(p_u, p_s, pts[r["crowd"][:-1]])
    assert len(set(crowd_sides)) == 1


@pytest.mark.parametrize("n", [25, 49, 100])
def test_greedy_connects_every_pulling_vertex_to_the_blocking_vertex(n):
    inst = levcopoulos(n)
    r = inst.metadata["roles"]
    res = mwt.solve(inst, "greedy")
    assert res.valid
    edges = {tuple(e) for e in res.edges.tolist()}
    b = r["blocking"]
    for p in r["pulling"]:
        assert (min(p, b), max(p, b)) in edges, f"pulling vertex {p} not joined to P_b"
    # ... and, as the paper also states, every crowd vertex to P_l.
    low = r["lowest_pulling"]
    for c in r["crowd"]:
        assert (min(c, low), max(c, low)) in edges


def test_levcopoulos_49_is_closest_to_the_papers_greedy_weight():
    # The GA paper reports GT = 528.21; docs/instances.md tabulates our values.
    weights = {n: mwt.solve(levcopoulos(n), "greedy").weight for n in range(45, 54)}
    closest = min(weights, key=lambda n: abs(weights[n] - 528.21))
    assert closest == 49
    assert weights[49] == pytest.approx(524.75, abs=0.01)


# --- the committed collection -------------------------------------------------------------------


def test_manifest_lists_the_collections():
    df = list_instances()
    header = (instances_dir() / "manifest.csv").read_text().split("\n", 1)[0]
    assert tuple(header.split(",")) == MANIFEST_COLUMNS  # the committed file's layout
    ld = df[df["collection"] == "LD"]
    assert len(ld) == len(LD_SIZES) * LD_COUNT
    assert set(ld["n"]) == set(LD_SIZES)
    assert ld.set_index("id").loc["LD120-7", "seed"] == ld_seed(120, 7)
    assert set(df[df["collection"] == "TSPLIB"]["id"]) == {"a280", "eil51", "kroA100"}
    assert "LEV49" in set(df["id"])
    for f in df["file"]:
        assert (instances_dir() / f).is_file()


def test_every_generated_instance_regenerates_bit_for_bit():
    df = list_instances()
    generated = df[df["generator"] != "tsplib"]
    assert len(generated) >= 50
    for row in generated.itertuples():
        again = regenerate(row.id)
        stored = load_instance(row.id)
        assert again.sha256 == row.sha256, row.id
        assert np.array_equal(again.points, stored.points), row.id
        assert again.n == row.n


def test_load_collection_filters_by_n_and_number():
    insts = load_collection("LD", n=[40, 80], ids=[1, 2])
    assert [i.id for i in insts] == ["LD40-1", "LD40-2", "LD80-1", "LD80-2"]
    assert [i.id for i in load_collection("LD", ids="LD200-10")] == ["LD200-10"]
    assert len(load_collection("LD", n=160)) == 10
    one = insts[0]
    assert one.metadata["seed"] == 40001 and one.metadata["collection"] == "LD"


def test_unknown_ids_and_collections_suggest_close_matches():
    with pytest.raises(InstanceError, match="unknown instance id 'LD40-11'; close matches: LD40-1"):
        load_instance("LD40-11")
    with pytest.raises(
        InstanceError, match="unknown collection 'ld'; choose one of LD, LEV, TSPLIB"
    ):
        load_collection("ld")
    with pytest.raises(InstanceError, match="no instance of collection 'LD' matches"):
        load_collection("LD", n=[41])
    with pytest.raises(InstanceError, match="is a TSPLIB file, not generated"):
        regenerate("eil51")


def test_a_changed_file_is_detected(tmp_path, monkeypatch):
    import shutil

    root = tmp_path / "instances"
    shutil.copytree(instances_dir(), root)
    f = root / "LD" / "LD40-1.txt"
    f.write_text(f.read_text().replace("98.11695493392925", "98.11695493392926"))
    monkeypatch.setenv("MWT_INSTANCES", str(root))
    with pytest.raises(InstanceError, match="coordinates changed"):
        load_instance("LD40-1")


def test_a280_needs_dedupe_and_then_triangulates():
    with pytest.raises(
        InstanceError, match=r"a280.tsp:\d+: point \(80.0, 25.0\) duplicates .*a280.tsp:\d+"
    ):
        load_instance("a280")
    inst = load_instance("a280", dedupe=True)
    assert inst.n == 279
    assert len(inst.metadata["dropped_duplicates"]) == 1
    for solver in ("delaunay", "greedy"):
        res = mwt.solve(inst, solver)
        report = mwt.validate(inst.points, res.edges)
        assert report.valid, (solver, report.problems[:3])
        assert res.valid


def test_tsplib_copies_are_verbatim():
    from pathlib import Path

    shared = Path(__file__).resolve().parents[2] / "shared" / "data" / "tsplib"
    if not shared.is_dir():
        pytest.skip("shared/data/tsplib is not beside the repository")
    for name in ("a280", "eil51", "kroA100"):
        assert (instances_dir() / "TSPLIB" / f"{name}.tsp").read_bytes() == (
            shared / f"{name}.tsp"
        ).read_bytes()
    assert read_instance(instances_dir() / "TSPLIB" / "eil51.tsp").n == 51


def test_rebuilding_the_collection_reproduces_every_file_byte_for_byte(tmp_path):
    from mwt.instances.collection import build

    committed = instances_dir()
    build(committed / "TSPLIB", root=tmp_path)
    made = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*") if p.is_file())
    # The optima cache (instances/optima.csv and its lock) is not part of the collection.
    kept = sorted(
        p.relative_to(committed)
        for p in committed.rglob("*")
        if p.is_file() and not p.name.startswith("optima.csv")
    )
    assert made == kept
    for rel in made:
        assert (tmp_path / rel).read_bytes() == (committed / rel).read_bytes(), rel


def test_collinear_filter_is_off_above_the_auto_limit_unless_asked():
    from mwt.instances.generators import GENERAL_POSITION_AUTO_LIMIT

    n = GENERAL_POSITION_AUTO_LIMIT + 1
    big = uniform(n, 1)
    assert big.metadata["params"]["general_position"] is False
    assert len(np.unique(big.points, axis=0)) == n  # duplicates still redrawn
    small = uniform(50, 1, general_position=False)
    assert small.metadata["params"]["general_position"] is False
    assert uniform(50, 1).metadata["params"]["general_position"] is True
