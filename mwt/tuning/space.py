"""The search space of a tuning study, checked against the solver's own
parameter declaration (contract 3: ``get_solver(name).param_specs``).

A space maps parameter names to a range (``low``, ``high``, optional
``log`` and ``step``) or a list of ``choices``, with an optional condition
``when: {other: value}`` (``elitist_weight`` only when ``elitist`` is true).
Types come from the declaration: a float parameter is sampled with
``suggest_float``, an int with ``suggest_int``, a bool or str (or any
parameter given ``choices``) with ``suggest_categorical``. A missing bound is
the declared one when that is finite and closed; a range or a choice that the
declaration does not allow is an error before any trial runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from mwt.solvers import get_solver


class TuneConfigError(ValueError):
    """A tuning config that cannot run; the message names the field and the fix."""


class ParamSpecLike(Protocol):
    name: str
    type: type
    default: Any
    low: float | None
    high: float | None
    low_open: bool
    high_open: bool
    choices: tuple | None
    optional: bool
    log: bool
    tunable: bool

    def check(self, value: Any, where: str = "") -> Any: ...


class SolverParams(Protocol):
    """What the tuner needs of a registered solver (contract 3)."""

    name: str
    param_specs: tuple[ParamSpecLike, ...]

    def param_spec(self, name: str) -> ParamSpecLike: ...


def solver_params(name: str) -> SolverParams:
    """The registered solver ``name`` with its parameter declaration.

    Raises TuneConfigError for an unknown solver.
    """
    try:
        spec = get_solver(name)
    except ValueError as e:
        raise TuneConfigError(f"solver.name: {e}") from None
    return spec  # type: ignore[return-value]


def declared_range(p: ParamSpecLike) -> str:
    """The declaration's allowed values, as error messages state them."""
    if p.choices is not None:
        return "one of " + ", ".join(repr(c) for c in p.choices)
    if p.type is bool:
        return "true or false"
    lo = "-inf" if p.low is None else f"{p.low:g}"
    hi = "inf" if p.high is None else f"{p.high:g}"
    left = "(" if p.low_open or p.low is None else "["
    right = ")" if p.high_open or p.high is None else "]"
    return f"{p.type.__name__} in {left}{lo}, {hi}{right}"


@dataclass(frozen=True)
class Dimension:
    """One tuned parameter, in Optuna's terms."""

    name: str
    kind: str  # "float" | "int" | "categorical"
    low: float | int | None = None
    high: float | int | None = None
    log: bool = False
    step: float | int | None = None
    choices: tuple[Any, ...] = ()
    when: tuple[tuple[str, Any], ...] = ()

    def active(self, params: Mapping[str, Any]) -> bool:
        """Is the parameter tuned in a trial whose earlier parameters are ``params``?"""
        return all(k in params and params[k] == v for k, v in self.when)

    def values(self) -> list[Any]:
        """The finite list of values (choices, or a stepped range), for the grid sampler."""
        if self.kind == "categorical":
            return list(self.choices)
        if self.step is None or self.log:
            raise TuneConfigError(
                f"space.{self.name}: the grid sampler needs choices (or a step without log) "
                "for every parameter"
            )
        assert self.low is not None and self.high is not None
        count = int(math.floor((self.high - self.low) / self.step + 1e-9)) + 1
        vals = [self.low + i * self.step for i in range(count)]
        return [int(v) for v in vals] if self.kind == "int" else [round(v, 12) for v in vals]

    def describe(self) -> str:
        cond = " when " + ", ".join(f"{k}={v!r}" for k, v in self.when) if self.when else ""
        if self.kind == "categorical":
            return f"{self.name} in {list(self.choices)}{cond}"
        scale = ", log" if self.log else ""
        step = f", step {self.step}" if self.step is not None else ""
        return f"{self.name} {self.kind} in [{self.low}, {self.high}]{scale}{step}{cond}"


