"""What a study planned, from the configs of its jobs: instances, runs per cell, parts.

The report's instance set, its optima and its run counts must not depend on
the command history (a ``-m`` sweep over instances launches one job per
instance). So everything here comes from the configs of *every* job of the
study, ``mwt.store.study_configs(root)``, with a fallback that reads the
legacy ``study.yaml`` and the per-job configs Hydra keeps under
``hydra/**/.hydra/config.yaml``.
"""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

log = logging.getLogger(__name__)

#: Config keys that do not change what a job plans (how and where it runs).
_NOT_PLAN = ("runner", "hydra", "base")


def study_configs(root: str | Path) -> list[dict[str, Any]]:
    """Every job's resolved config of the study in ``root`` (oldest first).

    Uses ``mwt.store.study_configs`` when the store provides it, else reads
    ``study.yaml`` and Hydra's per-job ``.hydra/config.yaml`` files.
    Duplicates (the shards of one launch) are dropped.
    """
    root = Path(root)
    try:
        from mwt.store import study_configs as store_configs  # type: ignore[attr-defined]
    except ImportError:
        store_configs = None
    configs = list(store_configs(root)) if store_configs is not None else _fallback_configs(root)
    out: list[dict[str, Any]] = []
    seen: set[str] = set()
    for c in configs:
        ident = json.dumps({k: v for k, v in c.items() if k not in _NOT_PLAN}, sort_keys=True)
        if ident not in seen:
            seen.add(ident)
            out.append(c)
    return out


def _fallback_configs(root: Path) -> list[dict[str, Any]]:
    from omegaconf import OmegaConf

    paths = sorted(root.glob("hydra/**/.hydra/config.yaml"), key=lambda p: p.stat().st_mtime)
    if (root / "study.yaml").exists():
        paths.append(root / "study.yaml")
    out = []
    for p in paths:
        try:
            conf = OmegaConf.load(p)
            conf.pop("hydra", None)  # Hydra's own keys interpolate Hydra-only resolvers
            try:
                c = OmegaConf.to_container(conf, resolve=True)
            except Exception:
                c = OmegaConf.to_container(conf, resolve=False)
        except Exception as e:  # a foreign or broken file: skip it, say so
            log.warning("%s: not a study config (%s)", p, e)
            continue
        if isinstance(c, dict) and "solver" in c:
            out.append(c)
    return out


@dataclass
class StudyPlan:
    """The union of what the study's jobs planned."""

    runs: pd.DataFrame  # key, part, instance_id, instance_sha256, n, solver, seed, weight, param.*
    instances: dict[str, Any] = field(default_factory=dict)  # sha256 -> Instance
    part_keys: dict[str, set[str]] = field(default_factory=dict)  # part -> planned run keys
    problems: list[str] = field(default_factory=list)  # configs that no longer plan

    @property
    def empty(self) -> bool:
        return self.runs.empty


def _plan_rows(plan: Any) -> list[dict[str, Any]]:
    rows = []
    for r in plan.runs:
        row = {
            "key": r.key,
            "part": r.part,
            "instance_id": r.instance.id,
            "instance_sha256": r.instance.sha256,
            "n": r.instance.n,
            "solver": r.solver,
            "seed": r.seed,
            "weight": r.weight,
        }
        for k, v in r.params.items():
            row[f"param.{k}"] = v
        rows.append(row)
    return rows


