"""Record segments (mwt/store/segments.py) with real processes and real files: torn
tails, a SIGKILLed writer, two writers at once, corrupt lines, which record of a
key counts, and the readers (load_runs, the report, resume) over segments."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from runner_helpers import compose_study

from mwt.analysis import write_report
from mwt.runner.study import run_study
from mwt.store import RunStore, load_runs
from mwt.store.files import dumps_bytes
from mwt.store.records import REQUIRED_FIELDS, SCHEMA_VERSION
from mwt.store.segments import SEGMENTS

ROOT = Path(__file__).resolve().parents[1]

#: a writer process: ``study ROOT KEYS PAUSE`` claims, looks up and "runs" (sleeps,
#: then writes) each key as the tuning worker does, printing the keys it ran;
#: ``torn ROOT KEYS`` writes two records, half of a third by hand, and waits
WRITER = textwrap.dedent(
    """
    import json, os, sys, time
    import numpy as np
    from mwt.store import RunStore
    from mwt.store.files import dumps_bytes
    sys.path.insert(0, {tests!r})
    from test_segments import record

    mode, root, keys = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
    store = RunStore(root, segments=True)
    store.remove_stale_temp()
    if mode == "torn":
        for key in keys[:2]:
            store.write(record(key))
        fd = os.open(store._writer.path, os.O_WRONLY | os.O_APPEND)
        data = dumps_bytes(record(keys[2]))
        os.write(fd, data[: len(data) // 2])
        print("ready", flush=True)
        time.sleep(120)
    pause = float(sys.argv[4])
    if len(sys.argv) > 5:  # a start line shared with another writer, in an order of its own
        import random
        random.Random(os.getpid()).shuffle(keys)
        print("ready", flush=True)
        while not os.path.exists(sys.argv[5]):
            time.sleep(0.001)
    for key in keys:
        while True:
            with store.claim(key) as claimed:
                if claimed:
                    if store.lookup(key) is None:
                        time.sleep(pause)
                        store.write(record(key))
                        print("ran", key, flush=True)
                    break
            if store.lookup(key) is not None:
                break
            time.sleep(0.001)
    """
).format(tests=str(Path(__file__).parent))


def record(key: str, status: str = "ok", *, end: float | None = None, version: str = "t/1"):
    """An ACO-sized record (471 edges, 1,000-iteration trace) of ``key``."""
    rng = np.random.default_rng(int(key[:8], 16))
    rec: dict = {f: None for f in REQUIRED_FIELDS}
    start = time.time() if end is None else end - 0.5
    rec.update(
        schema=SCHEMA_VERSION,
        key=key,
        solver_version=version,
        experiment="seg",
        status=status,
        params={"k": key[:6]},
        trace={"best": rng.uniform(4e6, 5e6, 1000), "iteration": np.arange(1, 1001)},
        edges=rng.integers(0, 160, size=(471, 2)).astype(np.int32),
        problems=[],
        info={},
        wall_seconds=0.5,
        start_time=time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(start))
        + f".{int(start * 1000) % 1000:03d}+00:00",
    )
    return rec


def keys(n: int, salt: str = "") -> list[str]:
    import hashlib

    return [hashlib.sha256(f"{salt}{i}".encode()).hexdigest() for i in range(n)]


def writer(
    mode: str, root: Path, ks: list[str], pause: float = 0.0, go: Path | None = None
) -> subprocess.Popen:
    cmd = [sys.executable, "-c", WRITER, mode, str(root), json.dumps(ks), str(pause)]
    cmd += [] if go is None else [str(go)]
    return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, text=True)


def lines_by_key(root: Path) -> dict[str, int]:
    """How many complete lines each key has across the segments (read raw)."""
    out: dict[str, int] = {}
    for seg in (root / "runs" / SEGMENTS).glob("*.jsonl"):
        data = seg.read_bytes()
        for line in data[: data.rfind(b"\n") + 1].splitlines():
            k = json.loads(line)["key"]
            out[k] = out.get(k, 0) + 1
    return out


def test_a_line_round_trips_and_fsync_writes_the_same(tmp_path):
    (k1, k2) = keys(2)
    store = RunStore(tmp_path / "s", segments=True)
    seg = store.write(record(k1))
    assert seg == store.write(record(k2), fsync=True)  # one segment, fsynced or not
    assert seg.parent == tmp_path / "s" / "runs" / SEGMENTS and seg.suffix == ".jsonl"
    assert seg.read_bytes().count(b"\n") == 2 and seg.read_bytes().endswith(b"\n")
    other = RunStore(tmp_path / "s")  # another process's view: a files store reading segments
    assert other.scan() == ({k1, k2}, set()) and other.has(k1)
    for k in (k1, k2):
        want = record(k)
        got = other.lookup(k)
        assert got is not None and np.array_equal(got["edges"], want["edges"])
        assert np.array_equal(got["trace"]["best"], want["trace"]["best"])  # bit-exact
        assert other.solver_version(k) == "t/1"
    assert not list((tmp_path / "s" / "runs").glob("??/*"))  # no record file


def test_a_torn_tail_is_ignored_then_moved_aside_once_its_writer_is_dead(tmp_path):
    root = tmp_path / "s"
    ks = keys(3)
    proc = writer("torn", root, ks)
    try:
        assert proc.stdout.readline() == "ready\n"
        (seg,) = (root / "runs" / SEGMENTS).glob("*.jsonl")
        size = seg.stat().st_size
        reader = RunStore(root)
        assert reader.scan() == (set(ks[:2]), set())  # the half line is not a record
        assert reader.remove_stale_temp() == 0 and seg.stat().st_size == size  # writer alive
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    data = seg.read_bytes()
    cut = data.rfind(b"\n") + 1
    with pytest.warns(RuntimeWarning, match="torn last line of a dead writer"):
        assert RunStore(root).remove_stale_temp() == 1
    assert seg.read_bytes() == data[:cut]  # truncated after its last whole line
    (aside,) = (root / "quarantine").iterdir()
    assert aside.name == f"{seg.name}@{cut}.torn" and aside.read_bytes() == data[cut:]
    assert RunStore(root).remove_stale_temp() == 0  # once
    assert reader.scan() == RunStore(root).scan() == (set(ks[:2]), set())
    # the third run is missing: a resumed writer runs exactly it
    again = writer("study", root, ks)
    out, _ = again.communicate(timeout=60)
    assert out.split() == ["ran", ks[2]]
    assert lines_by_key(root) == dict.fromkeys(ks, 1)


def test_a_sigkilled_writer_resumes_with_exactly_the_missing_runs(tmp_path):
    root = tmp_path / "s"
    ks = keys(40)
    proc = writer("study", root, ks, pause=0.02)
    seen = []
    try:
        while len(seen) < 12:
            line = proc.stdout.readline()
            assert line, "the writer stopped"
            seen.append(line.split()[1])
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
    stored = set(lines_by_key(root))
    assert set(seen) <= stored and len(stored) < len(ks)
    assert RunStore(root).scan()[0] == stored  # no torn line read as a record
    again = writer("study", root, ks)
    out, _ = again.communicate(timeout=120)
    ran = [w for w in out.split() if w != "ran"]
    assert sorted(ran) == sorted(set(ks) - stored)  # exactly the missing runs, once each
    assert lines_by_key(root) == dict.fromkeys(ks, 1)


def test_two_writers_at_once_see_each_others_records_under_the_claim(tmp_path):
    root = tmp_path / "s"
    ks = keys(80)
    go = tmp_path / "go"
    procs = [writer("study", root, ks, pause=0.005, go=go) for _ in range(2)]
    assert [p.stdout.readline() for p in procs] == ["ready\n"] * 2
    go.touch()
    outs = [p.communicate(timeout=180)[0] for p in procs]
    assert [p.returncode for p in procs] == [0, 0]
    ran = [[w for w in out.split() if w != "ran"] for out in outs]
    # both took runs, and no run was executed twice: each saw the other's fresh lines
    assert ran[0] and ran[1] and not set(ran[0]) & set(ran[1]), ran
    assert sorted(ran[0] + ran[1]) == sorted(ks)
    assert lines_by_key(root) == dict.fromkeys(ks, 1)
    assert len(list((root / "runs" / SEGMENTS).glob("*.jsonl"))) == 2


def _hand_segment(root: Path, data: bytes, pid: int = 1 << 30) -> Path:
    """A segment of a writer that does not exist (pid beyond pid_max) on this host."""
    import socket

    folder = root / "runs" / SEGMENTS
    folder.mkdir(parents=True, exist_ok=True)
    seg = folder / f"{socket.gethostname()}.{pid}.abcd.jsonl"
    seg.write_bytes(data)
    return seg


def test_a_corrupt_line_is_skipped_with_a_warning_naming_it_and_quarantined(tmp_path):
    root = tmp_path / "s"
    k1, k2, k3 = keys(3)
    good = dumps_bytes(record(k1)) + b"\n"
    bad_json = dumps_bytes(record(k2))[:-5] + b"\n"  # complete line, not JSON
    not_a_key = b'{"key":"nope","status":"ok"}\n'
    seg = _hand_segment(root, good + bad_json + not_a_key + dumps_bytes(record(k3)) + b"\n")
    store = RunStore(root)
    with pytest.warns(RuntimeWarning) as caught:
        ok, failed = store.scan()
    assert ok == {k1, k3} and failed == set()
    said = [str(w.message) for w in caught]
    assert any(f"{seg}@{len(good)}: corrupt record line" in m for m in said), said
    assert any(f"{seg}@{len(good) + len(bad_json)}: corrupt record line" in m for m in said)
    bad = store.corrupt_lines()
    assert [(b.offset, b.key) for b in bad] == [(len(good), k2), (len(good) + len(bad_json), None)]
    with pytest.warns(RuntimeWarning, match="copied to"):
        copies = [store.quarantine_line(b) for b in bad]
    assert Path(copies[0]).read_bytes() == bad_json[:-1]
    assert store.corrupt_lines() == [] and store.quarantine_line(bad[0]) is None
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # quarantined lines: skipped without a warning
        assert RunStore(root).scan() == ({k1, k3}, set())
    assert seg.read_bytes().count(b"\n") == 4  # the lines stay in the writer's segment


def _segment_study(tmp_path: Path, study: list[str]) -> RunStore:
    """Run ``study`` with the runner, then move its records into a segment (as a
    tuning worker would have written them): a store whose records are lines."""
    run_study(compose_study(tmp_path, study))
    files = RunStore.for_experiment("sg", tmp_path)
    seg = RunStore.for_experiment("sg", tmp_path, segments=True)
    for p in files.record_paths():
        seg.write(files.read(p))
        p.unlink()
    return files


STUDY = ["solver=greedy", "instance.n=[10,12]", "instance.seed=[0,1]", "name=sg"]


def test_resume_over_segments_redoes_a_corrupt_line_only(tmp_path):
    store = _segment_study(tmp_path, STUDY)
    (seg,) = (tmp_path / "sg" / "runs" / SEGMENTS).glob("*.jsonl")
    data = bytearray(seg.read_bytes())
    second = data.index(b"\n") + 1
    data[second] = ord("[")  # the second line no longer parses
    seg.write_bytes(bytes(data))
    with pytest.warns(RuntimeWarning, match=rf"{seg}@{second}: corrupt record line"):
        summary = run_study(compose_study(tmp_path, STUDY))
    assert (summary.done, summary.skipped) == (1, 3), summary.text()
    assert len(summary.corrupt) == 1 and f"@{second}" in summary.corrupt[0]
    df = load_runs("sg", base=tmp_path)
    assert len(df) == 4 and set(df["status"]) == {"ok"}
    assert len(list(store.runs_dir.glob("??/*.json"))) == 1  # the redone run: a file
    again = run_study(compose_study(tmp_path, STUDY))  # quarantined: no warning, nothing to do
    assert (again.done, again.skipped) == (0, 4)


def test_a_stale_segment_record_rerun_by_the_runner_is_replaced(tmp_path, monkeypatch):
    import dataclasses

    from mwt.solvers.registry import SOLVERS, get_solver

    _segment_study(tmp_path, STUDY)
    spec = get_solver("greedy")
    monkeypatch.setitem(SOLVERS, "greedy", dataclasses.replace(spec, version=spec.version + 1))
    redone = run_study(compose_study(tmp_path, [*STUDY, "runner.stale=rerun"]))
    assert (redone.done, redone.skipped) == (4, 0), redone.text()
    df = load_runs("sg", base=tmp_path)  # one row per run: the later record (a file)
    assert len(df) == 4 and set(df["solver_version"]) == {"greedy/2"}
    again = run_study(compose_study(tmp_path, STUDY))
    assert (again.done, again.skipped) == (0, 4) and not again.stale


def test_which_record_of_a_key_counts(tmp_path):
    root = tmp_path / "s"
    k_fail, k_file, k_seg, k_tie, k_two = keys(5)
    t = time.time() - 100
    files = RunStore(root)
    files.write(record(k_file, end=t + 10, version="file-later"))
    files.write(record(k_seg, end=t, version="file-earlier"))
    files.write(record(k_tie, end=t, version="file-tie"))
    files.write(record(k_fail, "failed", end=t + 50))
    seg = RunStore(root, segments=True)
    seg.write(record(k_fail, end=t))  # an ok line beats a later failed file
    seg.write(record(k_file, end=t, version="seg-earlier"))
    seg.write(record(k_seg, end=t + 10, version="seg-later"))
    seg.write(record(k_tie, end=t, version="seg-tie"))
    seg.write(record(k_two, end=t + 5, version="first"))
    seg.write(record(k_two, "failed", end=t + 9))  # a later failure does not replace it
    seg.write(record(k_two, end=t + 5, version="second"))  # the later line of one segment
    k_a, k_b = keys(2, salt="x")
    seg.write(record(k_a, end=t + 1, version="a-earlier"))
    seg.write(record(k_b, end=t + 9, version="b-later"))
    seg2 = RunStore(root, segments=True)  # another segment: across segments, the later run
    seg2.write(record(k_a, end=t + 2, version="a-later"))
    seg2.write(record(k_b, end=t + 3, version="b-earlier"))
    every = {k_fail, k_file, k_seg, k_tie, k_two, k_a, k_b}
    for store in (seg, seg2, RunStore(root)):  # the writers' own views, and another's
        assert store.scan() == (every, set())
        got = {k: store.solver_version(k) for k in every}
        assert got == {
            k_fail: "t/1",
            k_file: "file-later",
            k_seg: "seg-later",
            k_tie: "seg-tie",
            k_two: "second",
            k_a: "a-later",
            k_b: "b-later",
        }
        assert {r["key"]: r["solver_version"] for r in store.records()} == got
        assert store.lookup(k_file)["solver_version"] == "file-later"
        assert isinstance(store.locate(k_fail, failed=True), Path)
    df = load_runs("s", base=tmp_path)
    assert sorted(df["solver_version"]) == sorted(got.values())


def test_a_tuning_study_in_segments_is_read_by_load_runs_and_the_report(tmp_path):
    from tune_helpers import TINY, compose_tune

    from mwt.tuning.task import run_tuning

    summary = run_tuning(compose_tune(tmp_path, [*TINY, "n_trials=2"]))
    assert summary.ok
    runs = tmp_path / "tune_test" / "runs"
    assert not list(runs.glob("??/*.json"))  # the worker wrote no record file
    per_key = lines_by_key(tmp_path / "tune_test")
    assert len(per_key) == 8 and set(per_key.values()) == {1}  # 2 settings x 4 runs
    df = load_runs("tune_test", base=tmp_path)
    assert len(df) == 8 and set(df["key"]) == set(per_key) and (df["part"] == "tune").all()
    out = write_report("tune_test", base=tmp_path, out=tmp_path / "rep", optima=False)
    import pandas as pd

    table = pd.read_csv(out / "tables" / "summary.csv")
    assert table["runs"].sum() == 8


def test_a_forked_child_writes_a_segment_of_its_own_and_reads_its_parents(tmp_path):
    root = tmp_path / "s"
    k1, k2, k3 = keys(3)
    store = RunStore(root, segments=True)
    parent = store.write(record(k1))
    go = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: sees the parent's record written after the fork, adds its own
        code = 1
        try:
            os.read(go[0], 1)
            if store.has(k2) and store.write(record(k3)) != parent:
                code = 0
        finally:
            os._exit(code)
    store.write(record(k2))
    os.write(go[1], b"x")
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
    assert lines_by_key(root) == dict.fromkeys((k1, k2, k3), 1)
    assert len(list((root / "runs" / SEGMENTS).glob("*.jsonl"))) == 2
    assert store.has(k3)  # the parent reads the child's segment
