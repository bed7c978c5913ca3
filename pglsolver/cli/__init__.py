"""The ``pgl`` command line: one module per subcommand, each with ``add_parser(subparsers)``.

:mod:`pglsolver.cli.job` is not a subcommand: it is the entry point the workflow's rules run.
Inputs are checked before work starts (:mod:`pglsolver.cli.checks`); :func:`main` is the one
place that turns every expected exception into one line on stderr and exit code 2
(``--verbose`` adds the traceback).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import re
import sys

from pglsolver import __version__
from pglsolver.errors import PglError

#: Subcommand modules inside this package, in the order ``pgl --help`` lists them.
SUBCOMMANDS = [
    "run", "merge", "query", "plot", "explore", "show", "theory", "classify", "drift", "refine",
    "retry",
]  # fmt: skip

#: Exit codes: bad input or an expected failure (one line on stderr), interrupted by Ctrl-C.
EXIT_ERROR = 2
EXIT_INTERRUPTED = 130

_UNITS = (
    "Quantities are in the dimensionless units of eq1, the parametric Ginzburg-Landau equation "
    "d_t psi = gamma psi* - (1 - i omega) psi + (1 + i b) lap psi - |psi|^2 psi (lengths, "
    "times, rates in model units; "
    "angles in radians); wall times in seconds."
)


#: reST in a docstring used as help: a role (:func:`x`) and literal text (``x``).
_REST = re.compile(r":(?:func|mod|class|data|meth|attr|obj):`~?([^`]*)`|``([^`]*)``")


def plain_text(text: str) -> str:
    """``text`` without reST markup: ``:func:`x``` and ````x```` become ``x``."""
    return _REST.sub(lambda m: m.group(1) if m.group(1) is not None else m.group(2), text)


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Help that shows each option's default (unless it is None/False or the text says it), in
    plain text (docstrings used as descriptions lose their reST markup)."""

    def _format_text(self, text: str) -> str:
        return super()._format_text(plain_text(text))

    def _expand_help(self, action: argparse.Action) -> str:
        return plain_text(super()._expand_help(action))

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        default = action.default
        if (
            "default" in text
            or default in (None, False, argparse.SUPPRESS)
            or not action.option_strings
            or action.nargs == 0
        ):
            return text
        return f"{text} (default: %(default)s)"


class _OneLineParser(argparse.ArgumentParser):
    """A parser whose errors (an unknown flag, a missing or malformed value) are one line
    ``pgl COMMAND: error: ...`` on stderr and exit code 2, as every other bad input."""

    def error(self, message: str):  # type: ignore[override]
        text = " ".join(message.split())
        self.exit(EXIT_ERROR, f"{self.prog}: error: {text} (see {self.prog} --help)\n")


class _Parser(_OneLineParser):
    """Subcommand parser: :class:`HelpFormatter` and the units note under every ``--help``."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        kwargs.setdefault("epilog", _UNITS)
        super().__init__(*args, **kwargs)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The top-level parser with every subcommand registered (``only``: just that one, so
    ``pgl run`` does not import the classifier's and the figures' modules to parse its line)."""
    parser = _OneLineParser(
        prog="pgl",
        description="Parametric Ginzburg-Landau parameter studies (pglsolver).",
        formatter_class=HelpFormatter,
        epilog="Bad input or a failed step prints one line 'pgl COMMAND: error: ...' on stderr "
        "and exits 2.",
    )
    parser.add_argument("--version", action="version", version=f"pglsolver {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log at DEBUG level")
    sub = parser.add_subparsers(
        dest="command", required=True, metavar="COMMAND", parser_class=_Parser
    )
    for name in SUBCOMMANDS if only is None else [only]:
        importlib.import_module(f"pglsolver.cli.{name}").add_parser(sub)
    parser.subcommands = sub.choices  # name -> parser, for errors found after parsing
    return parser


def error_line(exc: BaseException) -> str:
    """The one-line message of an expected exception (None: not an expected one)."""
    if isinstance(exc, PglError):
        return str(exc)
    if isinstance(exc, MemoryError):
        return "out of memory (a smaller mesh or grid, or fewer samples, would fit)"
    if isinstance(exc, OSError):
        where = f"{exc.filename}: " if exc.filename else ""
        return f"{where}{exc.strerror or exc}"
    text = " ".join(str(exc).split())
    if isinstance(exc, RuntimeError) and text.startswith("NetCDF:"):
        return f"corrupt or unreadable netCDF data ({text})"
    if isinstance(exc, (ValueError, TypeError, KeyError)):
        return f"invalid input: {text or type(exc).__name__}"
    return ""


def _quiet_broken_pipe() -> None:
    """The reader of stdout went away (``| head``): stop quietly, without a traceback at exit."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``pgl``; returns the exit code (2 for bad input or an expected failure)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    first = next((a for a in argv if not a.startswith("-")), None)
    parser = build_parser(first if first in SUBCOMMANDS else None)
    try:
        args, extra = parser.parse_known_args(argv)
        if extra:  # named by the subcommand that was given them, in one line
            parser.subcommands[args.command].error(f"unrecognized arguments: {' '.join(extra)}")
    except SystemExit as exc:  # --help and --version exit 0 as argparse does
        if exc.code == EXIT_ERROR:  # the one line is printed (_OneLineParser.error)
            return EXIT_ERROR
        raise
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO,
        format="%(asctime)s %(name)s %(levelname)s: %(message)s",
    )
    try:
        code = int(args.func(args) or 0)
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        _quiet_broken_pipe()
        return 0
    except KeyboardInterrupt:
        print(f"pgl {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:
        line = error_line(exc)
        if not line:
            raise
        if args.verbose:
            logging.getLogger("pglsolver.cli").exception("details")
        print(f"pgl {args.command}: error: {line}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
