"""``pgl run``: one solver run from flags or a YAML file, written to a netCDF run file."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from pglsolver.cli.checks import (
    add_allow_large,
    add_force,
    disk_room,
    finite,
    input_file,
    output_file,
    size,
)
from pglsolver.errors import ParameterError
from pglsolver.io import read_yaml_mapping
from pglsolver.numerics._fft import PLANNERS, PRECISIONS
from pglsolver.numerics.kernels import ENV as KERNELS_ENV
from pglsolver.numerics.kernels import KERNELS
from pglsolver.numerics.models import MODELS, W_NORMS
from pglsolver.numerics.params import INIT_KINDS, InitSpec, Numerics, RunSpec
from pglsolver.numerics.solver import run
from pglsolver.numerics.steppers import DEFAULT_STEPPER, SCHEMES
from pglsolver.study.limits import MAX_MESH_POINTS, run_sizes

_STEPPER_HELP = "; ".join(f"{s.name}: order {s.order}, {s.citation}" for s in SCHEMES.values())

#: (flag, key, type, help). Every RunSpec key has a flag; the key is the YAML name too.
FLAGS: list[tuple[str, str, type, str]] = [
    ("--model", "model", str, f"equation: {', '.join(MODELS)} (default pgle)"),
    (
        "--omega",
        "omega",
        float,
        "REQUIRED (pgle, density): frequency detuning omega, the term i omega psi of the "
        "parametric Ginzburg-Landau equation d_t psi = gamma psi* - (1 - i omega) psi + (1 + i b) "
        "lap psi - |psi|^2 psi (paper label eq1)",
    ),
    (
        "--gamma",
        "gamma",
        float,
        "REQUIRED (pgle, density): forcing amplitude gamma, the term gamma psi* (gamma0 with "
        "the non-local term)",
    ),
    (
        "--b",
        "b",
        float,
        "REQUIRED (pgle, density): dispersion/diffusion ratio b, the term (1 + i b) lap psi",
    ),
    (
        "--q",
        "q",
        float,
        "amplitude q of the added subharmonic forcing q exp(i Phi) (paper label eq_11; default 0)",
    ),
    (
        "--Phi",
        "Phi",
        float,
        "phase Phi of the subharmonic forcing q exp(i Phi), in radians, in the frame of psi "
        "(default 0)",
    ),
    (
        "--eps",
        "eps",
        float,
        "amplitude epsilon of the non-local coupling w = (epsilon/S) int exp(-|r-r'|^2/r0^2) "
        "|grad psi|^2 dr' (paper label w; default 0: off)",
    ),
    ("--r0", "r0", float, "range r0 of the non-local coupling w (default 40)"),
    ("--w-norm", "w_norm", str, f"non-local normalisation: {', '.join(W_NORMS)} (default area)"),
    (
        "--delta",
        "delta",
        float,
        "REQUIRED (sh): coefficient delta of the Swift-Hohenberg equation d_t A = A - A^3 - "
        "delta lap A - lap^2 A (paper label sh1)",
    ),
    (
        "--zeta",
        "zeta",
        float,
        "REQUIRED (density): transport coefficient zeta of the layer thickness, d_t rho = "
        "zeta div(rho grad |psi|^2) + beta lap rho (paper label eq0b)",
    ),
    ("--beta", "beta", float, "REQUIRED (density): diffusion beta of the layer thickness rho"),
    ("--rho0", "rho0", float, "density model mean thickness rho0 (default 0)"),
    ("--L", "L", float, "REQUIRED (or --Lx and --Ly): side of the square periodic box"),
    ("--Lx", "Lx", float, "box side along x"),
    ("--Ly", "Ly", float, "box side along y"),
    ("--N", "N", int, "REQUIRED (or --Nx and --Ny): mesh points per side, even, >= 8"),
    ("--Nx", "Nx", int, "mesh points along x"),
    ("--Ny", "Ny", int, "mesh points along y"),
    ("--dt", "dt", float, "REQUIRED: time step"),
    ("--t-end", "t_end", float, "REQUIRED: final time (the cap with --label-every)"),
    (
        "--stepper",
        "stepper",
        str,
        f"time stepper: {', '.join(SCHEMES)} (default {DEFAULT_STEPPER}; {_STEPPER_HELP})",
    ),
    (
        "--precision",
        "precision",
        str,
        f"dtype of the fields while stepping: {', '.join(PRECISIONS)} (default "
        f"{Numerics.precision}; float32 uses single-precision FFTW)",
    ),
    (
        "--kernels",
        "kernels",
        str,
        f"pointwise work: {', '.join(KERNELS)} (default {Numerics.kernels}: compiled with numba "
        f"where installed, unless {KERNELS_ENV}=numpy; equal to round-off)",
    ),
    ("--diag-every", "diag_every", float, "time between diagnostics samples (default 1)"),
    ("--steady-tol", "steady_tol", float, "stop once ||d_t psi||/||psi|| < tol (default: off)"),
    (
        "--steady-window",
        "steady_window",
        float,
        f"time the rate must stay below tol (default {Numerics.steady_window:g})",
    ),
    (
        "--label-every",
        "label_every",
        float,
        "label-stability stop: classify every T time units and stop once the label settled; "
        "t_end stays the cap, status provisional if reached first (default off)",
    ),
    ("--label-window", "label_window", float, "least time the label must hold (default 50)"),
    (
        "--label-window-factor",
        "label_window_factor",
        float,
        "the label must hold this many linear time scales 1/|sigma| too (default 10)",
    ),
    ("--label-tol", "label_tol", float, "allowed spread of the deciding features (default 0.1)"),
    ("--snapshot-every", "snapshot_every", float, "time between stored snapshots (default off)"),
    ("--checkpoint-every", "checkpoint_every", float, "time between checkpoints (default off)"),
    ("--max-amplitude", "max_amplitude", float, "blow-up bound on |psi| (default 1e3)"),
    ("--threads", "threads", int, "FFTW threads (default 1)"),
    (
        "--planner",
        "planner",
        str,
        f"FFTW planning: {', '.join(PLANNERS)} (default {Numerics.planner}: reproducible)",
    ),
    ("--init", "init", str, f"initial state: {', '.join(INIT_KINDS)} or a run file to continue"),
    ("--seed", "seed", int, f"seed of the initial noise (default {InitSpec.seed}, as a study)"),
    ("--noise", "noise", float, f"amplitude of the initial noise (default {InitSpec.noise:g})"),
    (
        "--perturb",
        "perturb",
        float,
        "amplitude of that seeded noise added to a continued --init file "
        f"(default {InitSpec.perturb:g}: an exact continuation)",
    ),
    ("--sign", "sign", int, "which flat state, 1 or -1 (default 1)"),
    ("--radius", "radius", float, "spot radius for --init spot (default 10)"),
    ("--hex-k", "hex_k", float, "hexagon wavenumber for --init hexagons (default: fastest)"),
]


def _model_flags() -> list[tuple[str, str, type, str]]:
    """A flag for every coefficient of a registered model that :data:`FLAGS` does not name
    (a model added with its registry line alone), typed by its dataclass field."""
    have = {key for _, key, _, _ in FLAGS}
    types = {"float": float, "int": int, "str": str}
    out = []
    for model in MODELS.values():
        for f in dataclasses.fields(model.params_class):
            if f.name not in have:
                have.add(f.name)
                typ = types.get(str(f.type), str)
                what = f"coefficient {f.name} of model {model.name}"
                out.append((f"--{f.name}", f.name, typ, what))
    return out


FLAGS += _model_flags()


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``pgl run``."""
    p = subparsers.add_parser(
        "run",
        help="solve one parameter point and write a run file",
        description="Solve the parametric Ginzburg-Landau equation (--model pgle; or the "
        "Swift-Hohenberg equation, sh, or psi coupled to the layer thickness, density) once. "
        "Every parameter is a flag; --config reads them from a YAML mapping with the same names "
        "(flags win over the file). Flags marked REQUIRED must be given, as flags or in "
        "--config: --omega --gamma --b --L --N --dt --t-end and -o for the default model "
        "(--zeta --beta too for density; --delta and no --omega/--gamma/--b for sh).",
    )
    p.add_argument(
        "--config",
        type=Path,
        help="YAML file of parameters (keys as flag names with underscores, e.g. t_end)",
    )
    for flag, key, typ, help_ in FLAGS:
        p.add_argument(flag, dest=key, type=typ, default=None, help=help_)
    p.add_argument(
        "-o", "--output", type=Path, required=True, help="REQUIRED: run file to write (.nc)"
    )
    p.add_argument("--checkpoint", type=Path, help="checkpoint file (resumed from if present)")
    p.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar (default: only on a terminal)",
    )
    add_allow_large(p)
    add_force(p)
    p.set_defaults(func=main)


