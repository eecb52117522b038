"""`mwt tune` with real processes: two workers on one SQLite / journal /
PostgreSQL storage, a worker SIGKILLed mid-trial, the CLI's exit status."""

from __future__ import annotations

import glob
import json
import os
import pwd
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import pytest
from optuna.trial import TrialState
from tune_helpers import TINY, compose_tune, load_study, states, tune_cli

from mwt.store import RunStore
from mwt.tuning.task import run_tuning

#: trials of ~0.6 s (4 runs of 2,000 cycles on LD40), so that two workers overlap:
#: with trials of 40-80 ms (40 cycles) a worker that started 0.1 s earlier could
#: take all 8 trials (seen once in CI, 2026-12-16)
PARALLEL = [*TINY, "budget.cycles=2000", "budget.ants=10", "n_workers=2"]


def _check_exact(study, n):
    trials = study.get_trials(deepcopy=False)
    numbers = [t.number for t in trials]
    assert len(numbers) == len(set(numbers)) == n, numbers  # no duplicate numbers
    assert states(study) == {"COMPLETE": n}
    return {t.user_attrs["worker"] for t in trials}


@pytest.mark.parametrize(
    "storage",
    ["sqlite", pytest.param("journal", marks=pytest.mark.slow)],  # same code path
)
def test_two_worker_processes_finish_exactly_n_trials(tmp_path, storage):
    over = [*PARALLEL, "n_trials=8"] + (["storage.url=journal"] if storage == "journal" else [])
    summary = run_tuning(compose_tune(tmp_path, over))
    assert summary.ok and summary.ran == 8, summary.text()
    file = tmp_path / "tune_test" / ("journal.log" if storage == "journal" else "optuna.db")
    assert file.is_file()
    workers = _check_exact(load_study(tmp_path, over), 8)
    assert len(workers) == 2, workers  # both processes ran trials
    stored = _keys(tmp_path / "tune_test" / "runs")
    assert len(stored) == len(set(stored)) == 8 * 4  # each run stored once, in segments


