"""The outputs of a tuning study.

- ``conf/solver/tuned/<name>.yaml``: the best setting as a solver config,
  ``mwt run solver=tuned/<name> ...`` runs it (every parameter is written,
  so the run keys do not depend on later changes of ``conf/solver/``);
- ``reports/<name>/tuning.md``: the study, its best trials and the plots,
  and how to open it in optuna-dashboard; ``trials.csv``: every trial;
- ``optuna_history.png``, ``optuna_importances.png``,
  ``optuna_parallel_coordinate.png``, ``optuna_intermediate.png``: Optuna's
  plots (its matplotlib backend).
"""

from __future__ import annotations

import datetime
import math
import warnings
from pathlib import Path
from typing import Any

import optuna
import yaml
from optuna.trial import FrozenTrial, TrialState

from mwt.atomic import atomic_write_text
from mwt.runner.config import CONF_DIR
from mwt.tuning.setup import TuneSetup


def tuned_dir(setup: TuneSetup) -> Path:
    d = setup.outputs.get("solver_dir")
    return Path(d) if d else CONF_DIR / "solver" / "tuned"


def reports_dir(setup: TuneSetup) -> Path:
    return Path(str(setup.outputs.get("reports") or "reports")) / setup.name


def tuned_setting(setup: TuneSetup, best: FrozenTrial) -> dict[str, Any]:
    """The full parameter setting of the best trial (solver config + tuned values)."""
    setting = {k: v for k, v in setup.solver_conf.items() if k != "name"}
    setting.update(best.params)
    return setting


def _yaml_value(v: Any) -> str:
    return yaml.safe_dump(v, default_flow_style=True).strip().removesuffix("...").strip()


def write_tuned_config(setup: TuneSetup, study: optuna.Study, best: FrozenTrial) -> Path:
    """``<solver_dir>/<name>.yaml``, a config of the solver group (``solver=tuned/<name>``)."""
    n_done = len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.PRUNED)))
    setting = tuned_setting(setup, best)
    tuned = [k for k in setting if k in best.params]
    budget = ", ".join(f"{k}={v}" for k, v in setup.budget.items()) or "the solver config's"
    date = datetime.date.today().isoformat()
    lines = [
        f"# Tuned by `mwt tune` (study {setup.name}, {date}): trial {best.number} of {n_done},",
        f"# mean gap {best.value:.6g} % to the {setup.reference} over "
        f"{len(setup.instances)} training instances x "
        f"{setup.n_runs // max(len(setup.instances), 1)} seeds,",
        f"# {setup.weight} weight, budget {budget}. Use: mwt run solver=tuned/{setup.name} ...",
        "# Every parameter is listed, so this setting does not move when conf/solver/ changes.",
        "defaults:",
        f"  - /solver/{setup.solver.name}_schema@_here_",
        "  - _self_",
        "",
        f"name: {setup.solver.name}",
        "# tuned",
        *[f"{k}: {_yaml_value(setting[k])}" for k in tuned],
        "# fixed during the tuning (solver config and budget)",
        *[f"{k}: {_yaml_value(v)}" for k, v in setting.items() if k not in best.params],
        "",
    ]
    path = tuned_dir(setup) / f"{setup.name}.yaml"
    atomic_write_text(path, "\n".join(lines))
    return path


