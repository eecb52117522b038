"""Golden outputs: each solver's bits on fixed cases, pinned to its behaviour version.

Every registered solver declares a behaviour ``version`` (``SolverSpec.version``);
records carry it as ``solver_version`` and a resumed study reports stored runs
made by another version (``runner.stale``). This test is what makes the
version honest: it recomputes each case and compares the edges, the weight
(bitwise), the evaluation count, the stop reason and every trace series but
the seconds with ``tests/golden/solvers.json``.

- Output changed, version unchanged: the test fails. If the change is
  intended, bump the version in the solver's registration and regenerate;
  otherwise it is a regression (a refactor must keep the bits).
- Version changed: regenerate the file (``python tests/test_golden.py --update``).
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import mwt
from mwt.instances import load_instance, uniform
from mwt.solvers import get_solver

GOLDEN = Path(__file__).parent / "golden" / "solvers.json"

_ACO = dict(cycles=40, ants=10)
#: case id -> (solver, instance, weight, seed, params)
CASES: dict[str, tuple[str, str, str, int | None, dict[str, Any]]] = {
    "aco-u30-squared-b5-elit": ("aco", "u30", "squared", 3, {**_ACO, "beta": 5.0}),
    "aco-u30-euclidean-b1-plain": (
        "aco",
        "u30",
        "euclidean",
        4,
        {**_ACO, "beta": 1.0, "rho": 0.5, "elitist": False},
    ),
    "aco-ld40-squared-e5": (
        "aco",
        "LD40-1",
        "squared",
        0,
        {**_ACO, "elitist_weight": 5.0, "rho": 0.1},
    ),
    "ga-u30-default": ("ga", "u30", "euclidean", 3, {"popsize": 20, "generations": 60}),
    "ga-ld40-flip-tournament": (
        "ga",
        "LD40-1",
        "euclidean",
        5,
        {"popsize": 16, "generations": 30, "selection": "tournament", "local_search": "flip"},
    ),
    "sa-u30-default": ("sa", "u30", "euclidean", 3, {}),
    "sa-ld40-squared-delaunay": (
        "sa",
        "LD40-1",
        "squared",
        4,
        {"start": "delaunay", "alpha": 0.9, "sweeps": 2.0},
    ),
    "hc-u30-first-random": ("hc", "u30", "euclidean", 3, {"start": "random"}),
    "hc-ld40-random-squared": (
        "hc",
        "LD40-1",
        "squared",
        5,
        {"start": "random", "variant": "random"},
    ),
    "hc-lev49-best": ("hc", "LEV49", "euclidean", 0, {"variant": "best"}),
    "greedy-ld40": ("greedy", "LD40-1", "euclidean", None, {}),
    "greedy-lev49": ("greedy", "LEV49", "euclidean", None, {}),
    "delaunay-ld40": ("delaunay", "LD40-1", "euclidean", None, {}),
    "exact-ld40-euclidean": ("exact", "LD40-1", "euclidean", None, {}),
    "exact-ld40-squared": ("exact", "LD40-1", "squared", None, {}),
    "exact-lev49": ("exact", "LEV49", "euclidean", None, {}),
}


def _instance(name: str) -> Any:
    return uniform(30, seed=11) if name == "u30" else load_instance(name)


def _sha(a: Any) -> str:
    arr = np.ascontiguousarray(np.asarray(a))
    if arr.dtype.kind == "f":
        arr = arr.astype("<f8")
    elif arr.dtype.kind in "iub":
        arr = arr.astype("<i8")
    return hashlib.sha256(arr.tobytes()).hexdigest()[:16]


def digest(case: str) -> dict[str, Any]:
    solver, inst, weight, seed, params = CASES[case]
    r = mwt.solve(_instance(inst), solver, weight=weight, seed=seed, **params)
    assert r.valid, r.validation
    return {
        "edges": _sha(r.edges),
        "weight": r.weight.hex(),
        "evaluations": int(r.evaluations),
        "stop_reason": r.info.get("stop_reason"),
        "trace": {k: _sha(v) for k, v in sorted(r.trace.items()) if k != "seconds"},
    }


def _golden() -> dict[str, Any]:
    return json.loads(GOLDEN.read_text())


@pytest.mark.parametrize("case", sorted(CASES))
def test_solver_output_matches_its_version(case: str) -> None:
    solver = CASES[case][0]
    golden = _golden()
    version = get_solver(solver).version
    pinned = golden["versions"][solver]
    assert version == pinned, (
        f"{solver} is version {version} but tests/golden/solvers.json pins version {pinned}: "
        "check that the change of output is intended, then `python tests/test_golden.py --update`"
    )
    assert case in golden["cases"], "new case: `python tests/test_golden.py --update`"
    got = digest(case)
    assert got == golden["cases"][case], (
        f"{solver} output changed on {case} but its version is still {version}. If intended, "
        f"bump `version=` in {solver}'s registration (mwt/solvers/) and run "
        "`python tests/test_golden.py --update`; otherwise this is a regression."
    )


def test_every_registered_solver_is_pinned() -> None:
    from mwt.solvers.registry import SOLVERS, _load_builtin

    _load_builtin()
    pinned = _golden()["versions"]
    covered = {CASES[c][0] for c in CASES}
    assert set(SOLVERS) <= set(pinned) and set(SOLVERS) <= covered, (
        "every solver needs a golden case in tests/test_golden.py and a pinned version"
    )


def update() -> None:
    from mwt.solvers.registry import SOLVERS, _load_builtin

    _load_builtin()
    data = {
        "versions": {name: spec.version for name, spec in sorted(SOLVERS.items())},
        "cases": {case: digest(case) for case in sorted(CASES)},
    }
    GOLDEN.parent.mkdir(exist_ok=True)
    GOLDEN.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    print(f"wrote {GOLDEN} ({len(CASES)} cases)")


if __name__ == "__main__":
    if sys.argv[1:] != ["--update"]:
        sys.exit("usage: python tests/test_golden.py --update")
    update()
