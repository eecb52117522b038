"""The runner: config composition, planning, execution, resume, the CLI."""

from __future__ import annotations

import os
from typing import Literal

import numpy as np
import pytest
from runner_helpers import cli, compose_study, record_files

import mwt
from mwt.runner.plan import PlanError, build_plan
from mwt.runner.study import run_study
from mwt.store import RunStore, load_runs

SMALL = ["solver=delaunay", "instance.n=[10,14]", "instance.seed=[0,1]"]


def test_plan_is_deterministic_and_one_run_per_deterministic_setting(tmp_path):
    cfg = compose_study(tmp_path, [*SMALL, "name=p", "repeats=5"])
    a, b = build_plan(cfg), build_plan(cfg)
    assert [r.key for r in a.runs] == [r.key for r in b.runs]
    # delaunay is deterministic: 2 sizes x 2 seeds, the 5 repeats collapse to seed None
    assert len(a.runs) == 4 and {r.seed for r in a.runs} == {None}
    assert len({r.key for r in a.runs}) == 4 and a.n_instances == 4
    squared = build_plan(compose_study(tmp_path, [*SMALL, "name=p", "weight=squared"]))
    assert not {r.key for r in squared.runs} & {r.key for r in a.runs}


def test_shards_partition_the_plan(tmp_path):
    two = "+parts={dt:{},gt:{solver:{name:greedy}}}"  # two runs per instance, two parts
    plan = build_plan(compose_study(tmp_path, [*SMALL, "instance.seed=[0,1,2,3,4]", two]))
    assert len(plan.runs) == 20
    shards = [plan.shard(i, 3) for i in range(3)]
    keys = [r.key for s in shards for r in s]
    assert sorted(keys) == sorted(r.key for r in plan.runs) and len(set(keys)) == len(keys)
    with pytest.raises(PlanError, match="0 <= shard < shards"):
        plan.shard(3, 3)
    # The runs of one instance are adjacent in every shard (per-instance caches are reused).
    for runs in [plan.runs, *shards]:
        blocks = [
            r.instance.sha256
            for i, r in enumerate(runs)
            if i == 0 or runs[i - 1].instance.sha256 != r.instance.sha256
        ]
        assert len(blocks) == len(set(blocks))


def test_a_shard_takes_over_the_runs_of_shards_that_never_started(tmp_path, monkeypatch):
    # Shard 0 of 3 alone (as when the other array tasks died or never got a node):
    # it runs its own runs first, then the others' from the plan's end, each once.
    study = [*SMALL, "instance.seed=[0,1,2,3,4]", "name=steal", "runner.shards=3"]
    plan = build_plan(compose_study(tmp_path, study))
    import mwt.runner.study as study_module

    order: list[int] = []  # instance sizes in the order the runs execute
    real_execute = study_module.execute

    def observed(run, *args):
        order.append(run.instance.n)
        return real_execute(run, *args)

    monkeypatch.setattr(study_module, "execute", observed)
    s = run_study(compose_study(tmp_path, [*study, "runner.shard=0"]))
    own = len(plan.shard(0, 3))
    assert (s.done, s.taken, s.planned) == (len(plan.runs), len(plan.runs) - own, own)
    assert "from other shards" in s.text()
    assert len(record_files(tmp_path, "steal")) == len(plan.runs)
    # Own runs largest instance first; the others' runs taken over smallest first.
    assert order[:own] == sorted(order[:own], reverse=True) and order[own:] == sorted(order[own:])
    assert order[0] == 14 and order[own] == 10
    # The other shards, started late, find their runs stored and run nothing.
    for shard in (1, 2):
        late = run_study(compose_study(tmp_path, [*study, f"runner.shard={shard}"]))
        assert (late.done, late.skipped, late.taken) == (0, len(plan.shard(shard, 3)), 0)
    # Without stealing a shard keeps to its own runs.
    alone = run_study(compose_study(tmp_path, [*study, "name=keep", "runner.steal=false"]))
    assert (alone.done, alone.taken) == (own, 0)