def _plots(study: optuna.Study, folder: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from optuna.visualization import matplotlib as ovm

    made = []
    plots = {
        "optuna_history.png": ovm.plot_optimization_history,
        "optuna_importances.png": ovm.plot_param_importances,
        "optuna_parallel_coordinate.png": ovm.plot_parallel_coordinate,
        "optuna_intermediate.png": ovm.plot_intermediate_values,
    }
    for fname, plot in plots.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                ax = plot(study)
            except (ValueError, RuntimeError, ZeroDivisionError):
                continue  # e.g. importances of fewer than two complete trials
        fig = ax.figure if not hasattr(ax, "flat") else ax.flat[0].figure
        fig.set_size_inches(9, 5.5)
        fig.tight_layout()
        fig.savefig(folder / fname, dpi=110)
        plt.close(fig)
        made.append(folder / fname)
    return made


def shown(path: Path | str) -> str:
    """``path`` relative to the working directory when it is inside it (for reports)."""
    p = Path(path).resolve()
    try:
        return str(p.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(p)


def _tune_args(setup: TuneSetup) -> str:
    shipped = CONF_DIR / "tune" / f"{setup.name}.yaml"
    return f"+tune={setup.name}" if shipped.exists() else f"+tune=<config> name={setup.name}"


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}" if math.isfinite(v) else ""
    return str(v)


def write_report(setup: TuneSetup, study: optuna.Study, best: FrozenTrial, tuned: Path) -> Path:
    """``reports/<name>/tuning.md`` with ``trials.csv`` and the plots."""
    folder = reports_dir(setup)
    folder.mkdir(parents=True, exist_ok=True)
    trials = study.get_trials(deepcopy=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        df = study.trials_dataframe()
    df.to_csv(folder / "trials.csv", index=False)
    figures = _plots(study, folder) if setup.outputs.get("plots", True) else []
    by_state = {s.name.lower(): sum(t.state == s for t in trials) for s in TrialState}
    done = sorted(
        (t for t in trials if t.state == TrialState.COMPLETE), key=lambda t: (t.value, t.number)
    )
    names = [d.name for d in setup.space.dims]
    table = ["| trial | mean gap % | " + " | ".join(names) + " |", "|---" * (len(names) + 2) + "|"]
    for t in done[:10]:
        cells = [_fmt(t.params.get(n, "")) for n in names]
        table.append(f"| {t.number} | {t.value:.4g} | " + " | ".join(cells) + " |")
    counted = ", ".join(f"{v} {k}" for k, v in by_state.items() if v)
    space = "\n".join(f"- {d.describe()}" for d in setup.space.dims)
    budget = ", ".join(f"{k} = {v}" for k, v in setup.budget.items()) or "(solver config)"
    text = [
        f"# Tuning study: {setup.name}\n",
        f"Solver `{setup.solver.name}`, {setup.weight} weight, budget {budget}; "
        f"{len(setup.instances)} training instances "
        f"({', '.join(i.id for i in setup.instances)}), {setup.n_runs} runs per trial, raced in "
        f"one fixed order; objective: mean gap in % to the {setup.reference}. "
        f"Sampler {setup.sampler.get('name')} (seed {setup.sampler.get('seed')}), "
        f"pruner {setup.pruner.get('name')}.\n",
        f"Trials: {counted} (of n_trials = {setup.n_trials}).\n",
        "## Search space\n",
        space + "\n",
        "## Best trial\n",
        f"Trial {best.number}: mean gap {best.value:.6g} %, "
        + ", ".join(f"{k} = {_fmt(v)}" for k, v in best.params.items())
        + f". Solver config: `{shown(tuned)}` (`mwt run solver=tuned/{setup.name} ...`).\n",
        "## Ten best complete trials\n",
        "\n".join(table) + "\n",
        "## Figures\n",
        *[f"![{p.stem}]({p.name})\n" for p in figures],
        "## More\n",
        f"- every trial: `trials.csv`; the runs of all trials: `mwt report {setup.name}` "
        f"(records in `{shown(setup.folder)}/runs/`, `mwt.load_runs({setup.name!r})`)",
        f"- the study in optuna-dashboard (`pip install optuna-dashboard`): "
        f"`{setup.storage.dashboard()}`",
        f"- held-out validation: `mwt validate-tuning {_tune_args(setup)}` "
        "(the tuning's config and overrides; writes `validation.md` here)\n",
    ]
    path = folder / "tuning.md"
    atomic_write_text(path, "\n".join(text))
    return path


def write_outputs(setup: TuneSetup, study: optuna.Study, best: FrozenTrial) -> list[Path]:
    """The tuned solver config and the report; returns the files' paths."""
    tuned = write_tuned_config(setup, study, best)
    return [tuned, write_report(setup, study, best, tuned)]
