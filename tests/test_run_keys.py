"""Run keys stay valid: the plans of a few ACO, GA and baseline studies (and
both papers' smoke studies) have the same run keys and resolved parameters
as before the solver-contract redesign of issue 10
(tests/golden/i10_run_keys.json, computed on that tree), so stored records
keep their keys. The smoke studies have since gained baseline parts; for
them ``solvers`` names the solvers whose runs the pinned set holds."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest
from runner_helpers import compose_study

from mwt.runner.plan import build_plan

PINNED = json.loads((Path(__file__).parent / "golden" / "i10_run_keys.json").read_text())


@pytest.mark.parametrize("study", sorted(PINNED))
def test_run_keys_are_those_of_records_made_before(tmp_path, study) -> None:  # type: ignore[no-untyped-def]
    want = PINNED[study]
    plan = build_plan(compose_study(tmp_path, want["overrides"]))
    runs = [r for r in plan.runs if r.solver in want.get("solvers", [r.solver])]
    keys = [r.key for r in runs]
    assert len(keys) == want["n_runs"]
    first = runs[0]
    assert first.params == want["first"]["params"]
    assert {k: type(v).__name__ for k, v in first.params.items()} == {
        k: type(v).__name__ for k, v in want["first"]["params"].items()
    }
    assert (first.key, first.seed) == (want["first"]["key"], want["first"]["seed"])
    assert hashlib.sha256("\n".join(sorted(keys)).encode()).hexdigest() == want["keys_sha"]
