"""The record of what a state file was computed with, and of what a config asks of it.

A record is every field of :class:`~pglsolver.numerics.params.RunSpec` by its flat name, values
normalised so that YAML, JSON and netCDF attributes compare alike, less :data:`NOT_SETTINGS`.
:func:`point_record` is what a point's state file must hold under a config, :func:`file_record`
what a file holds, :func:`differences` where they differ. Used by
:mod:`pglsolver.study.provenance` (which re-exports these names) and
:mod:`pglsolver.study.resume`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Mapping
from typing import Any

from pglsolver import NUMERICS_VERSION
from pglsolver.errors import PglError

#: RunSpec fields that change a result at most by round-off: FFTW threads and planning, and
#: the kernels' implementation (numba and numpy agree to round-off, tests/numerics/test_kernels.py).
NOT_SETTINGS = frozenset({"threads", "planner", "kernels"})
#: Attributes of a failure record that are not run parameters.
_RECORD_ATTRS = frozenset({"Conventions", "title", "status", "failure_type", "failure_reason",
                           "t_reached", "wall_time", "numerics_version", "pglsolver_version",
                           "history", "source"})  # fmt: skip


def _norm(v: Any) -> Any:
    """A value as comparable between YAML, JSON and netCDF attributes (numbers as floats,
    None and the attribute ``"none"`` alike)."""
    if hasattr(v, "item"):
        v = v.item()
    if v is None or v == "none":
        return None
    if isinstance(v, (bool, int, float)):
        return float(v)
    return str(v)


def spec_record(spec: Any) -> dict[str, Any]:
    """Every field of a :class:`~pglsolver.numerics.params.RunSpec` by its flat name (None
    kept: a setting that is off is compared too), less :data:`NOT_SETTINGS`."""
    from pglsolver.numerics.params import _INIT_KEYS

    out: dict[str, Any] = {"model": spec.model}
    for part in (spec.params, spec.domain, spec.numerics):
        out.update({f.name: getattr(part, f.name) for f in dataclasses.fields(part)})
    out.update({flat: getattr(spec.init, name) for flat, name in _INIT_KEYS.items()})
    return {k: _norm(v) for k, v in out.items() if k not in NOT_SETTINGS}


def params_record(params: Mapping[str, Any]) -> dict[str, Any]:
    """The record of a solve's parameter mapping: :func:`spec_record` of its RunSpec (defaults
    filled in); parameters no RunSpec accepts (a failure record of bad ones) as given."""
    from pglsolver.numerics.params import RunSpec

    try:
        return spec_record(RunSpec.from_dict(params))
    except PglError:
        return {k: _norm(v) for k, v in params.items() if k not in NOT_SETTINGS and _norm(v)
                is not None}  # fmt: skip


def point_record(config: Mapping[str, Any], point: Mapping[str, Any]) -> dict[str, Any]:
    """What the state file of ``point`` must hold under ``config``
    (:func:`~pglsolver.study.config.solve_params`: a chained point's ``init`` is its
    predecessor's file)."""
    from pglsolver.study.config import solve_params

    return params_record(solve_params(config, point))


def record_key(record: Mapping[str, Any]) -> str:
    """A short hash of a record and this ``numerics_version`` (the name of a kept solve)."""
    text = json.dumps(dict(record), sort_keys=True, default=str) + f"|{NUMERICS_VERSION}"
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def file_params(kind: str, attrs: Mapping[str, Any]) -> dict[str, Any] | None:
    """The run parameters a state file of ``kind`` records, as stored (None: none)."""
    if kind == "run":
        try:
            return dict(json.loads(str(attrs["spec_json"])))
        except (KeyError, ValueError, TypeError):
            return None
    if kind == "failure":
        return {k: v for k, v in attrs.items() if k not in _RECORD_ATTRS}
    return None


def file_record(kind: str, attrs: Mapping[str, Any]) -> dict[str, Any] | None:
    """The record a state file of ``kind`` (``run`` or ``failure``) holds (None: none);
    fields it does not record take their RunSpec default."""
    params = file_params(kind, attrs)
    return None if params is None else params_record(params)


def differences(have: Mapping[str, Any], want: Mapping[str, Any]) -> list[tuple]:
    """(key, value in the file, value expected) of every differing key of two records."""
    out = []
    for k in sorted(set(have) | set(want), key=lambda k: (k not in want, k)):
        a, b = have.get(k), want.get(k)
        if isinstance(a, float) and isinstance(b, float) and math.isclose(a, b, rel_tol=1e-12):
            continue
        if a != b:
            out.append((k, a, b))
    return out
