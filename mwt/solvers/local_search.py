"""What the two flip-based local searches (``"sa"``, ``"hc"``) share: the
declarations of the start and of the budget. The algorithms are in Rust
(``crates/mwt-core/src/flip_search``); see docs/local_search.md."""

from __future__ import annotations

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


#: The budget parameters of both searches (the core's ``protocol::Budget``).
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
