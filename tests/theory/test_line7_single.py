"""Line 7 evaluated at a single ω must not depend on continuation from neighbouring ω."""

import numpy as np
import pytest

from pglsolver.theory import line7
from pglsolver.theory.interface import interface_fd, surface_tension


def test_line7_single_omega_is_a_true_sign_change():
    """Regression: at ω = 1.25, b = 4 a continued scan once returned a spurious root (1.86)."""
    alone = float(line7(np.array([1.25]), 4.0)[0])
    swept = float(line7(np.array([1.0, 1.25, 1.5]), 4.0)[1])
    assert alone == pytest.approx(swept, abs=1e-4)
    below = surface_tension(interface_fd(1.25, alone - 0.02, 4.0))
    above = surface_tension(interface_fd(1.25, alone + 0.02, 4.0))
    assert below < 0 < above
