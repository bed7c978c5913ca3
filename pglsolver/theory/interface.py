"""The flat interface of eq2a/eq2b, one entry point for its three parts:

* :mod:`~pglsolver.theory.interface_profile`: the profile (int_s) by ``solve_bvp`` and by
  finite differences, and the operator L (eq L);
* :mod:`~pglsolver.theory.interface_stability`: transverse spectrum (corrected eq16), adjoint
  null mode (LA), surface tension (coef3), line 7 (sigma = 0);
* :mod:`~pglsolver.theory.interface_drift`: drift under subharmonic forcing (eq_11, speed).
"""

from pglsolver.theory.interface_drift import Drift, drift
from pglsolver.theory.interface_profile import Interface, decay_rate, interface_bvp, interface_fd
from pglsolver.theory.interface_stability import (
    TransverseMaximum,
    adjoint_mode,
    line7,
    surface_tension,
    transverse_maximum,
    transverse_spectrum,
)

__all__ = [
    "Drift",
    "Interface",
    "TransverseMaximum",
    "adjoint_mode",
    "decay_rate",
    "drift",
    "interface_bvp",
    "interface_fd",
    "line7",
    "surface_tension",
    "transverse_maximum",
    "transverse_spectrum",
]
