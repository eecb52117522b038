"""`mwt tune` in one process: configs, search spaces, keys, racing, resume,
determinism, pruning, outputs and the held-out validation."""

from __future__ import annotations

import re

import pytest
from hydra import compose, initialize_config_dir
from optuna.trial import TrialState
from tune_helpers import TINY, compose_tune, load_study, states

from mwt.runner.config import CONF_DIR, register_configs
from mwt.runner.plan import build_plan
from mwt.store import RunStore, load_runs
from mwt.tuning.setup import prepare
from mwt.tuning.space import TuneConfigError, solver_params
from mwt.tuning.task import run_tuning

SHIPPED = ["aco_ld", "aco_smoke", "ga_ld", "ga_smoke"]


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_configs_compose_and_fit_the_solvers_declarations(tmp_path, name):
    setup = prepare(compose_tune(tmp_path, [f"+tune={name}", "validate=true"]))
    decl = solver_params(setup.solver.name)
    for d in setup.space.dims:
        p = decl.param_spec(d.name)
        assert p.tunable
        for v in d.choices or (d.low, d.high):
            p.check(v)  # inside the declared range
    if name.endswith("_ld"):  # LD 1-4 of 40..160, 2 seeds
        assert sorted({i.n for i in setup.instances}) == [40, 80, 120, 160]
        assert {i.id.split("-")[1] for i in setup.instances} == {"1", "2", "3", "4"}
        assert setup.n_runs == 32
    assert not list(tmp_path.rglob("*.db")), "checking a config must not create the study"


def test_trial_runs_have_the_runners_keys_in_one_interleaved_order(tmp_path):
    setup = prepare(compose_tune(tmp_path, ["+tune=aco_smoke"]))
    params = {"alpha": 2, "beta": 3.5, "rho": 0.3, "elitist": False, "criterion": 2}
    runs = setup.runs(params)
    plan = build_plan(setup.study_config(params))  # what `mwt run` would key
    assert sorted(r.key for r in runs) == sorted(r.key for r in plan.runs)
    assert runs[0].params["alpha"] == 2.0 and isinstance(runs[0].params["alpha"], float)
    # round r runs seed r on every instance, instances interleaved by size
    ids = [i.id for i in setup.instances]
    assert ids == ["LD40-1", "LD80-1", "LD40-2"]
    assert [(r.instance.id, r.seed) for r in runs] == [(i, s) for s in (0, 1) for i in ids]
    assert [r.key for r in setup.runs(params)] == [r.key for r in runs]  # fixed order


def test_a_trial_keeps_every_training_instances_precomputation(tmp_path):
    setup = prepare(compose_tune(tmp_path, ["+tune=aco_ld"]))
    ids = [i.id for i in setup.instances]
    assert ids[:4] == ["LD40-1", "LD80-1", "LD120-1", "LD160-1"]  # every size early
    assert setup.cache_size == len(ids) == 16  # else each run rebuilds its instance
    assert prepare(compose_tune(tmp_path, ["+tune=aco_ld", "instance_cache=3"])).cache_size == 3
    with pytest.raises(TuneConfigError, match=r"instance_cache = 0: give a whole number"):
        prepare(compose_tune(tmp_path, ["+tune=aco_ld", "instance_cache=0"]))


def test_the_instance_cache_changes_no_trial_and_no_record(tmp_path, monkeypatch):
    # 2 instances raced alternately: a cache of 1 rebuilds every run's precomputation,
    # the default (one per training instance) builds each once; the trials are the same.
    import mwt.solvers.aco as aco

    sizes: list[int] = []
    real = aco._core.AcoInstance

    def counting(pts, *args):
        sizes.append(aco.CACHE.size)
        return real(pts, *args)

    monkeypatch.setattr(aco._core, "AcoInstance", counting)
    got = {}
    for cache in ("null", "1"):
        aco.CACHE.clear()
        sizes.clear()
        s = run_tuning(
            compose_tune(tmp_path / cache, [*TINY, "n_trials=3", f"instance_cache={cache}"])
        )
        assert s.cpu_seconds > s.solver_cpu_seconds > 0  # the launch's CPU account
        assert "s of it in the solver (tuning overhead" in s.text()
        study = load_study(tmp_path / cache, TINY)
        got[cache] = (
            [(t.number, t.params, t.value) for t in study.trials],
            load_runs("tune_test", base=tmp_path / cache)
            .sort_values("key")[["key", "best_weight"]]
            .to_dict("list"),
            len(sizes),
            set(sizes),
        )
        assert aco.CACHE.size == aco.DEFAULT_CACHE_SIZE  # restored when the worker is done
    assert got["null"][:2] == got["1"][:2]  # same trials, same run keys and weights
    assert (got["null"][2], got["null"][3]) == (2, {8})  # each instance built once
    assert (got["1"][2], got["1"][3]) == (12, {1})  # 3 trials x 4 runs, each rebuilt


