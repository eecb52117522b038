"""Same seeds, same bits: every pinned case of tests/golden/i10_cases.py
(recorded from the tree before the solver-contract redesign of issue 10)
gives the same edges, weight, evaluations, trace and stop as then."""

from __future__ import annotations

import json

import pytest
from golden.i10_cases import CASES, PINNED, _instances, case_id, fingerprint, run_case

_PINNED = json.loads(PINNED.read_text())


@pytest.fixture(scope="module")
def instances():  # type: ignore[no-untyped-def]
    return _instances()


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_same_bits_as_before_the_redesign(case, instances) -> None:  # type: ignore[no-untyped-def]
    want = _PINNED[case_id(case)]
    got = fingerprint(run_case(case, instances))
    assert got["edges_sha"] == want["edges_sha"]
    assert got["weight"] == want["weight"]
    assert got["evaluations"] == want["evaluations"]
    assert got["trace"] == want["trace"]
    assert got["info"] == want["info"]
