"""The accepted coordinate range (0, or 2^-142 <= |c| <= 2^201) is checked once, at
input, with a message that states it, and every solver and the validator are
right on every point set inside it, at both ends."""

from __future__ import annotations

import numpy as np
import pytest

import mwt
from mwt import _core

SOLVERS = ["delaunay", "greedy", "exact", "aco", "ga"]
QUICK = {"aco": {"cycles": 5, "ants": 5}, "ga": {"generations": 20, "popsize": 10}}


def _unit(n: int = 30, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).random((n, 2))


def test_the_limits_are_spades():
    assert _core.COORD_MAX == 2.0**201 and _core.COORD_MIN == 2.0**-142


def _legs(leg: float) -> np.ndarray:
    """The issue's case: a right triangle with legs ``leg`` at the origin among unit points."""
    return np.vstack([_unit(), [[0.0, 0.0], [leg, 0.0], [0.0, leg]]])


CASES = {
    "legs of 1e-170 among unit points": (_legs(1e-170), "point 31 at (1e-170, 0)", "2^-142"),
    "uniform points scaled to 1e100": (_unit() * 1e100, "point 0 at (", "2^201"),
}


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("solver", SOLVERS)
def test_out_of_range_inputs_are_refused_with_the_limit(case, solver):
    pts, where, limit = CASES[case]
    with pytest.raises(ValueError, match="is out of range") as e:
        mwt.solve(pts, solver, seed=1, **QUICK.get(solver, {}))
    assert where in str(e.value) and limit in str(e.value)
    assert len(str(e.value)) < 300  # numbers in scientific notation, not 100 digits


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_validator_refuses_them_too(case):
    pts, _, limit = CASES[case]
    edges = np.array([[0, 1], [1, 2], [0, 2]])
    with pytest.raises(ValueError, match=limit.replace("^", r"\^")):
        mwt.validate(pts, edges)


M = 2.0**-142
BOUNDARY = {
    "legs of 2^-142 among unit points": np.vstack([_unit(), [[0, 0], [M, 0], [0, M], [M, M]]]),
    "uniform in [-2^201, 2^201]^2": (_unit() * 2 - 1) * 2.0**201,
    "legs of 2^148 at 2^200": np.vstack(
        [2.0**200 + np.array([[0, 0], [2.0**148, 0], [0, 2.0**148]]), _unit(20) * 2.0**200]
    ),
    "legs of 2^-52 at unit scale": np.vstack([[[1, 1], [1 + 2**-52, 1], [1, 1 + 2**-52]], _unit()]),
}


@pytest.mark.parametrize("weight", ["euclidean", "squared"])
@pytest.mark.parametrize("case", sorted(BOUNDARY))
def test_every_solver_is_right_at_the_ends_of_the_range(case, weight):
    pts = BOUNDARY[case]
    _core.check_points(pts)  # inside the range
    results = {s: mwt.solve(pts, s, weight=weight, seed=1, **QUICK.get(s, {})) for s in SOLVERS}
    for s, r in results.items():
        assert r.valid, (s, r.validation.problems)
        assert np.isfinite(r.weight) and r.weight > 0
    exact = results["exact"].weight
    assert all(exact <= r.weight for r in results.values())
