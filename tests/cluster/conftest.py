"""The one-node SLURM cluster of tests/cluster/slurm-up, and the helpers of the tests using it.

The tests run only on that cluster (its ClusterName ``pgltest``), never on a real one, and skip
with one line saying why where it is not up. They share its one node, so they run one at a
time, also under pytest-xdist (:func:`one_at_a_time`).
"""

from __future__ import annotations

import fcntl
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.workflow.conftest import ROOT, write_config

CLUSTER, ACCOUNT, PARTITION = "pgltest", "pgltest", "debug"
UP = "tests/cluster/slurm-up starts it (as root on Debian; .ci/run does)"


def _out(*cmd: str) -> str:
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=False)
    if proc.returncode:
        raise RuntimeError(proc.stderr.strip() or f"{cmd[0]} exited {proc.returncode}")
    return proc.stdout


def cluster_problem() -> str | None:
    """Why the test cluster cannot be used (None: it can)."""
    if shutil.which("sinfo") is None:
        return f"no SLURM test cluster here: {UP}"
    try:
        config = _out("scontrol", "show", "config")
        states = _out("sinfo", "-h", "-N", "-o", "%T").split()
    except (RuntimeError, subprocess.TimeoutExpired) as exc:
        return f"SLURM does not answer ({str(exc).splitlines()[0]}): {UP}"
    m = re.search(r"^ClusterName\s*=\s*(\S+)", config, re.M)
    if m is None or m.group(1) != CLUSTER:
        return f"SLURM cluster {m and m.group(1)} is not the test cluster {CLUSTER}: not used"
    if not states or not set(states) <= {"idle", "mixed", "allocated"}:
        return f"the test cluster's node is {' '.join(states) or 'missing'}: {UP}"
    return None


@pytest.fixture(scope="session")
def slurm() -> int:
    """The test cluster is up: its node's CPUs."""
    problem = cluster_problem()
    if problem:
        pytest.skip(problem)
    return int(_out("sinfo", "-h", "-N", "-o", "%c").split()[0])


@pytest.fixture
def one_at_a_time(tmp_path_factory):
    """Hold the cluster for one test: a lock shared by the xdist workers (and pytest runs)."""
    with open(tmp_path_factory.getbasetemp().parent / "slurm-tests.lock", "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        yield


def sacct(ids) -> dict[str, dict[str, str]]:
    """SLURM's accounting of the jobs ``ids``: job id -> State, TimelimitRaw (min), ReqMem,
    ReqCPUS, JobName, Comment (the rules: AccountingStoreFlags=job_comment)."""
    fields = ["JobIDRaw", "State", "TimelimitRaw", "ReqMem", "ReqCPUS", "JobName", "Comment"]
    out = _out("sacct", "-X", "-P", "-n", "-j", ",".join(ids), "-o", ",".join(fields))
    rows = [dict(zip(fields, line.split("|"), strict=True)) for line in out.splitlines()]
    return {r["JobIDRaw"]: r for r in rows}


def queue_of(workdir: Path) -> list[str]:
    """``squeue``'s jobs (any user, any state it lists) that run in ``workdir``."""
    lines = _out("squeue", "-h", "-o", "%i|%Z").split()
    return [j for j, _, d in (ln.partition("|") for ln in lines) if Path(d) == workdir]


def submitted(log: str) -> dict[str, str]:
    """SLURM job id -> its log file, as Snakemake's output names them."""
    found = re.findall(r"has been submitted with SLURM jobid (\d+) \(log: (\S+)\)", log)
    return dict(found)


class Study:
    """A working directory like the repository (``Snakefile``, ``workflow/``,
    ``config/<study>.yaml``) with a global profile ``mysite``, where the commands of
    docs/cluster.md run as written."""

    def __init__(self, path: Path, cfg: dict, site: str | None = None):
        self.dir, self.name = path, cfg["study"]
        (path / "config").mkdir(parents=True)
        for name in ("Snakefile", "workflow"):
            (path / name).symlink_to(ROOT / name)
        write_config(path / "config" / f"{self.name}.yaml", cfg)
        if site is not None:
            (path / "xdg" / "snakemake" / "mysite").mkdir(parents=True)
            (path / "xdg" / "snakemake" / "mysite" / "config.yaml").write_text(site)
        bindir = str(Path(sys.executable).parent)  # snakemake and pgl of this environment
        self.env = {**os.environ, "PATH": os.pathsep.join([bindir, os.environ["PATH"]]),
                    "XDG_CONFIG_HOME": str(path / "xdg"), "PYTHONWARNINGS": "ignore"}  # fmt: skip

    @property
    def root(self) -> Path:
        """The study's results folder."""
        return self.dir / "results" / self.name

    def argv(self, command: str, *extra: str) -> list[str]:
        """The words of a command of the docs for this study, ``extra`` appended."""
        assert "config/<study>.yaml" in command, command
        return [*shlex.split(command.replace("<study>", self.name)), *extra]

    def run(self, command: str, *extra: str, timeout: float = 600):
        """Run a command of the docs to its end: the CompletedProcess (output merged)."""
        return subprocess.run(self.argv(command, *extra), cwd=self.dir, env=self.env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=timeout, check=False)  # fmt: skip

    def start(self, command: str, *extra: str, log: Path) -> subprocess.Popen:
        """Start a command of the docs in a session of its own, its output into ``log``."""
        with open(log, "w") as fh:
            return subprocess.Popen(self.argv(command, *extra), cwd=self.dir, env=self.env,
                                    stdout=fh, stderr=subprocess.STDOUT,
                                    start_new_session=True)  # fmt: skip
