"""``hydra/launcher=slurm`` on a real (one-node) SLURM cluster: a task cancelled
mid-study with ``scancel``, the command resubmitted, and the records compared
with the basic launcher's. Skipped, saying why, where the daemons cannot start
(tests/slurm_cluster.py; `.ci/run` installs the packages when it can)."""

from __future__ import annotations

import subprocess
import time

import pytest
from runner_helpers import cli, compose_study, record_files, stable_records
from slurm_cluster import ClusterUnavailable, start

from mwt.runner.study import run_study

pytestmark = pytest.mark.slow  # about 30 s: two launches of a job array and a basic run

STUDY = ["+experiment=qin1997_smoke"]
SLURM = ["-m", "hydra/launcher=slurm", "runner.shards=2", "hydra.launcher.timeout_min=10"]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    try:
        c = start(tmp_path_factory.mktemp("slurm"))
    except ClusterUnavailable as e:
        pytest.skip(f"no one-node SLURM cluster here: {e}")
    yield c
    c.stop()


def _wait(cond, timeout: float, what: str) -> None:  # type: ignore[no-untyped-def]
    deadline = time.monotonic() + timeout
    while not cond():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.1)


def test_a_cancelled_array_task_then_a_resubmission_store_the_basic_records(
    cluster, tmp_path, monkeypatch
):
    monkeypatch.setenv("SLURM_CONF", str(cluster.conf))  # for cli(), which copies os.environ
    assert run_study(compose_study(tmp_path, [*STUDY, "name=basic"])).ok
    total = len(record_files(tmp_path, "basic"))

    login = cli(
        tmp_path, [*STUDY, "name=s", *SLURM], stdout=subprocess.PIPE, stderr=subprocess.STDOUT
    )
    try:
        running = lambda: [j for j, st in cluster.jobs() if st == "RUNNING"]  # noqa: E731
        _wait(lambda: len(running()) == 2, 60, "both array tasks to run")
        _wait(lambda: record_files(tmp_path, "s"), 60, "the first record")
        task = sorted(running())[-1]
        assert task.endswith("_1"), cluster.jobs()
        out = cluster.run("scancel", task)
        assert out.returncode == 0, out.stderr
        _wait(lambda: not cluster.jobs(), 120, "the queue to empty")
        # Without accounting (sacct) the login process cannot learn that the
        # cancelled task ended: it would wait for its result. Stop it.
        try:
            login.wait(timeout=5)
        except subprocess.TimeoutExpired:
            login.kill()
            login.wait()
    finally:
        if login.poll() is None:
            login.kill()
            login.wait()
        assert login.stdout is not None
        log = login.stdout.read()
    before = len(record_files(tmp_path, "s"))
    assert 0 < before <= total, log

    again = cli(tmp_path, [*STUDY, "name=s", *SLURM], timeout=180)  # resubmit
    assert again.returncode == 0, again.stdout + again.stderr
    assert stable_records(tmp_path, "s") == stable_records(tmp_path, "basic")
    assert not cluster.jobs()
