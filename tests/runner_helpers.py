"""Helpers shared by the runner tests: compose the real config, run the real CLI."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

from mwt.runner.config import CONF_DIR, register_configs
from mwt.store.files import RunStore
from mwt.store.records import stable_view

ROOT = Path(__file__).resolve().parents[1]


def compose_study(base: Path, overrides: list[str]) -> DictConfig:
    """The root config of ``conf/`` with ``overrides``, as ``mwt run`` composes it."""
    register_configs()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        return compose("config", overrides=[f"base={base}", "runner.progress=false", *overrides])


def cli(base: Path, args: list[str], timeout: float = 300, **popen: Any) -> Any:
    """``python -m mwt.runner.app ARGS`` in a subprocess (stdout+stderr captured)."""
    env = {**os.environ, "MWT_EXPERIMENTS": str(base), "HYDRA_FULL_ERROR": "0"}
    cmd = [sys.executable, "-m", "mwt.runner.app", "runner.progress=false", *args]
    if popen:
        return subprocess.Popen(cmd, cwd=ROOT, env=env, text=True, **popen)
    return subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout)


def record_files(base: Path, name: str) -> list[Path]:
    runs = base / name / "runs"
    return sorted(p for p in runs.rglob("*.json")) if runs.is_dir() else []


def stable_records(base: Path, name: str) -> dict[str, dict]:
    """Records by key, without the fields that vary between executions."""
    import json

    from mwt.store.files import dumps

    out = {}
    for rec in RunStore.for_experiment(name, base).records():
        out[rec["key"]] = json.loads(dumps(stable_view(rec)))  # arrays as their exact bytes
    return out