DROP = object()  # a key to delete

#: (changes to the composed config, by dotted path; the expected message)
BAD_CONFIGS = [
    ({"space.nonsense": {"low": 0, "high": 1}}, "space.nonsense: solver 'aco' has no parameter"),
    ({"space.beta": {"lo": 1, "high": 2}}, "space.beta: Key 'lo' not in 'SpaceParamConf'"),
    ({"space.beta": {"low": "one", "high": 2}}, "space.beta: Value 'one' of type 'str'"),
    ({"space.beta": {"low": 8, "high": 2}}, "low = 8.0 must be less than high = 2.0"),
    ({"space.rho": {"low": 0.0, "high": 0.5}}, "space.rho.low = 0.0 is outside the solver's"),
    ({"space.alpha": {"low": -1, "high": 2}}, "outside the solver's range: alpha allows"),
    ({"space.criterion": {"choices": [1, 4]}}, "criterion = 4: allowed one of 1, 2, 3"),
    ({"space.cycles": {"low": 10, "high": 20}}, "cycles is not tunable"),
    ({"space.beta": {"low": 0, "high": 5, "log": True}}, "log scale needs low > 0"),
    ({"space.elitist_weight.when": {"criterion": 7}}, "criterion never takes this value"),
    ({"space.elitist_weight.when": {"nope": True}}, "must name another tuned parameter"),
    ({"space.q": {"low": 0.5}}, "space.q: give high"),
    ({"sampler.name": "annealing"}, "sampler.name = 'annealing': unknown sampler; choose one of"),
    ({"pruner.name": "hyperband2"}, "pruner.name = 'hyperband2': unknown pruner"),
    (
        {"pruner.name": "wilcoxon", "pruner.wilcoxon": {"p_treshold": 0.1}},
        "pruner.wilcoxon (options of the wilcoxon pruner)",
    ),
    ({"sampler.name": "grid"}, "the grid sampler takes no conditional parameters"),
    (
        {"sampler.name": "grid", "space.elitist_weight": DROP},
        "space.alpha: the grid sampler needs choices",
    ),
    ({"objective.reference": "greedy"}, "objective.reference = 'greedy'"),
    ({"budget.cycles": 0}, "cycles = 0: allowed int in [1, inf)"),
    ({"enqueue": [{"beta": 99.0}]}, "enqueue[0].beta = 99.0: outside the space"),
    ({"storage.url": "nosuchscheme"}, "not an SQLAlchemy URL"),
    ({"n_workers": 0}, "n_workers = 0: give an integer >= 1"),
    (
        {"validate": True, "validation.instance.ids": ["LD40-1"]},
        "are training instances",
    ),
]


@pytest.fixture(scope="module")
def tiny_config(tmp_path_factory):
    from omegaconf import OmegaConf

    base = tmp_path_factory.mktemp("bad")
    cfg = OmegaConf.to_container(compose_tune(base, [*TINY, "n_trials=1"]), resolve=True)
    cfg.pop("hydra", None)
    return base, cfg


@pytest.mark.parametrize(("changes", "message"), BAD_CONFIGS)
def test_a_malformed_config_is_rejected_before_any_trial(tiny_config, changes, message):
    import copy

    base, cfg = tiny_config
    cfg = copy.deepcopy(cfg)
    for path, value in changes.items():
        *parents, last = path.split(".")
        node = cfg
        for k in parents:
            node = node[k]
        if value is DROP:
            del node[last]
        else:
            node[last] = value
    with pytest.raises(TuneConfigError, match=re.escape(message)):
        run_tuning(cfg)
    assert not list(base.rglob("optuna.db")) and not (base / "tune_test").exists()


def test_resuming_a_study_of_six_after_three_runs_exactly_three(tmp_path):
    first = run_tuning(compose_tune(tmp_path, [*TINY, "n_trials=3"]))
    assert (first.ran, first.complete) == (3, 3)
    store = RunStore.for_experiment("tune_test", tmp_path)
    runs_before = len(store.scan()[0])
    again = run_tuning(compose_tune(tmp_path, [*TINY, "n_trials=3"]))
    assert again.ran == 0 and len(store.scan()[0]) == runs_before  # nothing to do
    second = run_tuning(compose_tune(tmp_path, [*TINY, "n_trials=6"]))
    study = load_study(tmp_path, TINY)
    assert second.ran == 3 and states(study) == {"COMPLETE": 6}
    assert [t.number for t in study.trials] == list(range(6))


