"""The test over instances of the held-out validation.

Per instance (paired by seed) the validation uses the analysis stage's
:func:`mwt.analysis.stats.paired_comparison`, and the Friedman test over the
settings its :func:`mwt.analysis.stats.friedman_test`. What the analysis
stage has no call for is :func:`across_instances`: one setting (the tuned one)
against each other over the instances, with Holm's correction over those
comparisons. Values are minimised: "better" means smaller.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from mwt.analysis.stats import holm


def _wilcoxon(d: np.ndarray) -> float:
    if len(d) == 0 or np.all(d == 0):
        return 1.0
    return float(stats.wilcoxon(d, zero_method="zsplit").pvalue)


def _verdict(p_holm: float, median_diff: float, alpha: float) -> str:
    if not p_holm < alpha or median_diff == 0:
        return "no significant difference"
    return "better" if median_diff < 0 else "worse"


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
        p = _wilcoxon(d)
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
