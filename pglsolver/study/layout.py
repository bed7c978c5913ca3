"""The folder of a study and every path in it: one object owns them (rules, CLI and jobs alike).

::

    <results>/<study>/                StudyLayout.root
        runs/<point>/state.nc         run_dir(point), point_file(point, STATE_FILE), ...
        runs/<point>/.recheck         recheck_mark(point)
        theory/b~<b>.nc               theory_file(b)
        cube.nc, points.nc            cube, points
        logs/                         logs
        .audit_cache.json, .running.json   audit_cache, claim
        quarantine/<time>/            quarantine (pgl retry)
        phase_diagram.png|svg, gallery.png, boundaries.csv|md, explorer.html,
        hysteresis.png, drift.png     the figures (phase_diagram_png, gallery, ...)

:meth:`StudyLayout.check_unlisted` is the one check for solved points in ``runs/`` that the
config does not list (a refinement round's fragment left out): the workflow runs it before any
job, ``pgl merge`` before it writes.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from pglsolver.errors import PglError
from pglsolver.io import RECORD_STATUSES, STATE_FILE, read_header
from pglsolver.study.owner import CLAIM
from pglsolver.study.points import point_path, point_paths


class UnlistedPointsError(PglError):
    """Solved points under a study's ``runs/`` that its config does not list."""


def unlisted_states(points: pd.DataFrame, runs_dir: str | os.PathLike) -> list[Path]:
    """State files of solved points under ``runs_dir`` that ``points`` does not list."""
    runs_dir = Path(runs_dir)
    if not runs_dir.is_dir():
        return []
    listed = set(point_paths(points))
    out = []
    for state in sorted(runs_dir.rglob(STATE_FILE)):
        rel = state.parent.relative_to(runs_dir).as_posix()
        if rel in listed or QUARANTINE in state.relative_to(runs_dir).parts:
            continue
        try:
            kind, attrs, _ = read_header(state)
        except PglError:
            continue  # unreadable: nothing to keep
        if kind == "run" and str(attrs.get("status")) not in RECORD_STATUSES:
            out.append(state)
    return out


#: The folder names and file names of a study, relative to its root.
RUNS = "runs"
THEORY = "theory"
LOGS = "logs"
QUARANTINE = "quarantine"
CUBE_FILE = "cube.nc"
POINTS_FILE = "points.nc"
#: The bookkeeping files: the audit of the files checked last (pglsolver.study.provenance), a
#: point's recheck mark (``runs/<point>/.recheck``) and the claim of the Snakemake that holds
#: the study (pglsolver.study.owner.CLAIM).
AUDIT_CACHE = ".audit_cache.json"
RECHECK_FILE = ".recheck"


