"""Solvers "sa" (simulated annealing) and "hc" (hill climbing) over edge
flips: validity on every input, start, variant and weight; determinism per
seed; the exact optimum is never above them; they beat greedy on the
Levcopoulos sets; hill climbing ends in a local optimum (checked here
independently of the core); SA at T0 = 0 is a descent; the trace and info
protocol; budgets, progress, cancel and bad parameters. The move delta and
the cooling schedule are unit-tested in Rust
(crates/mwt-core/src/flip_search/)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from point_sets import clustered, grid_with_random_integers, integer_grid, uniform

import mwt
from mwt.instances import levcopoulos, load_collection
from mwt.solvers import get_solver
from mwt.solvers.hc import HcParams
from mwt.solvers.sa import SaParams

SOLVERS = ("sa", "hc")
STARTS = ("delaunay", "greedy", "random")


INPUTS = {
    "uniform": uniform(35, 1),
    "clustered": clustered(40, 2),
    "integer_grid": integer_grid(6, 5),
    "integer_random": grid_with_random_integers(60, 3),
    "LEV25": load_collection("LEV", n=[25])[0].points,
}


# --- an independent local-optimum check (numpy, float predicates) -----------------------


def improving_flips(pts: np.ndarray, edges: np.ndarray, weight: str) -> list[tuple[int, int]]:
    """Interior edges whose flip is legal (strictly convex quadrilateral) and
    strictly lowers the weight, found from the edge list alone: the two
    triangles of edge a-b are the neighbours of a angularly next to b on each
    side. Float orientation is exact on the integer inputs and safe on
    uniform ones."""
    nbrs: dict[int, list[int]] = {}
    for a, b in edges.tolist():
        nbrs.setdefault(a, []).append(b)
        nbrs.setdefault(b, []).append(a)

    def orient(p: int, q: int, r: int) -> float:
        (px, py), (qx, qy), (rx, ry) = pts[p], pts[q], pts[r]
        return (qx - px) * (ry - py) - (qy - py) * (rx - px)

    def w(p: int, q: int) -> float:
        dx, dy = pts[p][0] - pts[q][0], pts[p][1] - pts[q][1]
        d2 = dx * dx + dy * dy
        return math.sqrt(d2) if weight == "euclidean" else d2

    def apex(a: int, b: int, side: int) -> int | None:
        # The neighbour c of a on the given side of a->b with the smallest angle b-a-c.
        base = math.atan2(pts[b][1] - pts[a][1], pts[b][0] - pts[a][0])
        best, best_angle = None, math.inf
        for c in nbrs[a]:
            if c == b or np.sign(orient(a, b, c)) != side:
                continue
            ang = (math.atan2(pts[c][1] - pts[a][1], pts[c][0] - pts[a][0]) - base) * side
            ang %= 2 * math.pi
            if ang < best_angle:
                best, best_angle = c, ang
        return best if best is not None and b in nbrs[best] else None

    found = []
    for a, b in edges.tolist():
        c, d = apex(a, b, 1), apex(a, b, -1)
        if c is None or d is None:
            continue  # a hull edge
        convex = orient(c, d, a) * orient(c, d, b) < 0
        if convex and w(c, d) < w(a, b):
            found.append((a, b))
    return found


def test_the_independent_check_finds_improving_flips() -> None:
    # A random triangulation of uniform points has many; an HC result has none.
    pts = uniform(40, 5)
    start = mwt.solve(pts, "hc", seed=1, start="random", max_evaluations=1)
    assert len(improving_flips(pts, start.edges, "euclidean")) > 5
    assert (
        improving_flips(pts, mwt.solve(pts, "hc", seed=1, start="random").edges, "euclidean") == []
    )


# --- validity, optimality, determinism -------------------------------------------------


@pytest.mark.parametrize("name", sorted(INPUTS))
@pytest.mark.parametrize("start", STARTS)
def test_valid_on_every_input_and_start(name: str, start: str) -> None:
    pts = INPUTS[name]
    for weight in ("euclidean", "squared"):
        sa = mwt.solve(pts, "sa", weight=weight, seed=2, start=start, alpha=0.8)
        assert sa.valid, sa.validation.problems
        for variant in ("first", "best", "random"):
            hc = mwt.solve(pts, "hc", weight=weight, seed=2, start=start, variant=variant)
            assert hc.valid, hc.validation.problems
            assert hc.info["stop_reason"] == "local_optimum"
            assert improving_flips(pts, hc.edges, weight) == [], (variant, start, weight)
            assert hc.weight <= hc.info["start_weight"] * (1 + 1e-12)


@pytest.mark.parametrize("weight", ["euclidean", "squared"])
def test_exact_is_never_above(weight: str) -> None:
    for seed, pts in enumerate([uniform(40, 11), INPUTS["integer_random"], INPUTS["LEV25"]]):
        ex = mwt.solve(pts, "exact", weight=weight)
        assert ex.info["optimal"]
        runs = [mwt.solve(pts, "sa", weight=weight, seed=seed)]
        runs += [
            mwt.solve(pts, "hc", weight=weight, seed=seed, variant=v, start=s)
            for v in ("first", "best", "random")
            for s in STARTS
        ]
        for r in runs:
            assert r.valid
            assert ex.weight <= r.weight * (1 + 1e-12), (r.solver, r.params)


@pytest.mark.parametrize(
    ("solver", "params"),
    [
        ("sa", {}),
        ("sa", {"start": "delaunay", "p0": 0.2}),
        ("hc", {"start": "random"}),
        ("hc", {"variant": "random"}),
        ("hc", {"variant": "best", "start": "random"}),
    ],
)
def test_deterministic_per_seed_and_seeds_differ(solver: str, params: dict) -> None:
    pts = uniform(60, 12)
    a = mwt.solve(pts, solver, weight="squared", seed=5, **params)
    b = mwt.solve(pts, solver, weight="squared", seed=5, **params)
    assert a.weight.hex() == b.weight.hex()
    assert np.array_equal(a.edges, b.edges)
    for k in a.trace:
        if k != "seconds":
            assert np.array_equal(a.trace[k], b.trace[k]), k
    others = [mwt.solve(pts, solver, weight="squared", seed=s, **params) for s in (6, 7)]
    assert any(not np.array_equal(a.trace["current"], o.trace["current"]) for o in others)


def test_deterministic_starts_do_not_depend_on_the_seed_for_best_improvement() -> None:
    pts = uniform(50, 13)
    runs = [mwt.solve(pts, "hc", seed=s, variant="best") for s in (0, 1, 2)]
    assert len({r.weight.hex() for r in runs}) == 1


def test_beat_greedy_on_levcopoulos_sets() -> None:
    # Measured 2026-12-16, seeds 0-2, defaults: LEV100 greedy 1356.77 (gap 106.6 % to
    # the exact 656.57); sa gaps 10.0 / 0.0 / 0.0 %, hc (delaunay start) 20.6 %.
    # LEV49 (GA paper's Example 1): greedy 524.75, hc 385.63; sa from Delaunay 355.14.
    for inst, solvers in [
        (levcopoulos(100), [("sa", {}), ("hc", {}), ("hc", {"variant": "best"})]),
        (
            levcopoulos(49),
            [("sa", {"start": "delaunay"}), ("hc", {}), ("hc", {"variant": "random"})],
        ),
    ]:
        gt = mwt.solve(inst, "greedy").weight
        for solver, params in solvers:
            r = mwt.solve(inst, solver, seed=0, **params)
            assert r.valid
            assert gt / r.weight >= 1.2, (inst.id, solver, params, gt, r.weight)


def test_zero_temperature_is_a_descent() -> None:
    pts = uniform(70, 14)
    r = mwt.solve(pts, "sa", seed=3, t0=0.0, start="random")
    assert r.valid and r.info["t0"] == 0.0 and r.info["accepted_uphill"] == 0
    cur = r.trace["current"]
    assert np.all(np.diff(cur) <= 0)
    assert np.array_equal(cur, r.trace["best"])
    assert np.all(r.trace["temperature"] == 0.0)
    assert r.weight < r.info["start_weight"]
    # A descent with a long enough schedule ends in a local optimum (no improving flip left).
    r = mwt.solve(pts, "sa", seed=3, t0=0.0, start="random", sweeps=20)
    assert improving_flips(pts, r.edges, "euclidean") == []


# --- protocol: trace, info, stops, progress --------------------------------------------


def test_sa_trace_and_info() -> None:
    r = mwt.solve(uniform(45, 15), "sa", seed=1, alpha=0.9)
    t = r.trace
    steps = r.info["temperature_steps"]
    assert steps == math.floor(math.log(1e-3) / math.log(0.9)) + 1 == 66
    assert set(t) == {"iteration", "evaluations", "seconds", "best", "current", "temperature"}
    assert all(len(v) == steps for v in t.values())
    assert np.array_equal(t["iteration"], np.arange(1, steps + 1))
    assert np.all(np.diff(t["evaluations"]) == r.info["moves_per_temperature"])
    assert t["evaluations"][-1] == r.evaluations
    assert np.all(np.diff(t["seconds"]) >= 0)
    assert np.all(np.diff(t["best"]) <= 0) and np.all(t["best"] <= t["current"])
    temp = t["temperature"]
    assert temp[0] == r.info["t0"] > 0
    assert np.allclose(temp[1:] / temp[:-1], 0.9, rtol=1e-12, atol=0)
    assert abs(t["best"][-1] - r.weight) <= 1e-12 * r.weight
    assert r.info["stop_reason"] == "iterations" and r.info["iterations"] == steps
    m = r.info["interior_edges"]
    assert r.info["moves_per_temperature"] == m
    moves = steps * m
    assert r.info["flips"] + r.info["rejected"] + r.info["illegal"] == moves
    assert r.info["accepted_uphill"] > 0 and r.info["memory_bytes"] > 0


def test_hc_trace_and_info() -> None:
    pts = uniform(45, 16)
    for variant in ("first", "best", "random"):
        r = mwt.solve(pts, "hc", seed=1, start="random", variant=variant)
        t = r.trace
        assert set(t) == {"iteration", "evaluations", "seconds", "best", "current"}
        assert len({len(v) for v in t.values()}) == 1
        assert np.array_equal(t["best"], t["current"])
        assert np.all(np.diff(t["best"]) <= 0)
        assert t["evaluations"][-1] == r.evaluations
        assert r.info["iterations"] == len(t["iteration"])
        m = r.info["interior_edges"]
        if variant == "first":
            # One pass per iteration, the last one without a flip.
            assert np.array_equal(t["evaluations"], m * t["iteration"])
            assert t["best"][-1] == t["best"][-2]
        else:
            assert np.all(np.diff(t["evaluations"][:-1]) >= m)
        assert r.info["flips"] > 0


@pytest.mark.parametrize("solver", SOLVERS)
def test_budgets(solver: str) -> None:
    pts = uniform(60, 17)
    kw = {"start": "random", "seed": 0}
    r = mwt.solve(pts, solver, max_evaluations=500, **kw)
    assert (r.info["stop_reason"], r.evaluations) == ("evaluations", 500) and r.valid
    r = mwt.solve(pts, solver, target_weight=1e300, **kw)
    assert r.info["stop_reason"] == "target" and r.valid
    # The clock starts after the start triangulation; a descent of 3000 points from a
    # random start takes far longer than 0.2 ms, an SA of 2000 sweeps per step longer still.
    slow = {"sweeps": 2000.0} if solver == "sa" else {}
    r = mwt.solve(uniform(3000, 18), solver, time_limit=2e-4, **kw, **slow)
    assert r.info["stop_reason"] == "time_limit" and r.valid
    assert r.trace["seconds"][-1] < 5


def test_sa_stagnation() -> None:
    r = mwt.solve(uniform(40, 19), "sa", seed=0, t0=0.0, alpha=0.99, stagnation=3)
    assert r.info["stop_reason"] == "stagnation"
    best = r.trace["best"]
    assert np.all(best[-3:] == best[-4]) and best[-4] < best[-5]


@pytest.mark.parametrize("solver", SOLVERS)
def test_progress_and_cancel(solver: str) -> None:
    pts = uniform(80, 20)
    calls: list[tuple[int, int, float]] = []

    def progress(done: int, total: int, best: float) -> bool:
        calls.append((done, total, best))
        return done < 3

    kw = {"start": "random"} if solver == "hc" else {}
    r = mwt.solve(pts, solver, seed=0, progress=progress, **kw)
    assert [c[0] for c in calls] == [1, 2, 3]
    assert r.info["stop_reason"] == "cancelled" and r.valid and r.info["iterations"] == 3
    assert calls[-1][2] == r.trace["best"][-1]
    assert all(c[1] == (135 if solver == "sa" else 0) for c in calls)
    calls.clear()
    mwt.solve(pts, solver, seed=0, progress=lambda *a: calls.append(a), progress_every=4, **kw)
    done = [c[0] for c in calls]
    assert all(d % 4 == 0 for d in done[:-1]) and len(done) >= 2

    def boom(done: int, total: int, best: float) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        mwt.solve(pts, solver, seed=0, progress=boom, **kw)
    assert mwt.solve(pts, solver, seed=0, progress=True, **kw).valid
    with pytest.raises(ValueError, match="progress must be None, a bool or a callable"):
        mwt.solve(pts, solver, seed=0, progress="yes")


@pytest.mark.parametrize(
    ("solver", "field", "value"),
    [
        ("sa", "t0", -1.0),
        ("sa", "t0", float("nan")),
        ("sa", "p0", 1.0),
        ("sa", "p0", 0),
        ("sa", "alpha", 1.0),
        ("sa", "sweeps", 0),
        ("sa", "t_final_ratio", 1.5),
        ("sa", "stagnation", 0),
        ("sa", "start", "lmt"),
        ("sa", "max_evaluations", 0),
        ("sa", "time_limit", 0),
        ("sa", "progress_every", 0),
        ("hc", "variant", "steepest"),
        ("hc", "start", "rng"),
        ("hc", "max_evaluations", 2.5),
        ("hc", "target_weight", float("nan")),
    ],
)
def test_bad_parameters_name_the_field(solver: str, field: str, value: object) -> None:
    # The declaration's one error format: "<solver>: <field> = <value>: allowed <range>".
    with pytest.raises(ValueError, match=rf"^{solver}: {field} = .*: allowed"):
        mwt.solve(uniform(10, 0), solver, seed=0, **{field: value})
    with pytest.raises(ValueError, match=rf"^{field} = .*: allowed"):
        get_solver(solver).param_spec(field).check(value)


def test_core_checks_too_and_refuses_what_cannot_finish() -> None:
    from mwt import _core

    pts = uniform(10, 0)
    with pytest.raises(ValueError, match="alpha.*temperature steps"):
        mwt.solve(pts, "sa", seed=0, alpha=0.999999, t_final_ratio=1e-9)
    # The binding takes the resolved parameter dict, as the facade passes it.
    sa = dataclasses.asdict(SaParams())
    hc = dataclasses.asdict(HcParams(start="random"))
    with pytest.raises(ValueError, match="p0"):
        _core.sa_solve(pts, "euclidean", 0, {**sa, "p0": 2.0})
    with pytest.raises(ValueError, match="start 'random'.*n <= 20000"):
        _core.hc_solve(uniform(20_001, 0), "euclidean", 0, hc)
    with pytest.raises(ValueError, match="weight"):
        _core.hc_solve(pts, "manhattan", 0, hc)
    with pytest.raises(ValueError, match="parameter 'variant' was not passed"):
        _core.hc_solve(pts, "euclidean", 0, {k: v for k, v in hc.items() if k != "variant"})
    with pytest.raises(ValueError, match="seed"):
        mwt.solve(pts, "hc", seed=-1)
    # The parameter objects derive from the declarations, defaults included.
    assert (SaParams().start, SaParams().alpha, HcParams().variant) == ("random", 0.95, "first")
    with pytest.raises(ValueError, match="unknown parameter.*variant"):
        mwt.solve(pts, "sa", variant="first")


def test_three_points_and_collinear_rows() -> None:
    tri = np.array([[0, 0], [1, 0], [0, 1]], dtype=float)
    for solver in SOLVERS:
        r = mwt.solve(tri, solver, seed=0)
        assert r.valid and r.info["stop_reason"] == "local_optimum" and r.info["flips"] == 0
    row = np.array([[x, 0] for x in range(8)] + [[3.5, 1.0]], dtype=float)
    for solver in SOLVERS:
        assert mwt.solve(row, solver, seed=0, start="random").valid


# --- the Hydra configs, through the real runner and store ------------------------------


def test_yaml_configs_run_a_study(tmp_path) -> None:
    from runner_helpers import compose_study

    from mwt.runner.study import run_study
    from mwt.store import load_runs

    for solver, grid in [("sa", "+grid.alpha=[0.8,0.9]"), ("hc", "+grid.variant=[first,best]")]:
        cfg = compose_study(
            tmp_path,
            [f"solver={solver}", "instance.n=[20]", "repeats=2", grid, f"name={solver}"],
        )
        assert cfg.solver.start == ("random" if solver == "sa" else "delaunay")
        s = run_study(cfg)
        assert (s.done, s.failed) == (4, 0)
        df = load_runs(solver, base=tmp_path)
        assert len(df) == 4 and df["valid"].all()
        assert set(df["solver_version"]) == {f"{solver}/1"}
