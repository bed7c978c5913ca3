"""Modules imported on first use: a job does not pay for what it touches only at its end.

xarray (with pandas, ~0.3–0.6 s) is needed by a solve only to write its run file, after the
last step; :func:`lazy_import` makes ``xr.…`` import it at the first attribute access, so a run
starts stepping without it (``benchmarks/bench_solver.py`` measures the start-up).
"""

from __future__ import annotations

import importlib.util
import sys
from types import ModuleType


def lazy_import(name: str) -> ModuleType:
    """``name`` as a module that is executed on its first attribute access
    (:class:`importlib.util.LazyLoader`); the module itself where it is already imported."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.find_spec(name)
    if spec is None or spec.loader is None:
        raise ModuleNotFoundError(f"No module named {name!r}", name=name)
    loader = importlib.util.LazyLoader(spec.loader)
    spec.loader = loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    loader.exec_module(module)
    return module
