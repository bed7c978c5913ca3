"""Feature extraction: periodic topology, Euler number, interface length, spectra, theta."""

import numpy as np
import pytest

from pglsolver.analysis import features as D
from pglsolver.analysis import spectrum as S
from pglsolver.analysis import topology as T
from pglsolver.analysis.settings import ClassifierSettings

#: the peak search of the classifier's default settings
PEAKS = {"ring_width": ClassifierSettings().ring_width, "peak_rel": ClassifierSettings().peak_rel}


def test_periodic_label_merges_across_both_borders():
    m = np.zeros((32, 32), bool)
    m[:, 0:3] = True  # band touching the left border ...
    m[:, 29:32] = True  # ... and the right one: one band on the torus
    m[0:2, 10:12] = True  # blob touching the top ...
    m[30:32, 10:12] = True  # ... and the bottom
    m[15:18, 15:18] = True  # an isolated blob
    lab, n = T.periodic_label(m)
    assert n == 3
    assert lab[5, 0] == lab[5, 31]
    assert lab[0, 10] == lab[31, 10]
    assert len(np.unique(lab[m])) == 3


def test_periodic_label_corner_wrap():
    m = np.zeros((16, 16), bool)
    m[0, 0] = m[0, 15] = m[15, 0] = m[15, 15] = True
    assert T.periodic_label(m)[1] == 1


@pytest.mark.parametrize(
    ("shape", "chi"),
    [("disk", 1), ("annulus", 0), ("band", 0), ("full", 0), ("two", 2)],
)
def test_euler_number_on_torus(shape, chi):
    n = 64
    y, x = np.mgrid[0:n, 0:n]
    r = np.hypot(x - 32, y - 32)
    masks = {
        "disk": r < 10,
        "annulus": (r < 15) & (r > 8),
        "band": (x > 10) & (x < 20),
        "full": np.ones((n, n), bool),
        "two": (r < 5) | (np.hypot(x - 5, y - 5) < 3),
    }
    assert T.euler_number(masks[shape]) == chi


def test_interface_length_of_a_circle_is_mesh_independent():
    L, R = 100.0, 20.0
    for n in (64, 256):
        x = np.arange(n) * L / n
        X, Y = np.meshgrid(x, x)
        a = np.tanh(np.hypot(X - 50, Y - 50) - R)
        length = T.interface_length(a, (L, L)) * L * L
        assert length == pytest.approx(2 * np.pi * R, rel=0.03)
    # a straight line along x: no diagonal bias beyond the Crofton constant
    a = np.where(np.arange(128)[:, None] < 40, 1.0, -1.0) * np.ones((128, 128))
    assert T.interface_length(a, (L, L)) * L * L == pytest.approx(2 * L, rel=0.12)


def test_structure_factor_peaks_of_stripes_and_hexagons():
    L, n = 100.0, 128
    x = np.arange(n) * L / n
    X, Y = np.meshgrid(x, x)
    k = 2 * np.pi * 10 / L
    stripes = np.cos(k * X).astype(complex)
    pk = S.spectral_peaks(S.structure_factor(stripes), (L, L), **PEAKS)
    assert pk.k_dom == pytest.approx(k)
    assert len(pk.kvec) == 2
    # Parseval with norm="ortho": sum S = sum |psi - mean|^2
    assert S.structure_factor(stripes).sum() == pytest.approx(np.sum(np.abs(stripes) ** 2))
    hexa = sum(
        np.cos(k * (np.cos(a) * X + np.sin(a) * Y)) for a in (0, 2 * np.pi / 3, 4 * np.pi / 3)
    )
    s = S.structure_factor(hexa.astype(complex))
    pk = S.spectral_peaks(s, (L, L), **PEAKS)
    order = S.orientational_order(s, (L, L), pk.ring)
    assert len(pk.kvec) == 6
    assert order[6] > 0.8
    assert order[2] < 0.2


def test_estimate_theta_and_sign_symmetry(rng):
    theta = 0.4
    a = np.where(rng.uniform(size=(64, 64)) < 0.3, -1.0, 1.0)
    psi = a * np.exp(1j * theta)
    th, coh = D.estimate_theta(psi)
    assert th == pytest.approx(theta)
    assert coh == pytest.approx(1.0)
    assert D.estimate_theta(-psi)[0] == pytest.approx(th)
