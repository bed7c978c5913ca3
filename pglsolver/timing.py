"""Where a job's time goes: the process's age and CPU, and the log lines that record them.

Every workflow job logs one :data:`JOB_LINE` when its stage ends (the CPU its process used,
how long after the process started the stage began: the interpreter and the imports), and a
solve logs one :data:`POINT_LINE` per point (the solve, its in-run label checks, the file
write, the final classification). ``benchmarks/bench_study.py`` reads them back with
:func:`parse_job_line` and :func:`parse_point_line` to tell where a study's wall time went.
Linux only where it reads ``/proc``; elsewhere the ages are None and the lines say ``nan``.
"""

from __future__ import annotations

import math
import os
import re
import resource
import time

#: One per job, at its end: stage, CPU (user + system), and the process's age at the end and
#: when the stage began.
JOB_LINE = (
    "job {stage} done: cpu {cpu:.3f} s (user {user:.3f} s, sys {sys:.3f} s), "
    "{age:.3f} s after the process started, the stage began at {begin:.3f} s"
)
_JOB_RE = re.compile(
    r"job (?P<stage>\S+) done: cpu (?P<cpu>[\d.]+) s \(user (?P<user>[\d.]+) s, "
    r"sys (?P<sys>[\d.]+) s\), (?P<age>[\d.na]+) s after the process started, "
    r"the stage began at (?P<begin>[\d.na]+) s"
)
#: One per solved point: its solve (the solver's wall_time, its in-run label checks included),
#: the run file's write, and its final classification where the same job makes the label.
POINT_LINE = (
    "point {out}: solve {solve:.4f} s (label checks {label:.4f} s), write {write:.4f} s, "
    "classify {classify:.4f} s"
)
_POINT_RE = re.compile(
    r"point (?P<out>\S+): solve (?P<solve>[\d.na]+) s \(label checks (?P<label>[\d.na]+) s\), "
    r"write (?P<write>[\d.na]+) s, classify (?P<classify>[\d.na]+) s"
)


def process_age() -> float | None:
    """Seconds since this process started (Linux ``/proc``, 10 ms resolution; None elsewhere)."""
    try:
        with open("/proc/self/stat") as f:
            ticks = float(f.read().rsplit(")", 1)[1].split()[19])  # field 22, starttime
        with open("/proc/uptime") as f:
            uptime = float(f.read().split()[0])
        return uptime - ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


def cpu_times() -> tuple[float, float]:
    """(user, system) CPU seconds of this process so far."""
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime, r.ru_stime


class JobClock:
    """The clock of one job: started where its stage begins, :meth:`line` at its end."""

    def __init__(self, stage: str) -> None:
        self.stage = stage
        age = process_age()
        self.begin = math.nan if age is None else age
        self.t0 = time.perf_counter()

    def line(self) -> str:
        """:data:`JOB_LINE` of the job so far."""
        user, sys_ = cpu_times()
        age = self.begin + time.perf_counter() - self.t0
        return JOB_LINE.format(stage=self.stage, cpu=user + sys_, user=user, sys=sys_, age=age,
                               begin=self.begin)  # fmt: skip


def point_line(out: object, solve: float, label: float, write: float, classify: float) -> str:
    """:data:`POINT_LINE` of one point (NaN where a part did not happen)."""
    return POINT_LINE.format(out=out, solve=solve, label=label, write=write, classify=classify)


def _floats(m: re.Match[str], skip: tuple[str, ...]) -> dict[str, object]:
    return {k: (v if k in skip else float(v)) for k, v in m.groupdict().items()}


def parse_job_line(text: str) -> dict[str, object] | None:
    """The fields of the last :data:`JOB_LINE` in ``text`` (a job's log), None without one."""
    found = list(_JOB_RE.finditer(text))
    return _floats(found[-1], ("stage",)) if found else None


def parse_point_line(text: str) -> list[dict[str, object]]:
    """The fields of every :data:`POINT_LINE` in ``text``."""
    return [_floats(m, ("out",)) for m in _POINT_RE.finditer(text)]