def test_runs_stored_by_another_process_of_this_launch_are_not_rerun(tmp_path):
    import time

    store = RunStore.for_experiment("w", tmp_path)
    failed = store.path("ab" * 32, failed=True)
    failed.parent.mkdir(parents=True)
    failed.write_text("{}")
    old = time.time() - 3600
    os.utime(failed, (old, old))  # a failure of an earlier launch: retried
    assert not store.written_since("ab" * 32, old + 1, ok=False)
    assert store.written_since("ab" * 32, old - 1, ok=False)  # of this launch: kept
    store.path("ab" * 32).write_text("{}")  # an ok record of this launch counts under --force
    assert store.written_since("ab" * 32, time.time() - 60, ok=True)
    assert not store.written_since("cd" * 32, 0.0, ok=True)


def test_study_writes_one_valid_record_per_run_and_resumes(tmp_path):
    cfg = compose_study(tmp_path, [*SMALL, "name=s", "weight=squared"])
    first = run_study(cfg)
    assert (first.total, first.done, first.skipped, first.failed) == (4, 4, 0, 0)
    df = load_runs("s", base=tmp_path)
    assert len(df) == 4 and set(df["status"]) == {"ok"} and df["valid"].all()
    plan = build_plan(cfg)
    for run in plan.runs:
        row = df[df["key"] == run.key].iloc[0]
        res = mwt.solve(run.instance, "delaunay", weight="squared")
        assert row["best_weight"] == res.weight  # bitwise
        np.testing.assert_array_equal(row["edges"], res.edges)
        assert row["instance_sha256"] == run.instance.sha256 and row["n"] == run.instance.n
        assert row["mwt_version"] == mwt.__version__ and row["experiment"] == "s"
        assert row["wall_seconds"] >= row["solver_seconds"] > 0
        assert len(row["git_commit"]) in (40, 7)  # a sha, or "unknown"
    mtimes = {p: p.stat().st_mtime_ns for p in record_files(tmp_path, "s")}
    again = run_study(cfg)
    assert (again.done, again.skipped) == (0, 4)
    assert {p: p.stat().st_mtime_ns for p in record_files(tmp_path, "s")} == mtimes
    forced = run_study(
        compose_study(tmp_path, [*SMALL, "name=s", "weight=squared", "runner.force=true"])
    )
    assert (forced.done, forced.skipped) == (4, 0)
    assert len(record_files(tmp_path, "s")) == 4


def test_failed_run_is_recorded_and_others_continue(tmp_path, monkeypatch):
    import mwt.solvers

    real = mwt.solvers.solve
    victim = build_plan(compose_study(tmp_path, SMALL)).runs[1].instance.sha256

    def flaky(inst, *a, **k):
        if inst.sha256 == victim:
            raise RuntimeError("solver exploded")
        return real(inst, *a, **k)

    monkeypatch.setattr(mwt.solvers, "solve", flaky)
    cfg = compose_study(tmp_path, [*SMALL, "name=f"])
    s = run_study(cfg)
    assert (s.done, s.failed) == (3, 1) and not s.ok
    assert "solver exploded" in s.failures[0]
    df = load_runs("f", base=tmp_path)
    bad = df[df["status"] == "failed"].iloc[0]
    assert bad["error"] == "RuntimeError: solver exploded" and bad["instance_sha256"] == victim
    # A rerun retries the failed run only; once it succeeds the failed record is replaced.
    monkeypatch.setattr(mwt.solvers, "solve", real)
    s2 = run_study(cfg)
    assert (s2.done, s2.skipped, s2.failed) == (1, 3, 0)
    assert RunStore.for_experiment("f", tmp_path).scan()[1] == set()


def test_cli_runs_a_study_and_reports(tmp_path):
    out = cli(tmp_path, [*SMALL, "name=c"])
    assert out.returncode == 0, out.stderr
    assert "experiment c: 4 runs: 4 done, 0 skipped" in out.stdout
    assert f"{tmp_path}/c/runs/" in out.stdout
    assert (tmp_path / "c" / "study.yaml").is_file()


def test_force_flag_reruns(tmp_path, monkeypatch, capsys):
    from mwt.runner.app import main

    monkeypatch.setenv("MWT_EXPERIMENTS", str(tmp_path))
    assert main(["runner.progress=false", *SMALL, "name=c"]) == 0
    assert "4 done, 0 skipped" in capsys.readouterr().out
    assert main(["runner.progress=false", *SMALL, "name=c"]) == 0
    assert "0 done, 4 skipped" in capsys.readouterr().out
    assert main(["--force", "runner.progress=false", *SMALL, "name=c"]) == 0
    assert "4 done, 0 skipped" in capsys.readouterr().out
    more = [*SMALL[:-1], "instance.seed=[0,1,2]"]
    assert main(["--dry-run", "runner.progress=false", *more, "name=c"]) == 0
    assert "6 runs, 4 already stored, 2 to run" in capsys.readouterr().out
    assert len(record_files(tmp_path, "c")) == 4


