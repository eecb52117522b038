"""The GA solver ``"ga"`` (GMWT of Qin, Wang & Gong) through the public API.

Operator-level properties (crossover offspring, P_min's boundary, flips,
validity of every string of every generation) are Rust tests in
``crates/mwt-core/tests/ga.rs``; here: the facade, parameters, the trace,
determinism, progress, and quality against greedy on the paper's instances.
"""

from __future__ import annotations

import numpy as np
import pytest

import mwt
from mwt.instances import levcopoulos, load_collection
from mwt.solvers import get_solver


def _points(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(0.0, 1000.0, (n, 2))


@pytest.fixture(scope="module")
def pts40() -> np.ndarray:
    return _points(40, 3)


def test_valid_result_and_trace(pts40: np.ndarray) -> None:
    r = mwt.solve(pts40, "ga", seed=1, popsize=20, generations=60)
    assert r.valid, r.validation
    t = r.trace
    for key in (
        "iteration",
        "evaluations",
        "seconds",
        "best",
        "population_mean",
        "population_worst",
        "crossovers",
        "mutations",
    ):
        assert len(t[key]) == 61, key
    best = t["best"]
    assert t["iteration"].tolist() == list(range(61))  # row 0: the initial population
    assert np.all(np.diff(best) <= 0), "elitism: the best weight never increases"
    assert np.all(t["population_worst"] >= t["population_mean"])
    assert np.all(t["population_mean"] >= best)
    assert t["evaluations"][0] == 20 and t["evaluations"][-1] == r.evaluations
    assert np.all(np.diff(t["evaluations"]) >= 0) and np.all(np.diff(t["seconds"]) >= 0)
    # The trace holds the exact fixed-point weight converted to f64 (an ulp
    # off the canonical sum; crates/mwt-core/tests/ga.rs checks the core's
    # weight is bitwise the canonical total).
    assert abs(best[-1] - r.weight) <= 1e-13 * r.weight
    assert t["crossovers"][0] == 0 and t["crossovers"][1:].sum() > 0
    assert t["mutations"][1:].sum() > 0
    assert best[-1] < best[0]
    assert r.info["stop_reason"] == "iterations" and r.info["iterations"] == 60
    assert r.info["memory_bytes"] > 0
    assert r.evaluations > 20


@pytest.mark.parametrize(
    "params",
    [
        {"init": "delaunay_flips", "selection": "roulette"},
        {"init": "greedy_noise", "selection": "linear_scaling", "mutation": "per_string"},
        {"selection": "rank", "local_search": "flip", "C1": 0.2, "C2": 0.5},
        {"selection": "tournament", "tournament_size": 3, "popsize": 7},
    ],
)
def test_variants_are_valid(pts40: np.ndarray, params: dict) -> None:
    r = mwt.solve(pts40, "ga", seed=2, **{"popsize": 12, "generations": 30, **params})
    assert r.valid, r.validation
    assert np.all(np.diff(r.trace["best"]) <= 0)


def test_squared_weight(pts40: np.ndarray) -> None:
    r = mwt.solve(pts40, "ga", weight="squared", seed=4, popsize=10, generations=20)
    assert r.valid and r.weight_type == "squared"
    assert abs(r.trace["best"][-1] - r.weight) <= 1e-13 * r.weight


def test_deterministic_per_seed(pts40: np.ndarray) -> None:
    kw = {"popsize": 16, "generations": 40}
    a = mwt.solve(pts40, "ga", seed=11, **kw)
    b = mwt.solve(pts40, "ga", seed=11, **kw)
    c = mwt.solve(pts40, "ga", seed=12, **kw)
    assert np.array_equal(a.edges, b.edges)
    assert a.weight.hex() == b.weight.hex()
    for k in a.trace:
        if k != "seconds":
            assert np.array_equal(a.trace[k], b.trace[k]), k
    assert not np.array_equal(a.trace["population_mean"], c.trace["population_mean"])


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("popsize", 1),
        ("generations", 0),
        ("Pc", 1.5),
        ("Pm", -0.01),
        ("C", 2.0),
        ("C1", -0.5),
        ("eps", -1.0),
        ("init", "random"),
        ("selection", "best"),
        ("mutation", "per_bit"),
        ("local_search", "2opt"),
        ("tournament_size", 99),
        ("time_limit", 0.0),
    ],
)
def test_bad_params_name_the_field(pts40: np.ndarray, field: str, value: object) -> None:
    # One format for every parameter: "<solver>: <name> = <value>: allowed <values>".
    with pytest.raises(ValueError, match=rf"^ga: {field} = {value!r}: allowed "):
        mwt.solve(pts40, "ga", seed=0, **{field: value})
    with pytest.raises(ValueError, match=rf"^{field} = "):
        get_solver("ga").make_params(**{field: value})


