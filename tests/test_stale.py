"""Records outlive code: solver versions in records, and the resume policy for them."""

from __future__ import annotations

import dataclasses
import json
import sys

import pytest
from runner_helpers import compose_study

from mwt.runner.study import StaleRunsError, check_study, run_study
from mwt.solvers.registry import SOLVERS, get_solver
from mwt.store import RunStore, load_runs

STUDY = ["solver=greedy", "instance.n=[10,12]", "instance.seed=[0,1]", "name=st"]


def _bump(monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    """Pretend the solver's code changed behaviour (its version went up)."""
    spec = get_solver(name)
    monkeypatch.setitem(SOLVERS, name, dataclasses.replace(spec, version=spec.version + 1))


def test_records_carry_solver_version_and_provenance(tmp_path):
    run_study(compose_study(tmp_path, STUDY))
    df = load_runs("st", base=tmp_path)
    assert set(df["solver_version"]) == {"greedy/1"}
    row = df.iloc[0]
    assert row["python"] == ".".join(map(str, sys.version_info[:3]))
    assert set(row["versions"]) == {"numpy", "scipy", "pandas", "hydra-core", "optuna"}
    assert all(isinstance(v, str) for v in row["versions"].values())
    assert row["git_dirty"] in (True, False, None)


def test_resume_stops_on_runs_of_another_version_by_default(tmp_path, monkeypatch):
    cfg = compose_study(tmp_path, STUDY)
    run_study(cfg)
    _bump(monkeypatch, "greedy")
    with pytest.raises(
        StaleRunsError,
        match=r"4 stored runs were made by another version "
        r"of greedy \(greedy/1: 4; this code is greedy/2\)",
    ):
        run_study(cfg)
    with pytest.raises(StaleRunsError, match="runner.stale=rerun"):
        check_study(cfg)  # the sweeper's check, before anything is launched


def test_stale_keep_and_rerun(tmp_path, monkeypatch):
    run_study(compose_study(tmp_path, STUDY))
    _bump(monkeypatch, "greedy")
    kept = run_study(compose_study(tmp_path, [*STUDY, "runner.stale=keep"]))
    assert (kept.done, kept.skipped) == (0, 4) and "keeping them" in kept.text()
    assert set(load_runs("st", base=tmp_path)["solver_version"]) == {"greedy/1"}
    redone = run_study(compose_study(tmp_path, [*STUDY, "runner.stale=rerun"]))
    assert (redone.done, redone.skipped) == (4, 0) and "rerunning them" in redone.text()
    assert set(load_runs("st", base=tmp_path)["solver_version"]) == {"greedy/2"}
    again = run_study(compose_study(tmp_path, STUDY))  # now current: plain resume
    assert (again.done, again.skipped) == (0, 4) and not again.stale


def test_unversioned_records_count_as_another_version(tmp_path):
    cfg = compose_study(tmp_path, STUDY)
    run_study(cfg)
    store = RunStore(tmp_path / "st")
    path = store.record_paths()[0]
    rec = json.loads(path.read_text())
    rec.pop("solver_version")  # a record from before solver versions existed
    path.write_text(json.dumps(rec))
    with pytest.raises(StaleRunsError, match=r"1 stored runs .* \(unversioned: 1;"):
        run_study(cfg)


def test_unknown_stale_policy_is_rejected(tmp_path):
    from mwt.runner.plan import PlanError

    with pytest.raises(PlanError, match="runner.stale: 'sometimes' is not one of"):
        check_study(compose_study(tmp_path, [*STUDY, "runner.stale=sometimes"]))