def test_a_resumed_study_must_have_the_same_config(tmp_path):
    run_tuning(compose_tune(tmp_path, [*TINY, "n_trials=1"]))
    with pytest.raises(TuneConfigError, match=r"created by another config \(it differs in: solver"):
        run_tuning(compose_tune(tmp_path, [*TINY, "n_trials=2", "budget.cycles=11"]))


def test_same_seed_and_config_give_the_same_trials(tmp_path):
    def sequence(base, seed):
        run_tuning(compose_tune(base, [*TINY, "n_trials=4", f"sampler.seed={seed}"]))
        return [(t.params, t.value) for t in load_study(base, TINY).trials]

    a = sequence(tmp_path / "a", 0)
    assert a == sequence(tmp_path / "b", 0)
    assert a != sequence(tmp_path / "c", 1)
    assert len({repr(p) for p, _ in a}) == 4


@pytest.mark.parametrize("pruner", ["none", "median"])
def test_the_storage_fast_paths_give_the_trials_of_optunas_public_calls(
    tmp_path, monkeypatch, pruner
):
    # The worker's cache mirrors its own trials instead of reading them back: if the
    # mirror missed a write that the seeded TPE (or the pruner) reads, the trials
    # after the first two (random) ones would differ.
    over = [*TINY, "n_trials=7", f"pruner.name={pruner}", "+pruner.median.n_startup_trials=2"]

    def sequence(base):
        run_tuning(compose_tune(base, over))
        return [
            (
                t.number,
                t.state,
                t.params,
                t.distributions,
                t.values,
                t.intermediate_values,
                t.system_attrs,  # the constant liar's relative parameters
            )
            for t in load_study(base, TINY).trials
        ]

    fast = sequence(tmp_path / "fast")
    monkeypatch.setenv("MWT_OPTUNA_FAST", "0")
    assert fast == sequence(tmp_path / "public")
    assert len({repr(t[2]) for t in fast}) == 7
    assert sum("tpe:relative_params:0" in t[6] for t in fast) == 5  # after the 2 random ones
    if pruner == "median":
        assert all(len(t[5]) > 0 for t in fast)  # reported each run


def test_the_pruner_stops_a_clearly_worse_setting_before_its_last_run(tmp_path):
    good = "{alpha:1.0,beta:5.0,rho:0.5,elitist:true,criterion:1,heuristic:inverse_distance}"
    bad = "{alpha:0.0,beta:0.0,rho:0.5,elitist:false,criterion:1,heuristic:inverse_distance}"
    cfg = [
        *TINY,
        "instance.ids=[LD40-1,LD40-2,LD40-3,LD40-4]",  # 8 runs per trial
        "budget.cycles=30",
        "pruner.name=wilcoxon",
        "pruner.wilcoxon.n_startup_steps=0",
        f"enqueue=[{good},{bad}]",
        "n_trials=2",
    ]
    run_tuning(compose_tune(tmp_path, cfg))
    first, second = load_study(tmp_path, cfg).trials
    assert first.state == TrialState.COMPLETE and first.params["beta"] == 5.0
    assert second.state == TrialState.PRUNED and second.params["beta"] == 0.0
    assert 4 <= len(second.intermediate_values) < 8  # stopped before its last run
    # every value it reported is worse than the good setting's on the same pair
    for step, gap in second.intermediate_values.items():
        assert gap > first.intermediate_values[step]
    # the pruned trial's finished runs are records of the study, with their keys
    df = load_runs("tune_test", base=tmp_path)
    assert len(df) == 8 + len(second.intermediate_values)
    assert set(df["status"]) == {"ok"} and (df["part"] == "tune").all()


