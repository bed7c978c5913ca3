"""A toy study kind, declared outside the package: every study named ``toy*`` also writes
``toy_count.txt``, the number of its solved points, drawn from the cube by :func:`draw`.

Its declaration (:data:`TOY_KIND`) and its draw function are all it takes; the test
(test_kinds.py) registers it and runs it through the workflow and ``pgl plot``.
"""

from __future__ import annotations

from pglsolver.study.kinds import FigureJob, StudyKind


def draw(cube, theory, outputs, *, inputs=None, dpi=150):
    """toy_count.txt: the cube's solved points and the theory files it was given."""
    import xarray as xr

    from pglsolver.io import Status, write_text_atomic

    with xr.open_dataset(cube, engine="netcdf4") as ds:
        solved = int((ds["status"].values != Status.NOT_RUN.flag).sum())
    write_text_atomic(f"{solved} {len(theory or [])}\n", outputs["txt"])


TOY_KIND = StudyKind(
    "toy",
    "a study named toy*: counts its solved points",
    of_config=lambda config: str(config["study"]).startswith("toy"),
    of_cube=lambda ds: str(ds.attrs.get("study", "")).startswith("toy"),
    figures=(FigureJob("toy_count", {"txt": "toy_count.txt"}, "toy_kind:draw"),),
)
