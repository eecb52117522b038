"""The solver protocol, the same for every iterative solver: the shared trace
and info names, a progress callback returning False stops the run at a
report with the best so far, Ctrl-C stops it there too and raises
SolverInterrupted carrying that result."""

from __future__ import annotations

import _thread
import signal
import threading

import numpy as np
import pytest

import mwt
from mwt.solvers.protocol import STOP_REASONS, TRACE_SERIES, SolverInterrupted

PTS = np.random.default_rng(3).uniform(0, 1000, size=(30, 2))
#: Runs far longer than the tests wait, and their iteration budgets.
LONG = {
    "aco": {"ants": 4, "cycles": 10**7},
    "ga": {"popsize": 8, "generations": 10**8},
    # 92,099 temperature steps of 10 sweeps each, a report every 10 steps.
    "sa": {"alpha": 0.9999, "t_final_ratio": 1e-4, "sweeps": 10.0, "progress_every": 10},
}
ITERATIONS = {"aco": 10**7, "ga": 10**8, "sa": 92_099}


@pytest.mark.parametrize("solver", sorted(LONG))
def test_a_false_callback_stops_at_a_report_with_the_best_so_far(solver: str) -> None:
    seen: list[tuple[int, int, float]] = []

    def progress(done: int, total: int, best: float) -> bool:
        seen.append((done, total, best))
        return done < 30

    r = mwt.solve(PTS, solver, seed=1, progress=progress, **LONG[solver])
    assert r.valid and r.info["stop_reason"] == "cancelled"
    assert [s[0] for s in seen] == [10, 20, 30]  # every progress_every = 10 iterations
    assert r.info["iterations"] == 30 and seen[-1][2] == pytest.approx(r.weight, rel=1e-12)
    assert set(TRACE_SERIES) <= set(r.trace) and r.trace["best"][-1] == pytest.approx(r.weight)
    assert r.info["stop_reason"] in STOP_REASONS


@pytest.mark.parametrize("solver", sorted(LONG))
def test_ctrl_c_stops_at_the_next_report_and_keeps_the_best(solver: str) -> None:
    # Python's own Ctrl-C handler, whatever an earlier test in this process left
    # installed (interrupt_main does nothing under SIG_IGN or SIG_DFL).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _ctrl_c_case(solver)
    finally:
        signal.signal(signal.SIGINT, previous)


def _ctrl_c_case(solver: str) -> None:
    mwt.solve(PTS, solver, seed=1)  # warm: the timed call below is in the core within ms
    done = threading.Event()

    def ctrl_c() -> None:
        # Ctrl-C once the solve is under way, and again every second (on a loaded
        # machine a press can land before the call enters the core); stops with it.
        if done.wait(0.5):
            return
        while not done.is_set():
            _thread.interrupt_main()
            done.wait(1.0)

    presser = threading.Thread(target=ctrl_c, daemon=True)
    presser.start()
    try:
        with pytest.raises(KeyboardInterrupt) as caught:
            mwt.solve(PTS, solver, seed=1, **LONG[solver])
    finally:
        done.set()
        presser.join()
    assert isinstance(caught.value, SolverInterrupted)
    r = caught.value.result
    assert r.valid and r.info["stop_reason"] == "cancelled"
    assert 0 < r.info["iterations"] < ITERATIONS[solver]
    assert r.info["iterations"] % 10 == 0
    assert len(r.trace["best"]) in (r.info["iterations"], r.info["iterations"] + 1)


def test_checked_trace_refuses_a_missing_series_or_unequal_lengths() -> None:
    from mwt.solvers.protocol import checked_trace

    good = {k: [1, 2, 3] for k in TRACE_SERIES}
    out = checked_trace({**good, "current": np.arange(3.0)}, "x")
    assert list(out) == [*TRACE_SERIES, "current"]
    assert all(type(v) is np.ndarray and len(v) == 3 for v in out.values())
    assert checked_trace({}, "x") == {}
    with pytest.raises(ValueError, match=r"x: malformed trace \(missing \['best'\]"):
        checked_trace({k: v for k, v in good.items() if k != "best"}, "x")
    with pytest.raises(ValueError, match=r"lengths .*'current': 2"):
        checked_trace({**good, "current": [1.0, 2.0]}, "x")
