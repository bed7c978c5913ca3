"""CF conventions shared by every file pglsolver writes: the ``Conventions`` attribute,
netCDF-storable attributes, ``history`` entries, flag variables, and exact fast reads.

Part of :mod:`pglsolver.io` (which re-exports every name here).
"""

from __future__ import annotations

from collections.abc import Mapping
from datetime import UTC, datetime
from typing import Any

import numpy as np

from pglsolver._lazy import lazy_import

xr = lazy_import("xarray")  # imported on first use: runs step before it loads

#: The CF version of every file pglsolver writes, spelt here only: the version the cube and
#: points files are checked against and pass (``compliance-checker --test=cf:1.8``,
#: tests/workflow). Run, label and theory files do not pass any version's checker yet: a
#: ``_FillValue`` on coordinates, a dimensionless ``time`` axis, units ``length``.
CONVENTIONS = "CF-1.8"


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


def flag_variable_attrs(flags: Mapping[str, int], long_name: str) -> dict[str, Any]:
    """CF flag attributes of an int8 variable with the vocabulary ``flags`` (name -> value)."""
    return {
        "long_name": long_name,
        "flag_values": np.array(list(flags.values()), dtype=np.int8),
        "flag_meanings": " ".join(flags),
    }


# Fast reads of the few values a merge needs (netCDF4 directly, no xarray Dataset).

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
