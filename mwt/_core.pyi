"""Type stub of the Rust extension ``mwt._core`` (crates/mwt-py). Hand-written;
tests/test_core_stub.py checks that it matches the compiled module."""

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str
#: Largest accepted |coordinate|, 2^201 (crates/mwt-core/src/points.rs).
COORD_MAX: float
#: Smallest accepted nonzero |coordinate|, 2^-142.
COORD_MIN: float

def check_points(points: npt.NDArray[np.float64]) -> None: ...
def convex_hull(points: npt.NDArray[np.float64]) -> list[int]: ...
def total_weight(
    points: npt.NDArray[np.float64],
    edges: npt.NDArray[np.int32] | npt.NDArray[np.int64],
    weight: str,
) -> float: ...
def delaunay(points: npt.NDArray[np.float64]) -> npt.NDArray[np.int32]: ...
def greedy(points: npt.NDArray[np.float64]) -> npt.NDArray[np.int32]: ...
def validate(
    points: npt.NDArray[np.float64],
    edges: npt.NDArray[np.int32] | npt.NDArray[np.int64],
    weight: str | None = None,
) -> dict[str, Any]: ...
def first_collinear_triple(points: npt.NDArray[np.float64]) -> tuple[int, int, int] | None: ...
def select_general_position(
    candidates: npt.NDArray[np.float64], n: int, reject_collinear: bool
) -> list[int]: ...
def ga_solve(
    points: npt.NDArray[np.float64],
    weight: str,
    seed: int,
    params: dict[str, Any],
    progress: Callable[[int, int, float], object] | None = None,
) -> dict[str, Any]: ...
def sa_solve(
    points: npt.NDArray[np.float64],
    weight: str,
    seed: int,
    params: dict[str, Any],
    progress: Callable[[int, int, float], object] | None = None,
) -> dict[str, Any]: ...
def hc_solve(
    points: npt.NDArray[np.float64],
    weight: str,
    seed: int,
    params: dict[str, Any],
    progress: Callable[[int, int, float], object] | None = None,
) -> dict[str, Any]: ...

class AcoInstance:
    """ACO precomputation of one point set (start edges, candidates, conflicts)."""

    def __init__(
        self,
        points: npt.NDArray[np.float64],
        candidates: str,
        start: str,
        weight: str | None = None,
    ) -> None: ...
    @property
    def n(self) -> int: ...
    @property
    def n_candidates(self) -> int: ...
    @property
    def n_start_edges(self) -> int: ...
    @property
    def start_edges(self) -> npt.NDArray[np.int32]: ...
    @property
    def nbytes(self) -> int: ...
    def construct_ants(self, reps: int, criterion: int, seed: int) -> None: ...
    def run(
        self,
        weight: str,
        seed: int,
        params: dict[str, Any],
        progress: Callable[[int, int, float], object] | None = None,
    ) -> dict[str, Any]: ...

def crossing_table_bytes(n: int) -> int: ...
def diamond_candidates(points: npt.NDArray[np.float64]) -> npt.NDArray[np.int32]: ...
def exact_mwt(
    points: npt.NDArray[np.float64],
    weight: str,
    time_limit: float | None = None,
    candidates: str = "auto",
    threads: int = 0,
) -> tuple[npt.NDArray[np.int32], dict[str, Any]]: ...
