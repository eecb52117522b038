"""Hydra's basic sweeper, checking each distinct job config once.

Before launching a batch, Hydra's sweeper composes every job's config to catch
a bad override early: 0.1 s per job, so a 64-task SLURM array spent 6 s
composing 64 configs that differ only in ``runner.shard``. This sweeper
composes one job per distinct set of overrides, ``runner.shard`` aside: the
shard is an int whose range the plan checks (``0 <= shard < shards``), and
every job still composes its own config where it runs.
"""

from __future__ import annotations

from collections.abc import Sequence

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper

SHARD = "runner.shard="


class ShardSweeper(BasicSweeper):
    def validate_batch_is_legal(self, batch: Sequence[Sequence[str]]) -> None:
        seen: set[tuple[str, ...]] = set()
        distinct = []
        for overrides in batch:
            rest = tuple(o for o in overrides if not o.startswith(SHARD))
            if rest not in seen:
                seen.add(rest)
                distinct.append(overrides)
        super().validate_batch_is_legal(distinct)
