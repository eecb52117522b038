"""Instance generators, the kind registry, the Levcopoulos set and the committed
collections' files (their features and optima: tests/test_instances_library.py)."""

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
    TSPLIB_NAMES,
    instances_dir,
    ld_seed,
    tsplib_source_dir,
)
from mwt.instances.kinds import FAMILIES, KIND_SPECS, get_kind
from mwt.runner.config import CONF_DIR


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


# --- the kind registry: every kind keeps the promises of its spec ---------------------------

#: Small, valid arguments per kind (n chosen for each kind's own constraints).
SMALL_N = {"levcopoulos": 30, "wheel": 24, "double_arc": 24}


def _small(spec, seed):
    n = SMALL_N.get(spec.name, 30)
    if spec.name == "levcopoulos":  # deterministic unless jittered
        return spec.make(n=n, seed=seed, jitter=0.01)
    return spec.make(n=n, seed=seed)


@pytest.mark.parametrize("name", sorted(KIND_SPECS))
def test_every_kind_is_seeded_deterministic_and_keeps_its_promises(name):
    spec = get_kind(name)
    assert spec.family in FAMILIES and spec.description
    a, b, c = _small(spec, 7), _small(spec, 7), _small(spec, 8)
    assert a.n == SMALL_N.get(name, 30)  # the stated n
    assert np.array_equal(a.points, b.points) and a.sha256 == b.sha256  # seeded determinism
    assert a.sha256 != c.sha256  # the seed matters
    assert np.isfinite(a.points).all()
    assert a.metadata["generator"] == name and a.metadata["seed"] == 7
    assert len(np.unique(a.points, axis=0)) == a.n  # never duplicates
    if spec.general_position:
        assert _core.first_collinear_triple(a.points) is None, name
    # the metadata's params reproduce the instance through the registry
    again = make(name, n=a.n, seed=7, **a.metadata["params"])
    assert again.sha256 == a.sha256
    res = mwt.solve(a, "greedy")
    assert res.valid


@pytest.mark.parametrize("name", sorted(KIND_SPECS))
def test_every_kind_has_a_config_file_that_composes(name, tmp_path):
    from omegaconf import OmegaConf
    from runner_helpers import compose_study

    from mwt.runner.instances import resolve_instances

    assert (CONF_DIR / "instance" / f"{name}.yaml").is_file()
    n = SMALL_N.get(name, 12) if name != "levcopoulos" else 12
    cfg = compose_study(tmp_path, ["solver=greedy", f"instance={name}", f"instance.n={n}"])
    conf = OmegaConf.to_container(cfg.instance, resolve=True)
    assert conf["kind"] == name
    assert set(conf["params"]) == set(get_kind(name).param_names())  # typed by its schema
    (inst,) = resolve_instances(conf)
    assert inst.n == n and inst.metadata["generator"] == name


def test_every_config_file_names_a_kind():
    from mwt.runner.config import instance_kinds

    files = {p.stem for p in (CONF_DIR / "instance").glob("*.yaml")}
    assert files == set(instance_kinds())


def test_a_wrong_instance_parameter_fails_when_composing_or_planning(tmp_path):
    from hydra.errors import ConfigCompositionException
    from runner_helpers import compose_study

    from mwt.runner.instances import InstanceConfigError, resolve_instances

    with pytest.raises(ConfigCompositionException, match="angel"):
        compose_study(tmp_path, ["instance=kirkpatrick", "instance.params.angel=3"])
    with pytest.raises(InstanceConfigError, match=r"instance.params.angle: .*abc"):
        resolve_instances({"kind": "kirkpatrick", "n": 10, "params": {"angle": "abc"}})
    with pytest.raises(InstanceConfigError, match="angel: not a field"):
        resolve_instances({"kind": "kirkpatrick", "n": 10, "params": {"angel": 3.0}})
    with pytest.raises(
        InstanceConfigError, match=r"instance.name: not a field of instance kind 'uniform'"
    ):
        resolve_instances({"kind": "uniform", "n": 10, "name": "LD"})
    with pytest.raises(InstanceConfigError, match="unknown kind 'spiral'; choose one of uniform"):
        resolve_instances({"kind": "spiral", "n": 10})
    with pytest.raises(InstanceConfigError, match="angle.*must be in"):
        resolve_instances({"kind": "kirkpatrick", "n": 10, "params": {"angle": 200.0}})