def test_parts_union_instance_lists_and_collections(tmp_path):
    parts = (
        "+parts={a:{instance:{kind:list,items:[{kind:uniform,n:10,seed:3},"
        "{kind:collection,name:LD,ids:[LD40-1,LD40-2]}]}},"
        "b:{instance:{kind:collection,name:LD,n:[40],ids:[2,3]}}}"
    )
    plan = build_plan(compose_study(tmp_path, ["solver=delaunay", parts]))
    ids = [r.instance.id for r in plan.runs]
    # LD40-2 is in both parts: one run (same key), listed under the first part.
    assert sorted(ids) == sorted({*ids}) and len(ids) == 4
    assert {r.part for r in plan.runs if r.instance.id == "LD40-2"} == {"a"}
    assert {"LD40-1", "LD40-2", "LD40-3"} <= set(ids)
    plan = build_plan(
        compose_study(tmp_path, ["solver=delaunay", parts, "+parts.b.solver={name:greedy}"])
    )
    assert {r.solver for r in plan.runs if r.part == "b"} == {"greedy"}


PAPER_EXPERIMENTS = [
    "dorzan2012",
    "dorzan2012_smoke",
    "dorzan2012_elitist",
    "dorzan2012_euclidean",
    "qin1997",
    "qin1997_smoke",
]


@pytest.mark.parametrize("name", PAPER_EXPERIMENTS)
def test_paper_experiments_compose_and_plan(tmp_path, name):
    plan = build_plan(compose_study(tmp_path, [f"+experiment={name}"]))
    assert plan.experiment == ("dorzan2012" if name == "dorzan2012_elitist" else name)
    aco = [r for r in plan.runs if r.solver == "aco"]
    baselines = {s: sum(r.solver == s for r in plan.runs) for s in ("greedy", "delaunay", "exact")}
    if name.startswith("dorzan2012"):
        # Every instance gets the three baselines (Table VI and the optimum).
        assert set(baselines.values()) == {plan.n_instances}
    if name == "dorzan2012":
        assert len(aco) == 16 * 12 * 30 == 5760
        assert {r.weight for r in plan.runs} == {"squared"}
    if name == "dorzan2012_elitist":
        # The e sweep adds the six elit = 1 settings per e, on seeds 0-9, to the same study.
        extra = [r for r in aco if r.params["elitist_weight"] != 1.0]
        assert len(extra) == 4 * 6 * 3 * 10 and {r.seed for r in extra} == set(range(10))
        assert len(aco) == 5760 + len(extra)
    if name == "dorzan2012_euclidean":
        assert len(aco) == 8 * 12 * 30 and {r.weight for r in plan.runs} == {"euclidean"}
    if name == "dorzan2012_smoke":
        assert len(aco) == 3 * 8 * 2
        assert {r.params["cycles"] for r in aco} == {1000}  # the paper's colony
    if name == "qin1997":
        example3 = [r for r in plan.runs if r.solver == "ga" and r.instance.n == 40]
        assert {r.params["popsize"] for r in example3} == {10, 20, 30, 40, 50, 60, 80}
        assert {r.params["C"] for r in example3} == {0.1, 0.2, 0.3, 0.4, 0.5}
        # 3 examples x 20 seeds, 3 x (greedy, Delaunay, exact), the sweeps less the
        # default setting (popsize 50, C 0.4) that the examples part already holds.
        assert len(plan.runs) == 3 * 20 + 3 * 3 + 6 * 20 + 4 * 20
        assert len({r.key for r in plan.runs}) == len(plan.runs)


def test_solver_schema_mirrors_the_params_dataclass():
    from dataclasses import dataclass, field

    from omegaconf import OmegaConf
    from omegaconf.errors import ValidationError

    from mwt.runner.config import solver_schema

    @dataclass
    class P:
        rate: float = 0.5
        count: int = 3
        flag: bool = True
        mode: str = "a"
        limit: float | None = None
        kind: Literal["x", "y"] = "x"
        sizes: list[int] = field(default_factory=lambda: [1, 2])

    conf = OmegaConf.structured(solver_schema("toy", P))
    assert OmegaConf.to_container(conf) == {
        "name": "toy",
        "rate": 0.5,
        "count": 3,
        "flag": True,
        "mode": "a",
        "limit": None,
        "kind": "x",
        "sizes": [1, 2],
    }
    conf.rate = 1  # coerced to the field's type: one key for 1 and 1.0
    assert conf.rate == 1.0 and isinstance(conf.rate, float)
    conf.limit = 2
    assert conf.limit == 2.0
    with pytest.raises(ValidationError):
        conf.count = "many"
    with pytest.raises(Exception, match="nosuch"):
        conf.nosuch = 1


