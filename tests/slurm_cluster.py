"""A one-node SLURM cluster in a temporary folder, for the real test of
``hydra/launcher=slurm`` (tests/test_slurm.py) and for trying the cluster
path on a laptop (docs/runner.md has the same recipe by hand).

It needs Debian's (or Ubuntu's) ``slurmctld``, ``slurmd``, ``slurm-client``
and ``munge`` packages and root (slurmd starts the jobs as their user). All
state, sockets and logs live in the folder; nothing under /etc is used. The
config keeps to what one machine needs: ``ProctrackType=proctrack/linuxproc``
and ``TaskPlugin=task/none`` (no cgroups), no accounting (so ``sacct`` has
nothing: submitit then learns that a task ended from its result file), and
``KillWait=1`` so that ``scancel`` kills a task within a second or two.

    python tests/slurm_cluster.py /tmp/slurm     # start; prints the export line
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

PACKAGES = "slurmctld slurmd slurm-client munge"
BINARIES = ("munged", "slurmctld", "slurmd", "sinfo", "sbatch", "squeue", "scancel")


class ClusterUnavailable(RuntimeError):
    """The cluster cannot start here; the message says why."""


@dataclass
class Cluster:
    folder: Path
    conf: Path
    node: str
    procs: list[subprocess.Popen] = field(default_factory=list)

    @property
    def env(self) -> dict[str, str]:
        """The environment of a SLURM client of this cluster (sbatch, squeue, submitit)."""
        return {**os.environ, "SLURM_CONF": str(self.conf)}

    def run(self, *cmd: str, timeout: float = 30) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            list(cmd), env=self.env, capture_output=True, text=True, timeout=timeout
        )

    def jobs(self) -> list[tuple[str, str]]:
        """(job id, state) of every job in the queue; array tasks as ``<array>_<task>``."""
        out = self.run("squeue", "-h", "-r", "-o", "%i %T").stdout
        return [tuple(line.split()[:2]) for line in out.splitlines() if line.strip()]  # type: ignore[misc]

    def stop(self) -> None:
        for p in reversed(self.procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + 10
        for p in reversed(self.procs):
            with contextlib.suppress(subprocess.TimeoutExpired):
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            if p.poll() is None:
                p.kill()
                p.wait()
        self.procs.clear()

    def log_tail(self, lines: int = 15) -> str:
        out = []
        for name in ("munged.log", "slurmctld.log", "slurmd.log"):
            path = self.folder / name
            if path.exists():
                tail = path.read_text(errors="replace").splitlines()[-lines:]
                out.append(f"--- {name}\n" + "\n".join(tail))
        return "\n".join(out)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _memory_mb() -> int:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(line.split()[1]) // 1024
    return 4096


def slurm_conf(folder: Path, node: str, cpus: int, memory_mb: int) -> str:
    """The config of a one-node cluster whose state lives in ``folder``."""
    return f"""\
ClusterName=mwt-test
SlurmctldHost={node}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
AuthType=auth/munge
AuthInfo=socket={folder}/munge.socket
CredType=cred/munge
StateSaveLocation={folder}/state
SlurmdSpoolDir={folder}/spool
SlurmctldPidFile={folder}/slurmctld.pid
SlurmdPidFile={folder}/slurmd.pid
SlurmctldLogFile={folder}/slurmctld.log
SlurmdLogFile={folder}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MpiDefault=none
KillWait=1
MinJobAge=5
InactiveLimit=0
NodeName={node} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={memory_mb} State=UNKNOWN
PartitionName=debug Nodes={node} Default=YES MaxTime=INFINITE State=UP
"""


def start(folder: Path, timeout: float = 30) -> Cluster:
    """Start munged, slurmctld and slurmd with their state in ``folder``.

    Raises:
        ClusterUnavailable: a binary is missing, not root, or the node did
            not come up (the message has the daemons' last log lines).
    """
    missing = [b for b in BINARIES if shutil.which(b) is None]
    if missing:
        raise ClusterUnavailable(f"{', '.join(missing)} not installed (apt-get install {PACKAGES})")
    if os.geteuid() != 0:
        raise ClusterUnavailable("slurmd of a one-node test cluster has to run as root")
    folder.mkdir(parents=True, exist_ok=True)
    os.chmod(folder, 0o700)  # munged refuses a socket folder others can write to
    for sub in ("state", "spool"):
        (folder / sub).mkdir(exist_ok=True)
    key = folder / "munge.key"
    key.write_bytes(os.urandom(1024))
    os.chmod(key, 0o400)
    node = socket.gethostname().split(".")[0]
    conf = folder / "slurm.conf"
    conf.write_text(slurm_conf(folder, node, os.cpu_count() or 1, _memory_mb() * 3 // 4))
    cluster = Cluster(folder, conf, node)

    def daemon(*cmd: str) -> None:
        log = open(folder / f"{Path(cmd[0]).name}.out", "w")  # noqa: SIM115 (kept by Popen)
        cluster.procs.append(
            subprocess.Popen(
                list(cmd),
                env=cluster.env,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        )

    try:
        daemon(
            "munged",
            "--foreground",
            "--force",
            f"--socket={folder}/munge.socket",
            f"--key-file={key}",
            f"--log-file={folder}/munged.log",
            f"--pid-file={folder}/munged.pid",
            f"--seed-file={folder}/munged.seed",
        )
        _wait(lambda: (folder / "munge.socket").exists(), timeout, "munged", cluster)
        daemon("slurmctld", "-D", "-i", "-f", str(conf))
        daemon("slurmd", "-D", "-f", str(conf), "-N", node)

        def idle() -> bool:
            out = cluster.run("sinfo", "-h", "-o", "%T", timeout=10)
            return out.returncode == 0 and out.stdout.strip() in ("idle", "mixed")

        _wait(idle, timeout, "the node", cluster)
    except BaseException:
        cluster.stop()
        raise
    return cluster


def _wait(ready, timeout: float, what: str, cluster: Cluster) -> None:  # type: ignore[no-untyped-def]
    deadline = time.monotonic() + timeout
    while not ready():
        dead = [p for p in cluster.procs if p.poll() is not None]
        if dead or time.monotonic() > deadline:
            late = f"{what} not up in {timeout:.0f} s"
            why = f"{Path(dead[0].args[0]).name} exited" if dead else late
            raise ClusterUnavailable(f"{why}\n{cluster.log_tail()}")
        time.sleep(0.2)


if __name__ == "__main__":
    c = start(Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/mwt-slurm").resolve())
    print(f"cluster up; stop it with: kill {' '.join(str(p.pid) for p in c.procs)}")
    print(f"export SLURM_CONF={c.conf}")
