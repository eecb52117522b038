"""The solver registry and the shared run wrapper (checks, timing, validation, Result)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mwt import _core
from mwt.arrays import as_points
from mwt.instances.base import Instance
from mwt.messages import shown
from mwt.result import Result
from mwt.solvers import protocol
from mwt.solvers.cache import PrecomputeCache
from mwt.solvers.params import ParamSpec, RustStruct, params_class
from mwt.validation import validate_weighed

# A solver core: (points, weight, seed, params, progress) -> dict with at least
# "edges"; optional "trace", "evaluations", "info", "interrupted" (the layout of
# crates/mwt-py/src/protocol.rs).
Core = Callable[[np.ndarray, str, "int | None", Any, Any], dict[str, Any]]

#: A check of a relation between parameters (and the weight, when known):
#: ``relations(params, weight, where)`` raises ValueError in ParamSpec's format.
Relations = Callable[[dict[str, Any], "str | None", str], None]


@dataclass(frozen=True)
class SolverSpec:
    """A registered solver: its name, parameter declaration and core function.

    ``param_specs`` declares every parameter once (:mod:`mwt.solvers.params`);
    ``params_type`` is the parameter dataclass derived from it (``AcoParams``
    for ``"aco"``), which the solver's module exports under that name. ``relations``
    checks what one parameter alone cannot (``tournament_size <= popsize``);
    ``rust`` names the core's parameter struct, whose defaults are generated.
    ``cache`` is the solver's per-process cache of per-instance
    precomputations, if it has one (:mod:`mwt.solvers.cache`; its size
    changes no result).

    ``version`` is the solver's behaviour version: it changes whenever the same
    parameters and seed can give other output bits (edges, weight, trace).
    Records carry it as ``solver_version`` (``"aco/1"``) and a resumed study
    reports stored runs made by another version. ``tests/test_golden.py``
    pins each solver's output on fixed cases and fails until the version is
    bumped when they change.
    """

    name: str
    param_specs: tuple[ParamSpec, ...]
    core: Core
    stochastic: bool
    description: str
    version: int = field(kw_only=True)
    relations: Relations | None = field(default=None, kw_only=True)
    rust: RustStruct | None = field(default=None, kw_only=True)
    cache: PrecomputeCache[Any] | None = field(default=None, kw_only=True, compare=False)
    params_type: type = field(init=False, repr=False, compare=False)
    #: make_params' checked values by (weight, typed parameters): each setting checked once
    _checked: dict[Any, dict[str, Any]] = field(
        init=False, repr=False, compare=False, default_factory=dict
    )

    def __post_init__(self) -> None:
        names = [p.name for p in self.param_specs]
        if len(set(names)) != len(names):
            raise ValueError(f"solver {self.name!r} declares a parameter twice: {names}")
        cls_name = "".join(w.capitalize() for w in self.name.split("_")) + "Params"
        cls = params_class(cls_name, self.param_specs, f"Parameters of the solver {self.name!r}.")
        # The solver's module exports it under this name (pickling by reference).
        cls.__module__ = self.core.__module__
        object.__setattr__(self, "params_type", cls)

    @property
    def fingerprint(self) -> str:
        """``"<name>/<version>"``: what a record's ``solver_version`` holds."""
        return f"{self.name}/{self.version}"

    def param_spec(self, name: str) -> ParamSpec:
        """The declaration of parameter ``name`` (ValueError naming the allowed ones)."""
        for p in self.param_specs:
            if p.name == name:
                return p
        allowed = ", ".join(p.name for p in self.param_specs) or "(none)"
        raise ValueError(f"solver {self.name!r} has no parameter {name!r}; allowed: {allowed}")

    def make_params(self, *, weight: str | None = None, where: str = "", **params: Any) -> Any:
        """The parameter object of ``params`` (the others at their defaults),
        every value checked against its declaration and the relations between
        them (with ``weight`` when given); ValueError names the first bad one."""
        try:  # the same parameters again (the runs of one setting): checked once
            # (with their types: 1, 1.0 and True are equal keys; another order of
            # the same parameters only misses the memo)
            memo = (weight, tuple(params.items()), tuple(map(type, params.values())))
            values = self._checked.get(memo)
        except TypeError:  # an unhashable value: checked below, where it fails
            memo, values = None, None
        if values is not None:
            return self.params_type(**values)
        known = {p.name for p in self.param_specs}
        unknown = sorted(set(params) - known)
        if unknown:
            allowed = ", ".join(sorted(known)) or "(none)"
            raise ValueError(
                f"{where}unknown parameter(s) {', '.join(unknown)} for solver {self.name!r}; "
                f"allowed: {allowed}"
            )
        values = {
            p.name: p.check(params[p.name], where) if p.name in params else p.default
            for p in self.param_specs
        }
        if self.relations is not None:
            self.relations(values, weight, where)
        if memo is not None:
            if len(self._checked) >= 1024:
                self._checked.clear()
            self._checked[memo] = values
        return self.params_type(**values)

    def run_params(self, params: Any) -> dict[str, Any]:
        """A run's resolved parameters, as its key and record hold them: every
        parameter but those declared ``key_omit_default`` while at their default."""
        values = dict(vars(params))  # (not dataclasses.asdict: it deep-copies every field)
        for p in self.param_specs:
            if p.key_omit_default and values[p.name] == p.default:
                del values[p.name]
        return values

    def solve(
        self,
        points_or_instance: Any,
        *,
        weight: str,
        seed: int | None,
        progress: Any = None,
        **params: Any,
    ) -> Result:
        if isinstance(points_or_instance, Instance):  # checked once per instance
            pts = points_or_instance.checked_points
        else:
            pts = as_points(points_or_instance)
            _core.check_points(pts)
        p = self.make_params(weight=weight, where=f"{self.name}: ", **params)
        seed = check_seed(seed)
        if not self.stochastic:
            seed = None
        elif seed is None:
            seed = 0
        t0 = time.perf_counter()
        out = self.core(pts, weight, seed, p, progress)
        seconds = time.perf_counter() - t0
        edges = np.ascontiguousarray(out["edges"], dtype=np.int32)
        report, total = validate_weighed(pts, edges, weight)
        result = Result(
            solver=self.name,
            weight_type=weight,
            weight=total,
            edges=edges,
            seconds=seconds,
            params=dict(vars(p)),  # its fields (a generated dataclass: nothing else), scalars
            seed=seed,
            validation=report,
            trace=protocol.checked_trace(out.get("trace", {}), self.name),
            evaluations=int(out.get("evaluations", 1)),
            info=out.get("info", {}),
        )
        if out.get("interrupted"):
            raise protocol.SolverInterrupted(result)
        return result


def check_seed(seed: Any) -> int | None:
    """``seed`` as an int in [0, 2**64), or None; anything else (1.5, "3", -1) is refused,
    so the seed a record shows is the seed that ran."""
    if seed is None:
        return None
    if isinstance(seed, np.integer):
        seed = int(seed)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
        raise ValueError(f"seed must be an integer in [0, 2**64) or None, got {shown(seed)}")
    return seed


SOLVERS: dict[str, SolverSpec] = {}


def register(spec: SolverSpec) -> SolverSpec:
    if spec.name in SOLVERS:
        raise ValueError(f"solver {spec.name!r} is registered twice")
    SOLVERS[spec.name] = spec
    return spec


def get_solver(name: str) -> SolverSpec:
    try:
        return SOLVERS[name]
    except KeyError:
        raise ValueError(
            f"unknown solver {name!r}; choose one of {', '.join(sorted(SOLVERS))}"
        ) from None


def _load_builtin() -> None:
    """Kept for callers of older code: the built-in solvers register when
    :mod:`mwt.solvers` is imported (the list is in its ``__init__``)."""
    import mwt.solvers  # noqa: F401
