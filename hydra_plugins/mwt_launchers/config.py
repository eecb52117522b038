"""Structured configs of the plugins, registered when Hydra scans ``hydra_plugins``."""

from dataclasses import dataclass
from typing import Optional

from hydra._internal.core_plugins.basic_sweeper import BasicSweeperConf
from hydra.core.config_store import ConfigStore


@dataclass
class LocalLauncherConf:
    _target_: str = "hydra_plugins.mwt_launchers.local_launcher.LocalLauncher"
    #: worker processes; null: one per job, at most one per core
    n_jobs: Optional[int] = None  # noqa: UP045 (OmegaConf needs Optional)
    #: "fork" (workers inherit the imported modules: no start-up cost), or "loky"
    #: (fresh interpreters, as the joblib plugin); "auto" is fork on Linux, else loky
    start_method: str = "auto"


@dataclass
class ShardSweeperConf(BasicSweeperConf):
    _target_: str = "hydra_plugins.mwt_launchers.shard_sweeper.ShardSweeper"


ConfigStore.instance().store(
    group="hydra/launcher", name="mwt_local", node=LocalLauncherConf, provider="mwt"
)
ConfigStore.instance().store(
    group="hydra/sweeper", name="mwt", node=ShardSweeperConf, provider="mwt"
)
