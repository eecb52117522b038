"""Render a study into ``reports/<name>/``: the papers' tables and figures, the
statistics, anytime performance, and what the study still misses.

``index.md`` and a self-contained ``index.html`` hold everything;
``tables/`` has each table as CSV, Markdown and LaTeX (booktabs);
``figures/`` has each figure as PNG and SVG. See docs/analysis.md.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from mwt.analysis import plots
from mwt.analysis.anytime import TARGETS, ert_table, hitting_times
from mwt.analysis.labels import (
    add_setting,
    is_reference,
    natural_key,
    natural_sorted,
    setting_columns,
    setting_legend,
    sort_natural,
)
from mwt.analysis.render import Document, Table
from mwt.analysis.stats import friedman_test, paired_comparison
from mwt.analysis.study import StudyPlan, certified_optima, provenance, study_plan
from mwt.analysis.summary import (
    OPT_RTOL,
    add_gaps,
    best_settings,
    metaheuristic_rows,
    share_table,
    summarize,
)
from mwt.analysis.tables import (
    baseline_weights,
    ga_examples_table,
    reference_table,
    sweep_table,
    sweeps,
)

ROMAN = ["I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X", "XI", "XII"]

#: Columns a ``--where`` expression can name (besides the parameters, by short name).
WHERE_COLUMNS = ("instance_id", "n", "solver", "part", "seed", "weight")


class ReportError(ValueError):
    """A study that cannot be reported (no runs, a bad filter)."""


def apply_where(df: pd.DataFrame, expr: str) -> pd.DataFrame:
    """The rows of ``df`` (runs or planned runs) for which ``expr`` holds, e.g.
    ``"elitist_weight == 1"`` or ``"beta == 5 and n <= 80"``. Parameters go by
    their names without ``param.``; also ``instance_id, n, solver, part, seed,
    weight``. Rows of a solver that lacks a named parameter do not match."""
    view = pd.DataFrame(index=df.index)
    for c in df.columns:
        if c.startswith("param."):
            view[c.removeprefix("param.")] = df[c]
    for c in WHERE_COLUMNS:
        if c in df.columns:
            view[c] = df[c]
    try:
        mask = view.eval(expr)
    except Exception as e:
        names = ", ".join(view.columns)
        raise ReportError(f"--where {expr!r}: {e} (columns: {names})") from None
    if not isinstance(mask, pd.Series) or mask.dtype != bool:
        raise ReportError(f"--where {expr!r}: not a condition (e.g. 'elitist_weight == 1')")
    return df[mask.fillna(False)]


def where_slug(expr: str) -> str:
    """A folder name for a filtered report: ``elitist_weight == 1`` -> ``elitist_weight=1``."""
    s = re.sub(r"\s+", "", expr).replace("==", "=")
    return re.sub(r"[^A-Za-z0-9_.=,<>+-]", "_", s)[:80]


def _subfolder(where: str | None, label: str | None) -> str:
    if label is None:
        return where_slug(where) if where else ""
    if not where:
        raise ReportError(f"--label {label!r} names a filtered report: give --where as well")
    if not re.fullmatch(r"[A-Za-z0-9_.=,+-]+", label):
        raise ReportError(
            f"--label {label!r}: use letters, digits and _ . = , + - only (it is a folder name)"
        )
    return label


def write_report(
    name: str,
    *,
    base: str | Path = "experiments",
    out: str | Path = "reports",
    optima: Any = True,
    where: str | None = None,
    save_optima: bool = False,
    top: int = 4,
    label: str | None = None,
) -> Path:
    """Analyse study ``name`` and write its report; returns the report folder.

    Args:
        name: the study (``<base>/<name>/``).
        optima: True (certified optima from the caches, solving missing ones
            exactly into the study's ``optima.csv``), False (no gaps), or a
            mapping ``(sha256, weight) -> optimum``.
        where: a filter on the runs (:func:`apply_where`); the report then goes
            to ``<out>/<name>/<where_slug(where)>/``.
        save_optima: store newly solved optima of committed instances in the
            shared cache (``instances/optima.csv``) instead of the study's.
        top: how many best settings per instance (Dorzán et al.: 4, ties kept).
        label: the folder name of a filtered report instead of the slug of
            ``where`` (``<out>/<name>/<label>/``), e.g. ``e=25``.

    Raises:
        StoreError: no such study. ReportError: the study has no finished run,
        or ``where`` is not a valid condition or selects nothing.
    """
    from mwt.store import load_runs

    df = load_runs(name, base=base)
    if df.empty:
        raise ReportError(
            f"study {name!r} under {base} has no run records yet "
            f"(run it: mwt run +experiment={name})"
        )
    plan = study_plan(name, base)
    if where:
        df = apply_where(df, where)
        if df.empty:
            raise ReportError(f"--where {where!r} selects none of the study's runs")
        if not plan.empty:
            plan.runs = apply_where(plan.runs, where)
    ok = df[df["status"] == "ok"]
    if ok.empty:
        raise ReportError(f"study {name!r}: all {len(df)} runs failed; nothing to report")
    if optima is True:
        opt = certified_optima(
            ok,
            instances=plan.instances,
            study_cache=Path(base) / name / "optima.csv",
            shared=save_optima,
        )
    elif optima is False or optima is None:
        opt = {}
    else:
        opt = dict(optima)
    folder = Path(out) / name / _subfolder(where, label)
    _clean(folder)
    doc = _document(name, df, ok, plan, opt, folder, where=where, top=top)
    doc.write(folder)
    readme = folder / "README.md"
    readme.write_text(
        f"# Report: {name}\n\nThe report is [index.md](index.md) (also as one page, "
        "[index.html](index.html)); tables in `tables/` (CSV, Markdown, LaTeX), "
        "figures in `figures/` (PNG, SVG).\n"
    )
    return folder


def _clean(folder: Path) -> None:
    """Remove the tables and figures of an earlier report (only files this module
    writes), so a figure that is no longer produced does not linger."""
    for sub, exts in (("tables", {".csv", ".md", ".tex"}), ("figures", {".png", ".svg"})):
        d = folder / sub
        if d.is_dir():
            for p in d.iterdir():
                if p.suffix in exts:
                    p.unlink()
    for legacy in (
        "summary.csv",
        "summary.md",
        "best_settings.md",
        "boxplot.png",
        "convergence.png",
    ):
        (folder / legacy).unlink(missing_ok=True)
    shutil.rmtree(folder / "tmp", ignore_errors=True)


# --- the document ---------------------------------------------------------------------


def _document(
    name: str,
    df: pd.DataFrame,
    ok: pd.DataFrame,
    plan: StudyPlan,
    opt: dict[tuple[str, str], float],
    folder: Path,
    *,
    where: str | None,
    top: int,
) -> Document:
    figs = folder / "figures"
    params = setting_columns(ok)
    ok = add_gaps(add_setting(ok, params), opt)
    legend = setting_legend(ok[~ok["solver"].map(lambda s: is_reference(str(s)))], params)
    table = summarize(ok, optima=opt, planned=None if plan.empty else plan.runs)
    meta = metaheuristic_rows(table)
    base = baseline_weights(ok, plan.instances)
    doc = Document(f"Report: {name}" + (f" (where {where})" if where else ""))
    _overview(doc, name, df, ok, opt, legend, where)
    _completeness(doc, df, ok, table, plan)
    solvers = [s for s in dict.fromkeys(ok["solver"]) if not is_reference(str(s))]
    if len(meta) and meta.groupby(["instance_id", "weight"]).size().max() > 1:
        _best_tables(doc, meta, params, legend, top, "aco" in solvers)
    if solvers:
        ref = reference_table(ok, opt, instances=plan.instances, baselines=base)
        doc.heading("Baselines, best runs and the certified optimum")
        caption = (
            "Dorzán et al., Table VI, with the greedy triangulation and the optimum: per "
            "instance, Delaunay (DT), greedy, the best weight of each metaheuristic over all "
            "its runs, the certified optimum, each one's gap to it (percent), and how much "
            "below DT the best run is. Delaunay and greedy: " + _sources(base) + "."
        )
        cols = {"instance_id": "instance", "n": "n", "weight": "weight", "delaunay": "DT"}
        cols |= {"greedy": "greedy"}
        for s in solvers:
            cols |= {s: f"{s} best", f"{s}_runs": f"{s} runs"}
        cols |= {"optimum": "optimum", "gap_delaunay_pct": "DT gap %"}
        cols |= {"gap_greedy_pct": "greedy gap %"}
        for s in solvers:
            cols |= {f"gap_{s}_pct": f"{s} gap %", f"{s}_below_delaunay_pct": f"{s} below DT %"}
        doc.table(
            Table("table6_references", "Table VI: references and best runs", ref, caption, cols)
        )
    if "ga" in solvers:
        _ga_tables(doc, ok, opt, plan, base, figs)
    reference = _reference_weights(ok, opt)
    ok = ok.assign(reference=reference)
    meta_runs = ok[~ok["solver"].map(lambda s: is_reference(str(s)))]
    hits = hitting_times(meta_runs, optima_col="reference") if len(meta_runs) else pd.DataFrame()
    _ties(doc, meta, hits, opt)
    _statistics(doc, meta, meta_runs, figs)
    _anytime(doc, meta_runs, hits, legend, figs, has_optima=bool(opt))
    _boxplots(doc, meta_runs, base, opt, legend, figs)
    doc.heading("All settings")
    doc.text(
        "Per instance and setting: finished runs (and planned; `*` marks a cell with fewer "
        "runs than planned), average, median, best, worst and standard deviation of the final "
        "weight, mean solver seconds, the certified optimum and the gaps of the best and the "
        "average run (percent), and `hits`, the runs that reached the optimum."
    )
    cols = {"instance_id": "instance", "n": "n", "weight": "weight", "solver": "solver"}
    cols |= {"setting": "setting", "runs": "runs", "planned": "planned"}
    cols |= {k: k for k in ("average", "median", "best", "worst", "std", "seconds")}
    cols |= {"optimum": "optimum", "gap_best_pct": "gap best %", "gap_avg_pct": "gap avg %"}
    cols |= {"hits": "hits"}
    doc.table(Table("summary", "All settings", table, legend, cols, marks=_short))
    return doc


def _short(t: pd.DataFrame) -> pd.Series:
    return t["short"] if "short" in t else pd.Series(False, index=t.index)


def _sources(base: pd.DataFrame) -> str:
    src = set(base["delaunay_source"]) | set(base["greedy_source"])
    words = {"study": "from the study's runs", "computed": "computed by the report (mwt.solve)"}
    return " and ".join(words.get(s, s) for s in sorted(src))


def _reference_weights(ok: pd.DataFrame, opt: dict) -> pd.Series:
    """The optimum where it is known, else the best weight any run of the study found."""
    best_known = ok.groupby(["instance_sha256", "weight"])["best_weight"].transform("min")
    ref = ok["optimum"].astype(float)
    return ref.where(ref.notna(), best_known)


def _overview(
    doc: Document,
    name: str,
    df: pd.DataFrame,
    ok: pd.DataFrame,
    opt: dict,
    legend: str,
    where: str | None,
) -> None:
    failed = int((df["status"] != "ok").sum())
    inst = natural_sorted(ok["instance_id"].unique())
    doc.text(
        f"{len(df)} runs ({len(ok)} finished, {failed} failed) of study `{name}` on "
        f"{len(inst)} instances ({', '.join(inst[:20])}{', ...' if len(inst) > 20 else ''}); "
        f"solvers {', '.join(sorted(ok['solver'].unique()))}; weight "
        f"{', '.join(sorted(ok['weight'].unique()))}."
        + (f" Runs filtered by `{where}`." if where else "")
    )
    known = ok[["instance_sha256", "weight"]].drop_duplicates()
    have = sum((s, w) in opt for s, w in known.itertuples(index=False))
    doc.text(
        f"Gaps are to the certified optimum (`mwt.solve(..., 'exact')`, cached in "
        f"`instances/optima.csv` or the study's `optima.csv`), in percent: known for {have} of "
        f"{len(known)} instances." + (f" Setting labels: {legend}." if legend else "")
    )
    prov = provenance(df)
    cols = {c: c for c in prov.columns}
    doc.table(Table("provenance", "Provenance", prov, "Which code the runs come from.", cols))


def _completeness(
    doc: Document, df: pd.DataFrame, ok: pd.DataFrame, table: pd.DataFrame, plan: StudyPlan
) -> None:
    doc.heading("Completeness")
    if plan.empty:
        doc.text(
            "No study config could be re-planned"
            + (f" ({'; '.join(plan.problems[:2])})" if plan.problems else "")
            + ", so the planned run counts are unknown; counts are of stored runs."
        )
        return
    planned = set(plan.runs["key"])
    done = set(ok["key"])
    failed = set(df.loc[df["status"] != "ok", "key"])
    missing = planned - done
    extra = done - planned
    lines = [
        f"The study's configs plan {len(planned)} runs: {len(planned & done)} finished, "
        f"{len(planned & failed)} failed, {len(missing - failed)} not run yet."
    ]
    if extra:
        lines.append(
            f"{len(extra)} stored runs are not in the current plan (an earlier config or "
            "code version); they are reported too."
        )
    doc.text(" ".join(lines))
    if missing:
        miss = plan.runs[plan.runs["key"].isin(missing)]
        params = [c for c in setting_columns(plan.runs) if c in miss.columns]
        miss = add_setting(miss, params)
        cells = (
            miss.groupby(["instance_id", "n", "solver", "setting"], sort=False)
            .size()
            .rename("missing_runs")
            .reset_index()
        )
        cells = sort_natural(cells, ["instance_id", "solver", "setting"])
        no_runs = natural_sorted(set(plan.runs["instance_id"]) - set(ok["instance_id"]))
        if no_runs:
            doc.text(f"Instances with no finished run: {', '.join(no_runs)}.")
        doc.table(
            Table(
                "missing",
                "Missing runs",
                cells,
                "Per instance and setting, the planned runs that are not stored as finished.",
                {c: c for c in cells.columns},
            )
        )
    if "short" in table and table["short"].any():
        doc.text(
            f"{int(table['short'].sum())} of {len(table)} cells rest on fewer runs than "
            "planned; tables mark them with `*`."
        )


def _best_tables(
    doc: Document, meta: pd.DataFrame, params: list[str], legend: str, top: int, aco: bool
) -> None:
    doc.heading("Best settings per instance")
    by_best = best_settings(meta, top, by="best")
    by_avg = best_settings(meta, top, by="average")
    rule = (
        f"The {top} settings with the smallest Best (the best final weight over the seeds) "
        f"per instance, and every setting tied with the {top}th, as Dorzán et al. list them "
        "in Tables I-IV (their Table I shows five settings of LD40-1, all at Best 5493047)."
    )
    doc.text(rule + (f" {legend}." if legend else ""))
    cols = {"instance_id": "instance", "setting": "setting", "average": "Average"}
    cols |= {"median": "Median", "best": "Best", "std": "Std. Dev.", "runs": "runs"}
    cols |= {"planned": "planned", "gap_best_pct": "gap best %", "gap_avg_pct": "gap avg %"}
    sizes = sorted(by_best["n"].unique())
    for i, n in enumerate(sizes):
        sub = by_best[by_best["n"] == n]
        k = sub["instance_id"].nunique()
        label = f"Table {ROMAN[i]}" if aco and i < len(ROMAN) else f"Best settings {i + 1}"
        doc.table(
            Table(
                f"table{i + 1}_best_n{n}",
                f"{label}: the best settings on {k} instance{'s' * (k > 1)} of {n} points",
                sub.drop(columns=["instance_sha256"]),
                "Rows in order of Best, then Average.",
                cols,
                marks=_short,
            )
        )
    swept = [c for c in params if meta[c].notna().any()]
    if not swept:
        return
    doc.heading("Share of each parameter value among the best settings", 3)
    for rule_name, best in (("Best", by_best), ("Average", by_avg)):
        shares = share_table(best, swept)
        line = "; ".join(
            f"{p}: "
            + ", ".join(f"{_v(r.value)} ({r.share_pct:.1f} %)" for r in g.itertuples() if r.count)
            for p, g in shares.groupby("parameter", sort=False)
        )
        what = (
            "the paper's rule: Dorzán et al., Table V (β = 5 in 66.7 %, elit = 1 in 97.1 % of "
            "the rows of their Tables I-IV)"
            if rule_name == "Best"
            else "the same table with the settings ranked by Average, a less noisy statistic "
            "than a Best over the seeds"
        )
        stem = "table5_shares_by_best" if rule_name == "Best" else "table5_shares_by_average"
        doc.table(
            Table(
                stem,
                f"Table V by {rule_name}",
                shares,
                f"Share of each value among the {len(best)} best-setting rows ranked by "
                f"{rule_name} ({what}). In short: {line}.",
                {
                    "parameter": "parameter",
                    "value": "value",
                    "count": "count",
                    "rows": "rows",
                    "share_pct": "share %",
                },
            )
        )


def _v(v: object) -> str:
    if isinstance(v, bool):
        return str(int(v))
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return str(v)


def _ga_tables(
    doc: Document, ok: pd.DataFrame, opt: dict, plan: StudyPlan, base: pd.DataFrame, figs: Path
) -> None:
    order = [] if plan.empty else list(dict.fromkeys(plan.runs["instance_sha256"]))
    ex = ga_examples_table(ok, opt, part_keys=plan.part_keys, baselines=base, order=order)
    if not ex.empty:
        doc.heading("GT and GMWT per example (Qin, Wang & Gong, §4)")
        cols = {"example": "example", "instance_id": "instance", "n": "n", "greedy": "GT"}
        cols |= {"ga_best": "GMWT best", "greedy_pct_of_ga_best": "GT % of GMWT"}
        cols |= {"ga_mean": "GMWT mean", "runs": "runs", "optimum": "optimum"}
        cols |= {"gap_greedy_pct": "GT gap %", "gap_ga_best_pct": "GMWT best gap %"}
        cols |= {"gap_ga_mean_pct": "GMWT mean gap %"}
        doc.table(
            Table(
                "ga_examples",
                "§4 table: GT against GMWT",
                ex.drop(columns=["instance_sha256"]),
                "GT: the greedy triangulation's total length; GMWT best: the best GA run "
                "(the paper's 331.81, 1744.62, 4054.09); GT % of GMWT = 100 GT / GMWT best (the "
                "paper's 159.19 %, 103.99 %, 101.39 %); and both against the certified optimum.",
                cols,
            )
        )
    greedy = {r.instance_id: r.greedy for r in base.itertuples()}
    by_id = {r.instance_id: opt.get((r.instance_sha256, r.weight)) for r in base.itertuples()}
    found = sweeps(ok, plan.part_keys)
    if not found:
        return
    doc.heading("Parameter sweeps (Qin, Wang & Gong, Figs. 11-12)")
    for k, (part, param, runs) in enumerate(found):
        t = sweep_table(runs, param)
        short = param.removeprefix("param.")
        stem = f"sweep_{part or 'study'}_{short}"
        fig_no = {"popsize": "Fig. 11", "C": "Fig. 12"}.get(short, f"Sweep {k + 1}")
        doc.table(
            Table(
                stem,
                f"{fig_no}: final weight against {short}",
                t.drop(columns=["instance_sha256"]),
                f"Best, mean and worst final weight over the runs of part `{part}` per value "
                f"of {short}.",
                {c: c for c in t.columns if c != "instance_sha256"},
            )
        )
        paths = plots.sweep_plot(
            t,
            figs / stem,
            greedy=greedy,
            optima=by_id,
            xlabel=short,
            title=f"{fig_no} style: effect of {short} (best, mean, worst over the runs)",
        )
        doc.figure(
            paths,
            f"{fig_no}: best (square), mean (triangle), worst (rhombus) final "
            f"weight against {short}; greedy and the optimum as lines",
        )


def _ties(doc: Document, meta: pd.DataFrame, hits: pd.DataFrame, opt: dict) -> None:
    """When several settings share the smallest Best of an instance, rank them by the
    success rate and the evaluations to reach it."""
    tied_rows = []
    for (iid, weight), g in meta.groupby(["instance_id", "weight"], sort=False):
        m = g["best"].min()
        tied = g[g["best"] <= m * (1 + OPT_RTOL)]
        if len(tied) > 1:
            tied_rows.append((iid, weight, tied))
    if not tied_rows:
        return
    doc.heading("Ties on Best")
    instances = ", ".join(natural_sorted(str(i) for i, _, _ in tied_rows))
    doc.text(
        f"On {len(tied_rows)} instances ({instances}) several settings share the smallest "
        "Best, so Best does not rank them. They are ranked instead by the success rate (the "
        "share of runs reaching that weight: the optimum where known, else the best found) "
        "and then by the median evaluations and seconds the successful runs needed."
    )
    t0 = hits[hits["target_pct"] == 0.0] if len(hits) else hits
    rows = []
    for iid, weight, tied in tied_rows:
        for r in tied.itertuples():
            h = t0[(t0["instance_id"] == iid) & (t0["setting"] == r.setting)] if len(t0) else t0
            succ = h["hit"] if len(h) else pd.Series(dtype=bool)
            rows.append(
                {
                    "instance_id": iid,
                    "weight": weight,
                    "setting": r.setting,
                    "best": r.best,
                    "runs": r.runs,
                    "successes": int(succ.sum()) if len(h) else np.nan,
                    "success_rate": float(succ.mean()) if len(h) else np.nan,
                    "median_evaluations": float(h.loc[h["hit"], "evaluations"].median())
                    if len(h) and succ.any()
                    else np.nan,
                    "median_seconds": float(h.loc[h["hit"], "seconds"].median())
                    if len(h) and succ.any()
                    else np.nan,
                }
            )
    t = pd.DataFrame(rows)
    t["_k"] = t["instance_id"].map(natural_key)
    t = t.sort_values(
        ["_k", "success_rate", "median_evaluations"], ascending=[True, False, True]
    ).drop(columns="_k")
    doc.table(
        Table(
            "ties",
            "Settings tied on Best, ranked by success rate and time to the optimum",
            t.reset_index(drop=True),
            "",
            {c: c for c in t.columns},
        )
    )


def _statistics(doc: Document, meta: pd.DataFrame, runs: pd.DataFrame, figs: Path) -> None:
    if meta.empty or meta["setting"].nunique() < 2:
        return
    doc.heading("Statistics")
    blocks = meta.groupby(["instance_id", "weight"]).ngroups
    if blocks >= 2:
        try:
            res = friedman_test(meta, value="average")
        except ValueError as e:
            doc.text(f"No Friedman test: {e}.")
        else:
            doc.text(
                res.text()
                + f" Blocks are instances, the value is the average final weight per instance "
                f"and setting; post-hoc: {res.posthoc} (scikit-posthocs). Settings sharing a "
                "group letter do not differ significantly."
                + (
                    f" Left out (missing on some instance): {', '.join(res.dropped)}."
                    if res.dropped
                    else ""
                )
            )
            g = res.groups
            doc.table(
                Table(
                    "friedman_ranks",
                    "Mean ranks across instances",
                    g,
                    "",
                    {"setting": "setting", "mean_rank": "mean rank", "group": "group"},
                )
            )
            if res.test == "friedman":
                doc.figure(
                    plots.cd_diagram(res, figs / "cd_diagram"),
                    f"Critical-difference diagram ({res.posthoc}, alpha {res.alpha})",
                )
    pc = paired_comparison(runs)
    if pc.empty:
        return
    counts = pc["verdict"].value_counts()
    doc.text(
        f"Per instance, each setting against the instance's best setting (smallest average): "
        f"Wilcoxon signed-rank test on the same seeds (Mann-Whitney U where seeds do not pair), "
        f"Holm's correction over all {len(pc)} tests, effect size A12 (the probability that a "
        f"run of the setting beats one of the best; 0.5 = no effect). Verdicts: "
        + ", ".join(f"{v} {k}" for k, v in counts.items())
        + "."
    )
    pc = sort_natural(pc, ["instance_id", "weight", "setting"])
    cols = {
        c: c
        for c in (
            "instance_id",
            "setting",
            "baseline",
            "runs",
            "pairs",
            "test",
            "p",
            "p_holm",
            "median_diff",
            "a12",
            "magnitude",
            "verdict",
        )
    }
    doc.table(
        Table("paired_tests", "Paired tests against the best setting per instance", pc, "", cols)
    )


def _anytime(
    doc: Document,
    runs: pd.DataFrame,
    hits: pd.DataFrame,
    legend: str,
    figs: Path,
    *,
    has_optima: bool,
) -> None:
    if hits.empty:
        if len(runs):
            doc.heading("Anytime performance")
            doc.text("No run carries a trace with cumulative evaluations: no anytime analysis.")
        return
    doc.heading("Anytime performance")
    ref = "the certified optimum" if has_optima else "the best weight found in the study"
    ert = ert_table(hits)
    doc.text(
        f"Targets: gaps of {', '.join(f'{t:g}' for t in TARGETS)} % to {ref}. ERT (Hansen et "
        "al.): the evaluations (or seconds) of the successful runs to the target plus the whole "
        "budget of the unsuccessful ones, divided by the successes; `inf` if none succeeded."
    )
    wide = ert.pivot_table(
        index=["instance_id", "n", "setting"],
        columns="target_pct",
        values=["success_rate", "ert_evaluations"],
        aggfunc="first",
    )
    wide.columns = [f"{a}_{b:g}%" for a, b in wide.columns]
    wide = sort_natural(wide.reset_index(), ["instance_id", "setting"])
    order = ["instance_id", "n", "setting"]
    for t in TARGETS:
        order += [f"success_rate_{t:g}%", f"ert_evaluations_{t:g}%"]
    wide = wide[[c for c in order if c in wide.columns]]
    cols = {
        c: c.replace("success_rate_", "success ").replace("ert_evaluations_", "ERT ")
        for c in wide.columns
    }
    doc.table(
        Table(
            "ert",
            "Success rate and ERT (evaluations) per target",
            wide,
            "The long table with seconds is `tables/ert_long.csv`.",
            cols,
        )
    )
    doc.table(
        Table(
            "ert_long",
            "ERT per instance, setting and target (evaluations and seconds)",
            sort_natural(ert, ["instance_id", "setting"]),
            "",
            {c: c for c in ert.columns},
        )
    )
    doc.figure(
        plots.ecdf_plot(hits, figs / "ecdf", legend=legend),
        "ECDF: share of (run, target) pairs reached against evaluations, per instance size",
    )
    sizes = sorted(runs["n"].unique())
    per_size = runs["instance_id"].nunique() > 8 and len(sizes) > 1
    groups = [(f"n{n}", runs[runs["n"] == n]) for n in sizes] if per_size else [("", runs)]
    for tag, sub in groups:
        stem = f"convergence_{tag}" if tag else "convergence"
        title = f"n = {tag[1:]}" if tag else ""
        paths = plots.convergence(
            sub,
            figs / stem,
            legend=legend,
            title=title,
            optima_col="reference",
            ylabel="gap to optimum (%)" if has_optima else "gap to best found (%)",
        )
        doc.figure(
            paths,
            "Convergence: median gap of the best-so-far weight over the seeds with the "
            "interquartile band" + (f", {title}" if title else ""),
        )


def _boxplots(
    doc: Document, runs: pd.DataFrame, base: pd.DataFrame, opt: dict, legend: str, figs: Path
) -> None:
    if runs.empty:
        return
    doc.heading("Box plots")
    by_id_opt = {r.instance_id: opt.get((r.instance_sha256, r.weight)) for r in base.itertuples()}
    by_id_dt = {r.instance_id: r.delaunay for r in base.itertuples()}
    sizes = sorted(runs["n"].unique())
    per_size = len(sizes) > 1 and runs["instance_id"].nunique() > 4
    groups = [(n, runs[runs["n"] == n]) for n in sizes] if per_size else [(None, runs)]
    for n, sub in groups:
        stem = f"boxplot_n{n}" if n is not None else "boxplot"
        title = f"n = {n}" if n is not None else ""
        doc.figure(
            plots.boxplot(
                sub, figs / stem, optima=by_id_opt, delaunay=by_id_dt, legend=legend, title=title
            ),
            "Final weights over the seeds per setting (Dorzán et al., Figs. 3-6)"
            + (f", {title}" if title else "")
            + "; dashed: optimum, dotted: Delaunay",
        )