def test_a_worker_killed_mid_trial_leaves_a_usable_study(tmp_path):
    over = [
        *TINY,
        "instance.ids=[LD120-1]",
        "repeats=6",
        "budget.cycles=300",
        "budget.ants=10",
        "n_trials=2",
        "storage.heartbeat_interval=1",
        "storage.grace_period=2",
    ]
    proc = tune_cli(tmp_path, over, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        runs = tmp_path / "tune_test" / "runs"
        deadline = time.monotonic() + 180
        while True:  # until the first trial has stored some of its 6 runs, not all
            assert proc.poll() is None, proc.communicate()[1]
            assert time.monotonic() < deadline, "no trial started"
            if 1 <= _stored(runs) <= 3:
                break
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
    killed = load_study(tmp_path, over).trials[0]
    assert killed.state == TrialState.RUNNING  # died with its worker
    stored = _stored(runs)  # whole lines of its segment (a torn one is not a record)
    assert RunStore(tmp_path / "tune_test").scan() == (set(_keys(runs)), set())
    summary = run_tuning(compose_tune(tmp_path, over))  # another worker goes on
    study = load_study(tmp_path, over)
    assert summary.ok and states(study) == {"FAIL": 1, "COMPLETE": 2}
    failed = study.trials[0]
    assert failed.state == TrialState.FAIL and failed.number == 0
    (retry,) = [t for t in study.trials if "failed_trial" in t.system_attrs]
    assert retry.system_attrs["failed_trial"] == 0 and retry.params == failed.params
    # the retry read back the runs the killed worker had stored
    assert retry.user_attrs["runs_executed"] < 6
    # and the resumed worker ran exactly the others (trial 1 may have the same setting
    # as trial 0: the resumed sampler starts from the same seed), each once
    executed = sum(t.user_attrs.get("runs_executed", 0) for t in study.trials)
    assert executed == len(_keys(runs)) - stored
    assert len(_keys(runs)) == len(set(_keys(runs)))  # no run stored twice
    assert study.best_trial.number in (1, 2)


def _keys(runs: Path) -> list[str]:
    """The keys of the whole record lines of the study's segments."""
    out = []
    for seg in runs.glob("segments/*.jsonl"):
        data = seg.read_bytes()
        out += [json.loads(line)["key"] for line in data[: data.rfind(b"\n") + 1].splitlines()]
    return out


def _stored(runs: Path) -> int:
    return sum(seg.read_bytes().count(b"\n") for seg in runs.glob("segments/*.jsonl"))


def test_the_cli_exits_2_before_any_trial_on_a_bad_config(tmp_path):
    bad = tune_cli(tmp_path, [*TINY, "space.beta.low=-3"])
    assert bad.returncode == 2, bad.stderr
    assert "space.beta.low = -3.0 is outside the solver's range" in bad.stderr
    assert "no trial was run" in bad.stderr
    missing = tune_cli(tmp_path, ["+tune=nope"])
    assert missing.returncode == 2 and "conf/tune/" in missing.stderr, missing.stderr
    assert not list(tmp_path.rglob("optuna.db")) and not list(tmp_path.rglob("runs"))


# -- PostgreSQL: a real server on loopback, started for the test ------------------------


def _pg_bin(name: str) -> str | None:
    found = shutil.which(name) or sorted(glob.glob(f"/usr/lib/postgresql/*/bin/{name}"))
    return (found[-1] if isinstance(found, list) else found) or None


@pytest.fixture(scope="module")
def postgres_url():
    initdb, pg_ctl = _pg_bin("initdb"), _pg_bin("pg_ctl")
    if not (initdb and pg_ctl):
        pytest.skip("no PostgreSQL server here (initdb/pg_ctl): apt-get install postgresql")
    try:
        import psycopg  # noqa: F401
    except ModuleNotFoundError:
        pytest.skip("the PostgreSQL driver psycopg is not installed (pip install psycopg[binary])")
    run_as: list[str] = []
    user = None
    if os.geteuid() == 0:  # the server refuses to run as root
        try:
            user = pwd.getpwnam("postgres")
        except KeyError:
            pytest.skip("running as root and there is no 'postgres' user to run the server")
        run_as = ["runuser", "-u", "postgres", "--"]
    home = Path(tempfile.mkdtemp(prefix="mwt-pg-"))
    os.chmod(home, 0o755)
    data = home / "data"
    if user is not None:
        os.chown(home, user.pw_uid, user.pw_gid)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    init = subprocess.run(
        [*run_as, initdb, "-D", str(data), "-A", "trust", "-U", "mwt", "--no-sync"],
        capture_output=True,
        text=True,
    )
    if init.returncode != 0:
        shutil.rmtree(home, ignore_errors=True)
        pytest.skip(f"initdb failed: {init.stderr.strip()[:300]}")
    opts = f"-p {port} -k {home} -c listen_addresses=127.0.0.1 -c fsync=off"
    start = subprocess.run(
        [*run_as, pg_ctl, "-D", str(data), "-o", opts, "-l", str(home / "log"), "-w", "start"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    if start.returncode != 0:
        log = (home / "log").read_text() if (home / "log").exists() else start.stderr
        shutil.rmtree(home, ignore_errors=True)
        pytest.skip(f"the PostgreSQL server did not start: {log.strip()[-300:]}")
    try:
        yield f"postgresql+psycopg://mwt@127.0.0.1:{port}/postgres"
    finally:
        subprocess.run([*run_as, pg_ctl, "-D", str(data), "-m", "immediate", "stop"], timeout=60)
        shutil.rmtree(home, ignore_errors=True)


def test_two_workers_on_a_postgresql_server(tmp_path, postgres_url):
    over = [*PARALLEL, "n_trials=6", f"storage.url={postgres_url}"]
    summary = run_tuning(compose_tune(tmp_path, over))
    assert summary.ok and summary.ran == 6, summary.text()
    assert "postgresql+psycopg://mwt@127.0.0.1" in summary.storage
    assert len(_check_exact(load_study(tmp_path, over), 6)) == 2
    assert not list(tmp_path.rglob("*.db"))  # the study is on the server
