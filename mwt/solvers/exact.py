"""The exact MWT solver (Rust core, ``crates/mwt-core/src/exact``).

Pipeline of Haas (SoCG 2018) and Keldenich et al. (2025): candidate edges
(diamond test for the Euclidean weight, all pairs for the squared weight),
LMT-skeleton, DP on the simple faces, branch and bound on faces with holes.
``Result.info`` carries the certificate; see docs/exact.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mwt import _core
from mwt.solvers.registry import SolverSpec, register

CANDIDATE_MODES = ("auto", "all_pairs")


@dataclass
class ExactParams:
    """Parameters of the exact solver.

    Attributes:
        time_limit: seconds for the branch and bound on faces with holes
            (``None`` = no limit). When it runs out the result is the best
            triangulation found, with ``info["optimal"] = False`` and a lower
            bound and gap.
        candidates: ``"auto"`` (diamond test for euclidean, all pairs for
            squared) or ``"all_pairs"`` (either weight; limited to n <= 1500).
        threads: worker threads (``0`` = every core in the process's affinity
            mask). The result is the same edge set whatever the value, so it
            is not part of a run's key.
    """

    time_limit: float | None = None
    candidates: str = "auto"
    threads: int = field(default=0, metadata={"run_key": False})

    def check(self) -> None:
        if self.time_limit is not None:
            t = self.time_limit
            if (
                isinstance(t, bool)
                or not isinstance(t, int | float)
                or not math.isfinite(t)
                or t < 0
            ):
                raise ValueError(
                    "parameter 'time_limit' must be None or a finite number of seconds "
                    f">= 0, got {t!r}"
                )
        t = self.threads
        if isinstance(t, bool) or not isinstance(t, int) or t < 0:
            raise ValueError(
                f"parameter 'threads' must be an integer >= 0 (0 = every core), got {t!r}"
            )
        if self.candidates not in CANDIDATE_MODES:
            raise ValueError(
                f"parameter 'candidates' must be one of {', '.join(CANDIDATE_MODES)}, "
                f"got {self.candidates!r}"
            )


def _exact(
    pts: np.ndarray, weight: str, seed: Any, p: ExactParams, progress: Any
) -> dict[str, Any]:
    tl = None if p.time_limit is None else float(p.time_limit)
    edges, info = _core.exact_mwt(pts, weight, tl, p.candidates, p.threads)
    info = dict(info)
    skeleton = info.pop("skeleton")
    info["skeleton"] = skeleton
    return {"edges": edges, "info": info}


register(
    SolverSpec(
        "exact",
        ExactParams,
        _exact,
        False,
        "exact MWT: diamond test, LMT-skeleton, face DP, branch and bound; with certificate",
        version=1,
    )
)
