"""The branch of axisymmetric super-oscillons of eq1 in gamma: continuation, folds, stability.

The radial problem of :mod:`pglsolver.theory.superoscillon` (eq2a/eq2b with
``lap = d_r^2 + (1/r) d_r``, A'(0) = B'(0) = 0, A(R) = sqrt(s-1), B(R) = 0, cell-centred 2nd-order
FD) is followed in gamma at fixed omega, b by pseudo-arclength continuation
(:func:`pglsolver.theory.continuation.continue_branch`), through its folds. s = sqrt(gamma^2 -
omega^2) carries all the gamma dependence, so ``dF/dgamma = (gamma/s) dF/ds``.

Along the branch: A(0), the spot's radius (the outermost zero of A), the L2 distance from the
flat state, and the leading eigenvalues of L (eq L) for azimuthal numbers m = 0..3
(:func:`branch_spectrum`; for m = 1 the translation zero is left out). A point is stable when
all are negative.
"""

from __future__ import annotations

import itertools
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigs

from pglsolver.cf import CONVENTIONS
from pglsolver.theory._common import TheoryError, finite_scalar, s_of
from pglsolver.theory.continuation import continue_branch, point_at
from pglsolver.theory.superoscillon import RadialGrid, RadialSolution, superoscillon

__all__ = [
    "MODES",
    "SuperoscillonBranch",
    "branch_dataset",
    "branch_spectrum",
    "large_spot_fit",
    "leading_eigenvalues",
    "spot_radius",
    "states_at",
    "superoscillon_branch",
    "write_branch",
]

if TYPE_CHECKING:
    import xarray as xr

#: Length that scales the profiles' part of the arclength (the R = 60 domain of the defaults).
ARC_LENGTH_SCALE = 60.0

#: Azimuthal numbers m of the perturbations exp(lambda t + i m theta) checked along the branch.
MODES = (0, 1, 2, 3)


