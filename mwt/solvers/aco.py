"""Solver ``"aco"``: the ACO-MWT ant system of Dorzán et al. (Rust core,
``mwt_core::aco``). See docs/aco.md for the interpretation of the paper and
docs/parameters.md for the parameters.

The per-instance precomputation (start edges, candidate edges and their
conflicts) is cached per process by the points' content and the parameters
it depends on (:data:`INSTANCE_PARAMS`), so sweeps over seeds and settings
on one instance build it once. :data:`CACHE` keeps the last
:data:`DEFAULT_CACHE_SIZE`; ``runner.instance_cache`` / the tuner's
``instance_cache`` or ``CACHE.size = N`` change that (see
:mod:`mwt.solvers.cache`).
"""

from __future__ import annotations

import hashlib
from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.cache import PrecomputeCache
from mwt.solvers.params import ParamSpec, RustStruct, common
from mwt.solvers.progress import progress_callback
from mwt.solvers.registry import SolverSpec, register

#: Defaults: the paper's alpha = 1, C = 1000 cycles, K = 50 ants and its best
#: setting (Table V: beta = 5, elitist update, criterion 1); rho = 0.25 is the
#: middle of its best range 0.10-0.50 (section V).
PARAMS = (
    ParamSpec("alpha", float, 1.0, low=0.0, symbol="α", doc="pheromone exponent of equation 1"),
    ParamSpec("beta", float, 5.0, low=0.0, symbol="β", doc="heuristic exponent of equation 1"),
    ParamSpec(
        "rho",
        float,
        0.25,
        low=0.0,
        high=1.0,
        low_open=True,
        symbol="ρ",
        doc="evaporation rate of equation 2",
    ),
    ParamSpec(
        "elitist",
        bool,
        True,
        symbol="elit",
        doc="the best-so-far solution deposits an extra e·Q/L_best (elit = 1)",
    ),
    ParamSpec(
        "elitist_weight", float, 1.0, low=0.0, symbol="e", doc="weight e of the elitist deposit"
    ),
    ParamSpec(
        "criterion",
        int,
        1,
        choices=(1, 2, 3),
        doc="SelectPoint rule: 1 random, 2 most feasible points, 3 fewest feasible points",
    ),
    ParamSpec("ants", int, 50, low=1, symbol="K", doc="ants per cycle"),
    ParamSpec(
        "cycles", int, 1000, low=1, symbol="C", tunable=False, doc="cycles (the iteration budget)"
    ),
    ParamSpec(
        "tau0",
        float,
        None,
        low=0.0,
        low_open=True,
        optional=True,
        log=True,
        symbol="τ0",
        doc="initial trail; null: K·Q / W(Delaunay)",
    ),
    ParamSpec(
        "q",
        float,
        1.0,
        low=0.0,
        low_open=True,
        log=True,
        symbol="Q",
        doc="deposit constant (while tau0 is null the trails scale with it: no effect)",
    ),
    ParamSpec(
        "heuristic",
        str,
        "inverse_distance",
        choices=("inverse_distance", "inverse_weight"),
        symbol="η",
        doc="η = 1/d (the paper), or 1/w under the run's weight",
    ),
    ParamSpec(
        "local_search",
        str,
        "none",
        choices=("none", "flip"),
        doc="daemon action: none, or flip descent to a locally minimal triangulation",
    ),
    ParamSpec(
        "local_search_scope",
        str,
        "iteration_best",
        choices=("iteration_best", "every_ant"),
        doc="the ants the daemon action improves",
    ),
    ParamSpec(
        "candidates",
        str,
        "all",
        choices=("all", "local", "diamond"),
        tunable=False,
        doc="edges an ant may add: all pairs (exact; n up to ~340 with start=none), local "
        "(Delaunay + 10 nearest neighbours) or diamond (diamond-test survivors + Delaunay), "
        "for large n",
    ),
    ParamSpec(
        "start",
        str,
        "rng",
        choices=("rng", "skeleton", "beta_skeleton", "none"),
        symbol="S_0",
        key_omit_default=True,
        doc="start edges of every ant: rng (the paper), skeleton (the LMT-skeleton under the "
        "run's weight, in every MWT), beta_skeleton (Cheng-Xu beta = 1.1769, in every "
        "Euclidean MWT; euclidean only) or none (docs/aco.md)",
    ),
    common("time_limit"),
    common("target_weight"),
    common("stagnation"),
    common("progress_every"),
)

#: The parameters of the per-instance precomputation (``_core.AcoInstance``);
#: the others go to each run.
INSTANCE_PARAMS = ("candidates", "start")

#: Precomputations kept per process by default: with candidates=all and the
#: default start=rng an instance of 160 points holds about 0.3 MB and takes
#: about 10 ms to build (start=none: O(n^2) free edges, 158 MB, 1 s).
DEFAULT_CACHE_SIZE = 8

#: The per-process cache of :func:`aco_instance` (``CACHE.size`` is settable).
CACHE: PrecomputeCache[_core.AcoInstance] = PrecomputeCache(
    DEFAULT_CACHE_SIZE, "ACO precomputation (start edges, candidate edges and their conflicts)"
)


def aco_instance(
    points: np.ndarray,
    candidates: str | None = None,
    start: str | None = None,
    weight: str = "euclidean",
) -> _core.AcoInstance:
    """The (cached) precomputation of ``points`` for the candidate set and the
    start edges (None: the declared defaults; the LMT-skeleton start depends
    on the weight, the others not)."""
    candidates = candidates or SPEC.param_spec("candidates").default
    start = start or SPEC.param_spec("start").default
    pts = np.ascontiguousarray(points, dtype=np.float64)
    digest = hashlib.sha256(pts.tobytes()).hexdigest() + f":{pts.shape[0]}"
    key = (digest, candidates, start, weight if start == "skeleton" else "")
    return CACHE.get(key, lambda: _core.AcoInstance(pts, candidates, start, weight))


def _relations(p: dict[str, Any], weight: str | None, where: str) -> None:
    if p["start"] == "beta_skeleton" and weight not in (None, "euclidean"):
        raise ValueError(
            f"{where}start = 'beta_skeleton': allowed only with weight=euclidean (the "
            "beta-skeleton is proven to lie in every MWT for the Euclidean weight only); "
            "use start = 'skeleton'"
        )


def _run(pts: np.ndarray, weight: str, seed: int | None, p: Any, progress: Any) -> dict[str, Any]:
    inst = aco_instance(pts, p.candidates, p.start, weight)
    # vars, not dataclasses.asdict: the fields are scalars, and asdict deep-copies
    # each of them (~20 us a run)
    params = {k: v for k, v in vars(p).items() if k not in INSTANCE_PARAMS}
    if progress is None:  # a tuning or sweep run: no bar to open and close
        out = inst.run(weight, seed, params, progress=None)
    else:
        with progress_callback(progress, desc="aco", unit="cycle") as callback:
            out = inst.run(weight, seed, params, progress=callback)
    out["info"].update(n_candidates=int(inst.n_candidates), n_start_edges=int(inst.n_start_edges))
    return out


SPEC = register(
    SolverSpec(
        "aco",
        PARAMS,
        _run,
        True,
        "ACO-MWT ant system (Dorzán et al.)",
        version=1,
        relations=_relations,
        cache=CACHE,
        rust=RustStruct("crates/mwt-core/src/aco/defaults.rs", "AcoParams", INSTANCE_PARAMS),
    )
)
AcoParams = SPEC.params_type
