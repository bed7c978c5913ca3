"""The pattern classes: CF flag values and meanings shared by label files, cubes and queries."""

from __future__ import annotations

from typing import Any

import numpy as np

from pglsolver.status import Status

#: The class of a point without a (successful) solve: the status's name (and flag).
NOT_RUN = Status.NOT_RUN.value

#: Class name -> int8 flag value. :data:`NOT_RUN` marks points without a (successful) solve.
PATTERN_FLAGS: dict[str, int] = {
    NOT_RUN: Status.NOT_RUN.flag,
    "none": 0,
    "flat": 1,
    "stripes": 2,
    "hexagons": 3,
    "squares": 4,
    "interface": 5,
    "decorated_interface": 6,
    "labyrinth": 7,
    "super_oscillons": 8,
    "mixed": 9,
}
PATTERNS: tuple[str, ...] = tuple(PATTERN_FLAGS)


def flag_attrs() -> dict[str, object]:
    """CF attributes of an int8 pattern flag variable (no _FillValue: not_run is explicit)."""
    return {
        "long_name": "pattern class of the final state",
        "flag_values": np.array(list(PATTERN_FLAGS.values()), dtype=np.int8),
        "flag_meanings": " ".join(PATTERN_FLAGS),
    }


def pattern_code(name: str) -> int:
    """Flag value of a class name; ValueError naming the valid classes otherwise."""
    try:
        return PATTERN_FLAGS[name]
    except KeyError:
        raise ValueError(f"pattern={name!r}: unknown class; one of {', '.join(PATTERNS)}") from None


def pattern_name(code: int) -> str:
    """Class name of a flag value."""
    for k, v in PATTERN_FLAGS.items():
        if v == int(code):
            return k
    raise ValueError(f"pattern code {code!r} is not one of {sorted(PATTERN_FLAGS.values())}")


def decode_flags(flags: Any) -> Any:
    """The class (or status) names of a CF flag variable, for xarray users.

    ``flags`` is an int8 flag DataArray of a cube or label file (``pattern``, ``status``,
    ``label_pattern``): the names come from its own ``flag_values`` / ``flag_meanings``
    attributes (:data:`PATTERN_FLAGS` when it has none), element by element, as a DataArray of
    the same dims and coordinates (lazy for a dask-backed cube)::

        cube = pglsolver.open_cube("results/default/cube.nc")
        decode_flags(cube.pattern).sel(b=4.0).squeeze()   # "stripes", "labyrinth", ...
        (decode_flags(cube.pattern) == "labyrinth").sum()

    A code that is not among the flag values gives ``"?"``. A plain array or scalar of codes
    is decoded with :data:`PATTERN_FLAGS`.
    """
    import xarray as xr

    attrs = getattr(flags, "attrs", {}) or {}
    if "flag_values" in attrs and "flag_meanings" in attrs:
        values = [int(v) for v in np.atleast_1d(attrs["flag_values"])]
        names = str(attrs["flag_meanings"]).split()
    else:
        values, names = list(PATTERN_FLAGS.values()), list(PATTERN_FLAGS)
    table = dict(zip(values, names, strict=True))

    def lookup(codes: np.ndarray) -> np.ndarray:
        out = np.full(np.shape(codes), "?", dtype=object)
        for v, n in table.items():
            out[np.asarray(codes) == v] = n
        return out

    if isinstance(flags, xr.DataArray):
        out = xr.apply_ufunc(lookup, flags, dask="parallelized", output_dtypes=[object])
        out.attrs = {"long_name": f"{attrs.get('long_name', flags.name)} (names)"}
        return out.rename(flags.name)
    res = lookup(np.asarray(flags))
    return res.item() if res.ndim == 0 else res
