"""Fourier analysis of a field on the periodic box: smoothing, gradients, the structure factor.

* :func:`wavenumbers`, :func:`smooth_periodic`, :func:`gradient_periodic` — spectral calculus
  on the torus (physical lengths, cached read-only wavenumber grids);
* :func:`structure_factor`, :func:`spectral_peaks`, :func:`orientational_order` — the structure
  factor ``|FFT(ψ - <ψ>)|²`` (``norm="ortho"``), its peaks on the dominant ring and the
  orientational order ψ_n;
* :func:`peak_angles`, :func:`local_fold` — the angles of the peaks and the local number of
  active wave directions (stripes 1, squares 2, hexagons 3).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.fft as sfft
from scipy import ndimage

#: Neighbourhoods (cells) of a structure-factor peak: local maximum over PEAK_MAX_SIZE²,
#: power summed over PEAK_SUM_SIZE².
PEAK_MAX_SIZE = 5
PEAK_SUM_SIZE = 3
#: The peaks whose power counts as "concentrated" (a hexagonal pattern has 6).
CONCENTRATION_PEAKS = 6
#: Local fold: at most this many independent ±k directions (hexagons have 3) ...
MAX_DIRECTIONS = 3
#: ... two peaks are one direction where |cos| of their angle is within this of 1 ...
PARALLEL_TOL = 1e-3
#: ... each demodulated with a Gaussian window of width k_dom / WINDOW_DIVISOR around +k ...
WINDOW_DIVISOR = 4.0
#: ... and "active" relative to this percentile of the strongest envelope.
ENVELOPE_PERCENTILE = 95


@lru_cache(maxsize=16)
def _kgrid(shape: tuple[int, int], box: tuple[float, float], real: bool) -> tuple[np.ndarray, ...]:
    ny, nx = shape
    kx = 2 * np.pi * (sfft.rfftfreq(nx, d=box[0] / nx) if real else sfft.fftfreq(nx, d=box[0] / nx))
    ky = 2 * np.pi * sfft.fftfreq(ny, d=box[1] / ny)
    KX, KY = np.meshgrid(kx, ky)
    K2 = KX**2 + KY**2
    for arr in (KX, KY, K2):
        arr.flags.writeable = False
    return KX, KY, K2


def k_squared(shape: tuple[int, int], box: tuple[float, float], real: bool) -> np.ndarray:
    """|k|² on the ``fft2`` (``real``: ``rfft2``) layout of a (Ny, Nx) mesh (cached, read-only)."""
    return _kgrid(tuple(shape), (float(box[0]), float(box[1])), real)[2]


def wavenumbers(shape: tuple[int, int], box: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """Wavenumber grids ``(kx, ky)`` of ``fft2`` on a (Ny, Nx) mesh of a Lx × Ly box (cached,
    read-only)."""
    kx, ky, _ = _kgrid(tuple(shape), (float(box[0]), float(box[1])), False)
    return kx, ky


def smooth_periodic(
    field: np.ndarray, box: tuple[float, float], sigma: float, *, spectrum: np.ndarray | None = None
) -> np.ndarray:
    """Periodic Gaussian smoothing with standard deviation ``sigma`` (physical length).

    ``spectrum`` may pass the precomputed ``fft2(field)`` (complex field) or ``rfft2(field)``
    (real field) to save a transform.
    """
    real = not np.iscomplexobj(field)
    _, _, k2 = _kgrid(field.shape, (float(box[0]), float(box[1])), real)
    if real:
        f = sfft.rfft2(field) if spectrum is None else spectrum
        return sfft.irfft2(f * np.exp(-0.5 * sigma**2 * k2), s=field.shape)
    f = sfft.fft2(field) if spectrum is None else spectrum
    return sfft.ifft2(f * np.exp(-0.5 * sigma**2 * k2))


def gradient_periodic(
    field: np.ndarray, box: tuple[float, float], *, spectrum: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Spectral gradient ``(∂x f, ∂y f)`` of a real periodic field (``spectrum``: its rfft2)."""
    kx, ky, _ = _kgrid(field.shape, (float(box[0]), float(box[1])), True)
    f = sfft.rfft2(field) if spectrum is None else spectrum
    return sfft.irfft2(1j * kx * f, s=field.shape), sfft.irfft2(1j * ky * f, s=field.shape)


def structure_factor(psi: np.ndarray, *, spectrum: np.ndarray | None = None) -> np.ndarray:
    """``|FFT(ψ - <ψ>)|²`` with ``norm="ortho"``, symmetrised under k → -k (unshifted layout).

    ``spectrum`` may pass ``fft2(psi)`` (default normalisation) to save the transform.
    """
    if spectrum is None:
        f = sfft.fft2(psi - psi.mean(), norm="ortho")
    else:
        f = spectrum / np.sqrt(psi.size)
        f[0, 0] = 0.0
    s = np.abs(f) ** 2
    s_neg = np.roll(np.flip(s, axis=(0, 1)), shift=(1, 1), axis=(0, 1))  # S(-k)
    return 0.5 * (s + s_neg)


@dataclass(frozen=True)
class Peaks:
    """Peaks of the structure factor on its dominant ring."""

    k_dom: float
    k_mean: float
    kvec: np.ndarray  # (n, 2) wavevectors (kx, ky) of the peaks, strongest first
    power: np.ndarray  # (n,) their powers (peak neighbourhood sums)
    concentration: float
    ring: np.ndarray  # boolean mask of the ring


