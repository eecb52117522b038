"""Per-setting summary statistics of a study, the way both papers report them.

Dorzán et al. (Tables I-IV) report, per instance and parameter setting, the
average, median, best and standard deviation of the final weight over 30
seeds; Qin et al. (§5) report best and mean over 20 runs. We add the number
of runs (and how many the study planned), the worst value, the mean solver
time and, where the certified optimum is known, the relative gap
``100 * (w - opt) / opt``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd

from mwt.analysis.labels import add_setting, is_reference, setting_columns, sort_natural

Optima = Mapping[tuple[str, str], float] | Callable[[str, str], float | None] | None

#: Relative tolerance under which a weight counts as the optimum (float summation order).
OPT_RTOL = 1e-9


def _lookup(optima: Optima, sha: str, weight: str) -> float | None:
    if optima is None:
        return None
    if callable(optima):
        return optima(sha, weight)
    return optima.get((sha, weight))


def _hashable(df: pd.DataFrame, cols: list[str]) -> pd.DataFrame:
    out = df.copy()
    for c in cols:
        if out[c].dtype == object:
            out[c] = out[c].map(lambda v: repr(v) if isinstance(v, list | dict | set) else v)
    return out


def add_gaps(df: pd.DataFrame, optima: Optima) -> pd.DataFrame:
    """``df`` (runs, as from ``mwt.load_runs``) with ``optimum`` and ``gap_pct``
    (``100 * (best_weight - optimum) / optimum``) per run; NaN where unknown.

    ``mwt.analysis.gaps(name)`` is the one-call version that also finds the optima.
    """
    out = df.copy()
    opt = [
        _lookup(optima, s, w) for s, w in zip(out["instance_sha256"], out["weight"], strict=True)
    ]
    out["optimum"] = pd.Series(opt, index=out.index, dtype="float64")
    out["gap_pct"] = 100.0 * (out["best_weight"] - out["optimum"]) / out["optimum"]
    return out


def default_by(ok: pd.DataFrame) -> list[str]:
    """Instance, weight, solver and every parameter that varies: one row per setting."""
    return ["instance_id", "n", "weight", "solver", *setting_columns(ok)]


def summarize(
    df: pd.DataFrame,
    *,
    by: list[str] | None = None,
    optima: Optima = None,
    planned: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """Aggregate the finished runs of ``df`` per instance, solver and setting.

    Args:
        df: a study, as returned by ``mwt.load_runs``.
        by: grouping columns; default instance, n, weight, solver and every
            parameter column that varies in the study.
        optima: certified optima, as a mapping ``(instance_sha256, weight) ->
            weight`` or a function of the same; adds ``optimum`` and gap columns.
        planned: the planned runs (:attr:`mwt.analysis.study.StudyPlan.runs`);
            adds ``planned`` (runs the study planned for the cell) and
            ``short`` (True when fewer finished).

    Returns:
        One row per group, in natural order, with ``setting`` (the short
        label), ``runs, average, median, best, worst, std, seconds`` and, with
        optima, ``optimum, gap_best_pct, gap_avg_pct, hits`` (runs that reached
        the optimum).
    """
    ok = df[df["status"] == "ok"] if "status" in df else df
    if ok.empty:
        raise ValueError("the study has no finished runs to summarise")
    by = default_by(ok) if by is None else by
    params = [c for c in by if c.startswith("param.")]
    ok = _hashable(ok, by)
    g = ok.groupby(by, dropna=False, sort=False)
    out = g.agg(
        instance_sha256=("instance_sha256", "first"),
        runs=("best_weight", "size"),
        average=("best_weight", "mean"),
        median=("best_weight", "median"),
        best=("best_weight", "min"),
        worst=("best_weight", "max"),
        std=("best_weight", "std"),
        seconds=("solver_seconds", "mean"),
    ).reset_index()
    if planned is not None and not planned.empty and set(by) <= set(planned.columns):
        counts = _hashable(planned, by).groupby(by, dropna=False).size().rename("planned")
        out = out.merge(counts.reset_index(), on=by, how="left")
        out["planned"] = out["planned"].astype("Int64")
        out["short"] = (out["runs"] < out["planned"]).fillna(False).astype(bool)
    if optima is not None:
        opt = [
            _lookup(optima, s, w)
            for s, w in zip(out["instance_sha256"], out["weight"], strict=False)
        ]
        out["optimum"] = pd.Series(opt, dtype="float64")
        out["gap_best_pct"] = 100.0 * (out["best"] - out["optimum"]) / out["optimum"]
        out["gap_avg_pct"] = 100.0 * (out["average"] - out["optimum"]) / out["optimum"]
        hit = ok.assign(
            _opt=[
                _lookup(optima, s, w)
                for s, w in zip(ok["instance_sha256"], ok["weight"], strict=True)
            ]
        )
        hit["_hit"] = hit["best_weight"] <= hit["_opt"].astype(float) * (1 + OPT_RTOL)
        hits = hit.groupby(by, dropna=False, sort=False)["_hit"].sum().rename("hits")
        out = out.merge(hits.reset_index(), on=by, how="left")
    out = add_setting(out, params) if "solver" in out else out
    return sort_natural(out, ["instance_id", "weight", "solver", *params])


def metaheuristic_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The rows of a summary that are settings of a metaheuristic (no reference solver)."""
    return table[~table["solver"].map(lambda s: is_reference(str(s)))]


