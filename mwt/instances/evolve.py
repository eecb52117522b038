"""Evolved instances: point sets on which a method is far from the certified optimum.

:func:`evolve` is a (1 + lambda) evolutionary algorithm over point sets of a fixed n
in the box ``[lo, hi]^2``. Its fitness is the gap ``weight / optimum - 1`` of a
target method, with the exact solver as the oracle for the optimum:

- ``target="greedy"`` or ``"delaunay"``: the baseline's gap;
- ``target="solver"``: the mean gap of ``solver`` with ``solver_params`` over the seeds
  ``0 .. solver_seeds - 1`` (e.g. the ACO with beta = 1), so "where is the ACO far from
  the optimum" can be asked directly.

Each step makes ``offspring`` mutants of the current set, each by one move drawn
uniformly from ``moves``:

- ``jitter``: every point moves by N(0, (0.002 L)^2) per coordinate (L = hi - lo);
- ``move``: one point moves by N(0, (0.05 L)^2);
- ``insert_delete``: one point is deleted and a new one inserted near another, at
  N(0, (0.01 L)^2) from it;
- ``replace``: one point is replaced by a uniform point of the box.

Coordinates are clipped to the box; a mutant with a duplicate or three collinear
points is redrawn. The best mutant replaces the current set if its fitness is at
least as high (ties accepted: neutral drift). Everything is drawn from one
``numpy.random.default_rng(seed)``; the start is ``uniform(n, seed, lo, hi)``; every
method evaluated is deterministic, so the result depends on the arguments only.

**Resumable.** With ``checkpoint=PATH`` the state (points, the generator's state,
fitness, trace) is written atomically every ``checkpoint_every`` steps and at the end;
a later call with the same arguments (``steps`` may be larger) continues from it and
gives the same bits as an uninterrupted run. The trace has one row per step:
``step``, ``evaluations`` (fitness evaluations so far), ``best_gap`` and ``move``
(the accepted move, or ``-`` when the step kept the current set).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mwt.atomic import atomic_write_text
from mwt.instances.base import Instance
from mwt.instances.generators import check_int, check_interval, in_general_position, uniform
from mwt.instances.library import Member

TARGETS = ("greedy", "delaunay", "solver")
MOVES = ("jitter", "move", "insert_delete", "replace")
CHECKPOINT_VERSION = 1
_MAX_REDRAWS = 50

Fitness = Callable[[np.ndarray], float]


def gap_fitness(
    target: str,
    weight: str = "euclidean",
    solver: str | None = None,
    solver_params: dict[str, Any] | None = None,
    solver_seeds: int = 3,
) -> Fitness:
    """The fitness ``points -> gap of target to the certified optimum``."""
    import mwt

    if target not in TARGETS:
        raise ValueError(f"unknown target {target!r}; choose one of {', '.join(TARGETS)}")
    if target == "solver":
        if not solver:
            raise ValueError("target 'solver' needs a solver name (e.g. solver='aco')")
        from mwt.solvers.registry import get_solver

        spec = get_solver(solver)
        spec.make_params(**(solver_params or {}))  # fail now on a bad parameter
        seeds: list[int | None] = list(range(solver_seeds)) if spec.stochastic else [None]
    elif solver is not None or solver_params:
        raise ValueError(f"target {target!r} takes no solver; use target='solver'")

    def fitness(points: np.ndarray) -> float:
        exact = mwt.solve(points, "exact", weight=weight)
        if not exact.info.get("optimal", False):  # pragma: no cover - no time limit is set
            raise RuntimeError("the exact solver did not certify the optimum")
        if target != "solver":
            return mwt.solve(points, target, weight=weight).weight / exact.weight - 1.0
        weights = [
            mwt.solve(points, solver, weight=weight, seed=s, **(solver_params or {})).weight
            for s in seeds
        ]
        return float(np.mean(weights)) / exact.weight - 1.0

    return fitness


def mutate(
    rng: np.random.Generator, points: np.ndarray, move: str, lo: float, hi: float
) -> np.ndarray:
    """One move (see the module doc), clipped to the box; may be degenerate."""
    length = hi - lo
    pts = points.copy()
    n = len(pts)
    if move == "jitter":
        pts += rng.normal(0.0, 0.002 * length, size=pts.shape)
    elif move == "move":
        i = rng.integers(n)
        pts[i] += rng.normal(0.0, 0.05 * length, size=2)
    elif move == "insert_delete":
        i, j = rng.choice(n, size=2, replace=False)
        pts[i] = pts[j] + rng.normal(0.0, 0.01 * length, size=2)
    elif move == "replace":
        i = rng.integers(n)
        pts[i] = rng.uniform(lo, hi, size=2)
    else:
        raise ValueError(f"unknown move {move!r}; choose from {', '.join(MOVES)}")
    return np.clip(pts, lo, hi)


def evolve(
    n: int,
    seed: int,
    target: str = "greedy",
    steps: int = 200,
    offspring: int = 4,
    lo: float = 0.0,
    hi: float = 1000.0,
    weight: str = "euclidean",
    solver: str | None = None,
    solver_params: dict[str, Any] | None = None,
    solver_seeds: int = 3,
    moves: Sequence[str] = MOVES,
    *,
    checkpoint: str | Path | None = None,
    checkpoint_every: int = 10,
    progress: bool = False,
    id: str | None = None,
) -> Instance:
    """Evolve ``n`` points that maximise the target's gap (see the module doc).

    Returns the best set found, with ``metadata["trace"]`` (one row per step) and
    ``metadata["gap"]`` (its fitness); ``metadata["params"]`` holds the arguments, so
    ``evolve(**params)`` reproduces it.
    """
    check_int("n", n, 4)
    check_int("seed", seed, 0)
    check_int("steps", steps, 0)
    check_int("offspring", offspring, 1)
    check_int("solver_seeds", solver_seeds, 1)
    lo, hi = check_interval(lo, hi)
    moves = tuple(moves)
    bad = [m for m in moves if m not in MOVES]
    if not moves or bad:
        raise ValueError(f"unknown move(s) {bad or moves!r}; choose from {', '.join(MOVES)}")
    params = {
        "n": int(n),
        "seed": int(seed),
        "target": target,
        "steps": int(steps),
        "offspring": int(offspring),
        "lo": lo,
        "hi": hi,
        "weight": weight,
        "solver": solver,
        "solver_params": dict(solver_params or {}),
        "solver_seeds": int(solver_seeds),
        "moves": list(moves),
    }
    fitness = gap_fitness(target, weight, solver, solver_params, solver_seeds)
    state = _load_checkpoint(checkpoint, params)
    if state is None:
        rng = np.random.default_rng(seed)
        points = uniform(n, seed, lo, hi).points.copy()
        state = {
            "step": 0,
            "evaluations": 1,
            "points": points,
            "best": fitness(points),
            "rng": rng,
            "trace": {"step": [0], "evaluations": [1], "best_gap": [], "move": ["start"]},
            "seconds": 0.0,
        }
        state["trace"]["best_gap"].append(state["best"])
    rng = state["rng"]
    t0 = time.perf_counter() - state["seconds"]
    bar = _bar(progress, steps, state["step"], state["best"])
    while state["step"] < steps:
        candidates = []
        for _ in range(offspring):
            move = moves[int(rng.integers(len(moves)))]
            child = _valid_mutant(rng, state["points"], move, lo, hi)
            candidates.append((fitness(child), move, child))
        state["evaluations"] += offspring
        best_child = max(range(offspring), key=lambda k: candidates[k][0])  # first of ties
        gap, move, child = candidates[best_child]
        accepted = gap >= state["best"]
        if accepted:
            state["points"], state["best"] = child, gap
        state["step"] += 1
        trace = state["trace"]
        trace["step"].append(state["step"])
        trace["evaluations"].append(state["evaluations"])
        trace["best_gap"].append(state["best"])
        trace["move"].append(move if accepted else "-")
        state["seconds"] = time.perf_counter() - t0
        if bar is not None:
            bar.update(1)
            bar.set_postfix(gap=f"{state['best']:.4f}")
        if checkpoint is not None and state["step"] % checkpoint_every == 0:
            _save_checkpoint(checkpoint, params, state)
    if bar is not None:
        bar.close()
    if checkpoint is not None:
        _save_checkpoint(checkpoint, params, state)
    meta = {
        "generator": "evolve",
        "n": int(n),
        "seed": int(seed),
        "params": params,
        "gap": state["best"],
        "trace": state["trace"],
    }
    return Instance(id or f"evo-{target}-n{n}-s{seed}", state["points"], meta)


def trace_csv(trace: dict[str, list[Any]]) -> str:
    """The trace as CSV text (floats as repr: they read back bit for bit)."""
    keys = list(trace)
    lines = [",".join(keys)]
    for values in zip(*(trace[k] for k in keys), strict=True):
        lines.append(",".join(repr(v) if isinstance(v, float) else str(v) for v in values))
    return "\n".join(lines) + "\n"


def _valid_mutant(
    rng: np.random.Generator, points: np.ndarray, move: str, lo: float, hi: float
) -> np.ndarray:
    for _ in range(_MAX_REDRAWS):
        child = mutate(rng, points, move, lo, hi)
        if in_general_position(child):
            return child
    return points.copy()  # pragma: no cover - a box too small for n points


def _bar(on: bool, steps: int, done: int, best: float) -> Any:
    if not on:
        return None
    from tqdm import tqdm

    bar = tqdm(total=steps, initial=done, desc="evolve", unit="step")
    bar.set_postfix(gap=f"{best:.4f}")
    return bar


def _save_checkpoint(path: str | Path, params: dict[str, Any], state: dict[str, Any]) -> None:
    doc = {
        "version": CHECKPOINT_VERSION,
        "params": {k: v for k, v in params.items() if k != "steps"},
        "step": state["step"],
        "evaluations": state["evaluations"],
        "best": state["best"].hex(),
        "points": [[x.hex(), y.hex()] for x, y in state["points"].tolist()],
        "rng": state["rng"].bit_generator.state,
        "trace": state["trace"],
        "seconds": state["seconds"],
    }
    atomic_write_text(path, json.dumps(doc, default=_json_default) + "\n")


def _json_default(o: Any) -> Any:
    if isinstance(o, np.integer):
        return int(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _load_checkpoint(path: str | Path | None, params: dict[str, Any]) -> dict[str, Any] | None:
    if path is None or not Path(path).is_file():
        return None
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: not a readable evolve checkpoint ({e})") from None
    if doc.get("version") != CHECKPOINT_VERSION:
        raise ValueError(f"{path}: checkpoint version {doc.get('version')!r} is not supported")
    saved = doc["params"]
    mine = {k: v for k, v in params.items() if k != "steps"}
    if saved != json.loads(json.dumps(mine)):
        diff = sorted(k for k in set(saved) | set(mine) if saved.get(k) != mine.get(k))
        raise ValueError(
            f"{path}: the checkpoint was made with other arguments ({', '.join(diff)}); "
            "delete it or pass the same arguments"
        )
    if doc["step"] > params["steps"]:
        raise ValueError(
            f"{path}: the checkpoint is at step {doc['step']}, beyond steps={params['steps']}"
        )
    rng = np.random.default_rng()
    rng.bit_generator.state = doc["rng"]
    points = np.array([[float.fromhex(x), float.fromhex(y)] for x, y in doc["points"]])
    return {
        "step": int(doc["step"]),
        "evaluations": int(doc["evaluations"]),
        "points": points,
        "best": float.fromhex(doc["best"]),
        "rng": rng,
        "trace": doc["trace"],
        "seconds": float(doc.get("seconds", 0.0)),
    }


#: The ``EVO`` collection: greedy-hard and ACO-hard sets (docs/instances.md).
#: The ACO fitness uses a short run (ants=10, cycles=50, the paper's beta = 5 and
#: elitist update otherwise) as a proxy; the report measures the paper-length ACO.
EVO_ACO = {"ants": 10, "cycles": 50}
EVO_GREEDY_STEPS = {40: 20000, 80: 8000, 160: 4000}
EVO_ACO_STEPS = {40: 4000, 80: 1300, 160: 220}
EVO_MEMBERS: tuple[Member, ...] = tuple(
    [
        Member(
            f"evo-greedy-n{n}",
            "evolve",
            n,
            1,
            {"n": n, "seed": 1, "target": "greedy", "steps": EVO_GREEDY_STEPS[n]},
        )
        for n in (40, 80, 160)
    ]
    + [
        Member(
            f"evo-aco-n{n}",
            "evolve",
            n,
            1,
            {
                "n": n,
                "seed": 1,
                "target": "solver",
                "steps": EVO_ACO_STEPS[n],
                "solver": "aco",
                "solver_params": EVO_ACO,
                "solver_seeds": 2,
            },
        )
        for n in (40, 80, 160)
    ]
)
