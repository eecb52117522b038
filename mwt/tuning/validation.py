"""Held-out validation of a tuned setting: ``mwt tune ... validate=true`` or
``mwt validate-tuning +tune=<name>``.

The best trial's setting ("tuned"), the settings named in
``validation.settings`` (the papers' best) and the solver's declared
defaults ("default") run with one budget on instances the tuner never saw
(``validation.instance``; LD 5-10 of the training sizes for the shipped
configs), ``validation.repeats`` seeds each. The runs are an ``mwt run``
study of their own, ``<name>_validation`` (resumable, ``mwt report``-able),
executed by the runner in ``n_workers`` shards. The comparison: the gap to
the certified optimum per run, its mean per instance, and paired Wilcoxon
signed-rank tests of tuned against each other setting over the instances,
Holm-corrected (:func:`mwt.tuning.stats.paired_comparison`). Settings with
identical parameters (the papers' best can be the defaults) share their runs
and are reported once, with both names.
"""

from __future__ import annotations

import multiprocessing
import sys
from collections.abc import Mapping
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import optuna
import pandas as pd
from omegaconf import DictConfig, OmegaConf
from optuna.trial import TrialState

from mwt.runner.config import StudyConf
from mwt.runner.instances import InstanceConfigError
from mwt.runner.plan import PlanError, build_plan
from mwt.tuning.setup import TuneSetup
from mwt.tuning.space import TuneConfigError

DEFAULT = "default"
TUNED = "tuned"


@dataclass
class ValidationResult:
    name: str
    table: pd.DataFrame
    #: tuned vs each other setting over the instances (per-instance mean gaps)
    tests: pd.DataFrame
    #: tuned vs each other setting per instance, paired by seed
    per_instance: pd.DataFrame = field(default_factory=pd.DataFrame)
    #: the Friedman test over all settings (or why there is none)
    friedman: str = ""
    outputs: list[Path] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return True

    def count(self, other: str) -> str:
        """``"better on a, worse on b of n instances"`` (tuned vs ``other``, per instance)."""
        if self.per_instance.empty:
            return "no per-instance tests"
        rows = self.per_instance[self.per_instance["baseline"] == other]
        v = rows["verdict"]
        return (
            f"significantly better on {int((v == 'better').sum())}, worse on "
            f"{int((v == 'worse').sum())} of {len(rows)} instances"
        )

    def text(self) -> str:
        lines = [f"validation of {self.name} on held-out instances (mean gap % per setting):"]
        for _, r in self.table.iterrows():
            lines.append(
                f"  {r['setting']:<24} mean {r['mean_gap_pct']:.4g} %  median "
                f"{r['median_gap_pct']:.4g} %  ({r['runs']} runs)"
            )
        for _, r in self.tests.iterrows():
            lines.append(
                f"  {r['setting']} vs {r['vs']}: {r['verdict']} (Wilcoxon over {r['instances']} "
                f"instances, Holm p = {r['p_holm']:.3g}; wins/ties/losses "
                f"{r['wins']}/{r['ties']}/{r['losses']}); per instance: {self.count(r['vs'])}"
            )
        lines += [f"wrote {p}" for p in self.outputs]
        return "\n".join(lines)


def _budget(setup: TuneSetup) -> dict[str, Any]:
    b = setup.validation.get("budget")
    return dict(setup.budget if b is None else b)


def _settings(setup: TuneSetup, tuned: Mapping[str, Any] | None) -> dict[str, dict[str, Any]]:
    """The compared settings' solver configs, by name (tuned first)."""
    budget = _budget(setup)
    out: dict[str, dict[str, Any]] = {}
    if tuned is not None:
        fixed = {k: v for k, v in setup.solver_conf.items() if k not in setup.budget}
        out[TUNED] = {**fixed, **tuned, **budget}
    for name, values in (setup.validation.get("settings") or {}).items():
        out[str(name)] = {"name": setup.solver.name, **dict(values or {}), **budget}
    out.setdefault(DEFAULT, {"name": setup.solver.name, **budget})
    return out


def _study(setup: TuneSetup, settings: Mapping[str, Mapping[str, Any]]) -> DictConfig:
    v = setup.validation
    conf = {
        "name": f"{setup.name}_validation",
        "base": str(setup.base),
        "weight": setup.weight,
        "repeats": v.get("repeats", 30),
        "seed0": v.get("seed0", 0),
        "instance": dict(v.get("instance") or {}),
        "solver": {"name": setup.solver.name},
        "parts": {k: {"solver": dict(s)} for k, s in settings.items()},
        "runner": {"progress": setup.progress, "instance_cache": setup.instance_cache},
    }
    cfg = OmegaConf.merge(OmegaConf.structured(StudyConf), conf)
    assert isinstance(cfg, DictConfig)
    return cfg


