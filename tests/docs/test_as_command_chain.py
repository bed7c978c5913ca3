"""``pgl query --as-command`` of a chained hysteresis point (started from its predecessor's
state file) reproduces that point's final field, on the doc study's tiny shipped sweep."""

from __future__ import annotations

import shlex

import numpy as np
import pytest
import xarray as xr

from tests.docs.test_snippets import run_pgl

pytestmark = pytest.mark.slow  # runs a hysteresis chain through the CLI


def test_down_sweep_point_is_reproduced(doc_study, tmp_path):
    code, out, err = run_pgl(["query", "results/hysteresis/cube.nc", "--sweep", "down",
                              "--gamma", "1.48", "--as-command"], doc_study)  # fmt: skip
    assert code == 0, err
    words = shlex.split(out.strip())
    init = words[words.index("--init") + 1]
    assert init.endswith("state.nc")  # chained: the predecessor's final state
    words[words.index("-o") + 1] = str(tmp_path / "again.nc")
    code, _, err = run_pgl(words[1:], doc_study)
    assert code == 0, err
    runs = doc_study / "results/hysteresis/runs/sweep~down"
    state = next(runs.glob("*/gamma~1.48/**/state.nc"))
    with xr.open_dataset(state) as a, xr.open_dataset(tmp_path / "again.nc") as b:
        assert a.attrs["t_reached"] == b.attrs["t_reached"]
        for name in ("psi_re", "psi_im"):
            np.testing.assert_array_equal(a[name].values, b[name].values)
