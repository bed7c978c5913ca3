"""The periodic box: its validated size (:class:`Domain`), mesh, coordinates and wavenumbers."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pglsolver.errors import ParameterError
from pglsolver.numerics.validate import integer, positive, set_field

#: The mesh spacing L/N a run accepts: eq1's lengths (a pattern's wavelength 2π/k, an
#: interface's width) are O(1), so a spacing of 10^3 resolves none and one of 10^-4 only asks
#: for an absurdly small time step (L = 1e308 or 1e-300 gave infinities or a blow-up).
SPACING_RANGE = (1e-4, 1e3)


@dataclass(frozen=True)
class Domain:
    """Periodic box ``Lx × Ly`` on an ``Nx × Ny`` mesh (any even N ≥ 8), its mesh spacing
    within :data:`SPACING_RANGE`."""

    Lx: float
    Ly: float
    Nx: int
    Ny: int

    def __post_init__(self) -> None:
        set_field(self, "Lx", positive("Lx", self.Lx))
        set_field(self, "Ly", positive("Ly", self.Ly))
        for name in ("Nx", "Ny"):
            n = integer(name, getattr(self, name), minimum=8)
            if n % 2:
                raise ParameterError(name, n, "must be even")
            set_field(self, name, n)
        lo, hi = SPACING_RANGE
        for side, n in (("Lx", self.Nx), ("Ly", self.Ny)):
            dx = getattr(self, side) / n
            if not lo <= dx <= hi:
                raise ParameterError(
                    side, getattr(self, side), f"gives the mesh spacing {side}/N{side[1]} = "
                    f"{dx:.3g}, outside the limits {lo:g} to {hi:g} (the model's lengths are O(1))",
                )  # fmt: skip


@dataclass(frozen=True)
class Grid:
    """Mesh and wavenumbers of a periodic ``Lx × Ly`` box.

    Real fields have shape ``(Ny, Nx)``; spectra of the real transform have shape
    ``(Ny, Nx // 2 + 1)`` (x is the halved axis). ``kx``/``ky`` broadcast to that shape.
    """

    domain: Domain
    x: np.ndarray = field(init=False, repr=False)
    y: np.ndarray = field(init=False, repr=False)
    kx: np.ndarray = field(init=False, repr=False)
    ky: np.ndarray = field(init=False, repr=False)
    k2: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        d = self.domain
        set_ = object.__setattr__
        set_(self, "x", np.arange(d.Nx) * (d.Lx / d.Nx))
        set_(self, "y", np.arange(d.Ny) * (d.Ly / d.Ny))
        kx = 2 * np.pi * np.fft.rfftfreq(d.Nx, d=d.Lx / d.Nx)
        ky = 2 * np.pi * np.fft.fftfreq(d.Ny, d=d.Ly / d.Ny)
        set_(self, "kx", kx[None, :])
        set_(self, "ky", ky[:, None])
        set_(self, "k2", kx[None, :] ** 2 + ky[:, None] ** 2)

    @property
    def shape(self) -> tuple[int, int]:
        """Real-space shape ``(Ny, Nx)``."""
        return (self.domain.Ny, self.domain.Nx)

    @property
    def spectral_shape(self) -> tuple[int, int]:
        """Shape ``(Ny, Nx // 2 + 1)`` of a real field's spectrum."""
        return (self.domain.Ny, self.domain.Nx // 2 + 1)

    @property
    def area(self) -> float:
        """Box area S = Lx · Ly."""
        return self.domain.Lx * self.domain.Ly

    @property
    def npoints(self) -> int:
        """Number of mesh points Nx · Ny."""
        return self.domain.Nx * self.domain.Ny

    def mesh(self) -> tuple[np.ndarray, np.ndarray]:
        """Coordinate arrays ``X, Y`` of shape ``(Ny, Nx)``."""
        return np.meshgrid(self.x, self.y)
