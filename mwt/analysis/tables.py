"""The papers' comparison tables, computed from the stored runs (never typed in).

- :func:`reference_table`: Dorzán et al., Table VI, per instance: Delaunay,
  greedy, the best weight of each metaheuristic, the certified optimum and
  each one's gap. Delaunay and greedy come from the study's own baseline
  runs, else they are computed here (``mwt.solve``, deterministic).
- :func:`ga_examples_table`: Qin, Wang & Gong §4: per example, GT, GMWT
  best, GT as a percentage of GMWT, the optimum and the gaps.
- :func:`sweep_table`: the data of their Figs. 11-12, best, mean and worst
  final weight over the runs against one swept parameter.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from mwt.analysis.labels import is_reference, natural_key, setting_columns, sort_natural
from mwt.analysis.study import instance_points

Optima = Mapping[tuple[str, str], float]

BASELINES = ("delaunay", "greedy")


def _gap(w: float, opt: float | None) -> float:
    if opt is None or not np.isfinite(opt) or not np.isfinite(w):
        return np.nan
    return 100.0 * (w - opt) / opt


def baseline_weights(ok: pd.DataFrame, instances: dict[str, Any] | None = None) -> pd.DataFrame:
    """Delaunay and greedy weight per (instance, weight): from the study's runs of
    those solvers, else computed now. Columns ``delaunay, greedy`` and
    ``delaunay_source, greedy_source`` (``study`` or ``computed``)."""
    import mwt

    keys = ok[["instance_id", "instance_sha256", "n", "weight"]].drop_duplicates()
    rows = []
    for iid, sha, n, weight in keys.itertuples(index=False):
        row: dict[str, Any] = {"instance_id": iid, "instance_sha256": sha, "n": n, "weight": weight}
        mine = ok[(ok["instance_sha256"] == sha) & (ok["weight"] == weight)]
        for b in BASELINES:
            stored = mine.loc[mine["solver"] == b, "best_weight"]
            if len(stored):
                row[b], row[f"{b}_source"] = float(stored.min()), "study"
                continue
            inst = instance_points(str(iid), str(sha), instances)
            if inst is None:
                row[b], row[f"{b}_source"] = np.nan, "unknown instance"
                continue
            row[b] = float(mwt.solve(inst, b, weight=str(weight)).weight)
            row[f"{b}_source"] = "computed"
        rows.append(row)
    return pd.DataFrame(rows)


def reference_table(
    ok: pd.DataFrame,
    optima: Optima | None = None,
    *,
    instances: dict[str, Any] | None = None,
    baselines: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """Dorzán et al., Table VI, with the certified optimum and every gap.

    One row per instance and weight: ``delaunay``, ``greedy``, for each
    metaheuristic ``<solver>`` its best weight over all its runs and settings
    (``<solver>_runs`` runs), ``optimum``, ``gap_<x>_pct`` for each, and
    ``<solver>_below_delaunay_pct`` (the paper's "ACO-MWT reduced the weight
    by 1 % to 5 % with regard to DT").
    """
    optima = optima or {}
    base = baselines if baselines is not None else baseline_weights(ok, instances)
    metas = [s for s in dict.fromkeys(ok["solver"]) if not is_reference(str(s))]
    out = base.copy()
    for s in metas:
        runs = ok[ok["solver"] == s].groupby(["instance_sha256", "weight"])["best_weight"]
        agg = runs.agg(["min", "size"]).rename(columns={"min": s, "size": f"{s}_runs"})
        out = out.merge(agg.reset_index(), on=["instance_sha256", "weight"], how="left")
    out["optimum"] = [
        optima.get((sha, w), np.nan)
        for sha, w in zip(out["instance_sha256"], out["weight"], strict=True)
    ]
    for col in [*BASELINES, *metas]:
        out[f"gap_{col}_pct"] = [_gap(v, o) for v, o in zip(out[col], out["optimum"], strict=True)]
    for s in metas:
        out[f"{s}_below_delaunay_pct"] = 100.0 * (out["delaunay"] - out[s]) / out["delaunay"]
    return sort_natural(out, ["n", "instance_id", "weight"])


def examples_part(ok: pd.DataFrame, part_keys: dict[str, set[str]], solver: str) -> str | None:
    """The part whose runs of ``solver`` cover the most instances (the GA paper's
    "examples" part of ``conf/experiment/qin1997.yaml``), or None without parts."""
    if len(part_keys) < 2:
        return None
    runs = ok[ok["solver"] == solver]
    best, cover = None, 0
    for part, keys in part_keys.items():
        c = runs.loc[runs["key"].isin(keys), "instance_sha256"].nunique()
        if c > cover:
            best, cover = part, c
    return best


def ga_examples_table(
    ok: pd.DataFrame,
    optima: Optima | None = None,
    *,
    solver: str = "ga",
    part_keys: dict[str, set[str]] | None = None,
    instances: dict[str, Any] | None = None,
    baselines: pd.DataFrame | None = None,
    order: list[str] | None = None,
) -> pd.DataFrame:
    """Qin, Wang & Gong §4: GT against GMWT per example, with the optimum.

    GMWT is the best (and mean) weight of ``solver``'s runs in the examples
    part (:func:`examples_part`; every run of the solver without parts).
    Columns: ``example`` (1, 2, ...), ``instance_id, n, weight, greedy,
    ga_best, ga_mean, runs, greedy_pct_of_ga`` (the paper's 159.19 %),
    ``optimum, gap_greedy_pct, gap_ga_best_pct, gap_ga_mean_pct``.
    """
    optima = optima or {}
    part = examples_part(ok, part_keys or {}, solver)
    runs = ok[ok["solver"] == solver]
    if part is not None:
        runs = runs[runs["key"].isin((part_keys or {})[part])]
    if runs.empty:
        return pd.DataFrame()
    base = baselines if baselines is not None else baseline_weights(ok, instances)
    present = set(runs["instance_sha256"])
    # Examples in the config's order (``order``: sha256 in plan order), as the paper numbers them.
    order = [sha for sha in (order or []) if sha in present]
    order += [sha for sha in dict.fromkeys(runs["instance_sha256"]) if sha not in order]
    rows = []
    for sha in order:
        mine = runs[runs["instance_sha256"] == sha]
        first = mine.iloc[0]
        weight = first["weight"]
        b = base[(base["instance_sha256"] == sha) & (base["weight"] == weight)]
        gt = float(b["greedy"].iloc[0]) if len(b) else np.nan
        opt = optima.get((sha, weight), np.nan)
        best, mean = float(mine["best_weight"].min()), float(mine["best_weight"].mean())
        rows.append(
            {
                "instance_id": first["instance_id"],
                "instance_sha256": sha,
                "n": int(first["n"]),
                "weight": weight,
                "greedy": gt,
                "ga_best": best,
                "ga_mean": mean,
                "runs": len(mine),
                "greedy_pct_of_ga_best": 100.0 * gt / best,
                "optimum": opt,
                "gap_greedy_pct": _gap(gt, opt),
                "gap_ga_best_pct": _gap(best, opt),
                "gap_ga_mean_pct": _gap(mean, opt),
            }
        )
    out = pd.DataFrame(rows)
    out.insert(0, "example", range(1, len(out) + 1))
    return out


def sweeps(
    ok: pd.DataFrame, part_keys: dict[str, set[str]] | None = None
) -> list[tuple[str, str, pd.DataFrame]]:
    """The one-parameter sweeps of a study: ``(part, parameter, runs)`` for every
    part (or the whole study without parts) in which the runs of one
    metaheuristic vary exactly one parameter (Qin et al.: population size, C)."""
    meta = ok[~ok["solver"].map(lambda s: is_reference(str(s)))]
    groups: list[tuple[str, pd.DataFrame]] = []
    if part_keys and len(part_keys) > 1:
        for part, keys in part_keys.items():
            groups.append((part, meta[meta["key"].isin(keys)]))
    else:
        groups.append(("", meta))
    out = []
    for part, runs in groups:
        if runs.empty or runs["solver"].nunique() != 1:
            continue
        params = setting_columns(runs)
        if len(params) == 1:
            out.append((part, params[0], runs))
    return out


def sweep_table(runs: pd.DataFrame, param: str) -> pd.DataFrame:
    """Best, mean and worst final weight over the runs, per instance and value of
    ``param`` (the points of Qin et al., Figs. 11-12), with ``runs`` per point."""
    g = runs.groupby(["instance_id", "instance_sha256", "n", "weight", param], dropna=False)
    out = g["best_weight"].agg(best="min", mean="mean", worst="max", runs="size").reset_index()
    out = out.rename(columns={param: "value"})
    out.insert(4, "parameter", param.removeprefix("param."))
    keys = out["instance_id"].map(natural_key)
    return (
        out.assign(_k=keys).sort_values(["_k", "value"]).drop(columns="_k").reset_index(drop=True)
    )
