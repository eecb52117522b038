"""Structured configs of the Hydra app (``conf/``), registered in Hydra's ConfigStore.

The root schema :class:`StudyConf` types every top-level field, so a wrong
name or type fails when Hydra composes the config, before any run starts.
The instance schemas come from the instance-kind registry (``mwt.instances.kinds``):
each generator's parameters become ``instance/<kind>_schema`` (``kind``, ``n``,
``seed`` and a typed ``params``), and the sources ``collection``, ``file`` and
``list`` have their own (:class:`CollectionConf`, ...). Planning checks every
instance config, also those inside ``parts`` and ``items``, against its kind's schema.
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
import inspect
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

#: The config tree shipped with the package's source checkout.
CONF_DIR = Path(__file__).resolve().parents[2] / "conf"

# --- instance configs: one schema per kind -------------------------------------------


@dataclass
class CollectionConf:
    """``instance=collection``: instances of a committed collection (``instances/``).

    ``n`` filters by size (an int or a list); ``ids`` keeps instance numbers or full
    ids. Duplicate points are handled as the collection's manifest documents.
    """

    kind: str = "collection"
    name: str = "LD"
    n: Any = None
    ids: Optional[list[str]] = None  # noqa: UP045 (OmegaConf needs Optional)


@dataclass
class FileConf:
    """``instance=file``: point files (text, CSV, TSPLIB ``.tsp``, JSON); ``path`` may be
    a list. ``dedupe`` drops repeated points (keeping the first) instead of failing."""

    kind: str = "file"
    path: Any = None
    dedupe: bool = False


@dataclass
class ListConf:
    """``instance=list``: the union of ``items``, each an instance config of any kind
    (``kind`` defaults to ``uniform``)."""

    kind: str = "list"
    items: list[Any] = field(default_factory=list)


#: The instance sources that are not generators, with their schemas.
SOURCE_SCHEMAS: dict[str, type] = {"collection": CollectionConf, "file": FileConf, "list": ListConf}


def instance_kinds() -> tuple[str, ...]:
    """Every kind an instance config may name: the registered generators, then the sources."""
    from mwt.instances.kinds import KIND_SPECS

    return (*KIND_SPECS, *SOURCE_SCHEMAS)


def _camel(name: str) -> str:
    return "".join(p.capitalize() for p in name.split("_"))


@functools.cache
def generator_schema(kind: str) -> type:
    """The schema of ``instance=<kind>`` for a registered generator: ``kind``, ``n`` and
    ``seed`` (an int or a list each) and ``params``, a dataclass of the generator's own
    parameters (types and defaults from its signature).

    One class per kind and process (cached), a module attribute, so configs typed by it
    pickle by reference (see :func:`solver_schema`).
    """
    from mwt.instances.kinds import get_kind

    spec = get_kind(kind)
    try:
        hints = typing.get_type_hints(spec.generate)
    except (NameError, TypeError):  # unresolvable annotations: fields stay untyped (Any)
        hints = {}
    param_fields: list[tuple[str, Any, Any]] = []
    for p in spec.params:
        default = MISSING if p.default is inspect.Parameter.empty else p.default
        tp = _omegaconf_type(hints.get(p.name, Any))
        param_fields.append((p.name, tp, field(default=default)))
    params_cls = _module_dataclass(f"{_camel(kind)}InstanceParams", param_fields)
    conf_fields: list[tuple[str, Any, Any]] = [
        ("kind", str, field(default=kind)),
        ("n", Any, field(default=None)),
        ("seed", Any, field(default=None)),
        ("params", params_cls, field(default_factory=params_cls)),
    ]
    return _module_dataclass(f"{_camel(kind)}InstanceConf", conf_fields)


def instance_schema(kind: str) -> type:
    """The schema of ``instance=<kind>``; ValueError naming the kinds for an unknown one."""
    if kind in SOURCE_SCHEMAS:
        return SOURCE_SCHEMAS[kind]
    from mwt.instances.kinds import KIND_SPECS

    if kind not in KIND_SPECS:
        raise ValueError(f"unknown kind {kind!r}; choose one of {', '.join(instance_kinds())}")
    return generator_schema(kind)


def _module_dataclass(cls_name: str, fields: list[tuple[str, Any, Any]]) -> type:
    cls = dataclasses.make_dataclass(cls_name, fields)
    cls.__module__ = __name__
    globals()[cls_name] = cls
    return cls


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
    #: per-instance precomputations each solver keeps per process (the ACO's start and
    #: candidate edges, ~0.3 MB at n = 160); null: the solver's default (ACO: 8).
    #: Changes no result, only memory and time
    instance_cache: Optional[int] = None  # noqa: UP045


@dataclass
class PartConf:
    """One part of a study; fields left at None inherit the top-level value."""

    instance: Any = None  # an instance config of any kind (checked when planning)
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
    #: typed by the chosen ``conf/instance/<kind>.yaml``'s schema (instance/<kind>_schema)
    instance: Any = None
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
    """Register the root schema, one schema per registered solver and one per instance kind."""
    from mwt.solvers.registry import SOLVERS, _load_builtin

    _load_builtin()
    cs = ConfigStore.instance()
    cs.store(name="study_schema", node=StudyConf)
    for name, spec in SOLVERS.items():
        cs.store(group="solver", name=f"{name}_schema", node=solver_schema(name, spec.params_type))
    for kind in instance_kinds():
        cs.store(group="instance", name=f"{kind}_schema", node=instance_schema(kind))


def __getattr__(attr: str) -> type:
    """The solver schemas (``AcoSolverConf``, ...) on first access, for unpickling
    a config in a fresh process (loky, submitit) before anything registered them."""
    if attr.endswith(("InstanceConf", "InstanceParams")):
        for kind in instance_kinds():
            if kind not in SOURCE_SCHEMAS:
                generator_schema(kind)
        if attr in globals():
            return globals()[attr]
    if attr.endswith("SolverConf"):
        from mwt.solvers.registry import SOLVERS, _load_builtin

        _load_builtin()
        for name, spec in SOLVERS.items():
            solver_schema(name, spec.params_type)
        if attr in globals():
            return globals()[attr]
    raise AttributeError(f"module {__name__!r} has no attribute {attr!r}")
