"""Checks shared by the frozen parameter objects: each returns the cleaned value or raises.

Every failure is a :class:`~pglsolver.errors.ParameterError` naming the field and the value.
"""

from __future__ import annotations

from typing import Any

from pglsolver.errors import ParameterError, finite_number


def finite(name: str, value: Any) -> float:
    """``value`` as a finite float (booleans refused): :func:`pglsolver.errors.finite_number`."""
    return finite_number(name, value)


def positive(name: str, value: Any) -> float:
    """``value`` as a finite float > 0."""
    x = finite(name, value)
    if x <= 0:
        raise ParameterError(name, value, "must be > 0")
    return x


def nonneg(name: str, value: Any) -> float:
    """``value`` as a finite float >= 0."""
    x = finite(name, value)
    if x < 0:
        raise ParameterError(name, value, "must be >= 0")
    return x


def choice(name: str, value: Any, choices: tuple[str, ...]) -> str:
    """``value`` if it is one of ``choices``."""
    if value not in choices:
        raise ParameterError(name, value, f"must be one of {', '.join(choices)}")
    return value


def integer(name: str, value: Any, minimum: int | None = None) -> int:
    """``value`` as an int (an integral float is accepted), at least ``minimum``."""
    if isinstance(value, bool) or not float(finite(name, value)).is_integer():
        raise ParameterError(name, value, "must be an integer")
    n = int(value)
    if minimum is not None and n < minimum:
        raise ParameterError(name, value, f"must be >= {minimum}")
    return n


def set_field(obj: object, name: str, value: object) -> None:
    """Set a field of a frozen dataclass from its ``__post_init__``."""
    object.__setattr__(obj, name, value)
