"""The figure jobs: what the workflow's plot stages and ``pgl plot`` draw from a cube.

Each opens its cube (and the study's theory files) without dask and calls
:mod:`pglsolver.figures`: the phase diagram, gallery, boundary table and explorer page of a
study (:func:`study_figures`), the hysteresis, drift and atlas figures.
"""

from __future__ import annotations

import functools
import logging
import os
from collections.abc import Mapping, Sequence

from pglsolver._lazy import lazy_import

log = logging.getLogger(__name__)

xr = lazy_import("xarray")  # imported on first use: a job opens its cube without dask


def _load(cube: str | os.PathLike) -> xr.Dataset:
    """A cube (or theory file) in memory, opened without dask (a job runs without it)."""
    with xr.open_dataset(cube, engine="netcdf4") as ds:
        return ds.load()


def load_cube(cube: str | os.PathLike) -> xr.Dataset:
    """:func:`_load` of a cube, with a warning when its numerics_version is not this
    pglsolver's (:func:`pglsolver.study.provenance.check_version`)."""
    from pglsolver.study.provenance import check_version

    ds = _load(cube)
    check_version(ds.attrs, str(cube))
    return ds


def theory_lines(theory: Sequence[str | os.PathLike] | None) -> dict[float, xr.Dataset] | None:
    """The study's theory files by b (None: none given, the figure computes its lines)."""
    if not theory:
        return None
    lines = {}
    for p in theory:
        t = _load(p)
        lines[float(t.attrs["b"])] = t
    return lines


def plot_hysteresis_file(
    cube: str | os.PathLike,
    out: str | os.PathLike,
    axis: str = "gamma",
    dpi: int = 150,
    theory: Sequence[str | os.PathLike] | None = None,
) -> None:
    """hysteresis.png of a hysteresis cube (:func:`pglsolver.figures.hysteresis_plot`), its
    theory lines from the study's theory files where given."""
    from pglsolver.figures import hysteresis_plot

    hysteresis_plot(load_cube(cube), out, axis=axis, dpi=dpi, theory=theory_lines(theory))


def plot_atlas_files(
    cube: str | os.PathLike,
    boundaries: str | os.PathLike,
    theory: Sequence[str | os.PathLike] | None,
    shift_png: str | os.PathLike,
    families_csv: str | os.PathLike,
    collapse_png: str | os.PathLike,
    overlap_csv: str | os.PathLike,
    dpi: int = 150,
) -> None:
    """The figures of a study over b (:mod:`pglsolver.figures.atlas`) from its cube and its
    boundary table: each boundary family against its theory line by b (figure and table) and
    the classes in the theory's variables (ω b, s) (figure, and the agreement per pair of b,
    next to the same measure in (ω, γ))."""
    import pandas as pd

    from pglsolver.cube.boundaries import boundary_table
    from pglsolver.figures import atlas
    from pglsolver.io import write_text_atomic

    ds = load_cube(cube)
    lines = theory_lines(theory)
    if lines is None:  # computed as the boundary table computes them
        lines = _computed_lines(ds)
    table = pd.read_csv(boundaries) if boundaries else boundary_table(ds, lines)
    inits = [str(v) for v in ds["init"].values] if "init" in ds.dims else ["noise"]
    init = "noise" if "noise" in inits else inits[0]
    atlas.boundary_shift_figure(table, lines, shift_png, init, dpi=dpi)
    write_text_atomic(atlas.boundary_families(table, lines).to_csv(index=False), families_csv)
    atlas.collapse_figure(ds, collapse_png, init=init, dpi=dpi)
    theory_vars = atlas.collapse_overlap(ds, init=init)
    plain = atlas.collapse_overlap(ds, init=init, coordinates=atlas.plain_coordinates)
    both = theory_vars.merge(plain, on=["b1", "b2"], suffixes=("", "_omega_gamma"))
    write_text_atomic(both.to_csv(index=False), overlap_csv)


def _computed_lines(ds: xr.Dataset) -> dict[float, xr.Dataset]:
    """Lines 1–7 at the cube's ω for each of its b (no theory files given)."""
    from pglsolver.theory.sampling import sampled_phase_lines

    omega = ds["omega"].values.astype(float)
    return {float(b): sampled_phase_lines(omega, float(b)) for b in ds["b"].values}


def plot_drift_file(cube: str | os.PathLike, out: str | os.PathLike, dpi: int = 150) -> None:
    """drift.png of a drift study (:func:`pglsolver.figures.drift_figure`)."""
    from pglsolver.figures import drift_figure

    drift_figure(load_cube(cube), out, dpi=dpi)


def plot_study(
    cube: str | os.PathLike,
    theory: Sequence[str | os.PathLike] | None,
    phase_png: str | os.PathLike,
    phase_svg: str | os.PathLike | None = None,
    gallery_png: str | os.PathLike | None = None,
    dpi: int = 150,
) -> None:
    """Draw the phase diagram (PNG and SVG) and the gallery of a cube."""
    from pglsolver.figures import gallery, phase_diagram

    ds = load_cube(cube)
    outs = [p for p in (phase_png, phase_svg) if p is not None]
    phase_diagram(ds, outs, theory=theory_lines(theory), dpi=dpi)
    if gallery_png is not None:
        gallery(ds, gallery_png, dpi=dpi)


