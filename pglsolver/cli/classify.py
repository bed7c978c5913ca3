"""``pgl classify``: label the final pattern of run files, or evaluate the classifier."""

from __future__ import annotations

import argparse
import sys

from pglsolver.analysis.classify import ClassifierSettings, classify_file, label_path
from pglsolver.analysis.validation import PARTS, evaluate, evaluation_parts
from pglsolver.errors import RunFileError


def _print_label(label, out=None) -> None:
    out = sys.stdout if out is None else out  # looked up at call time (tests swap sys.stdout)
    print(f"pattern: {label.pattern}", file=out)
    print(f"confidence: {label.confidence:.3f}", file=out)
    if label.features.get("converged", 1.0) == 0.0:
        print("converged: no (status is not ok; label is provisional)", file=out)
    print(f"reason: {label.reason}", file=out)
    for k, v in label.features.items():
        print(f"  {k} = {v:.6g}", file=out)


#: What each part of the evaluation is (printed with its figures).
_PART_TITLES = {
    "held_out": "held-out solver runs (never used to set a threshold)",
    "tuning": "tuning solver runs (the thresholds were set on these)",
    "ambiguous": "ambiguous solver runs (roll/domain crossover above line 3; eye label is a"
                 " convention, not counted above)",
    "copies": "invariance copies of the held-out solver runs",
    "synthetic": "synthetic members, held-out seed 1",
}  # fmt: skip


def _evaluate(settings: ClassifierSettings, n_synthetic: int, copies: int) -> None:
    """Accuracy, per-class recall and confusion matrix of every part, each on its own."""
    parts = evaluation_parts(n_synthetic=n_synthetic, copies=copies)
    for i, part in enumerate(PARTS):
        if not parts[part]:
            continue
        ev = evaluate(parts[part], settings)
        if i:
            print()
        n = int(ev.matrix.sum())
        med = sorted(ev.confidence)[len(ev.confidence) // 2]
        print(f"[{part}] {_PART_TITLES[part]}")
        print(f"accuracy: {ev.accuracy:.4f} on {n} members (median confidence {med:.2f})")
        print(ev.table())
        for name, true, pred in ev.wrong:
            print(f"  wrong: {name}: {true} -> {pred}")


def _run(args: argparse.Namespace) -> int:
    overrides = {}
    for item in args.set or []:
        key, _, value = item.partition("=")
        overrides[key] = value
    try:
        settings = ClassifierSettings(**overrides)
    except ValueError as exc:
        raise RunFileError(f"--set: {exc}") from None
    if args.evaluate:
        _evaluate(settings, args.n_synthetic, args.copies)
        return 0
    if not args.files:
        raise RunFileError("give run files to classify, or --evaluate")
    if args.out and len(args.files) > 1:
        raise RunFileError("--out needs exactly one run file")
    from pglsolver.cli.checks import output_file

    for path in args.files:  # before any work: .nc files in existing, writable folders
        output_file(args.out or label_path(path), "--out", (".nc",), force=args.force,
                    inputs=(("FILE", path),))  # fmt: skip
    for i, path in enumerate(args.files):
        label = classify_file(path, out=args.out, settings=settings)
        if i:
            print()
        _print_label(label)
        print(f"label file: {args.out or label_path(path)}")
    return 0


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``pgl classify``."""
    p = subparsers.add_parser(
        "classify",
        help="label the final pattern of run files",
        description="Label the final pattern of run files (writes RUN.label.nc next to each).",
    )
    p.add_argument("files", nargs="*", help="run files or plain psi files (psi_re, psi_im on y, x)")
    p.add_argument("-o", "--out", help="label file (one run file only)")
    from pglsolver.cli.checks import add_force

    add_force(p)
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a ClassifierSettings threshold (repeatable)")  # fmt: skip
    p.add_argument(
        "--evaluate",
        action="store_true",
        help="print accuracy, recall per class and confusion matrix of each part"
        " of the validation set (held-out solver runs on their own)",
    )
    p.add_argument("--n-synthetic", type=int, default=10,
                   help="synthetic members per class in --evaluate (default 10)")  # fmt: skip
    p.add_argument(
        "--copies",
        type=int,
        default=6,
        help="invariance copies per held-out solver run in --evaluate (default 6)",
    )

    p.set_defaults(func=_run)
    return p
