"""``pgl run``: one solver run from flags or a YAML file, written to a netCDF run file."""

from __future__ import annotations

import argparse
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
from pglsolver.errors import MissingKeys, ParameterError
from pglsolver.io import read_yaml_mapping
from pglsolver.numerics.models import MODELS
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.study.commands import flag_of, missing_flags, required_flags, run_flags
from pglsolver.study.limits import MAX_MESH_POINTS, run_sizes


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``pgl run``."""
    p = subparsers.add_parser(
        "run",
        help="solve one parameter point and write a run file",
        description="Solve the parametric Ginzburg-Landau equation (--model pgle; or the "
        "Swift-Hohenberg equation, sh, or psi coupled to the layer thickness, density) once. "
        "Every parameter is a flag; --config reads them from a YAML mapping with the same names "
        "(flags win over the file). Flags marked REQUIRED must be given, as flags or in "
        f"--config: {required_flags()}; and --L --N --dt --t-end -o for every model.",
    )
    p.add_argument(
        "--config",
        type=Path,
        help="YAML file of parameters (keys as flag names with underscores, e.g. t_end)",
    )
    for flag in run_flags():
        p.add_argument(flag.flag, dest=flag.key, type=flag.type, default=None, help=flag.help)
    p.add_argument("-o", "--output", type=Path, help="REQUIRED: run file to write (.nc)")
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
    """Every input of ``pgl run`` checked before the solve starts: every required flag given
    (all the missing ones named at once), finite numbers, the mesh size (``--allow-large``),
    the output and checkpoint paths, an init file's kind."""
    missing = missing_flags(params) + ["-o"] * (args.output is None)
    if missing:
        raise MissingKeys(missing, "required, not given (as flags, or keys of --config)")
    types = {f.key: f.type for f in run_flags()}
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
        size(flag_of(key), value, n, limit, args)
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
    given = {f.key: getattr(args, f.key) for f in run_flags()}
    params.update({key: value for key, value in given.items() if value is not None})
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
