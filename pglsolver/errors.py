"""Exceptions with messages that name the offending field and value."""


class PglError(Exception):
    """Base class of every error pglsolver raises on purpose."""


class ParameterError(PglError, ValueError):
    """A parameter, config key or CLI flag has an invalid value."""

    def __init__(self, field: str, value: object, reason: str) -> None:
        self.field = field
        self.value = value
        self.reason = reason
        super().__init__(f"{field}={value!r}: {reason}")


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
