"""Runs as sequences (pglsolver.study.sequence): snapshots at given times, a series of measures."""

from __future__ import annotations

import numpy as np
import pytest

from pglsolver import RunSpec, run
from pglsolver.errors import ParameterError
from pglsolver.paper.numbers import paper_settings
from pglsolver.study.sequence import run_sequence, sequence_spec

RUN = {"model": "pgle", "omega": 2.0, "gamma": 2.9, "b": 4.0, "L": 30.0, "N": 32, "dt": 0.1,
       "stepper": "split", "init": "interface", "seed": 1, "noise": 0.05}  # fmt: skip


@pytest.fixture(scope="module")
def seq():
    return run_sequence(RUN, [3.0, 7.55, 12.0], series_every=4.0)


def test_snapshots_are_the_fields_of_runs_stopped_at_those_times(seq):
    """Each snapshot equals, bit for bit, the final field of the same run ended at its time
    (7.55 falls between steps: the nearest step, 75.5 -> 76 by round half to even, is taken)."""
    np.testing.assert_allclose(seq["t_snap"].values, [3.0, 7.6, 12.0])
    assert seq.attrs["t_reached"] == pytest.approx(12.0)
    for i, t in enumerate([3.0, 7.6]):
        ref = run(RunSpec.from_dict({**RUN, "t_end": t}))
        np.testing.assert_array_equal(seq["psi_re_snap"].values[i], ref["psi_re"].values)
        np.testing.assert_array_equal(seq["psi_im_snap"].values[i], ref["psi_im"].values)
    np.testing.assert_array_equal(seq["psi_re_snap"].values[-1], seq["psi_re"].values)


def test_series_measures_the_field_at_each_sample(seq):
    """Samples every 4 time units; at t = 12 (the final field) the label, wall length and
    minority fraction are the classifier's of the final field."""
    from pglsolver.analysis.classify import classify
    from pglsolver.analysis.patterns import pattern_code

    np.testing.assert_allclose(seq["t_series"].values, [4.0, 8.0, 12.0])
    psi = seq["psi_re"].values + 1j * seq["psi_im"].values
    lab = classify(psi, (30.0, 30.0), omega=2.0, gamma=2.9, b=4.0)
    assert seq["series_pattern"].values[-1] == pattern_code(lab.pattern)
    assert seq["series_wall_length"].values[-1] == pytest.approx(
        lab.features["interface_length"] * 900.0)
    # two straight walls across a box of side 30: length about 60
    assert seq["series_wall_length"].values[-1] == pytest.approx(60.0, rel=0.1)
    assert seq["series_frac_minor"].values[-1] == pytest.approx(0.5, abs=0.05)


def test_the_run_file_keeps_snapshots_and_series(seq, tmp_path):
    import xarray as xr

    out = tmp_path / "seq.nc"
    run_sequence(RUN, [2.0], out, series_every=1.0)
    ds = xr.load_dataset(out)
    assert ds["psi_re_snap"].shape == (1, 32, 32)
    assert ds.sizes["t_series"] == 2
    assert list(np.atleast_1d(ds.attrs["snapshot_times"])) == [2.0]


@pytest.mark.parametrize(("times", "value"), [([], []), ([-1.0], -1.0), ([5.0, 50.0], 50.0)])
def test_bad_snapshot_times_are_refused(times, value):
    with pytest.raises(ParameterError, match="snapshot_times") as exc:
        sequence_spec({**RUN, "t_end": 20.0}, times)
    assert exc.value.value == value


def test_paper_settings_name_the_offending_key():
    seq = {"run": {**RUN, "gamma": "x"}, "times": [1.0]}
    with pytest.raises(ParameterError, match=r"^paper\.sequences\.interf_fig\.run\.gamma="):
        paper_settings({"paper": {"sequences": {"interf_fig": seq}}})
    with pytest.raises(ParameterError, match=r"^paper\.sequences\.int_num="):
        paper_settings({"paper": {"sequences": {"int_num": {"run": RUN, "times": [1.0]}}}})
    with pytest.raises(ParameterError, match=r"^paper\.sequences\.supos_a\.times="):
        paper_settings({"paper": {"sequences": {"supos_a": {"run": {**RUN, "t_end": 1.0},
                                                            "times": [2.0]}}}})  # fmt: skip
    with pytest.raises(ParameterError, match=r"^paper\.outdir="):
        paper_settings({"paper": {"outdir": "x"}})
    assert paper_settings({}) is None
    assert paper_settings({"paper": {}})["out"] == "docs/paper"
