"""``pgl theory superoscillon``: the stable states of Fig. sup_osc, their profiles and
eigenfunctions; bad input is one line."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from pglsolver.cli import main


def test_both_stable_states_at_gamma_1_8(tmp_path, capsys):
    """Two stable super-oscillons at ω = 1, γ = 1.8, b = 4 (docs/theory.md, erratum 12):
    A(0) = −0.942, λ0 = −0.00895 and A(0) = −0.666, λ0 = −0.00061 (h = 0.05). Each
    eigenfunction is an eigenvector: it is normalised to max 1 and localised (≈ 0 at r = R)."""
    out = tmp_path / "so.nc"
    png = tmp_path / "b.png"
    assert main(["theory", "superoscillon", "-o", str(out), "--plot-b", str(png)]) == 0
    assert png.stat().st_size > 0
    lines = capsys.readouterr().out.splitlines()
    assert [ln.split()[:2] for ln in lines] == [["state", "0:"], ["state", "1:"]]
    with xr.open_dataset(out) as ds:
        np.testing.assert_allclose(ds["A0"], [-0.942, -0.666], atol=2e-3)
        np.testing.assert_allclose(ds["lam"], [-0.00895, -0.00061], atol=1e-4)
        assert (ds["lam_m"] < 0).all()
        vmax = np.maximum(abs(ds["vA"]), abs(ds["vB"])).max("r")
        np.testing.assert_allclose(vmax, 1.0)
        assert float(abs(ds["vA"].isel(r=-1)).max()) < 1e-3
        np.testing.assert_allclose(ds["A"].isel(r=-1), np.sqrt(np.sqrt(1.8**2 - 1) - 1),
                                   atol=1e-3)  # fmt: skip


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--gamma", "nan"], "gamma=nan: must be a finite number"),
        (["--gamma", "1.7"], "gamma=1.7: no super-oscillon found"),
        (["--plot-a", "x.txt"], "plot-a"),
    ],
)
def test_bad_input_is_one_line(args, message, tmp_path, capsys):
    out = tmp_path / "b.nc"
    assert main(["theory", "superoscillon", *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert message in err[0]
    assert not out.exists()
