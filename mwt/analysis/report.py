"""Render a study into ``reports/<name>/``: summary tables (CSV + Markdown)
and figures (PNG), with the gap to the certified optimum where it is known."""

from __future__ import annotations

import contextlib
from pathlib import Path

import pandas as pd

from mwt.analysis.plots import boxplot, convergence
from mwt.analysis.summary import Optima, best_settings, summarize


def study_instances(name: str, base: str | Path) -> dict[str, object]:
    """The study's instances by sha256, rebuilt from its saved ``study.yaml``
    (generated instances are regenerated from their seeds). Empty if the study
    has no saved config or it no longer resolves."""
    from omegaconf import OmegaConf

    from mwt.runner.plan import build_plan

    path = Path(base) / name / "study.yaml"
    if not path.exists():
        return {}
    try:
        plan = build_plan(OmegaConf.load(path))
    except Exception:  # an old or foreign config: gaps then come from the cache only
        return {}
    return {run.instance.sha256: run.instance for run in plan.runs}


def certified_optima(
    df: pd.DataFrame,
    *,
    solve_missing: bool = True,
    instances: dict[str, object] | None = None,
    study_cache: Path | None = None,
) -> dict[tuple[str, str], float]:
    """Certified optima of the study's (instance, weight) pairs.

    From the cache (``mwt.optima``, ``instances/optima.csv``); with
    ``solve_missing``, instances missing from it are solved exactly (and
    cached): those in ``instances`` (by sha256, e.g. from
    :func:`study_instances`) and committed ones. Optima of committed
    instances go to the shared cache, the others to ``study_cache`` (the
    study's own ``optima.csv``). Instances found nowhere get no gap.
    """
    from mwt.instances import load_instance
    from mwt.optima import optimum, read_optima

    instances = instances or {}
    cache = read_optima()
    if study_cache is not None:
        cache = {**read_optima(study_cache), **cache}
    out: dict[tuple[str, str], float] = {}
    pairs = df[["instance_id", "instance_sha256", "weight"]].drop_duplicates()
    for iid, sha, weight in pairs.itertuples(index=False):
        if (sha, weight) in cache:
            out[(sha, weight)] = cache[(sha, weight)]
            continue
        if not solve_missing:
            continue
        try:
            inst = load_instance(str(iid))
            path = None  # a committed instance: the shared cache
        except ValueError:
            inst = instances.get(sha)
            path = study_cache
            if inst is None:
                continue  # neither committed nor in the study config
        if inst.sha256 == sha:
            out[(sha, weight)] = optimum(inst, weight, path=path)
    return out


def code_versions(df: pd.DataFrame) -> str:
    """One line naming the code its runs come from: each solver version (with its
    run count) and each git commit (short, ``+dirty`` if the tree had changes)."""

    def counts(col: pd.Series) -> str:
        return ", ".join(f"{v} ({n})" for v, n in sorted(col.value_counts().items()))

    parts = []
    if "solver_version" in df:
        parts.append(f"solver versions: {counts(df['solver_version'].fillna('unversioned'))}")
    if "git_commit" in df:
        commits = df["git_commit"].fillna("unknown").astype(str).str[:12]
        if "git_dirty" in df:
            commits = commits + df["git_dirty"].map(lambda d: "+dirty" if d is True else "")
        parts.append(f"git commits: {counts(commits)}")
    return ("Code: " + "; ".join(parts) + ".\n") if parts else ""


_WEIGHT_COLS = {"average", "median", "best", "worst", "std", "optimum"}


def _markdown(df: pd.DataFrame) -> str:
    def fmt(col: str, v: object) -> str:
        if not isinstance(v, float):
            return str(v)
        if pd.isna(v):
            return ""
        if col in _WEIGHT_COLS:
            return f"{v:.0f}" if abs(v) >= 1e5 else f"{v:.2f}"
        if col.startswith("gap_"):
            return f"{v:.3f}"
        return f"{v:.4g}"

    cols = [c for c in df.columns if c != "instance_sha256"]
    lines = ["| " + " | ".join(c.removeprefix("param.") for c in cols) + " |"]
    lines.append("|" + "---|" * len(cols))
    for _, r in df.iterrows():
        lines.append("| " + " | ".join(fmt(c, r[c]) for c in cols) + " |")
    return "\n".join(lines) + "\n"


def write_report(
    name: str,
    *,
    base: str | Path = "experiments",
    out: str | Path = "reports",
    optima: Optima | bool = True,
) -> Path:
    """Summarise study ``name`` and write tables and figures.

    Files: ``summary.csv``, ``summary.md`` (also ``README.md``, the index),
    ``boxplot.png`` and, when runs carry traces, ``convergence.png``.
    Returns the report folder.
    """
    from mwt.store import load_runs

    df = load_runs(name, base=base)
    if df.empty:
        raise ValueError(
            f"study {name!r} under {base} has no run records yet: nothing to report "
            f"(run it first: mwt run ... name={name})"
        )
    if optima is True:
        optima = certified_optima(
            df,
            instances=study_instances(name, base),
            study_cache=Path(base) / name / "optima.csv",
        )
    elif optima is False:
        optima = None
    table = summarize(df, optima=optima)
    folder = Path(out) / name
    folder.mkdir(parents=True, exist_ok=True)
    table.to_csv(folder / "summary.csv", index=False)
    md = _markdown(table)
    (folder / "summary.md").write_text(md)
    best = best_settings(table)
    best_md = _markdown(best)
    (folder / "best_settings.md").write_text(best_md)
    by_id: dict[str, float] = {}
    if "optimum" in table:
        for iid, opt in zip(table["instance_id"], table["optimum"], strict=False):
            if pd.notna(opt):
                by_id[str(iid)] = float(opt)
    figures = [boxplot(df, folder / "boxplot.png", optima=by_id)]
    with contextlib.suppress(ValueError):
        figures.append(convergence(df, folder / "convergence.png", optima=by_id))
    failed = int((df["status"] != "ok").sum())
    index = [
        f"# Report: {name}\n",
        f"{len(df)} runs ({failed} failed), solvers: {', '.join(sorted(df['solver'].unique()))}, "
        f"weights: {', '.join(sorted(df['weight'].unique()))}.\n",
        code_versions(df),
        "Gaps are to the certified optimum (`mwt.solve(..., 'exact')`), in percent.\n"
        if "optimum" in table
        else "",
        "\n## Best settings per instance\n\n",
        "The four settings with the smallest best weight, as in Dorzán et al., Tables I-IV.\n\n",
        best_md,
        "\n## All settings\n\n",
        md,
        "\n## Figures\n\n",
        *[f"![{p.stem}]({p.name})\n\n" for p in figures],
    ]
    (folder / "README.md").write_text("".join(index))
    return folder