def test_a_kind_registered_later_is_a_config_kind_too():
    from mwt.instances import kinds
    from mwt.runner.config import instance_kinds, instance_schema
    from mwt.runner.instances import resolve_instances

    @kinds.kind("structured", "a test kind: points on the parabola y = x^2")
    def parabola_for_test(n: int, seed: int, scale: float = 1.0, *, id: str | None = None):
        x = np.random.default_rng(seed).permutation(n).astype(float)
        return mwt.instances.Instance(
            id or "p",
            np.column_stack([x, scale * x * x]),
            {"generator": "parabola_for_test", "seed": seed, "params": {"scale": scale}},
        )

    try:
        assert "parabola_for_test" in instance_kinds()
        assert instance_schema("parabola_for_test").__name__ == "ParabolaForTestInstanceConf"
        (inst,) = resolve_instances(
            {"kind": "parabola_for_test", "n": 5, "seed": 1, "params": {"scale": 2.0}}
        )
        assert inst.points[:, 1].tolist() == [2 * x * x for x in inst.points[:, 0].tolist()]
    finally:
        del kinds.KIND_SPECS["parabola_for_test"], kinds.KINDS["parabola_for_test"]


# --- the gap that makes each family what it is -----------------------------------------------


def _ratio(inst, solver, weight="euclidean"):
    opt = mwt.solve(inst, "exact", weight=weight)
    assert opt.info["optimal"] and opt.valid
    return mwt.solve(inst, solver, weight=weight).weight / opt.weight


@pytest.mark.parametrize("gen", ["kirkpatrick", "double_arc"])
def test_delaunay_gap_grows_linearly_with_n(gen):
    ratios = [_ratio(make(gen, n=n, seed=1), "delaunay") for n in (12, 24, 48)]
    assert ratios[0] < ratios[1] < ratios[2]
    slope = {"kirkpatrick": 0.2, "double_arc": 0.07}[gen]  # measured: 0.21, 0.08 per point
    assert ratios[2] >= 1 + slope * 48, ratios
    # and greedy stays close to the optimum on them: it is Delaunay that fails
    assert _ratio(make(gen, n=24, seed=1), "greedy") < 1.05


def test_delaunay_is_the_fan_from_the_centre_on_kirkpatrick():
    inst = make("kirkpatrick", n=30, seed=3)
    edges = {tuple(e) for e in mwt.solve(inst, "delaunay").edges.tolist()}
    centre = inst.n - 1
    assert all((i, centre) in edges for i in range(centre))


@pytest.mark.parametrize("jitter", [0.001, 0.01])
def test_jittered_levcopoulos_stays_greedy_bad(jitter):
    # measured on LEV49: 1.59 (jitter 0.001), 1.41 (0.01), 1.25 (0.2)
    assert _ratio(levcopoulos(49, seed=1, jitter=jitter), "greedy") >= 1.3
    assert _ratio(levcopoulos(49, pulling=14), "greedy") >= 1.6  # more pulling vertices


@pytest.mark.parametrize(("gen", "n"), [("wheel", 24), ("concentric", 40)])
def test_wheels_and_rings_need_the_holes_path(gen, n):
    res = mwt.solve(make(gen, n=n, seed=1), "exact")
    assert res.info["optimal"] and res.info["nonsimple_faces"] >= 1


@pytest.mark.parametrize("gen", ["regular_polygon", "near_cocircular", "convex"])
def test_on_cocircular_and_convex_sets_the_skeleton_fixes_little_beyond_the_hull(gen):
    inst = make(gen, n=40, seed=1)
    res = mwt.solve(inst, "exact")
    hull = len(_core.convex_hull(inst.points))
    assert res.info["skeleton_edges"] <= hull + 0.3 * (len(res.edges) - hull)
    assert res.info["largest_face"] >= 0.9 * inst.n


