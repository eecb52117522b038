"""The ACO's start edges S_0 (parameter ``start``, docs/aco.md), each on a
constructed point set: ``rng`` is the paper's Relative Neighbourhood Graph and
can exclude the optimum; ``skeleton`` (the LMT-skeleton under the run's
weight) and ``beta_skeleton`` (Cheng and Xu's beta-skeleton, Euclidean) lie in
every MWT; ``none`` starts from nothing."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mwt
from mwt.solvers import get_solver
from mwt.solvers.aco import aco_instance

#: Seven points where the RNG edge (3, 6) is not in the minimum weight
#: triangulation the exact solver certifies, under either weight (found by a
#: search over random sets with the exact solver, coordinates rounded).
P7 = np.array([[62, 71], [22, 61], [56, 47], [22, 17], [98, 10], [71, 3], [41, 56]], float)
RUN = {"ants": 5, "cycles": 20}


def edge_set(edges: np.ndarray) -> set[tuple[int, int]]:
    return {(int(a), int(b)) for a, b in edges}


def rng_brute_force(p: np.ndarray) -> set[tuple[int, int]]:
    d = np.linalg.norm(p[:, None] - p[None], axis=2)
    out = set()
    for i in range(len(p)):
        for j in range(i + 1, len(p)):
            lune = np.maximum(d[i], d[j])
            lune[[i, j]] = np.inf
            if not (lune < d[i, j]).any():
                out.add((i, j))
    return out


@pytest.mark.parametrize("weight", ["euclidean", "squared"])
def test_rng_start_is_the_papers_and_can_exclude_the_optimum(weight: str) -> None:
    start = edge_set(aco_instance(P7, "all", "rng", weight).start_edges)
    assert start == rng_brute_force(P7) and (3, 6) in start
    opt = mwt.solve(P7, "exact", weight=weight)
    assert (3, 6) not in edge_set(opt.edges)
    for seed in range(4):
        r = mwt.solve(P7, "aco", weight=weight, seed=seed, **RUN)  # start=rng: the default
        assert r.valid and (3, 6) in edge_set(r.edges)
        assert r.weight > opt.weight * (1 + 1e-9)


@pytest.mark.parametrize("weight", ["euclidean", "squared"])
def test_skeleton_start_lies_in_every_mwt(weight: str) -> None:
    opt = mwt.solve(P7, "exact", weight=weight)
    inst = aco_instance(P7, "all", "skeleton", weight)
    start = edge_set(inst.start_edges)
    assert start == edge_set(opt.info["skeleton"]) and start <= edge_set(opt.edges)
    r = mwt.solve(P7, "aco", weight=weight, seed=0, start="skeleton", **RUN)
    assert r.valid and start <= edge_set(r.edges) and r.weight == pytest.approx(opt.weight)
    assert r.info["n_start_edges"] == len(start)
    # On a larger set the skeleton is partial, and still in the optimum.
    pts = np.random.default_rng(5).uniform(0, 1000, size=(60, 2))
    opt = mwt.solve(pts, "exact", weight=weight)
    r = mwt.solve(pts, "aco", weight=weight, seed=1, start="skeleton", **RUN)
    start = edge_set(aco_instance(pts, "all", "skeleton", weight).start_edges)
    assert len(start) > 0 and start <= edge_set(opt.edges) and start <= edge_set(r.edges)


def test_beta_skeleton_start_keeps_an_edge_exactly_below_the_angle_bound() -> None:
    # Edge (0, 1) = (0, 0)-(2, 0) is in the circle-based beta-skeleton iff no
    # point sees it under more than asin(1/beta): the apex (1, h) sees it under
    # 2 atan(1/h), at the bound for h = 1 / tan(asin(1/beta) / 2).
    beta = 1.1769
    h = 1.0 / math.tan(math.asin(1.0 / beta) / 2.0)
    for scale, inside in ((1.01, True), (0.99, False)):
        pts = np.array([[0, 0], [2, 0], [1, h * scale], [1, -3.0]])
        start = edge_set(aco_instance(pts, "all", "beta_skeleton").start_edges)
        assert ((0, 1) in start) is inside, scale
    opt = mwt.solve(P7, "exact")
    start = edge_set(aco_instance(P7, "all", "beta_skeleton").start_edges)
    assert len(start) > 0 and start <= edge_set(opt.edges)
    r = mwt.solve(P7, "aco", seed=0, start="beta_skeleton", **RUN)
    assert r.valid and start <= edge_set(r.edges) and r.weight == pytest.approx(opt.weight)
    with pytest.raises(ValueError, match="start = 'beta_skeleton': allowed only with weight"):
        mwt.solve(P7, "aco", weight="squared", start="beta_skeleton", **RUN)


def test_no_start_edges() -> None:
    inst = aco_instance(P7, "all", "none")
    assert inst.n_start_edges == 0 and len(inst.start_edges) == 0
    assert inst.n_candidates == len(P7) * (len(P7) - 1) // 2
    opt = mwt.solve(P7, "exact")
    r = mwt.solve(P7, "aco", seed=0, start="none", **RUN)
    assert r.valid and r.weight == pytest.approx(opt.weight)
    for cand in ("local", "diamond"):
        pts = np.random.default_rng(6).uniform(0, 1000, size=(80, 2))
        assert mwt.solve(pts, "aco", seed=0, start="none", candidates=cand, **RUN).valid


def test_start_at_its_default_keeps_the_run_key() -> None:
    aco = get_solver("aco")
    assert aco.param_spec("start").key_omit_default
    assert "start" not in aco.run_params(aco.make_params())
    assert aco.run_params(aco.make_params(start="none"))["start"] == "none"