def test_per_instance_precomputation_is_reused_across_runs(tmp_path, monkeypatch):
    # 10 instances (more than the ACO's 8-entry cache) x 2 settings x 2 seeds: only the
    # instance-major order of the plan makes each instance's precomputation happen once.
    import mwt.solvers.aco as aco_mod

    built = []
    sizes = []
    real = aco_mod._core.AcoInstance

    def counting(pts, *args):
        built.append(pts.shape[0])
        sizes.append(aco_mod.CACHE.size)
        return real(pts, *args)

    monkeypatch.setattr(aco_mod._core, "AcoInstance", counting)
    monkeypatch.setattr(aco_mod.CACHE, "_entries", type(aco_mod.CACHE._entries)())
    study = [
        "solver=aco",
        "solver.cycles=2",
        "solver.ants=2",
        "+grid.beta=[1.0,5.0]",
        "repeats=2",
        "instance=collection",
        "instance.n=40",
        "name=cache",
    ]
    s = run_study(compose_study(tmp_path, study))
    assert (s.done, s.failed) == (40, 0)
    assert len(built) == 10 and set(sizes) == {aco_mod.DEFAULT_CACHE_SIZE}

    # runner.instance_cache: applied for the study's duration, and it changes no output bit
    aco_mod.CACHE.clear()
    built.clear()
    sizes.clear()
    small = run_study(compose_study(tmp_path / "small", [*study, "runner.instance_cache=1"]))
    assert (small.done, small.failed) == (40, 0)
    assert len(built) == 10 and set(sizes) == {1}
    assert aco_mod.CACHE.size == aco_mod.DEFAULT_CACHE_SIZE  # restored afterwards
    a = load_runs("cache", base=tmp_path).set_index("key").sort_index()
    b = load_runs("cache", base=tmp_path / "small").set_index("key").sort_index()
    assert list(a.index) == list(b.index)  # the same run keys
    assert list(a["best_weight"]) == list(b["best_weight"])
    ra = RunStore.for_experiment("cache", tmp_path)
    rb = RunStore.for_experiment("cache", tmp_path / "small")
    for key in a.index:
        assert np.array_equal(ra.read(ra.path(key))["edges"], rb.read(rb.path(key))["edges"])
    with pytest.raises(PlanError, match=r"runner.instance_cache = 0: give a whole number"):
        run_study(compose_study(tmp_path, [*study, "runner.instance_cache=0"]))


def test_stored_configs_with_other_kinds_null_fields_still_plan(tmp_path):
    # Study configs written before the per-kind instance schemas carry every kind's
    # fields, unused ones null; re-planning them (the report does) must still work.
    from mwt.runner.instances import InstanceConfigError, checked_instance_conf

    old = {
        "kind": "collection",
        "ids": ["LD40-1"],
        "seed": None,
        "params": {},
        "path": None,
        "dedupe": False,
        "items": [],
    }
    assert checked_instance_conf(old)["ids"] == ["LD40-1"]
    with pytest.raises(InstanceConfigError, match="not a field of instance kind 'collection'"):
        checked_instance_conf({**old, "seed": 3})


def test_start_time_is_datetime_isoformat_in_milliseconds(monkeypatch):
    import time
    from datetime import UTC, datetime

    from mwt.runner import execute

    # the same string as datetime's, including across a second and a day boundary
    for ns in (1_798_077_599_999_000_000, 1_798_077_600_000_123_456, 1_798_077_600_042_999_999):
        monkeypatch.setattr(time, "time_ns", lambda ns=ns: ns)
        want = datetime.fromtimestamp(ns // 1000 / 1e6, UTC).isoformat(timespec="milliseconds")
        assert execute.start_time() == want
    monkeypatch.undo()
    before = datetime.now(UTC).isoformat(timespec="milliseconds")
    now = execute.start_time()
    assert before <= now <= datetime.now(UTC).isoformat(timespec="milliseconds")
