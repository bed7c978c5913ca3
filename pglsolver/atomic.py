"""Atomic writes: every file pglsolver writes goes through a temporary and ``os.replace``.

Temporaries are named by host and PID (``.<name>.<host>.<pid>.<random>.tmp`` next to the
target), so :func:`remove_stale_temporaries` can remove those of killed writers and leave those
of live ones. Part of :mod:`pglsolver.io` (which re-exports every name here).
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import socket
import tempfile
import time
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from pglsolver._lazy import lazy_import
from pglsolver.errors import OutputPathError

xr = lazy_import("xarray")  # imported on first use: runs step before it loads


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: Temporaries of :func:`_replacing`: ``.<name>.<host>.<pid>.<random>.tmp`` next to the target,
#: so :func:`remove_stale_temporaries` can tell whether their writer is still alive.
_TMP_SUFFIX = ".tmp"


def _host() -> str:
    return socket.gethostname().split(".")[0].replace(".", "_") or "localhost"


@contextlib.contextmanager
def _replacing(path: Path) -> Iterator[str]:
    """A temporary file ``.<name>.<host>.<pid>.*.tmp`` next to ``path``, moved onto ``path``
    (after fsync) when the block succeeds and deleted when it raises. What killed writers of
    ``path`` left behind is removed first (:func:`remove_stale_temporaries`)."""
    path.parent.mkdir(parents=True, exist_ok=True)  # the CLI refuses missing ones beforehand
    if path.is_dir():
        raise OutputPathError("output", str(path), "is a directory")
    remove_stale_temporaries(path)
    prefix = f".{path.name}.{_host()}.{os.getpid()}."
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=_TMP_SUFFIX, dir=path.parent)
    os.close(fd)
    try:
        yield tmp
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; results are shared files
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and not isinstance(exc, OutputPathError) and (
            exc.filename == tmp or exc.errno in _FULL
        ):  # say what failed to be written, not the hidden temporary, and how full the disk is
            raise _not_written(path, exc.strerror or str(exc)) from None
        raise


#: errno values of a full disk or quota (HDF5 reports a full disk as EACCES on its file).
_FULL = (errno.ENOSPC, errno.EDQUOT)


def _not_written(path: Path, why: str) -> OutputPathError:
    """The error of a write of ``path`` that failed: the reason and the free space there."""
    free = shutil.disk_usage(path.parent).free
    return OutputPathError(
        "output", str(path), f"could not be written ({why}; {free / 1e6:.3g} MB free on its "
        "disk): free space there (or choose another folder) and run it again",
    )  # fmt: skip


def write_atomic(ds: xr.Dataset, path: str | os.PathLike, encoding: Mapping | None = None) -> Path:
    """Write ``ds`` to netCDF4 at ``path`` through a temporary file and ``os.replace``.

    A crash at any moment leaves either the previous file or the complete new one, never a
    half-written file under ``path``. Float variables are zlib-compressed unless ``encoding``
    says otherwise.
    """
    path = Path(path)
    enc: dict[str, dict] = {}
    for name, var in ds.variables.items():
        if var.dtype.kind == "f" and var.ndim > 0:
            enc[name] = {"zlib": True, "complevel": 4}
    for name, e in (encoding or {}).items():
        enc[name] = {**enc.get(name, {}), **e}
    with _replacing(path) as tmp:
        try:
            ds.to_netcdf(tmp, format="NETCDF4", engine="netcdf4", encoding=enc)
        except RuntimeError as exc:  # the HDF5 library says "HDF error" when the disk is full
            if "HDF error" not in str(exc):
                raise
            raise _not_written(path, str(exc)) from None
    return path


def write_text_atomic(text: str, path: str | os.PathLike) -> Path:
    """Write a text file atomically (as :func:`write_atomic`)."""
    path = Path(path)
    with _replacing(path) as tmp:
        Path(tmp).write_text(text)
    return path


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[str]:
    """A temporary path to write ``path``'s new content to, moved onto ``path`` when the
    block succeeds (as :func:`write_atomic`), for writers that take a file name."""
    with _replacing(Path(path)) as tmp:
        yield tmp


def savefig_atomic(fig: Any, path: str | os.PathLike, **kwargs: Any) -> Path:
    """``fig.savefig(path, **kwargs)`` atomically (as :func:`write_atomic`): a kill while a
    large figure is written leaves the previous picture or none, never a truncated one. The
    format comes from the suffix of ``path`` (unless ``format`` is given)."""
    path = Path(path)
    kwargs.setdefault("format", path.suffix.lstrip(".") or None)
    with _replacing(path) as tmp:
        fig.savefig(tmp, **kwargs)
    return path


#: A temporary of another host (a cluster node) counts as abandoned after this many seconds.
FOREIGN_TMP_AGE = 24 * 3600.0


def _writer_gone(host: str, pid: str, path: Path) -> bool:
    """Whether the process ``pid`` of ``host`` that named the temporary ``path`` no longer runs
    (a writer on another host cannot be checked from here: it counts as alive for
    :data:`FOREIGN_TMP_AGE` after its last write)."""
    if host != _host():
        try:
            return time.time() - path.stat().st_mtime > FOREIGN_TMP_AGE
        except FileNotFoundError:
            return False
    if not pid.isdigit():
        return False
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # alive, another user's
        return False
    return False


def remove_stale_temporaries(out: str | os.PathLike) -> list[Path]:
    """Delete the temporaries ``.<name>.<host>.<pid>.*.tmp`` of ``out`` whose writer is gone.

    :func:`write_atomic` writes through such a file; SIGKILL in mid-write leaves it behind
    (never a partial ``out``). A temporary of a writer that still runs (another process
    writing the same file), of another host (unless older than :data:`FOREIGN_TMP_AGE`) or
    without a writer in its name is left alone.
    """
    out = Path(out)
    if not out.parent.is_dir():
        return []
    stale = []
    for p in out.parent.glob(f".{out.name}.*{_TMP_SUFFIX}"):
        parts = p.name[len(out.name) + 2 : -len(_TMP_SUFFIX)].split(".")
        if len(parts) >= 3 and _writer_gone(parts[0], parts[1], p):
            with contextlib.suppress(FileNotFoundError):
                p.unlink()
            stale.append(p)
    return stale


def remove_stale_temporaries_under(folder: str | os.PathLike) -> list[Path]:
    """Delete every temporary ``.<name>.<host>.<pid>.*.tmp`` below ``folder`` whose writer is
    gone (as :func:`remove_stale_temporaries`, for files that are not written again: a figure
    killed in mid-write that a later run finds up to date)."""
    stale = []
    for p in Path(folder).rglob(f".*{_TMP_SUFFIX}"):
        parts = p.name[1 : -len(_TMP_SUFFIX)].rsplit(".", 3)
        if len(parts) == 4 and p.is_file() and _writer_gone(parts[1], parts[2], p):
            with contextlib.suppress(FileNotFoundError):
                p.unlink()
            stale.append(p)
    return stale