@dataclass(frozen=True)
class SearchSpace:
    """The tuned parameters, in the order they are suggested (conditions first)."""

    dims: tuple[Dimension, ...]
    names: frozenset[str] = field(default_factory=frozenset)

    def suggest(self, trial: Any) -> dict[str, Any]:
        """The tuned parameters of ``trial`` (an ``optuna.Trial``), active ones only."""
        params: dict[str, Any] = {}
        for d in self.dims:
            if not d.active(params):
                continue
            if d.kind == "categorical":
                params[d.name] = trial.suggest_categorical(d.name, list(d.choices))
            elif d.kind == "int":
                step = 1 if d.step is None else int(d.step)
                params[d.name] = trial.suggest_int(d.name, d.low, d.high, step=step, log=d.log)
            else:
                params[d.name] = trial.suggest_float(d.name, d.low, d.high, step=d.step, log=d.log)
        return params

    def grid(self) -> dict[str, list[Any]]:
        """The search space of ``optuna.samplers.GridSampler``."""
        for d in self.dims:
            if d.when:
                raise TuneConfigError(
                    f"space.{d.name}: the grid sampler takes no conditional parameters "
                    "(drop `when`, or use another sampler)"
                )
        return {d.name: d.values() for d in self.dims}

    def check_setting(self, setting: Mapping[str, Any], where: str) -> dict[str, Any]:
        """A dict of tuned values (an ``enqueue`` entry): names and values in the space."""
        out: dict[str, Any] = {}
        for k, v in setting.items():
            dim = next((d for d in self.dims if d.name == k), None)
            if dim is None:
                raise TuneConfigError(
                    f"{where}.{k}: not a tuned parameter; the space has {', '.join(self.names)}"
                )
            if dim.kind == "categorical":
                if v not in dim.choices:
                    raise TuneConfigError(f"{where}.{k} = {v!r}: not one of {list(dim.choices)}")
            else:
                ok = isinstance(v, int | float) and not isinstance(v, bool)
                if not ok or not (dim.low <= v <= dim.high):  # type: ignore[operator]
                    raise TuneConfigError(
                        f"{where}.{k} = {v!r}: outside the space [{dim.low}, {dim.high}]"
                    )
                if dim.kind == "int" and not float(v).is_integer():
                    raise TuneConfigError(f"{where}.{k} = {v!r}: expected an integer")
                v = int(v) if dim.kind == "int" else float(v)
            out[k] = v
        return out


def _typed_entry(name: str, conf: Any) -> dict[str, Any]:
    """A space entry checked against :class:`mwt.tuning.config.SpaceParamConf`
    (a list is shorthand for its choices)."""
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    from mwt.tuning.config import SpaceParamConf

    if isinstance(conf, list | tuple):
        conf = {"choices": list(conf)}
    if not isinstance(conf, Mapping):
        raise TuneConfigError(
            f"space.{name} = {conf!r}: give {{low: .., high: ..}} (optional log, step, when) "
            "or {choices: [...]}"
        )
    try:
        typed = OmegaConf.merge(OmegaConf.structured(SpaceParamConf), dict(conf))
    except OmegaConfBaseException as e:
        fields = "low, high, log, step, choices, when"
        raise TuneConfigError(f"space.{name}: {e.msg} (an entry has the fields {fields})") from None
    out = OmegaConf.to_container(typed)
    assert isinstance(out, dict)
    return out


def _integral(name: str, what: str, v: float) -> int:
    if not float(v).is_integer():
        raise TuneConfigError(f"space.{name}.{what} = {v!r}: {name} is an integer parameter")
    return int(v)


def _dimension(p: ParamSpecLike, conf: Mapping[str, Any]) -> Dimension:
    name = p.name
    where = f"space.{name}"
    if not p.tunable:
        raise TuneConfigError(
            f"{where}: {name} is not tunable (a budget, stop or output parameter); "
            f"set it under budget: or solver: instead"
        )
    choices = conf.get("choices")
    low, high = conf.get("low"), conf.get("high")
    log, step = bool(conf.get("log", False)), conf.get("step")
    when = tuple((str(k), v) for k, v in (conf.get("when") or {}).items())
    if choices is None and p.choices is None and p.type not in (bool, str):
        return _range(p, low, high, log, step, when)
    if low is not None or high is not None or log or step is not None:
        raise TuneConfigError(
            f"{where}: give either choices or a range (low/high/log/step), not both"
        )
    if choices is None:
        choices = [False, True] if p.type is bool else list(p.choices or ())
    choices = list(choices)
    if len(choices) < 2 or len({repr(c) for c in choices}) != len(choices):
        raise TuneConfigError(
            f"{where}.choices = {choices!r}: need at least two distinct values "
            f"(a single value is a fixed parameter: set it under solver:)"
        )
    checked = []
    for c in choices:
        if p.type is float and isinstance(c, int) and not isinstance(c, bool):
            c = float(c)
        try:
            checked.append(p.check(c, where=f"{where}.choices: "))
        except ValueError as e:
            raise TuneConfigError(f"{e} (the solver's declaration)") from None
    return Dimension(name, "categorical", choices=tuple(checked), when=when)


