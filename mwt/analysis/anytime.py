"""Anytime performance from the traces: time and evaluations to reach targets, ERT.

A run's trace (record ``trace``, contract 2 of the project: one entry per
iteration with the cumulative ``evaluations``, the ``seconds`` since the
solver started and the best-so-far weight ``best``) tells when the run first
came within a gap of the certified optimum. For the targets 5 %, 1 %, 0.1 %
and 0 % :func:`hitting_times` gives, per run, the evaluations and seconds to
reach each; :func:`ert_table` aggregates them into the expected running time
of Hansen et al. (COCO): ``ERT = (sum of the evaluations of the successful
runs to the target + sum of the budgets of the unsuccessful ones) /
successes``, infinite with no success, and the success rate.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from mwt.analysis.summary import OPT_RTOL

#: Target gaps to the optimum, in percent.
TARGETS = (5.0, 1.0, 0.1, 0.0)


def trace_arrays(trace: Any) -> tuple[np.ndarray, np.ndarray | None, np.ndarray] | None:
    """``(evaluations, seconds or None, best)`` of a trace, or None if it has no
    cumulative evaluations (a solver that does not trace)."""
    if not isinstance(trace, dict) or not trace:
        return None
    best = trace.get("best")
    evals = trace.get("evaluations")
    if best is None or evals is None or len(best) == 0 or len(evals) != len(best):
        return None
    secs = trace.get("seconds")
    secs = None if secs is None or len(secs) != len(best) else np.asarray(secs, dtype=float)
    return np.asarray(evals, dtype=float), secs, np.minimum.accumulate(np.asarray(best, float))


def hitting_times(
    runs: pd.DataFrame,
    optima_col: str = "optimum",
    targets: Sequence[float] = TARGETS,
    setting: str = "setting",
) -> pd.DataFrame:
    """Per run and target gap: did the run reach it, and after how many evaluations
    and seconds. ``runs`` needs ``trace``, ``optimum`` (e.g. from
    :func:`mwt.analysis.add_gaps`) and ``setting`` columns; runs without a usable
    trace or optimum are left out.

    Columns: ``instance_id, n, weight, setting, seed, target_pct, hit,
    evaluations, seconds, budget_evaluations, budget_seconds``.
    """
    rows: list[tuple] = []
    cols = ["instance_id", "n", "weight", setting, "seed", optima_col, "trace", "evaluations"]
    have_secs = "solver_seconds" in runs
    sub = runs[[*cols, *(["solver_seconds"] if have_secs else [])]]
    for rec in sub.itertuples(index=False):
        opt = getattr(rec, optima_col)
        arrays = trace_arrays(rec.trace)
        if arrays is None or opt is None or not np.isfinite(opt):
            continue
        evals, secs, best = arrays
        budget_e = float(max(rec.evaluations or 0, evals[-1]))
        budget_s = float(rec.solver_seconds) if have_secs else np.nan
        if secs is not None:
            budget_s = max(budget_s, float(secs[-1])) if np.isfinite(budget_s) else float(secs[-1])
        for t in targets:
            level = opt * (1 + t / 100.0) if t > 0 else opt * (1 + OPT_RTOL)
            reached = best <= level
            if reached.any():
                i = int(np.argmax(reached))
                e, s = float(evals[i]), (float(secs[i]) if secs is not None else np.nan)
                rows.append((*rec[:5], t, True, e, s, budget_e, budget_s))
            else:
                rows.append((*rec[:5], t, False, np.nan, np.nan, budget_e, budget_s))
    names = ["instance_id", "n", "weight", setting, "seed", "target_pct", "hit"]
    names += ["evaluations", "seconds", "budget_evaluations", "budget_seconds"]
    return pd.DataFrame(rows, columns=names)


def _ert(hit: np.ndarray, spent: np.ndarray, budget: np.ndarray) -> float:
    succ = int(hit.sum())
    if succ == 0:
        return np.inf
    return float((np.nansum(spent[hit]) + budget[~hit].sum()) / succ)


def ert_table(hits: pd.DataFrame, setting: str = "setting") -> pd.DataFrame:
    """ERT in evaluations and in seconds, success rate, and the median evaluations
    of the successful runs, per (instance, weight, setting, target)."""
    rows = []
    keys = ["instance_id", "n", "weight", setting, "target_pct"]
    for key, g in hits.groupby(keys, sort=False):
        hit = g["hit"].to_numpy(bool)
        rows.append(
            {
                **dict(zip(keys, key, strict=True)),
                "runs": len(g),
                "successes": int(hit.sum()),
                "success_rate": float(hit.mean()),
                "ert_evaluations": _ert(
                    hit, g["evaluations"].to_numpy(), g["budget_evaluations"].to_numpy()
                ),
                "ert_seconds": _ert(hit, g["seconds"].to_numpy(), g["budget_seconds"].to_numpy()),
                "median_evaluations": float(g.loc[g["hit"], "evaluations"].median())
                if hit.any()
                else np.nan,
            }
        )
    return pd.DataFrame(rows)


def ecdf(hits: pd.DataFrame, grid: np.ndarray, setting: str = "setting") -> pd.DataFrame:
    """IOHanalyzer-style ECDF: per setting, the fraction of (run, target) pairs
    reached within each evaluation budget of ``grid``. Long format:
    ``setting, evaluations, fraction``."""
    rows = []
    for label, g in hits.groupby(setting, sort=False):
        spent = np.sort(g.loc[g["hit"], "evaluations"].to_numpy(float))
        total = len(g)
        frac = np.searchsorted(spent, grid, side="right") / total
        rows.append(pd.DataFrame({setting: label, "evaluations": grid, "fraction": frac}))
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()


def convergence_bands(
    runs: pd.DataFrame, optima_col: str = "optimum"
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """Median and interquartile range over the runs of the gap (percent) of the
    best-so-far weight, per iteration; runs shorter than the longest keep their
    last value. Returns ``(evaluations, q25, median, q75)`` or None."""
    curves, xs = [], None
    for rec in runs[["trace", optima_col]].itertuples(index=False):
        arrays = trace_arrays(rec[0])
        opt = rec[1]
        if arrays is None or opt is None or not np.isfinite(opt):
            continue
        evals, _, best = arrays
        if xs is None or len(evals) > len(xs):
            xs = evals
        curves.append(100.0 * (best - opt) / opt)
    if not curves or xs is None:
        return None
    length = len(xs)
    m = np.empty((len(curves), length))
    for i, c in enumerate(curves):
        m[i, : len(c)] = c
        m[i, len(c) :] = c[-1]
    q25, med, q75 = np.percentile(m, [25, 50, 75], axis=0)
    return xs, q25, med, q75