def test_outputs_tuned_config_runs_with_the_tuning_keys_and_report(tmp_path):
    cfg = [*TINY, "n_trials=4", "outputs.plots=true"]
    summary = run_tuning(compose_tune(tmp_path, cfg))
    tuned = tmp_path / "conf" / "solver" / "tuned" / "tune_test.yaml"
    report = tmp_path / "reports" / "tune_test"
    assert tuned in summary.outputs and (report / "tuning.md") in summary.outputs
    assert (report / "optuna_history.png").stat().st_size > 1000
    assert (report / "trials.csv").read_text().count("\n") == 5
    text = (report / "tuning.md").read_text()
    assert f"Trial {summary.best_trial}:" in text and "optuna-dashboard sqlite:///" in text
    # `mwt run solver=tuned/tune_test` on the training instances: every run is stored
    register_configs()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        run_cfg = compose(
            "config",
            overrides=[
                f"hydra.searchpath=[file://{tmp_path / 'conf'}]",
                "solver=tuned/tune_test",
                "instance=collection",
                "instance.ids=[LD40-1,LD40-2]",
                "weight=squared",
                "repeats=2",
                f"base={tmp_path}",
            ],
        )
    keys = {r.key for r in build_plan(run_cfg).runs}
    stored = set(RunStore.for_experiment("tune_test", tmp_path).scan()[0])
    assert len(keys) == 4 and keys <= stored
    assert build_plan(run_cfg).runs[0].params["beta"] == summary.best_params["beta"]


def test_validation_compares_tuned_paper_and_defaults_on_held_out_instances(tmp_path):
    cfg = [
        *TINY,
        "n_trials=3",
        "validate=true",
        "validation.instance.ids=[LD40-5,LD40-6,LD40-7]",
        "validation.repeats=2",
    ]
    summary = run_tuning(compose_tune(tmp_path, cfg))
    report = tmp_path / "reports" / "tune_test"
    assert report / "validation.md" in summary.validation.outputs
    text = (report / "validation.md").read_text()
    for label in ("tuned", "paper", "default", "Holm"):
        assert label in text
    df = load_runs("tune_test_validation", base=tmp_path)
    assert set(df["instance_id"]) == {"LD40-5", "LD40-6", "LD40-7"}
    assert len(df) == 3 * 2 * 3  # 3 settings (all different here) x 3 instances x 2 seeds
    assert (df["param.cycles"] == 10).all()  # every setting has the tuning budget
    # `mwt validate-tuning` reruns nothing: every run is stored
    again = run_tuning(compose_tune(tmp_path, [*cfg, "mode=validate"]))
    assert len(load_runs("tune_test_validation", base=tmp_path)) == 18
    assert list(again.table["setting"]) == ["tuned", "paper", "default"]


@pytest.mark.parametrize(
    "sampler",
    [
        "cmaes",
        "random",
        pytest.param("qmc", marks=pytest.mark.slow),
        pytest.param("grid", marks=pytest.mark.slow),
    ],
)
def test_every_sampler_runs_a_study(tmp_path, sampler):
    over = [*TINY, "n_trials=3", f"sampler.name={sampler}"]
    if sampler == "grid":  # a finite space: the categorical parameters only
        over += ["~space.alpha", "~space.beta", "~space.rho", "~space.elitist_weight"]
    summary = run_tuning(compose_tune(tmp_path, over))
    trials = load_study(tmp_path, over).trials
    assert summary.ok and states(load_study(tmp_path, over)) == {"COMPLETE": 3}
    assert len({repr(sorted(t.params.items())) for t in trials}) == 3


def test_the_test_over_instances_of_the_validation():
    import numpy as np
    import pandas as pd

    from mwt.tuning.stats import across_instances

    rng = np.random.default_rng(0)
    base = rng.uniform(1, 2, size=12)
    table = pd.DataFrame({"tuned": base - 0.5, "paper": base, "worse": base + 0.5})
    tests = across_instances(table, "tuned").set_index("vs")
    assert tests.loc["paper", "verdict"] == "better" and tests.loc["paper", "wins"] == 12
    assert tests.loc["paper", "p_holm"] < 0.01 and tests.loc["worse", "median_diff"] == -1.0
    same = across_instances(pd.DataFrame({"tuned": base, "paper": base}), "tuned")
    assert same.loc[0, "verdict"] == "no significant difference" and same.loc[0, "ties"] == 12


def test_an_invalid_combination_fails_its_trial_and_the_study_goes_on(tmp_path):
    over = [
        "+tune=ga_smoke",
        "name=tune_test",
        "instance.ids=[LD40-1]",
        "budget.generations=10",
        "budget.popsize=4",  # tournament_size 8 > popsize: a relation the space cannot see
        "enqueue=[{selection:tournament,tournament_size:8}]",
        "pruner.name=none",
        "n_trials=2",
        "progress=false",
        "outputs.plots=false",
    ]
    summary = run_tuning(compose_tune(tmp_path, over))
    study = load_study(tmp_path, over)
    assert summary.ok and states(study) == {"FAIL": 1, "COMPLETE": 2}
    failed = study.trials[0]
    assert failed.state == TrialState.FAIL and "tournament_size" in failed.user_attrs["error"]
