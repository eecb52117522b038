"""Runs that can be trusted later (issue 16): corrupt records are quarantined and
redone, every job's config is kept, and a full disk fails cleanly."""

from __future__ import annotations

import shutil
import subprocess
import uuid
import warnings
from pathlib import Path

import pytest
from runner_helpers import cli, compose_study, record_files, stable_records

import mwt
from mwt.runner.study import run_study
from mwt.store import RunStore, study_configs

STUDY = ["name=q", "solver=delaunay", "instance.n=12", "instance.seed=[0,1,2,3,4]"]


def _damage(base: Path) -> tuple[list[Path], dict]:
    """Truncate one record, empty another, put a third's content under a fourth's name."""
    files = record_files(base, "q")
    assert len(files) == 5
    before = stable_records(base, "q")
    truncated, emptied, moved, victim = files[:4]
    truncated.write_text(truncated.read_text()[:100])
    emptied.write_text("")
    victim.write_text(moved.read_text())  # mismatched key
    return [truncated, emptied, victim], before


def test_corrupt_records_are_quarantined_and_redone_on_resume(tmp_path):
    assert run_study(compose_study(tmp_path, STUDY)).done == 5
    bad, before = _damage(tmp_path)
    with pytest.warns(RuntimeWarning) as caught:
        s = run_study(compose_study(tmp_path, STUDY))
    assert (s.done, s.skipped, s.failed) == (3, 2, 0), s.text()
    text = "\n".join(str(w.message) for w in caught)
    for p, why in zip(bad, ["", "empty file", "not the file's"], strict=True):
        assert f"{p}: corrupt record (" in text and why in text
    assert "3 corrupt record(s) moved to" in s.text()
    quarantined = sorted(p.name for p in (tmp_path / "q" / "quarantine").iterdir())
    assert quarantined == sorted(p.name for p in bad)
    assert stable_records(tmp_path, "q") == before  # redone bit for bit
    again = run_study(compose_study(tmp_path, STUDY))
    assert (again.done, again.skipped, again.corrupt) == (0, 5, [])


def test_a_dry_run_counts_corrupt_records_as_to_run_and_moves_nothing(tmp_path):
    run_study(compose_study(tmp_path, STUDY))
    bad, _ = _damage(tmp_path)
    s = run_study(compose_study(tmp_path, [*STUDY, "runner.dry_run=true"]))
    assert s.skipped == 2 and len(s.corrupt) == 3, s.text()
    assert all(p.exists() for p in bad) and not (tmp_path / "q" / "quarantine").exists()


def test_the_real_command_resumes_over_corrupt_records_and_report_skips_them(
    tmp_path, monkeypatch, capsys
):
    from mwt import cli as mwt_cli

    run_study(compose_study(tmp_path, STUDY))
    bad, before = _damage(tmp_path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        df = mwt.load_runs("q", base=tmp_path)
    assert len(df) == 2
    shown = "\n".join(str(w.message) for w in caught)
    assert all(f"{p}: corrupt record (" in shown for p in bad)
    args = ["report", "q", "--base", str(tmp_path), "--out", str(tmp_path / "r"), "--no-optima"]
    assert mwt_cli.main(args) == 0
    err = capsys.readouterr().err
    assert all(f"mwt: warning: {p}: corrupt record (" in err for p in bad), err
    assert "Provenance" in (tmp_path / "r" / "q" / "index.md").read_text()
    out = cli(tmp_path, STUDY)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "3 done, 2 skipped" in out.stdout and "3 corrupt record(s)" in out.stdout
    assert all(str(p) in out.stderr for p in bad) and "Traceback" not in out.stderr
    assert stable_records(tmp_path, "q") == before


# --- study configs -----------------------------------------------------------------


def test_every_job_config_of_a_sweep_is_kept(tmp_path, monkeypatch):
    from mwt.runner.app import main

    monkeypatch.setenv("MWT_EXPERIMENTS", str(tmp_path))
    base = ["runner.progress=false", "name=c", "solver=delaunay", "instance.n=10"]
    assert main([*base, "-m", "weight=euclidean,squared", "runner.shards=2"]) == 0
    assert main([*base, "instance.n=14"]) == 0  # more instances, later
    configs = study_configs(tmp_path / "c")
    # one config per distinct job (the two shards of a job share one), oldest first
    assert [(c["weight"], c["instance"]["n"]) for c in configs[:2]] in (
        [("euclidean", 10), ("squared", 10)],
        [("squared", 10), ("euclidean", 10)],
    )
    assert (configs[2]["weight"], configs[2]["instance"]["n"]) == ("euclidean", 14)
    assert len(configs) == 3 and all("runner" not in c for c in configs)
    from mwt.runner.plan import build_plan

    planned = {r.key for c in configs for r in build_plan(c).runs}
    assert len(planned) == 3
    assert planned == {p.name.split(".")[0] for p in record_files(tmp_path, "c")}
    assert (tmp_path / "c" / "study.yaml").is_file()  # the last job's, as before


def test_study_configs_of_an_older_study_is_its_study_yaml(tmp_path):
    s = run_study(compose_study(tmp_path, STUDY))
    shutil.rmtree(s.store / "configs")  # what a study made before this version has
    (configs,) = study_configs(s.store)
    assert configs["name"] == "q" and configs["instance"]["seed"] == [0, 1, 2, 3, 4]
    assert study_configs(tmp_path / "nothing") == []


# --- a full disk ---------------------------------------------------------------------


@pytest.fixture
def small_disk(tmp_path):
    """A 3 MB tmpfs (needs root and a kernel that lets this container mount)."""
    mnt = tmp_path / f"small-{uuid.uuid4().hex[:6]}"
    mnt.mkdir()
    if shutil.which("mount") is None:
        pytest.skip("no mount command to make a small tmpfs")
    r = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=3m", "tmpfs", str(mnt)],
        capture_output=True,
        text=True,
    )
    if r.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs here ({r.stderr.strip() or 'not root'})")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], check=False)


# Each record holds ~12,000 edges (~130 KB): the 3 MB disk is full after about 20.
FILLING = [
    "name=full",
    "solver=delaunay",
    "instance.n=4000",
    "+instance.params.general_position=false",
    "instance.seed=[" + ",".join(map(str, range(40))) + "]",
]


def test_a_full_disk_is_one_clear_line_and_leaves_no_temp_file(small_disk):
    out = cli(small_disk, FILLING)
    text = out.stdout + out.stderr
    assert out.returncode != 0, text
    assert "Traceback" not in text, text
    stored = len(record_files(small_disk, "full"))
    assert 0 < stored < 40
    line = [s for s in text.splitlines() if "no space left on device while writing" in s]
    assert len(line) == 1, text
    assert f"{stored} of the study's 40 runs are stored" in line[0]
    assert "rerun the same command to resume" in line[0]
    leftovers = [p for p in small_disk.rglob("*") if p.name.endswith(".tmp")]
    assert leftovers == []
    for p in record_files(small_disk, "full"):
        RunStore(small_disk / "full").read(p)  # every stored record is whole


# --- fsync -----------------------------------------------------------------------


def test_fsync_writes_the_same_record(tmp_path):
    plain = run_study(compose_study(tmp_path, [*STUDY, "name=a"]))
    synced = run_study(compose_study(tmp_path, [*STUDY, "name=b", "runner.fsync=true"]))
    assert plain.done == synced.done == 5
    assert stable_records(tmp_path, "a") == stable_records(tmp_path, "b")
