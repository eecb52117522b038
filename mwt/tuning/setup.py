"""Check a composed tune config and turn it into a :class:`TuneSetup`.

Everything that can be wrong with a config is found here, before the first
trial: the solver and its fixed parameters, the budget, the search space
against the solver's declaration, the instances and seeds, the objective,
the sampler and pruner (built once with their options), the storage URL, the
enqueued settings and, with ``validate``, the held-out instances and the
compared settings.
"""

from __future__ import annotations

import json
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import MissingMandatoryValue, OmegaConfBaseException

from mwt.instances.base import Instance
from mwt.runner.config import solver_schema
from mwt.runner.instances import InstanceConfigError
from mwt.runner.plan import PlanError, Run, build_plan
from mwt.solvers import WEIGHTS
from mwt.store.records import setting_keys
from mwt.tuning.samplers import make_pruner, make_sampler
from mwt.tuning.space import (
    SearchSpace,
    SolverParams,
    TuneConfigError,
    build_space,
    solver_params,
)
from mwt.tuning.storage import StorageTarget, resolve

REFERENCES = ("optimum", "delaunay")
MODES = ("tune", "validate")


@dataclass
class TuneSetup:
    """A checked tuning study: what every worker needs (see :func:`prepare`)."""

    name: str
    base: Path
    weight: str
    solver: SolverParams
    #: the fixed solver parameters with the budget applied (and ``name``)
    solver_conf: dict[str, Any]
    budget: dict[str, Any]
    space: SearchSpace
    enqueue: list[dict[str, Any]]
    instance_conf: dict[str, Any]
    seeds: dict[str, Any]
    instances: list[Instance]
    #: the (instance, seed) pairs of one trial, in the racing order
    pairs: list[tuple[Instance, int | None]]
    reference: str
    exact_time_limit: float | None
    sampler: dict[str, Any]
    pruner: dict[str, Any]
    storage: StorageTarget
    n_trials: int
    n_workers: int
    worker: int
    progress: bool
    #: ``instance_cache`` as given (None: :meth:`cache_size` decides)
    instance_cache: int | None
    mode: str
    validate: bool
    validation: dict[str, Any]
    outputs: dict[str, Any]
    #: the resolved config (plain containers), as handed to worker processes
    config: dict[str, Any] = field(repr=False, default_factory=dict)
    _fixed: dict[str, Any] | None = field(repr=False, default=None)

    @property
    def n_runs(self) -> int:
        return len(self.pairs)

    @property
    def cache_size(self) -> int | None:
        """How many per-instance precomputations a worker's solver keeps: the
        ``instance_cache`` given, else one per training instance (at least the
        solver's default), since a trial cycles over all of them; None for a
        solver without such a cache."""
        from mwt.solvers import get_solver

        cache = get_solver(self.solver.name).cache
        if cache is None:
            return None
        if self.instance_cache is not None:
            return self.instance_cache
        return max(len(self.instances), cache.default_size)

    @property
    def folder(self) -> Path:
        """``<base>/<name>/``: the run records, the SQLite study, the journal."""
        return self.base / self.name

    def study_config(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """The ``mwt run`` study config of one setting on the training instances."""
        return {
            "name": self.name,
            "base": str(self.base),
            "weight": self.weight,
            "instance": self.instance_conf,
            "solver": {**self.solver_conf, **params},
            "grid": {},
            "parts": {},
            **self.seeds,
        }

    def setting(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """The fully resolved parameters of the tuned values ``params``, as the
        runner's planner resolves a setting (the solver schema's types, then
        ``make_params``); the typed merge of the fixed part is done once.

        Raises:
            PlanError: the combination is not a valid setting of the solver.
        """
        from mwt.solvers import get_solver

        spec = get_solver(self.solver.name)
        if self._fixed is None:
            schema = OmegaConf.structured(solver_schema(spec.name, spec.params_type))
            try:
                merged = OmegaConf.merge(schema, self.solver_conf)
            except OmegaConfBaseException as e:
                raise PlanError(f"solver {spec.name}: {e.msg}  (full_key: {e.full_key})") from None
            fixed = OmegaConf.to_container(merged)
            assert isinstance(fixed, dict)
            fixed.pop("name")
            self._fixed = fixed
        values = dict(self._fixed)
        for k, v in params.items():  # the schema's coercion: an int given to a float field
            typed = self.solver.param_spec(k).type
            values[k] = float(v) if typed is float and type(v) is int else v
        try:
            return _run_params(spec, values, self.weight)
        except (ValueError, TypeError) as e:
            raise PlanError(f"solver {spec.name}: {e}") from None

    def runs(self, params: Mapping[str, Any]) -> list[Run]:
        """The runs of the setting ``params`` (tuned values), in the racing order.

        The keys are those ``mwt run`` gives the same setting (tests check it
        against the runner's planner), so a record is shared with any study
        that ran it. The order (:func:`racing_order`) is fixed and shared by
        all trials, so a pruner comparing two trials after k runs compares
        them on the same pairs.

        Raises:
            PlanError: the combination is not a valid setting of the solver.
        """
        resolved = self.setting(params)
        name, weight = self.solver.name, self.weight
        key = setting_keys(solver=name, params=resolved, weight=weight)
        return [
            Run(key(inst.sha256, seed), i, "tune", inst, name, resolved, seed, weight)
            for i, (inst, seed) in enumerate(self.pairs)
        ]

    def fingerprint(self) -> dict[str, Any]:
        """What makes two launches the same study (checked when a study is resumed)."""
        from mwt.solvers import get_solver

        return {
            "solver": self.solver_conf,
            "solver_version": get_solver(self.solver.name).fingerprint,
            "space": self.config.get("space"),
            "instances": [i.sha256 for i in self.instances],
            "seeds": self.seeds,
            "weight": self.weight,
            "reference": self.reference,
        }


def _run_params(spec: Any, values: dict[str, Any], weight: str) -> dict[str, Any]:
    """A run's resolved parameters as the planner makes them (its key and record):
    checked against the declaration, then without the parameters declared
    ``key_omit_default`` that sit at their default."""
    return dict(spec.run_params(spec.make_params(weight=weight, **values)))


def racing_order(per_instance: list[list[Run]]) -> list[tuple[Instance, int | None]]:
    """The (instance, seed) pairs of a trial in the order it runs them.

    The instances are interleaved by size (the first of each size, smallest
    size first, then the second of each size, ...), and round r runs the r-th
    seed on every instance. So after k runs every trial has been measured on
    the same k pairs, which cover the sizes as evenly as k allows.
    """
    by_size: dict[int, list[list[Run]]] = {}
    for runs in per_instance:
        by_size.setdefault(runs[0].instance.n, []).append(runs)
    groups = [by_size[n] for n in sorted(by_size)]
    mixed = [g[i] for i in range(max(map(len, groups))) for g in groups if i < len(g)]
    out: list[tuple[Instance, int | None]] = []
    for i in range(max(len(runs) for runs in mixed)):
        out.extend((runs[i].instance, runs[i].seed) for runs in mixed if i < len(runs))
    return out


def _container(cfg: DictConfig | Mapping[str, Any]) -> dict[str, Any]:
    if isinstance(cfg, DictConfig):
        try:
            out = OmegaConf.to_container(cfg, resolve=True, throw_on_missing=True)
        except MissingMandatoryValue as e:
            key = e.full_key or "name"
            hint = (
                " (choose a tuning config: +tune=<name>, see conf/tune/)" if key == "name" else ""
            )
            raise TuneConfigError(f"{key}: missing value{hint}") from None
        assert isinstance(out, dict)
        out.pop("hydra", None)
        return out
    return json.loads(json.dumps(dict(cfg)))


def _int(c: Mapping[str, Any], key: str, minimum: int) -> int:
    v = c.get(key)
    if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
        raise TuneConfigError(f"{key} = {v!r}: give an integer >= {minimum}")
    return v


def _cache_size(size: Any) -> int | None:
    from mwt.solvers.cache import check_size

    try:
        return None if size is None else check_size(size, "instance_cache")
    except ValueError as e:
        raise TuneConfigError(f"{e} (or null: one per training instance)") from None


def _seeds(c: Mapping[str, Any]) -> dict[str, Any]:
    return {"repeats": c.get("repeats"), "seed0": c.get("seed0", 0), "seeds": c.get("seeds")}


def _check_params(
    solver: SolverParams, values: Mapping[str, Any], where: str, *, tunable_only: bool = False
) -> dict[str, Any]:
    out = {}
    for k, v in values.items():
        try:
            p = solver.param_spec(str(k))
            p.check(float(v) if p.type is float and type(v) is int else v, where=f"{where}.")
        except ValueError as e:
            raise TuneConfigError(
                str(e) if str(e).startswith(where) else f"{where}.{k}: {e}"
            ) from None
        if tunable_only and not p.tunable:
            raise TuneConfigError(f"{where}.{k}: not a tunable parameter of {solver.name}")
        out[str(k)] = v
    return out


def prepare(cfg: DictConfig | Mapping[str, Any]) -> TuneSetup:
    """Check the composed tune config ``cfg``; nothing is run or written.

    Raises:
        TuneConfigError: the message names the field, the problem and the fix.
    """
    c = _container(cfg)
    name = c.get("name")
    if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
        raise TuneConfigError(f"name = {name!r}: give the study a plain folder name")
    mode = c.get("mode", "tune")
    if mode not in MODES:
        raise TuneConfigError(f"mode = {mode!r}: choose one of {', '.join(MODES)}")
    weight = c.get("weight")
    if weight not in WEIGHTS:
        raise TuneConfigError(f"weight = {weight!r}: choose one of {', '.join(WEIGHTS)}")
    solver_conf = c.get("solver")
    if not isinstance(solver_conf, dict) or "name" not in solver_conf:
        raise TuneConfigError("solver: no solver chosen; add solver=<name> (e.g. solver=aco)")
    solver = solver_params(str(solver_conf["name"]))
    budget = _check_params(solver, c.get("budget") or {}, "budget")
    space = build_space(solver, c.get("space") or {}, budget)
    # Parameters outside the space, and conditional ones in trials where they are
    # inactive, keep the solver config's value.
    merged = {**solver_conf, **budget}
    base = Path(str(c.get("base") or "experiments")).resolve()
    seeds = _seeds(c)
    reference = (c.get("objective") or {}).get("reference")
    if reference not in REFERENCES:
        raise TuneConfigError(
            f"objective.reference = {reference!r}: choose one of {', '.join(REFERENCES)}"
        )
    sampler_conf = dict(c.get("sampler") or {})
    pruner_conf = dict(c.get("pruner") or {})
    make_sampler(sampler_conf, space)  # built once: unknown names and options fail here
    make_pruner(pruner_conf)
    setup = TuneSetup(
        name=name,
        base=base,
        weight=str(weight),
        solver=solver,
        solver_conf=merged,
        budget=budget,
        space=space,
        enqueue=[
            space.check_setting(s, f"enqueue[{i}]") for i, s in enumerate(c.get("enqueue") or [])
        ],
        instance_conf=dict(c.get("instance") or {}),
        seeds=seeds,
        instances=[],
        pairs=[],
        reference=str(reference),
        exact_time_limit=(c.get("objective") or {}).get("exact_time_limit"),
        sampler=sampler_conf,
        pruner=pruner_conf,
        storage=resolve(c.get("storage") or {}, base, name),
        n_trials=_int(c, "n_trials", 1),
        n_workers=_int(c, "n_workers", 1),
        worker=_int(c, "worker", 0),
        progress=bool(c.get("progress", True)),
        instance_cache=_cache_size(c.get("instance_cache")),
        mode=str(mode),
        validate=bool(c.get("validate", False)),
        validation=dict(c.get("validation") or {}),
        outputs=dict(c.get("outputs") or {}),
        config=c,
    )
    # Plan the setting every trial starts from (the solver config's values of the
    # tuned parameters) with the runner's planner: this checks the instances, the
    # seeds and the fixed parameters, and gives the (instance, seed) pairs.
    try:
        plan = build_plan(setup.study_config({}))
    except (PlanError, InstanceConfigError) as e:
        raise TuneConfigError(str(e)) from None
    per_instance: OrderedDict[str, list[Run]] = OrderedDict()
    for r in plan.runs:
        per_instance.setdefault(r.instance.sha256, []).append(r)
    setup.pairs = racing_order(list(per_instance.values()))
    # The typed merge of the fixed parameters, once here rather than in the first
    # trial (a few ms of OmegaConf); the plan above has checked them already.
    try:
        setup.setting({})
    except PlanError as e:
        raise TuneConfigError(str(e)) from None
    setup.instances = list({inst.sha256: inst for inst, _ in setup.pairs}.values())
    if sampler_conf.get("name") == "grid":
        size = 1
        for values in space.grid().values():
            size *= len(values)
        setup.n_trials = min(setup.n_trials, size)
    if setup.validate or setup.mode == "validate":
        from mwt.tuning.validation import check_validation

        check_validation(setup)
    return setup
