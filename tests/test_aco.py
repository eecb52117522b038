"""Solver "aco" (ACO-MWT of Dorzán et al.): validity, determinism, trace
properties, parameters, quality against Delaunay. The rho = 1 trail property
is tested in Rust (crates/mwt-core/src/aco/tests.rs and pheromone.rs), where
the trails are visible."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from point_sets import clustered, grid_with_random_integers, integer_grid, uniform

import mwt
from mwt import _core
from mwt.instances import load_collection
from mwt.solvers.aco import AcoParams, aco_instance

FAST = {"ants": 8, "cycles": 6}


def levcopoulos_like(k: int) -> np.ndarray:
    # Two convex chains of nearly collinear points facing each other, the
    # shape of Levcopoulos' lower-bound examples where greedy is poor.
    t = np.linspace(-1, 1, k)
    top = np.c_[t * 500, 100 + 40 * t**2]
    bottom = np.c_[t * 500 + 3.7, -100 - 40 * t**2]
    return np.vstack([top, bottom, [[0.0, 0.0]]])


INPUTS = {
    "uniform": uniform(35, 1),
    "clustered": clustered(40, 2),
    "integer_grid": integer_grid(6, 5),
    "integer_random": grid_with_random_integers(60, 3),
    "levcopoulos_like": levcopoulos_like(12),
    "LEV25": load_collection("LEV", n=[25])[0].points,
}


@pytest.mark.parametrize("name", sorted(INPUTS))
@pytest.mark.parametrize("criterion", [1, 2, 3])
def test_valid_on_every_input_and_criterion(name: str, criterion: int) -> None:
    r = mwt.solve(INPUTS[name], "aco", weight="squared", seed=4, criterion=criterion, **FAST)
    assert r.valid, r.validation.problems
    assert r.info["completions"] == 0  # exact candidates never need the fallback


@pytest.mark.parametrize("elitist", [True, False])
@pytest.mark.parametrize("weight", ["euclidean", "squared"])
@pytest.mark.parametrize("heuristic", ["inverse_distance", "inverse_weight"])
def test_valid_for_elitist_weight_and_heuristic(elitist: bool, weight: str, heuristic: str) -> None:
    pts = INPUTS["integer_random"]
    r = mwt.solve(pts, "aco", weight=weight, seed=1, elitist=elitist, heuristic=heuristic, **FAST)
    assert r.valid, r.validation.problems
    assert r.weight == pytest.approx(r.trace["best"][-1], rel=0, abs=0)


@pytest.mark.parametrize("candidates", ["local", "diamond"])
def test_restricted_candidates_are_valid(candidates: str) -> None:
    for pts in (uniform(150, 7), INPUTS["integer_grid"], INPUTS["levcopoulos_like"]):
        r = mwt.solve(pts, "aco", weight="euclidean", seed=2, candidates=candidates, **FAST)
        assert r.valid, r.validation.problems


@pytest.mark.parametrize("scope", ["iteration_best", "every_ant"])
def test_flip_local_search(scope: str) -> None:
    pts = uniform(50, 9)
    plain = mwt.solve(pts, "aco", weight="euclidean", seed=3, **FAST)
    flip = mwt.solve(
        pts,
        "aco",
        weight="euclidean",
        seed=3,
        local_search="flip",
        local_search_scope=scope,
        **FAST,
    )
    assert flip.valid
    # Same seed, same first cycle's ants: the improved best can only be lighter.
    assert flip.trace["best"][0] <= plain.trace["best"][0]


def test_deterministic_per_seed_and_seeds_differ() -> None:
    pts = uniform(60, 11)
    a = mwt.solve(pts, "aco", weight="squared", seed=5, **FAST)
    b = mwt.solve(pts, "aco", weight="squared", seed=5, **FAST)
    assert a.weight == b.weight  # bitwise: same float
    assert np.array_equal(a.edges, b.edges)
    assert np.array_equal(a.trace["iteration_best"], b.trace["iteration_best"])
    others = [
        mwt.solve(pts, "aco", weight="squared", seed=s, **FAST).trace["iteration_best"]
        for s in (6, 7, 8)
    ]
    assert any(not np.array_equal(a.trace["iteration_best"], o) for o in others)


def test_trace_shapes_and_monotone_best() -> None:
    r = mwt.solve(uniform(45, 12), "aco", weight="squared", seed=1, ants=10, cycles=25)
    best, it, ev = r.trace["best"], r.trace["iteration_best"], r.trace["evaluations"]
    assert best.shape == it.shape == ev.shape == (25,)
    assert np.all(np.diff(best) <= 0)
    assert np.all(best <= it)
    assert np.array_equal(ev, 10 * np.arange(1, 26))
    assert r.evaluations == 250
    assert best[-1] == r.weight
    assert r.info["stop_reason"] == "iterations"
    assert r.info["tau0"] > 0


def test_default_tau0_and_explicit_tau0() -> None:
    pts = uniform(30, 13)
    dw = mwt.solve(pts, "delaunay", weight="squared").weight
    r = mwt.solve(pts, "aco", weight="squared", seed=0, **FAST)
    assert r.info["tau0"] == pytest.approx(FAST["ants"] * 1.0 / dw, rel=1e-12)
    r = mwt.solve(pts, "aco", weight="squared", seed=0, tau0=0.5, **FAST)
    assert r.info["tau0"] == 0.5


def test_optional_stops_and_progress() -> None:
    pts = uniform(40, 14)
    r = mwt.solve(pts, "aco", seed=0, cycles=500, ants=5, target_weight=1e300)
    assert r.info["stop_reason"] == "target" and r.info["iterations"] == 1
    r = mwt.solve(pts, "aco", seed=0, cycles=10_000, ants=5, stagnation=4)
    assert r.info["stop_reason"] == "stagnation"
    assert r.info["iterations"] == r.info["best_iteration"] + 4
    calls: list[tuple[int, int, float]] = []

    def progress(done: int, total: int, best: float) -> bool:
        calls.append((done, total, best))
        return done < 20

    r = mwt.solve(pts, "aco", seed=0, cycles=100, ants=5, progress_every=5, progress=progress)
    assert [c[0] for c in calls] == [5, 10, 15, 20]
    assert r.info["stop_reason"] == "cancelled" and r.valid
    assert all(c[1] == 100 for c in calls)


def test_progress_callback_error_propagates() -> None:
    def boom(done: int, total: int, best: float) -> None:
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        mwt.solve(uniform(20, 1), "aco", seed=0, cycles=30, ants=3, progress_every=3, progress=boom)


def test_instance_cache_is_reused() -> None:
    pts = uniform(33, 15)
    assert aco_instance(pts) is aco_instance(pts.copy())
    assert aco_instance(pts, "local") is not aco_instance(pts)
    inst = aco_instance(pts)
    assert inst.n == 33 and inst.n_candidates > 0 and inst.nbytes > 0


def test_the_precomputation_cache_size_is_a_public_setting() -> None:
    from mwt.solvers import get_solver
    from mwt.solvers.aco import CACHE, DEFAULT_CACHE_SIZE
    from mwt.solvers.cache import PrecomputeCache

    assert get_solver("aco").cache is CACHE and CACHE.size == DEFAULT_CACHE_SIZE == 8
    lru: PrecomputeCache[int] = PrecomputeCache(3, "test")
    for k in "abcd":
        lru.get(k, lambda k=k: ord(k))
    assert len(lru) == 3 and lru.get("a", lambda: -1) == -1  # "a" was evicted (least recent)
    lru.get("c", lambda: -2)  # kept: "c" becomes the most recent
    with lru.resized(1):
        assert lru.size == 1 and len(lru) == 1 and lru.get("c", lambda: -3) == ord("c")
    assert lru.size == 3
    for bad in (0, -1, 2.5, True, "4"):
        with pytest.raises(ValueError, match="give a whole number of entries >= 1"):
            lru.size = bad  # type: ignore[assignment]
    # the ACO's cache resized: the same precomputation objects while they fit
    pts = uniform(21, 3)
    with CACHE.resized(1):
        first = aco_instance(pts)
        assert aco_instance(pts) is first and len(CACHE) == 1
    assert CACHE.size == DEFAULT_CACHE_SIZE


@pytest.mark.parametrize(
    ("params", "field"),
    [
        ({"rho": 0.0}, "rho"),
        ({"rho": 1.5}, "rho"),
        ({"rho": float("nan")}, "rho"),
        ({"ants": 0}, "ants"),
        ({"cycles": 0}, "cycles"),
        ({"cycles": 2.5}, "cycles"),
        ({"alpha": -0.1}, "alpha"),
        ({"beta": -1}, "beta"),
        ({"criterion": 0}, "criterion"),
        ({"criterion": 4}, "criterion"),
        ({"heuristic": "distance"}, "heuristic"),
        ({"local_search": "2opt"}, "local_search"),
        ({"local_search_scope": "some"}, "local_search_scope"),
        ({"candidates": "knn"}, "candidates"),
        ({"tau0": 0.0}, "tau0"),
        ({"q": -1.0}, "q"),
        ({"stagnation": 0}, "stagnation"),
        ({"time_limit": 0}, "time_limit"),
        ({"elitist_weight": -1}, "elitist_weight"),
        ({"ant": 3}, "ant"),
    ],
)
def test_bad_parameters_name_the_field(params: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        mwt.solve(uniform(10, 0), "aco", seed=0, **params)


def test_bad_seed() -> None:
    with pytest.raises(ValueError, match="seed"):
        mwt.solve(uniform(10, 0), "aco", seed=-1, **FAST)


def test_rho_one_is_allowed_and_the_core_rejects_an_unknown_weight() -> None:
    # Parameter ranges are checked once, at the Python boundary (see
    # test_bad_parameters_name_the_field); the binding still converts names.
    assert mwt.solve(uniform(15, 0), "aco", seed=0, rho=1.0, **FAST).valid
    inst = aco_instance(uniform(15, 0))
    params = {k: v for k, v in dataclasses.asdict(AcoParams()).items() if k != "candidates"}
    with pytest.raises(ValueError, match="weight"):
        inst.run("manhattan", 0, params)
    with pytest.raises(ValueError, match="does not know parameter.*candidates"):
        inst.run("squared", 0, {**params, "candidates": "all"})


def test_bad_points_rejected() -> None:
    with pytest.raises(ValueError, match="duplicate"):
        mwt.solve(np.array([[0, 0], [1, 0], [0, 1], [1, 0]], float), "aco", seed=0)
    # Without start edges every pair is free and the all-pairs crossing
    # table's size limit (about n = 340) applies; the RNG start leaves about
    # 7n free pairs, found without the table.
    with pytest.raises(ValueError, match="crossing table"):
        _core.AcoInstance(uniform(400, 0), "all", "none")
    assert _core.AcoInstance(uniform(400, 0), "all", "rng").n_candidates < 10 * 400


def _ld40() -> list:
    return load_collection("LD", n=[40])


def test_quality_beats_delaunay_on_ld40_reduced() -> None:
    """Paper's best setting (beta=5, elitist), reduced budget: best <= Delaunay."""
    for inst in _ld40()[:4]:
        dw = mwt.solve(inst, "delaunay", weight="squared").weight
        r = mwt.solve(inst, "aco", weight="squared", seed=1, beta=5, elitist=True, cycles=40)
        assert r.weight <= dw, (inst.id, r.weight, dw)


@pytest.mark.slow
def test_quality_beats_delaunay_on_ld40_full_paper_run() -> None:
    for inst in _ld40():
        dw = mwt.solve(inst, "delaunay", weight="squared").weight
        r = mwt.solve(inst, "aco", weight="squared", seed=1, beta=5, rho=0.25, elitist=True)
        assert r.weight < dw, (inst.id, r.weight, dw)


def test_progress_bar_and_bad_progress() -> None:
    r = mwt.solve(uniform(20, 3), "aco", seed=0, cycles=12, ants=3, progress=True)
    assert r.valid and r.info["iterations"] == 12
    with pytest.raises(ValueError, match="progress"):
        mwt.solve(uniform(20, 3), "aco", seed=0, cycles=2, ants=3, progress="yes")
