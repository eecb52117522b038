"""The objective of a trial: race its runs, one instance x seed pair at a time.

A trial's setting is run on the training pairs in one fixed order shared by
all trials (:meth:`TuneSetup.runs`); after each run the trial reports to
the pruner and may be stopped. Its value is the mean relative gap, in
percent, ``100 (w - ref) / ref`` over the pairs, where ``ref`` is the
instance's certified optimum (or its Delaunay weight).

Every run is a record of the runs store (``<base>/<name>/runs/``), keyed as
``mwt run`` keys it: a run that is already stored (an earlier trial with the
same setting, a retried trial, a resumed study) is read back, never rerun,
and the records of a pruned trial's finished runs stay. ``mwt report
<name>`` reads them like any study. A worker appends its records to a
segment of its own (``runs/segments/``, one ``write`` per run instead of a
file created and renamed: :mod:`mwt.store.segments`).
"""

from __future__ import annotations

import os
import socket
import statistics
import time
from collections.abc import Callable
from typing import Any

import optuna

from mwt.instances.base import Instance
from mwt.runner.execute import execute, provenance
from mwt.runner.plan import PlanError, Run
from mwt.solvers import get_solver
from mwt.store.files import RunStore
from mwt.tuning.samplers import reports_each_run
from mwt.tuning.setup import TuneSetup
from mwt.tuning.space import TuneConfigError
from mwt.tuning.trial_writes import one_transaction, set_user_attrs

#: The part name of the tuning runs' records (their key does not depend on it).
PART = "tune"


class TrialError(RuntimeError):
    """A trial that cannot be evaluated: its setting is invalid, or a run failed."""


def cache_path(setup: TuneSetup, inst: Instance) -> os.PathLike[str] | None:
    """Where an instance's optimum is cached: the shared ``instances/optima.csv``
    for committed instances, else the study's own ``optima.csv`` (where
    ``mwt report`` looks too)."""
    if inst.metadata.get("manifest_sha256") == inst.sha256:
        return None
    return setup.folder / "optima.csv"


def references(setup: TuneSetup, announce: Callable[[str], None] | None = None) -> dict[str, float]:
    """The reference weight of every training instance, by sha256.

    Optima come from the cache and are solved (once, then cached) when
    missing; Delaunay weights are computed.

    Raises:
        TuneConfigError: the exact solver could not certify an optimum in
            ``objective.exact_time_limit``.
    """
    from mwt.optima import optimum, read_optima
    from mwt.solvers import solve

    out: dict[str, float] = {}
    for inst in setup.instances:
        if setup.reference == "delaunay":
            out[inst.sha256] = solve(inst, "delaunay", weight=setup.weight).weight
            continue
        path = cache_path(setup, inst)
        if (inst.sha256, setup.weight) not in read_optima(path) and announce is not None:
            announce(f"solving the certified optimum of {inst.id} (n={inst.n}), once")
        try:
            out[inst.sha256] = optimum(
                inst, setup.weight, path=path, time_limit=setup.exact_time_limit
            )
        except RuntimeError as e:
            raise TuneConfigError(
                f"objective.reference = optimum: {e}; raise objective.exact_time_limit "
                "or use objective.reference=delaunay"
            ) from None
    return out


