"""Theory of the PGLE paper: phase-diagram lines 1-7, interface, spectrum, drift, SHE limit.

Every function cites the equation label of Blair, Aranson et al. it implements; where the paper
has a slip the docstring says so (see docs/theory.md).
"""

from pglsolver.theory._common import TheoryError
from pglsolver.theory.amplitude import (
    amplitude_coefficients,
    eta,
    eta_plus,
    hexagon_line,
    line4,
    line5,
    line6,
)
from pglsolver.theory.linear import (
    flat_growth_rate,
    kc2,
    line1,
    line2,
    line3,
    rotation_angle,
    s_c,
    trivial_growth_rate,
)

__all__ = [
    "TheoryError",
    "amplitude_coefficients",
    "eta",
    "eta_plus",
    "flat_growth_rate",
    "hexagon_line",
    "kc2",
    "line1",
    "line2",
    "line3",
    "line4",
    "line5",
    "line6",
    "rotation_angle",
    "s_c",
    "trivial_growth_rate",
]
