"""The results store: keys, atomic records, claims, migration, load_runs."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

import mwt
from mwt.store import CorruptRecord, RunStore, StoreError, load_runs, run_key
from mwt.store import records as records_mod
from mwt.store.records import SCHEMA_VERSION, SchemaError, migrate

KEY_ARGS = dict(
    instance_sha256="ab" * 32, solver="aco", params={"rho": 0.1}, seed=3, weight="squared"
)
#: run_key(**KEY_ARGS) as computed by the schema-1 code (commit 64b59d5).
KEY_V1 = "05517ee1aefc78a0736d6c6cb1f2819a0e102cc99976e5fe4cca14fdfbc9376c"


def _record(key: str, status: str = "ok", **extra: object) -> dict:
    rec = {f: None for f in records_mod.REQUIRED_FIELDS}
    rec.update(
        schema=SCHEMA_VERSION,
        key=key,
        experiment="t",
        status=status,
        params={"rho": 0.1},
        trace={"best": [3.0, 2.0]},
        edges=[[0, 1], [1, 2], [0, 2]],
        problems=[],
        info={},
    )
    rec.update(extra)
    return rec


def test_run_key_is_deterministic_and_covers_every_field():
    k = run_key(**KEY_ARGS)
    assert k == run_key(**KEY_ARGS)
    assert k == run_key(**{**KEY_ARGS, "params": dict(reversed(list({"rho": 0.1}.items())))})
    changes = [
        {"instance_sha256": "cd" * 32},
        {"solver": "ga"},
        {"params": {"rho": 0.25}},
        {"seed": 4},
        {"seed": None},
        {"weight": "euclidean"},
        {"key_version": records_mod.KEY_VERSION + 1},
    ]
    keys = {run_key(**{**KEY_ARGS, **c}) for c in changes}
    assert k not in keys and len(keys) == len(changes)


def test_run_key_is_pinned_across_record_layouts():
    # The key of a schema-1 record must survive layout changes (schema 2, ...):
    # this value was computed by the schema-1 code.
    assert run_key(**KEY_ARGS) == KEY_V1


def test_schema_1_records_migrate_to_the_shared_trace_vocabulary():
    aco = {
        **_record("a" * 64, solver="aco", schema=1),
        "trace": {
            "best": np.array([3.0, 2.0]),
            "iteration_best": np.array([3.0, 2.5]),
            "evaluations": np.array([10, 20]),
        },
        "info": {"stop_reason": "cycles", "cycles_done": 2, "best_cycle": 2},
    }
    for f in ("solver_version", "git_dirty", "python", "versions"):
        aco.pop(f)
    out = migrate(aco)
    assert out["schema"] == SCHEMA_VERSION and out["solver_version"] is None
    assert out["trace"]["iteration"].tolist() == [1, 2]
    assert out["trace"]["best"].tolist() == [3.0, 2.0]
    assert out["info"] == {"stop_reason": "iterations", "iterations": 2, "best_iteration": 2}
    ga = {
        **_record("b" * 64, solver="ga", schema=1),
        "trace": {
            "best_weight": np.array([5.0, 4.0, 4.0]),
            "mean_weight": np.array([6.0, 5, 4]),
            "worst_weight": np.array([7.0, 6, 4]),
            "best_fitness": np.array([1.0, 2, 2]),
        },
        "info": {"stop": "converged", "generations": 2},
    }
    out = migrate(ga)
    assert out["trace"]["iteration"].tolist() == [0, 1, 2]
    assert out["trace"]["population_worst"].tolist() == [7.0, 6.0, 4.0]
    assert "best_fitness" not in out["trace"]
    assert out["info"] == {"stop_reason": "converged", "iterations": 2}


def test_write_is_atomic_and_leaves_no_temp(tmp_path):
    store = RunStore(tmp_path / "e")
    k = run_key(**KEY_ARGS)
    path = store.write(_record(k, trace={"best": np.array([1.5, 1.25])}))
    assert path == store.path(k) and store.has(k)
    assert [p.name for p in path.parent.iterdir()] == [path.name]
    back = store.read(path)
    assert back["trace"]["best"].dtype == np.float64
    assert back["trace"]["best"].tolist() == [1.5, 1.25]
    assert store.scan() == ({k}, set())


def test_arrays_round_trip_bitwise():
    from mwt.store.files import dumps, loads

    rng = np.random.default_rng(1)
    rec = {
        "w": rng.uniform(0, 1e7, 100),
        "e": rng.integers(0, 99, (7, 2)).astype(np.int32),
        "i": np.int64(5),
        "empty": np.zeros((0, 2), np.int32),
    }
    back = loads(dumps(rec))
    for k in ("w", "e", "empty"):
        assert back[k].dtype == rec[k].dtype and back[k].shape == rec[k].shape
        assert back[k].tobytes() == rec[k].tobytes()
    assert back["i"] == 5


def test_ok_record_replaces_failed_one(tmp_path):
    store = RunStore(tmp_path / "e")
    k = run_key(**KEY_ARGS)
    store.write(_record(k, status="failed", error="boom"))
    assert store.scan() == (set(), {k}) and not store.has(k)
    store.write(_record(k))
    assert store.scan() == ({k}, set())
    assert not store.path(k, failed=True).exists()


def test_claim_is_exclusive_and_released(tmp_path):
    store = RunStore(tmp_path / "e")
    k = run_key(**KEY_ARGS)
    with store.claim(k) as first:
        assert first
        with store.claim(k) as second:  # another open file description: flock refuses
            assert not second
    with store.claim(k) as again:
        assert again
    assert not any(p.name.endswith(".lock") for p in store.runs_dir.rglob("*"))


@pytest.mark.parametrize("range_locks", [True, False], ids=["claims-file", "lock-files"])
def test_a_claim_held_by_another_process_is_refused_and_freed_by_sigkill(tmp_path, range_locks):
    import signal
    import subprocess
    import sys

    from mwt.store.files import F_OFD_SETLK

    if range_locks and F_OFD_SETLK is None:
        pytest.skip("no open-file-description locks on this platform (claims use lock files)")
    store = RunStore(tmp_path / "e")
    store._range_locks = range_locks
    k, other = run_key(**KEY_ARGS), run_key(**{**KEY_ARGS, "seed": 99})
    holder = (
        "import sys, time\n"
        "from mwt.store.files import RunStore\n"
        "s = RunStore(sys.argv[1]); s._range_locks = sys.argv[3] == '1'\n"
        "with s.claim(sys.argv[2]) as held:\n"
        "    print('held' if held else 'refused', flush=True)\n"
        "    time.sleep(60)\n"
    )
    args = [sys.executable, "-c", holder, str(store.root), k, "1" if range_locks else "0"]
    child = subprocess.Popen(args, stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None and child.stdout.readline().strip() == "held"
        with store.claim(k) as mine:
            assert not mine  # the other process executes it
        with store.claim(other) as mine:
            assert mine  # another key is free
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait()
    with store.claim(k) as mine:
        assert mine  # the kernel released the dead holder's lock
    left = sorted(p.name for p in store.runs_dir.rglob("*") if p.is_file())
    assert left == ([".claims"] if range_locks else [])  # no per-run file is left behind
    assert store.scan() == (set(), set())


def test_stale_temp_of_dead_process_is_removed(tmp_path):
    import socket
    import subprocess
    import sys

    store = RunStore(tmp_path / "e")
    k = run_key(**KEY_ARGS)
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    pid = int(dead.stdout)
    d = store.path(k).parent
    d.mkdir(parents=True)
    stale = d / f".{k}.{socket.gethostname()}.{pid}.tmp"
    live = d / f".{k}.{socket.gethostname()}.{os.getpid()}.tmp"
    stale.write_text("{partial")
    live.write_text("{partial")
    assert store.remove_stale_temp() == 1
    assert not stale.exists() and live.exists()
    assert store.scan() == (set(), set())  # temp files are never records


def test_load_runs_dataframe(tmp_path):
    store = RunStore.for_experiment("t", tmp_path)
    keys = [run_key(**{**KEY_ARGS, "seed": s}) for s in range(3)]
    for k in keys[:2]:
        store.write(_record(k, best_weight=1.0))
    store.write(_record(keys[2], status="failed", error="x"))
    df = load_runs("t", base=tmp_path)
    assert sorted(df["key"]) == sorted(keys)
    assert df["param.rho"].tolist() == [0.1] * 3
    assert all(e.dtype == np.int32 and e.shape == (3, 2) for e in df["edges"])
    assert len(load_runs("t", base=tmp_path, status="ok")) == 2
    assert mwt.load_runs is load_runs


def test_load_runs_missing_experiment(tmp_path):
    with pytest.raises(StoreError, match="no experiment 'nope'"):
        load_runs("nope", base=tmp_path)


def test_a_corrupt_record_is_named_and_skipped_by_load_runs(tmp_path):
    store = RunStore.for_experiment("t", tmp_path)
    good = store.write(_record(run_key(**KEY_ARGS)))
    bad = [store.write(_record(run_key(**{**KEY_ARGS, "seed": s}))) for s in (10, 11, 12)]
    bad[0].write_text('{"schema": 1, "key": ')  # truncated
    bad[1].write_text("")  # empty
    bad[2].write_text(good.read_text())  # another run's record under this key
    with pytest.warns(RuntimeWarning) as caught:
        df = load_runs("t", base=tmp_path)
    assert df["key"].tolist() == [good.name.removesuffix(".json")]
    text = "\n".join(str(w.message) for w in caught)
    for p, why in zip(bad, ["Expecting value", "empty file", "not the file's"], strict=True):
        assert f"{p}: corrupt record (" in text and why in text
    with pytest.raises(CorruptRecord, match=r"\.json: corrupt record \("):
        list(store.records())  # the strict reader still raises, naming the file


def test_old_schema_without_migration_says_what_to_do(tmp_path):
    store = RunStore.for_experiment("t", tmp_path)
    k = run_key(**KEY_ARGS)
    p = store.write(_record(k))
    p.write_text(json.dumps({**_record(k), "schema": 0}))
    with pytest.raises(StoreError, match="cannot be migrated.*--force"):
        load_runs("t", base=tmp_path)


def test_newer_schema_asks_for_upgrade():
    with pytest.raises(SchemaError, match="newer than this mwt"):
        migrate({"schema": SCHEMA_VERSION + 1})
    with pytest.raises(SchemaError, match="not an mwt run record"):
        migrate({"key": "x"})


def test_registered_migration_upgrades_old_records(tmp_path, monkeypatch):
    # Simulate the next schema: it renames best_weight to best.
    def v_next(rec: dict) -> dict:
        rec = dict(rec)
        rec["best"] = rec.pop("best_weight")
        rec["schema"] = SCHEMA_VERSION + 1
        return rec

    store = RunStore.for_experiment("t", tmp_path)
    store.write(_record(run_key(**KEY_ARGS), best_weight=7.5))
    monkeypatch.setattr(records_mod, "SCHEMA_VERSION", SCHEMA_VERSION + 1)
    monkeypatch.setitem(records_mod.MIGRATIONS, SCHEMA_VERSION, v_next)
    df = load_runs("t", base=tmp_path)
    assert df["best"].tolist() == [7.5] and df["schema"].tolist() == [SCHEMA_VERSION + 1]


def test_experiment_name_must_be_a_folder_name(tmp_path):
    for bad in ["", "a/b", ".hidden"]:
        with pytest.raises(ValueError, match="plain folder name"):
            RunStore.for_experiment(bad, tmp_path)


def _stdlib_dumps(rec: dict) -> bytes:
    """The record's text as the standard library writes it (what mwt wrote before orjson)."""
    from mwt.store.files import _json_default

    return json.dumps(rec, separators=(",", ":"), default=_json_default).encode()


