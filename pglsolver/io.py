"""File conventions: run files, label files and cubes on netCDF4, always written atomically.

A run file holds the final field ``psi_re``, ``psi_im`` on dims ``(y, x)`` (netCDF has no portable
complex type), optional ``rho``, diagnostics on ``time``, optional snapshots on
``(t_snap, y, x)``, and every parameter as a global attribute. :func:`read_psi` also accepts a
plain netCDF file holding only ``psi_re``, ``psi_im`` on ``(y, x)`` with coordinates ``x, y``.
A study's point ``runs/<point>/`` holds :data:`STATE_FILE` (the run file, or the
:func:`failure_record` of a failed or not applicable solve), :data:`LABEL_FILE` (the
classifier's label, or :func:`not_run_label`) and :data:`DRIFT_FILE` (:func:`drift_record`).

Every write goes through :func:`write_atomic` / :func:`write_text_atomic` (temporaries named
by host and PID, :func:`remove_stale_temporaries`); :func:`file_kind` tells the kinds of files
apart from their headers (the CLI's input checks).

(Over 350 lines: every file format pglsolver writes, and how it is written and recognised, has
its one home here, and nothing here is long; splitting it would scatter the conventions again.)
"""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import tempfile
import time
from collections.abc import Iterator, Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from pglsolver import NUMERICS_VERSION, __version__
from pglsolver._lazy import lazy_import
from pglsolver.errors import OutputPathError, RunFileError

# The solve statuses (Status: its CF flag, whether it solved, whether its state file is a
# failure record) and their tables: re-exported from the light pglsolver.status (no numpy).
from pglsolver.status import RECORD_STATUSES as RECORD_STATUSES
from pglsolver.status import SOLVED_STATUSES as SOLVED_STATUSES
from pglsolver.status import STATUS_FLAGS as STATUS_FLAGS
from pglsolver.status import Status as Status

xr = lazy_import("xarray")  # imported on first use: runs step before it loads

CONVENTIONS = "CF-1.10"

#: Names of the per-point files of a study, inside ``runs/<point>/``.
STATE_FILE = "state.nc"
LABEL_FILE = "label.nc"
DRIFT_FILE = "drift.nc"

FIELD_ATTRS: dict[str, dict[str, str]] = {
    "psi_re": {"long_name": "real part of the order parameter psi", "units": "1"},
    "psi_im": {"long_name": "imaginary part of the order parameter psi", "units": "1"},
    "rho": {"long_name": "layer thickness rho (eq0b)", "units": "1"},
}
COORD_ATTRS: dict[str, dict[str, str]] = {
    "x": {"long_name": "x position (cell centres, periodic)", "units": "1", "axis": "X"},
    "y": {"long_name": "y position (cell centres, periodic)", "units": "1", "axis": "Y"},
    "time": {"long_name": "time of diagnostics sample", "units": "1", "axis": "T"},
    "t_snap": {"long_name": "time of snapshot", "units": "1"},
}
DIAG_ATTRS: dict[str, dict[str, str]] = {
    "mean_abs2": {"long_name": "spatial mean of |psi|^2", "units": "1"},
    "rate": {"long_name": "relative rate of change ||d_t psi|| / ||psi||", "units": "1"},
    "frac_plus": {"long_name": "area fraction of the + flat phase", "units": "1"},
    "frac_minus": {"long_name": "area fraction of the - flat phase", "units": "1"},
    "mean_locked": {
        "long_name": "spatial mean of the phase-locked component A = Re(psi exp(-i theta))",
        "units": "1",
    },
}


def _attr_value(v: Any) -> Any:
    """netCDF attributes take numbers and strings only."""
    if v is None:
        return "none"
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, (int, float, str, np.integer, np.floating)):
        return v
    return str(v)


def clean_attrs(attrs: Mapping[str, Any]) -> dict[str, Any]:
    """Attributes with None/bool/other values converted into netCDF-storable ones."""
    return {k: _attr_value(v) for k, v in attrs.items()}


def history_line(what: str) -> str:
    """One CF ``history`` entry: ISO timestamp and what made the file."""
    return f"{datetime.now(UTC).isoformat(timespec='seconds')} {what}"


