"""Solver ``"aco"``: the ACO-MWT ant system of Dorzán et al. (Rust core,
``mwt_core::aco``). See docs/aco.md for the interpretation of the paper.

The per-instance precomputation (RNG start, candidate edges and their
conflicts) is cached per process by the points' content and the candidate
set, so sweeps over seeds and settings on one instance build it once.
"""

from __future__ import annotations

import hashlib
import math
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers import protocol
from mwt.solvers.progress import progress_callback
from mwt.solvers.registry import SolverSpec, register

CANDIDATES = ("all", "local", "diamond")
HEURISTICS = ("inverse_distance", "inverse_weight")
LOCAL_SEARCHES = ("none", "flip")
LOCAL_SEARCH_SCOPES = ("iteration_best", "every_ant")


@dataclass
class AcoParams:
    """Parameters of ACO-MWT.

    Defaults: the paper's alpha = 1, C = 1000 cycles, K = 50 ants and its best
    setting (Table V: beta = 5, elitist update, criterion 1); rho = 0.25 is the
    middle of its best range 0.10-0.50.

    Attributes:
        alpha: pheromone exponent of equation 1, >= 0.
        beta: heuristic exponent of equation 1, >= 0.
        rho: evaporation rate of equation 2, in (0, 1].
        elitist: the best-so-far solution deposits an extra
            ``elitist_weight * q / L_best`` (the paper's elit = 1).
        elitist_weight: e of the elitist deposit, >= 0.
        criterion: SelectPoint rule, 1 random, 2 most feasible points,
            3 fewest feasible points.
        ants: K >= 1.
        cycles: C >= 1.
        tau0: initial trail > 0; None means ``ants * q / W(Delaunay)``.
        q: deposit constant Q > 0.
        heuristic: ``"inverse_distance"`` (eta = 1/d, the paper) or
            ``"inverse_weight"`` (eta = 1/w under the run's weight).
        local_search: daemon action, ``"none"`` or ``"flip"`` (flip descent).
        local_search_scope: ``"iteration_best"`` or ``"every_ant"``.
        candidates: ``"all"`` point pairs (exact, n up to ~340),
            ``"local"`` (Delaunay + 10 nearest neighbours) or ``"diamond"``
            (diamond-test survivors + Delaunay) for large n.
        time_limit: optional wall-clock budget in seconds (> 0); breaks
            reproducibility when it triggers.
        target_weight: optional stop once the best weight is <= this.
        stagnation: optional stop after this many cycles (>= 1) without
            improvement.
        progress_every: cycles between progress callbacks (>= 1).
    """

    alpha: float = 1.0
    beta: float = 5.0
    rho: float = 0.25
    elitist: bool = True
    elitist_weight: float = 1.0
    criterion: int = 1
    ants: int = 50
    cycles: int = 1000
    tau0: float | None = None
    q: float = 1.0
    heuristic: str = "inverse_distance"
    local_search: str = "none"
    local_search_scope: str = "iteration_best"
    candidates: str = "all"
    time_limit: float | None = None
    target_weight: float | None = None
    stagnation: int | None = None
    progress_every: int = 10

    def check(self) -> None:
        """Raise ValueError naming the first out-of-range field and its range."""
        for name in ("alpha", "beta", "elitist_weight"):
            v = _number(name, getattr(self, name))
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")
        rho = _number("rho", self.rho)
        if not (0 < rho <= 1):
            raise ValueError(f"rho must be in (0, 1], got {rho!r}")
        if not isinstance(self.elitist, bool | np.bool_) and self.elitist not in (0, 1):
            raise ValueError(f"elitist must be a bool (or 0/1), got {self.elitist!r}")
        if _integer("criterion", self.criterion) not in (1, 2, 3):
            raise ValueError(
                f"criterion must be 1 (random), 2 (most feasible) or 3 (fewest feasible), "
                f"got {self.criterion!r}"
            )
        for name in ("ants", "cycles", "progress_every"):
            if _integer(name, getattr(self, name)) < 1:
                raise ValueError(f"{name} must be an integer >= 1, got {getattr(self, name)!r}")
        if self.stagnation is not None and _integer("stagnation", self.stagnation) < 1:
            raise ValueError(f"stagnation must be None or an integer >= 1, got {self.stagnation!r}")
        for name in ("tau0", "q"):
            v = getattr(self, name)
            if v is None and name == "tau0":
                continue
            v = _number(name, v)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if self.time_limit is not None and not _number("time_limit", self.time_limit) > 0:
            raise ValueError(f"time_limit must be None or > 0 seconds, got {self.time_limit!r}")
        if self.target_weight is not None and math.isnan(
            _number("target_weight", self.target_weight)
        ):
            raise ValueError("target_weight must be None or a number, got NaN")
        for name, allowed in (
            ("heuristic", HEURISTICS),
            ("local_search", LOCAL_SEARCHES),
            ("local_search_scope", LOCAL_SEARCH_SCOPES),
            ("candidates", CANDIDATES),
        ):
            if getattr(self, name) not in allowed:
                raise ValueError(
                    f"{name} must be one of {', '.join(allowed)}, got {getattr(self, name)!r}"
                )


