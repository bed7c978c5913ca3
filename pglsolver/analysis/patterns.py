"""The pattern classes: one declaration each, read by label files, cubes, queries, figures and
the analyses.

:data:`PATTERN_CLASSES` is the one home of the class names, as :class:`~pglsolver.status.Status`
is of the statuses. A :class:`PatternClass` declares its name, its int8 CF flag value (label
files and cubes store the value, with ``flag_values``/``flag_meanings`` from :func:`flag_attrs`),
its colour in every figure, its legend text, its family (:data:`CLASS_FAMILIES`: the atlas's
boundary families group classes by it), the features the label-stability stop compares for it,
and a one-line description. :data:`PATTERN_FLAGS` and :data:`PATTERN_COLORS` are views of the
registry (flag order), never copies: a class added by :func:`register` is in every table.

A new class is a :func:`register` call below, its rule in :func:`pglsolver.analysis.rules.decide`
(the classifier's decision tree is code) and its synthetic example
(:func:`pglsolver.analysis.synthetic.synthetic_pattern`), which the classifier's tests ask of
every class (docs/extending.md).
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from pglsolver.status import Status

#: The class of a point without a (successful) solve: the status's name (and flag).
NOT_RUN = Status.NOT_RUN.value

#: Family -> what its classes are. The atlas's boundary families
#: (:data:`pglsolver.figures.atlas.FAMILIES`) are edges between families.
CLASS_FAMILIES: dict[str, str] = {
    "zero": "no pattern: psi has decayed to 0",
    "flat_states": "the flat states psi+- unpatterned: one phase, or domains with smooth walls",
    "ordered": "a periodic pattern with orientational order (rolls, cells)",
    "disordered": "a pattern without orientational order (labyrinthine domains, rolls and cells)",
    "decorated": "domains of the flat states whose walls carry a pattern",
    "localised": "localised states on a flat or quiet background",
}

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")
_COLOR = re.compile(r"^#[0-9a-fA-F]{6}$")


@dataclass(frozen=True)
class PatternClass:
    """One pattern class (or :data:`NOT_RUN`, the class of a point without a solve).

    ``name``: its word in ``flag_meanings`` (lower case, digits, ``_``). ``flag``: its int8 flag
    value in label files and cubes, fixed once files hold it. ``color``: ``#rrggbb`` in every
    figure. ``family``: a key of :data:`CLASS_FAMILIES` (None only for :data:`NOT_RUN`).
    ``description``: one line. ``settle``: the features
    (:data:`pglsolver.analysis.convergence.SETTLE_FEATURES`) the label-stability stop compares
    for it, None: all of them (none and flat compare fewer: their other features are those of
    decaying noise). ``legend``: its text in legends and galleries (default: the name with
    spaces for ``_``).
    """

    name: str
    flag: int
    color: str
    family: str | None
    description: str
    settle: tuple[str, ...] | None = None
    legend: str = ""

    def __post_init__(self) -> None:
        if not self.legend:
            object.__setattr__(self, "legend", self.name.replace("_", " "))


#: Class name -> declaration, in flag order (:func:`register` keeps it so; never assign).
PATTERN_CLASSES: dict[str, PatternClass] = {}


def register(pc: PatternClass) -> PatternClass:
    """Add a class to :data:`PATTERN_CLASSES` (kept in flag order); returns it.

    ValueError naming the field and value for a name that is not a ``flag_meanings`` word or
    is taken, a flag outside int8 or taken, a colour not ``#rrggbb``, an unknown family.
    """
    if not isinstance(pc.name, str) or not _NAME.match(pc.name):
        raise ValueError(f"name={pc.name!r}: a pattern class name is [a-z][a-z0-9_]*")
    if pc.name in PATTERN_CLASSES:
        raise ValueError(f"name={pc.name!r}: a pattern class of that name is registered")
    if isinstance(pc.flag, bool) or not isinstance(pc.flag, int) or not -128 <= pc.flag <= 127:
        raise ValueError(f"{pc.name}: flag={pc.flag!r} is not an int8 value")
    taken = {c.flag: c.name for c in PATTERN_CLASSES.values()}
    if pc.flag in taken:
        raise ValueError(f"{pc.name}: flag={pc.flag} is the flag of {taken[pc.flag]}")
    if not isinstance(pc.color, str) or not _COLOR.match(pc.color):
        raise ValueError(f"{pc.name}: color={pc.color!r} is not #rrggbb")
    if (pc.family is None) != (pc.name == NOT_RUN) or (
        pc.family is not None and pc.family not in CLASS_FAMILIES
    ):
        raise ValueError(
            f"{pc.name}: family={pc.family!r}: one of {', '.join(CLASS_FAMILIES)}"
            f" (None only for {NOT_RUN})"
        )
    ordered = sorted([*PATTERN_CLASSES.values(), pc], key=lambda c: c.flag)
    PATTERN_CLASSES.clear()
    PATTERN_CLASSES.update((c.name, c) for c in ordered)
    return pc


# The classes. Flags, order and colours are those of every file written so far: keep them.
# Colours: the qualitative Okabe-Ito palette (colour-blind safe) for the main classes, extended
# with tab10's red, brown and purple; "none" white and not_run light grey stand apart.
_NOISE = ("mean_abs2",)
_FLAT = ("mean_abs2", "a_sat", "plateau_fraction", "frac_minor")
for _pc in (
    PatternClass(NOT_RUN, Status.NOT_RUN.flag, "#d9d9d9", None,
                 "no (successful) solve: the point's status says why"),
    PatternClass("none", 0, "#ffffff", "zero", "psi decayed: mean |psi|^2 below none_abs2",
                 settle=_NOISE),
    PatternClass("flat", 1, "#56b4e9", "flat_states", "one flat state psi+ or psi-, unmodulated",
                 settle=_FLAT),
    PatternClass("stripes", 2, "#e69f00", "ordered", "rolls: locally parallel waves"),
    PatternClass("hexagons", 3, "#009e73", "ordered", "hexagonal cells (psi6 >= psi4)"),
    PatternClass("squares", 4, "#cc79a7", "ordered", "square cells (psi4 > psi6)"),
    PatternClass("interface", 5, "#0072b2", "flat_states",
                 "wide domains of psi+ and psi- with smooth walls"),
    PatternClass("decorated_interface", 6, "#f0e442", "decorated",
                 "wide domains of psi+ and psi-, their walls undulating"),
    PatternClass("labyrinth", 7, "#8c564b", "disordered",
                 "narrow domains of psi+ and psi-: few still plateaus"),
    PatternClass("super_oscillons", 8, "#d62728", "localised",
                 "localised spots on one phase, beside an interface or on psi = 0"),
    PatternClass("mixed", 9, "#6a3d9a", "disordered", "rolls and cells side by side"),
):  # fmt: skip
    register(_pc)
del _pc


class _Column(Mapping[str, Any]):
    """Read-only view class name -> one field of every registered class, in flag order."""

    def __init__(self, field: str) -> None:
        self._field = field

    def __getitem__(self, name: str) -> Any:
        return getattr(PATTERN_CLASSES[name], self._field)

    def __iter__(self) -> Iterator[str]:
        return iter(list(PATTERN_CLASSES))

    def __len__(self) -> int:
        return len(PATTERN_CLASSES)

    def __repr__(self) -> str:
        return repr(dict(self))


#: Class name -> int8 flag value, in flag order. :data:`NOT_RUN` marks points without a
#: (successful) solve.
PATTERN_FLAGS: Mapping[str, int] = _Column("flag")
#: Class name -> its colour in every figure.
PATTERN_COLORS: Mapping[str, str] = _Column("color")


def pattern_classes() -> tuple[PatternClass, ...]:
    """Every registered class (not_run first), in flag order."""
    return tuple(PATTERN_CLASSES.values())


def class_names(*families: str) -> tuple[str, ...]:
    """The names of the classes of ``families`` (all but :data:`NOT_RUN` when none are given),
    in flag order; ValueError for an unknown family."""
    for f in families:
        if f not in CLASS_FAMILIES:
            raise ValueError(f"family={f!r}: one of {', '.join(CLASS_FAMILIES)}")
    return tuple(c.name for c in PATTERN_CLASSES.values()
                 if c.family is not None and (not families or c.family in families))  # fmt: skip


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
        return PATTERN_CLASSES[name].flag
    except KeyError:
        raise ValueError(
            f"pattern={name!r}: unknown class; one of {', '.join(PATTERN_CLASSES)}"
        ) from None


def pattern_name(code: int) -> str:
    """Class name of a flag value."""
    for c in PATTERN_CLASSES.values():
        if c.flag == int(code):
            return c.name
    raise ValueError(f"pattern code {code!r} is not one of {sorted(PATTERN_FLAGS.values())}")


def flag_table(attrs: Mapping[str, Any], where: str) -> dict[int, str]:
    """Flag value -> class name of a stored flag variable, from its own ``flag_values`` and
    ``flag_meanings`` attributes; ValueError naming ``where`` if it has none or they differ
    in length."""
    if "flag_values" not in attrs or "flag_meanings" not in attrs:
        raise ValueError(f"{where}: no flag_values/flag_meanings: its codes cannot be read")
    values = [int(v) for v in np.atleast_1d(attrs["flag_values"])]
    names = str(attrs["flag_meanings"]).split()
    if len(values) != len(names):
        raise ValueError(f"{where}: {len(values)} flag_values for {len(names)} flag_meanings")
    return dict(zip(values, names, strict=True))


def flag_names(attrs: Mapping[str, Any], where: str = "pattern") -> dict[int, str]:
    """Flag value -> name of a stored flag variable: its own table (:func:`flag_table`) where
    its attributes have one, else the registry's (:data:`PATTERN_FLAGS`)."""
    if "flag_values" in attrs or "flag_meanings" in attrs:
        return flag_table(attrs, where)
    return {c.flag: c.name for c in PATTERN_CLASSES.values()}


def registry_code(code: int, attrs: Mapping[str, Any], where: str) -> int:
    """The registry's flag value of ``code`` read from a flag variable with attributes
    ``attrs``: ``code`` itself where the file's table agrees with :data:`PATTERN_FLAGS`, the
    value of the same class name where the file was written with another table. ValueError
    naming ``where``, the code and the name when the file lacks the table, the code is not in
    it or its class is not registered."""
    name = flag_table(attrs, where).get(int(code))
    if name is None:
        raise ValueError(f"{where}: pattern code {int(code)} is not among its flag_values")
    if name not in PATTERN_CLASSES:
        raise ValueError(
            f"{where}: pattern code {int(code)} means {name!r}, not a registered class"
            f" ({', '.join(PATTERN_CLASSES)})"
        )
    return PATTERN_CLASSES[name].flag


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
    table = flag_names(attrs, str(getattr(flags, "name", "flags")))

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
