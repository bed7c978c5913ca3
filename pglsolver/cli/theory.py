"""``pgl theory``: phase-diagram lines to netCDF; ``pgl theory interface``: sigma, alpha, Phi0."""

from __future__ import annotations

import argparse
import logging
import time

import numpy as np

log = logging.getLogger(__name__)


def add_parser(subparsers) -> None:
    """Register ``theory`` (and its ``interface`` sub-subcommand) on the ``pgl`` parser."""
    p = subparsers.add_parser(
        "theory",
        help="analytic phase-diagram lines 1-7 and interface properties",
        description="Write the phase-diagram lines 1-7 (Fig. phase) of the PGLE at given b to a "
        "CF netCDF file, or (subcommand 'interface') print sigma, alpha and Phi0 of the interface.",
    )
    p.add_argument("--b", type=float, default=4.0, help="dispersion ratio b (default 4)")
    p.add_argument(
        "--omega", default="0:3:121", help="omega values as start:stop:count (default 0:3:121)"
    )
    p.add_argument(
        "--lines", default="1,2,3,4,5,6,7", help="comma-separated line numbers (default all)"
    )
    p.add_argument("-o", "--output", default="lines.nc", help="output netCDF file")
    p.set_defaults(func=_run_lines)
    sub = p.add_subparsers(dest="theory_command", metavar="SUBCOMMAND")
    q = sub.add_parser(
        "interface",
        help="sigma, drift alpha and Phi0 of the flat interface",
        description="Solve the interface (int_s) and print its surface tension sigma (coef3) "
        "and drift susceptibility alpha and phase Phi0 (speed; Phi0 in the psi frame of eq_11).",
    )
    q.add_argument("--omega", dest="i_omega", type=float, required=True, metavar="OMEGA")
    q.add_argument("--gamma", dest="i_gamma", type=float, required=True, metavar="GAMMA")
    q.add_argument("--b", dest="i_b", type=float, default=4.0, metavar="B")
    q.add_argument("--plot", default=None, metavar="PNG", help="plot profile and spectrum here")
    q.set_defaults(func=_run_interface)


def _run_lines(args: argparse.Namespace) -> int:
    from pglsolver.theory import TheoryError
    from pglsolver.theory.lines import parse_range, phase_lines, write_phase_lines

    omega = parse_range(args.omega)
    try:
        lines = tuple(int(x) for x in str(args.lines).split(",") if x.strip())
    except ValueError as exc:
        raise TheoryError(f"lines={args.lines!r}: expected comma-separated integers") from exc
    t0 = time.perf_counter()
    ds = phase_lines(omega, args.b, lines=lines)
    path = write_phase_lines(ds, args.output)
    log.info("wrote %s (%d lines x %d omega) in %.1f s", path, len(lines), omega.size,
             time.perf_counter() - t0)  # fmt: skip
    return 0


def _run_interface(args: argparse.Namespace) -> int:
    from pglsolver.theory.interface import drift, interface_fd, surface_tension

    iface = interface_fd(args.i_omega, args.i_gamma, args.i_b)
    sigma = surface_tension(iface)
    d = drift(iface)
    print(f"omega={iface.omega:g} gamma={iface.gamma:g} b={iface.b:g} s={iface.s:.6f}")
    print(f"sigma={sigma:.6f}")
    print(f"alpha={d.alpha:.6f}")
    print(f"Phi0={d.Phi0:.6f}  (rad, psi frame of eq_11; rotated frame: {d.Phi0_rotated:.6f})")
    if args.plot:
        _plot(iface, args.plot)
        print(f"plot written to {args.plot}")
    return 0


def _plot(iface, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pglsolver.theory.interface import adjoint_mode, transverse_spectrum

    k = np.linspace(0.0, 1.0, 21)
    lam = transverse_spectrum(k, iface)
    ap, bp = adjoint_mode(iface)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(iface.x, iface.A, "-", label="A0")
    ax1.plot(iface.x, iface.B, "--", label="B0")
    scale = np.max(abs(iface.A)) / max(np.max(abs(ap)), np.max(abs(bp)))
    ax1.plot(iface.x, ap * scale, ":", label="A+ (scaled)")
    ax1.plot(iface.x, bp * scale, "-.", label="B+ (scaled)")
    ax1.set_xlim(-25, 25)
    ax1.set_xlabel("x")
    ax1.legend()
    ax1.set_title(f"interface, omega={iface.omega:g}, gamma={iface.gamma:g}, b={iface.b:g}")
    ax2.plot(k, lam)
    ax2.axhline(0, color="k", lw=0.5)
    ax2.set_xlabel("k")
    ax2.set_ylabel("lambda(k)")
    ax2.set_title("transverse spectrum (eq16, corrected)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
