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
from pglsolver.theory.interface import (
    Drift,
    Interface,
    adjoint_mode,
    decay_rate,
    drift,
    interface_bvp,
    interface_fd,
    line7,
    surface_tension,
    transverse_spectrum,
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
from pglsolver.theory.lines import phase_lines, write_phase_lines

__all__ = [
    "Drift",
    "Interface",
    "TheoryError",
    "adjoint_mode",
    "amplitude_coefficients",
    "decay_rate",
    "drift",
    "eta",
    "eta_plus",
    "flat_growth_rate",
    "hexagon_line",
    "interface_bvp",
    "interface_fd",
    "kc2",
    "line1",
    "line2",
    "line3",
    "line4",
    "line5",
    "line6",
    "line7",
    "phase_lines",
    "rotation_angle",
    "s_c",
    "surface_tension",
    "transverse_spectrum",
    "trivial_growth_rate",
    "write_phase_lines",
]