def check_validation(setup: TuneSetup) -> None:
    """Check the validation config (instances, seeds, settings) before any trial."""
    try:
        plan = build_plan(_study(setup, _settings(setup, None)))
    except (PlanError, InstanceConfigError, ValueError) as e:
        raise TuneConfigError(f"validation: {e}") from None
    held = {r.instance.sha256 for r in plan.runs}
    shared = [i.id for i in setup.instances if i.sha256 in held]
    if shared:
        raise TuneConfigError(
            f"validation.instance: {', '.join(shared)} are training instances; validate on "
            "instances the tuner never saw"
        )


def _shard(cfg: DictConfig, shard: int, shards: int) -> Any:
    from mwt.runner.study import run_study

    part = cfg.copy()
    part.runner.shard, part.runner.shards = shard, shards
    return run_study(part)


def _run(setup: TuneSetup, cfg: DictConfig) -> None:
    """The validation runs (stored ones are skipped), in n_workers shards."""
    n = setup.n_workers
    if n == 1:
        print(_shard(cfg, 0, 1).text(), file=sys.stderr)
        return
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=n, mp_context=ctx) as pool:
        for s in pool.map(_shard, [cfg] * n, range(n), [n] * n):
            print(s.text(), file=sys.stderr)


def _best_params(setup: TuneSetup, study: optuna.Study | None) -> dict[str, Any]:
    from mwt.tuning.storage import open_storage

    if study is None:
        try:
            study = optuna.load_study(study_name=setup.name, storage=open_storage(setup.storage))
        except KeyError:
            raise TuneConfigError(
                f"no tuning study {setup.name!r} in {setup.storage.shown()}; run "
                f"`mwt tune` with this config first"
            ) from None
    done = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    if not done:
        raise TuneConfigError(f"study {setup.name!r} has no complete trial yet; tune it first")
    return dict(min(done, key=lambda t: (t.value, t.number)).params)


def validate_tuning(setup: TuneSetup, study: optuna.Study | None = None) -> ValidationResult:
    """Run and analyse the held-out comparison; writes ``reports/<name>/validation.*``."""
    from mwt.analysis.stats import paired_comparison
    from mwt.optima import optimum
    from mwt.store import load_runs
    from mwt.tuning.outputs import reports_dir
    from mwt.tuning.racing import cache_path
    from mwt.tuning.stats import across_instances

    settings = _settings(setup, _best_params(setup, study))
    cfg = _study(setup, settings)
    _run(setup, cfg)
    # The keys of each setting's runs (identical settings share theirs).
    keys: dict[str, dict[str, tuple[str, int | None]]] = {}
    instances = {}
    for name, s in settings.items():
        plan = build_plan(_study(setup, {name: s}))
        keys[name] = {r.key: (r.instance.sha256, r.seed) for r in plan.runs}
        instances.update({r.instance.sha256: r.instance for r in plan.runs})
    groups: dict[tuple[str, ...], str] = {}
    for name in settings:
        groups.setdefault(tuple(sorted(keys[name])), name)
    labels = {
        first: " = ".join(n for n in settings if tuple(sorted(keys[n])) == k)
        for k, first in groups.items()
    }
    df = load_runs(cfg.name, base=setup.base, status="ok").set_index("key")
    refs = {
        sha: optimum(inst, setup.weight, path=cache_path(setup, inst))
        for sha, inst in instances.items()
    }
    long = []
    for first, label in labels.items():
        for key, (sha, seed) in keys[first].items():
            if key in df.index:
                w = float(df.at[key, "best_weight"])
                gap = 100.0 * (w - refs[sha]) / refs[sha]
                long.append(
                    {
                        "setting": label,
                        "solver": setup.solver.name,
                        "instance_id": instances[sha].id,
                        "seed": seed,
                        "gap": gap,
                    }
                )
    runs = pd.DataFrame(long)
    per_instance = runs.pivot_table(
        index="instance_id", columns="setting", values="gap", aggfunc="mean"
    )
    table = (
        runs.groupby("setting", sort=False)["gap"]
        .agg(runs="count", mean_gap_pct="mean", median_gap_pct="median", std="std", best="min")
        .reset_index()
    )
    tuned_label = labels[next(iter(groups.values()))]
    tests = across_instances(per_instance[list(labels.values())], tuned_label)
    paired = [
        paired_comparison(
            runs[runs["setting"].isin([tuned_label, other])],
            baseline=other,
            value="gap",
            by=("instance_id",),
        )
        for other in labels.values()
        if other != tuned_label
    ]
    seeds = pd.concat(paired, ignore_index=True) if paired else pd.DataFrame()
    friedman = _friedman(per_instance[list(labels.values())])
    folder = reports_dir(setup)
    folder.mkdir(parents=True, exist_ok=True)
    per_instance.to_csv(folder / "validation.csv")
    seeds.to_csv(folder / "validation_per_instance.csv", index=False)
    result = ValidationResult(setup.name, table, tests, seeds, friedman=friedman)
    result.outputs = [
        folder / "validation.csv",
        folder / "validation_per_instance.csv",
        _write_md(setup, cfg, settings, labels, result, folder),
        _boxplot(runs, folder / "validation_boxplot.png"),
    ]
    return result


