"""The configs of a study: one file per distinct job config, so that the study
is described by all of its runs and not by whichever job ran last.

Layout (beside ``runs/``)::

    <study>/configs/<sha256[:16]>.yaml   the resolved config of a job, written once
    <study>/study.yaml                   the last job's config (all that older studies have)

A config is stored without its ``runner`` node (how the jobs ran: shard,
force, progress...), so the shards of one launch, and reruns of the same
command, share one file. Two jobs of a ``-m`` sweep (``-m weight=euclidean,squared``)
or two commands that add instances to a study get a file each.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

CONFIGS_DIR = "configs"
LEGACY_CONFIG = "study.yaml"


def _planned(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The part of a resolved study config that says what is planned."""
    return {k: v for k, v in cfg.items() if k not in ("runner", "hydra")}


def config_id(cfg: Mapping[str, Any]) -> str:
    """The file name stem of a config: a hash of its canonical JSON."""
    text = json.dumps(_planned(cfg), sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def save_study_config(root: str | os.PathLike[str], cfg: Mapping[str, Any]) -> Path:
    """Store the resolved config ``cfg`` of one job of the study in ``root``.

    Writes ``configs/<id>.yaml`` unless it exists (every job of the same
    config writes the same bytes) and ``study.yaml`` (the last job's, for
    readers of older mwt versions). Both atomically. Returns the config file.

    Raises:
        DiskFullError: the filesystem is full.
    """
    from omegaconf import OmegaConf

    from mwt.atomic import atomic_write_text
    from mwt.store.files import FULL, DiskFullError

    planned = _planned(cfg)
    text = OmegaConf.to_yaml(OmegaConf.create(planned))
    folder = Path(root) / CONFIGS_DIR
    path = folder / f"{config_id(cfg)}.yaml"
    target = path
    try:
        if not path.exists():
            atomic_write_text(path, text)
        target = Path(root) / LEGACY_CONFIG
        atomic_write_text(target, OmegaConf.to_yaml(OmegaConf.create(dict(cfg))))
    except OSError as e:
        if e.errno in FULL:
            raise DiskFullError(target, e) from None
        raise
    return path


def study_configs(root: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The resolved config of every job of the study in folder ``root``, oldest first.

    Each is a plain dict (``name``, ``instance``, ``solver``, ``grid``, ``parts``,
    ...) that :func:`mwt.runner.plan.build_plan` accepts; the union of their
    plans is what the study planned. A study made before configs were kept
    returns its single ``study.yaml``; a folder with neither returns ``[]``.
    Order: by the time each config was first stored (file modification time,
    then name).
    """
    from omegaconf import OmegaConf

    folder = Path(root) / CONFIGS_DIR
    paths: list[Path] = []
    if folder.is_dir():
        files = [p for p in folder.glob("*.yaml") if not p.name.startswith(".")]
        paths = sorted(files, key=lambda p: (_mtime(p), p.name))
    if not paths and (Path(root) / LEGACY_CONFIG).is_file():
        paths = [Path(root) / LEGACY_CONFIG]
    out = []
    for p in paths:
        conf = OmegaConf.to_container(OmegaConf.load(p), resolve=True)
        if isinstance(conf, dict):
            out.append({str(k): v for k, v in conf.items()})
    return out


def _mtime(p: Path) -> float:
    try:
        return p.stat().st_mtime
    except OSError as e:
        if e.errno == errno.ENOENT:
            return float("inf")
        raise
