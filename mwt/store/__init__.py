"""The results store: one atomic JSON record per run (a file, or a line of a
writer's segment), loaded into pandas in one call."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

from mwt.store.configs import study_configs
from mwt.store.files import CorruptRecord, DiskFullError, RunStore, StoreError, experiments_base
from mwt.store.records import SCHEMA_VERSION, SchemaError, migrate, run_key

if TYPE_CHECKING:
    import pandas as pd


def load_runs(
    name: str,
    *,
    base: str | os.PathLike[str] | None = None,
    status: str | None = None,
) -> pd.DataFrame:
    """All run records of experiment ``name`` as a DataFrame, one row per run.

    Args:
        name: the experiment (folder ``<base>/<name>/``).
        base: the experiments folder; default ``$MWT_EXPERIMENTS`` or ``./experiments``.
        status: keep only ``"ok"`` or ``"failed"`` runs; default all.

    Columns are the record fields (see ``docs/runner.md``) plus one
    ``param.<name>`` column per solver parameter. ``edges`` holds an
    ``int32[m, 2]`` array and ``trace`` a dict of numpy arrays. Older record
    schemas are migrated; a record of a schema this mwt cannot read raises
    :class:`StoreError` naming the file. A corrupt record (truncated, empty,
    not its file's key; a segment line that is not a record) is skipped with
    a warning naming it (a line: its segment and byte offset); a rerun of the
    study moves it to ``quarantine/`` (a line: copies it) and redoes the run.
    Records are read from the record files and from the segments of tuning
    workers (``runs/segments/``), one per run: the later of a run's records.
    """
    import pandas as pd

    store = RunStore.for_experiment(name, base)
    if not store.root.is_dir():
        raise StoreError(
            f"no experiment {name!r} under {store.root.parent}/ "
            f"(run `mwt run +experiment={name}` first, or pass base=...)"
        )
    rows = [_row(r) for r in store.records(skip_corrupt=True)]
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    if status is not None:
        df = df[df["status"] == status].reset_index(drop=True)
    return df


def _row(rec: dict[str, Any]) -> dict[str, Any]:
    import numpy as np

    row = dict(rec)
    edges = rec.get("edges")
    row["edges"] = np.asarray([] if edges is None else edges, dtype=np.int32).reshape(-1, 2)
    row["trace"] = {k: np.asarray(v) for k, v in (rec.get("trace") or {}).items()}
    for k, v in (rec.get("params") or {}).items():
        row[f"param.{k}"] = v
    return row


__all__ = [
    "CorruptRecord",
    "DiskFullError",
    "RunStore",
    "SCHEMA_VERSION",
    "SchemaError",
    "StoreError",
    "experiments_base",
    "load_runs",
    "migrate",
    "run_key",
    "study_configs",
]
