"""What the two flip-based local searches (``"sa"``, ``"hc"``) share: the
declarations of the start and of the budget, and the result layout. The
algorithms are in Rust (``crates/mwt-core/src/flip_search``); see
docs/local_search.md."""

from __future__ import annotations

from typing import Any

from mwt.solvers.params import ParamSpec, common

#: Start triangulations: Delaunay, greedy, or a random-order insertion.
STARTS = ("delaunay", "greedy", "random")


def start(default: str) -> ParamSpec:
    return ParamSpec(
        "start",
        str,
        default,
        choices=STARTS,
        doc="start triangulation: Delaunay, greedy, or random-order insertion (n <= 20,000)",
    )


#: The budget parameters of both searches, in the binding's order.
BUDGET = (
    ParamSpec(
        "max_evaluations",
        int,
        None,
        low=1,
        optional=True,
        tunable=False,
        doc="stop after this many flip evaluations",
    ),
    common("time_limit"),
    common("target_weight"),
    common("progress_every", default=1),
)


def budget_kwargs(p: Any) -> dict[str, Any]:
    """The start and budget fields as the core takes them."""
    return {
        "start": p.start,
        "max_evaluations": p.max_evaluations,
        "time_limit": p.time_limit,
        "target_weight": p.target_weight,
        "progress_every": p.progress_every,
    }


#: Result keys of the core that go to ``info`` (besides ``stop_reason`` and ``iterations``).
_INFO = ("flips", "start_weight", "interior_edges", "memory_bytes")


def result(out: dict[str, Any], extra_info: tuple[str, ...] = ()) -> dict[str, Any]:
    """The core's dict in the solver-core layout (edges, trace, evaluations, info)."""
    info: dict[str, Any] = {
        "stop_reason": str(out["stop_reason"]),
        "iterations": int(out["iterations"]),
    }
    for key in _INFO + extra_info:
        v = out[key]
        info[key] = float(v) if isinstance(v, float) else int(v)
    return {
        "edges": out["edges"],
        "trace": dict(out["trace"]),
        "evaluations": int(out["evaluations"]),
        "info": info,
    }
