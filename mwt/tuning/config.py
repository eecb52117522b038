"""Structured configs of ``mwt tune`` (``conf/tuning.yaml`` + ``conf/tune/<name>.yaml``).

:class:`TuneConf` types every field of the root config, so a misspelt key
or a wrong type fails when Hydra composes the config, before anything runs.
The instance and solver groups are the runner's (``conf/instance/``,
``conf/solver/``, typed by :mod:`mwt.runner.config`). What the types cannot
say (a parameter the solver does not have, a range outside the solver's
declaration, an unknown sampler) is checked by :func:`mwt.tuning.setup.prepare`
before the first trial.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from hydra.core.config_store import ConfigStore

# OmegaConf needs typing.Optional in structured configs (hence the noqa: UP045).


@dataclass
class SpaceParamConf:
    """One tuned parameter: a range (``low``/``high``, optional ``log``, ``step``)
    or a list of ``choices``; ``when`` makes it conditional on other tuned
    parameters (``{elitist: true}``: suggested only in trials where elitist is true)."""

    low: Optional[float] = None  # noqa: UP045
    high: Optional[float] = None  # noqa: UP045
    log: bool = False
    step: Optional[float] = None  # noqa: UP045
    choices: Optional[list[Any]] = None  # noqa: UP045
    when: dict[str, Any] = field(default_factory=dict)


@dataclass
class ObjectiveConf:
    """Mean relative gap in percent, ``100 (w - ref) / ref``, over instance x seed."""

    #: optimum (certified, from instances/optima.csv; solved once if missing) | delaunay
    reference: str = "optimum"
    #: time limit of the exact solver for an optimum that is not cached (null: none)
    exact_time_limit: Optional[float] = None  # noqa: UP045


@dataclass
class SamplerConf:
    """The sampler ``name``; each sampler's keyword arguments under its own name
    (so that ``sampler.name=random`` does not inherit TPE's options)."""

    #: tpe | cmaes | random | qmc | grid
    name: str = "tpe"
    seed: int = 0
    tpe: dict[str, Any] = field(default_factory=dict)
    cmaes: dict[str, Any] = field(default_factory=dict)
    random: dict[str, Any] = field(default_factory=dict)
    qmc: dict[str, Any] = field(default_factory=dict)
    grid: dict[str, Any] = field(default_factory=dict)


@dataclass
class PrunerConf:
    """The pruner ``name``; each pruner's keyword arguments under its own name."""

    #: wilcoxon | median | successive_halving | none
    name: str = "wilcoxon"
    wilcoxon: dict[str, Any] = field(default_factory=dict)
    median: dict[str, Any] = field(default_factory=dict)
    successive_halving: dict[str, Any] = field(default_factory=dict)
    none: dict[str, Any] = field(default_factory=dict)


@dataclass
class StorageConf:
    """Where the Optuna study lives (see docs/tuning.md, "Storage")."""

    #: null: sqlite:///<base>/<name>/optuna.db; "journal" (<base>/<name>/journal.log),
    #: "journal:PATH", or any SQLAlchemy URL (postgresql+psycopg://..., mysql+pymysql://...)
    url: Optional[str] = None  # noqa: UP045
    #: seconds between a running trial's heartbeats
    heartbeat_interval: int = 10
    #: a running trial silent this long (s) is failed (and retried); null: 2 x interval + 10
    grace_period: Optional[int] = None  # noqa: UP045
    #: how often a trial whose worker died is retried
    max_retry: int = 1


@dataclass
class ValidationConf:
    """Held-out comparison: tuned vs the papers' settings vs the declared defaults."""

    #: an instance config of any kind (checked against its kind's schema when planned)
    instance: Any = None
    repeats: int = 30
    seed0: int = 0
    #: named settings to compare with the tuned one (solver parameters over the budget);
    #: "default" (the solver's declared defaults) is always added
    settings: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: budget of every compared setting; null: the tuning budget
    budget: Optional[dict[str, Any]] = None  # noqa: UP045


@dataclass
class OutputsConf:
    #: folder of the tuned solver config <name>.yaml; null: conf/solver/tuned/
    solver_dir: Optional[str] = None  # noqa: UP045
    #: reports/<name>/ gets tuning.md, the Optuna plots, trials.csv, validation.md
    reports: str = "reports"
    plots: bool = True


@dataclass
class TuneConf:
    """The root config of ``mwt tune`` (``conf/tuning.yaml``)."""

    name: str = "???"
    base: str = "experiments"
    weight: str = "euclidean"
    #: seeds per instance: ``seeds``, or seed0 .. seed0 + repeats - 1
    repeats: int = 2
    seed0: int = 0
    seeds: Optional[list[int]] = None  # noqa: UP045
    #: an instance config of any kind (checked against its kind's schema when planned)
    instance: Any = None
    solver: Any = None
    #: per-run budget shared by every trial and every validated setting (cycles, ...)
    budget: dict[str, Any] = field(default_factory=dict)
    #: parameter -> a SpaceParamConf mapping (or a list: its choices); typed per entry by
    #: mwt.tuning.space.build_space, so that `+space.q={low:0.5,high:2}` can add one
    space: dict[str, Any] = field(default_factory=dict)
    #: settings evaluated first (e.g. the papers'), each a dict of tuned parameters
    enqueue: list[dict[str, Any]] = field(default_factory=list)
    objective: ObjectiveConf = field(default_factory=ObjectiveConf)
    sampler: SamplerConf = field(default_factory=SamplerConf)
    pruner: PrunerConf = field(default_factory=PrunerConf)
    storage: StorageConf = field(default_factory=StorageConf)
    #: trials of the whole study (every worker, every launch): a rerun runs only the missing
    n_trials: int = 100
    #: local worker processes of this launch
    n_workers: int = 1
    #: index of this launch among launches that join one study (SLURM: worker=range(K));
    #: offsets the sampler seed of its workers
    worker: int = 0
    progress: bool = True
    #: per-instance precomputations the solver keeps per worker (the ACO's candidate edges
    #: and their conflicts, ~0.5 MB at n = 160); null: the number of training instances
    #: (at least the solver's default), since every trial cycles over all of them
    instance_cache: Optional[int] = None  # noqa: UP045
    #: tune | validate (`mwt validate-tuning`: only the held-out comparison)
    mode: str = "tune"
    #: after tuning, run the held-out validation
    validate: bool = False
    validation: ValidationConf = field(default_factory=ValidationConf)
    outputs: OutputsConf = field(default_factory=OutputsConf)


def register_configs() -> None:
    """Register the root schema (and the runner's solver schemas it composes with)."""
    from mwt.runner.config import register_configs as register_runner

    register_runner()
    ConfigStore.instance().store(name="tuning_schema", node=TuneConf)
