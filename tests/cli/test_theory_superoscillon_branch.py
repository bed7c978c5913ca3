"""``pgl theory superoscillon-branch`` writes the continued branch; bad input is one line."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from pglsolver.cli import main


def test_branch_file_from_the_cli(tmp_path):
    """A coarse radial grid (h = 0.1), eigenvalues at every 4th point: the file holds the three
    folds (saddle-node 2.0340, 1.7884, 1.8029 at this h), line 7, and the stability flips: the
    points just before and after the fold at 1.7884 have m = 0 eigenvalues of opposite sign."""
    out = tmp_path / "branch.nc"
    assert main(["theory", "superoscillon-branch", "--omega", "1", "--b", "4", "--gamma0", "1.8",
                 "--n", "600", "--every", "4", "-o", str(out)]) == 0  # fmt: skip
    with xr.open_dataset(out) as ds:
        np.testing.assert_allclose(ds["fold_gamma"], [2.03396, 1.78845, 1.80292], atol=2e-5)
        assert list(ds["fold_kind"].values) == ["max", "min", "max"]
        assert ds.attrs["line7_gamma"] == pytest.approx(1.78826, abs=1e-5)
        i = int(ds["fold_point"][1])
        lam0 = ds["lam"].sel(m=0).values
        assert lam0[i] * lam0[i + 1] < 0
        assert ds["stable"].values[i] == 1
        assert ds["stable"].values[i + 1] == 0
        assert np.isnan(lam0).any()
        assert np.isfinite(lam0).sum() > 10


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--n", "3"], "n=3: must be between 16 and 20000"),
        (["--omega", "nan"], "omega=nan: must be a finite number"),
        (["--every", "-1"], "every=-1: must be >= 0"),
        (["--radius", "0"], "radius=0.0: must be positive"),
    ],
)
def test_bad_input_is_one_line(args, message, tmp_path, capsys):
    out = tmp_path / "b.nc"
    assert main(["theory", "superoscillon-branch", *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert message in err[0]
    assert not out.exists()