class Race:
    """Evaluates trials of one study in one process."""

    def __init__(self, setup: TuneSetup, refs: dict[str, float]) -> None:
        self.setup = setup
        self.refs = refs
        self.store = RunStore.for_experiment(setup.name, setup.base, segments=True)
        self.store.make_folders()  # once per worker, not in its runs
        self.store.remove_stale_temp()  # (and dead workers' torn segment tails)
        for bad in self.store.corrupt_lines():  # (warned about; their runs are redone)
            self.store.quarantine_line(bad)
        pruner = str(setup.pruner.get("name"))
        self.per_run = reports_each_run(pruner)
        if self.per_run:
            import scipy.stats  # noqa: F401  (the Wilcoxon test's; now, not in the first race)
        #: without a pruner nothing reads the intermediate values (each is a storage write)
        self.reports = pruner != "none"
        self.version = get_solver(setup.solver.name).fingerprint
        #: solver seconds of the runs this process executed (not those read back)
        self.solver_seconds = 0.0
        #: their CPU seconds in the solver: each run's CPU times its solver share of
        #: the run's wall time (the rest of a run is its validation and record)
        self.solver_cpu_seconds = 0.0
        self.executed = 0
        self.reused = 0
        #: the trials' ``worker`` attribute
        self.worker = worker_name()
        provenance()  # now (git runs in a subprocess), not in the first trial's first run

    def result(self, run: Run) -> tuple[dict[str, Any], bool]:
        """The run's record, and whether it was executed now (else read back).

        A stored record of another solver version (older code) is rerun and
        replaced. Waits while another worker executes the same run.
        """
        # Claimed first, then looked up: a run is new far more often than stored,
        # and the lookup under the claim is needed anyway (another worker may
        # have finished it just before).
        store = self.store
        while True:
            with store.claim(run.key) as claimed:
                if claimed:
                    rec = self.stored(run)
                    if rec is not None:
                        return rec, False
                    rec = execute(run, self.setup.name)
                    rec["part"] = PART
                    store.write(rec)
                    return rec, True
            rec = self.stored(run)  # another worker has it: it may be done already
            if rec is not None:
                return rec, False
            time.sleep(0.1)

    def stored(self, run: Run) -> dict[str, Any] | None:
        """The run's stored record, if this solver version made it."""
        rec = self.store.lookup(run.key)  # (reads what other workers appended meanwhile)
        return rec if rec is not None and rec.get("solver_version") == self.version else None

    def objective(self, trial: optuna.Trial) -> float:
        """Suggest the trial's setting and race it; its mean gap in percent.

        Raises:
            optuna.TrialPruned: the pruner stopped it (its runs stay stored).
            TrialError: the setting is not valid for the solver, or a run failed.
        """
        with one_transaction(trial, {"worker": self.worker}):
            params = self.setup.space.suggest(trial)
        try:
            runs = self.setup.runs(params)
        except PlanError as e:
            raise TrialError(f"invalid setting {params}: {e}") from None
        gaps: list[float] = []
        seconds = cpu = 0.0
        executed = 0
        try:
            for step, run in enumerate(runs):
                rec, ran = self.result(run)
                if rec["status"] != "ok":
                    raise TrialError(
                        f"run {run.key[:12]} ({run.instance.id}, seed {run.seed}) failed: "
                        f"{rec['error']}"
                    )
                if ran:
                    executed += 1
                    seconds += float(rec["solver_seconds"] or 0.0)
                    cpu += solver_cpu(rec)
                ref = self.refs[run.instance.sha256]
                gaps.append(100.0 * (float(rec["best_weight"]) - ref) / ref)
                if not self.reports:
                    continue
                trial.report(gaps[-1] if self.per_run else statistics.fmean(gaps), step)
                if step + 1 < len(runs) and trial.should_prune():
                    raise optuna.TrialPruned(
                        f"after {step + 1} of {len(runs)} runs "
                        f"(mean gap {statistics.fmean(gaps):.4g} %)"
                    )
        finally:
            self.solver_seconds += seconds
            self.solver_cpu_seconds += cpu
            self.executed += executed
            self.reused += len(gaps) - executed
            if gaps:
                attrs = {
                    "runs": len(gaps),
                    "runs_executed": executed,
                    "solver_seconds": seconds,
                    "mean_gap_pct": statistics.fmean(gaps),
                }
                set_user_attrs(trial, attrs)
        return statistics.fmean(gaps)


def solver_cpu(rec: dict[str, Any]) -> float:
    """A record's CPU seconds in the solver (its CPU times the solver's share of its wall)."""
    wall = float(rec.get("wall_seconds") or 0.0)
    if wall <= 0.0:
        return 0.0
    return float(rec.get("cpu_seconds") or 0.0) * float(rec["solver_seconds"] or 0.0) / wall


def worker_name() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"
