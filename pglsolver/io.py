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

This module is the entry point of the file conventions; its parts are modules of their own,
whose names it re-exports: :mod:`pglsolver.cf` (CF basics: ``Conventions``, attributes,
``history``, flag variables, exact fast reads), :mod:`pglsolver.atomic` (atomic writes and
stale temporaries), :mod:`pglsolver.records` (the per-point status, failure, label and drift
files) and :mod:`pglsolver.status` (the solve statuses). Here: the names of a point's files,
the run-file format (:func:`run_dataset`, :func:`read_psi`), YAML input and file-kind sniffing.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pglsolver._lazy import lazy_import

# Re-exported, so that pglsolver.io stays the one entry point of the file conventions: the CF
# basics (pglsolver.cf), atomic writes (pglsolver.atomic), the per-point records
# (pglsolver.records) and the solve statuses (the light pglsolver.status: Status, its CF flag,
# whether it solved, whether its state file is a failure record, and their tables).
from pglsolver.atomic import FOREIGN_TMP_AGE as FOREIGN_TMP_AGE
from pglsolver.atomic import _host as _host
from pglsolver.atomic import atomic_path as atomic_path
from pglsolver.atomic import remove_stale_temporaries as remove_stale_temporaries
from pglsolver.atomic import savefig_atomic as savefig_atomic
from pglsolver.atomic import write_atomic as write_atomic
from pglsolver.atomic import write_text_atomic as write_text_atomic
from pglsolver.cf import CONVENTIONS as CONVENTIONS
from pglsolver.cf import clean_attrs as clean_attrs
from pglsolver.cf import flag_variable_attrs as flag_variable_attrs
from pglsolver.cf import history_line as history_line
from pglsolver.cf import nc_read as nc_read
from pglsolver.errors import RunFileError
from pglsolver.records import DRIFT_ATTRS as DRIFT_ATTRS
from pglsolver.records import LABEL_ENCODING as LABEL_ENCODING
from pglsolver.records import drift_record as drift_record
from pglsolver.records import failure_record as failure_record
from pglsolver.records import not_run_label as not_run_label
from pglsolver.records import read_drift as read_drift
from pglsolver.records import read_status as read_status
from pglsolver.records import run_status as run_status
from pglsolver.status import RECORD_STATUSES as RECORD_STATUSES
from pglsolver.status import SOLVED_STATUSES as SOLVED_STATUSES
from pglsolver.status import STATUS_FLAGS as STATUS_FLAGS
from pglsolver.status import Status as Status

xr = lazy_import("xarray")  # imported on first use: runs step before it loads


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


def _load_yaml(path: Path, field: str) -> Any:
    """The YAML document of ``path``, read within :data:`~pglsolver.study.limits.
    MAX_YAML_BYTES` (a regular file only: ``/dev/zero`` never ends) and built only when its
    aliases expand to at most :data:`~pglsolver.study.limits.MAX_YAML_NODES` nodes (a few
    hundred bytes of nested aliases can name 10^9)."""
    import stat

    from pglsolver.errors import SizeLimitError
    from pglsolver.study.limits import MAX_YAML_BYTES

    if not stat.S_ISREG(os.stat(path).st_mode):  # before open: a FIFO would block it
        from pglsolver.errors import ParameterError

        raise ParameterError(field, str(path), "is not a regular file")
    with open(path, "rb") as fh:
        raw = fh.read(MAX_YAML_BYTES + 1)
    if len(raw) > MAX_YAML_BYTES:
        raise SizeLimitError(field, str(path), f"is larger than the limit {MAX_YAML_BYTES} "
                             "bytes of a YAML file")  # fmt: skip
    return yaml_document(raw.decode("utf-8", errors="replace"), field, str(path))