def _friedman(per_instance: pd.DataFrame) -> str:
    """The analysis stage's Friedman test over the settings, blocks = instances."""
    from mwt.analysis.stats import friedman_test

    long = per_instance.reset_index().melt(
        id_vars="instance_id", var_name="setting", value_name="mean_gap"
    )
    try:
        res = friedman_test(long, value="mean_gap", blocks=("instance_id",))
    except ValueError as e:
        return f"no Friedman test: {e}"
    groups = ", ".join(f"{g.setting} ({g.group})" for g in res.groups.itertuples())
    return f"{res.text()} Mean-rank groups ({res.posthoc}): {groups}."


def _boxplot(runs: pd.DataFrame, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(runs["setting"]))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.boxplot([runs.loc[runs["setting"] == n, "gap"] for n in names], tick_labels=names)
    ax.set_ylabel("gap to the certified optimum (%)")
    ax.set_title("held-out instances: gap per run")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _write_md(
    setup: TuneSetup,
    cfg: DictConfig,
    settings: Mapping[str, Mapping[str, Any]],
    labels: Mapping[str, str],
    result: ValidationResult,
    folder: Path,
) -> Path:
    from mwt.atomic import atomic_write_text

    n_inst = len({r.instance.sha256 for r in build_plan(cfg).runs})
    lines = [
        f"# Held-out validation: {setup.name}\n",
        f"{n_inst} held-out instances x {cfg.repeats} seeds, {setup.weight} weight, budget "
        + (", ".join(f"{k} = {v}" for k, v in _budget(setup).items()) or "(solver config)")
        + f"; runs in the study `{cfg.name}` (`mwt report {cfg.name}`).\n",
        "## Settings\n",
    ]
    defaults = {p.name: p.default for p in setup.solver.param_specs}
    for first, label in labels.items():
        shown = {
            k: v for k, v in settings[first].items() if k != "name" and defaults.get(k, v) != v
        }
        shown.update({k: v for k, v in settings[first].items() if k in _budget(setup)})
        text = ", ".join(f"{k} = {v}" for k, v in shown.items())
        lines.append(f"- **{label}**: {text} (other parameters: the declared defaults)")
    lines += ["\n## Gap to the certified optimum (%), all runs\n"]
    lines.append("| setting | runs | mean | median | std | best |")
    lines.append("|---|---|---|---|---|---|")
    for _, r in result.table.iterrows():
        lines.append(
            f"| {r['setting']} | {r['runs']} | {r['mean_gap_pct']:.4f} | {r['median_gap_pct']:.4f} "
            f"| {r['std']:.4f} | {r['best']:.4f} |"
        )
    lines += [
        "\n## Paired tests\n",
        f"All settings: {result.friedman}\n",
        "Over the instances: Wilcoxon signed-rank on the per-instance mean gaps, two-sided, "
        "Holm-corrected over the comparisons; wins = instances where the first setting's "
        "mean gap is lower. Per instance: Wilcoxon over the seeds (paired by seed), "
        "Holm-corrected over the instances (`validation_per_instance.csv`).\n",
        "| setting | vs | instances | median diff (pp) | wins/ties/losses | p | p (Holm) "
        "| verdict | per instance |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for _, r in result.tests.iterrows():
        lines.append(
            f"| {r['setting']} | {r['vs']} | {r['instances']} | {r['median_diff']:.4f} | "
            f"{r['wins']}/{r['ties']}/{r['losses']} | {r['p']:.3g} | {r['p_holm']:.3g} | "
            f"{r['verdict']} | {result.count(r['vs'])} |"
        )
    lines += ["", "![gap per run](validation_boxplot.png)", ""]
    path = folder / "validation.md"
    atomic_write_text(path, "\n".join(lines))
    return path


__all__ = ["ValidationResult", "check_validation", "validate_tuning"]
