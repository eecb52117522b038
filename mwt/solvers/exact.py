"""The exact MWT solver (Rust core, ``crates/mwt-core/src/exact``).

Pipeline of Haas (SoCG 2018) and Keldenich et al. (2025): candidate edges
(diamond test for the Euclidean weight, all pairs for the squared weight),
LMT-skeleton, DP on the simple faces, branch and bound on faces with holes.
``Result.info`` carries the certificate; see docs/exact.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.params import ParamSpec
from mwt.solvers.registry import SolverSpec, register

PARAMS = (
    ParamSpec(
        "time_limit",
        float,
        None,
        low=0.0,
        optional=True,
        unit="s",
        tunable=False,
        doc="seconds for the branch and bound on faces with holes; when it runs out the "
        "result is the best found, with info optimal = false, a lower bound and the gap",
    ),
    ParamSpec(
        "candidates",
        str,
        "auto",
        choices=("auto", "all_pairs"),
        tunable=False,
        doc="auto: diamond test for euclidean, all pairs for squared; all_pairs: either "
        "weight, n <= 1500",
    ),
    ParamSpec(
        "threads",
        int,
        0,
        low=0,
        tunable=False,
        key_omit_default=True,
        doc="worker threads, 0 = every core in the affinity mask; the edge set is the "
        "same whatever the value",
    ),
)


def _exact(pts: np.ndarray, weight: str, seed: Any, p: Any, progress: Any) -> dict[str, Any]:
    edges, info = _core.exact_mwt(pts, weight, p.time_limit, p.candidates, p.threads)
    info = dict(info)
    skeleton = info.pop("skeleton")
    info["skeleton"] = skeleton
    return {"edges": edges, "info": info}


SPEC = register(
    SolverSpec(
        "exact",
        PARAMS,
        _exact,
        False,
        "exact MWT: diamond test, LMT-skeleton, face DP, branch and bound; with certificate",
        version=1,
    )
)
ExactParams = SPEC.params_type