def _range(p: ParamSpecLike, low: Any, high: Any, log: bool, step: Any, when: tuple) -> Dimension:
    name, where = p.name, f"space.{p.name}"
    allowed = declared_range(p)
    for what, given, declared, is_open in (
        ("low", low, p.low, p.low_open),
        ("high", high, p.high, p.high_open),
    ):
        if given is None and (declared is None or is_open or not math.isfinite(declared)):
            raise TuneConfigError(
                f"{where}: give {what} (the solver allows {allowed}, which has no usable "
                f"{what} bound)"
            )
    low = p.low if low is None else low
    high = p.high if high is None else high
    if p.type is int:
        low, high = _integral(name, "low", low), _integral(name, "high", high)
    else:
        low, high = float(low), float(high)
    if not low < high:
        raise TuneConfigError(
            f"{where}: low = {low!r} must be less than high = {high!r} "
            f"(a single value is a fixed parameter: set it under solver:)"
        )
    for what, v in (("low", low), ("high", high)):
        try:
            p.check(v)
        except ValueError:
            raise TuneConfigError(
                f"{where}.{what} = {v!r} is outside the solver's range: {name} allows {allowed}"
            ) from None
    if log and low <= 0:
        raise TuneConfigError(f"{where}: log scale needs low > 0, got low = {low!r}")
    if step is not None:
        if log:
            raise TuneConfigError(f"{where}: Optuna takes either log or step, not both")
        if not step > 0:
            raise TuneConfigError(f"{where}.step = {step!r}: must be > 0")
        step = _integral(name, "step", step) if p.type is int else float(step)
    kind = "int" if p.type is int else "float"
    return Dimension(name, kind, low=low, high=high, log=log, step=step, when=when)


def build_space(
    solver: SolverParams, space: Mapping[str, Mapping[str, Any]], fixed: Mapping[str, Any]
) -> SearchSpace:
    """Check ``space`` (the config's ``space:``) against ``solver``'s declaration.

    ``fixed`` holds the budget, whose parameters cannot be tuned as well.

    Raises:
        TuneConfigError: an unknown or untunable parameter, a range or choice
            outside the declaration, low >= high, a bad condition.
    """
    if not space:
        tunable = [p.name for p in solver.param_specs if p.tunable]
        raise TuneConfigError(
            f"space: empty; tune at least one of {solver.name}'s parameters: "
            + (", ".join(tunable) or "(it has none)")
        )
    dims: dict[str, Dimension] = {}
    for name, conf in space.items():
        try:
            p = solver.param_spec(str(name))
        except ValueError as e:
            raise TuneConfigError(f"space.{name}: {e}") from None
        dims[str(name)] = _dimension(p, _typed_entry(str(name), conf))
        if name in fixed:
            raise TuneConfigError(f"space.{name}: also set in budget:; tune it or fix it, not both")
    for d in dims.values():
        for k, v in d.when:
            cond = dims.get(k)
            if cond is None or k == d.name:
                raise TuneConfigError(
                    f"space.{d.name}.when.{k}: the condition must name another tuned parameter "
                    f"(one of {', '.join(n for n in dims if n != d.name)})"
                )
            if cond.kind != "categorical" or v not in cond.choices:
                raise TuneConfigError(
                    f"space.{d.name}.when.{k} = {v!r}: {k} never takes this value "
                    f"(its values: {list(cond.choices) if cond.choices else cond.describe()})"
                )
    return SearchSpace(tuple(_ordered(dims)), frozenset(dims))


def _ordered(dims: dict[str, Dimension]) -> list[Dimension]:
    """Conditions before the parameters that depend on them (config order otherwise)."""
    out: list[Dimension] = []
    placed: set[str] = set()
    pending = list(dims.values())
    while pending:
        ready = [d for d in pending if all(k in placed for k, _ in d.when)]
        if not ready:
            names = ", ".join(d.name for d in pending)
            raise TuneConfigError(f"space: circular `when` conditions among {names}")
        for d in ready:
            out.append(d)
            placed.add(d.name)
        pending = [d for d in pending if d.name not in placed]
    return out
