"""What every model provides to the steppers: a linear symbol per |k|² in blocks, N(X), forcing.

The state X has shape (ncomp, Ny, Nx) (real components). The linear part is block diagonal in
components, each block a real (m × m) matrix function of k² (m ≤ 2), evaluated only on the
distinct values of k²; the nonlinear part N(X) is evaluated in real space; a constant forcing F
(ncomp,) acts on the k = 0 mode and is handled exactly by the steppers.

A model works in one precision (``precision``: the dtype of the fields its steppers hold,
float64 or float32) and with one implementation of its pointwise work (``kern``: None for the
numpy reference, else the compiled kernels of :mod:`pglsolver.numerics.kernels`).
"""

from __future__ import annotations

import numpy as np

from pglsolver.numerics._fft import RealFFT2
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.kernels import load as load_kernels

Block = tuple[tuple[int, ...], np.ndarray]


class Model:
    """Base class; subclasses set the class attributes and implement the three methods below."""

    #: registry name (``RunSpec.model``, ``--model``)
    name: str = ""
    #: the frozen, validated coefficients of the equation (a dataclass)
    params_class: type = object
    #: names of the real components of the state X
    components: tuple[str, ...] = ()
    #: True when :meth:`nonlinear_flow` solves the nonlinear sub-problem exactly.
    exact_flow: bool = False

    def __init__(
        self,
        params: object,
        grid: Grid,
        threads: int = 1,
        planner: str = "estimate",
        precision: str = "float64",
        kernels: str = "auto",
    ):
        self.params = params
        self.grid = grid
        self.threads = threads
        self.planner = planner
        #: real dtype of the fields (float64 or float32); spectra are the matching complex
        self.dtype = np.dtype(precision)
        #: the compiled kernels, or None: the numpy reference (:func:`kernels.load`)
        self.kern = load_kernels(kernels, int(np.prod(grid.shape)))
        self._ffts: dict[int, RealFFT2] = {}

    @property
    def ncomp(self) -> int:
        """Number of real components of the state."""
        return len(self.components)

    def fft(self, batch: int) -> RealFFT2:
        """A model-private transform of ``batch`` fields (plans made once, on first use)."""
        if batch not in self._ffts:
            self._ffts[batch] = RealFFT2(
                self.grid.shape, batch, self.threads, self.planner, self.dtype
            )
        return self._ffts[batch]

    def derivative_wavenumbers(self) -> tuple[np.ndarray, np.ndarray]:
        """kx, ky for odd derivatives: the Nyquist modes are zeroed (they have no sign)."""
        kx = self.grid.kx.astype(self.dtype)
        ky = self.grid.ky.astype(self.dtype)
        kx[..., -1] = 0.0
        ky[self.grid.domain.Ny // 2, ...] = 0.0
        return kx, ky

    def linear_blocks(self, k2: np.ndarray) -> list[Block]:
        """Blocks (component indices, symbol (K, m, m)) of the linear operator at values k2 (K,)."""
        raise NotImplementedError

    def forcing(self) -> np.ndarray:
        """Constant forcing (ncomp,) added to ∂t X (zero by default)."""
        return np.zeros(self.ncomp)

    def nonlinear(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """N(X) (without the constant forcing) into ``out``; both (ncomp, Ny, Nx).

        ``out`` may be ``X`` itself (ETDRK4 evaluates N in place): implementations read every
        component they need before overwriting it.
        """
        raise NotImplementedError

    def nonlinear_flow(self, X: np.ndarray, h: float) -> None:
        """Advance ∂t X = N(X) by h in place, to second order at least (Strang splitting).

        Default: the explicit midpoint rule. Models with an exact flow override this.
        """
        k = np.empty_like(X)
        self.nonlinear(X, k)
        mid = X + 0.5 * h * k
        self.nonlinear(mid, k)
        X += h * k