def test_non_finite_floats_read_back_as_written(tmp_path):
    # orjson would write NaN and infinities as null: such records go to the
    # standard library, which writes NaN, Infinity (read back as they were).
    store = RunStore(tmp_path / "e")
    k = run_key(**KEY_ARGS)
    nan_like = {
        "best_weight": float("nan"),
        "info": {"gap": float("inf"), "lower": -float("inf")},
        "params": {"rho": 0.1, "x": [1.0, np.float32("nan")]},
    }
    for field, value in nan_like.items():
        path = store.write(_record(k, **{field: value}))
        assert path.read_bytes() == _stdlib_dumps(_record(k, **{field: value}))
        back = store.read(path)
        assert json.dumps(back[field]) == json.dumps(value, default=float)  # NaN is NaN
    back = store.read(store.write(_record(k, best_weight=float("nan"))))
    assert np.isnan(back["best_weight"])


def test_records_read_back_the_same_with_either_writer():
    from mwt.store.files import _plain, dumps, dumps_bytes, loads

    rec = _record(
        "k" * 64,
        best_weight=1e16 / 3,
        seed=2**64 - 1,
        instance_id='LD40-1 \u00e9\u4e2d "q" \\ \n',
        trace={"best": np.array([1.5, np.nan, np.inf]), "iteration": np.arange(3)},
        edges=np.array([[0, 1], [1, 2]], np.int32),
        info={"n": np.int64(7), "f": np.float64(0.1), "t": (1, 2), "b": np.bool_(True)},
    )
    assert _plain(rec)  # NaN inside an array is bytes: no fallback needed
    fast = dumps_bytes(rec)
    assert fast != _stdlib_dumps(rec)  # orjson wrote it (UTF-8, not \u escapes)
    a, b = loads(fast.decode()), loads(_stdlib_dumps(rec).decode())
    for d in (a, b):
        d["trace"] = {k: v.tobytes() for k, v in d["trace"].items()}
        d["edges"] = d["edges"].tobytes()
    assert a == b and type(a["info"]["n"]) is int and a["seed"] == 2**64 - 1
    assert dumps(rec) == fast.decode()
    # What orjson would write otherwise goes to the standard library.
    import enum

    class Colour(enum.Enum):
        RED = 1

    class Float(float):
        pass

    odds = (2**64, {1: "int key"}, Colour.RED, {"s"}, 1j, float("-inf"), float("nan"), Float(2))
    # arrays a dict holds directly: numeric ones are plain, the others not
    odds += (np.array(["a", "b"]), np.array([1, None], dtype=object))
    for odd in odds:
        other = {**rec, "info": {"odd": odd}}
        assert dumps_bytes(other) == _stdlib_dumps(other), odd


