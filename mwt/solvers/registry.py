"""The solver registry and the shared run wrapper (timing, validation, Result)."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mwt import _core
from mwt.arrays import as_points
from mwt.result import Result
from mwt.validation import validate

# A solver core: (points, weight, seed, params, progress) -> dict with at least
# "edges"; optional "trace", "evaluations", "info".
Core = Callable[[np.ndarray, str, "int | None", Any, Any], dict[str, Any]]


@dataclass(frozen=True)
class SolverSpec:
    """A registered solver: its name, parameter dataclass and core function.

    ``version`` is the solver's behaviour version: it changes whenever the same
    parameters and seed can give other output bits (edges, weight, trace).
    Records carry it as ``solver_version`` (``"aco/1"``) and a resumed study
    reports stored runs made by another version. ``tests/test_golden.py``
    pins each solver's output on fixed cases and fails until the version is
    bumped when they change.
    """

    name: str
    params_type: type
    core: Core
    stochastic: bool
    description: str
    version: int = field(kw_only=True)

    @property
    def fingerprint(self) -> str:
        """``"<name>/<version>"``: what a record's ``solver_version`` holds."""
        return f"{self.name}/{self.version}"

    def make_params(self, **params: Any) -> Any:
        fields = {f.name for f in dataclasses.fields(self.params_type)}
        unknown = sorted(set(params) - fields)
        if unknown:
            allowed = ", ".join(sorted(fields)) or "(none)"
            raise ValueError(
                f"unknown parameter(s) {', '.join(unknown)} for solver {self.name!r}; "
                f"allowed: {allowed}"
            )
        p = self.params_type(**params)
        check = getattr(p, "check", None)
        if check is not None:
            check()
        return p

    def solve(
        self,
        points_or_instance: Any,
        *,
        weight: str,
        seed: int | None,
        progress: Any = None,
        **params: Any,
    ) -> Result:
        pts = as_points(points_or_instance)
        _core.check_points(pts)
        p = self.make_params(**params)
        if self.stochastic and seed is None:
            seed = 0
        if not self.stochastic:
            seed = None
        t0 = time.perf_counter()
        out = self.core(pts, weight, seed, p, progress)
        seconds = time.perf_counter() - t0
        edges = np.ascontiguousarray(out["edges"], dtype=np.int32)
        report = validate(pts, edges)
        total = _core.total_weight(pts, edges.astype(np.int64), weight)
        return Result(
            solver=self.name,
            weight_type=weight,
            weight=float(total),
            edges=edges,
            seconds=seconds,
            params=dataclasses.asdict(p),
            seed=seed,
            validation=report,
            trace=out.get("trace", {}),
            evaluations=int(out.get("evaluations", 1)),
            info=out.get("info", {}),
        )


SOLVERS: dict[str, SolverSpec] = {}


def register(spec: SolverSpec) -> SolverSpec:
    SOLVERS[spec.name] = spec
    return spec


def get_solver(name: str) -> SolverSpec:
    _load_builtin()
    try:
        return SOLVERS[name]
    except KeyError:
        raise ValueError(
            f"unknown solver {name!r}; choose one of {', '.join(sorted(SOLVERS))}"
        ) from None


def _load_builtin() -> None:
    # Import for the side effect of registration; each module registers itself.
    from mwt.solvers import aco, baselines, exact, ga  # noqa: F401


def key_params(params: Any) -> dict[str, Any]:
    """The parameters that identify a run: ``dataclasses.asdict(params)`` without
    the fields declared ``field(metadata={"run_key": False})`` (settings that
    cannot change the result, such as the exact solver's ``threads``)."""
    keep = {f.name for f in dataclasses.fields(params) if f.metadata.get("run_key", True)}
    return {k: v for k, v in dataclasses.asdict(params).items() if k in keep}
