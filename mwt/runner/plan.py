"""Expand a composed study config into its runs, each with a deterministic key.

A study is the union of its parts; a part is instances x grid settings x
seeds. Planning validates everything a run needs (solver name, parameter
types and ranges against the solver's declaration, weight, instances) so a
bad study fails before it starts.
The order is deterministic: instance (in order of first appearance), part,
grid setting, seed, so that the runs of one instance are adjacent (the
solver's per-instance precomputation is reused) and shard ``i`` of ``k`` is
the same on every machine.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from mwt.instances.base import Instance
from mwt.runner.config import solver_schema
from mwt.runner.instances import resolve_instances
from mwt.solvers import WEIGHTS, get_solver
from mwt.store.records import setting_keys


class PlanError(ValueError):
    """A study config that cannot run; the message names the field."""


@dataclass(frozen=True)
class Run:
    """One solver call of a study."""

    key: str
    index: int
    part: str
    instance: Instance
    solver: str
    params: dict[str, Any]
    seed: int | None
    weight: str


@dataclass(frozen=True)
class Plan:
    experiment: str
    runs: list[Run]
    n_instances: int

    def shard(self, index: int, count: int) -> list[Run]:
        """The runs of shard ``index`` of ``count`` (round robin over the plan order)."""
        if count < 1 or not 0 <= index < count:
            raise PlanError(
                f"runner.shard={index}, runner.shards={count}: need 0 <= shard < shards"
            )
        return self.runs[index::count]


def _seeds(repeats: Any, seed0: int, seeds: Any, where: str) -> list[int]:
    if seeds is not None:
        out = list(seeds)
        if not out or any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in out):
            raise PlanError(f"{where}seeds: expected a non-empty list of integers >= 0")
        return out
    if not isinstance(repeats, int) or repeats < 1:
        raise PlanError(f"{where}repeats: {repeats!r} is out of range (allowed: >= 1)")
    if seed0 < 0:
        raise PlanError(f"{where}seed0: {seed0} is out of range (allowed: >= 0)")
    return list(range(seed0, seed0 + repeats))


def _settings(
    solver_conf: Mapping[str, Any], grid: Mapping[str, Any], weight: str, where: str
) -> list[dict]:
    """Each grid combination's fully resolved parameters: typed by the solver's
    schema, checked against its declaration (once, here), as the run's key and
    record hold them (``SolverSpec.run_params``)."""
    name = solver_conf.get("name")
    try:
        spec = get_solver(str(name))
    except ValueError as e:
        raise PlanError(f"solver.name: {e}") from None
    schema = OmegaConf.structured(solver_schema(spec.name, spec.params_type))
    keys = list(grid)
    for k in keys:
        values = grid[k]
        if not isinstance(values, list | tuple) or not values:
            raise PlanError(f"{where}grid.{k}: expected a non-empty list of values")
    out = []
    for combo in itertools.product(*(grid[k] for k in keys)):
        overrides = dict(zip(keys, combo, strict=True))
        try:
            merged = OmegaConf.merge(schema, dict(solver_conf), overrides)
        except OmegaConfBaseException as e:
            raise PlanError(
                f"{where}solver {spec.name}: {e.msg}  (full_key: {e.full_key})"
            ) from None
        values = OmegaConf.to_container(merged)
        assert isinstance(values, dict)
        values.pop("name")
        shown = f" (grid {overrides})" if overrides else ""
        try:
            params = spec.make_params(weight=weight, where=f"{where}solver.", **values)
        except (ValueError, TypeError) as e:
            raise PlanError(f"{e}{shown}") from None
        out.append(
            {
                "solver": spec.name,
                "stochastic": spec.stochastic,
                "params": spec.run_params(params),
            }
        )
    return out


def _check_points(inst: Instance, where: str) -> None:
    from mwt import _core

    try:
        _core.check_points(inst.points)
    except ValueError as e:
        raise PlanError(f"{where}: instance {inst.id!r}: {e}") from None


def build_plan(cfg: DictConfig | Mapping[str, Any]) -> Plan:
    """Every run of the study ``cfg`` (the composed root config), deduplicated by key."""
    c = OmegaConf.to_container(cfg, resolve=True) if isinstance(cfg, DictConfig) else dict(cfg)
    assert isinstance(c, dict)
    weight = c.get("weight")
    if weight not in WEIGHTS:
        raise PlanError(f"weight: unknown weight {weight!r}; choose one of {', '.join(WEIGHTS)}")
    if not isinstance(c.get("solver"), dict):
        raise PlanError("solver: no solver chosen; add solver=<name> (e.g. solver=greedy)")
    parts = c.get("parts") or {"main": {}}
    runs: list[Run] = []
    seen: set[str] = set()
    instance_cache: dict[str, list[Instance]] = {}
    all_instances: set[str] = set()
    for part_name, part in parts.items():
        where = "" if part_name == "main" and not c.get("parts") else f"parts.{part_name}."
        inst_conf = part.get("instance") or c["instance"]
        cache_key = repr(sorted(inst_conf.items()))
        if cache_key not in instance_cache:
            loaded = resolve_instances(inst_conf, f"{where}instance")
            for inst in loaded:
                _check_points(inst, f"{where}instance")
            instance_cache[cache_key] = loaded
        instances = instance_cache[cache_key]
        part_solver = part.get("solver") or {}
        if part_solver.get("name", c["solver"].get("name")) != c["solver"].get("name"):
            solver_conf = dict(part_solver)  # another solver: inherit none of the params
        else:
            solver_conf = {**c["solver"], **part_solver}
        grid = part.get("grid")
        grid = c.get("grid") or {} if grid is None else grid
        settings = _settings(solver_conf, grid, weight, where)
        keys = [
            setting_keys(solver=s["solver"], params=s["params"], weight=weight) for s in settings
        ]
        repeats = part.get("repeats") or c.get("repeats")
        seeds_given = part.get("seeds") if part.get("seeds") is not None else c.get("seeds")
        seeds = _seeds(repeats, int(c.get("seed0", 0)), seeds_given, where)
        for inst in instances:
            all_instances.add(inst.sha256)
            sha = inst.sha256
            for s, setting_key in zip(settings, keys, strict=True):
                for seed in seeds if s["stochastic"] else [None]:
                    key = setting_key(sha, seed)
                    if key in seen:
                        continue
                    seen.add(key)
                    runs.append(
                        Run(key, len(runs), part_name, inst, s["solver"], s["params"], seed, weight)
                    )
    # Instance-major order across parts (stable): a process meets each instance once.
    first: dict[str, int] = {}
    for r in runs:
        first.setdefault(r.instance.sha256, len(first))
    runs.sort(key=lambda r: first[r.instance.sha256])
    runs = [dataclasses.replace(r, index=i) for i, r in enumerate(runs)]
    return Plan(experiment=str(c.get("name")), runs=runs, n_instances=len(all_instances))
