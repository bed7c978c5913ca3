"""Figures of a study: phase diagram with the theory lines, gallery, hysteresis, drift, the
explorer page, and the paper's figures.

Modules: ``style`` (colours, line styles, panels, status marks, the study's shape, stamps),
``diagram`` (grid cells or the Voronoi cells of refined points), ``sweep`` (1-D sweeps and drift
studies: line plots with a class band), ``gallery``, ``hysteresis``, ``drift`` (drift cube,
velocities, eq2_1 fits), ``interface`` (``pgl theory interface --plot``), ``superoscillon``
(profiles and branch), ``runview`` (``pgl show``), ``explorer`` (+ explorer.html: every cell's
field, label and run line) and ``headless`` (its Chromium screenshots), ``validation`` (the
classifier's gallery), ``paper`` (the paper's panels, drawn by pglsolver.paper.draw),
``sequence`` (a run's snapshots and series).
``atlas`` (a study over b: boundary families against lines 1–7, the collapse in (ω b, s)).
docs/figures.md.
"""

from pglsolver.figures.diagram import phase_diagram
from pglsolver.figures.drift import drift_figure
from pglsolver.figures.gallery import gallery
from pglsolver.figures.hysteresis import hysteresis_plot
from pglsolver.figures.style import PATTERN_COLORS

__all__ = ["PATTERN_COLORS", "drift_figure", "gallery", "hysteresis_plot", "phase_diagram"]
