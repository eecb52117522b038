"""Faults with real subprocesses: SIGKILL and resume, concurrent studies, launchers,
and bad input that must fail before anything runs."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest
from runner_helpers import cli, record_files, stable_records

# Enough work per run (Delaunay + validation + a record of ~3n edges) to kill mid-study.
BIG = [
    "solver=delaunay",
    "instance.n=4000",
    "+instance.params.general_position=false",  # fast generation: time goes to runs
    "instance.seed=[" + ",".join(map(str, range(30))) + "]",
]


def _summary_counts(stdout: str) -> dict[str, int]:
    m = re.search(
        r"(\d+) done, (\d+) skipped .*?, (\d+) left to another process, (\d+) failed", stdout
    )
    assert m, stdout
    return dict(zip(["done", "skipped", "busy", "failed"], map(int, m.groups()), strict=True))


def _assert_store_clean(base, name, total):
    files = record_files(base, name)
    keys = [p.name.split(".")[0] for p in files]
    assert len(keys) == total and len(set(keys)) == total  # each run exactly once
    for p in files:
        rec = json.loads(p.read_text())  # no corrupt or partial record
        assert rec["key"] == p.name.split(".")[0] and rec["status"] == "ok"
    leftovers = [p for p in (base / name / "runs").rglob("*") if p.is_file() and p not in files]
    claims = base / name / "runs" / ".claims"  # the claims' lock file: always empty
    assert not claims.exists() or claims.stat().st_size == 0
    assert not [p for p in leftovers if not p.name.endswith(".tmp") and p != claims]


def test_sigkill_halfway_then_resume(tmp_path):
    total = 30
    proc = cli(tmp_path, [*BIG, "name=k"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 240
    while len(record_files(tmp_path, "k")) < total // 6:  # early: margin for a slow poll
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "study made no progress"
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = len(record_files(tmp_path, "k"))
    assert before < total, "the study finished before it was killed; make it bigger"
    out = cli(tmp_path, [*BIG, "name=k"])
    assert out.returncode == 0, out.stderr
    counts = _summary_counts(out.stdout)
    assert counts["skipped"] == before and counts["done"] == total - before, (before, out.stdout)
    _assert_store_clean(tmp_path, "k", total)
    assert not list((tmp_path / "k" / "runs").rglob("*.tmp"))  # stale temp cleaned up


def test_two_concurrent_studies_share_the_work(tmp_path):
    total = 30
    procs = [
        cli(tmp_path, [*BIG, "name=two"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        for _ in range(2)
    ]
    outs = [p.communicate(timeout=300) for p in procs]
    assert all(p.returncode == 0 for p in procs), outs
    counts = [_summary_counts(o[0]) for o in outs]
    # Every run was executed by exactly one of the two processes.
    assert sum(c["done"] for c in counts) == total
    assert all(c["done"] + c["skipped"] + c["busy"] == total for c in counts)
    _assert_store_clean(tmp_path, "two", total)


def test_sigkill_of_a_forked_worker_fails_the_launch_cleanly_then_resume(tmp_path):
    total = 30
    local = ["-m", "runner.shards=2", "hydra/launcher=local"]
    proc = cli(tmp_path, [*BIG, "name=w", *local], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    children = f"/proc/{proc.pid}/task/{proc.pid}/children"
    deadline = time.monotonic() + 240
    while len(record_files(tmp_path, "w")) < total // 6:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "study made no progress"
        time.sleep(0.005)
    workers = Path(children).read_text().split()
    assert len(workers) == 2, workers
    os.kill(int(workers[0]), signal.SIGKILL)
    out, err = proc.communicate(timeout=120)  # the launcher notices; it does not hang
    assert proc.returncode == 1 and "a worker process died" in out + err, out + err
    before = len(record_files(tmp_path, "w"))
    assert before < total, "the study finished before its worker was killed; make it bigger"
    again = cli(tmp_path, [*BIG, "name=w", *local])
    assert again.returncode == 0, again.stdout + again.stderr
    _assert_store_clean(tmp_path, "w", total)


def _alive(pid: int) -> bool:
    """Is ``pid`` a live process (not gone, not a zombie waiting for its reaper)?"""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except FileNotFoundError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] not in ("Z", "X")


def test_sigkill_of_the_local_launcher_kills_its_workers(tmp_path):
    local = ["-m", "runner.shards=2", "hydra/launcher=local"]
    # Output to a file, not a pipe: surviving workers would hold a pipe open.
    log = (tmp_path / "launcher.log").open("w")
    proc = cli(tmp_path, [*BIG, "name=o", *local], stdout=log, stderr=subprocess.STDOUT)
    children = Path(f"/proc/{proc.pid}/task/{proc.pid}/children")
    deadline = time.monotonic() + 240
    while len(record_files(tmp_path, "o")) < 2:
        assert proc.poll() is None, (tmp_path / "launcher.log").read_text()
        assert time.monotonic() < deadline, "study made no progress"
        time.sleep(0.005)
    workers = [int(w) for w in children.read_text().split()]
    assert len(workers) == 2, workers
    proc.send_signal(signal.SIGKILL)  # the launcher only
    proc.wait()
    log.close()
    deadline = time.monotonic() + 10
    while any(map(_alive, workers)) and time.monotonic() < deadline:
        time.sleep(0.05)
    survivors = [w for w in workers if _alive(w)]
    for w in survivors:  # do not leave them running whatever the verdict
        os.kill(w, signal.SIGKILL)
    assert not survivors, "workers outlived their launcher"
    assert len(record_files(tmp_path, "o")) < 30  # they did not finish the study


STUDY = ["solver=delaunay", "instance.n=[20,30]", "instance.seed=[0,1,2]", "weight=squared"]
LAUNCHERS = {
    # mwt's launcher: workers forked from the launching process (one per shard and core)
    "local": ["-m", "runner.shards=2", "hydra/launcher=local"],
    # the same launcher on its loky path (what it does off Linux)
    "local_loky": [
        "-m",
        "runner.shards=2",
        "hydra/launcher=local",
        "hydra.launcher.start_method=loky",
    ],
    # the hydra-joblib-launcher plugin itself (loky)
    "joblib": ["-m", "runner.shards=2", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
    "submitit_local": [
        "-m",
        "runner.shards=2",
        "hydra/launcher=submitit_local",
        "hydra.launcher.timeout_min=5",
    ],
}


@pytest.mark.parametrize(
    "launcher",
    ["local", "local_loky", "joblib", pytest.param("submitit_local", marks=pytest.mark.slow)],
)
def test_launchers_give_identical_records(tmp_path, launcher):
    from runner_helpers import compose_study

    from mwt.runner.study import run_study

    # A stochastic solver too: same seed, same result under every launcher.
    study = [*STUDY, "+parts={dt:{},aco:{solver:{name:aco,cycles:3,ants:4},repeats:2}}"]
    assert run_study(compose_study(tmp_path, [*study, "name=basic"])).ok  # basic, in-process
    other = cli(tmp_path, [*study, f"name={launcher}", *LAUNCHERS[launcher]])
    assert other.returncode == 0, other.stdout + other.stderr
    ref = stable_records(tmp_path, "basic")
    assert len(ref) == 6 + 12
    assert stable_records(tmp_path, launcher) == ref
    for shard in ("0", "1"):  # deterministic sweep dirs, no timestamps
        assert (tmp_path / launcher / "hydra" / "multirun" / shard / ".hydra").is_dir()


BAD_INPUT = {
    "unknown solver": (["solver=nosuch"], "Could not find 'solver/nosuch'"),
    "unknown group": (["instancez=uniform"], "instancez"),
    "unknown field": (["solver=delaunay", "solver.rho=0.5"], "solver.rho"),
    "unknown top-level field": (["repeatz=3"], "repeatz"),
    "wrong type": (["repeats=many"], "repeats"),
    "out-of-range repeats": (["repeats=0"], "repeats: 0 is out of range (allowed: >= 1)"),
    "out-of-range n": (["instance.n=2"], "instance.n: 2 is out of range (allowed: >= 3)"),
    "unknown weight": (["weight=cubic"], "unknown weight 'cubic'"),
    "unknown instance kind": (["instance.kind=spiral"], "unknown kind 'spiral'"),
    "bad shard": (["runner.shards=0"], "need 0 <= shard < shards"),
    "unknown grid parameter": (["solver=greedy", "+grid.foo=[1,2]"], "Key 'foo' not in"),
    "empty grid list": (["+grid.foo=[]"], "grid.foo: expected a non-empty list"),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUT))
def test_bad_input_fails_before_anything_runs(tmp_path, monkeypatch, capsys, case):
    from mwt.runner.app import main

    overrides, message = BAD_INPUT[case]
    monkeypatch.setenv("MWT_EXPERIMENTS", str(tmp_path))
    rc = main(["runner.progress=false", "name=bad", "instance.n=10", *overrides])
    out = capsys.readouterr()
    assert rc == 1
    assert message in out.err + out.out
    assert "Traceback" not in out.err
    assert record_files(tmp_path, "bad") == []


def test_failed_jobs_of_a_multirun_fail_the_command(tmp_path, monkeypatch, capsys):
    rc, text = _main(tmp_path, monkeypatch, capsys, ["weight=cubic", "-m", "runner.shards=2"])
    assert rc == 1 and "unknown weight 'cubic'" in text
    assert record_files(tmp_path, "bad") == []


@pytest.mark.parametrize("launcher", ["basic", "local"])
def test_a_bad_value_in_a_multirun_sweep_fails_before_any_job_runs(tmp_path, launcher):
    # The sweeper plans every distinct job first: the valid rho=0.5 job does not run either.
    sweep = ["solver=aco", "solver.cycles=2", "solver.ants=2", "instance.n=12", "name=sweep"]
    extra = ["hydra/launcher=local"] if launcher == "local" else []
    out = cli(tmp_path, [*sweep, "-m", "solver.rho=0.5,1.5", "runner.shards=2", *extra])
    assert out.returncode == 1, out.stdout + out.stderr
    assert "solver.rho = 1.5: allowed float in (0, 1]" in out.stdout + out.stderr
    assert "nothing was run" in out.stdout + out.stderr
    assert record_files(tmp_path, "sweep") == []
    assert not (tmp_path / "sweep" / "hydra" / "multirun" / "0").exists()  # no job started


def test_bad_input_exit_status_of_the_real_command(tmp_path):
    out = cli(tmp_path, ["name=bad", "solver=delaunay", "instance.n=[10,2]"])
    assert out.returncode == 1
    assert "instance.n: 2 is out of range (allowed: >= 3)" in out.stderr
    assert "nothing was run" in out.stderr and "Traceback" not in out.stderr
    assert record_files(tmp_path, "bad") == []


def _main(tmp_path, monkeypatch, capsys, args):
    from mwt.runner.app import main

    monkeypatch.setenv("MWT_EXPERIMENTS", str(tmp_path))
    rc = main(["runner.progress=false", "name=bad", *args])
    out = capsys.readouterr()
    return rc, out.err + out.out


def test_missing_and_malformed_instance_files(tmp_path, monkeypatch, capsys):
    bad = tmp_path / "bad.txt"
    bad.write_text("1 2\n3 oops\n5 6\n")
    good = tmp_path / "good.txt"
    good.write_text("0 0\n1 0\n0 1\n1 1\n")
    for paths, message in [
        (f"[{good},{tmp_path}/none.txt]", "no such file"),
        (f"[{good},{bad}]", "bad.txt:2"),
    ]:
        rc, text = _main(tmp_path, monkeypatch, capsys, ["instance=file", f"instance.path={paths}"])
        assert rc == 1 and message in text, text
        assert "nothing was run" in text
        assert record_files(tmp_path, "bad") == []


def test_unknown_collection_id(tmp_path, monkeypatch, capsys):
    args = ["instance=collection", "instance.ids=[LD40-1,LD40-99]"]
    rc, text = _main(tmp_path, monkeypatch, capsys, args)
    assert rc == 1 and "LD40-99" in text, text
    assert record_files(tmp_path, "bad") == []


@pytest.mark.parametrize(
    ("solver", "override", "field"),
    [
        ("aco", "+grid.rho=[0.5,1.5]", "rho"),
        ("ga", "solver.Pc=1.5", "Pc"),
        ("ga", "+grid.popsize=[30,1]", "popsize"),
    ],
)
def test_out_of_range_solver_parameter(tmp_path, monkeypatch, capsys, solver, override, field):
    rc, text = _main(tmp_path, monkeypatch, capsys, [f"solver={solver}", override])
    assert rc == 1 and field in text and "nothing was run" in text, text
    assert record_files(tmp_path, "bad") == []


@pytest.mark.slow
@pytest.mark.parametrize("name", ["dorzan2012_smoke", "qin1997_smoke"])
def test_paper_smoke_studies_run_and_resume(tmp_path, name):
    out = cli(tmp_path, [f"+experiment={name}"])
    assert out.returncode == 0, out.stdout + out.stderr
    again = cli(tmp_path, [f"+experiment={name}"])
    assert again.returncode == 0 and " 0 done," in again.stdout
    import mwt

    df = mwt.load_runs(name, base=tmp_path)
    assert df["valid"].all() and (df["status"] == "ok").all()
