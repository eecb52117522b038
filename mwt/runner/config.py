"""Structured configs of the Hydra app (``conf/``), registered in Hydra's ConfigStore.

The root schema :class:`StudyConf` types every top-level field, so a wrong
name or type fails when Hydra composes the config, before any run starts.
The solver schemas are generated from the solver registry: each solver's
parameter dataclass (derived from its declaration, :mod:`mwt.solvers.params`)
becomes ``solver/<name>_schema``, the base of ``conf/solver/<name>.yaml``,
which lists only what differs from the declared defaults (nothing, for the
solvers shipped). Ranges are checked afterwards against the declaration
(:meth:`mwt.solvers.SolverSpec.make_params`, called by :mod:`mwt.runner.plan`).
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from hydra.core.config_store import ConfigStore

#: The config tree shipped with the package's source checkout.
CONF_DIR = Path(__file__).resolve().parents[2] / "conf"

#: Instance source kinds understood by :mod:`mwt.runner.instances`.
INSTANCE_KINDS = ("uniform", "normal", "clustered", "levcopoulos", "file", "collection", "list")


@dataclass
class InstanceConf:
    """Where a study's instances come from (``conf/instance/<kind>.yaml``).

    ``n`` and ``seed`` may be an int or a list (one instance per combination)
    for the generators; for ``collection`` they filter by size. ``params``
    holds extra generator arguments (``lo``, ``hi``, ``sigma``, ...).
    ``kind: list`` takes the union of ``items``, each an instance config.
    """

    kind: str = "uniform"
    n: Any = None
    seed: Any = None
    params: dict[str, Any] = field(default_factory=dict)
    name: str = "LD"
    ids: Optional[list[str]] = None  # noqa: UP045 (OmegaConf needs Optional)
    path: Any = None
    dedupe: bool = False
    items: list[Any] = field(default_factory=list)


@dataclass
class RunnerConf:
    """How the study executes (not part of any run's key)."""

    #: rerun runs whose record exists
    force: bool = False
    #: rerun runs recorded as failed (default); false skips them too
    retry_failed: bool = True
    #: this process runs the plan's runs i with i % shards == shard
    shard: int = 0
    shards: int = 1
    #: when this shard's runs are done, take over the other shards' unstarted runs
    steal: bool = True
    #: show a progress bar over the runs
    progress: bool = True
    #: fsync every record before the rename (power-loss safety; slower)
    fsync: bool = False
    #: plan and validate only; print the counts and run nothing
    dry_run: bool = False
    #: stored runs made by another solver version: error (stop, the default),
    #: rerun them, or keep them
    stale: str = "error"


@dataclass
class PartConf:
    """One part of a study; fields left at None inherit the top-level value."""

    instance: Optional[InstanceConf] = None  # noqa: UP045
    solver: dict[str, Any] = field(default_factory=dict)
    grid: Optional[dict[str, list[Any]]] = None  # noqa: UP045
    repeats: Optional[int] = None  # noqa: UP045
    seeds: Optional[list[int]] = None  # noqa: UP045


@dataclass
class StudyConf:
    """The root config (``conf/config.yaml``).

    A study is instances x solver settings x seeds. ``grid`` maps solver
    parameter names to value lists (their Cartesian product); ``parts``
    (optional) is a union of such studies, e.g. the GA paper's population
    sweep and C sweep. Seeds are ``seeds`` when given, else
    ``seed0 .. seed0 + repeats - 1``; deterministic solvers run once.
    """

    name: str = "default"
    base: str = "experiments"
    weight: str = "euclidean"
    repeats: int = 1
    seed0: int = 0
    seeds: Optional[list[int]] = None  # noqa: UP045
    instance: InstanceConf = field(default_factory=InstanceConf)
    solver: Any = None
    grid: dict[str, list[Any]] = field(default_factory=dict)
    parts: dict[str, PartConf] = field(default_factory=dict)
    runner: RunnerConf = field(default_factory=RunnerConf)


_OMEGACONF_SCALARS = (int, float, bool, str)


def _omegaconf_type(tp: Any) -> Any:
    """The annotation itself if OmegaConf can type-check it, else ``Any``."""
    if tp in _OMEGACONF_SCALARS:
        return tp
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        rest = [a for a in args if a is not type(None)]
        if len(rest) == 1 and rest[0] in _OMEGACONF_SCALARS and len(args) == 2:
            return Optional[rest[0]]  # noqa: UP045
    if origin is list and len(args) == 1 and args[0] in _OMEGACONF_SCALARS:
        return list[args[0]]
    return Any


@functools.cache
def solver_schema(name: str, params_type: type) -> type:
    """A dataclass with ``name`` plus every field of ``params_type`` (same defaults).

    One class per solver and process (cached), a module attribute, so that
    configs typed by it pickle by reference: the jobs of a forked joblib pool
    send their config back to the launching process.
    """
    try:
        hints = typing.get_type_hints(params_type)
    except (NameError, TypeError):  # unresolvable annotations: fields stay untyped (Any)
        hints = {}
    fields: list[tuple[str, Any, Any]] = [("name", str, field(default=name))]
    for f in dataclasses.fields(params_type):
        if f.default is not dataclasses.MISSING:
            default = field(default=f.default)
        elif f.default_factory is not dataclasses.MISSING:
            default = field(default_factory=f.default_factory)
        else:
            default = field(default=None)
        fields.append((f.name, _omegaconf_type(hints.get(f.name, Any)), default))
    cls_name = "".join(p.capitalize() for p in name.split("_")) + "SolverConf"
    cls = dataclasses.make_dataclass(cls_name, fields)
    cls.__module__ = __name__
    globals()[cls_name] = cls
    return cls


def register_configs() -> None:
    """Register the root schema and one schema per registered solver."""
    from mwt.solvers.registry import SOLVERS, _load_builtin

    _load_builtin()
    cs = ConfigStore.instance()
    cs.store(name="study_schema", node=StudyConf)
    for name, spec in SOLVERS.items():
        cs.store(group="solver", name=f"{name}_schema", node=solver_schema(name, spec.params_type))


def __getattr__(attr: str) -> type:
    """The solver schemas (``AcoSolverConf``, ...) on first access, for unpickling
    a config in a fresh process (loky, submitit) before anything registered them."""
    if attr.endswith("SolverConf"):
        from mwt.solvers.registry import SOLVERS, _load_builtin

        _load_builtin()
        for name, spec in SOLVERS.items():
            solver_schema(name, spec.params_type)
        if attr in globals():
            return globals()[attr]
    raise AttributeError(f"module {__name__!r} has no attribute {attr!r}")
