"""Same seeds, same bits: every pinned case of tests/golden/i10_cases.py
(recorded from the tree before the solver-contract redesign of issue 10, in
that tree's trace and info names) gives the same edges, weight,
evaluations, trace and stop today. The pinned entries are read through the
renaming of records schema 2 (mwt.solvers.protocol): ACO ``cycles_done`` ->
``iterations``, ``best_cycle`` -> ``best_iteration``; GA ``best_weight`` ->
``best`` (the elitist population best is the best so far), ``mean_weight`` ->
``population_mean``, ``worst_weight`` -> ``population_worst``, ``stop`` ->
``stop_reason``, ``generations`` -> ``iterations`` (the fitness series, total
minus weight, are no longer reported); ``cycles``/``generations`` ->
``iterations``, ``target_weight`` -> ``target``."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
from golden.i10_cases import CASES, PINNED, _instances, case_id, fingerprint, run_case

_PINNED = json.loads(PINNED.read_text())
_STOP = {"cycles": "iterations", "generations": "iterations", "target_weight": "target"}
_RENAMED = {
    "cycles_done": "iterations",
    "best_cycle": "best_iteration",
    "stop": "stop_reason",
    "generations": "iterations",
    "best_weight": "best",
    "mean_weight": "population_mean",
    "worst_weight": "population_worst",
}
_DROPPED = ("best_fitness", "mean_fitness", "worst_fitness")


def _today(pinned: dict[str, Any]) -> dict[str, Any]:
    """A pinned entry in today's names."""
    out = dict(pinned)
    out["trace"] = {_RENAMED.get(k, k): v for k, v in pinned["trace"].items() if k not in _DROPPED}
    info = {_RENAMED.get(k, k): v for k, v in pinned["info"].items()}
    if "stop_reason" in info:
        info["stop_reason"] = _STOP.get(info["stop_reason"], info["stop_reason"])
    out["info"] = info
    return out


@pytest.fixture(scope="module")
def instances() -> dict[str, np.ndarray]:
    return _instances()


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_same_bits_as_before_the_redesign(case: tuple, instances: dict[str, np.ndarray]) -> None:
    want = _today(_PINNED[case_id(case)])
    got = fingerprint(run_case(case, instances))
    assert got["edges_sha"] == want["edges_sha"]
    assert got["weight"] == want["weight"]
    assert got["evaluations"] == want["evaluations"]
    for name, series in want["trace"].items():
        assert got["trace"][name] == series, name
    if want["trace"]:
        n = len(want["trace"]["best"])
        first = 0 if case[0] == "ga" else 1  # the GA's row 0 is the initial population
        assert got["trace"]["iteration"] == list(range(first, first + n))
    assert {k: got["info"].get(k) for k in want["info"]} == want["info"]