def spectral_peaks(
    s: np.ndarray,
    box: tuple[float, float],
    *,
    ring_width: float,
    peak_rel: float,
    max_peaks: int = 12,
) -> Peaks:
    """Dominant wavenumber and the peaks of ``s`` on the ring ``|k| ∈ k_dom (1 ± ring_width)``.

    A peak is a local maximum (periodic 5 × 5 neighbourhood) above ``peak_rel`` times the ring's
    maximum; its power is the sum over its 3 × 3 neighbourhood. ``concentration`` is the fraction
    of the ring's power in the (≤ 6) strongest peaks: ≈ 1 for a periodic pattern, small for an
    isotropic ring (labyrinth) or noise.
    """
    kx, ky = wavenumbers(s.shape, box)
    kk = np.hypot(kx, ky)
    s0 = s.copy()
    s0[0, 0] = 0.0
    total = float(s0.sum())
    if total <= 0:
        empty = np.zeros((0, 2))
        return Peaks(0.0, 0.0, empty, np.zeros(0), 0.0, np.zeros(s.shape, bool))
    i = np.unravel_index(np.argmax(s0), s.shape)
    k_dom = float(kk[i])
    k_mean = float((kk * s0).sum() / total)
    ring = (kk >= k_dom * (1 - ring_width)) & (kk <= k_dom * (1 + ring_width)) & (kk > 0)
    sr = np.where(ring, s0, 0.0)
    nb = ndimage.uniform_filter(sr, size=PEAK_SUM_SIZE, mode="wrap") * PEAK_SUM_SIZE**2
    is_max = (sr == ndimage.maximum_filter(sr, size=PEAK_MAX_SIZE, mode="wrap")) & ring
    is_max &= sr >= peak_rel * sr.max()
    idx = np.flatnonzero(is_max)
    pw = nb.ravel()[idx]
    order = np.argsort(-pw)[:max_peaks]
    idx, pw = idx[order], pw[order]
    kvec = np.stack([kx.ravel()[idx], ky.ravel()[idx]], axis=1)
    ring_power = float(sr.sum())
    top = pw[:CONCENTRATION_PEAKS].sum()
    conc = float(min(1.0, top / ring_power)) if ring_power > 0 else 0.0
    return Peaks(k_dom, k_mean, kvec, pw, conc, ring)


def orientational_order(
    s: np.ndarray, box: tuple[float, float], ring: np.ndarray, orders: tuple[int, ...] = (2, 4, 6)
) -> dict[int, float]:
    """ψ_n = |Σ S(k) e^{i n φ_k}| / Σ S(k) over the ring: 1 for n-fold symmetric peaks."""
    kx, ky = wavenumbers(s.shape, box)
    phi = np.arctan2(ky[ring], kx[ring])
    w = s[ring]
    tot = float(w.sum())
    if tot <= 0:
        return dict.fromkeys(orders, 0.0)
    return {n: float(abs(np.sum(w * np.exp(1j * n * phi))) / tot) for n in orders}


def peak_angles(kvec: np.ndarray) -> tuple[float, float]:
    """Angle of the strongest peak modulo 360°/n and the smallest angle between neighbours [°]."""
    if len(kvec) == 0:
        return 0.0, 0.0
    ang = np.degrees(np.arctan2(kvec[:, 1], kvec[:, 0])) % 360.0
    n = len(ang)
    srt = np.sort(ang)
    sep = float(np.min(np.diff(np.append(srt, srt[0] + 360.0)))) if n > 1 else 360.0
    return float(ang[0] % (360.0 / n)), sep


def _directions(kvec: np.ndarray) -> list[np.ndarray]:
    """The (≤ MAX_DIRECTIONS) strongest peaks that are pairwise not parallel (±k is one)."""
    dirs: list[np.ndarray] = []
    for k in kvec:
        if all(abs(abs(np.dot(k, d)) / (np.linalg.norm(k) * np.linalg.norm(d)) - 1) > PARALLEL_TOL
               for d in dirs):  # fmt: skip
            dirs.append(k)
        if len(dirs) == MAX_DIRECTIONS:
            break
    return dirs


def local_fold(
    f: np.ndarray, box: tuple[float, float], kvec: np.ndarray, k_dom: float, active: float
) -> tuple[float, float]:
    """Local number of active wave directions (stripes 1, squares 2, hexagons 3).

    ``f`` is the ``fft2`` of the field. Each of the (≤ 3) strongest independent ±k peak pairs is
    demodulated with a one-sided Gaussian window of width k_dom/4 around +k (its envelope is
    smooth); a direction is active where its envelope exceeds ``active`` times the 95th
    percentile of the strongest envelope. Returns the most common count and the area fraction
    with another count (mixed patterns).
    """
    dirs = _directions(kvec)
    if not dirs:
        return 0.0, 0.0
    kx, ky = wavenumbers(f.shape, box)
    f = f.copy()
    f[0, 0] = 0.0
    width = k_dom / WINDOW_DIVISOR
    envs = []
    for d in dirs:
        win = np.exp(-((kx - d[0]) ** 2 + (ky - d[1]) ** 2) / (2 * width**2))
        envs.append(np.abs(sfft.ifft2(f * win)))
    envs = np.array(envs)
    ref = float(np.percentile(envs.max(axis=0), ENVELOPE_PERCENTILE))
    if ref <= 0:
        return 0.0, 0.0
    count = (envs > active * ref).sum(axis=0)
    hist = np.bincount(count.ravel(), minlength=MAX_DIRECTIONS + 1)[1:].astype(float)
    if hist.sum() == 0:
        return 0.0, 0.0
    main = int(np.argmax(hist)) + 1
    other = float((hist.sum() - hist[main - 1]) / count.size)
    return float(main), other
