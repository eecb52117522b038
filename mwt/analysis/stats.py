"""Statistical tests neither paper ran: is a difference between settings real?

- Across instances (:func:`friedman_test`): the Friedman test over the
  settings, blocks = instances, then a post-hoc test (Nemenyi by default,
  Conover-Holm or Wilcoxon-Holm on request) from scikit-posthocs, with the
  mean ranks and groups of settings not significantly different (the bars of
  a critical-difference diagram, Demšar 2006).
- Per instance (:func:`paired_comparison`): each setting against a baseline
  on the same seeds (Wilcoxon signed-rank; Mann-Whitney U where the seeds do
  not pair), the Vargha-Delaney A12 effect size, and Holm's correction over
  the whole family of tests.

All values are minimised (weights): "better" means smaller.
"""

from __future__ import annotations

import math
import string
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from mwt.analysis.labels import add_setting, is_reference, natural_key


def a12(x: Sequence[float], y: Sequence[float]) -> float:
    """Vargha-Delaney A: the probability that a run of ``x`` is smaller (better) than a
    run of ``y``, ties counting half. 0.5 = no effect; 1 = ``x`` always better."""
    xa = np.asarray(x, dtype=float)[:, None]
    ya = np.asarray(y, dtype=float)[None, :]
    if xa.size == 0 or ya.size == 0:
        return math.nan
    return float(((xa < ya).sum() + 0.5 * (xa == ya).sum()) / (xa.size * ya.size))


def a12_magnitude(a: float) -> str:
    """Vargha & Delaney's (2000) thresholds on max(A, 1 - A): negligible < 0.56 <=
    small < 0.64 <= medium < 0.71 <= large."""
    if math.isnan(a):
        return ""
    d = max(a, 1.0 - a)
    if d < 0.56:
        return "negligible"
    if d < 0.64:
        return "small"
    if d < 0.71:
        return "medium"
    return "large"