@dataclass(frozen=True)
class StudyLayout:
    """The paths of the study whose folder is ``root`` (``<results>/<study>``)."""

    root: Path

    @classmethod
    def of(cls, config: Mapping[str, Any]) -> StudyLayout:
        """The layout of a validated study config: ``<results>/<study>``."""
        return cls(Path(config["results"]) / config["study"])

    @classmethod
    def of_cube(cls, cube: str | os.PathLike) -> StudyLayout:
        """The layout of the study a cube (or points file) was merged in: its folder."""
        return cls(Path(cube).parent)

    @property
    def runs(self) -> Path:
        """``runs/``: one folder per point."""
        return self.root / RUNS

    def run_dir(self, point: Mapping[str, Any] | str) -> Path:
        """``runs/<point>``; ``point`` a point (its axes) or its path ``omega~…/…/seed~…``."""
        return self.runs / (point if isinstance(point, str) else point_path(point))

    def point_file(self, point: Mapping[str, Any] | str, name: str) -> Path:
        """The file ``name`` (:data:`~pglsolver.io.STATE_FILE`, ``LABEL_FILE``, ...) of a point."""
        return self.run_dir(point) / name

    def state(self, point: Mapping[str, Any] | str) -> Path:
        """The state file of a point."""
        return self.point_file(point, STATE_FILE)

    def point_files(self, points: pd.DataFrame, name: str) -> list[Path]:
        """The file ``name`` of every point of a point table, in its order."""
        return [self.runs / p / name for p in point_paths(points)]

    @property
    def cube(self) -> Path:
        """``cube.nc``: the result cube."""
        return self.root / CUBE_FILE

    @property
    def points(self) -> Path:
        """``points.nc``: the point-indexed form."""
        return self.root / POINTS_FILE

    @property
    def theory_dir(self) -> Path:
        """``theory/``: the theory lines, one file per b."""
        return self.root / THEORY

    def theory_file(self, b: object) -> Path:
        """``theory/b~<b>.nc`` (``b`` a value, or ``"{b}"`` for a rule's wildcard)."""
        return self.theory_dir / f"b~{b}.nc"

    def theory_files(self) -> list[Path]:
        """The theory files present, sorted."""
        return sorted(self.theory_dir.glob("b~*.nc"))

    @property
    def logs(self) -> Path:
        """``logs/``: the workflow's job logs."""
        return self.root / LOGS

    @property
    def audit_cache(self) -> Path:
        """``.audit_cache.json``: the files audited last and what was found."""
        return self.root / AUDIT_CACHE

    @property
    def claim(self) -> Path:
        """``.running.json``: who holds the study while Snakemake runs it."""
        return self.root / CLAIM

    def recheck_mark(self, point: Mapping[str, Any] | str) -> Path:
        """``runs/<point>/.recheck``: the recheck mark its solve keeps."""
        return self.point_file(point, RECHECK_FILE)

    @property
    def quarantine(self) -> Path:
        """``quarantine/``: bad files moved aside by ``pgl retry``, one folder per round."""
        return self.root / QUARANTINE

    @property
    def phase_diagram_png(self) -> Path:
        """``phase_diagram.png``: the classes with the theory lines."""
        return self.root / "phase_diagram.png"

    @property
    def phase_diagram_svg(self) -> Path:
        """``phase_diagram.svg``: the same, as vector graphics."""
        return self.root / "phase_diagram.svg"

    @property
    def gallery(self) -> Path:
        """``gallery.png``: the final fields."""
        return self.root / "gallery.png"

    @property
    def boundaries_csv(self) -> Path:
        """``boundaries.csv``: the class changes along γ against the nearest theory line."""
        return self.root / "boundaries.csv"

    @property
    def boundaries_md(self) -> Path:
        """``boundaries.md``: the same table in Markdown."""
        return self.root / "boundaries.md"

    @property
    def explorer(self) -> Path:
        """``explorer.html``: the self-contained page of every point."""
        return self.root / "explorer.html"

    @property
    def hysteresis_figure(self) -> Path:
        """``hysteresis.png`` (a hysteresis study)."""
        return self.root / "hysteresis.png"

    @property
    def drift_figure(self) -> Path:
        """``drift.png`` (a study with ``analysis.drift``)."""
        return self.root / "drift.png"

    @property
    def atlas_files(self) -> dict[str, Path]:
        """The figures and tables of a study over b (pglsolver.figures.atlas), by the
        plot-atlas stage's option names: the boundary families against their lines by b
        (``atlas_boundaries.png``, ``.csv``) and the classes in (ω b, s)
        (``atlas_collapse.png``, ``atlas_collapse.csv``: agreement per pair of b)."""
        names = {
            "shift_png": "atlas_boundaries.png",
            "families_csv": "atlas_boundaries.csv",
            "collapse_png": "atlas_collapse.png",
            "overlap_csv": "atlas_collapse.csv",
        }
        return {k: self.root / v for k, v in names.items()}

    def unlisted(self, points: pd.DataFrame) -> list[Path]:
        """State files of solved points in ``runs/`` that ``points`` does not list."""
        return unlisted_states(points, self.runs)

    def check_unlisted(self, points: pd.DataFrame, drop_points: bool) -> list[Path]:
        """Refuse solved points in ``runs/`` that ``points`` does not list (a refinement
        round's fragment missing from ``point_files``: :class:`UnlistedPointsError`), unless
        ``drop_points`` (``cube.drop_points``) leaves them out on purpose; returns them."""
        found = self.unlisted(points)
        if found and not drop_points:
            raise UnlistedPointsError(
                f"{len(found)} solved points in {self.runs} are not points of this config "
                f"(e.g. {found[0].parent.relative_to(self.runs)}): a refinement round's "
                "fragment missing from point_files? Add it back, or drop them on purpose with "
                "`cube: {drop_points: true}` (pgl merge --drop-points)"
            )
        return found


__all__ = [
    "CUBE_FILE",
    "POINTS_FILE",
    "StudyLayout",
    "UnlistedPointsError",
    "unlisted_states",
]
