"""Exceptions with messages that name the offending field and value, and :func:`finite_number`,
the one check "a finite number, or an error naming the field" every module makes."""

from __future__ import annotations

import math
from collections.abc import Sequence


class PglError(Exception):
    """Base class of every error pglsolver raises on purpose."""

    @classmethod
    def naming(cls, field: str, value: object, reason: str) -> PglError:
        """This error about ``field`` = ``value``: the message ``field=value: reason``."""
        return cls(f"{field}={value!r}: {reason}")


class ParameterError(PglError, ValueError):
    """A parameter, config key or CLI flag has an invalid value."""

    def __init__(self, field: str, value: object, reason: str) -> None:
        self.field = field
        self.value = value
        self.reason = reason
        super().__init__(f"{field}={value!r}: {reason}")

    @classmethod
    def naming(cls, field: str, value: object, reason: str) -> ParameterError:
        return cls(field, value, reason)

    def __reduce__(self) -> tuple:
        # rebuilt from its fields, so that it crosses a process boundary (pglsolver.parallel)
        return type(self), (self.field, self.value, self.reason)


class MissingKeys(ParameterError):
    """Required keys (flags) that were not given, every one named in one message:
    ``--omega, --dt: required, ...``; ``field`` is the first of them, ``keys`` all."""

    def __init__(self, keys: Sequence[str], reason: str) -> None:
        self.keys = tuple(keys)
        super().__init__(self.keys[0], None, reason)
        self.args = (f"{', '.join(self.keys)}: {reason}",)

    def __reduce__(self) -> tuple:
        return type(self), (self.keys, self.reason)


class InapplicableStart(ParameterError):
    """An initial state that does not exist at this point: ``flat``, ``interface`` and ``spot``
    are built from the flat states ψ = ±√(s−1)e^{iθ} (eq1), which need s = √(γ² − ω²) > 1. Not
    a failure: a study records the point as ``not_applicable`` (:data:`pglsolver.io.STATUS_FLAGS`).
    """


class RunFileError(PglError, ValueError):
    """A file is not a readable pglsolver run file (or plain psi file)."""


class BlowUpError(PglError, RuntimeError):
    """The solution became non-finite or left its amplitude bound."""


class QueryError(PglError, ValueError):
    """A query that names no point of the cube (unknown axis, value out of range, ...)."""


class OutputPathError(ParameterError):
    """An output path that cannot be written (a directory, a missing or read-only folder)."""


class SizeLimitError(ParameterError):
    """A size (mesh points, grid points, samples) above its limit; ``--allow-large`` (config
    ``allow_large: true``) lifts the limit."""


class VersionError(PglError, ValueError):
    """A file made by another ``numerics_version`` than the one it is combined with."""


def finite_number(name: str, value: object, error: type[PglError] = ParameterError) -> float:
    """``value`` as a finite float, else ``error`` naming ``name`` and the value
    (``omega=nan: must be a finite number``; booleans and non-numbers refused too). The one
    home of this check: parameters, config keys and flags (:class:`ParameterError`), queries
    (``QueryError``) and theory inputs (``TheoryError``) call it."""
    if isinstance(value, bool):
        raise error.naming(name, value, "must be a real number, not a boolean")
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise error.naming(name, value, "must be a real number") from None
    if not math.isfinite(x):
        raise error.naming(name, value, "must be a finite number")
    return x
