"""Paired tests of the held-out validation.

- :func:`paired_comparison`: per instance, each setting against a baseline on
  the same seeds (Wilcoxon signed-rank), Holm-corrected over the family.
  TEMPORARY: the analysis stage is adding ``mwt.analysis.stats.paired_comparison``
  (issue 11) with this signature (a superset of these columns); once it is on
  main, import it instead and delete this one.
- :func:`across_instances`: one setting against others over the instances
  (blocks = instances, values = the per-instance mean), Wilcoxon signed-rank,
  Holm-corrected over the comparisons.

Values are minimised: "better" means smaller.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats


def holm(p: Sequence[float]) -> np.ndarray:
    """Holm-adjusted p-values (step-down, monotone, capped at 1)."""
    p = np.asarray(p, dtype=float)
    order = np.argsort(p)
    adjusted = np.empty(len(p))
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(p) - rank) * p[i]))
        adjusted[i] = running
    return adjusted


def _wilcoxon(d: np.ndarray) -> tuple[float, float]:
    if len(d) == 0 or np.all(d == 0):
        return 0.0, 1.0
    res = stats.wilcoxon(d, zero_method="zsplit")
    return float(res.statistic), float(res.pvalue)


def _verdict(p_holm: float, median_diff: float, alpha: float) -> str:
    if not p_holm < alpha or median_diff == 0:
        return "no significant difference"
    return "better" if median_diff < 0 else "worse"


def paired_comparison(
    df: pd.DataFrame,
    *,
    baseline: str,
    value: str = "best_weight",
    by: Sequence[str] = ("instance_id", "weight"),
    setting: str = "setting",
    alpha: float = 0.05,
) -> pd.DataFrame:
    """Each setting against ``baseline`` (a label of the ``setting`` column), per
    group ``by`` (an instance under one weight), paired by seed.

    Returns one row per (group, other setting): ``setting``, ``baseline``,
    ``pairs``, ``test``, ``statistic``, ``p``, ``p_holm`` (Holm over all rows),
    ``median_diff`` (setting - baseline over the paired seeds) and ``verdict``
    (``better``, ``worse``, ``no significant difference``).
    """
    rows: list[dict[str, Any]] = []
    for key, group in df.groupby(list(by), sort=False):
        key = key if isinstance(key, tuple) else (key,)
        base = group[group[setting] == baseline].groupby("seed")[value].first()
        if base.empty:
            continue
        for label, sub in group[group[setting] != baseline].groupby(setting, sort=False):
            x = sub.groupby("seed")[value].first()
            common = x.index.intersection(base.index)
            d = x.loc[common].to_numpy(float) - base.loc[common].to_numpy(float)
            stat, p = _wilcoxon(d)
            rows.append(
                {
                    **dict(zip(by, key, strict=True)),
                    "setting": label,
                    "baseline": baseline,
                    "pairs": len(d),
                    "test": "wilcoxon",
                    "statistic": stat,
                    "p": p,
                    "median_diff": float(np.median(d)) if len(d) else float("nan"),
                }
            )
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    out["p_holm"] = holm(out["p"].to_numpy())
    out["verdict"] = [
        _verdict(ph, md, alpha) for ph, md in zip(out["p_holm"], out["median_diff"], strict=True)
    ]
    return out


def across_instances(table: pd.DataFrame, setting: str, alpha: float = 0.05) -> pd.DataFrame:
    """``setting`` against every other column of ``table`` (rows: instances;
    values: e.g. the mean gap over the seeds), Wilcoxon signed-rank over the
    instances, Holm-corrected over the comparisons.

    Returns one row per other column: ``setting``, ``vs``, ``instances``,
    ``median_diff`` (setting - other), ``wins`` / ``ties`` / ``losses`` of
    ``setting``, ``p``, ``p_holm``, ``verdict``.
    """
    rows = []
    for other in [c for c in table.columns if c != setting]:
        pair = table[[setting, other]].dropna()
        d = (pair[setting] - pair[other]).to_numpy(float)
        _, p = _wilcoxon(d)
        rows.append(
            {
                "setting": setting,
                "vs": other,
                "instances": len(d),
                "median_diff": float(np.median(d)) if len(d) else float("nan"),
                "wins": int((d < 0).sum()),
                "ties": int((d == 0).sum()),
                "losses": int((d > 0).sum()),
                "p": p,
            }
        )
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    out["p_holm"] = holm(out["p"].to_numpy())
    out["verdict"] = [
        _verdict(ph, md, alpha) for ph, md in zip(out["p_holm"], out["median_diff"], strict=True)
    ]
    return out
