"""Size limits checked before any work starts, and the explicit override for the brave.

One home for the bounds the CLI and the study config apply: mesh points, time steps and
snapshot memory of one run, points of a study, values of one axis, samples of a theory curve
(and of line 7). Above a bound the input is refused with
:class:`~pglsolver.errors.SizeLimitError` naming the field, the value and the override
(``--allow-large`` on the command line, ``allow_large: true`` in a study config).
"""

from __future__ import annotations

from pglsolver.errors import SizeLimitError

#: Nx · Ny of one run: 1024² needs ~0.5 GB for ETDRK4's arrays; 32768² would need ~300 GB.
MAX_MESH_POINTS = 1024 * 1024
#: Points of one study (jobs, run directories): a 300 × 300 grid takes minutes to plan.
MAX_GRID_POINTS = 10_000
#: Values of one grid axis or samples of one theory curve (memory of numpy.linspace).
MAX_SAMPLES = 100_000


def check_size(
    field: str, value: object, size: float, limit: float, *, allow_large: bool, override: str
) -> None:
    """Refuse ``size`` (of the input ``field`` = ``value``) above ``limit`` unless ``allow_large``.

    ``override`` names how to lift the limit in the caller's language (a flag or config key).
    """
    if size > limit and not allow_large:
        raise SizeLimitError(
            field, value, f"gives {_amount(field, size)}, more than the limit "
            f"{_amount(field, limit)}; {override} lifts it"
        )



def _amount(field: str, n: float) -> str:
    """A size as the message says it: bytes of snapshots in GB, steps as steps."""
    field = field.replace("-", "_")
    if field.endswith(("snapshot_every", "snapshot_times")):
        return f"{n / 1e9:.3g} GB of snapshots"
    if field.endswith(("t_end", "times")):
        return f"{n:.4g} time steps"
    if field.endswith("series_every"):
        return f"{n:.4g} series samples"
    return f"{n:.4g}"


#: Time steps of one run (t_end / dt): 10^7 steps of a 64² mesh take hours.
MAX_STEPS = 10_000_000
#: Memory of a run's snapshots (number · Nx · Ny · fields · 8 bytes), in bytes.
MAX_SNAPSHOT_BYTES = 2 * 1024**3
#: omega samples of line 7 (one interface boundary-value solve each).
MAX_LINE7_POINTS = 1000


#: The numerics rule's box L(b)/L_ref (pglsolver.study.numerics_rule) at most this many times
#: the validated box, or a fraction this small of it: beyond, near b ω_max = 1 where line 1's
#: onset wavenumber goes to 0, the mesh spacing L/N leaves the resolution validated at b_ref.
MAX_RULE_SCALE = 4.0
#: Bytes of one YAML file read (a study config, a fragment, a --config, the notes).
MAX_YAML_BYTES = 16 * 2**20
#: Nodes of one YAML document with its aliases expanded (a few aliases can name 10^9 nodes).
MAX_YAML_NODES = 1_000_000


def steps_sizes(
    t_end: float, dt: float, snapshot_every: float | None, cells: int, fields: int
) -> list[tuple[str, object, float, float]]:
    """(field, value, size, limit) of a run of ``t_end / dt`` steps on ``cells`` mesh points
    of ``fields`` fields: its steps (``t_end``) and its snapshots' memory (``snapshot_every``)."""
    out: list[tuple[str, object, float, float]] = [("t_end", t_end, t_end / dt, MAX_STEPS)]
    if snapshot_every is not None:
        n = t_end / snapshot_every + 1
        out.append(("snapshot_every", snapshot_every, n * cells * fields * 8, MAX_SNAPSHOT_BYTES))
    return out


def run_sizes(spec: object) -> list[tuple[str, object, float, float]]:
    """(field, value, size, limit) of every size of one run that can exhaust time or memory
    before it ends: its steps (``t_end``) and its snapshots' memory (``snapshot_every``).
    ``spec`` is a :class:`~pglsolver.numerics.params.RunSpec`."""
    from pglsolver.numerics.models import MODELS

    num, dom = spec.numerics, spec.domain  # type: ignore[attr-defined]
    fields = len(MODELS[spec.model].file_fields)  # type: ignore[attr-defined]
    return steps_sizes(num.t_end, num.dt, num.snapshot_every, dom.Nx * dom.Ny, fields)


def sequence_sizes(
    spec: object, times: list[float], series_every: float | None
) -> list[tuple[str, object, float, float]]:
    """(field, value, size, limit) of a sequence (:mod:`pglsolver.study.sequence`): the steps
    of its run (``times``: the last snapshot time is its end), its snapshots' memory and the
    samples of its series (``series_every``)."""
    from pglsolver.numerics.models import MODELS

    num, dom = spec.numerics, spec.domain  # type: ignore[attr-defined]
    fields = len(MODELS[spec.model].file_fields)  # type: ignore[attr-defined]
    out: list[tuple[str, object, float, float]] = [
        ("times", max(times), num.t_end / num.dt, MAX_STEPS),
        ("snapshot_times", f"{len(times)} times", len(times) * dom.Nx * dom.Ny * fields * 8,
         MAX_SNAPSHOT_BYTES),
    ]  # fmt: skip
    if series_every is not None and series_every > 0:
        out.append(("series_every", series_every, num.t_end / series_every, MAX_SAMPLES))
    return out
