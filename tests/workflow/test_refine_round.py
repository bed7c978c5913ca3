"""A boundary refinement round through Snakemake: `pgl refine` fragment -> second round.

Round 1: 2 x 2 points from noise (N = 16, t_end = 20): gamma = 0.8 is below onset (class
"none") at both omega, gamma = 2.5 is patterned, with different classes at omega = 0.5 and 1.
Round 2 runs the fragment's points (--configfile base.yaml refine.yaml) and merges the union.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from pglsolver.cube.read import open_points, point_form
from pglsolver.cube.refine import boundary_edges, refine_points
from pglsolver.study.config import grid, load_config
from pglsolver.study.points import AXES, read_fragment, write_fragment

from .conftest import job_counts, run_snakemake, stage_jobs, write_config

BASE: dict = {
    "study": "refine",
    "grid": {"omega": [0.5, 1.0], "gamma": [0.8, 2.5], "init": ["noise"], "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 20.0, "steady_tol": None},
    "theory": {"omega_points": 21, "line7_points": 2},
    "plot": {"dpi": 50},
}


def _key(data: pd.DataFrame | xr.Dataset) -> set[tuple]:
    """The points of a table or of a point-indexed Dataset, as tuples of the axes."""
    if isinstance(data, xr.Dataset):
        data = pd.DataFrame({a: data[a].values for a in AXES})
    return {tuple(r) for r in data[list(AXES)].itertuples(index=False)}


@pytest.fixture(scope="module")
def rounds(tmp_path_factory):
    work = tmp_path_factory.mktemp("refine")
    base = write_config(work / "base.yaml", BASE)
    run_snakemake(work, base)
    study = work / "results" / "refine"
    with xr.open_dataset(study / "cube.nc") as c1:
        cube1 = c1.load()
    frag = write_fragment(refine_points(cube1, levels=1), work / "refine.yaml", levels=1)
    proc = run_snakemake(work, base, "--configfile", str(base), str(frag))
    with xr.open_dataset(study / "cube.nc") as c2:
        cube2 = c2.load()
    return work, cube1, read_fragment(frag), proc.stdout, cube2, open_points(study / "points.nc")


def test_new_points_only_at_class_boundaries(rounds):
    _, cube1, new, _, _, _ = rounds
    edges = boundary_edges(cube1)
    assert len(edges) > 0
    assert len(new) > 0
    mids = set()
    for e in edges.to_dict("records"):
        mid = dict(e)
        mid[e["axis"]] = 0.5 * (e[e["axis"]] + e["hi"])
        mids.add(tuple(round(mid[a], 9) if a not in ("init", "seed") else mid[a] for a in AXES))
    for p in new.to_dict("records"):
        key = tuple(round(p[a], 9) if a not in ("init", "seed") else p[a] for a in AXES)
        assert key in mids, f"{p} is not the midpoint of a class boundary edge"
    # no point on a line without a boundary: gamma = 0.8 is "none" at both omega
    assert not ((new["gamma"] == 0.8) & (new["omega"] == 0.75)).any()


def test_no_existing_point_is_repeated_and_only_new_points_run(rounds):
    work, cube1, new, out, _, _ = rounds
    old = _key(point_form(cube1, solved_only=True))
    assert not (_key(new) & old)
    assert stage_jobs(job_counts(out), "solve") == len(new)
    # the union grid deduplicates: the fragment appended twice adds nothing more
    cfg = load_config({**BASE, "point_files": [str(work / "refine.yaml")] * 2})
    assert len(grid(cfg)) == 4 + len(new)


def test_merged_results_hold_all_points(rounds):
    _, cube1, new, _, cube2, pts = rounds
    assert pts.sizes["point"] == 4 + len(new)
    assert (pts["status"] != -1).all()  # every point solved
    got = _key(pts)
    assert got == _key(new) | _key(point_form(cube1))
    solved = point_form(cube2, solved_only=True)
    assert solved.sizes["point"] == 4 + len(new)
    assert np.isin(pts["pattern"].values, cube2["pattern"].values).all()
