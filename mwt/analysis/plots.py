"""Figures: weight distributions per setting (boxplots, as in Dorzán et al.)
and convergence curves averaged over seeds (Qin et al., Figures 11-12)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402

from mwt.analysis.summary import setting_columns, setting_label  # noqa: E402


def boxplot(
    df: pd.DataFrame,
    path: str | Path,
    *,
    optima: dict[str, float] | None = None,
    max_instances: int = 16,
) -> Path:
    """Box plots of the final weight per setting, one panel per instance.

    ``optima`` maps instance id to its certified optimum, drawn as a dashed line.
    """
    ok = df[df["status"] == "ok"].copy()
    params = setting_columns(ok)
    several = ok["solver"].nunique() > 1
    ok["setting"] = [
        (f"{r['solver']} " if several else "") + setting_label(r, params) for _, r in ok.iterrows()
    ]
    ids = list(dict.fromkeys(ok["instance_id"]))[:max_instances]
    cols = min(4, len(ids))
    rows = (len(ids) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.6 * rows), squeeze=False)
    for ax, iid in zip(axes.flat, ids, strict=False):
        sub = ok[ok["instance_id"] == iid]
        order = sorted(sub["setting"].unique())
        sns.boxplot(data=sub, x="setting", y="best_weight", order=order, ax=ax, color="#9ecae1")
        if optima and iid in optima:
            ax.axhline(optima[iid], ls="--", color="#d62728", lw=1, label="optimum")
            ax.legend(fontsize=7, loc="upper right")
        ax.set_title(iid, fontsize=9)
        ax.set_xlabel("")
        ax.set_ylabel("weight", fontsize=8)
        ax.tick_params(axis="x", labelrotation=90, labelsize=6)
        ax.tick_params(axis="y", labelsize=7)
    for ax in list(axes.flat)[len(ids) :]:
        ax.axis("off")
    fig.tight_layout()
    return _save(fig, path)


def convergence(
    df: pd.DataFrame,
    path: str | Path,
    *,
    optima: dict[str, float] | None = None,
    max_panels: int = 8,
) -> Path:
    """Mean over seeds of every per-iteration trace series, per instance and setting.

    For the GA these are the population's best, mean and worst weight per
    generation (Qin et al., Fig. 11-12); for the ACO the best-so-far and the
    iteration-best weight per cycle.
    """
    ok = df[(df["status"] == "ok") & df["trace"].map(lambda t: isinstance(t, dict) and bool(t))]
    if ok.empty:
        raise ValueError("no run in the study carries a trace to plot")
    params = setting_columns(ok)
    keys = [
        k
        for k in ("best", "iteration_best", "population_mean", "population_worst")
        if k in ok["trace"].iloc[0]
    ]
    groups = list(ok.groupby(["instance_id", *params], sort=True, dropna=False))[:max_panels]
    cols = min(4, len(groups))
    rows = (len(groups) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False)
    for ax, (_, sub) in zip(axes.flat, groups, strict=False):
        for k in keys:
            series = [np.asarray(t[k], dtype=float) for t in sub["trace"]]
            length = min(len(s) for s in series)
            if length == 0:
                continue
            mean = np.mean([s[:length] for s in series], axis=0)
            ax.plot(np.arange(1, length + 1), mean, label=k.replace("_", " "), lw=1.2)
        first = sub.iloc[0]
        if optima and first["instance_id"] in optima:
            ax.axhline(
                optima[first["instance_id"]], ls="--", color="#d62728", lw=1, label="optimum"
            )
        ax.set_title(f"{first['instance_id']}  {setting_label(first, params)}", fontsize=8)
        ax.set_xlabel("iteration", fontsize=8)
        ax.set_ylabel(f"weight (mean of {len(sub)} runs)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(groups) :]:
        ax.axis("off")
    fig.tight_layout()
    return _save(fig, path)


def _save(fig: plt.Figure, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{path.suffix}")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(path)
    return path
