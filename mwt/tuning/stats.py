"""Paired tests of the held-out validation.

TEMPORARY: the analysis stage is adding ``mwt.analysis.stats.paired_comparison``
(issue 11); once it is on main, :func:`paired_comparison` should call it.
Until then this is a Wilcoxon signed-rank test per comparison
(``scipy.stats.wilcoxon``) with Holm's step-down correction across them.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats


def holm(p: list[float]) -> list[float]:
    """Holm-adjusted p-values (step-down, monotone, capped at 1)."""
    order = np.argsort(p)
    m = len(p)
    adjusted = np.empty(m)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        adjusted[i] = running
    return adjusted.tolist()


def paired_comparison(table: pd.DataFrame, baseline: str, alpha: float = 0.05) -> pd.DataFrame:
    """``baseline`` against every other column of ``table`` (rows: blocks, e.g.
    instances; values: lower is better, e.g. the mean gap over the seeds).

    Returns one row per other column: blocks, the median of
    ``baseline - other`` (negative: the baseline is better), wins / ties /
    losses of the baseline, the two-sided Wilcoxon p-value, its Holm
    adjustment, and the verdict at ``alpha``.
    """
    rows = []
    for other in [c for c in table.columns if c != baseline]:
        pair = table[[baseline, other]].dropna()
        d = (pair[baseline] - pair[other]).to_numpy()
        if len(d) == 0 or np.all(d == 0):
            p = 1.0
        else:
            p = float(stats.wilcoxon(d, zero_method="zsplit").pvalue)
        rows.append(
            {
                "setting": baseline,
                "vs": other,
                "blocks": len(d),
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
    out["p_holm"] = holm(out["p"].tolist())

    def verdict(r: pd.Series) -> str:
        if r["p_holm"] >= alpha:
            return "no significant difference"
        return "better" if r["median_diff"] < 0 else "worse"

    out["verdict"] = out.apply(verdict, axis=1)
    return out
