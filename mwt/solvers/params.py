"""One declaration per solver parameter, and everything derived from it.

Each solver module declares its parameters once, as a tuple of
:class:`ParamSpec` (name, type, default, range, symbol, unit, one line of
doc). From that tuple come:

- the Python parameter object (:func:`params_class`, e.g. ``AcoParams``),
- the range check at the boundary (:meth:`ParamSpec.check`, called by
  ``SolverSpec.make_params`` for ``mwt.solve`` and the study planner), with
  one error format,
- the Hydra structured schema ``solver/<name>_schema`` (from the parameter
  object, :func:`mwt.runner.config.solver_schema`), so ``conf/solver/<name>.yaml``
  lists nothing but what differs,
- the dict the binding receives (the resolved parameters; the core gets plain
  validated structs and keeps only debug assertions),
- the tables of ``docs/parameters.md`` and the Rust ``Default`` impls of the
  core's parameter structs (``python -m mwt.solvers.generate``; a test checks
  that the committed files are current),
- the search-space bounds of the tuner (``mwt.tuning``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np


@dataclass(frozen=True)
class ParamSpec:
    """One parameter of a solver.

    ``low``/``high`` bound a number (inclusive unless ``low_open``/``high_open``);
    ``choices`` lists the allowed values of a ``str`` (or ``int``) parameter;
    ``optional`` allows ``None`` (which disables the feature). ``log`` says
    that the natural tuning scale is logarithmic; ``tunable`` is False for
    budgets, stops and progress. ``key_omit_default``: the parameter is left
    out of a run's resolved parameters (so out of its run key and record)
    while it is at its default; for a parameter added after records were
    stored, whose default reproduces the behaviour they were made with, so
    that their keys stay valid.
    """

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
    key_omit_default: bool = False

    def __post_init__(self) -> None:
        if self.type not in (float, int, bool, str):
            raise TypeError(f"parameter {self.name}: type must be float, int, bool or str")
        if self.default is None and not self.optional:
            raise TypeError(f"parameter {self.name}: a None default needs optional=True")
        if self.default is not None:
            self.check(self.default, where="declared default of ")

    @property
    def annotation(self) -> Any:
        """The Python type of the field (``Optional[...]`` when optional)."""
        return Optional[self.type] if self.optional else self.type  # noqa: UP045 (OmegaConf)

    def allowed(self) -> str:
        """The allowed values, as the error messages state them."""
        if self.choices is not None:
            text = "one of " + ", ".join(repr(c) for c in self.choices)
        elif self.type is bool:
            text = "true or false"
        elif self.low is None and self.high is None:
            text = f"any finite {self.type.__name__}"
        else:
            lo = "-inf" if self.low is None else f"{self.low:g}"
            hi = "inf" if self.high is None else f"{self.high:g}"
            left = "(" if self.low_open or self.low is None else "["
            right = ")" if self.high_open or self.high is None else "]"
            text = f"{self.type.__name__} in {left}{lo}, {hi}{right}"
        return text + (" or null" if self.optional else "")

    def _bad(self, value: Any, where: str) -> ValueError:
        # built only for a bad value: allowed() formats the range (a run checks every value)
        return ValueError(f"{where}{self.name} = {value!r}: allowed {self.allowed()}")

    def check(self, value: Any, where: str = "") -> Any:
        """``value`` in the declared type (an int for a float parameter becomes
        a float, a numpy scalar a Python one), or ValueError
        ``"<where><name> = <value>: allowed <values>"``."""
        if value is None and self.optional:
            return None
        if self.type is bool:
            if isinstance(value, bool | np.bool_):
                return bool(value)
            if isinstance(value, int | np.integer) and value in (0, 1):  # the paper's elit = 0/1
                return bool(value)
            raise self._bad(value, where)
        if self.type is str:
            if not isinstance(value, str) or (
                self.choices is not None and value not in self.choices
            ):
                raise self._bad(value, where)
            return value
        if isinstance(value, bool | np.bool_):
            raise self._bad(value, where)
        if self.type is int:
            if not isinstance(value, int | np.integer):
                raise self._bad(value, where)
            v: Any = int(value)
        else:
            if not isinstance(value, int | float | np.integer | np.floating):
                raise self._bad(value, where)
            v = float(value)
        if not math.isfinite(v) or (self.choices is not None and v not in self.choices):
            raise self._bad(value, where)
        if self.low is not None and (v < self.low or (self.low_open and v == self.low)):
            raise self._bad(value, where)
        if self.high is not None and (v > self.high or (self.high_open and v == self.high)):
            raise self._bad(value, where)
        return v


@dataclass(frozen=True)
class RustStruct:
    """The core's parameter struct of a solver, whose ``Default`` impl is
    generated from the declaration into ``path`` (``python -m
    mwt.solvers.generate``). Its fields are the parameters but ``skip`` (those
    the binding passes elsewhere, e.g. to a precomputation), lower-cased
    (``Pc`` -> ``pc``)."""

    path: str
    name: str
    skip: tuple[str, ...] = ()


def params_class(name: str, specs: tuple[ParamSpec, ...], doc: str) -> type:
    """The parameter dataclass of a solver: one field per spec, its default
    and its annotation; the docstring lists the parameters."""
    fields = [(s.name, s.annotation, dataclasses.field(default=s.default)) for s in specs]
    cls = dataclasses.make_dataclass(name, fields)
    lines = [f"    {s.name}: {s.doc}" for s in specs]
    cls.__doc__ = doc + ("\n\nAttributes:\n" + "\n".join(lines) if lines else "")
    return cls


def common(name: str, **overrides: Any) -> ParamSpec:
    """A stop or progress parameter shared by the iterative solvers (one
    declaration, so every solver means the same by it)."""
    return dataclasses.replace(COMMON[name], **overrides)


#: The budgets and the progress period every iterative solver may take
#: (the core's ``mwt_core::protocol::Budget``).
COMMON: dict[str, ParamSpec] = {
    s.name: s
    for s in (
        ParamSpec(
            "time_limit",
            float,
            None,
            low=0.0,
            low_open=True,
            optional=True,
            unit="s",
            tunable=False,
            doc="stop after this many seconds (breaks reproducibility when it triggers)",
        ),
        ParamSpec(
            "target_weight",
            float,
            None,
            optional=True,
            tunable=False,
            doc="stop once the best weight is <= this",
        ),
        ParamSpec(
            "stagnation",
            int,
            None,
            low=1,
            optional=True,
            tunable=False,
            doc="stop after this many iterations without improving the best",
        ),
        ParamSpec(
            "progress_every",
            int,
            10,
            low=1,
            tunable=False,
            doc="iterations between progress reports (and Ctrl-C checks)",
        ),
    )
}
