"""``pgl theory``: phase-diagram lines to netCDF; ``pgl theory interface``: sigma, alpha, Phi0;
``pgl theory superoscillon-branch``: the continued branch of super-oscillons to netCDF;
``pgl theory superoscillon``: the stable states at one gamma (Fig. sup_osc)."""

from __future__ import annotations

import argparse
import logging
import sys
import time
from typing import TYPE_CHECKING

from pglsolver.cli.checks import add_allow_large, add_force, finite, output_file, size
from pglsolver.cli.theory_superoscillon import add_superoscillon_parser
from pglsolver.study.limits import MAX_SAMPLES

if TYPE_CHECKING:
    import numpy as np
    import xarray as xr

log = logging.getLogger(__name__)


def add_parser(subparsers) -> None:
    """Register ``theory`` (and its ``interface`` sub-subcommand) on the ``pgl`` parser."""
    p = subparsers.add_parser(
        "theory",
        help="analytic phase-diagram lines 1-7 and interface properties",
        description="Write the phase-diagram lines 1-7 (Fig. phase) of the PGLE at given b to a "
        "CF netCDF file, or (subcommand 'interface') print sigma, alpha and Phi0 of the interface. "
        "Line 7 follows the straight interface down in gamma at each omega (under a second "
        "each): progress goes to stderr.",
    )
    p.add_argument("--b", type=float, default=4.0, help="dispersion ratio b (default 4)")
    p.add_argument(
        "--omega", default="0:3:121", help="omega values as start:stop:count (default 0:3:121)"
    )
    p.add_argument(
        "--lines", default="1,2,3,4,5,6,7", help="comma-separated line numbers (default all)"
    )
    p.add_argument("-o", "--output", default="lines.nc", help="output netCDF file")
    add_allow_large(p)
    add_force(p)
    p.set_defaults(func=_run_lines)
    sub = p.add_subparsers(dest="theory_command", metavar="SUBCOMMAND")
    q = sub.add_parser(
        "interface",
        help="sigma, drift alpha and Phi0 of the flat interface",
        description="Solve the flat interface, the front A0(x), B0(x) between the two flat "
        "states (the paper's equations labelled int_s), and print its surface tension sigma "
        "(lambda = -sigma k^2 of its transverse modes; label coef3), and the drift "
        "susceptibility alpha and phase Phi0 of its speed v = q alpha sin(Phi - Phi0) under the "
        "subharmonic forcing q exp(i Phi) (label speed; Phi0 in the frame of psi).",
    )
    for flag, default, help_ in (
        ("omega", None, "REQUIRED: frequency detuning omega, the term i omega psi of the PGLE"),
        ("gamma", None, "REQUIRED: forcing amplitude gamma, the term gamma psi* of the PGLE"),
        ("b", 4.0, "dispersion ratio b, the term (1 + i b) lap psi of the PGLE"),
    ):
        q.add_argument(f"--{flag}", dest=f"i_{flag}", type=float, default=default,
                       required=default is None, metavar=flag.upper(), help=help_)  # fmt: skip
    q.add_argument("--plot", default=None, metavar="PNG", help="plot profile and spectrum here")
    q.set_defaults(func=_run_interface)
    _add_branch_parser(sub)
    add_superoscillon_parser(sub)


def _add_branch_parser(sub) -> None:
    """``pgl theory superoscillon-branch``: the continued branch of super-oscillons to netCDF;
``pgl theory superoscillon``: the stable states at one gamma (Fig. sup_osc)."""
    q = sub.add_parser(
        "superoscillon-branch",
        help="branch of axisymmetric super-oscillons in gamma (continuation, folds, stability)",
        description="Continue the axisymmetric super-oscillon of eq1 (Fig. sup_osc) in gamma at "
        "fixed omega, b by pseudo-arclength through its folds, compute the leading eigenvalues "
        "for m = 0..3 along it and write the branch (gamma, A(0), spot radius, eigenvalues, "
        "stability, profiles, folds, line 7) to a CF netCDF file. A few seconds at the defaults.",
    )
    q.add_argument("--omega", dest="so_omega", type=float, default=1.0, metavar="OMEGA",
                   help="frequency detuning omega (eq1)")
    q.add_argument("--b", dest="so_b", type=float, default=4.0, metavar="B",
                   help="dispersion ratio b (eq1)")
    q.add_argument("--gamma0", type=float, default=None,
                   help="gamma of the starting state (default: line 7 + 0.012; 1.8 at omega=1)")
    q.add_argument("--radius", type=float, default=60.0, help="radial domain [0, R]")
    q.add_argument("--n", type=int, default=1200, help="radial cells (h = R/n)")
    q.add_argument("--every", type=int, default=1,
                   help="eigenvalues at every N-th point (0: none)")
    q.add_argument("-o", "--output", default="superoscillon_branch.nc",
                   help="output netCDF file")
    q.set_defaults(func=_run_branch)  # fmt: skip


