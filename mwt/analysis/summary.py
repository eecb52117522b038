"""Per-setting summary statistics of a study, the way both papers report them.

Dorzán et al. (Tables I-IV) report, per instance and parameter setting, the
average, median, best and standard deviation of the final weight over 30
seeds; Qin et al. (§5) report best and mean over 20 runs. We add the number
of runs, the worst value, the mean solver time and, where the certified
optimum is known, the relative gap ``100 * (w - opt) / opt``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import pandas as pd

from mwt.analysis.labels import setting_columns

Optima = Mapping[tuple[str, str], float] | Callable[[str, str], float | None] | None


def _lookup(optima: Optima, sha: str, weight: str) -> float | None:
    if optima is None:
        return None
    if callable(optima):
        return optima(sha, weight)
    return optima.get((sha, weight))


def summarize(
    df: pd.DataFrame,
    *,
    by: list[str] | None = None,
    optima: Optima = None,
) -> pd.DataFrame:
    """Aggregate the finished runs of ``df`` per instance, solver and setting.

    Args:
        df: a study, as returned by ``mwt.load_runs``.
        by: grouping columns; default instance, weight, solver, part and every
            parameter column that varies in the study.
        optima: certified optima, as a mapping ``(instance_sha256, weight) ->
            weight`` or a function of the same; adds ``optimum`` and gap columns.

    Returns:
        One row per group with ``runs, average, median, best, worst, std,
        seconds`` and, with optima, ``optimum, gap_best_pct, gap_avg_pct``.
    """
    ok = df[df["status"] == "ok"].copy()
    if ok.empty:
        raise ValueError("the study has no finished runs to summarise")
    if by is None:
        by = ["instance_id", "n", "weight", "solver"]
        if "part" in ok and ok["part"].nunique() > 1:
            by.append("part")
        by += setting_columns(ok)
    for c in by:
        ok[c] = ok[c].astype(str) if ok[c].dtype == object else ok[c]
    g = ok.groupby(by, dropna=False, sort=True)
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
    if optima is not None:
        opt = [
            _lookup(optima, s, w)
            for s, w in zip(out["instance_sha256"], out["weight"], strict=False)
        ]
        out["optimum"] = pd.Series(opt, dtype="float64")
        out["gap_best_pct"] = 100.0 * (out["best"] - out["optimum"]) / out["optimum"]
        out["gap_avg_pct"] = 100.0 * (out["average"] - out["optimum"]) / out["optimum"]
    return out


def best_settings(table: pd.DataFrame, top: int = 4) -> pd.DataFrame:
    """The ``top`` settings per instance and weight with the smallest best weight
    (ties: smaller average), the layout of Dorzán et al., Tables I-IV."""
    keys = ["instance_id", "weight"]
    ranked = table.sort_values([*keys, "best", "average"], kind="stable")
    return ranked.groupby(keys, sort=False).head(top).reset_index(drop=True)