def study_plan(name: str, base: str | Path) -> StudyPlan:
    """Re-plan every job config of study ``name``: planned runs, instances, parts.

    A config that no longer plans with this code (an old or foreign one) is
    skipped and named in ``problems``; the report then falls back to what the
    records say.
    """
    from mwt.runner.plan import build_plan

    rows: list[dict[str, Any]] = []
    instances: dict[str, Any] = {}
    part_keys: dict[str, set[str]] = {}
    problems: list[str] = []
    for cfg in study_configs(Path(base) / name):
        try:
            plan = build_plan(cfg)
        except Exception as e:
            problems.append(f"{type(e).__name__}: {e}")
            continue
        rows.extend(_plan_rows(plan))
        for r in plan.runs:
            instances[r.instance.sha256] = r.instance
        parts = cfg.get("parts") or {}
        if len(parts) > 1:
            # A run of several parts is stored once (under the first): re-plan each
            # part alone to know every part a run belongs to.
            for part in parts:
                try:
                    sub = build_plan({**cfg, "parts": {part: parts[part]}})
                except Exception:
                    continue
                part_keys.setdefault(part, set()).update(r.key for r in sub.runs)
        else:
            for r in plan.runs:
                part_keys.setdefault(r.part, set()).add(r.key)
    df = pd.DataFrame(rows)
    if not df.empty:
        df = df.drop_duplicates("key").reset_index(drop=True)
    return StudyPlan(df, instances, part_keys, problems)


def certified_optima(
    df: pd.DataFrame,
    *,
    solve_missing: bool = True,
    instances: dict[str, Any] | None = None,
    study_cache: Path | None = None,
    shared: bool = False,
) -> dict[tuple[str, str], float]:
    """Certified optima of the study's (instance, weight) pairs.

    From the shared cache (``mwt.optima``, ``instances/optima.csv``) and the
    study's own ``study_cache``; with ``solve_missing``, missing ones are
    solved exactly: instances in ``instances`` (by sha256, e.g.
    :attr:`StudyPlan.instances`) and committed ones. New optima go to
    ``study_cache`` so a report never modifies committed files; ``shared``
    stores optima of committed instances in the shared cache instead.
    Instances found nowhere get no gap.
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
        inst = instances.get(sha)
        committed = False
        if inst is None:
            try:
                inst = load_instance(str(iid))
                committed = True
            except ValueError:
                continue  # neither in the study config nor committed
        if inst.sha256 == sha:
            path = None if (committed and shared) else study_cache
            out[(sha, weight)] = optimum(inst, weight, path=path)
    return out


def instance_points(iid: str, sha: str, instances: dict[str, Any] | None = None) -> Any | None:
    """The Instance of a run (from the plan, else the committed collection), or None."""
    from mwt.instances import load_instance

    inst = (instances or {}).get(sha)
    if inst is not None:
        return inst
    try:
        inst = load_instance(str(iid))
    except ValueError:
        return None
    return inst if inst.sha256 == sha else None


def provenance(df: pd.DataFrame) -> pd.DataFrame:
    """Which solver versions, mwt versions and git commits the runs come from.

    One row per distinct (solver, solver_version, mwt_version, git_commit,
    git_dirty) with its number of runs; columns a record lacks are left out.
    """
    cols = [c for c in ("solver", "solver_version", "mwt_version", "git_commit", "git_dirty")]
    cols = [c for c in cols if c in df.columns]
    view = df[cols].copy()
    for c in cols:
        view[c] = view[c].map(lambda v: "" if v is None or v != v else str(v))
    if "git_commit" in view:
        view["git_commit"] = view["git_commit"].str.slice(0, 12)
    out = view.groupby(cols, dropna=False).size().rename("runs").reset_index()
    return out


def gaps(name: str, *, base: str | Path | None = None, solve_missing: bool = True) -> pd.DataFrame:
    """The runs of study ``name`` (``mwt.load_runs``) with ``optimum`` and ``gap_pct``
    per run: the one call to get the gap columns in a notebook.

    Optima come from the caches; with ``solve_missing`` the missing ones are
    solved exactly (instances of the study's configs or committed ones) and
    cached in the study's ``optima.csv``.
    """
    from mwt.analysis.summary import add_gaps
    from mwt.store import experiments_base, load_runs

    root = experiments_base(None if base is None else str(base))
    df = load_runs(name, base=root)
    if df.empty:
        return df
    plan = study_plan(name, root)
    opt = certified_optima(
        df[df["status"] == "ok"],
        solve_missing=solve_missing,
        instances=plan.instances,
        study_cache=root / name / "optima.csv",
    )
    return add_gaps(df, opt)
