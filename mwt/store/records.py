"""The run record: its schema version, its key, and migration of older records.

A record is a flat JSON object, one per run. ``SCHEMA_VERSION`` is bumped
whenever a field changes meaning or is renamed; :func:`migrate` upgrades an
older record in memory (the file on disk is left as it is) or raises
:class:`SchemaError` saying what to do.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from typing import Any

#: Version of the record layout written by this package. A layout change bumps
#: it and adds a step to :data:`MIGRATIONS`; it is not part of the run key.
SCHEMA_VERSION = 2

#: Version of the run identity (what :func:`run_key` hashes). Bumped only when
#: the meaning of a key's inputs changes, which orphans every stored record.
KEY_VERSION = 1

#: Fields every current record carries (more may be present).
REQUIRED_FIELDS = (
    "schema",
    "key",
    "experiment",
    "part",
    "status",
    "error",
    "instance_id",
    "instance_sha256",
    "n",
    "solver",
    "solver_version",
    "params",
    "seed",
    "weight",
    "best_weight",
    "trace",
    "evaluations",
    "solver_seconds",
    "wall_seconds",
    "cpu_seconds",
    "valid",
    "problems",
    "edges",
    "info",
    "mwt_version",
    "git_commit",
    "git_dirty",
    "python",
    "versions",
    "host",
    "pid",
    "start_time",
)

#: Fields that vary between two executions of the same run (times, machine).
VOLATILE_FIELDS = (
    "wall_seconds",
    "cpu_seconds",
    "solver_seconds",
    "host",
    "pid",
    "start_time",
    "git_commit",
    "git_dirty",
    "python",
    "versions",
)


#: Trace series that vary between executions of the same run.
VOLATILE_TRACE = ("seconds",)


def _volatile_info(name: str) -> bool:
    """Info entries that are timings: ``seconds`` and ``seconds_*`` (the exact solver's phases)."""
    return name == "seconds" or name.startswith("seconds_")


def stable_view(rec: dict[str, Any]) -> dict[str, Any]:
    """``rec`` without what varies between two executions of the same run
    (:data:`VOLATILE_FIELDS`, the experiment name, the trace's seconds, the
    info's timings)."""
    out = {k: v for k, v in rec.items() if k not in VOLATILE_FIELDS and k != "experiment"}
    trace = out.get("trace")
    if isinstance(trace, dict):
        out["trace"] = {k: v for k, v in trace.items() if k not in VOLATILE_TRACE}
    info = out.get("info")
    if isinstance(info, dict):
        out["info"] = {k: v for k, v in info.items() if not _volatile_info(k)}
    return out


class SchemaError(ValueError):
    """A record that this version of mwt cannot read."""


def run_key(
    *,
    instance_sha256: str,
    solver: str,
    params: dict[str, Any],
    seed: int | None,
    weight: str,
    key_version: int = KEY_VERSION,
) -> str:
    """The deterministic identity of a run: SHA-256 of its canonical JSON.

    It covers the instance's coordinates (sha256), the solver, the fully
    resolved parameters, the seed, the weight and :data:`KEY_VERSION` (under
    the field name ``schema``, which keys of schema-1 records hashed). The
    experiment name, the launcher, the record layout and the solver's code
    version are not part of it: records made by another solver version are
    found by their key and reported on resume (``runner.stale``).
    """
    ident = {
        "schema": key_version,
        "instance_sha256": instance_sha256,
        "solver": solver,
        "params": params,
        "seed": seed,
        "weight": weight,
    }
    text = json.dumps(ident, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


#: stand-ins for the per-run fields in :func:`setting_keys`' template
_SHA_SLOT = "\0mwt:instance_sha256\0"
_SEED_SLOT = "\0mwt:seed\0"


def setting_keys(
    *,
    solver: str,
    params: dict[str, Any],
    weight: str,
    key_version: int = KEY_VERSION,
) -> Callable[[str, int | None], str]:
    """The run keys of one setting: ``keys(instance_sha256, seed)`` is
    :func:`run_key` of those fields and this setting, whose JSON is made once
    (a study or a trial keys many instance x seed pairs of one setting).

    The canonical text is cut around two stand-ins for the per-run fields,
    which are then spelled by the same encoder ``json.dumps`` uses, so the
    text, hence the key, is the same byte for byte.
    """
    ident = {
        "schema": key_version,
        "instance_sha256": _SHA_SLOT,
        "solver": solver,
        "params": params,
        "seed": _SEED_SLOT,
        "weight": weight,
    }
    text = json.dumps(ident, sort_keys=True, separators=(",", ":"))
    sha_slot, seed_slot = json.dumps(_SHA_SLOT), json.dumps(_SEED_SLOT)
    if text.count(sha_slot) != 1 or text.count(seed_slot) != 1:  # a parameter value holds one

        def keyed(instance_sha256: str, seed: int | None) -> str:
            return run_key(
                instance_sha256=instance_sha256,
                solver=solver,
                params=params,
                seed=seed,
                weight=weight,
                key_version=key_version,
            )

        return keyed
    head, rest = text.split(sha_slot)
    mid, tail = rest.split(seed_slot)  # sorted: "instance_sha256" < "params" < ... < "seed"
    # json.dumps of a str is this function (ensure_ascii); a study has few seeds
    spell = json.encoder.encode_basestring_ascii
    seeds: dict[tuple[type, int | None], str] = {}

    def key(instance_sha256: str, seed: int | None) -> str:
        s = seeds.get((type(seed), seed))
        if s is None:
            s = seeds[(type(seed), seed)] = json.dumps(seed)
        text = f"{head}{spell(instance_sha256)}{mid}{s}{tail}"
        return hashlib.sha256(text.encode()).hexdigest()

    return key


#: ``MIGRATIONS[v]`` upgrades a record of version ``v`` to ``v + 1``. Schema 1 is the
#: first; when a field changes, bump :data:`SCHEMA_VERSION` and add the step here.
def _v1_to_v2(rec: dict[str, Any]) -> dict[str, Any]:
    """Schema 2: one trace/info vocabulary for every solver (mwt.solvers.protocol),
    ``solver_version`` and the environment fields.

    Schema-1 records predate solver versions (``solver_version`` None, so a
    resume reports them as made by another version) and carry no per-iteration
    ``seconds``; the GA's also no per-generation ``evaluations``.
    """
    import numpy as np

    out = dict(rec)
    trace = dict(rec.get("trace") or {})
    info = dict(rec.get("info") or {})
    stops = {"cycles": "iterations", "generations": "iterations", "target_weight": "target"}
    if rec.get("solver") == "aco" and "best" in trace:
        n = len(trace["best"])
        trace = {
            "iteration": np.arange(1, n + 1),
            "evaluations": trace.get("evaluations"),
            "best": trace["best"],
            "iteration_best": trace.get("iteration_best"),
        }
        trace = {k: v for k, v in trace.items() if v is not None}
        if "cycles_done" in info:
            info["iterations"] = info.pop("cycles_done")
        if "best_cycle" in info:
            info["best_iteration"] = info.pop("best_cycle")
    elif rec.get("solver") == "ga" and "best_weight" in trace:
        best = np.asarray(trace["best_weight"], dtype=float)
        trace = {
            "iteration": np.arange(len(best)),
            "best": np.minimum.accumulate(best) if len(best) else best,
            "population_mean": trace.get("mean_weight"),
            "population_worst": trace.get("worst_weight"),
            "crossovers": trace.get("crossovers"),
            "mutations": trace.get("mutations"),
        }
        trace = {k: v for k, v in trace.items() if v is not None}
        if "generations" in info:
            info["iterations"] = info.pop("generations")
        if "stop" in info:
            info["stop_reason"] = info.pop("stop")
    if "stop_reason" in info:
        info["stop_reason"] = stops.get(info["stop_reason"], info["stop_reason"])
    out["trace"] = trace
    out["info"] = info
    out.setdefault("solver_version", None)
    for f in ("git_dirty", "python", "versions"):
        out.setdefault(f, None)
    out["schema"] = 2
    return out


MIGRATIONS: dict[int, Callable[[dict[str, Any]], dict[str, Any]]] = {1: _v1_to_v2}


def migrate(rec: dict[str, Any], *, where: str = "record") -> dict[str, Any]:
    """Return ``rec`` upgraded to :data:`SCHEMA_VERSION`.

    Raises:
        SchemaError: the record has no schema field, a newer schema than this
            package knows, or an old one with no migration path.
    """
    version = rec.get("schema")
    if not isinstance(version, int):
        raise SchemaError(f"{where}: no integer 'schema' field; not an mwt run record")
    if version > SCHEMA_VERSION:
        raise SchemaError(
            f"{where}: record schema {version} is newer than this mwt ({SCHEMA_VERSION}); "
            "upgrade mwt to read it"
        )
    while version < SCHEMA_VERSION:
        step = MIGRATIONS.get(version)
        if step is None:
            raise SchemaError(
                f"{where}: record schema {version} cannot be migrated to {SCHEMA_VERSION}; "
                "rerun the study with --force (or `runner.force=true`) to rewrite it"
            )
        rec = step(rec)
        version = rec["schema"]
    return rec