def test_setting_keys_are_run_keys():
    from mwt.store.records import _SEED_SLOT, _SHA_SLOT, setting_keys

    settings = [
        {"rho": 0.1},
        {},
        {"name": 'caf\u00e9 "x" \\', "n": None, "l": [1, 2.5e-7], "d": {"b": 1, "a": True}},
        {"trap": _SHA_SLOT, "trap2": _SEED_SLOT},  # a value spelled like a slot: the fallback
    ]
    for params in settings:
        for solver, weight in (("aco", "euclidean"), ("greedy", "squared")):
            key = setting_keys(solver=solver, params=params, weight=weight)
            for sha in ("ab" * 32, "0" * 64):
                for seed in (0, 3, None, 2**63):
                    args = dict(instance_sha256=sha, solver=solver, params=params, weight=weight)
                    assert key(sha, seed) == run_key(**args, seed=seed)
    assert setting_keys(solver="aco", params={"rho": 0.1}, weight="squared")("ab" * 32, 3) == KEY_V1


def test_claim_bytes_are_those_of_earlier_versions():
    # Workers of an older mwt on the same study lock the byte of the first 15 hex
    # digits of the key's SHA-256: the same byte keeps their claims exclusive.
    import hashlib

    from mwt.store.files import lock_offset

    for key in (run_key(**KEY_ARGS), "0" * 64, "f" * 64, "k"):
        assert lock_offset(key) == int(hashlib.sha256(key.encode()).hexdigest()[:15], 16)
    assert lock_offset(run_key(**KEY_ARGS)) == lock_offset(KEY_V1) == 0x859BA111511217F