def holm(p_values: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjusted p-values (statsmodels); NaN entries stay NaN and
    are not counted in the family."""
    from statsmodels.stats.multitest import multipletests

    p = np.asarray(p_values, dtype=float)
    out = np.full(p.shape, np.nan)
    ok = ~np.isnan(p)
    if ok.any():
        out[ok] = multipletests(p[ok], method="holm")[1]
    return out


def _ok_metaheuristic_runs(df: pd.DataFrame, setting: str) -> pd.DataFrame:
    ok = df[df["status"] == "ok"] if "status" in df else df
    ok = ok[~ok["solver"].map(lambda s: is_reference(str(s)))]
    if setting not in ok.columns:
        ok = add_setting(ok)
    return ok


def _select(df: pd.DataFrame, baseline: Mapping[str, Any]) -> pd.Series:
    mask = pd.Series(True, index=df.index)
    for col, value in baseline.items():
        name = col if col in df.columns else f"param.{col}"
        if name not in df.columns:
            raise ValueError(f"baseline: no column {col!r} (columns: {', '.join(df.columns)})")
        mask &= df[name] == value
    return mask


def _paired_test(x: pd.Series, y: pd.Series) -> tuple[str, float, float, int]:
    """(test, statistic, p, n) for runs ``x`` and ``y`` indexed by seed."""
    common = x.index.intersection(y.index)
    if len(common) >= 1 and len(common) == min(len(x), len(y)):
        d = x.loc[common].to_numpy(float) - y.loc[common].to_numpy(float)
        if np.all(d == 0):
            return "wilcoxon", 0.0, 1.0, len(common)
        res = stats.wilcoxon(d)
        return "wilcoxon", float(res.statistic), float(res.pvalue), len(common)
    if len(x) == 0 or len(y) == 0:
        return "", math.nan, math.nan, 0
    if np.all(x.to_numpy() == y.to_numpy()[0]) and np.all(y.to_numpy() == y.to_numpy()[0]):
        return "mannwhitneyu", math.nan, 1.0, min(len(x), len(y))
    res = stats.mannwhitneyu(x.to_numpy(float), y.to_numpy(float), alternative="two-sided")
    return "mannwhitneyu", float(res.statistic), float(res.pvalue), min(len(x), len(y))


def paired_comparison(
    df: pd.DataFrame,
    *,
    baseline: str | Mapping[str, Any] = "best",
    value: str = "best_weight",
    by: Sequence[str] = ("instance_id", "weight"),
    setting: str = "setting",
    alpha: float = 0.05,
) -> pd.DataFrame:
    """Each setting against a baseline, per instance, on the same seeds.

    Args:
        df: runs, as from ``mwt.load_runs`` (failed runs and reference solvers
            such as greedy are left out). Settings are told apart by the column
            ``setting``; without one, :func:`mwt.analysis.labels.add_setting`
            makes it from the solver and the parameters that vary.
        baseline: ``"best"`` (per instance, the setting with the smallest mean
            ``value``), a setting label (``"5-0.25-1"``), or a mapping of column
            (or parameter) names to values selecting the baseline runs, e.g.
            ``{"beta": 5.0, "rho": 0.25, "elitist": True}``. Tuned-vs-paper
            validation: put both configurations in ``df`` and pass the paper's.
        value: the column compared (minimised).
        by: the columns of one comparison group (an instance under one weight).
        alpha: significance level applied to the Holm-adjusted p-values.

    Returns:
        One row per (group, setting other than the baseline): ``baseline``,
        ``runs`` and ``baseline_runs``, ``pairs`` (seeds in both; the test is
        Wilcoxon signed-rank when every run pairs, else Mann-Whitney U),
        ``test``, ``statistic``, ``p``, ``p_holm`` (Holm over all rows),
        ``median_diff`` (setting - baseline over paired seeds, or of the
        medians), ``a12`` (probability that the setting's run is smaller),
        ``cliffs_delta`` (= 2 A12 - 1), ``magnitude`` and ``verdict``
        (``better``, ``worse`` or ``no significant difference``).
    """
    ok = _ok_metaheuristic_runs(df, setting)
    if ok.empty:
        raise ValueError("paired_comparison: no finished metaheuristic runs in the data")
    by = list(by)
    rows: list[dict[str, Any]] = []
    for key, group in ok.groupby(by, sort=False, dropna=False):
        key = key if isinstance(key, tuple) else (key,)
        if isinstance(baseline, str) and baseline == "best":
            means = group.groupby(setting)[value].mean()
            base_label = min(means.index, key=lambda s: (means[s], natural_key(s)))
            base_mask = group[setting] == base_label
        elif isinstance(baseline, str):
            base_mask = group[setting] == baseline
            base_label = baseline
        else:
            base_mask = _select(group, baseline)
            labels = group.loc[base_mask, setting].unique()
            if len(labels) > 1:
                raise ValueError(f"baseline {dict(baseline)} selects several settings: {labels}")
            base_label = labels[0] if len(labels) else None
        if not base_mask.any():
            continue
        base = group[base_mask]
        y = base.groupby("seed")[value].first() if "seed" in base else base[value]
        for label, sub in group[~base_mask].groupby(setting, sort=False):
            x = sub.groupby("seed")[value].first() if "seed" in sub else sub[value]
            test, stat, p, pairs = _paired_test(x, y)
            common = x.index.intersection(y.index)
            if test == "wilcoxon":
                diff = float(np.median(x.loc[common].to_numpy() - y.loc[common].to_numpy()))
            else:
                diff = float(x.median() - y.median())
            a = a12(x.to_numpy(), y.to_numpy())
            rows.append(
                {
                    **dict(zip(by, key, strict=True)),
                    "setting": label,
                    "baseline": base_label,
                    "runs": len(x),
                    "baseline_runs": len(y),
                    "pairs": pairs if test == "wilcoxon" else 0,
                    "test": test,
                    "statistic": stat,
                    "p": p,
                    "median_diff": diff,
                    "a12": a,
                    "cliffs_delta": 2 * a - 1,
                    "magnitude": a12_magnitude(a),
                }
            )
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    out["p_holm"] = holm(out["p"].to_numpy())
    out["verdict"] = [
        "no significant difference"
        if not (ph < alpha)
        else ("better" if a > 0.5 else "worse" if a < 0.5 else "no significant difference")
        for ph, a in zip(out["p_holm"], out["a12"], strict=True)
    ]
    cols = [*by, "setting", "baseline", "runs", "baseline_runs", "pairs", "test", "statistic"]
    cols += ["p", "p_holm", "median_diff", "a12", "cliffs_delta", "magnitude", "verdict"]
    return out[cols]


@dataclass
class FriedmanResult:
    """Friedman test over settings (blocks = instances) and its post-hoc test."""

    statistic: float
    p: float
    test: str  # "friedman", or "wilcoxon" with two settings
    posthoc: str
    blocks: int
    settings: list[str]
    ranks: pd.Series  # mean rank per setting (1 = best), ascending
    p_matrix: pd.DataFrame  # pairwise post-hoc p-values (adjusted as the method does)
    groups: pd.DataFrame  # setting, mean_rank, group letters
    dropped: list[str] = field(default_factory=list)  # settings missing some instance
    alpha: float = 0.05

    def text(self) -> str:
        head = (
            f"Friedman test over {len(self.settings)} settings on {self.blocks} instances: "
            f"chi2 = {self.statistic:.2f}, p = {self.p:.3g}"
            if self.test == "friedman"
            else f"Wilcoxon signed-rank test of 2 settings on {self.blocks} instances: "
            f"W = {self.statistic:.1f}, p = {self.p:.3g}"
        )
        verdict = (
            "the settings differ" if self.p < self.alpha else "no significant difference"
        ) + f" at alpha = {self.alpha}"
        return f"{head}; {verdict}."


def _groups(ranks: pd.Series, p: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """Groups of settings, contiguous in rank order, no pair of which differs
    significantly; letters as in a compact letter display."""
    order = list(ranks.index)
    spans: list[tuple[int, int]] = []
    for i in range(len(order)):
        j = i
        while j + 1 < len(order) and all(
            p.loc[order[k], order[j + 1]] >= alpha for k in range(i, j + 1)
        ):
            j += 1
        if not spans or j > spans[-1][1]:
            spans.append((i, j))
    letters = {s: "" for s in order}
    for n, (i, j) in enumerate(spans):
        letter = string.ascii_lowercase[n % 26] * (1 + n // 26)
        for k in range(i, j + 1):
            letters[order[k]] += letter
    return pd.DataFrame(
        {"setting": order, "mean_rank": ranks.to_numpy(), "group": [letters[s] for s in order]}
    )


def friedman_test(
    table: pd.DataFrame,
    *,
    value: str = "average",
    blocks: Sequence[str] = ("instance_id", "weight"),
    setting: str = "setting",
    posthoc: str = "nemenyi",
    alpha: float = 0.05,
) -> FriedmanResult:
    """Friedman test of the settings across instances, then a post-hoc test.

    Args:
        table: one row per block and setting, e.g. :func:`mwt.analysis.summarize`
            (its ``average`` per instance) or a DataFrame with ``setting`` and
            ``value`` columns; reference solvers are left out.
        value: the per-block performance ranked (smaller is better).
        posthoc: ``"nemenyi"`` (scikit-posthocs ``posthoc_nemenyi_friedman``),
            ``"conover"`` (``posthoc_conover_friedman`` with Holm) or
            ``"wilcoxon"`` (pairwise signed-rank tests over the blocks, Holm).

    Settings missing from some block are dropped (listed in ``dropped``).
    Raises ValueError with fewer than 2 settings or 2 blocks.
    """
    import scikit_posthocs as sp

    t = table[~table["solver"].map(lambda s: is_reference(str(s)))] if "solver" in table else table
    if setting not in t.columns:
        t = add_setting(t)
    matrix = t.pivot_table(index=list(blocks), columns=setting, values=value, aggfunc="mean")
    complete = matrix.dropna(axis=1)
    dropped = sorted(set(matrix.columns) - set(complete.columns), key=natural_key)
    matrix = complete
    if matrix.shape[1] < 2 or matrix.shape[0] < 2:
        raise ValueError(
            f"friedman_test: need at least 2 settings on at least 2 instances "
            f"(have {matrix.shape[1]} settings on {matrix.shape[0]} instances)"
        )
    ranks = matrix.rank(axis=1, method="average").mean().sort_values(kind="stable")
    cols = list(ranks.index)
    matrix = matrix[cols]
    if matrix.shape[1] == 2:
        d = matrix.iloc[:, 0] - matrix.iloc[:, 1]
        res = (0.0, 1.0) if np.all(d == 0) else tuple(stats.wilcoxon(d))
        stat, pval, test = float(res[0]), float(res[1]), "wilcoxon"
        pm = pd.DataFrame([[1.0, pval], [pval, 1.0]], index=cols, columns=cols)
        posthoc = "none"
    else:
        if np.all(matrix.to_numpy() == matrix.to_numpy()[:, :1]):
            stat, pval = 0.0, 1.0  # every setting equal on every instance
        else:
            res = stats.friedmanchisquare(*[matrix[c].to_numpy() for c in cols])
            stat, pval = float(res.statistic), float(res.pvalue)
        test = "friedman"
        if posthoc == "nemenyi":
            pm = sp.posthoc_nemenyi_friedman(matrix.to_numpy())
        elif posthoc == "conover":
            pm = sp.posthoc_conover_friedman(matrix.to_numpy(), p_adjust="holm")
        elif posthoc == "wilcoxon":
            pm = _pairwise_wilcoxon_holm(matrix)
        else:
            raise ValueError(f"posthoc={posthoc!r}: choose nemenyi, conover or wilcoxon")
        pm = pd.DataFrame(np.asarray(pm, dtype=float), index=cols, columns=cols).fillna(1.0)
    return FriedmanResult(
        statistic=stat,
        p=pval,
        test=test,
        posthoc=posthoc,
        blocks=matrix.shape[0],
        settings=cols,
        ranks=ranks,
        p_matrix=pm,
        groups=_groups(ranks, pm, alpha),
        dropped=dropped,
        alpha=alpha,
    )


def _pairwise_wilcoxon_holm(matrix: pd.DataFrame) -> np.ndarray:
    k = matrix.shape[1]
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
    raw = []
    for i, j in pairs:
        d = matrix.iloc[:, i].to_numpy() - matrix.iloc[:, j].to_numpy()
        raw.append(1.0 if np.all(d == 0) else float(stats.wilcoxon(d).pvalue))
    adj = holm(raw)
    out = np.ones((k, k))
    for (i, j), p in zip(pairs, adj, strict=True):
        out[i, j] = out[j, i] = p
    return out
