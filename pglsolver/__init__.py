"""pglsolver: parameter studies of the parametric Ginzburg-Landau equation (PGLE).

Blair, Aranson, Crabtree, Vinokur, Tsimring & Josserand, "High-acceleration patterns in
thin vibrated granular layers": eq1 and its relatives solved pseudo-spectrally, the paper's
theory, pattern classification and netCDF result cubes.
"""

from importlib import import_module
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("pglsolver")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0+unknown"

#: Bumped whenever a change alters the numbers a solve produces (steppers, models, defaults).
#: The workflow's solve rule takes it as a param, so a bump reruns solves and nothing else.
#: "2": run files carry stop_reason, t_start and the label history (label_time); a run
#: continued from a run file continues its clock; the label-stability stop. "3": the stop
#: waits while a shrinking minority phase would vanish before the cap; a continued sweep
#: point gets the seeded noise (``perturb``). "4": an interface start's stop also waits for the
#: walls' transverse modes (λ_max of eq16); a start that needs flat states where s ≤ 1 is
#: recorded ``not_applicable`` instead of ``failed``. "5": the stop also waits for a stationary
#: state: the coarsening measures' projected change to the cap within tolerance
#: (:data:`pglsolver.analysis.convergence.STATIONARY_STOP`).
NUMERICS_VERSION = "5"


#: Lazy top-level names (PEP 562): ``import pglsolver`` stays light (a job imports only what
#: its stage needs), ``pglsolver.run`` and friends import their module on first use.
_LAZY = {
    "open_cube": "pglsolver.cube.read",
    "RunSpec": "pglsolver.numerics.params",
    "run": "pglsolver.numerics.solver",
    "decode_flags": "pglsolver.analysis.patterns",
}


def __getattr__(name: str) -> object:
    """``pglsolver.open_cube``, ``pglsolver.RunSpec``, ``pglsolver.run``,
    ``pglsolver.decode_flags`` on first access."""
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'pglsolver' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])


__all__ = ["NUMERICS_VERSION", "RunSpec", "__version__", "decode_flags", "open_cube", "run"]
