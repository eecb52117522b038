"""Helpers shared by the tuning tests: compose the real config, run the real CLI."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import optuna
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

from mwt.runner.config import CONF_DIR
from mwt.tuning.config import register_configs
from mwt.tuning.setup import prepare
from mwt.tuning.storage import open_storage

ROOT = Path(__file__).resolve().parents[1]

#: aco_smoke made tiny: 2 instances x 2 seeds, 10 cycles of 5 ants (a trial is ~0.1 s),
#: under a name of its own (not the repository's conf/solver/tuned/aco_smoke.yaml)
TINY = [
    "+tune=aco_smoke",
    "name=tune_test",
    "instance.ids=[LD40-1,LD40-2]",
    "budget.cycles=10",
    "budget.ants=5",
    "sampler.tpe.n_startup_trials=2",
    "pruner.name=none",
    "enqueue=[]",
    "progress=false",
    "outputs.plots=false",
]


def outputs(base: Path) -> list[str]:
    return [f"outputs.solver_dir={base}/conf/solver/tuned", f"outputs.reports={base}/reports"]


def compose_tune(base: Path, overrides: list[str]) -> DictConfig:
    """The root config of ``mwt tune`` with ``overrides``, as the app composes it."""
    register_configs()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        return compose("tuning", overrides=[f"base={base}", *outputs(base), *overrides])


def tune_cli(base: Path, args: list[str], timeout: float = 300, **popen: Any) -> Any:
    """``python -m mwt.tuning.app ARGS`` in a subprocess (output captured)."""
    env = {**os.environ, "MWT_EXPERIMENTS": str(base), "HYDRA_FULL_ERROR": "0"}
    cmd = [sys.executable, "-m", "mwt.tuning.app", *outputs(base), *args]
    if popen:
        return subprocess.Popen(cmd, cwd=ROOT, env=env, text=True, **popen)
    return subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout)


def load_study(base: Path, overrides: list[str]) -> optuna.Study:
    setup = prepare(compose_tune(base, overrides))
    return optuna.load_study(study_name=setup.name, storage=open_storage(setup.storage))


def states(study: optuna.Study) -> dict[str, int]:
    out: dict[str, int] = {}
    for t in study.get_trials(deepcopy=False):
        out[t.state.name] = out.get(t.state.name, 0) + 1
    return out
