"""The checks every ``pgl`` subcommand makes on its inputs before any work starts.

Output paths must be writable files in an existing directory (``-o`` into a missing directory
is refused, not created; a directory or a read-only place is refused before minutes of
computing), input files must be readable and of the expected kind (a run file, a cube, a
points file, ...: :func:`pglsolver.io.file_kind`), and sizes are bounded
(:mod:`pglsolver.study.limits`, lifted by ``--allow-large``). Each check raises a
:class:`~pglsolver.errors.ParameterError` naming the flag and the value; :func:`pglsolver.cli.main`
turns it into one line on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from pglsolver.errors import OutputPathError, ParameterError, finite_number
from pglsolver.io import FILE_KINDS, expect_kind
from pglsolver.study.limits import check_size

__all__ = [
    "add_allow_large",
    "add_force",
    "disk_room",
    "finite",
    "input_file",
    "output_file",
    "size",
]


def add_allow_large(p: argparse.ArgumentParser) -> None:
    """The ``--allow-large`` flag of a subcommand with size limits."""
    p.add_argument(
        "--allow-large",
        action="store_true",
        help="lift the size limits (mesh, grid, samples) for a deliberately large job",
    )


#: The kinds of files (:data:`pglsolver.io.FILE_KINDS`) that are results: an existing one is
#: replaced only when asked (``--force``).
RESULT_KINDS = ("run", "failure", "cube", "points", "label", "theory")


def add_force(p: argparse.ArgumentParser) -> None:
    """The ``--force`` flag of a subcommand that writes result files."""
    p.add_argument(
        "--force",
        action="store_true",
        help="replace an existing result file (run, state, label, cube, points or theory file) "
        "at the output path; never the command's own input",
    )


def output_file(
    path: str | os.PathLike,
    field: str = "output",
    suffixes: tuple[str, ...] = (),
    *,
    force: bool | None = None,
    inputs: tuple[tuple[str, str | os.PathLike | None], ...] = (),
) -> Path:
    """``path`` if it can be written: not a directory, its directory exists and is writable
    (and an existing file there is writable), its suffix one of ``suffixes`` (when given).

    ``inputs``: (flag, path) of the command's inputs; the output is never one of them (the
    same file, or a hard link of it). ``force`` (a command that writes result files): an
    existing result file (:data:`RESULT_KINDS`) at ``path`` is refused unless it is True."""
    p = Path(path)
    if suffixes and p.suffix.lower() not in suffixes:
        raise OutputPathError(field, str(p), f"must end in {' or '.join(suffixes)}")
    if p.is_dir():
        raise OutputPathError(field, str(p), "is a directory; give a file name")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise OutputPathError(field, str(p), f"directory {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputPathError(field, str(p), f"directory {str(parent)!r} is not writable")
    if p.exists() and not os.access(p, os.W_OK):
        raise OutputPathError(field, str(p), "exists and is not writable")
    if p.is_file():
        for flag, inp in inputs:
            if inp is not None and Path(inp).exists() and os.path.samefile(p, inp):
                raise OutputPathError(
                    field, str(p), f"is the input {flag} too: the output would be written over "
                    "its own input; give another file",
                )  # fmt: skip
        if force is False and (kind := _result_kind(p)) is not None:
            raise OutputPathError(
                field, str(p), f"exists and is {FILE_KINDS[kind]}; --force replaces it"
            )
    return p


def disk_room(path: str | os.PathLike, need: float, field: str = "output") -> None:
    """Refuse before any work an output of at least ``need`` bytes whose disk has less free:
    the write would fail only after the whole computation."""
    import shutil

    parent = Path(path).parent if str(Path(path).parent) else Path(".")
    free = shutil.disk_usage(parent).free
    if need > free:
        raise OutputPathError(field, str(path), f"needs at least {need / 1e6:.3g} MB and its "
                              f"disk has {free / 1e6:.3g} MB free")  # fmt: skip


def _result_kind(p: Path) -> str | None:
    """The kind of the result file ``p`` (None: no readable result file)."""
    from pglsolver.errors import RunFileError
    from pglsolver.io import file_kind

    try:
        kind = file_kind(p)
    except RunFileError:
        return None  # unreadable: nothing to lose
    return kind if kind in RESULT_KINDS else None


def input_file(path: str | os.PathLike, field: str, *kinds: str) -> Path:
    """``path`` if it is a readable netCDF file of one of ``kinds`` (see
    :data:`pglsolver.io.FILE_KINDS`); a missing, corrupt or wrong-kind file is refused."""
    p = Path(path)
    if p.is_file() and not os.access(p, os.R_OK):
        raise ParameterError(field, str(p), "is not readable")
    expect_kind(p, field, *kinds)
    return p


def size(field: str, value: object, n: float, limit: float, args: argparse.Namespace) -> None:
    """Refuse a size ``n`` above ``limit`` unless ``--allow-large`` was given."""
    check_size(
        field,
        value,
        n,
        limit,
        allow_large=bool(getattr(args, "allow_large", False)),
        override="--allow-large",
    )


def finite(field: str, value: float | None) -> float | None:
    """``value`` unless it is NaN or infinite (None passes):
    :func:`pglsolver.errors.finite_number`."""
    if value is not None:
        finite_number(field, value)
    return value
