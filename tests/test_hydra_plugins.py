"""mwt's Hydra plugins in isolation (their use by `mwt run` is in test_faults.py)."""

from __future__ import annotations

import os

import pytest

from hydra_plugins.mwt_launchers.local_launcher import LocalLauncher
from hydra_plugins.mwt_launchers.shard_sweeper import distinct_jobs


def test_local_launcher_rejects_bad_settings_with_the_field_name():
    with pytest.raises(ValueError, match=r"hydra.launcher.n_jobs=0: need at least 1 worker"):
        LocalLauncher(n_jobs=0)
    with pytest.raises(ValueError, match=r"start_method='spawn': use one of"):
        LocalLauncher(start_method="spawn")


def test_local_launcher_uses_one_worker_per_job_and_at_most_the_cores():
    cores = len(os.sched_getaffinity(0))
    assert LocalLauncher().workers(64) == cores
    assert LocalLauncher().workers(1) == 1
    assert LocalLauncher(n_jobs=8).workers(64) == 8  # an explicit count is kept
    assert LocalLauncher(n_jobs=8).workers(3) == 3
    assert LocalLauncher(n_jobs=8).workers(0) == 1
    assert LocalLauncher(start_method="fork").forks()
    assert not LocalLauncher(start_method="loky").forks()


def test_sweeper_checks_one_job_per_set_of_overrides_beyond_the_shard():
    batch = [
        ["runner.shard=0", "solver.rho=0.5", "name=x"],
        ["runner.shard=1", "solver.rho=0.5", "name=x"],
        ["runner.shard=0", "solver.rho=1.5", "name=x"],
        ["runner.shard=1", "solver.rho=1.5", "name=x"],
    ]
    assert distinct_jobs(batch) == [batch[0], batch[2]]
    assert distinct_jobs([]) == []
