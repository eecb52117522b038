"""Settings, labels, sort order and number formats shared by every table and figure.

A *setting* is a solver with the values of the parameters that vary in the
study (:func:`setting_columns`). Its short label joins those values with
``-`` in column order, the way Dorzán et al. name theirs (``5-0.25-1`` for
beta=5, rho=0.25, elit=1); :func:`setting_legend` says what the positions
mean. Instances sort naturally (``LD40-2`` before ``LD40-10``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping
from typing import Any

import pandas as pd

#: Parameter columns never used to tell settings apart (they do not change the search).
NOT_SETTINGS = {"param.progress_every", "param.progress"}

#: Solvers that are references (deterministic constructions and the exact solver), never
#: ranked among the settings of a metaheuristic.
REFERENCE_SOLVERS = ("delaunay", "greedy", "exact")

#: Paper symbols of parameters, for legends (the ParamSpec symbols when available).
_SYMBOLS = {"beta": "β", "rho": "ρ", "alpha": "α", "elitist": "elit", "elitist_weight": "e"}


def natural_key(text: object) -> tuple:
    """Sort key splitting digits from the rest: ``LD40-2`` < ``LD40-10`` < ``LD80-1``."""
    parts = re.split(r"(\d+(?:\.\d+)?)", str(text))
    return tuple((0, float(p), "") if i % 2 else (1, 0.0, p) for i, p in enumerate(parts) if p)


def natural_sorted(values: Iterable[Any]) -> list[Any]:
    return sorted(values, key=natural_key)


def is_reference(solver: str) -> bool:
    """A deterministic baseline or the exact solver (a reference row, never a setting)."""
    if solver in REFERENCE_SOLVERS:
        return True
    try:
        from mwt.solvers import get_solver

        return not get_solver(solver).stochastic
    except ValueError:
        return False


def _missing(v: Any) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))


def setting_columns(df: pd.DataFrame) -> list[str]:
    """The ``param.*`` columns that take more than one value for some solver of
    the study: together with the solver they define a setting."""
    cols = []
    for c in df.columns:
        if not c.startswith("param.") or c in NOT_SETTINGS:
            continue
        values = df[c].map(lambda v: None if _missing(v) else repr(v))
        if values.groupby(df["solver"]).nunique().max() > 1:
            cols.append(c)
    return cols


def _decimals(values: Iterable[Any]) -> int:
    """Decimals that print every float of a column exactly enough (at most 4)."""
    best = 0
    for v in values:
        if isinstance(v, float) and not math.isnan(v) and not v.is_integer():
            for d in range(1, 5):
                if abs(round(v, d) - v) < 1e-12:
                    break
            best = max(best, d)
    return best


def value_formatter(values: Iterable[Any]) -> Any:
    """A function printing the values of one parameter column alike: bools as 0/1,
    floats with the same number of decimals (``0.10, 0.25, 0.50``; ``1, 5``)."""
    vals = [v for v in values if not _missing(v)]
    d = _decimals(vals)

    def fmt(v: Any) -> str:
        if _missing(v):
            return ""
        if isinstance(v, bool):
            return str(int(v))
        if isinstance(v, float):
            return f"{v:.{d}f}"
        return str(v)

    return fmt


def add_setting(df: pd.DataFrame, params: list[str] | None = None) -> pd.DataFrame:
    """``df`` with a ``setting`` column: the short label of each row's setting.

    Rows of a study with one metaheuristic get ``5-0.25-1``; with several
    solvers the solver name comes first (``aco 5-0.25-1``); a solver with no
    varying parameter is its name alone (``greedy``).
    """
    params = setting_columns(df) if params is None else params
    out = df.copy()
    fmts = {c: value_formatter(out[c]) for c in params}
    meta = out["solver"].map(lambda s: not is_reference(str(s)))
    several = out.loc[meta, "solver"].nunique() > 1
    labels = []
    for row in out[["solver", *params]].itertuples(index=False):
        solver, values = row[0], row[1:]
        shown = [fmts[c](v) for c, v in zip(params, values, strict=True) if not _missing(v)]
        if not shown:
            labels.append(str(solver))
        else:
            labels.append((f"{solver} " if several else "") + "-".join(shown))
    out["setting"] = labels
    return out


def setting_legend(df: pd.DataFrame, params: list[str] | None = None) -> str:
    """What the positions of a short label mean, e.g. ``setting = β-ρ-elit``."""
    params = setting_columns(df) if params is None else params
    if not params:
        return ""
    names = [_SYMBOLS.get(c.removeprefix("param."), c.removeprefix("param.")) for c in params]
    return "setting = " + "-".join(names)


def setting_label(row: Mapping[str, object], params: list[str]) -> str:
    """A long label of a setting, e.g. ``beta=5 rho=0.25 elitist=True``."""
    parts = []
    for c in params:
        v = row[c]
        if _missing(v):
            continue  # not a parameter of this row's solver
        if isinstance(v, float) and v.is_integer():
            v = int(v)
        parts.append(f"{c.removeprefix('param.')}={v}")
    return " ".join(parts) if parts else "default"


def sort_natural(df: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    """``df`` sorted by ``by``, text columns in natural order."""

    def key(col: pd.Series) -> pd.Series:
        if col.dtype == object or pd.api.types.is_string_dtype(col):
            return col.map(natural_key)
        return col

    cols = [c for c in by if c in df.columns]
    return df.sort_values(cols, key=key, kind="stable").reset_index(drop=True)


# --- number formats ------------------------------------------------------------------

WEIGHT_COLUMNS = {
    "average",
    "median",
    "best",
    "worst",
    "optimum",
    "delaunay",
    "greedy",
    "weight_value",
}


def weight_decimals(values: Iterable[float]) -> int:
    """One number of decimals for all weights of a table: none from 10^5 up (the
    ACO paper prints integers), else 2 (the GA paper's ``528.21``)."""
    vals = [abs(v) for v in values if isinstance(v, int | float) and not math.isnan(v)]
    return 0 if vals and min(vals) >= 1e5 else 2


def format_seconds(v: float) -> str:
    """Seconds in one format everywhere: three significant digits, no exponent."""
    if _missing(v):
        return ""
    if v >= 100:
        return f"{v:.0f}"
    if v >= 10:
        return f"{v:.1f}"
    if v >= 1:
        return f"{v:.2f}"
    return f"{v:.3f}"