def _yaml_loader() -> type:
    """A safe YAML loader that refuses a key given twice in one mapping (YAML's last one
    would silently win)."""
    import yaml

    class Loader(yaml.SafeLoader):
        pass

    def mapping(loader: yaml.SafeLoader, node: yaml.MappingNode) -> dict:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            key = loader.construct_object(key_node)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} given twice (lines {seen[key]} and "
                    f"{key_node.start_mark.line + 1})", key_node.start_mark,
                )  # fmt: skip
            seen[key] = key_node.start_mark.line + 1
        return loader.construct_mapping(node)

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    return Loader


def _yaml_error(exc: Exception) -> str:
    """A YAML error on one line: what, and where (line and column)."""
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return f"{problem}{where}"


def read_yaml_mapping(path: str | os.PathLike, field: str) -> dict:
    """The mapping in a YAML file; else :class:`ParameterError` naming ``field`` and the file
    (invalid YAML and a key given twice in one line)."""
    import yaml

    from pglsolver.errors import ParameterError

    path = Path(path)
    try:
        data = yaml.load(path.read_text(), Loader=_yaml_loader())
    except OSError as exc:
        raise ParameterError(field, str(path), f"cannot be read ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise ParameterError(field, str(path), f"is not valid YAML: {_yaml_error(exc)}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ParameterError(field, str(path), "must hold a mapping of key: value")
    return data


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
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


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
            free = shutil.disk_usage(path.parent).free
            raise OutputPathError(
                "output", str(path), f"could not be written ({exc}; {free / 1e6:.3g} MB free "
                "on its disk): free space there (or choose another folder) and run it again",
            ) from None  # fmt: skip
    return path


def write_text_atomic(text: str, path: str | os.PathLike) -> Path:
    """Write a text file atomically (as :func:`write_atomic`)."""
    path = Path(path)
    with _replacing(path) as tmp:
        Path(tmp).write_text(text)
    return path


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


def grid_coords(Lx: float, Ly: float, Nx: int, Ny: int) -> dict[str, xr.DataArray]:
    """Cell-centre coordinates of the periodic box, x in [0, Lx), y in [0, Ly)."""
    x = np.arange(Nx) * (Lx / Nx)
    y = np.arange(Ny) * (Ly / Ny)
    return {
        "x": xr.DataArray(x, dims="x", attrs=COORD_ATTRS["x"]),
        "y": xr.DataArray(y, dims="y", attrs=COORD_ATTRS["y"]),
    }


def run_dataset(
    fields: Mapping[str, np.ndarray],
    box: tuple[float, float],
    attrs: Mapping[str, Any],
    diagnostics: Mapping[str, np.ndarray] | None = None,
    snapshots: Mapping[str, np.ndarray] | None = None,
) -> xr.Dataset:
    """Assemble a run file's Dataset.

    ``fields`` maps names (``psi_re``, ``psi_im``, ``rho``) to (Ny, Nx) arrays; ``diagnostics``
    maps names to 1-D arrays with ``time`` among them; ``snapshots`` maps field names to
    (n, Ny, Nx) arrays with ``t_snap`` among them.
    """
    Ny, Nx = next(iter(fields.values())).shape
    ds = xr.Dataset(coords=grid_coords(box[0], box[1], Nx, Ny))
    for name, arr in fields.items():
        ds[name] = xr.DataArray(
            np.asarray(arr, dtype=float), dims=("y", "x"), attrs=FIELD_ATTRS.get(name, {})
        )
    if diagnostics:
        ds = ds.assign_coords(time=("time", np.asarray(diagnostics["time"]), COORD_ATTRS["time"]))
        for name, arr in diagnostics.items():
            if name != "time":
                ds[name] = xr.DataArray(
                    np.asarray(arr), dims="time", attrs=DIAG_ATTRS.get(name, {})
                )
    if snapshots and len(snapshots.get("t_snap", ())):
        ds = ds.assign_coords(
            t_snap=("t_snap", np.asarray(snapshots["t_snap"]), COORD_ATTRS["t_snap"])
        )
        for name, arr in snapshots.items():
            if name != "t_snap":
                ds[f"{name}_snap"] = xr.DataArray(
                    np.asarray(arr),
                    dims=("t_snap", "y", "x"),
                    attrs={**FIELD_ATTRS.get(name, {}), "long_name": f"snapshots of {name}"},
                )
    ds.attrs = clean_attrs({"Conventions": CONVENTIONS, **attrs})
    return ds


def _open(path: str | os.PathLike) -> xr.Dataset:
    path = Path(path)
    if not path.is_file():
        raise RunFileError(f"{path}: no such file")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load()
    except (OSError, ValueError) as exc:
        raise RunFileError(f"{path}: not a readable netCDF file ({exc})") from None


#: What :func:`file_kind` tells apart, with the words the CLI uses for them.
FILE_KINDS: dict[str, str] = {
    "run": "a run file (pgl run, a study's state.nc)",
    "failure": "a failure record (the state.nc of a failed or not applicable solve)",
    "cube": "a result cube (pgl merge: cube.nc)",
    "points": "a points file (pgl merge: points.nc)",
    "label": "a label file (label.nc)",
    "theory": "a theory file (theory/b~<b>.nc)",
    "psi": "a plain psi file (psi_re, psi_im on y, x)",
    "netcdf": "a netCDF file of no pglsolver kind",
}


def read_header(
    path: str | os.PathLike, data: tuple[str, ...] = ()
) -> tuple[str, dict[str, Any], dict[str, np.ndarray]]:
    """(kind, global attributes, the variables named in ``data`` that exist) of a netCDF
    file, opened once; the kind is a key of :data:`FILE_KINDS`, told from the header alone.

    Raises :class:`RunFileError` when ``path`` is missing, a directory, unreadable or not
    netCDF (a corrupt or truncated file).
    """
    import netCDF4

    path = Path(path)
    if path.is_dir():
        raise RunFileError(f"{path}: is a directory, not a file")
    if not path.is_file():
        raise RunFileError(f"{path}: no such file")
    try:
        with netCDF4.Dataset(path, "r") as nc:
            dims, names = set(nc.dimensions), set(nc.variables)
            attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
            arrays = {}
            for name in data:
                if name in names:
                    nc[name].set_auto_mask(False)
                    arrays[name] = np.asarray(nc[name][...])
    except (OSError, RuntimeError, ValueError, IndexError) as exc:
        raise RunFileError(f"{path}: not a readable netCDF file ({exc})") from None
    status = attrs.get("status")
    if {"pattern", "status"} <= names:
        kind = "points" if "point" in dims else "cube"
    elif "pattern" in names:
        kind = "label"
    elif "gamma" in names and "line" in dims:
        kind = "theory"
    elif status in RECORD_STATUSES and "psi_re" not in names:
        kind = "failure"
    elif {"psi_re", "psi_im"} <= names:
        kind = "run" if "spec_json" in attrs or "numerics_version" in attrs else "psi"
    else:
        kind = "netcdf"
    return kind, attrs, arrays


def file_kind(path: str | os.PathLike) -> str:
    """The kind of a netCDF file (a key of :data:`FILE_KINDS`) from its header alone
    (:func:`read_header`)."""
    return read_header(path)[0]


def expect_kind(path: str | os.PathLike, field: str, *kinds: str) -> str:
    """:func:`file_kind` of ``path``, which must be one of ``kinds``; else a
    :class:`ParameterError` naming the field, the path, what it is and what was expected."""
    from pglsolver.errors import ParameterError

    try:
        kind = file_kind(path)
    except RunFileError as exc:
        raise ParameterError(field, str(path), str(exc).removeprefix(f"{path}: ")) from None
    if kind not in kinds:
        want = " or ".join(FILE_KINDS[k] for k in kinds)
        raise ParameterError(field, str(path), f"is {FILE_KINDS[kind]}, expected {want}")
    return kind


def read_psi(path: str | os.PathLike) -> tuple[xr.Dataset, np.ndarray, tuple[float, float]]:
    """Read a run file or a plain psi file: the Dataset, complex ψ (Ny, Nx) and (Lx, Ly).

    The box size comes from the attributes ``Lx, Ly`` when present, else from the (uniform,
    periodic) coordinates: L = N · Δx. Raises :class:`RunFileError` with the reason otherwise.
    """
    ds = _open(path)
    for name in ("psi_re", "psi_im"):
        if name not in ds:
            raise RunFileError(f"{path}: missing variable {name!r} (found {sorted(ds.data_vars)})")
        if ds[name].dims != ("y", "x"):
            raise RunFileError(f"{path}: {name} has dims {ds[name].dims}, expected ('y', 'x')")
    psi = ds["psi_re"].values + 1j * ds["psi_im"].values
    if not np.all(np.isfinite(psi)):
        raise RunFileError(f"{path}: psi contains NaN or infinite values")
    Ny, Nx = psi.shape
    if "Lx" in ds.attrs and "Ly" in ds.attrs:
        box = (float(ds.attrs["Lx"]), float(ds.attrs["Ly"]))
    else:
        box = []
        for c, n in (("x", Nx), ("y", Ny)):
            if c not in ds.coords or n < 2:
                raise RunFileError(f"{path}: coordinate {c!r} is needed to know the box size")
            d = np.diff(ds[c].values)
            if not np.allclose(d, d[0], rtol=1e-6) or d[0] <= 0:
                raise RunFileError(f"{path}: coordinate {c!r} is not uniform and increasing")
            box.append(float(d[0] * n))
        box = tuple(box)
    return ds, psi, box


# --- the per-point files of a study besides the run file: status, failure, label, drift -------


def flag_variable_attrs(flags: Mapping[str, int], long_name: str) -> dict[str, Any]:
    """CF flag attributes of an int8 variable with the vocabulary ``flags`` (name -> value)."""
    return {
        "long_name": long_name,
        "flag_values": np.array(list(flags.values()), dtype=np.int8),
        "flag_meanings": " ".join(flags),
    }


def run_status(attrs: Mapping[str, Any]) -> dict[str, Any]:
    """``status``, ``t_reached``, ``wall_time``, ``failure_reason`` of a run file's attributes
    (a run file without ``status`` is ``ok``)."""
    return {
        "status": str(attrs.get("status", Status.OK.value)),
        "t_reached": float(attrs.get("t_reached", np.nan)),
        "wall_time": float(attrs.get("wall_time", np.nan)),
        "failure_reason": str(attrs.get("failure_reason", "")),
    }


def read_status(path: str | os.PathLike) -> dict[str, Any]:
    """:func:`run_status` of a state file (or failure record) without loading its fields."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return run_status(ds.attrs)


def failure_record(
    params: Mapping[str, Any], exc: BaseException, wall_time: float, status: str = Status.FAILED
) -> xr.Dataset:
    """The small file a solve that made no state leaves in its place: no fields, the reason.

    ``status``: ``failed``, or ``not_applicable`` (:class:`~pglsolver.errors.InapplicableStart`:
    the point's initial state does not exist there).
    """
    if status not in RECORD_STATUSES:
        raise ValueError(f"status={status!r}: a failure record is one of {RECORD_STATUSES}")
    status = Status(status).value
    title = (
        "pglsolver failure record (the solve of this point failed)"
        if status == Status.FAILED
        else "pglsolver record of a point not solved: its initial state does not exist there"
    )
    ds = xr.Dataset()
    ds.attrs = clean_attrs(
        {
            "Conventions": CONVENTIONS,
            "title": title,
            **dict(params),
            "status": status,
            "failure_type": type(exc).__name__,
            "failure_reason": str(exc),
            "t_reached": float("nan"),
            "wall_time": wall_time,
            "numerics_version": NUMERICS_VERSION,
            "pglsolver_version": __version__,
            "history": history_line(f"pglsolver.study.jobs.solve_point ({status})"),
        }
    )
    return ds


#: Encoding of a label file: the int8 flag has no _FillValue (not_run is explicit).
LABEL_ENCODING: dict[str, dict[str, Any]] = {"pattern": {"_FillValue": None}}


def not_run_label(
    reason: str, code: int, pattern_attrs: Mapping[str, Any], status: str = Status.FAILED
) -> xr.Dataset:
    """Label file of a point without a successful solve: pattern flag ``code`` (``not_run``,
    attributes ``pattern_attrs`` of :mod:`pglsolver.analysis.patterns`), NaN confidence."""
    ds = xr.Dataset(
        {
            "pattern": xr.DataArray(np.int8(code), attrs=dict(pattern_attrs)),
            "confidence": xr.DataArray(
                np.float64(np.nan), attrs={"long_name": "classifier confidence", "units": "1"}
            ),
        }
    )
    ds.attrs = clean_attrs(
        {
            "Conventions": CONVENTIONS,
            "title": "pglsolver pattern label (not classified: no successful solve)",
            "status": Status(status).value,
            "failure_reason": reason,
            "pglsolver_version": __version__,
            "history": history_line("pglsolver.study.jobs.classify_point"),
        }
    )
    return ds


DRIFT_ATTRS: dict[str, dict[str, str]] = {
    "v": {
        "long_name": "velocity along +x of the interface rising from -sqrt(s-1) to +sqrt(s-1)",
        "units": "1",
    },
    "v_stderr": {
        "long_name": "least-squares standard error of the interface velocity v",
        "units": "1",
    },
}


def drift_record(v: float, v_stderr: float, reason: str) -> xr.Dataset:
    """The drift file of a run: scalars ``v``, ``v_stderr`` (NaN and ``drift_reason`` when
    the run gives no velocity)."""
    ds = xr.Dataset(
        {name: xr.DataArray(np.float64(x), attrs=DRIFT_ATTRS[name])
         for name, x in (("v", v), ("v_stderr", v_stderr))}
    )  # fmt: skip
    ds.attrs = clean_attrs(
        {
            "Conventions": CONVENTIONS,
            "title": "pglsolver interface drift velocity of one run",
            "drift_reason": reason,
            "pglsolver_version": __version__,
            "history": history_line("pglsolver.study.jobs.drift_point"),
        }
    )
    return ds


def read_drift(path: str | os.PathLike) -> tuple[float, float, str]:
    """``(v, v_stderr, drift_reason)`` of a drift file; NaN and the reason when it is absent."""
    path = Path(path)
    if not path.is_file():
        return np.nan, np.nan, "not measured (no drift file)"
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return (
            float(ds["v"].values),
            float(ds["v_stderr"].values),
            str(ds.attrs.get("drift_reason", "")),
        )


# --- fast reads of the few values a merge needs (netCDF4 directly, no xarray Dataset) ---------

#: Attributes xarray's decoding moves out of ``attrs`` of a variable :func:`nc_read` decodes
#: itself (the others go through xarray).
_CF_ENCODING_ATTRS = frozenset({"_FillValue", "coordinates"})
_TIMEDELTA_UNITS = frozenset(
    {"days", "hours", "minutes", "seconds", "milliseconds", "microseconds", "nanoseconds"}
)


def nc_read(
    var: Any, index: Any = Ellipsis, *, attrs: bool = True
) -> tuple[np.ndarray, dict[str, Any] | None]:
    """Values (``var[index]``) and (``attrs``) attributes of a ``netCDF4.Variable`` exactly as
    :func:`xarray.open_dataset` decodes them, without building a Dataset (several times faster
    for the few values of a small file).

    Numbers without scaling or time units take the fast path (a float equal to ``_FillValue``
    becomes NaN, the encoding attributes are dropped); anything else goes through xarray's own
    ``decode_cf_variable``.
    """
    names = var.ncattrs()
    var.set_auto_maskandscale(False)
    raw = np.asarray(var[index])
    units = str(var.getncattr("units")) if "units" in names else ""
    plain = (
        raw.dtype.kind in "fiu"
        and not {"missing_value", "scale_factor", "add_offset", "_Unsigned"} & set(names)
        and (raw.dtype.kind == "f" or "_FillValue" not in names)
        and " since " not in units
        and units not in _TIMEDELTA_UNITS
    )
    if not plain:
        raw_attrs = {k: var.getncattr(k) for k in names}
        dims = [f"dim_{i}" for i in range(raw.ndim)]  # decoding is elementwise
        v = xr.conventions.decode_cf_variable(var.name, xr.Variable(dims, raw, raw_attrs))
        return np.asarray(v.values), (dict(v.attrs) if attrs else None)
    if "_FillValue" in names:
        fill = var.getncattr("_FillValue")
        if not np.isnan(fill):
            raw = np.where(raw == fill, np.nan, raw)
    if not attrs:
        return raw, None
    return raw, {k: var.getncattr(k) for k in names if k not in _CF_ENCODING_ATTRS}
