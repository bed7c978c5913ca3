"""A model's parameters, each declared once (:class:`Param`) on its model.

A model class lists its parameters in :attr:`~pglsolver.numerics.models.base.Model.parameters`.
Everything else is built from these declarations: the checks of its coefficients
(:func:`check_fields`), a study config's ``model:`` keys and grid axes with their bounds,
defaults and descriptions (:func:`pglsolver.study.schema.schema`), the ``pgl run`` flags
(:func:`pglsolver.study.commands.run_flags`) and the cube's axis attributes
(:func:`pglsolver.study.points.axis_param`).

A parameter's ``role`` says where a study names it: :data:`AXIS`, an axis of every study of the
model (``grid.<name>``, a list of values; ``[default]`` where the grid gives none);
:data:`KEY`, a key of the ``model:`` section (its ``default``) that a grid may also vary;
:data:`FIXED_KEY`, a key of ``model:`` only.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from pglsolver.errors import ParameterError
from pglsolver.numerics.validate import choice, finite, integer, set_field

#: An axis of every study of the model: ``grid.<name>`` (``[default]`` where not given).
AXIS = "axis"
#: A key of a study's ``model:`` section (its default) that a grid may vary as an axis.
KEY = "key"
#: A key of ``model:`` that no grid varies (a choice such as ``w_norm``).
FIXED_KEY = "fixed_key"
ROLES = (AXIS, KEY, FIXED_KEY)


@dataclass(frozen=True)
class Param:
    """One parameter: its name, what it is, its units and bounds, its default and its role.

    ``long_name`` is the cube's axis attribute, ``description`` the help text of its flag and
    config key (``label``: the paper's equation label). ``default``: a study's value where it
    names none (None: it must name one); ``required``: ``pgl run`` must be given it (the
    coefficients class has no default). ``choices``: the values of a text parameter.
    ``sets``: a derived axis (no coefficient itself) that sets this other parameter
    (:meth:`~pglsolver.numerics.models.base.Model.derived_value`); ``runs=False``: an axis of
    the model's studies that its equation does not take (held at ``default``). ``units`` None:
    the cube's attribute has none (a text or integer axis).
    """

    name: str
    long_name: str
    description: str
    label: str = ""
    units: str | None = "1"
    default: float | str | None = None
    required: bool = False
    kind: type = float
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    exclusive_minimum: float | None = None
    role: str = AXIS
    sets: str | None = None
    runs: bool = True

    def __post_init__(self) -> None:
        if self.role not in ROLES:
            raise ValueError(f"Param {self.name}: role {self.role!r} is not one of {ROLES}")
        if self.choices and self.kind is not str:
            set_field(self, "kind", str)

    @property
    def coefficient(self) -> bool:
        """Whether it is a field of the model's coefficients (not derived, taken by the run)."""
        return self.sets is None and self.runs

    @property
    def is_axis(self) -> bool:
        """Whether a study's grid may name it."""
        return self.role in (AXIS, KEY)

    @property
    def text(self) -> str:
        """The description with its paper label: what a help text or a schema says."""
        return f"{self.description} (paper label {self.label})" if self.label else self.description

    def attrs(self) -> dict[str, str]:
        """The CF attributes of its axis in a cube: ``long_name`` and ``units``."""
        out = {"long_name": self.long_name}
        if self.units is not None:
            out["units"] = self.units
        return out

    def bounds(self) -> dict[str, float]:
        """Its bounds as JSON Schema keywords (``minimum``, ``exclusiveMinimum``)."""
        out = {}
        if self.minimum is not None:
            out["minimum"] = self.minimum
        if self.exclusive_minimum is not None:
            out["exclusiveMinimum"] = self.exclusive_minimum
        return out

    def value_schema(self) -> dict[str, Any]:
        """The JSON Schema of one value: a number within its bounds, or one of its choices."""
        if self.choices:
            return {"enum": list(self.choices)}
        if self.kind is int:
            return {"type": "integer", **self.bounds()}
        return {"type": "number", **self.bounds()}

    def check(self, value: Any) -> Any:
        """``value`` if it is one of this parameter's, as its kind; else ParameterError naming
        the parameter (a finite number within the bounds, or one of the choices)."""
        if self.choices:
            return choice(self.name, value, self.choices)
        if self.kind is int:
            return integer(self.name, value)
        x = finite(self.name, value)
        if self.minimum is not None and x < self.minimum:
            raise ParameterError(self.name, value, f"must be >= {self.minimum:g}")
        if self.exclusive_minimum is not None and x <= self.exclusive_minimum:
            raise ParameterError(self.name, value, f"must be > {self.exclusive_minimum:g}")
        return x


def check_fields(obj: object, params: Iterable[Param]) -> None:
    """Check (and clean) the fields of a frozen coefficients dataclass ``obj`` named by the
    coefficients among ``params`` (:meth:`Param.check`); called from its ``__post_init__``."""
    for p in params:
        if p.coefficient:
            set_field(obj, p.name, p.check(getattr(obj, p.name)))
