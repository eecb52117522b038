"""Hydra's basic sweeper, checking each distinct job before any job is launched.

Before launching a batch, Hydra's sweeper composes every job's config to catch
a bad override early. This one does more and less:

* less: it composes one job per distinct set of overrides, ``runner.shard``
  aside. The shards of a study differ only in that int, whose range the plan
  checks (``0 <= shard < shards``), so a 64-task SLURM array no longer spends
  6 s composing 64 configs in the launching process;
* more: it plans each distinct job (:func:`mwt.runner.study.check_study`):
  parameter ranges, instance ids and files, seeds. So ``-m solver.rho=0.5,1.5``
  fails before anything runs, like ``+grid.rho=[0.5,1.5]``, instead of
  running the valid job and failing the other.

Every job still composes and plans its own config where it runs. And
``-m runner.shards=0``, which would sweep ``runner.shard`` over an empty range
and launch nothing, fails as it does without ``-m``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from omegaconf import open_dict

SHARD = "runner.shard="


def distinct_jobs(batch: Sequence[Sequence[str]]) -> list[Sequence[str]]:
    """One job of each set of overrides that differs in more than ``runner.shard``."""
    seen: set[tuple[str, ...]] = set()
    out = []
    for overrides in batch:
        rest = tuple(o for o in overrides if not o.startswith(SHARD))
        if rest not in seen:
            seen.add(rest)
            out.append(overrides)
    return out


class ShardSweeper(BasicSweeper):
    def sweep(self, arguments: list[str]) -> Any:
        from mwt.runner.app import invalid
        from mwt.runner.plan import PlanError

        assert self.config is not None
        shards = self.config.runner.shards
        if not isinstance(shards, int) or shards < 1:
            # the shard sweep range(runner.shards) would be empty: no job, exit 0
            msg = f"runner.shard=0, runner.shards={shards}: need 0 <= shard < shards"
            raise invalid(PlanError(msg))
        return super().sweep(arguments)

    def validate_batch_is_legal(self, batch: Sequence[Sequence[str]]) -> None:
        from mwt.runner.app import INVALID, invalid
        from mwt.runner.study import check_study

        assert self.config is not None and self.hydra_context is not None
        loader = self.hydra_context.config_loader
        for overrides in distinct_jobs(batch):
            cfg = loader.load_sweep_config(self.config, list(overrides))
            with open_dict(cfg):
                del cfg["hydra"]  # what the job's task sees (hydra.core.utils.run_job)
            try:
                check_study(cfg)
            except INVALID as e:
                raise invalid(e) from None