def write_explorer_file(
    cube: str | os.PathLike,
    out: str | os.PathLike,
    theory: Sequence[str | os.PathLike] | None = None,
    thumb: int | None = None,
) -> None:
    """The explorer page of a cube (:func:`pglsolver.figures.explorer.write_explorer`), each
    point with the `pgl run` line of the cube's study config (none without one); its theory
    lines from ``theory`` files, else from the study's ``theory/b~*.nc`` beside the cube."""
    from pglsolver.errors import PglError
    from pglsolver.figures.explorer import THUMB, write_explorer
    from pglsolver.io import study_config_of
    from pglsolver.study.commands import run_command
    from pglsolver.study.config import load_config

    with xr.open_dataset(cube, engine="netcdf4") as ds:
        raw = study_config_of(ds.attrs)
    command = None
    if raw is not None:  # a cube without a readable study config: a page without commands
        try:
            command = functools.partial(run_command, load_config(raw))
        except PglError as exc:
            log.warning("%s: its study_config is not a valid config (%s): no commands", cube, exc)
    if theory is None:
        from pglsolver.study.layout import StudyLayout

        theory = StudyLayout.of_cube(cube).theory_files()
    write_explorer(cube, out, command=command, thumb=thumb or THUMB,
                   theory=theory_lines(theory))  # fmt: skip


def study_figures(
    cube: str | os.PathLike,
    theory: Sequence[str | os.PathLike],
    *,
    png: str | os.PathLike,
    svg: str | os.PathLike,
    gallery: str | os.PathLike,
    boundaries_csv: str | os.PathLike,
    boundaries_md: str | os.PathLike,
    explorer: str | os.PathLike,
    dpi: int = 150,
) -> None:
    """Everything rule phase_diagram makes from a cube: :func:`plot_study`'s phase diagram
    and gallery, the boundary table (:func:`pglsolver.cube.boundaries.write_boundary_files`)
    and the explorer page (:func:`write_explorer_file`)."""
    from pglsolver.cube.boundaries import write_boundary_files

    plot_study(cube, theory, png, svg, gallery, dpi=dpi)
    write_boundary_files(cube, theory, boundaries_csv, boundaries_md)
    write_explorer_file(cube, explorer, theory)


# --- the figure jobs of the study kinds (pglsolver.study.kinds): one signature for all ------
# f(cube, theory, outputs, *, inputs, dpi): the cube file, the study's theory files (none: the
# lines are computed), the files to write by the job's output keys, the files it reads besides.

Paths = Mapping[str, str | os.PathLike]


def _load_scalars(cube: str | os.PathLike) -> xr.Dataset:
    """:func:`load_cube` without the fields (what a figure of the classes needs)."""
    from pglsolver.study.provenance import check_version

    with xr.open_dataset(cube, engine="netcdf4", drop_variables=["psi_re", "psi_im"]) as ds:
        ds = ds.load()
    check_version(ds.attrs, str(cube))
    return ds


def phase_diagram_files(cube: str | os.PathLike, theory: Sequence[str | os.PathLike],
                        outputs: Paths, *, inputs: Paths | None = None, dpi: int = 150) -> None:
    """phase_diagram.png and .svg (:func:`pglsolver.figures.phase_diagram`)."""
    from pglsolver.figures import phase_diagram

    phase_diagram(_load_scalars(cube), [outputs["png"], outputs["svg"]],
                  theory=theory_lines(theory), dpi=dpi)  # fmt: skip


def gallery_file(cube: str | os.PathLike, theory: Sequence[str | os.PathLike], outputs: Paths,
                 *, inputs: Paths | None = None, dpi: int = 150, scale: str = "auto") -> None:
    """gallery.png, the final fields (:func:`pglsolver.figures.gallery`)."""
    from pglsolver.figures import gallery

    gallery(load_cube(cube), outputs["png"], dpi=dpi, scale=scale)


def boundary_files(cube: str | os.PathLike, theory: Sequence[str | os.PathLike], outputs: Paths,
                   *, inputs: Paths | None = None, dpi: int = 150) -> None:
    """boundaries.csv and .md (:func:`pglsolver.cube.boundaries.write_boundary_files`)."""
    from pglsolver.cube.boundaries import write_boundary_files

    write_boundary_files(cube, theory, outputs["csv"], outputs["md"])


def explorer_file(cube: str | os.PathLike, theory: Sequence[str | os.PathLike], outputs: Paths,
                  *, inputs: Paths | None = None, dpi: int = 150) -> None:
    """explorer.html (:func:`write_explorer_file`)."""
    write_explorer_file(cube, outputs["html"], theory)


def hysteresis_file(cube: str | os.PathLike, theory: Sequence[str | os.PathLike],
                    outputs: Paths, *, inputs: Paths | None = None, dpi: int = 150) -> None:
    """hysteresis.png, along the axis the cube's study config sweeps (γ without one)."""
    from pglsolver.io import study_config_of

    with xr.open_dataset(cube, engine="netcdf4") as ds:
        cfg = study_config_of(ds.attrs) or {}
    axis = (cfg.get("hysteresis") or {}).get("axis", "gamma")
    plot_hysteresis_file(cube, outputs["png"], axis=axis, dpi=dpi, theory=theory)


def drift_file(cube: str | os.PathLike, theory: Sequence[str | os.PathLike], outputs: Paths,
               *, inputs: Paths | None = None, dpi: int = 150) -> None:
    """drift.png (:func:`plot_drift_file`)."""
    plot_drift_file(cube, outputs["png"], dpi=dpi)


def atlas_files(cube: str | os.PathLike, theory: Sequence[str | os.PathLike], outputs: Paths,
                *, inputs: Paths | None = None, dpi: int = 150) -> None:
    """The figures and tables of a study over b (:func:`plot_atlas_files`), from the
    boundary table ``inputs["boundaries.csv"]`` (computed when not given)."""
    boundaries = (inputs or {}).get("boundaries.csv")
    plot_atlas_files(cube, boundaries, theory, **outputs, dpi=dpi)
