"""The task function: plan a study, skip the finished runs, execute the rest.

It is separate from the ``@hydra.main`` entry (:mod:`mwt.runner.app`), as in
lightning-hydra-template, so tests and other drivers (Optuna) call it with a
config composed by Hydra's compose API.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from mwt.runner.execute import execute
from mwt.runner.plan import Plan, PlanError, Run, build_plan
from mwt.solvers.cache import instance_cache
from mwt.store.configs import save_study_config
from mwt.store.files import FULL, DiskFullError, RunStore, experiments_base

log = logging.getLogger(__name__)


@dataclass
class Summary:
    """What one study process did."""

    experiment: str
    store: Path
    total: int
    planned: int
    done: int = 0
    skipped: int = 0
    busy: int = 0
    failed: int = 0
    taken: int = 0  # runs of other shards done here (included in done)
    seconds: float = 0.0
    failures: list[str] = field(default_factory=list)
    dry_run: bool = False
    stale: str = ""  # the stale-records line, if stored runs of another version were met
    corrupt: list[str] = field(default_factory=list)  # records quarantined (or, dry run, found)

    @property
    def ok(self) -> bool:
        return self.failed == 0

    def text(self) -> str:
        shard = "" if self.planned == self.total else f" (this shard: {self.planned})"
        if self.dry_run:
            return (
                f"experiment {self.experiment} (dry run): {self.total} runs{shard}, "
                f"{self.skipped} already stored, {self.planned - self.skipped} to run; "
                f"store {self.store}/runs/" + (f"\n{self.stale}" if self.stale else "")
            ) + "".join(f"\n  corrupt (would be redone): {c}" for c in self.corrupt)
        taken = f" ({self.taken} of the done runs from other shards)" if self.taken else ""
        lines = [
            f"experiment {self.experiment}: {self.total} runs{shard}: {self.done} done, "
            f"{self.skipped} skipped (already stored), {self.busy} left to another process, "
            f"{self.failed} failed, in {self.seconds:.1f} s" + taken,
            f"records: {self.store}/runs/  (load: mwt.load_runs({self.experiment!r}"
            + (
                ""
                if self.store.parent == experiments_base().resolve()
                else f", base={str(self.store.parent)!r}"
            )
            + "))",
        ]
        if self.stale:
            lines.append(self.stale)
        if self.corrupt:
            lines.append(
                f"{len(self.corrupt)} corrupt record(s) moved to {self.store}/quarantine/ "
                "and their runs redone:"
            )
            lines += [f"  corrupt: {c}" for c in self.corrupt[:10]]
        lines += [f"  failed: {f}" for f in self.failures[:10]]
        if len(self.failures) > 10:
            lines.append(f"  ... and {len(self.failures) - 10} more failures")
        return "\n".join(lines)


def _progress(total: int, enabled: bool, desc: str, position: int | None = None) -> Any:
    from tqdm import tqdm

    return tqdm(
        total=total,
        disable=not enabled,
        desc=desc,
        unit="run",
        file=sys.stderr,
        mininterval=0.5,
        dynamic_ncols=True,
        position=position,  # the shards of a local launch share the terminal: a line each
    )


def check_study(cfg: DictConfig) -> Plan:
    """Plan the study ``cfg`` without running it: every check that precedes a run.

    Raises:
        PlanError, InstanceConfigError: the study is invalid.
    """
    plan = build_plan(cfg)
    plan.shard(int(cfg.runner.shard), int(cfg.runner.shards))
    store = RunStore.for_experiment(plan.experiment, Path(str(cfg.base)).resolve())
    policy = stale_policy(cfg.runner)
    instance_cache_size(cfg.runner)
    if not cfg.runner.force:
        ok, _, _ = sound_records(store, plan, move=False)
        stale_runs(plan, store, ok, policy)
    return plan


def sound_records(store: RunStore, plan: Plan, *, move: bool) -> tuple[set[str], set[str], list]:
    """The keys of the stored ok and failed records of ``plan`` that can be trusted.

    A record file that does not parse, is empty, or whose key is not its file's
    is treated as missing: with ``move`` it is moved to ``<study>/quarantine/``
    (with a warning naming it) so that the run is executed again. A corrupt
    line of a segment is never counted (the index skips it); with ``move`` it
    is copied to ``quarantine/`` (it cannot be cut out of its writer's file).
    Returns (ok, failed, descriptions of the corrupt records).
    """
    ok, failed = store.scan()
    planned = {r.key for r in plan.runs}
    corrupt: list[str] = []
    for keys, is_failed in ((ok, False), (failed, True)):
        for key in sorted(keys & planned):
            reason = store.corrupt(key, failed=is_failed)
            if reason is None:
                continue
            if not store.in_segments(key, failed=is_failed):  # (else a segment's record counts)
                keys.discard(key)
            where = store.path(key, failed=is_failed)
            if move:
                moved = store.quarantine(key, reason, failed=is_failed)
                if moved is not None:  # (quarantine warned, naming both paths)
                    corrupt.append(f"{where.name}: {reason} (now {moved})")
            else:
                corrupt.append(f"{where}: {reason}")
    for bad in store.corrupt_lines():
        if bad.key is not None and bad.key not in planned:
            continue
        if not move:
            corrupt.append(f"{bad}: {bad.reason}")
        elif (copy := store.quarantine_line(bad)) is not None:
            corrupt.append(f"{bad}: {bad.reason} (copied to {copy}, skipped)")
    return ok, failed, corrupt


#: What to do with stored runs made by another solver version.
STALE_POLICIES = ("error", "rerun", "keep")


def instance_cache_size(runner: Any) -> int | None:
    """``runner.instance_cache``, checked (None: each solver's default)."""
    from mwt.solvers.cache import check_size

    size = runner.get("instance_cache")
    if size is None:
        return None
    try:
        return check_size(size, "runner.instance_cache")
    except ValueError as e:
        raise PlanError(f"{e} (or null: the solver's default)") from None


def stale_policy(runner: Any) -> str:
    """``runner.stale``, checked."""
    policy = str(runner.get("stale", "error"))
    if policy not in STALE_POLICIES:
        raise PlanError(f"runner.stale: {policy!r} is not one of {', '.join(STALE_POLICIES)}")
    return policy


class StaleRunsError(PlanError):
    """Stored runs of another solver version met with ``runner.stale=error``."""


def stale_runs(plan: Plan, store: RunStore, ok: set[str], policy: str) -> tuple[set[str], str]:
    """The stored (ok) runs of ``plan`` whose record has another ``solver_version``.

    Returns the stale keys and a line saying what was found; raises
    :class:`StaleRunsError` under ``policy == "error"``.
    """
    from mwt.solvers import get_solver

    found: dict[str, dict[str, int]] = {}
    keys: set[str] = set()
    for run in plan.runs:
        if run.key not in ok:
            continue
        current = get_solver(run.solver).fingerprint
        stored = store.solver_version(run.key)
        if stored != current:
            keys.add(run.key)
            by = found.setdefault(run.solver, {})
            by[str(stored or "unversioned")] = by.get(str(stored or "unversioned"), 0) + 1
    if not keys:
        return keys, ""
    parts = []
    for solver, olds in sorted(found.items()):
        n = sum(olds.values())
        was = ", ".join(f"{v}: {c}" for v, c in sorted(olds.items()))
        parts.append(
            f"{n} stored runs were made by another version of {solver} ({was}; "
            f"this code is {get_solver(solver).fingerprint})"
        )
    text = "; ".join(parts)
    if policy == "error":
        raise StaleRunsError(
            f"{text}. Rerun them with runner.stale=rerun, keep them with runner.stale=keep "
            "(the report lists the solver versions of its runs)"
        )
    action = "rerunning them" if policy == "rerun" else "keeping them (runner.stale=keep)"
    return keys, f"stale: {text}; {action}"


def run_study(cfg: DictConfig, plan: Plan | None = None) -> Summary:
    """Execute the study ``cfg`` (this process's shard of it) and return its summary.

    Raises:
        PlanError, InstanceConfigError: the study is invalid (nothing ran).
    """
    t0 = time.perf_counter()
    plan = plan if plan is not None else build_plan(cfg)
    rc = cfg.runner
    mine = plan.shard(int(rc.shard), int(rc.shards))
    store = RunStore.for_experiment(plan.experiment, Path(str(cfg.base)).resolve())
    summary = Summary(plan.experiment, store.root, total=len(plan.runs), planned=len(mine))
    policy = stale_policy(rc)
    cache_size = instance_cache_size(rc)
    if rc.dry_run:
        summary.dry_run = True
        ok, _, summary.corrupt = sound_records(store, plan, move=False)
        if not rc.force:
            _, summary.stale = stale_runs(plan, store, ok, policy)
        summary.skipped = sum(r.key in ok for r in mine)
        summary.seconds = time.perf_counter() - t0
        return summary
    try:
        with instance_cache({r.solver for r in plan.runs}, cache_size):
            _execute_study(cfg, plan, mine, store, summary, policy)
    except (OSError, DiskFullError) as e:  # a full filesystem: one clear line, no temp file
        if isinstance(e, DiskFullError):
            where, err = e.path, e.err
        elif e.errno in FULL:
            where, err = Path(e.filename or store.root), e
        else:
            raise
        stored = len(store.scan()[0] & {r.key for r in plan.runs})
        note = (
            f"{stored} of the study's {len(plan.runs)} runs are stored; free some space "
            "and rerun the same command to resume"
        )
        raise DiskFullError(where, err, note) from None
    summary.seconds = time.perf_counter() - t0
    return summary


def _execute_study(
    cfg: DictConfig, plan: Plan, mine: list[Run], store: RunStore, summary: Summary, policy: str
) -> None:
    rc = cfg.runner
    store.runs_dir.mkdir(parents=True, exist_ok=True)
    store.remove_stale_temp()
    container = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(container, dict)
    save_study_config(store.root, container)
    since = time.time()  # a record newer than this was written by this launch
    ok, failed, summary.corrupt = sound_records(store, plan, move=True)
    rerun: set[str] = set()
    if not rc.force:
        stale, summary.stale = stale_runs(plan, store, ok, policy)
        if policy == "rerun":
            rerun = stale
    skip = set() if rc.force else (ok if rc.retry_failed else ok | failed) - rerun
    shard, shards = int(rc.shard), int(rc.shards)
    desc = plan.experiment if shards == 1 else f"{plan.experiment} [shard {shard}/{shards}]"
    line = shard if shards > 1 and sys.stderr.isatty() else None  # not in a SLURM log
    bar = _progress(len(mine), bool(rc.progress), desc, position=line)
    try:
        for run, taken in _schedule(plan, shard, shards, bool(rc.steal)):
            if taken and not store.locking:
                break  # without flock, shards must not overlap
            outcome = "skipped" if run.key in skip else None
            if outcome is None:
                with store.claim(run.key) as claimed:
                    again = bool(rc.force) or run.key in rerun
                    if not claimed or store.written_since(run.key, since, ok=again):
                        outcome = "busy"  # another process has it, or ran it meanwhile
                    elif not again and store.has(run.key):
                        outcome = "skipped"
                    else:
                        _execute_and_store(run, plan.experiment, store, summary, bool(rc.fsync))
                        outcome = "ran"
            if not taken:
                summary.skipped += outcome == "skipped"
                summary.busy += outcome == "busy"
                bar.update()
            elif outcome == "ran":  # the bar counts this shard's runs and those it took over
                summary.taken += 1
                bar.total += 1
                bar.update()
    finally:
        bar.close()


def _schedule(plan: Plan, shard: int, shards: int, steal: bool) -> Iterator[tuple[Run, bool]]:
    """This shard's runs, then (``steal``) the other shards' unstarted runs.

    Every shard works through its runs largest instance first (stable, so the
    runs of one instance stay adjacent and its cached precomputation is
    reused), and takes over the others' runs from the far end of that order,
    smallest first: the shards meet in the middle and the last runs of a
    launch are short ones, the longest-processing-time-first rule. Taking
    over balances shards whose runs differ in length, and lets the jobs that
    are alive finish the runs of a shard that died or never started (a SLURM
    array task).
    """
    order = sorted(range(len(plan.runs)), key=lambda i: -plan.runs[i].instance.n)
    for i in order:
        if i % shards == shard:
            yield plan.runs[i], False
    if steal and shards > 1:
        for i in reversed(order):
            if i % shards != shard:
                yield plan.runs[i], True


def _execute_and_store(
    run: Run, experiment: str, store: RunStore, summary: Summary, fsync: bool
) -> None:
    rec = execute(run, experiment)
    store.write(rec, fsync=fsync)
    if rec["status"] == "ok":
        summary.done += 1
    else:
        summary.failed += 1
        msg = f"{run.instance.id} {run.solver} seed={run.seed}: {rec['error']}"
        summary.failures.append(msg)
        log.warning("run %s failed: %s", run.key[:12], msg)
