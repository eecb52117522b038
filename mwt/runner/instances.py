"""Turn an instance config (``conf/instance/``) into the study's instances.

Every instance config, at the top level, in ``parts`` or among a list's ``items``,
is checked against its kind's schema (:func:`mwt.runner.config.instance_schema`:
a registered generator's, or a source's) and resolved here. Every instance is
loaded or generated while the study is planned, before any run starts, so an
unknown kind, parameter or id, or a missing or malformed file, fails the whole
study with a message naming it, and leaves no record behind.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from mwt.instances.base import Instance


class InstanceConfigError(ValueError):
    """An instance config that names nothing loadable."""


def _as_list(value: Any, what: str) -> list[Any]:
    if value is None:
        return []
    if isinstance(value, list | tuple):
        return list(value)
    if isinstance(value, str | int | float):
        return [value]
    raise InstanceConfigError(f"{what}: expected a value or a list, got {value!r}")


def _ints(value: Any, what: str, *, minimum: int) -> list[int]:
    out = []
    for v in _as_list(value, what):
        if isinstance(v, bool) or not isinstance(v, int):
            raise InstanceConfigError(f"{what}: expected integers, got {v!r}")
        if v < minimum:
            raise InstanceConfigError(f"{what}: {v} is out of range (allowed: >= {minimum})")
        out.append(v)
    return out


#: The defaults of the one instance class of mwt before per-kind schemas (but its
#: ``name: LD``, which a generator's config must not carry).
_LEGACY_UNSET: dict[str, Any] = {
    "n": None,
    "seed": None,
    "params": {},
    "ids": None,
    "path": None,
    "dedupe": False,
    "items": [],
}


def checked_instance_conf(conf: Mapping[str, Any], where: str = "instance") -> dict[str, Any]:
    """``conf`` merged onto its kind's schema (defaults filled in, names and types
    checked), as a plain dict; InstanceConfigError naming the field otherwise."""
    from mwt.runner.config import instance_kinds, instance_schema

    kind = conf.get("kind")
    try:
        schema = instance_schema(str(kind))
    except ValueError:
        raise InstanceConfigError(
            f"{where}.kind: unknown kind {kind!r}; choose one of {', '.join(instance_kinds())}"
        ) from None
    # Configs stored by mwt before the per-kind schemas (schema-1 studies) carry
    # every kind's fields at the old single class's defaults: those mean "not set".
    fields = {f.name for f in dataclasses.fields(schema)}
    conf = {k: v for k, v in conf.items() if k in fields or _LEGACY_UNSET.get(k, ...) != v}
    try:
        merged = OmegaConf.merge(OmegaConf.structured(schema), dict(conf))
    except OmegaConfBaseException as e:
        key = getattr(e, "full_key", None) or getattr(e, "key", None) or ""
        msg = str(getattr(e, "msg", e)).split("\n", 1)[0]
        if "not in" in msg:  # an unknown field
            allowed = [f.name for f in dataclasses.fields(schema)]
            msg = f"not a field of instance kind {kind!r}; allowed: {', '.join(allowed)}"
        raise InstanceConfigError(f"{where}.{key}: {msg}" if key else f"{where}: {msg}") from None
    out = OmegaConf.to_container(merged, resolve=True)
    assert isinstance(out, dict)
    return out


def resolve_instances(conf: Mapping[str, Any], where: str = "instance") -> list[Instance]:
    """The instances named by ``conf`` (a plain dict: an instance config of any kind)."""
    checked = checked_instance_conf(conf, where)
    kind = checked["kind"]
    resolver = _SOURCES.get(kind, _generate)
    try:
        return resolver(checked, where)
    except InstanceConfigError:
        raise
    except (ValueError, OSError, KeyError) as e:
        raise InstanceConfigError(f"{where} ({kind}): {e}") from None


def _generate(conf: dict[str, Any], where: str) -> list[Instance]:
    from mwt.instances.kinds import get_kind

    spec = get_kind(conf["kind"])
    sizes = _ints(conf.get("n"), f"{where}.n", minimum=3)
    if not sizes:
        raise InstanceConfigError(f"{where}.n: give the number of points")
    params = dict(conf.get("params") or {})
    seeds: list[int | None] = list(_ints(conf.get("seed"), f"{where}.seed", minimum=0))
    if not spec.seeded and seeds:
        raise InstanceConfigError(f"{where}.seed: instance kind {spec.name!r} takes no seed")
    if not seeds:
        seeds = [0] if spec.seed_required else [None]
    out = []
    for n, s in itertools.product(sizes, seeds):
        out.append(spec.make(n=n, **params) if s is None else spec.make(n=n, seed=s, **params))
    return out


def _list(conf: dict[str, Any], where: str) -> list[Instance]:
    out: list[Instance] = []
    for i, item in enumerate(conf.get("items") or []):
        if not isinstance(item, Mapping):
            raise InstanceConfigError(f"{where}.items[{i}]: expected an instance config")
        out.extend(resolve_instances({"kind": "uniform", **item}, f"{where}.items[{i}]"))
    if not out:
        raise InstanceConfigError(f"{where}: kind 'list' with no items")
    return out


def _collection(conf: dict[str, Any], where: str) -> list[Instance]:
    from mwt.instances.collection import load_collection

    ids = _as_list(conf.get("ids"), f"{where}.ids") or None
    if ids is not None:  # "2" (a typed str from the config) means instance number 2
        ids = [int(i) if str(i).isdigit() else str(i) for i in ids]
    sizes = _ints(conf.get("n"), f"{where}.n", minimum=3) or None
    name = conf.get("name")
    if not name:
        raise InstanceConfigError(f"{where}.name: give the collection name (e.g. LD)")
    found: list[Instance] = []
    for n in sizes or [None]:
        found.extend(load_collection(name, ids=ids, n=n))
    if ids is not None:
        have = {inst.id for inst in found}
        missing = [i for i in ids if isinstance(i, str) and i not in have]
        if missing:
            raise InstanceConfigError(
                f"{where}.ids: unknown instance id(s) {', '.join(missing)} in collection {name!r}"
            )
    if not found:
        raise InstanceConfigError(f"{where}: collection {name!r} has no instance matching it")
    return found


def _files(conf: dict[str, Any], where: str) -> list[Instance]:
    from mwt.instances.io import read_instance

    paths = [str(p) for p in _as_list(conf.get("path"), f"{where}.path")]
    if not paths:
        raise InstanceConfigError(f"{where}.path: give one file or a list of files")
    out = []
    for p in paths:
        if not Path(p).is_file():
            raise InstanceConfigError(f"{where}.path: no such file {p}")
        out.append(read_instance(p, dedupe=bool(conf.get("dedupe", False))))
    return out


#: The non-generator sources (their schemas: ``mwt.runner.config.SOURCE_SCHEMAS``).
_SOURCES: dict[str, Callable[[dict[str, Any], str], list[Instance]]] = {
    "collection": _collection,
    "file": _files,
    "list": _list,
}