def best_settings(
    table: pd.DataFrame, top: int = 4, *, by: str = "best", ties: bool = True
) -> pd.DataFrame:
    """The ``top`` settings per instance and weight with the smallest ``by``
    (``"best"``, the paper's rule, or ``"average"``), the layout of Dorzán et al.,
    Tables I-IV. With ``ties`` (the paper's tables), every setting tied with the
    ``top``-th one is kept too: their Table I lists five settings of LD40-1, all
    at Best 5493047. Reference solvers (greedy, Delaunay, exact) never rank.
    Rows are sorted by ``by``, then by the other statistic."""
    other = "average" if by == "best" else "best"
    keys = ["instance_id", "weight"]
    meta = metaheuristic_rows(table)
    parts = []
    for _, group in meta.groupby(keys, sort=False):
        ranked = group.sort_values([by, other], kind="stable")
        if ties and len(ranked) > top:
            cut = ranked[by].iloc[top - 1]
            ranked = ranked[ranked[by] <= cut + abs(cut) * 1e-12]
        else:
            ranked = ranked.head(top)
        parts.append(ranked)
    if not parts:
        return meta.iloc[0:0]
    out = pd.concat(parts)
    order = {iid: i for i, iid in enumerate(dict.fromkeys(table["instance_id"]))}
    out = out.assign(_o=out["instance_id"].map(order)).sort_values("_o", kind="stable")
    return out.drop(columns="_o").reset_index(drop=True)


def share_table(best: pd.DataFrame, params: list[str]) -> pd.DataFrame:
    """Share of each value of each swept parameter among the rows of ``best``
    (Dorzán et al., Table V: beta = 5 in 66.7 % of the best settings).

    Returns one row per (parameter, value): ``count``, ``rows`` (the total)
    and ``share_pct``, values in ascending order.
    """
    rows = []
    total = len(best)
    for c in params:
        values = best[c].dropna()
        for v, count in sorted(values.value_counts().items(), key=lambda kv: _order(kv[0])):
            rows.append(
                {
                    "parameter": c.removeprefix("param."),
                    "value": v,
                    "count": int(count),
                    "rows": total,
                    "share_pct": 100.0 * count / total if total else np.nan,
                }
            )
    return pd.DataFrame(rows, columns=["parameter", "value", "count", "rows", "share_pct"])


def _order(v: object) -> tuple:
    if isinstance(v, bool | int | float):
        return (0, float(v), "")
    return (1, 0.0, str(v))
