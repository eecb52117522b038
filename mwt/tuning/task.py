"""The task function of ``mwt tune``: check, create or resume the study, run
its workers, write the outputs, validate.

It is separate from the ``@hydra.main`` entry (:mod:`mwt.tuning.app`), as
the runner's :func:`mwt.runner.study.run_study` is, so tests and scripts call
it with a config composed by Hydra's compose API.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import optuna
from omegaconf import DictConfig
from optuna.trial import FrozenTrial, TrialState

from mwt.tuning.racing import references
from mwt.tuning.setup import TuneSetup, prepare
from mwt.tuning.space import TuneConfigError
from mwt.tuning.storage import TrialLock, open_storage
from mwt.tuning.worker import WorkerError, WorkerReport, counts, quiet_optuna, run_worker

#: study user attributes written by mwt
CONFIG_ATTR = "mwt:config"

FINISHED_OR_FAILED = (TrialState.COMPLETE, TrialState.PRUNED, TrialState.FAIL)

#: seconds between the launching process's looks at the storage (progress bar)
POLL = 2.0


@dataclass
class TuneSummary:
    """What one ``mwt tune`` launch did."""

    name: str
    storage: str
    n_trials: int
    complete: int = 0
    pruned: int = 0
    failed: int = 0
    ran: int = 0
    seconds: float = 0.0
    solver_seconds: float = 0.0
    #: CPU seconds of this launch's workers from their first trial on, and the solver's part
    cpu_seconds: float = 0.0
    solver_cpu_seconds: float = 0.0
    best_value: float | None = None
    best_trial: int | None = None
    best_params: dict[str, Any] = field(default_factory=dict)
    outputs: list[Path] = field(default_factory=list)
    worker_errors: list[str] = field(default_factory=list)
    dashboard: str = ""
    validation: Any = None  # a ValidationResult when the validation ran

    @property
    def ok(self) -> bool:
        return not self.worker_errors and self.complete + self.pruned >= self.n_trials

    def text(self) -> str:
        lines = [
            f"study {self.name}: {self.complete + self.pruned} of {self.n_trials} trials finished "
            f"({self.complete} complete, {self.pruned} pruned; {self.failed} failed), "
            f"{self.ran} of them during this launch ({self.seconds:.1f} s)",
            f"storage: {self.storage}   (open it: {self.dashboard})",
        ]
        if self.cpu_seconds > 0:
            lines.append(
                f"workers: {self.cpu_seconds:.2f} s CPU in trials, "
                f"{self.solver_cpu_seconds:.2f} s of it in the solver "
                f"(tuning overhead {1 - self.solver_cpu_seconds / self.cpu_seconds:.1%})"
            )
        if self.best_trial is not None:
            lines.append(
                f"best: trial {self.best_trial}, mean gap {self.best_value:.4g} %, "
                f"{self.best_params}"
            )
        lines += [f"wrote {p}" for p in self.outputs]
        lines += [f"  worker failed: {e}" for e in self.worker_errors]
        if self.validation is not None:
            lines.append(self.validation.text())
        return "\n".join(lines)


def _say(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def create_study(setup: TuneSetup) -> optuna.Study:
    """Create the study, or load it after checking it was made by the same config."""
    quiet_optuna()
    storage = open_storage(setup.storage)
    fingerprint = json.loads(json.dumps(setup.fingerprint()))
    with TrialLock(setup.storage, setup.folder, setup.name).held():
        study = optuna.create_study(
            study_name=setup.name, storage=storage, direction="minimize", load_if_exists=True
        )
        stored = study.user_attrs.get(CONFIG_ATTR)
        if stored is None:
            study.set_user_attr(CONFIG_ATTR, fingerprint)
            study.set_user_attr("mwt:solver", setup.solver.name)
            for params in setup.enqueue:
                study.enqueue_trial(params, skip_if_exists=True)
        elif stored != fingerprint:
            diff = sorted(k for k in fingerprint if stored.get(k) != fingerprint[k])
            raise TuneConfigError(
                f"study {setup.name!r} in {setup.storage.shown()} was created by another "
                f"config (it differs in: {', '.join(diff)}); use another name=, or delete the "
                "study to start over"
            )
    return study


def _best(study: optuna.Study | list[FrozenTrial]) -> FrozenTrial | None:
    """The best complete trial (the lowest value, the first of equals)."""
    trials = study if isinstance(study, list) else study.get_trials(deepcopy=False)
    done = [t for t in trials if t.state == TrialState.COMPLETE]
    return min(done, key=lambda t: (t.value, t.number)) if done else None


class _Bar:
    """The progress bar over the study's trials, with the best value so far."""

    def __init__(self, setup: TuneSetup, finished: int) -> None:
        from tqdm import tqdm

        self.bar = tqdm(
            total=setup.n_trials,
            initial=min(finished, setup.n_trials),
            desc=setup.name,
            unit="trial",
            file=sys.stderr,
            disable=not setup.progress,
            dynamic_ncols=True,
        )
        self.best: float | None = None

    def update(
        self,
        study: optuna.Study,
        trial: FrozenTrial | None,
        trials: list[FrozenTrial] | None = None,
    ) -> None:
        """Show the study's state (``trials``: its trials, if just read) and ``trial``'s line."""
        if self.bar.disable:
            return  # no storage reads for a bar nobody sees
        if trials is None:
            trials = study.get_trials(deepcopy=False)
        c = counts(trials)
        self.bar.n = min(c.finished, self.bar.total)
        best = _best(trials)
        if best is not None:
            self.bar.set_postfix_str(
                f"best {best.value:.4g} % (trial {best.number})", refresh=False
            )
        if trial is not None:
            self.bar.write(_trial_line(trial))
        self.bar.refresh()

    def close(self) -> None:
        self.bar.close()