def check_inputs(args: argparse.Namespace, params: dict) -> RunSpec:
    """Every input of ``pgl run`` checked before the solve starts: finite numbers, the mesh
    size (``--allow-large``), the output and checkpoint paths, an init file's kind."""
    types = {key: typ for _, key, typ, _ in FLAGS}
    for key, value in params.items():
        typ = types.get(key) if value is not None else None
        if typ is int and (isinstance(value, bool) or not isinstance(value, int)):
            raise ParameterError(key, value, "must be an integer")
        if typ is float and (isinstance(value, bool) or not isinstance(value, (int, float))):
            raise ParameterError(key, value, "must be a number")
        if isinstance(value, float):
            finite(key, value)
    spec = RunSpec.from_dict(params)
    d = spec.domain
    size("N", params.get("N", f"{d.Nx}x{d.Ny}"), d.Nx * d.Ny, MAX_MESH_POINTS, args)
    for key, value, n, limit in run_sizes(spec):  # steps and snapshot memory
        size(f"--{key.replace('_', '-')}", value, n, limit, args)
    init = ("--init", spec.init.kind if spec.init.is_file else None)
    output_file(args.output, "output", (".nc",), force=bool(getattr(args, "force", False)),
                inputs=(init, ("--checkpoint", args.checkpoint)))  # fmt: skip
    fields = len(MODELS[spec.model].file_fields)  # the final fields at least, uncompressed
    disk_room(args.output, fields * d.Nx * d.Ny * 8)
    if args.checkpoint is not None:
        output_file(args.checkpoint, "checkpoint", (".nc",), inputs=(init,))
        if Path(args.checkpoint).resolve() == Path(args.output).resolve():
            raise ParameterError("checkpoint", str(args.checkpoint), "is the output file too; "
                                 "give another file")  # fmt: skip
    if spec.init.is_file:
        input_file(spec.init.kind, "init", "run", "psi")
    return spec


def main(args: argparse.Namespace) -> int:
    """Run and print a one-line summary."""
    params = read_yaml_mapping(args.config, "config") if args.config else {}
    params.update(
        {key: getattr(args, key) for _, key, _, _ in FLAGS if getattr(args, key) is not None}
    )
    spec = check_inputs(args, params)
    trackers = []
    if spec.numerics.label_every is not None:
        # the classifier (and scipy) only for the label-stability stop: start-up of the rest
        from pglsolver.analysis.convergence import trackers_for

        trackers = trackers_for(spec)
    ds = run(
        spec, out=args.output, checkpoint=args.checkpoint, progress=args.progress, trackers=trackers
    )
    a = ds.attrs
    pars = " ".join(f"{k}={v:g}" for k, v in vars(spec.params).items() if isinstance(v, float))
    print(
        f"{args.output}: {spec.model} {pars} mesh={spec.domain.Nx}x{spec.domain.Ny} "
        f"{spec.numerics.stepper} {spec.numerics.precision} dt={spec.numerics.dt:g} "
        f"t={a['t_reached']:g} "
        f"status={a['status']} <|psi|^2>={float(ds['mean_abs2'][-1]):.4g} "
        f"wall={a['wall_time']:.2f}s"
    )
    return 0
