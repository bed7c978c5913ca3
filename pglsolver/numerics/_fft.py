"""The only module that imports pyFFTW: batched 2-D real transforms with plans made once.

Plans default to ``FFTW_ESTIMATE``, which does not time candidate algorithms, so repeated runs
give identical results bit for bit; ``measure``/``patient`` planning is opt-in. Transforms are
in double precision (float64/complex128) or, asked for, single (float32/complex64: FFTW's
``fftwf`` plans).
"""

from __future__ import annotations

import sys

import numpy as np


def _import_pyfftw():
    """Import pyfftw without its scipy/dask interface modules (half a second of start-up).

    ``pyfftw/__init__`` imports ``pyfftw.interfaces``, which imports scipy.fftpack and
    dask.array when present; this module needs only the FFTW class. Those optional imports are
    guarded by ``try/except ImportError`` in pyfftw, so they are masked while pyfftw loads and
    unmasked right after (modules already imported are left alone).
    """
    masked = [m for m in ("scipy.fftpack", "scipy.fft", "dask.array.fft") if m not in sys.modules]
    for m in masked:
        sys.modules[m] = None  # type: ignore[assignment]
    try:
        import pyfftw
    finally:
        for m in masked:
            sys.modules.pop(m, None)
    return pyfftw


pyfftw = _import_pyfftw()

_FLAGS = {"estimate": "FFTW_ESTIMATE", "measure": "FFTW_MEASURE", "patient": "FFTW_PATIENT"}
#: planner names (``Numerics.planner``, ``--planner``); "estimate" is reproducible bit for bit
PLANNERS = tuple(_FLAGS)
#: real dtype -> complex dtype of its spectra (``Numerics.precision``, ``--precision``)
PRECISIONS = {"float64": "complex128", "float32": "complex64"}


class RealFFT2:
    """Forward/backward 2-D real FFTs of ``batch`` fields of shape ``(Ny, Nx)`` at once.

    ``real`` (batch, Ny, Nx) and ``spec`` (batch, Ny, Nx//2+1) are the plans' own aligned arrays:
    :meth:`forward` maps ``real`` → ``spec`` and :meth:`backward` maps ``spec`` → ``real``
    *unnormalised* (multiply by :attr:`scale` = 1/(Nx·Ny) to invert) and destroys ``spec``.
    The hot loops work on these arrays in place; :meth:`rfft`/:meth:`irfft` are the safe,
    normalised, copying versions. ``dtype``: the real dtype, a key of :data:`PRECISIONS`.
    """

    def __init__(
        self,
        shape: tuple[int, int],
        batch: int = 1,
        threads: int = 1,
        planner: str = "estimate",
        dtype: str | np.dtype = "float64",
    ) -> None:
        ny, nx = shape
        flag = _FLAGS[planner]
        self.dtype = np.dtype(dtype)
        self.cdtype = np.dtype(PRECISIONS[self.dtype.name])
        self.real = pyfftw.empty_aligned((batch, ny, nx), dtype=self.dtype)
        self.spec = pyfftw.empty_aligned((batch, ny, nx // 2 + 1), dtype=self.cdtype)
        self.real[...] = 0.0
        self.spec[...] = 0.0
        self._fwd = pyfftw.FFTW(
            self.real,
            self.spec,
            axes=(1, 2),
            direction="FFTW_FORWARD",
            flags=(flag,),
            threads=threads,
        )
        self._bwd = pyfftw.FFTW(
            self.spec,
            self.real,
            axes=(1, 2),
            direction="FFTW_BACKWARD",
            flags=(flag, "FFTW_DESTROY_INPUT"),
            threads=threads,
        )
        self.scale = 1.0 / (nx * ny)
        self._flag, self._threads = flag, threads

    def spectrum_buffer(self) -> np.ndarray:
        """A new aligned array of the spectrum's shape (for :meth:`forward_plan`)."""
        out = pyfftw.empty_aligned(self.spec.shape, dtype=self.cdtype)
        out[...] = 0.0
        return out

    def forward_plan(self, out: np.ndarray):
        """A callable computing FFT(``real``) into ``out`` (a :meth:`spectrum_buffer`)."""
        plan = pyfftw.FFTW(
            self.real,
            out,
            axes=(1, 2),
            direction="FFTW_FORWARD",
            flags=(self._flag,),
            threads=self._threads,
        )
        return plan.execute

    def forward(self) -> np.ndarray:
        """``spec`` ← FFT(``real``); returns ``spec``."""
        self._fwd.execute()
        return self.spec

    def backward(self) -> np.ndarray:
        """``real`` ← unnormalised inverse FFT(``spec``), destroying ``spec``; returns ``real``."""
        self._bwd.execute()
        return self.real

    def rfft(self, x: np.ndarray) -> np.ndarray:
        """Copy of the spectrum of ``x`` (batch, Ny, Nx)."""
        self.real[...] = x
        return self.forward().copy()

    def irfft(self, xhat: np.ndarray) -> np.ndarray:
        """Copy of the (normalised) inverse transform of ``xhat`` (batch, Ny, Nx//2+1)."""
        self.spec[...] = xhat
        return self.backward() * self.scale