def _trial_line(t: FrozenTrial) -> str:
    runs = t.user_attrs.get("runs", 0)
    if t.state == TrialState.COMPLETE:
        what = f"{t.value:.4g} %"
    elif t.state == TrialState.PRUNED:
        what = f"pruned after {runs} runs ({t.user_attrs.get('mean_gap_pct', float('nan')):.4g} %)"
    else:
        what = f"failed: {t.user_attrs.get('error', t.state.name)}"
    return f"trial {t.number}: {what}  {t.params}"


def _child_config(setup: TuneSetup) -> dict[str, Any]:
    return {**setup.config, "progress": False, "validate": False, "mode": "tune"}


def _run_processes(
    setup: TuneSetup, study: optuna.Study, bar: _Bar
) -> tuple[list[str], list[WorkerReport]]:
    """``n_workers`` worker processes; the bar follows the storage meanwhile.

    Returns the workers' errors and reports.
    """
    text = json.dumps(_child_config(setup))
    procs = []
    for i in range(setup.n_workers):
        index = setup.worker * setup.n_workers + i
        p = subprocess.Popen(
            [sys.executable, "-m", "mwt.tuning.worker", str(index)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env={**os.environ, "PYTHONUNBUFFERED": "1"},
        )
        assert p.stdin is not None
        p.stdin.write(text)
        p.stdin.close()
        procs.append(p)
    seen = {t.number for t in study.get_trials(deepcopy=False, states=FINISHED_OR_FAILED)}
    errors: list[str] = []
    reports: list[WorkerReport] = []
    try:
        while any(p.poll() is None for p in procs):
            time.sleep(POLL)
            if bar.bar.disable:
                continue
            trials = study.get_trials(deepcopy=False)  # one read per poll
            for t in trials:
                if t.state in FINISHED_OR_FAILED and t.number not in seen:
                    seen.add(t.number)
                    bar.update(study, t, trials)
            bar.update(study, None, trials)
    except KeyboardInterrupt:
        for p in procs:
            p.terminate()  # the worker fails its running trial and exits
        for p in procs:
            p.wait()
        raise
    for i, p in enumerate(procs):
        out = p.stdout.read() if p.stdout else ""
        if p.returncode != 0:
            errors.append(f"worker {i} exited with status {p.returncode}")
        elif out.strip():
            reports.append(WorkerReport(**json.loads(out)))
    bar.update(study, None)
    return errors, reports


def run_tuning(cfg: DictConfig | Mapping[str, Any]) -> TuneSummary:
    """Run the tuning study ``cfg`` (a composed ``conf/tuning.yaml``) to its n_trials.

    Raises:
        TuneConfigError: the config is invalid (no trial ran).
    """
    t0 = time.perf_counter()
    setup = prepare(cfg)
    if setup.mode == "validate":
        from mwt.tuning.validation import validate_tuning

        return validate_tuning(setup)
    refs = references(setup, announce=_say)
    study = create_study(setup)
    before = counts(study)
    summary = TuneSummary(
        setup.name, setup.storage.shown(), setup.n_trials, dashboard=setup.storage.dashboard()
    )
    todo = max(setup.n_trials - before.counted, 0)
    _say(
        f"study {setup.name}: {before.finished} of {setup.n_trials} trials finished, "
        f"{todo + before.waiting} to run with {setup.n_workers} worker(s) "
        f"({setup.n_runs} runs per trial: {len(setup.instances)} instances x seeds); "
        f"storage {setup.storage.shown()}"
    )
    reports: list[WorkerReport] = []
    if todo or before.waiting or before.running:
        bar = _Bar(setup, before.finished)
        try:
            if setup.n_workers == 1:
                try:
                    reports.append(run_worker(setup, refs, setup.worker, on_trial=bar.update))
                except WorkerError as e:
                    summary.worker_errors.append(str(e))
            else:
                summary.worker_errors, reports = _run_processes(setup, study, bar)
        finally:
            bar.close()
    after = counts(study)
    summary.ran = after.finished + after.failed - before.finished - before.failed
    summary.complete = len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))
    summary.pruned = len(study.get_trials(deepcopy=False, states=(TrialState.PRUNED,)))
    summary.failed = after.failed
    summary.solver_seconds = sum(r.solver_seconds for r in reports)
    summary.cpu_seconds = sum(r.cpu_seconds for r in reports)
    summary.solver_cpu_seconds = sum(r.solver_cpu_seconds for r in reports)
    best = _best(study)
    if best is not None:
        from mwt.tuning.outputs import write_outputs

        summary.best_value, summary.best_trial = best.value, best.number
        summary.best_params = dict(best.params)
        summary.outputs = write_outputs(setup, study, best)
    if setup.validate and best is not None:
        from mwt.tuning.validation import validate_tuning

        summary.validation = validate_tuning(setup, study=study)
    summary.seconds = time.perf_counter() - t0
    return summary
