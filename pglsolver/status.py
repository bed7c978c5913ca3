"""The solve status of a study point: one type, its CF flag, whether it solved, its record form.

:class:`Status` is the one home of the status names (re-exported by :mod:`pglsolver.io`, the
home of the file conventions that store them): run files, failure records and label files carry
the name in their ``status`` attribute, cubes the int8 :attr:`Status.flag`. A member is a
``str`` (a :class:`~enum.StrEnum`): it compares equal to the name read back from a file.
Light on purpose (no numpy): the workflow's DAG build and every layer import it.
"""

from __future__ import annotations

from enum import StrEnum


class Status(StrEnum):
    """How the solve of a point ended (or that it has not run).

    ``not_run``: no state file (yet). ``ok``: the run reached its stop criterion (or had none).
    ``not_converged``: a steady-state tolerance was set and not reached by t_end.
    ``provisional``: the run hit its t_end cap while its label was still changing (the
    label-stability stop of a study). ``failed``: the solve raised (blow-up, bad input): its
    state file is a failure record. ``not_applicable``: the point's initial state does not
    exist there (:class:`~pglsolver.errors.InapplicableStart`: a start built from the flat
    states where s ≤ 1); nothing failed and nothing is retried.
    """

    NOT_RUN = "not_run"
    OK = "ok"
    NOT_CONVERGED = "not_converged"
    FAILED = "failed"
    PROVISIONAL = "provisional"
    NOT_APPLICABLE = "not_applicable"

    @property
    def flag(self) -> int:
        """The int8 CF flag value of the status in label files and cubes."""
        return _FLAGS[self]

    @property
    def solved(self) -> bool:
        """Whether the point has a final field (``ok``, ``not_converged``, ``provisional``)."""
        return self in (Status.OK, Status.NOT_CONVERGED, Status.PROVISIONAL)

    @property
    def is_record(self) -> bool:
        """Whether its state file is a record without fields (``failed``, ``not_applicable``:
        :func:`pglsolver.io.failure_record`)."""
        return self in (Status.FAILED, Status.NOT_APPLICABLE)

    @classmethod
    def from_flag(cls, value: int) -> Status:
        """The status of CF flag ``value``."""
        return _BY_FLAG[int(value)]


_FLAGS: dict[str, int] = {
    Status.NOT_RUN: -1,
    Status.OK: 0,
    Status.NOT_CONVERGED: 1,
    Status.FAILED: 2,
    Status.PROVISIONAL: 3,
    Status.NOT_APPLICABLE: 4,
}
_BY_FLAG: dict[int, Status] = {v: Status(k) for k, v in _FLAGS.items()}

#: Status name -> int8 CF flag value (run files, label files, cubes), in flag order.
STATUS_FLAGS: dict[str, int] = {s.value: s.flag for s in Status}
#: The statuses of a solved point (it has a final field).
SOLVED_STATUSES: tuple[str, ...] = tuple(s.value for s in Status if s.solved)
#: The statuses of a state file without fields (a failure record).
RECORD_STATUSES: tuple[str, ...] = tuple(s.value for s in Status if s.is_record)

__all__ = ["RECORD_STATUSES", "SOLVED_STATUSES", "STATUS_FLAGS", "Status"]
