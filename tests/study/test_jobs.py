"""solve_point imports the label-stability stop (and its classifier) only when a run uses it
(issue 14 item 4: per-job start-up), and solves exactly as the solver does either way."""

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.convergence import trackers_for
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.study.jobs import solve_point

#: flat states exist and are linearly stable: the label settles early (tests/analysis)
POINT = dict(b=4.0, L=30.0, N=32, dt=0.1, stepper="split", omega=1.0, gamma=2.5, init="flat",
             noise=1e-3, seed=1, t_end=20.0)  # fmt: skip
LABEL_STOP = dict(label_every=2.0, label_window=4.0)

_PROBE = """
import json, sys
from pglsolver.study.jobs import solve_point
solve_point(json.loads(sys.argv[1]), sys.argv[2])
print(json.dumps("pglsolver.analysis.convergence" in sys.modules))
"""


@pytest.mark.parametrize(("extra", "imported"), [({}, False), (LABEL_STOP, True)])
def test_the_classifier_is_imported_only_with_the_label_stop(tmp_path, extra, imported):
    out = subprocess.run(
        [sys.executable, "-c", _PROBE, json.dumps({**POINT, **extra}), str(tmp_path / "s.nc")],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    assert json.loads(out.stdout.strip().splitlines()[-1]) is imported


@pytest.mark.parametrize("extra", [{}, LABEL_STOP], ids=["fixed_t_end", "label_stop"])
def test_solve_point_is_the_solver_with_its_trackers(tmp_path, extra):
    params = {**POINT, **extra}
    spec = RunSpec.from_dict(params)
    ref = run(spec, trackers=trackers_for(spec))
    solve_point(params, tmp_path / "s.nc")
    with xr.open_dataset(tmp_path / "s.nc") as ds:
        assert ds.attrs["stop_reason"] == ref.attrs["stop_reason"]
        assert ds.attrs["t_reached"] == pytest.approx(ref.attrs["t_reached"])
        np.testing.assert_array_equal(ds["psi_re"].values, ref["psi_re"].values)
        np.testing.assert_array_equal(ds["psi_im"].values, ref["psi_im"].values)
    if extra:  # the label stop did stop this run before its cap
        assert ref.attrs["stop_reason"] == "label_settled"
        assert ref.attrs["t_reached"] < POINT["t_end"]


@pytest.mark.parametrize("settings", [{}, {"coherence_min": 0.7}], ids=["default", "overrides"])
def test_a_batch_labels_its_fresh_solves_as_the_classify_stage_labels_their_files(
    tmp_path, monkeypatch, settings
):
    """solve_batch classifies a point it has just solved from the Dataset in memory
    (jobs.classify_point's ``solved``), reusing the features of its last in-run label where
    the classifier's settings are those of the in-run labels (``known``); the label file is the
    one classify_file makes from the state file read back, variable for variable and attribute
    for attribute (but the history line's time stamp), for a settled run, a run to its cap,
    with and without the classifier's overrides, and for a record of a start that does not
    exist (which is always read back)."""
    from pglsolver.analysis.features import FieldFeatures
    from pglsolver.analysis.patterns import pattern_name
    from pglsolver.study.jobs import classify_point, solve_batch

    reused = []
    describes = FieldFeatures.describes

    def spy(self, *args):
        reused.append(describes(self, *args))
        return reused[-1]

    monkeypatch.setattr(FieldFeatures, "describes", spy)

    runs = [
        {**POINT, **LABEL_STOP},  # settles before its cap
        {**POINT, "init": "noise", "gamma": 2.0, "omega": 1.5, **LABEL_STOP, "t_end": 12.0},
        {**POINT, "init": "interface", "gamma": 1.2},  # s < 1: no flat states, a record
    ]
    states = [tmp_path / f"p{i}" / "state.nc" for i in range(len(runs))]
    labels = [s.with_name("label.nc") for s in states]
    for s in states:
        s.parent.mkdir()
    solve_batch(runs, states, labels, settings)
    # both solved runs end at an in-run label, whose features the final label reuses unless
    # the settings differ (the record has none)
    assert reused == [not settings] * 2
    for state, label in zip(states, labels, strict=True):
        again = classify_point(state, state.with_name("again.nc"), settings)  # from the file
        with xr.open_dataset(label) as a, xr.open_dataset(state.with_name("again.nc")) as b:
            assert a.attrs.pop("history") != ""  # each file's own time stamp
            assert b.attrs.pop("history") != ""
            xr.testing.assert_identical(a.load(), b.load())
            assert pattern_name(int(a["pattern"])) == again
