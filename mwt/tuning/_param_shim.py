"""TEMPORARY SHIM -- delete once ``mwt/solvers/params.py`` (issue 10, contract 3 of
the common brief) is on main.

It builds ParamSpec-shaped declarations for the ACO and the GA from today's
parameter dataclasses (``mwt.solvers.aco.AcoParams``, ``mwt.solvers.ga.GaParams``)
and the ranges their ``check()`` enforces, so that the tuner can be written
against the real interface::

    get_solver(name).param_specs: tuple[ParamSpec, ...]
    get_solver(name).param_spec(name) -> ParamSpec   (ValueError naming the allowed ones)

Only :func:`mwt.tuning.space.solver_params` imports this module, and only when
the registered solver has no ``param_specs`` yet.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from mwt.solvers.registry import SolverSpec


@dataclass(frozen=True)
class ParamSpec:
    """Contract 3's ParamSpec (same fields, same meaning)."""

    name: str
    type: type
    default: Any
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple | None = None
    optional: bool = False
    log: bool = False
    symbol: str = ""
    unit: str = ""
    doc: str = ""
    tunable: bool = True

    def allowed(self) -> str:
        """The allowed values, as the error messages state them."""
        if self.choices is not None:
            text = "one of " + ", ".join(repr(c) for c in self.choices)
        elif self.type is bool:
            text = "true or false"
        elif self.low is None and self.high is None:
            text = f"any {self.type.__name__}"
        else:
            lo = "-inf" if self.low is None else f"{self.low:g}"
            hi = "inf" if self.high is None else f"{self.high:g}"
            left = "(" if self.low_open or self.low is None else "["
            right = ")" if self.high_open or self.high is None else "]"
            text = f"{self.type.__name__} in {left}{lo}, {hi}{right}"
        return text + (" or null" if self.optional else "")

    def check(self, value: Any, where: str = "") -> Any:
        """``value`` if allowed, else ValueError ``"<where><name> = v: allowed ..."``."""
        if value is None and self.optional:
            return None
        bad = ValueError(f"{where}{self.name} = {value!r}: allowed {self.allowed()}")
        if self.type is bool:
            if not isinstance(value, bool):
                raise bad
            return value
        if self.type is str:
            if not isinstance(value, str) or (
                self.choices is not None and value not in self.choices
            ):
                raise bad
            return value
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise bad
        if self.type is int and not isinstance(value, int):
            raise bad
        if self.choices is not None and value not in self.choices:
            raise bad
        v = float(value)
        if not math.isfinite(v):
            raise bad
        if self.low is not None and (v < self.low or (self.low_open and v == self.low)):
            raise bad
        if self.high is not None and (v > self.high or (self.high_open and v == self.high)):
            raise bad
        return value


def _aco() -> tuple[ParamSpec, ...]:
    from mwt.solvers import aco

    P = ParamSpec
    return (
        P("alpha", float, 1.0, low=0.0, symbol="α", doc="pheromone exponent (eq. 1)"),
        P("beta", float, 5.0, low=0.0, symbol="β", doc="heuristic exponent (eq. 1)"),
        P("rho", float, 0.25, low=0.0, high=1.0, low_open=True, symbol="ρ", doc="evaporation"),
        P("elitist", bool, True, symbol="elit", doc="best-so-far deposits an extra e*Q/L_best"),
        P("elitist_weight", float, 1.0, low=0.0, symbol="e", doc="weight of the elitist deposit"),
        P("criterion", int, 1, choices=(1, 2, 3), doc="SelectPoint rule"),
        P("ants", int, 50, low=1, symbol="K", doc="ants per cycle"),
        P("cycles", int, 1000, low=1, symbol="C", doc="cycles", tunable=False),
        P("tau0", float, None, low=0.0, low_open=True, optional=True, log=True, symbol="τ0"),
        P("q", float, 1.0, low=0.0, low_open=True, log=True, symbol="Q", doc="deposit constant"),
        P("heuristic", str, "inverse_distance", choices=aco.HEURISTICS),
        P("local_search", str, "none", choices=aco.LOCAL_SEARCHES),
        P("local_search_scope", str, "iteration_best", choices=aco.LOCAL_SEARCH_SCOPES),
        P("candidates", str, "all", choices=aco.CANDIDATES),
        P(
            "time_limit",
            float,
            None,
            low=0.0,
            low_open=True,
            optional=True,
            unit="s",
            tunable=False,
        ),
        P("target_weight", float, None, optional=True, tunable=False),
        P("stagnation", int, None, low=1, optional=True, tunable=False),
        P("progress_every", int, 10, low=1, tunable=False),
    )


def _ga() -> tuple[ParamSpec, ...]:
    from mwt.solvers import ga

    P = ParamSpec
    return (
        P("popsize", int, 50, low=2, symbol="PopuSize", doc="population size"),
        P("generations", int, 2000, low=1, doc="maximal generations", tunable=False),
        P("C", float, 0.4, low=0.0, high=1.0, symbol="C", doc="adaptive constant, C1 = C2"),
        P("C1", float, None, low=0.0, high=1.0, optional=True, symbol="C1"),
        P("C2", float, None, low=0.0, high=1.0, optional=True, symbol="C2"),
        P("Pc", float, 0.55, low=0.0, high=1.0, symbol="P_c", doc="crossover probability"),
        P("Pm", float, 0.01, low=0.0, high=1.0, log=True, symbol="P_m", doc="mutation prob."),
        P("eps", float, None, low=0.0, optional=True, tunable=False),
        P("init", str, "random_insertion", choices=ga.INITS),
        P("init_flips", int, None, low=0, optional=True),
        P("selection", str, "random", choices=ga.SELECTIONS),
        P("tournament_size", int, 2, low=1),
        P("mutation", str, "per_edge", choices=ga.MUTATIONS),
        P("local_search", str, "none", choices=ga.LOCAL_SEARCHES),
        P(
            "time_limit",
            float,
            None,
            low=0.0,
            low_open=True,
            optional=True,
            unit="s",
            tunable=False,
        ),
        P("target_weight", float, None, optional=True, tunable=False),
    )


_BUILDERS = {"aco": _aco, "ga": _ga}


@dataclass(frozen=True)
class ShimSolver:
    """A registered solver seen through contract 3 (``param_specs``, ``param_spec``)."""

    spec: SolverSpec
    param_specs: tuple[ParamSpec, ...]

    @property
    def name(self) -> str:
        return self.spec.name

    def param_spec(self, name: str) -> ParamSpec:
        for p in self.param_specs:
            if p.name == name:
                return p
        allowed = ", ".join(p.name for p in self.param_specs) or "(none)"
        raise ValueError(f"solver {self.spec.name!r} has no parameter {name!r}; allowed: {allowed}")


def shim(spec: SolverSpec) -> ShimSolver:
    """``spec`` with ParamSpec declarations (none for a solver without parameters)."""
    builder = _BUILDERS.get(spec.name)
    specs = builder() if builder is not None else ()
    declared = {p.name for p in specs}
    fields = {f.name for f in dataclasses.fields(spec.params_type)}
    assert declared <= fields, f"shim out of date for {spec.name}: {sorted(declared - fields)}"
    return ShimSolver(spec, specs)
