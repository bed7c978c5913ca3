"""The study layout: one object owns every path of a study, and the one unlisted-points check."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from pglsolver.errors import BlowUpError
from pglsolver.io import LABEL_FILE, STATE_FILE, failure_record, write_atomic
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.study.config import grid, load_config, point_files, previous_state
from pglsolver.study.layout import StudyLayout, UnlistedPointsError
from pglsolver.study.points import parse_point_path, point_path

ROOT = Path(__file__).resolve().parents[2]
CFG = {"study": "lay", "results": "results/t", "grid": {"omega": [0.5, 1.0], "gamma": [2.0]},
       "mesh": {"L": 10.0, "N": 16}, "numerics": {"dt": 0.1, "t_end": 0.2}}  # fmt: skip


def test_paths_of_a_config():
    """The root is <results>/<study>; a point's files are runs/<its Paramspace path>/ and
    parse back to the point; the config's helpers give the same paths."""
    cfg = load_config(CFG)
    lay = StudyLayout.of(cfg)
    assert lay.root == Path("results/t/lay")
    assert lay.cube == Path("results/t/lay/cube.nc")
    assert lay.points == Path("results/t/lay/points.nc")
    assert lay.theory_file(4.0) == Path("results/t/lay/theory/b~4.0.nc")
    pts = grid(cfg)
    for rec, f in zip(pts.to_dict("records"), point_files(cfg, LABEL_FILE), strict=True):
        assert lay.point_file(rec, LABEL_FILE) == f
        assert lay.run_dir(point_path(rec)) == lay.run_dir(rec) == f.parent
        assert parse_point_path(f.parent.relative_to(lay.runs)) == rec
    assert StudyLayout.of_cube(lay.cube) == lay


def test_hysteresis_chain_reads_the_layouts_state_file():
    """A chained point continues from the state file where the layout puts its predecessor."""
    cfg = load_config({**CFG, "hysteresis": {"enabled": True, "axis": "omega"}})
    recs = grid(cfg).to_dict("records")
    later = next(r for r in recs if r["sweep"] == "up" and r["omega"] == 1.0)
    prev = {**later, "omega": 0.5}
    assert previous_state(cfg, later) == str(StudyLayout.of(cfg).state(prev))


def _solved(path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    spec = RunSpec.from_dict({"omega": 0.5, "gamma": 2.0, "b": 4.0, "L": 10.0, "N": 16,
                              "dt": 0.1, "t_end": 0.2})  # fmt: skip
    run(spec, out=path, progress=False)


def test_unlisted_solved_points_are_refused_once_for_all(tmp_path, monkeypatch):
    """A solved point under runs/ that the config does not list is refused (count and
    example named), or returned with drop_points; failure records and quarantined files are
    not solved points."""
    monkeypatch.chdir(tmp_path)
    cfg = load_config(CFG)
    lay = StudyLayout.of(cfg)
    pts = grid(cfg)
    _solved(lay.state(pts.iloc[0].to_dict()))  # listed: fine
    assert lay.check_unlisted(pts, drop_points=False) == []
    extra = {**pts.iloc[0].to_dict(), "omega": 3.0}
    _solved(lay.state(extra))
    _solved(lay.quarantine / "20260101T000000" / "runs" / point_path(extra) / STATE_FILE)
    failed = {**extra, "seed": 9}
    lay.run_dir(failed).mkdir(parents=True)
    write_atomic(failure_record({"omega": 3.0}, BlowUpError("x"), 0.0), lay.state(failed))
    with pytest.raises(UnlistedPointsError, match=r"^1 solved points in .* not points of this "
                       r"config \(e\.g\. omega~3\.0/"):  # fmt: skip
        lay.check_unlisted(pts, drop_points=False)
    assert lay.check_unlisted(pts, drop_points=True) == [lay.state(extra)]


def test_merge_and_workflow_share_the_check():
    """pgl merge (study.jobs.merge_study) and the workflow (common.smk) both run
    StudyLayout.check_unlisted; neither keeps a copy of it."""
    jobs = (ROOT / "pglsolver/study/jobs.py").read_text()
    smk = (ROOT / "workflow/rules/common.smk").read_text()
    for text in (jobs, smk):
        assert ".check_unlisted(" in text
        assert "unlisted_states(" not in text


def test_the_workflow_spells_no_study_path():
    """The rules take every path of the study from the layout: no runs/, cube.nc, points.nc,
    theory/, figure or table name is spelled in their code (comments aside); the paper's files
    are pglsolver.paper.layout.PaperLayout's (tests/paper/test_registry.py)."""
    spelled = re.compile(r"""/runs|runs/|cube\.nc|points\.nc|theory/|\.png|\.svg|\.html|"""
                         r"""boundaries\.""")  # fmt: skip
    found = []
    for f in [ROOT / "Snakefile", *sorted((ROOT / "workflow/rules").glob("*.smk"))]:
        for i, line in enumerate(f.read_text().splitlines(), 1):
            code = line.split("#", 1)[0]
            if "{LOGS}" not in code and spelled.search(code):
                found.append(f"{f.name}:{i}: {code.strip()}")
    assert found == []


def test_bookkeeping_files_are_the_layouts():
    """The audit cache, the claim and a point's recheck mark are where provenance and owner
    write them."""
    from pglsolver.study import owner, provenance

    lay = StudyLayout(Path("results/s"))
    assert lay.audit_cache == Path("results/s") / provenance.AUDIT_CACHE
    assert lay.claim == Path("results/s") / owner.CLAIM
    assert lay.recheck_mark("omega~1.0").name == provenance.RECHECK_FILE
    assert provenance.AuditCache(lay.root).path == lay.audit_cache