def _convex_polygon_mwt(pts: np.ndarray) -> float:
    """Gilbert/Klincsek DP over a convex polygon (vertices in order), in plain Python."""
    n = len(pts)
    d = np.linalg.norm(pts[:, None] - pts[None], axis=2)
    inner = np.zeros((n, n))
    for span in range(2, n):
        for i in range(n - span):
            j = i + span
            inner[i, j] = min(
                inner[i, k]
                + inner[k, j]
                + (d[i, k] if k > i + 1 else 0.0)
                + (d[k, j] if j > k + 1 else 0.0)
                for k in range(i + 1, j)
            )
    return inner[0, n - 1] + sum(d[i, (i + 1) % n] for i in range(n))


def test_convex_position_optimum_is_the_polygon_dp():
    for seed in (1, 2):
        inst = make("convex", n=25, seed=seed)
        assert len(_core.convex_hull(inst.points)) == inst.n
        exact = mwt.solve(inst, "exact").weight
        assert exact == pytest.approx(_convex_polygon_mwt(inst.points), rel=1e-12)


def test_grid_is_degenerate_and_lines_fool_delaunay():
    g = make("grid", n=40, seed=1)
    assert _core.first_collinear_triple(g.points) is not None
    assert np.array_equal(g.points, np.round(g.points))
    assert mwt.solve(g, "exact").valid
    assert _ratio(make("lines", n=60, seed=1), "delaunay") >= 1.2  # measured 1.6


def test_multiscale_clusters_span_orders_of_magnitude():
    from scipy.spatial import cKDTree

    inst = make("multiscale_clusters", n=300, seed=1)
    d, _ = cKDTree(inst.points).query(inst.points, k=2)
    nn = d[:, 1]
    assert np.percentile(nn, 95) / np.percentile(nn, 5) >= 100


# --- the committed collections' files ------------------------------------------------------


def test_manifest_lists_the_collections():
    df = list_instances()
    header = (instances_dir() / "manifest.csv").read_text().split("\n", 1)[0]
    assert tuple(header.split(",")) == MANIFEST_COLUMNS  # the committed file's layout
    ld = df[df["collection"] == "LD"]
    assert len(ld) == len(LD_SIZES) * LD_COUNT
    assert set(ld["n"]) == set(LD_SIZES)
    assert ld.set_index("id").loc["LD120-7", "seed"] == ld_seed(120, 7)
    assert set(df[df["collection"] == "TSPLIB"]["id"]) == set(TSPLIB_NAMES)
    assert "LEV49" in set(df["id"])
    assert set(df["collection"]) >= {"GREEDYBAD", "DELAUNAYBAD", "HARDEXACT", "STRUCTURED"}
    assert df["id"].is_unique
    for f in df["file"]:
        assert (instances_dir() / f).is_file()
    for row in df.itertuples():  # the family of a generated instance is its kind's
        if row.generator in KIND_SPECS:
            assert row.family == KIND_SPECS[row.generator].family, row.id


def test_every_generated_instance_regenerates_bit_for_bit():
    df = list_instances()
    generated = df[~df["generator"].isin(["tsplib", "evolve"])]
    assert len(generated) >= 120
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
    wheels = load_collection("HARDEXACT", n=40, ids=[2])
    assert [i.id for i in wheels] == [
        f"{k}-n40-s2" for k in ("regular_polygon", "wheel", "concentric", "near_cocircular")
    ]


def test_load_collection_as_a_frame_carries_the_features():
    df = load_collection("DELAUNAYBAD", n=[40, 80], as_frame=True)
    assert list(df.index) == [i.id for i in df["instance"]]
    assert (df["n"] == [i.n for i in df["instance"]]).all()
    for col in (
        "hull_size",
        "delaunay_gap",
        "greedy_gap",
        "skeleton_share",
        "holes_faces",
        "exact_seconds",
        "optimum_euclidean",
        "optimum_squared",
        "certificate",
    ):
        assert col in df.columns
    assert (df["delaunay_gap"] > 2.0).all()  # Delaunay at least 3x the optimum at n >= 40
    assert (df["hull_size"] == df["n"]).all()  # both constructions are in convex position


