"""The Optuna samplers and pruners a tune config can name.

Samplers: ``tpe`` (default; multivariate with groups, so conditional
parameters are modelled jointly, and the constant liar, so parallel workers
do not all propose the same point), ``cmaes``, ``random``, ``qmc`` (scrambled
Sobol) and ``grid`` (every combination of the space's choices / stepped
ranges). Pruners: ``wilcoxon`` (the analogue of irace's racing: a trial is
stopped once it is significantly worse than the best trial on the same
instance x seed pairs), ``median``, ``successive_halving``, ``none``.
``sampler.<name>`` and ``pruner.<name>`` hold the keyword arguments of the
Optuna class of that name (``sampler.tpe: {n_startup_trials: 12}``).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from typing import Any

import optuna
from optuna.exceptions import ExperimentalWarning

from mwt.tuning.space import SearchSpace, TuneConfigError


def _tpe(seed: int, space: SearchSpace, options: dict[str, Any]) -> optuna.samplers.BaseSampler:
    kw = {"multivariate": True, "group": True, "constant_liar": True, **options}
    return optuna.samplers.TPESampler(seed=seed, **kw)


def _cmaes(seed: int, space: SearchSpace, options: dict[str, Any]) -> optuna.samplers.BaseSampler:
    try:
        import cmaes  # noqa: F401  (Optuna's CmaEsSampler needs it)
    except ModuleNotFoundError:
        raise TuneConfigError(
            "sampler.name = cmaes needs the package 'cmaes' (pip install cmaes)"
        ) from None
    kw = {"warn_independent_sampling": False, **options}
    return optuna.samplers.CmaEsSampler(seed=seed, **kw)


def _random(seed: int, space: SearchSpace, options: dict[str, Any]) -> optuna.samplers.BaseSampler:
    return optuna.samplers.RandomSampler(seed=seed, **options)


def _qmc(seed: int, space: SearchSpace, options: dict[str, Any]) -> optuna.samplers.BaseSampler:
    return optuna.samplers.QMCSampler(seed=seed, **{"scramble": True, **options})


def _grid(seed: int, space: SearchSpace, options: dict[str, Any]) -> optuna.samplers.BaseSampler:
    return optuna.samplers.GridSampler(space.grid(), seed=seed, **options)


SAMPLERS: dict[str, Callable[[int, SearchSpace, dict[str, Any]], optuna.samplers.BaseSampler]] = {
    "tpe": _tpe,
    "cmaes": _cmaes,
    "random": _random,
    "qmc": _qmc,
    "grid": _grid,
}

#: Samplers whose workers must share one seed (they walk one shared sequence).
SHARED_SEED = ("qmc",)

PRUNERS: dict[str, Callable[..., optuna.pruners.BasePruner]] = {
    "wilcoxon": optuna.pruners.WilcoxonPruner,
    "median": optuna.pruners.MedianPruner,
    "successive_halving": optuna.pruners.SuccessiveHalvingPruner,
    "none": optuna.pruners.NopPruner,
}

#: Pruners that read only finished trials besides the pruned one: they get a
#: snapshot of them once per trial (:mod:`mwt.tuning.pruning`). Successive
#: halving reads the rungs of running trials too and gets the live study.
SNAPSHOT_PRUNERS = ("wilcoxon", "median")


def worker_seed(conf: Mapping[str, Any], worker: int) -> int:
    """The sampler seed of worker ``worker`` (0 for the only worker of a launch)."""
    seed = int(conf["seed"])
    return seed if conf["name"] in SHARED_SEED else seed + 1_000_003 * worker


def make_sampler(
    conf: Mapping[str, Any], space: SearchSpace, worker: int = 0
) -> optuna.samplers.BaseSampler:
    """The sampler of ``conf`` (the config's ``sampler`` node).

    Raises TuneConfigError for an unknown name or option.
    """
    name = conf.get("name")
    factory = SAMPLERS.get(str(name))
    if factory is None:
        raise TuneConfigError(
            f"sampler.name = {name!r}: unknown sampler; choose one of {', '.join(SAMPLERS)}"
        )
    seed = conf.get("seed")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise TuneConfigError(f"sampler.seed = {seed!r}: give an integer >= 0")
    options = dict(conf.get(str(name)) or {})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ExperimentalWarning)
        try:
            return factory(worker_seed(conf, worker), space, options)
        except TuneConfigError:
            raise
        except TypeError as e:
            raise TuneConfigError(f"sampler.{name} (options of the {name} sampler): {e}") from None
        except ValueError as e:
            raise TuneConfigError(f"sampler {name}: {e}") from None


def make_pruner(conf: Mapping[str, Any]) -> optuna.pruners.BasePruner:
    """The pruner of ``conf`` (the config's ``pruner`` node).

    Raises TuneConfigError for an unknown name or option.
    """
    name = conf.get("name")
    factory = PRUNERS.get(str(name))
    if factory is None:
        raise TuneConfigError(
            f"pruner.name = {name!r}: unknown pruner; choose one of {', '.join(PRUNERS)}"
        )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ExperimentalWarning)
        try:
            pruner = factory(**dict(conf.get(str(name)) or {}))
        except TypeError as e:
            raise TuneConfigError(f"pruner.{name} (options of the {name} pruner): {e}") from None
        except ValueError as e:
            raise TuneConfigError(f"pruner {name}: {e}") from None
    if name in SNAPSHOT_PRUNERS:
        from mwt.tuning.pruning import PerTrialSnapshot

        return PerTrialSnapshot(pruner)
    return pruner


def reports_each_run(pruner_name: str) -> bool:
    """Does the pruner compare runs pair by pair (report each run's gap), or
    trials by their running mean (report the mean of the runs so far)?"""
    return pruner_name == "wilcoxon"