#: Largest radial grid accepted by ``superoscillon-branch`` (cells).
MAX_RADIAL_CELLS = 20000
#: Largest radial cell radius/n of ``superoscillon-branch`` (the default is 0.05).
MAX_RADIAL_STEP = 1.0


def _run_branch(args: argparse.Namespace) -> int:
    import numpy as np

    from pglsolver.theory import TheoryError
    from pglsolver.theory.interface import line7
    from pglsolver.theory.superoscillon_branch import (
        branch_dataset,
        branch_spectrum,
        superoscillon_branch,
        write_branch,
    )

    for name in ("so_omega", "so_b", "radius"):
        finite(name.removeprefix("so_"), getattr(args, name))
    if args.radius <= 0:
        raise TheoryError(f"radius={args.radius!r}: must be positive")
    if not 16 <= args.n <= MAX_RADIAL_CELLS:
        raise TheoryError(f"n={args.n!r}: must be between 16 and {MAX_RADIAL_CELLS}")
    if args.radius / args.n > MAX_RADIAL_STEP:  # a core O(1) wide needs cells below 1
        raise TheoryError(
            f"radius={args.radius!r}: gives the radial cell radius/n = {args.radius / args.n:.3g}, "
            f"more than the limit {MAX_RADIAL_STEP:g} (a super-oscillon's core is O(1) wide); "
            "give a smaller --radius or a larger --n"
        )
    if args.every < 0:
        raise TheoryError(f"every={args.every!r}: must be >= 0")
    output_file(args.output, "output", (".nc",))
    t0 = time.perf_counter()
    g7 = float(np.ravel(line7(args.so_omega, args.so_b))[0])
    gamma0 = args.gamma0
    if gamma0 is None:
        if not np.isfinite(g7):  # line 7 needs an interface of the flat states at (omega, b)
            raise TheoryError(f"b={args.so_b!r}: line 7 does not exist at omega="
                              f"{args.so_omega!r}, b={args.so_b!r} (no interface found); "
                              "give --gamma0")  # fmt: skip
        gamma0 = g7 + 0.012
    finite("gamma0", gamma0)
    br = superoscillon_branch(args.so_omega, args.so_b, gamma0, radius=args.radius, n=args.n)
    if args.every:
        branch_spectrum(br, every=args.every)
    path = write_branch(branch_dataset(br, line7_gamma=g7), args.output)
    folds = ", ".join(f"{g:.6f} ({k})" for g, k in zip(br.fold_gamma, br.fold_kind, strict=True))
    log.info("wrote %s: %d points, folds at gamma = %s; line 7 at %.6f (%.1f s)", path,
             br.gamma.size, folds or "none", g7, time.perf_counter() - t0)  # fmt: skip
    return 0


def _check_range(args: argparse.Namespace) -> None:
    """``--omega start:stop:count`` with a count within the limit (before any allocation)."""
    parts = str(args.omega).split(":")
    if len(parts) == 3:
        for what, text in (("start", parts[0]), ("stop", parts[1])):
            try:
                value = float(text)
            except ValueError:
                return  # parse_range names the problem
            finite(f"--omega {what}", value)
        try:
            count = float(parts[2])
        except ValueError:
            return  # parse_range names the problem
        size("omega", args.omega, count, MAX_SAMPLES, args)