def test_unknown_ids_and_collections_suggest_close_matches():
    with pytest.raises(InstanceError, match="unknown instance id 'LD40-11'; close matches: LD40-1"):
        load_instance("LD40-11")
    with pytest.raises(InstanceError, match="unknown collection 'ld'; choose one of DELAUNAYBAD"):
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


def test_tsplib_duplicates_are_handled_as_documented():
    # a280: nodes 171 and 172 are both (80, 25). TSPLIB users keep the first.
    row = list_instances("TSPLIB").set_index("id").loc["a280"]
    assert row["dedupe"] == "keep_first" and row["duplicates"] == 1 and row["n"] == 279
    inst = load_instance("a280")
    assert inst.n == 279 and inst.metadata["dedupe"] == "keep_first"
    assert len(inst.metadata["dropped_duplicates"]) == 1
    with pytest.raises(
        InstanceError, match=r"a280.tsp:\d+: point \(80.0, 25.0\) duplicates .*a280.tsp:\d+"
    ):
        load_instance("a280", dedupe=False)
    everything = load_collection("TSPLIB", n=[279, 51, 52, 100])  # loading the collection works
    assert {i.id for i in everything} == {"a280", "eil51", "berlin52", "kroA100"}
    for solver in ("delaunay", "greedy"):
        res = mwt.solve(inst, solver)
        report = mwt.validate(inst.points, res.edges)
        assert report.valid, (solver, report.problems[:3])


def test_tsplib_copies_are_verbatim():
    shared = tsplib_source_dir()
    if not shared.is_dir():
        pytest.skip(f"{shared} is not there (set MWT_TSPLIB)")
    for name in TSPLIB_NAMES:
        assert (instances_dir() / "TSPLIB" / f"{name}.tsp").read_bytes() == (
            shared / f"{name}.tsp"
        ).read_bytes()
    assert read_instance(instances_dir() / "TSPLIB" / "eil51.tsp").n == 51


def test_rebuilding_collections_reproduces_every_file_byte_for_byte():
    from mwt.instances.collection import check

    # Files and every manifest cell but the features (re-certifying: the slow test below).
    assert (
        check(
            ["LD", "LEV", "TSPLIB", "GREEDYBAD", "DELAUNAYBAD", "HARDEXACT", "STRUCTURED"],
            certify=False,
        )
        == []
    )


def test_collinear_filter_is_off_above_the_auto_limit_unless_asked():
    from mwt.instances.generators import GENERAL_POSITION_AUTO_LIMIT

    n = GENERAL_POSITION_AUTO_LIMIT + 1
    big = uniform(n, 1)
    assert big.metadata["params"]["general_position"] is False
    assert len(np.unique(big.points, axis=0)) == n  # duplicates still redrawn
    small = uniform(50, 1, general_position=False)
    assert small.metadata["params"]["general_position"] is False
    assert uniform(50, 1).metadata["params"]["general_position"] is True


def test_instance_points_are_its_own_and_hashed_once() -> None:
    from mwt.instances.base import Instance, points_sha256

    base = np.random.default_rng(5).uniform(0, 1, (20, 2))
    inst = Instance("v", base[:10])  # a view: the instance keeps a copy
    sha = inst.sha256
    base[0] = 99.0  # the caller's array stays writable and can change
    assert inst.sha256 == sha == points_sha256(inst.points) != points_sha256(base[:10])
    assert not inst.points.flags.writeable
    with pytest.raises(ValueError):
        inst.points[0, 0] = 1.0
    again = Instance("w", inst.points)  # an instance's own array is shared, not copied
    assert again.points is inst.points and again.sha256 == sha


def test_an_instances_points_are_checked_once_and_bad_ones_always_refused() -> None:
    from mwt.instances.base import Instance
    from mwt.solvers import solve

    bad = Instance("line", np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]))
    for _ in range(2):  # a failed check is not remembered as a pass
        with pytest.raises(ValueError, match="collinear"):
            solve(bad, "greedy")
    assert "checked_points" not in bad.__dict__
    good = Instance("u", np.random.default_rng(2).uniform(0, 1, (12, 2)))
    assert solve(good, "greedy").valid and good.__dict__["checked_points"] is good.points
