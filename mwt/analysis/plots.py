"""Figures of a study, each written as PNG and SVG.

- :func:`boxplot`: final weights per setting, one panel per instance (Dorzán
  et al., Figs. 3-6), the certified optimum and Delaunay as reference lines;
- :func:`convergence`: median best-so-far gap to the optimum over the seeds
  with an interquartile band, one panel per instance, settings overlaid;
- :func:`ecdf_plot`: fraction of (run, target) pairs reached against
  evaluations, log scale, one line per setting (the IOHanalyzer ECDF);
- :func:`sweep_plot`: best, mean and worst final weight against a swept
  parameter with greedy and the optimum as lines (Qin et al., Figs. 11-12);
- :func:`cd_diagram`: the critical-difference diagram of a Friedman test.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from mwt.analysis.anytime import convergence_bands, ecdf  # noqa: E402
from mwt.analysis.labels import natural_sorted  # noqa: E402

DPI = 110
OPT_STYLE = {"ls": "--", "color": "#d62728", "lw": 1.0}
DT_STYLE = {"ls": ":", "color": "#555555", "lw": 1.2}
GT_STYLE = {"ls": "-.", "color": "#2ca02c", "lw": 1.0}


def _grid(k: int, cols: int = 4) -> tuple[int, int]:
    cols = max(1, min(cols, k))
    return (k + cols - 1) // cols, cols


def _colors(labels: Sequence[str]) -> dict[str, tuple]:
    cmap = plt.get_cmap(
        "tab10" if len(labels) <= 10 else "tab20" if len(labels) <= 20 else "viridis"
    )
    n = max(1, len(labels))
    return {s: cmap(i if len(labels) <= 20 else i / max(1, n - 1)) for i, s in enumerate(labels)}


def save(fig: plt.Figure, path: str | Path) -> list[Path]:
    """Write ``fig`` as ``<path>.png`` and ``<path>.svg`` (atomically) and close it."""
    base = Path(path).with_suffix("")
    base.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for ext in (".png", ".svg"):
        final = base.with_suffix(ext)
        tmp = final.with_name(f".{final.name}.tmp{ext}")
        kw = {"dpi": DPI} if ext == ".png" else {"metadata": {"Date": None}}
        fig.savefig(tmp, **kw)
        tmp.replace(final)
        out.append(final)
    plt.close(fig)
    return out


def _finish(
    fig: plt.Figure,
    handles: list,
    *,
    title: str = "",
    legend_title: str | None = None,
    ncol: int = 6,
    xlabels: float = 0.45,
    right: float = 0.2,
) -> None:
    """Lay the panels out (fixed margins in inches: no extra draw as tight_layout
    needs) and put the legend in a strip below them, outside every panel, so
    that it never hides a data point. ``xlabels``: inches under each panel for
    its tick labels and axis label."""
    w, h0 = fig.get_size_inches()
    rows = len({round(ax.get_position().y0, 4) for ax in fig.axes}) or 1
    cols = len({round(ax.get_position().x0, 4) for ax in fig.axes}) or 1
    lrows = -(-len(handles) // max(1, ncol)) if handles else 0
    legend_h = (0.15 + 0.17 * lrows + (0.2 if legend_title else 0.0)) if lrows else 0.0
    two_lines = any("\n" in ax.get_title() for ax in fig.axes)
    top_h = 0.3 + (0.3 if title else 0.0) + (0.15 if two_lines else 0.0)
    h = h0 + legend_h + top_h
    fig.set_size_inches(w, h)
    left_h = 0.85
    bottom = (legend_h + xlabels) / h
    top = 1.0 - top_h / h
    panel_w = (w - left_h - right) / cols
    panel_h = (h - legend_h - xlabels - top_h) / rows
    fig.subplots_adjust(
        left=left_h / w,
        right=1.0 - right / w,
        bottom=bottom,
        top=top,
        wspace=(left_h + 0.1) / max(0.5, panel_w - left_h) if cols > 1 else 0.2,
        hspace=(xlabels + 0.3) / max(0.5, panel_h - xlabels - 0.3) if rows > 1 else 0.2,
    )
    if title:
        fig.suptitle(title, fontsize=10, y=1.0 - 0.08 / h, va="top")
    if handles:
        fig.legend(
            handles=handles,
            loc="lower center",
            bbox_to_anchor=(0.5, 0.02 / h),
            ncol=ncol,
            fontsize=7,
            title=legend_title or None,
            title_fontsize=8,
            frameon=False,
        )


def _thin(x: np.ndarray, *ys: np.ndarray, points: int = 160) -> tuple[np.ndarray, ...]:
    """At most ``points`` samples of a curve, evenly spaced on a log x axis
    (the first and last kept), so that figures of long runs stay light."""
    if len(x) <= points:
        return (x, *ys)
    idx = np.unique(np.geomspace(1, len(x), points).astype(int) - 1)
    return (x[idx], *(y[idx] for y in ys))


def _reference(
    ax: plt.Axes, value: float | None, style: dict, label: str, lo: float, hi: float
) -> str:
    """A horizontal reference line; when ``value`` lies so far out that drawing it
    would squash the boxes, a note for the panel title instead (returned)."""
    if value is None or not math.isfinite(value):
        return ""
    span = max(hi - lo, abs(hi) * 1e-6)
    if lo - 0.5 * span <= value <= hi + 0.5 * span:
        ax.axhline(value, **style)
        return ""
    return f"{label} {value:.0f} {'above' if value > hi else 'below'}"


def boxplot(
    runs: pd.DataFrame,
    path: str | Path,
    *,
    optima: Mapping[str, float] | None = None,
    delaunay: Mapping[str, float] | None = None,
    legend: str = "",
    title: str = "",
) -> list[Path]:
    """Box plots of the final weight per setting, one panel per instance (natural
    order). ``runs`` needs ``instance_id, setting, best_weight``; ``optima`` and
    ``delaunay`` map instance id to reference weights; ``legend`` says what the
    short setting labels mean."""
    ids = natural_sorted(runs["instance_id"].unique())
    rows, cols = _grid(len(ids))
    labels = natural_sorted(runs["setting"].unique())
    width = max(3.6, 0.32 * len(labels) + 1.2)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, 3.4 * rows), squeeze=False)
    for ax, iid in zip(axes.flat, ids, strict=False):
        sub = runs[runs["instance_id"] == iid]
        data = [sub.loc[sub["setting"] == s, "best_weight"].to_numpy(float) for s in labels]
        present = [i for i, d in enumerate(data) if len(d)]
        ax.boxplot(
            [data[i] for i in present],
            positions=[i + 1 for i in present],
            widths=0.6,
            patch_artist=True,
            boxprops={"facecolor": "#9ecae1", "lw": 0.8},
            medianprops={"color": "#08306b", "lw": 1.2},
            flierprops={"markersize": 3},
        )
        ax.set_xticks(range(1, len(labels) + 1), labels)
        lo, hi = float(sub["best_weight"].min()), float(sub["best_weight"].max())
        notes = [
            _reference(ax, (optima or {}).get(iid), OPT_STYLE, "optimum", lo, hi),
            _reference(ax, (delaunay or {}).get(iid), DT_STYLE, "DT", lo, hi),
        ]
        notes = [n for n in notes if n]
        ax.set_title(iid + (f"\n({'; '.join(notes)})" if notes else ""), fontsize=8.5)
        ax.set_ylabel("weight", fontsize=8)
        ax.tick_params(axis="x", labelrotation=90 if len(labels) > 4 else 0, labelsize=7)
        ax.tick_params(axis="y", labelsize=7)
        ax.ticklabel_format(axis="y", style="plain", useOffset=False)
    for ax in list(axes.flat)[len(ids) :]:
        ax.axis("off")
    handles = [Line2D([], [], **OPT_STYLE, label="certified optimum")]
    if delaunay:
        handles.append(Line2D([], [], **DT_STYLE, label="Delaunay (DT)"))
    longest = max((len(s) for s in labels), default=1)
    space = 0.45 + (0.04 * longest if len(labels) > 4 else 0.0)
    _finish(fig, handles, title=title, legend_title=legend or None, ncol=3, xlabels=space)
    return save(fig, path)


def convergence(
    runs: pd.DataFrame,
    path: str | Path,
    *,
    title: str = "",
    legend: str = "",
    optima_col: str = "optimum",
    ylabel: str = "gap to optimum (%)",
) -> list[Path] | None:
    """Median gap (percent, symmetric-log axis so that 0 shows) of the best-so-far
    weight against evaluations (log axis), with the interquartile band over the
    seeds; one panel per instance, one line per setting. ``runs`` needs
    ``instance_id, setting, trace, optimum``. None if no run has a usable trace."""
    ids = natural_sorted(runs["instance_id"].unique())
    labels = natural_sorted(runs["setting"].unique())
    colors = _colors(labels)
    bands = {}
    for (iid, s), sub in runs.groupby(["instance_id", "setting"], sort=False):
        b = convergence_bands(sub, optima_col)
        if b is not None:
            bands[(iid, s)] = (b, len(sub))
    if not bands:
        return None
    ids = [i for i in ids if any(k[0] == i for k in bands)]
    rows, cols = _grid(len(ids))
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.3 * rows), squeeze=False)
    for ax, iid in zip(axes.flat, ids, strict=False):
        for s in labels:
            if (iid, s) not in bands:
                continue
            (x, q25, med, q75), _ = bands[(iid, s)]
            x, q25, med, q75 = _thin(x, q25, med, q75)
            ax.plot(x, med, color=colors[s], lw=1.1, label=s)
            ax.fill_between(x, q25, q75, color=colors[s], alpha=0.18, lw=0)
        ax.set_xscale("log")
        lows = [bands[(iid, s)][0][2].min() for s in labels if (iid, s) in bands]
        if min(lows) > 0:
            ax.set_yscale("log")
        else:  # some median reaches the optimum: a symmetric-log axis shows the 0
            ax.set_yscale("symlog", linthresh=0.01)
            ax.set_ylim(bottom=0)
        ax.set_title(iid, fontsize=9)
        ax.set_xlabel("evaluations", fontsize=8)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3, lw=0.5)
    for ax in list(axes.flat)[len(ids) :]:
        ax.axis("off")
    handles = [Line2D([], [], color=colors[s], lw=1.5, label=s) for s in labels]
    _finish(
        fig,
        handles,
        title=title,
        legend_title=(legend + "; " if legend else "") + "line: median over seeds, band: IQR",
        ncol=min(6, len(handles)),
    )
    return save(fig, path)


def ecdf_plot(
    hits: pd.DataFrame, path: str | Path, *, legend: str = "", title: str = ""
) -> list[Path] | None:
    """ECDF of (run, target) pairs reached against evaluations (log axis), one
    panel per instance size (targets and instances of that size pooled), one
    line per setting. ``hits`` is :func:`mwt.analysis.anytime.hitting_times`."""
    if hits.empty:
        return None
    sizes = sorted(hits["n"].unique())
    labels = natural_sorted(hits["setting"].unique())
    colors = _colors(labels)
    top = float(hits["budget_evaluations"].max())
    low = float(np.nanmin(hits["evaluations"])) if hits["hit"].any() else 1.0
    grid = np.unique(np.geomspace(max(1.0, low), max(top, 2.0), 120))
    rows, cols = _grid(len(sizes))
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.3 * rows), squeeze=False)
    for ax, n in zip(axes.flat, sizes, strict=False):
        sub = hits[hits["n"] == n]
        curves = ecdf(sub, grid)
        for s in labels:
            c = curves[curves["setting"] == s]
            if len(c):
                ax.step(c["evaluations"], c["fraction"], where="post", color=colors[s], lw=1.1)
        k = sub["instance_id"].nunique()
        targets = ", ".join(f"{t:g}" for t in sorted(sub["target_pct"].unique(), reverse=True))
        ax.set_title(f"n = {n} ({k} instance{'s' * (k > 1)}; targets {targets} %)", fontsize=8)
        ax.set_xscale("log")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("evaluations", fontsize=8)
        ax.set_ylabel("fraction of (run, target) pairs", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3, lw=0.5)
    for ax in list(axes.flat)[len(sizes) :]:
        ax.axis("off")
    handles = [Line2D([], [], color=colors[s], lw=1.5, label=s) for s in labels]
    _finish(fig, handles, title=title, legend_title=legend or None, ncol=min(6, len(handles)))
    return save(fig, path)


def sweep_plot(
    table: pd.DataFrame,
    path: str | Path,
    *,
    greedy: Mapping[str, float] | None = None,
    optima: Mapping[str, float] | None = None,
    xlabel: str = "",
    title: str = "",
) -> list[Path]:
    """Best (square), mean (triangle) and worst (rhombus) final weight over the runs
    against a swept parameter, as Qin et al. mark them in Figs. 11-12, with the
    greedy weight and the certified optimum as lines; a panel per instance.
    ``table`` is :func:`mwt.analysis.tables.sweep_table`."""
    ids = natural_sorted(table["instance_id"].unique())
    rows, cols = _grid(len(ids), cols=3)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.3 * rows), squeeze=False)
    for ax, iid in zip(axes.flat, ids, strict=False):
        sub = table[table["instance_id"] == iid].sort_values("value")
        x = sub["value"].astype(float).to_numpy()
        ax.plot(x, sub["worst"], "D-", ms=5, lw=0.8, color="#9467bd", label="worst")
        ax.plot(x, sub["mean"], "^-", ms=5, lw=0.8, color="#ff7f0e", label="mean")
        ax.plot(x, sub["best"], "s-", ms=5, lw=0.8, color="#1f77b4", label="best")
        g = (greedy or {}).get(iid)
        if g is not None and math.isfinite(g):
            ax.axhline(g, **GT_STYLE)
        o = (optima or {}).get(iid)
        if o is not None and math.isfinite(o):
            ax.axhline(o, **OPT_STYLE)
        runs = sorted(set(sub["runs"]))
        ax.set_title(f"{iid} ({'/'.join(map(str, runs))} runs per point)", fontsize=9)
        ax.set_xticks(x, [f"{v:g}" for v in x])
        ax.set_xlabel(xlabel, fontsize=8)
        ax.set_ylabel("final weight", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3, lw=0.5)
    for ax in list(axes.flat)[len(ids) :]:
        ax.axis("off")
    handles = [
        Line2D([], [], marker="s", color="#1f77b4", lw=0.8, label="best"),
        Line2D([], [], marker="^", color="#ff7f0e", lw=0.8, label="mean"),
        Line2D([], [], marker="D", color="#9467bd", lw=0.8, label="worst"),
        Line2D([], [], **GT_STYLE, label="greedy (GT)"),
        Line2D([], [], **OPT_STYLE, label="certified optimum"),
    ]
    _finish(fig, handles, title=title, ncol=5)
    return save(fig, path)


def cd_diagram(result: object, path: str | Path, *, title: str = "") -> list[Path]:
    """Critical-difference diagram (scikit-posthocs) of a
    :class:`mwt.analysis.stats.FriedmanResult`: mean ranks, and bars joining
    settings not significantly different at its alpha."""
    import scikit_posthocs as sp

    ranks = result.ranks  # type: ignore[attr-defined]
    fig, ax = plt.subplots(figsize=(7.5, 0.9 + 0.28 * len(ranks)))
    sp.critical_difference_diagram(
        ranks,
        result.p_matrix,
        ax=ax,
        alpha=result.alpha,  # type: ignore[attr-defined]
        label_props={"fontsize": 7},
        text_h_margin=0.02,
    )
    ax.set_title(title or "mean rank (1 = best); bars: not significantly different", fontsize=9)
    fig.tight_layout()
    return save(fig, path)