def _number(name: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating):
        raise ValueError(f"{name} must be a number, got {v!r}")
    return float(v)


def _integer(name: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int | np.integer):
        raise ValueError(f"{name} must be an integer, got {v!r}")
    return int(v)


_CACHE: OrderedDict[tuple[str, str], _core.AcoInstance] = OrderedDict()
_CACHE_SIZE = 8


def aco_instance(points: np.ndarray, candidates: str = "all") -> _core.AcoInstance:
    """The (cached) precomputation of ``points`` for the candidate set."""
    pts = np.ascontiguousarray(points, dtype=np.float64)
    key = (hashlib.sha256(pts.tobytes()).hexdigest() + f":{pts.shape[0]}", candidates)
    inst = _CACHE.get(key)
    if inst is None:
        inst = _core.AcoInstance(pts, candidates)
        _CACHE[key] = inst
        while len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
    else:
        _CACHE.move_to_end(key)
    return inst


def _run(
    pts: np.ndarray, weight: str, seed: int | None, p: AcoParams, progress: Any
) -> dict[str, Any]:
    seed = 0 if seed is None else int(seed)
    if not 0 <= seed < 2**64:
        raise ValueError(f"seed must be an integer in [0, 2**64), got {seed}")
    inst = aco_instance(pts, p.candidates)
    with progress_callback(progress, desc="aco", unit="cycle") as callback:
        out = inst.run(
            weight,
            seed,
            alpha=float(p.alpha),
            beta=float(p.beta),
            rho=float(p.rho),
            elitist=bool(p.elitist),
            elitist_weight=float(p.elitist_weight),
            criterion=int(p.criterion),
            ants=int(p.ants),
            cycles=int(p.cycles),
            tau0=None if p.tau0 is None else float(p.tau0),
            q=float(p.q),
            heuristic=p.heuristic,
            local_search=p.local_search,
            local_search_scope=p.local_search_scope,
            time_limit=None if p.time_limit is None else float(p.time_limit),
            target_weight=None if p.target_weight is None else float(p.target_weight),
            stagnation=None if p.stagnation is None else int(p.stagnation),
            progress_every=int(p.progress_every),
            progress=callback,
        )
    best = out["best"]
    return {
        "edges": out["edges"],
        "trace": protocol.trace(
            iteration=np.arange(1, len(best) + 1),
            evaluations=out["evaluations"],
            seconds=out["seconds"],
            best=best,
            iteration_best=out["iteration_best"],
        ),
        "evaluations": int(out["n_evaluations"]),
        "info": {
            "stop_reason": protocol.stop_reason(str(out["stop_reason"])),
            "iterations": int(out["cycles_done"]),
            "tau0": float(out["tau0"]),
            "best_iteration": int(out["best_cycle"]),
            "completions": int(out["completions"]),
            "select_point_calls": int(out["select_point_calls"]),
            "n_candidates": int(inst.n_candidates),
            "n_start_edges": int(inst.n_start_edges),
        },
    }


register(SolverSpec("aco", AcoParams, _run, True, "ACO-MWT ant system (Dorzán et al.)", version=1))