def yaml_document(text: str, field: str, value: object = None) -> Any:
    """The YAML document ``text`` (a key given twice refused), built only when its aliases
    expand to at most :data:`~pglsolver.study.limits.MAX_YAML_NODES` nodes; else
    :class:`~pglsolver.errors.SizeLimitError` naming ``field`` and ``value`` (default: the
    text's length). Invalid YAML raises ``yaml.YAMLError``."""
    from pglsolver.errors import SizeLimitError
    from pglsolver.study.limits import MAX_YAML_NODES

    value = f"{len(text)} characters" if value is None else value
    loader = _yaml_loader()(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        n = _expanded_nodes(node, {})
        if n > MAX_YAML_NODES:
            raise SizeLimitError(field, value, f"expands to {n:.3g} YAML nodes through its "
                                 f"aliases, more than the limit {MAX_YAML_NODES}")  # fmt: skip
        return loader.construct_document(node)
    finally:
        loader.dispose()


def study_config_of(attrs: Mapping[str, Any]) -> dict[str, Any] | None:
    """The study config a cube records (its ``study_config`` attribute) as a mapping; None
    when it records none, or one that is not a YAML mapping (a cube of another tool, a crafted
    or damaged one): what needs it goes without."""
    import yaml

    from pglsolver.errors import PglError

    text = attrs.get("study_config")
    if not isinstance(text, str) or not text.strip():
        return None
    try:
        cfg = yaml_document(text, "study_config")
    except (yaml.YAMLError, PglError):
        return None
    return cfg if isinstance(cfg, dict) else None


def _expanded_nodes(node: Any, memo: dict[int, float]) -> float:
    """Nodes of a composed YAML node with every alias expanded (each node counted once per
    reference to it; memoised, so this costs one pass over the document)."""
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = 1.0  # a recursive alias counts once
    n = 1.0
    for child in node.value if isinstance(node.value, list) else ():
        if isinstance(child, tuple):  # a mapping's (key, value)
            n += _expanded_nodes(child[0], memo) + _expanded_nodes(child[1], memo)
        else:
            n += _expanded_nodes(child, memo)
    memo[key] = n
    return n


def read_yaml_mapping(path: str | os.PathLike, field: str) -> dict:
    """The mapping in a YAML file; else :class:`ParameterError` naming ``field`` and the file
    (invalid YAML and a key given twice in one line)."""
    import yaml

    from pglsolver.errors import ParameterError

    path = Path(path)
    try:
        data = _load_yaml(path, field)
    except OSError as exc:
        raise ParameterError(field, str(path), f"cannot be read ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise ParameterError(field, str(path), f"is not valid YAML: {_yaml_error(exc)}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ParameterError(field, str(path), "must hold a mapping of key: value")
    return data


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
    series: Sequence[tuple[str, Mapping[str, Any], Mapping[str, Mapping]]] = (),
) -> xr.Dataset:
    """Assemble a run file's Dataset.

    ``fields`` maps names (``psi_re``, ``psi_im``, ``rho``) to (Ny, Nx) arrays; ``diagnostics``
    maps names to 1-D arrays with ``time`` among them; ``snapshots`` maps field names to
    (n, Ny, Nx) arrays with ``t_snap`` among them; each of ``series`` is ``(dim, data,
    attrs)``: a tracker's variables on its own dimension ``dim`` (``data[dim]`` its times) and
    their CF attributes.
    """
    Ny, Nx = next(iter(fields.values())).shape
    # every variable in the file's order (the coordinates before the variables on them), the
    # Dataset made in one go: one merge, not one per variable (~20 ms a run)
    data: dict[str, Any] = dict(grid_coords(box[0], box[1], Nx, Ny))
    for name, arr in fields.items():
        data[name] = (("y", "x"), np.asarray(arr, dtype=float), FIELD_ATTRS.get(name, {}))
    if diagnostics:
        data["time"] = ("time", np.asarray(diagnostics["time"]), COORD_ATTRS["time"])
        for name, arr in diagnostics.items():
            if name != "time":
                data[name] = ("time", np.asarray(arr), DIAG_ATTRS.get(name, {}))
    if snapshots and len(snapshots.get("t_snap", ())):
        data["t_snap"] = ("t_snap", np.asarray(snapshots["t_snap"]), COORD_ATTRS["t_snap"])
        for name, arr in snapshots.items():
            if name != "t_snap":
                data[f"{name}_snap"] = (
                    ("t_snap", "y", "x"),
                    np.asarray(arr),
                    {**FIELD_ATTRS.get(name, {}), "long_name": f"snapshots of {name}"},
                )
    for dim, values, var_attrs in series:
        data[dim] = (dim, np.asarray(values[dim]), var_attrs.get(dim, {}))
        for name, v in values.items():
            if name != dim:
                data[name] = (dim, np.asarray(v), var_attrs.get(name, {}))
    ds = xr.Dataset(data, attrs=clean_attrs({"Conventions": CONVENTIONS, **attrs}))
    return ds.set_coords([k for k in ("x", "y", "time", "t_snap") if k in ds])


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
    return (ds, *field_of(ds, path))


def field_of(
    ds: xr.Dataset, path: str | os.PathLike = "dataset"
) -> tuple[np.ndarray, tuple[float, float]]:
    """Complex ψ (Ny, Nx) and the box (Lx, Ly) of a run (or plain psi) Dataset already in
    memory, checked as :func:`read_psi` checks a file's (``path`` names it in the
    :class:`RunFileError`)."""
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
    return psi, box


