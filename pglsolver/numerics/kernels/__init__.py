"""Which implementation of the steppers' pointwise work runs: numpy passes or fused compiled loops.

The pointwise work of a step (the nonlinear flows and N(X) of the models, the 2×2 propagator
products and ETDRK4's stage combinations) has two implementations with the same arithmetic:

- ``numpy``: the reference, a few numpy passes per product in cache-sized row chunks
  (:class:`pglsolver.numerics.operators.BlockOperator` and the models' methods). Its float64
  results are those of every release before the compiled kernels, bit for bit.
- ``numba``: the same operations, in the same order, as single compiled passes
  (:mod:`pglsolver.numerics.kernels._compiled`, ``numba.njit(cache=True)``), which read each
  operand once. They agree with the reference to round-off (tests/numerics/test_kernels.py).

``Numerics.kernels`` (``pgl run --kernels``, a study's ``numerics.kernels``) picks one: ``auto``
(the default) takes numba where it is importable and the mesh has at least
:data:`AUTO_MIN_POINTS` points (on smaller meshes a step costs about the same either way and
loading numba, ~0.8 s a process, would not pay), unless the environment variable
``PGLSOLVER_KERNELS`` says ``numpy`` (or ``numba``); ``numpy`` and ``numba`` force one. numba
is imported only when the compiled path is used, and its machine code is cached on disk
(:func:`cache_dir`): only the first run on a machine compiles.
"""

from __future__ import annotations

import contextlib
import importlib.util
import logging
import os
import sys
import tempfile
from pathlib import Path
from types import ModuleType

from pglsolver.errors import ParameterError

log = logging.getLogger(__name__)

#: the values of ``Numerics.kernels``
KERNELS = ("auto", "numpy", "numba")
#: environment variable that decides what ``auto`` means (``numpy`` forces the reference path)
ENV = "PGLSOLVER_KERNELS"
#: ``auto`` compiles only meshes of at least this many points (N = 128 in 2-D): below, the
#: numpy passes work in cache and the compiled ones save less per step than numba's load
#: costs a process (benchmarks/bench_solver.py, docs/performance.md)
AUTO_MIN_POINTS = 128 * 128


def available() -> bool:
    """Whether numba is installed (found without importing it: that takes ~0.4 s)."""
    try:
        return importlib.util.find_spec("numba") is not None
    except (ImportError, ValueError):  # a module masked in sys.modules has no spec
        return False


def resolve(requested: str = "auto", points: int | None = None) -> str:
    """The implementation that runs for ``requested`` (one of :data:`KERNELS`) on a mesh of
    ``points`` grid points (None: any): ``numpy`` or ``numba``. ``auto`` reads :data:`ENV`
    (unset or ``auto``: numba where installed and ``points`` ≥ :data:`AUTO_MIN_POINTS`); asking
    for ``numba`` where it is not installed raises :class:`ParameterError` naming ``kernels``."""
    if requested not in KERNELS:
        raise ParameterError("kernels", requested, f"must be one of {', '.join(KERNELS)}")
    choice = requested
    if choice == "auto":
        choice = os.environ.get(ENV, "auto").strip().lower() or "auto"
        if choice not in KERNELS:
            raise ParameterError(ENV, choice, f"must be one of {', '.join(KERNELS)}")
    if choice == "auto":
        small = points is not None and points < AUTO_MIN_POINTS
        return "numba" if available() and not small else "numpy"
    if choice == "numba" and not available():
        raise ParameterError(
            "kernels", requested, "asks for numba, which is not installed (pip install numba)"
        )
    return choice


def _writable(path: Path) -> bool:
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(path, os.W_OK | os.X_OK)


def cache_dir() -> Path:
    """Where numba keeps the compiled kernels: ``NUMBA_CACHE_DIR`` if set; else the package's
    own ``__pycache__`` (numba's default) where it is writable; else ``$XDG_CACHE_HOME`` or
    ``~/.cache`` ``/pglsolver/numba``; else a per-user folder of the temporary directory (an
    installed package in a read-only site-packages, a cluster job without a home)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    own = Path(__file__).resolve().parent / "__pycache__"
    if _writable(own):
        return own
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    user = Path(base) / "pglsolver" / "numba"
    if _writable(user):
        return user
    return Path(tempfile.gettempdir()) / f"pglsolver-numba-{os.getuid()}"


_COMPILED: ModuleType | None = None


def compiled() -> ModuleType:
    """The compiled kernels (:mod:`._compiled`), importing numba on the first call; the cache
    folder (:func:`cache_dir`) is set before numba reads its configuration."""
    global _COMPILED
    if _COMPILED is None:
        where = cache_dir()
        if where != Path(__file__).resolve().parent / "__pycache__":
            os.environ.setdefault("NUMBA_CACHE_DIR", str(where))
            if "numba" in sys.modules:  # imported by someone else: its config is already read
                sys.modules["numba"].config.CACHE_DIR = str(where)
        module = importlib.import_module("pglsolver.numerics.kernels._compiled")
        for obj in vars(module).values():
            if getattr(obj, "_cache", None) is not None and hasattr(obj, "py_func"):
                _tolerate_bad_cache(obj._cache, obj.py_func.__name__)
        _COMPILED = module
    return _COMPILED


def _tolerate_bad_cache(cache: object, name: str) -> None:
    """Make a kernel's on-disk cache (numba's FunctionCache) skip a file it cannot read: a
    truncated or corrupt index or data file (a full disk, a killed writer, another numba)
    would otherwise fail every run of the kernel until the cache is deleted by hand. The bad
    index is removed and the kernel compiled (and cached) again, with a warning."""
    load, save = cache.load_overload, cache.save_overload  # type: ignore[attr-defined]

    def forget(exc: BaseException) -> None:
        index = Path(cache._cache_file._index_path)  # type: ignore[attr-defined]
        log.warning("numba's cache of kernel %s is unreadable (%s: %s): removed %s, the kernel "
                    "is compiled again", name, type(exc).__name__, exc, index)  # fmt: skip
        with contextlib.suppress(OSError):
            index.unlink()

    def load_overload(sig: object, target_context: object) -> object:
        try:
            return load(sig, target_context)
        except Exception as exc:  # numba raises what unpickling raises
            forget(exc)
            return None

    def save_overload(sig: object, data: object) -> None:
        try:
            save(sig, data)
        except Exception as exc:  # the index it merges into is unreadable
            forget(exc)
            with contextlib.suppress(Exception):
                save(sig, data)

    cache.load_overload = load_overload  # type: ignore[attr-defined]
    cache.save_overload = save_overload  # type: ignore[attr-defined]


def load(requested: str = "auto", points: int | None = None) -> ModuleType | None:
    """The compiled kernels when ``requested`` resolves to numba on a mesh of ``points``
    (:func:`resolve`), else None
    (the numpy reference). A numba that is installed but fails to import (a broken install, a
    numpy it does not support) falls back to numpy under ``auto`` with a warning, and raises
    :class:`ParameterError` naming ``kernels`` when numba was asked for."""
    if resolve(requested, points) == "numpy":
        return None
    try:
        return compiled()
    except ImportError as exc:
        if requested == "numba":
            raise ParameterError("kernels", requested, f"numba fails to import: {exc}") from None
        log.warning("numba fails to import (%s): using the numpy kernels", exc)
        return None