@dataclass
class SuperoscillonBranch:
    """Points of the branch in arclength order (index ``point``); profiles ``A, B`` (point, r).

    ``folds``: (index of the point before the fold, gamma, A, B) of every fold, located to
    Newton accuracy; ``fold_kind``: "max" where the branch turns back to smaller gamma.
    ``lam`` (point, m) is filled by :func:`branch_spectrum` (NaN where not computed).
    """

    omega: float
    b: float
    radius: float
    r: np.ndarray
    gamma: np.ndarray
    A: np.ndarray
    B: np.ndarray
    fold_index: np.ndarray
    fold_gamma: np.ndarray
    fold_kind: list[str]
    fold_A: np.ndarray
    fold_B: np.ndarray
    stop_reasons: tuple[str, str] = ("", "")
    lam: np.ndarray = field(default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        if self.lam is None:
            self.lam = np.full((self.gamma.size, len(MODES)), np.nan)

    @property
    def s(self) -> np.ndarray:
        return s_of(self.omega, self.gamma)

    @property
    def A0(self) -> np.ndarray:
        """A at r = 0 (quadratic extrapolation from the two first cell centres; A'(0) = 0)."""
        return (9 * self.A[:, 0] - self.A[:, 1]) / 8

    @property
    def spot(self) -> np.ndarray:
        """Radius of the spot: outermost zero of A(r) (NaN where A > 0 everywhere)."""
        return np.array([spot_radius(self.r, a) for a in self.A])

    @property
    def norm(self) -> np.ndarray:
        """L2 distance from the flat state in the plane: sqrt(2 pi int ((A-a)^2 + B^2) r dr)."""
        a = np.sqrt(self.s - 1)[:, None]
        h = self.r[1] - self.r[0]
        return np.sqrt(2 * np.pi * h * np.sum(((self.A - a) ** 2 + self.B**2) * self.r, axis=1))

    @property
    def flat_rate(self) -> np.ndarray:
        """Largest growth rate of the flat state (eq4) over k at each point: the edge of the
        continuous spectrum, which must be negative too for the state to be stable."""
        from pglsolver.theory.linear import flat_growth_rate

        k = np.linspace(0.0, 4.0, 2001)
        return np.array([flat_growth_rate(k, self.omega, g, self.b).max() for g in self.gamma])

    @property
    def stable(self) -> np.ndarray:
        """True where every computed leading eigenvalue (m = 0..3) and the flat state's growth
        rate are negative (False where an eigenvalue is NaN, i.e. not computed)."""
        return np.all(self.lam < 0, axis=1) & (self.flat_rate < 0)

    def solution(self, i: int) -> RadialSolution:
        """Point i as a :class:`RadialSolution` (for :func:`~pglsolver.theory.superoscillon.
        radial_spectrum` and :func:`~pglsolver.theory.superoscillon.leading_mode`)."""
        g = float(self.gamma[i])
        return RadialSolution(
            self.omega, g, self.b, s_of(self.omega, g), self.r, self.A[i], self.B[i],
            "finite differences",
        )  # fmt: skip


def spot_radius(r: np.ndarray, A: np.ndarray) -> float:
    """Outermost zero of A(r) by linear interpolation; NaN where A does not change sign."""
    idx = np.nonzero(np.sign(A[:-1]) != np.sign(A[1:]))[0]
    if idx.size == 0:
        return float("nan")
    i = idx[-1]
    return float(r[i] - A[i] * (r[i + 1] - r[i]) / (A[i + 1] - A[i]))


class _Family:
    """F(u, gamma) of the radial problem, u = (A, B), on one grid; its derivatives."""

    def __init__(self, omega: float, b: float, radius: float, n: int, gamma: float):
        self.omega = omega
        self.grid = RadialGrid(omega, gamma, b, s_of(omega, gamma), radius, n)
        self.n = n
        self._at: dict[float, RadialGrid] = {}

    def at(self, gamma: float) -> RadialGrid:
        s = s_of(self.omega, gamma)
        if not s > 1.0:
            raise TheoryError(f"gamma={gamma!r}: s = {s:.6g} <= 1 reached (no flat state)")
        if gamma not in self._at:
            if len(self._at) > 8:
                self._at.clear()
            self._at[gamma] = self.grid.at(gamma, s)
        return self._at[gamma]

    def F(self, u, gamma):
        return self.at(gamma).residual(u[: self.n], u[self.n :])

    def J(self, u, gamma):
        """The operator of :meth:`RadialGrid.operator` (m = 0), assembled on a fixed pattern."""
        if not hasattr(self, "_pattern"):
            n, b = self.n, self.grid.b
            D = self.grid.D.tocoo()
            i = np.arange(n)
            self._rows = np.concatenate([D.row, D.row, D.row + n, D.row + n, i, i, i + n, i + n])
            self._cols = np.concatenate([D.col, D.col + n, D.col, D.col + n, i, i + n, i, i + n])
            self._kdata = np.concatenate([D.data, -b * D.data, b * D.data, D.data])
            self._pattern = True
        g = self.at(gamma)
        A, B = u[: self.n], u[self.n :]
        om, s = self.omega, g.s
        var = np.concatenate([s - 1 - 3 * A * A - B * B, -2 * om - 2 * A * B, -2 * A * B,
                              -(s + 1) - A * A - 3 * B * B])  # fmt: skip
        m = 2 * self.n
        return sp.csc_matrix(
            (np.concatenate([self._kdata, var]), (self._rows, self._cols)), shape=(m, m)
        )

    def F_gamma(self, u, gamma):
        g = self.at(gamma)
        A, B = u[: self.n], u[self.n :]
        dbc = np.zeros(self.n)
        dbc[-1] = g.edge / (2 * np.sqrt(g.s - 1))
        return (gamma / g.s) * np.concatenate([A + dbc, -B + g.b * dbc])


def superoscillon_branch(
    omega: float = 1.0,
    b: float = 4.0,
    gamma0: float = 1.8,
    *,
    radius: float = 60.0,
    n: int = 1200,
    ds: float = 0.02,
    max_steps: int = 400,
    gamma_range: tuple[float, float] | None = None,
    margin: float = 25.0,
    start: RadialSolution | None = None,
) -> SuperoscillonBranch:
    """Continue the axisymmetric super-oscillon of eq1 (Fig. sup_osc) in gamma, both ways.

    Starts at ``start`` or at :func:`~pglsolver.theory.superoscillon.superoscillon` (omega,
    gamma0, b) on a grid of ``n`` cells over [0, ``radius``], and follows the branch towards
    larger gamma (through the saddle-node onto the small, unstable state, which it follows
    until the spot disappears) and towards smaller gamma (through its folds until the spot's
    radius comes within ``margin`` of the domain's edge: closer, the spot's tail feels the
    boundary condition and spurious folds appear, 15-23 from the edge at R = 60 and 150).
    ``gamma_range`` (default: s > 1 up to gamma0 + 1) bounds both. The two halves are joined in
    arclength order (large-gamma end first). No eigenvalues yet: :func:`branch_spectrum` adds them.
    """
    omega, b, gamma0 = (finite_scalar(k, v) for k, v in (("omega", omega), ("b", b),
                                                         ("gamma0", gamma0)))  # fmt: skip
    if start is None:
        start = superoscillon(omega, gamma0, b, radius=radius, n=n)
    fam = _Family(omega, b, radius, n, start.gamma)
    if start.r.size != n or abs(start.r[-1] + fam.grid.h / 2 - radius) > 1e-9 * radius:
        raise TheoryError(f"start: its grid ({start.r.size} cells) is not the branch's ({n})")
    lo = np.sqrt(omega**2 + 1.0) + 1e-9
    rng = gamma_range if gamma_range is not None else (lo, start.gamma + 1.0)
    rng = (max(rng[0], lo), rng[1])
    r = fam.grid.r

    def stop(u, gamma):
        A = u[:n]
        a = np.sqrt(s_of(omega, gamma) - 1)
        if np.max(abs(A - a)) < 0.05 * a:
            return "spot disappeared (A within 5 % of the flat state)"
        rs = spot_radius(r, A)
        if rs == rs and rs > radius - margin:
            return f"spot radius {rs:.1f} within {margin:g} of the domain edge {radius:g}"
        return None

    u0 = np.concatenate([start.A, start.B])
    # arclength norm int (dA^2 + dB^2) dr / (2 ARC_LENGTH_SCALE): independent of the domain,
    # so that a localised change of the spot weighs the same on any R
    weight = fam.grid.h / (2 * ARC_LENGTH_SCALE)
    halves = [
        continue_branch(fam.F, fam.J, fam.F_gamma, u0, start.gamma, ds=ds, direction=d,
                        max_steps=max_steps, lam_range=rng, stop=stop, weight=weight)
        for d in (1, -1)
    ]  # fmt: skip
    up, down = halves
    # Arclength order: the up half reversed (its far end first), then the down half.
    m = up.lam.size
    gam = np.concatenate([up.lam[::-1], down.lam[1:]])
    U = np.concatenate([up.u[::-1], down.u[1:]])
    folds = [(m - 2 - f.index, f) for f in up.folds] + [(m - 1 + f.index, f) for f in down.folds]
    folds.sort(key=lambda t: t[0])
    fU = np.array([f.u for _, f in folds]).reshape(len(folds), 2 * n)
    return SuperoscillonBranch(
        omega, b, radius, r, gam, U[:, :n], U[:, n:],
        np.array([i for i, _ in folds], dtype=int), np.array([f.lam for _, f in folds]),
        [f.kind for _, f in folds], fU[:, :n], fU[:, n:], (up.stop_reason, down.stop_reason),
    )  # fmt: skip


def leading_eigenvalues(sol: RadialSolution, modes=MODES, n_eig: int = 4) -> np.ndarray:
    """Largest real part of the spectrum of L (eq L) about ``sol`` for each m in ``modes``.

    Shift-invert about 0.05 (the continuous spectrum of the flat state lies far left: about
    -0.79 at omega = 1, gamma = 1.8, b = 4); for m = 1 the eigenvalue nearest 0, the
    translation mode, is left out.
    """
    grid = RadialGrid.of(sol)
    out = np.empty(len(modes))
    for j, m in enumerate(modes):
        w = eigs(grid.operator(sol.A, sol.B, int(m)), k=n_eig, sigma=0.05,
                 return_eigenvectors=False)  # fmt: skip
        if m == 1:
            w = np.delete(w, np.argmin(abs(w)))
        out[j] = np.max(w.real)
    return out


def branch_spectrum(
    branch: SuperoscillonBranch, every: int = 1, modes=MODES
) -> SuperoscillonBranch:
    """Fill ``branch.lam`` (point, m) with :func:`leading_eigenvalues` at every ``every``-th
    point, the last and the two points on either side of each fold (where the m = 0 eigenvalue
    changes sign); the others stay NaN. Returns the branch."""
    idx = set(range(0, branch.gamma.size, max(1, int(every)))) | {branch.gamma.size - 1}
    idx |= {int(i) + d for i in branch.fold_index for d in (0, 1)}
    idx = sorted(i for i in idx if 0 <= i < branch.gamma.size)
    for i in idx:
        branch.lam[i, : len(modes)] = leading_eigenvalues(branch.solution(i), modes)
    return branch


def states_at(
    branch: SuperoscillonBranch, gamma: float, tol: float = 1e-10
) -> list[RadialSolution]:
    """Every state of the branch at ``gamma``, in arclength order: on each piece of branch
    between two points (or a point and a fold) whose gammas bracket ``gamma``, by
    :func:`pglsolver.theory.continuation.point_at` (corrected along the piece, so that near a
    fold it does not land on the other side)."""
    gamma = finite_scalar("gamma", gamma)
    n = branch.r.size
    fam = _Family(branch.omega, branch.b, branch.radius, n, gamma)
    verts = [(np.concatenate([a, b_]), float(g)) for a, b_, g in
             zip(branch.A, branch.B, branch.gamma, strict=True)]  # fmt: skip
    for k in sorted(range(branch.fold_index.size), key=lambda j: -branch.fold_index[j]):
        fold = (np.concatenate([branch.fold_A[k], branch.fold_B[k]]), float(branch.fold_gamma[k]))
        verts.insert(int(branch.fold_index[k]) + 1, fold)
    out = []
    for (u0, g0), (u1, g1) in itertools.pairwise(verts):
        if g0 == gamma or (g0 - gamma) * (g1 - gamma) < 0:
            u = point_at(fam.F, fam.J, fam.F_gamma, (u0, g0), (u1, g1), gamma, tol=tol)
            out.append(RadialSolution(branch.omega, gamma, branch.b, s_of(branch.omega, gamma),
                                      branch.r, u[:n], u[n:], "finite differences"))  # fmt: skip
    return out


def branch_dataset(branch: SuperoscillonBranch, line7_gamma: float | None = None) -> xr.Dataset:
    """The branch as a CF Dataset: per point (``point``) gamma, A(0), spot radius, L2 norm,
    leading eigenvalues ``lam(point, m)``, ``stable``, the profiles ``A, B (point, r)``; per fold
    (``fold``) gamma, kind, the point before it and its profile. ``line7_gamma`` (default:
    :func:`pglsolver.theory.interface.line7` at the branch's omega, b) goes in the attributes.
    """
    import xarray as xr

    from pglsolver import __version__

    if line7_gamma is None:
        from pglsolver.theory.interface import line7

        line7_gamma = float(np.ravel(line7(branch.omega, branch.b))[0])
    one = {"units": "1"}
    fold_spot = np.array([spot_radius(branch.r, a) for a in branch.fold_A])
    ds = xr.Dataset(
        {
            "gamma": ("point", branch.gamma, {"long_name": "forcing amplitude gamma", **one}),
            "A0": ("point", branch.A0, {"long_name": "A at r = 0 (core of the spot)", **one}),
            "spot_radius": ("point", branch.spot,
                            {"long_name": "radius of the spot (outermost zero of A)", **one}),
            "norm": ("point", branch.norm,
                     {"long_name": "L2 distance from the flat state in the plane", **one}),
            "lam": (("point", "m"), branch.lam,
                    {"long_name": "largest real part of the spectrum of L for azimuthal number m"
                     " (m = 1: translation zero left out); NaN: not computed", **one}),
            "flat_rate": ("point", branch.flat_rate,
                          {"long_name": "largest growth rate of the flat state (eq4)", **one}),
            "stable": ("point", branch.stable.astype(np.int8),
                       {"long_name": "1 where all lam and flat_rate are negative",
                        "flag_values": np.array([0, 1], dtype=np.int8),
                        "flag_meanings": "unstable stable"}),
            "A": (("point", "r"), branch.A, {"long_name": "A(r), real part in the locked frame",
                                             **one}),
            "B": (("point", "r"), branch.B, {"long_name": "B(r), imaginary part in the locked"
                                             " frame", **one}),
            "fold_gamma": ("fold", branch.fold_gamma, {"long_name": "gamma at the fold", **one}),
            "fold_kind": ("fold", np.array(branch.fold_kind, dtype=object),
                          {"long_name": "max: the branch turns back to smaller gamma; min: to "
                           "larger"}),
            "fold_point": ("fold", branch.fold_index.astype(np.int32),
                           {"long_name": "index of the branch point just before the fold"}),
            "fold_spot_radius": ("fold", fold_spot, {"long_name": "spot radius at the fold",
                                                     **one}),
            "fold_A": (("fold", "r"), branch.fold_A, {"long_name": "A(r) at the fold", **one}),
            "fold_B": (("fold", "r"), branch.fold_B, {"long_name": "B(r) at the fold", **one}),
        },
        coords={
            "r": ("r", branch.r, {"long_name": "radius (cell centres)", **one}),
            "m": ("m", np.array(MODES, dtype=np.int32), {"long_name": "azimuthal number"}),
        },
        attrs={
            "Conventions": CONVENTIONS,
            "title": "Branch of axisymmetric super-oscillons of eq1 (Fig. sup_osc) in gamma",
            "source": f"pglsolver.theory.superoscillon_branch, pglsolver {__version__}",
            "omega": branch.omega,
            "b": branch.b,
            "radius": branch.radius,
            "n": int(branch.r.size),
            "line7_gamma": line7_gamma,
            "stop_reasons": "; ".join(branch.stop_reasons),
            "references": "Blair, Aranson et al., High-acceleration patterns in thin vibrated "
            "granular layers; docs/theory.md",
        },
    )  # fmt: skip
    return ds


def write_branch(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write :func:`branch_dataset` output atomically (pglsolver.io.write_atomic)."""
    from pglsolver.io import history_line, write_atomic

    ds = ds.copy()
    ds.attrs["history"] = history_line("pgl theory superoscillon-branch")
    return write_atomic(ds, path, encoding={"fold_kind": {"dtype": str}})


def large_spot_fit(
    branch: SuperoscillonBranch, rmin: float = 20.0, margin: float = 30.0
) -> tuple[float, float, float]:
    """Least-squares fit gamma = gamma_inf + c1 / R + c2 / R^2 to the large spots: the points
    after the last fold with spot radius R in [rmin, radius - margin]. Returns (gamma_inf, c1,
    c2); a large spot is a closed interface, so gamma_inf is where a straight interface is
    stationary at O(1/R): line 7 if the hypothesis holds."""
    start = int(branch.fold_index[-1]) + 1 if branch.fold_index.size else 0
    R = branch.spot[start:]
    g = branch.gamma[start:]
    keep = np.isfinite(R) & (rmin <= R) & (branch.radius - margin >= R)
    if keep.sum() < 5:
        raise TheoryError(
            f"rmin={rmin!r}: fewer than 5 large spots between R = {rmin} and "
            f"{branch.radius - margin} (domain radius {branch.radius}) to fit"
        )
    X = np.vstack([np.ones(keep.sum()), 1 / R[keep], 1 / R[keep] ** 2]).T
    c = np.linalg.lstsq(X, g[keep], rcond=None)[0]
    return float(c[0]), float(c[1]), float(c[2])