def test_unknown_param(pts40: np.ndarray) -> None:
    with pytest.raises(ValueError, match="unknown parameter.*popsise"):
        mwt.solve(pts40, "ga", popsise=10)


def test_termination_conditions(pts40: np.ndarray) -> None:
    r = mwt.solve(pts40, "ga", seed=0, popsize=10, generations=10_000, eps=1.0)
    assert (r.info["stop_reason"], r.info["iterations"]) == ("converged", 1)
    r = mwt.solve(pts40, "ga", seed=0, popsize=10, generations=10_000, target_weight=1e12)
    assert r.info["stop_reason"] == "target"
    r = mwt.solve(pts40, "ga", seed=0, popsize=10, generations=10**9, time_limit=0.2)
    assert r.info["stop_reason"] == "time_limit" and r.valid


def test_progress_callback(pts40: np.ndarray) -> None:
    calls: list[tuple[int, int, float]] = []
    r = mwt.solve(
        pts40, "ga", seed=0, popsize=10, generations=30, progress=lambda *a: calls.append(a)
    )
    assert calls, "called at least after the last generation"
    assert calls[-1][0] == 30 and calls[-1][1] == 30
    assert abs(calls[-1][2] - r.weight) <= 1e-13 * r.weight

    def boom(done: int, total: int, best: float) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        mwt.solve(pts40, "ga", seed=0, popsize=10, generations=10**9, progress=boom)
    r = mwt.solve(pts40, "ga", seed=0, popsize=10, generations=5, progress=True)
    assert r.valid
    with pytest.raises(ValueError, match="progress must be None, a bool or a callable"):
        mwt.solve(pts40, "ga", seed=0, popsize=10, generations=5, progress="yes")


def test_levcopoulos_far_better_than_greedy() -> None:
    # Paper, Example 1: GT is 159 % of GMWT. Measured with the defaults and
    # 300 generations, seeds 0-4: LEV49 ratio 1.598-1.599 (greedy 524.75,
    # GA 328.2-328.4); assert 1.5.
    inst = levcopoulos(49)
    gt = mwt.solve(inst, "greedy").weight
    r = mwt.solve(inst, "ga", seed=0, generations=300)
    assert r.valid
    assert gt / r.weight >= 1.5, (gt, r.weight)


@pytest.mark.slow
def test_levcopoulos_100_far_better_than_greedy() -> None:
    # Measured (300 generations, seeds 0-4): ratio 2.059-2.064; assert 1.9.
    inst = levcopoulos(100)
    gt = mwt.solve(inst, "greedy").weight
    r = mwt.solve(inst, "ga", seed=0, generations=300)
    assert r.valid and gt / r.weight >= 1.9


def test_ld40_1_reaches_greedy_quickly_with_rank_selection() -> None:
    # Measured on LD40-1: rank selection, 1000 generations, seeds 0-4 all
    # end at 22812.149 < GT 22812.945.
    inst = load_collection("LD", n=[40], ids=[1])[0]
    gt = mwt.solve(inst, "greedy").weight
    best = min(
        mwt.solve(inst, "ga", seed=s, selection="rank", generations=1000).weight for s in (0, 1)
    )
    assert best <= gt


@pytest.mark.slow
def test_ld40_best_of_10_runs_at_most_greedy() -> None:
    for inst in load_collection("LD", n=[40]):
        gt = mwt.solve(inst, "greedy").weight
        runs = [mwt.solve(inst, "ga", seed=s) for s in range(10)]
        assert all(r.valid for r in runs)
        best = min(r.weight for r in runs)
        assert best <= gt, (inst.id, best, gt)
