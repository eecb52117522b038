"""Pinned outputs of the solvers before the solver-contract redesign (issue 10).

``python -m tests.golden.i10_cases`` (run on the tree before the redesign)
wrote ``i10_pinned.json``; tests/test_golden_i10.py reruns every case and
compares the bits. Each case is (solver, instance, weight, seed, params).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

PINNED = Path(__file__).with_name("i10_pinned.json")


def _instances() -> dict[str, np.ndarray]:
    from mwt.instances import load_collection

    rng = np.random.default_rng(7)
    uniform = rng.uniform(0, 1000, size=(40, 2))
    rng = np.random.default_rng(2)
    centres = rng.uniform(0, 1000, size=(4, 2))
    clustered = centres[rng.integers(0, 4, size=36)] + rng.normal(0, 15, size=(36, 2))
    grid = np.array([(x, y) for x in range(6) for y in range(5)], dtype=np.float64)
    return {
        "uniform40": uniform,
        "clustered36": clustered,
        "grid6x5": grid,
        "LEV25": load_collection("LEV", n=[25])[0].points,
    }


ACO_FAST = {"ants": 10, "cycles": 15}
GA_FAST = {"popsize": 12, "generations": 30}

CASES: list[tuple[str, str, str, int | None, dict[str, Any]]] = [
    *[
        (s, i, w, None, {})
        for s in ("delaunay", "greedy", "exact")
        for i in ("uniform40", "clustered36", "grid6x5", "LEV25")
        for w in ("euclidean", "squared")
    ],
    ("aco", "uniform40", "euclidean", 0, ACO_FAST),
    ("aco", "uniform40", "squared", 1, ACO_FAST),
    ("aco", "clustered36", "euclidean", 3, {**ACO_FAST, "criterion": 2}),
    ("aco", "grid6x5", "euclidean", 4, {**ACO_FAST, "criterion": 3}),
    ("aco", "LEV25", "squared", 5, {**ACO_FAST, "elitist": False, "beta": 1.0}),
    ("aco", "uniform40", "squared", 6, {**ACO_FAST, "heuristic": "inverse_weight", "rho": 0.5}),
    ("aco", "uniform40", "euclidean", 7, {**ACO_FAST, "local_search": "flip"}),
    (
        "aco",
        "clustered36",
        "euclidean",
        8,
        {**ACO_FAST, "local_search": "flip", "local_search_scope": "every_ant"},
    ),
    ("aco", "uniform40", "euclidean", 9, {**ACO_FAST, "candidates": "local"}),
    ("aco", "uniform40", "euclidean", 10, {**ACO_FAST, "candidates": "diamond"}),
    (
        "aco",
        "uniform40",
        "euclidean",
        11,
        {**ACO_FAST, "tau0": 0.01, "q": 2.0, "elitist_weight": 3.0, "alpha": 2.0},
    ),
    ("aco", "uniform40", "euclidean", 12, {"ants": 5, "cycles": 200, "stagnation": 4}),
    ("aco", "uniform40", "euclidean", 13, {**ACO_FAST, "target_weight": 22300.0}),
    ("ga", "uniform40", "euclidean", 0, GA_FAST),
    ("ga", "uniform40", "squared", 1, GA_FAST),
    ("ga", "clustered36", "euclidean", 2, {**GA_FAST, "popsize": 11}),
    ("ga", "grid6x5", "euclidean", 3, {**GA_FAST, "C1": 0.1, "C2": 0.5}),
    ("ga", "LEV25", "euclidean", 4, {**GA_FAST, "selection": "rank", "init": "delaunay_flips"}),
    (
        "ga",
        "uniform40",
        "euclidean",
        5,
        {**GA_FAST, "selection": "tournament", "tournament_size": 3, "mutation": "per_string"},
    ),
    (
        "ga",
        "uniform40",
        "euclidean",
        6,
        {**GA_FAST, "selection": "roulette", "local_search": "flip"},
    ),
    (
        "ga",
        "clustered36",
        "squared",
        7,
        {**GA_FAST, "selection": "linear_scaling", "init": "greedy_noise", "init_flips": 5},
    ),
    ("ga", "uniform40", "euclidean", 8, {"popsize": 6, "generations": 100, "eps": 1e-3}),
    ("ga", "uniform40", "euclidean", 10, {**GA_FAST, "target_weight": 26000.0}),
    ("ga", "uniform40", "euclidean", 9, {**GA_FAST, "C": 0.2, "Pc": 0.9, "Pm": 0.05}),
]


def case_id(case: tuple) -> str:
    solver, inst, weight, seed, params = case
    extra = ",".join(f"{k}={v}" for k, v in sorted(params.items()))
    return f"{solver}:{inst}:{weight}:{seed}:{extra}"


def _array_sha(a: Any) -> str:
    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()[:16]


def fingerprint(res: Any) -> dict[str, Any]:
    """Edges sha, weight bits, the trace arrays and the stop of a Result."""
    trace = {k: np.asarray(v).tolist() for k, v in res.trace.items()}
    return {
        "edges_sha": _array_sha(res.edges.astype(np.int32)),
        "weight": float(res.weight).hex(),
        "evaluations": int(res.evaluations),
        "trace": trace,
        "info": {k: v for k, v in res.info.items() if isinstance(v, str | int | bool)},
    }


def run_case(case: tuple, instances: dict[str, np.ndarray]) -> Any:
    import mwt

    solver, inst, weight, seed, params = case
    return mwt.solve(instances[inst], solver, weight=weight, seed=seed, **params)


def main() -> None:
    insts = _instances()
    out = {case_id(c): fingerprint(run_case(c, insts)) for c in CASES}
    PINNED.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")
    print(f"wrote {len(out)} cases to {PINNED}")


if __name__ == "__main__":
    main()