def _run_lines(args: argparse.Namespace) -> int:
    from pglsolver.theory import TheoryError
    from pglsolver.theory.lines import parse_range, write_phase_lines

    _check_range(args)
    output_file(args.output, "output", (".nc",), force=args.force)
    omega = parse_range(args.omega)
    try:
        lines = tuple(int(x) for x in str(args.lines).split(",") if x.strip())
    except ValueError as exc:
        raise TheoryError(f"lines={args.lines!r}: expected comma-separated integers") from exc
    t0 = time.perf_counter()
    ds = phase_lines_with_progress(omega, args.b, lines)
    path = write_phase_lines(ds, args.output)
    log.info("wrote %s (%d lines x %d omega) in %.1f s", path, len(lines), omega.size,
             time.perf_counter() - t0)  # fmt: skip
    return 0


#: Line 7 is solved in about this many chunks of omega (one progress update each).
LINE7_CHUNKS = 10


def phase_lines_with_progress(omega: np.ndarray, b: float, lines: tuple[int, ...]) -> xr.Dataset:
    """:func:`pglsolver.theory.lines.phase_lines`, with line 7 (one interface BVP search per
    omega, ~0.2 s each) solved in chunks of omega and progress shown after each: a tqdm bar on
    a terminal, a log line otherwise. Each chunk's first omega starts line 7's search afresh
    (its global scan) instead of continuing from the previous omega's root."""
    import numpy as np
    import xarray as xr

    from pglsolver.theory.lines import phase_lines

    if 7 not in lines or np.size(omega) < 2:
        return phase_lines(omega, b, lines=lines)
    others = tuple(ln for ln in lines if ln != 7)
    parts = []
    if others:
        parts.append(phase_lines(omega, b, lines=others))
    parts.append(_line7_progress(np.asarray(omega, dtype=float), b))
    return xr.concat(parts, dim="line").sel(line=list(lines))


def _line7_progress(omega: np.ndarray, b: float) -> xr.Dataset:
    """Line 7 alone (the Dataset of ``phase_lines(omega, b, lines=(7,))``) chunk by chunk."""
    import numpy as np
    import xarray as xr

    from pglsolver.theory.lines import phase_lines

    chunks = np.array_split(np.arange(omega.size), min(LINE7_CHUNKS, omega.size))
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=omega.size, desc="line 7", unit="omega", leave=False)
    t0, done, pieces = time.perf_counter(), 0, []
    for idx in chunks:
        pieces.append(phase_lines(omega[idx], b, lines=(7,)))
        done += idx.size
        if bar is not None:
            bar.update(idx.size)
        else:
            log.info("line 7: %d/%d omega values (%.1f s)", done, omega.size,
                     time.perf_counter() - t0)  # fmt: skip
    if bar is not None:
        bar.close()
    return xr.concat(pieces, dim="omega")


def _run_interface(args: argparse.Namespace) -> int:
    from pglsolver.theory.interface import drift, interface_fd, surface_tension

    for name in ("i_omega", "i_gamma", "i_b"):
        finite(name[2:], getattr(args, name))
    if args.plot:
        output_file(args.plot, "plot", (".png", ".pdf", ".svg"))
    iface = interface_fd(args.i_omega, args.i_gamma, args.i_b)
    sigma = surface_tension(iface)
    d = drift(iface)
    print(f"omega={iface.omega:g} gamma={iface.gamma:g} b={iface.b:g} s={iface.s:.6f}")
    print(f"sigma={sigma:.6f}")
    print(f"alpha={d.alpha:.6f}")
    print(f"Phi0={d.Phi0:.6f}  (rad, psi frame of eq_11; rotated frame: {d.Phi0_rotated:.6f})")
    if args.plot:
        _plot(iface, args.plot, sigma)
        print(f"plot written to {args.plot}")
    return 0


def _plot(iface, path: str, sigma: float | None = None) -> None:
    """Profile and transverse spectrum, unstable band shaded (pglsolver.figures.interface)."""
    import matplotlib

    matplotlib.use("Agg")
    from pglsolver.figures.interface import interface_figure

    interface_figure(iface, path, sigma=sigma)
