"""``pgl show`` (one run drawn), ``pgl query`` on every axis with the point's run file, the
``pattern`` decoder, and the one-line answer to unknown arguments."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from matplotlib.image import AxesImage
from PIL import Image

from pglsolver import NUMERICS_VERSION
from pglsolver.analysis.patterns import PATTERN_FLAGS, decode_flags
from pglsolver.cli import main
from pglsolver.figures.runview import MAX_SNAPSHOTS, run_figure
from pglsolver.io import run_dataset
from tests.cli.conftest import build_study

#: A density study over its model axis K and epsilon (2 x 2 points, N = 16, t = 1).
DENSITY = {
    "study": "denstiny",
    "grid": {"omega": [3.5], "epsilon": [0.02, 0.04], "b": [2.0], "K": [0.8, 1.2],
             "init": ["noise"], "seed": [1]},
    "model": {"name": "density", "beta": 1.0, "rho0": 1.0},
    "mesh": {"L": 12.0, "N": 16},
    "numerics": {"stepper": "split", "dt": 0.1, "t_end": 1.0, "steady_tol": None},
}  # fmt: skip


def _run_with_history(rng, n_snap: int = 7) -> xr.Dataset:
    """A run file's Dataset with snapshots, diagnostics and a label history."""
    ny, nx = 12, 16
    t = np.arange(0.0, 71.0)
    snaps = rng.standard_normal((n_snap, ny, nx))
    ds = run_dataset(
        {"psi_re": rng.standard_normal((ny, nx)), "psi_im": rng.standard_normal((ny, nx))},
        (16.0, 12.0),
        {"model": "pgle", "omega": 1.0, "gamma": 2.0, "b": 4.0, "status": "ok",
         "stop_reason": "label_settled", "t_reached": 70.0, "t_end": 400.0},
        diagnostics={"time": t, "mean_abs2": 1 - np.exp(-t / 5), "rate": np.exp(-t / 10),
                     "frac_plus": 0.4 + 0 * t, "frac_minus": 0.35 + 0 * t},
        snapshots={"t_snap": 10.0 * np.arange(n_snap), "psi_re": snaps},
    )  # fmt: skip
    lt = np.arange(0.0, 71.0, 10.0)
    codes = np.array([3, 7, 7, 2, 7, 7, 7, 7], dtype=np.int8)
    return ds.assign_coords(label_time=lt).assign(
        label_pattern=("label_time", codes), label_confidence=("label_time", np.linspace(0, 1, 8))
    )


def test_run_figure_draws_the_final_field_snapshots_and_histories(rng):
    """The figure's images are the final Re ψ, |ψ| and MAX_SNAPSHOTS snapshots evenly picked
    (first and last among them); its panels hold the diagnostics and the label history."""
    ds = _run_with_history(rng)
    fig = run_figure(ds, label={"pattern": "labyrinth", "confidence": 0.9, "reason": "x"})
    images = [a.get_images()[0] for a in fig.axes if a.get_images()]
    assert len(images) == 2 + MAX_SNAPSHOTS
    np.testing.assert_array_equal(images[0].get_array(), ds["psi_re"].values)
    np.testing.assert_allclose(images[1].get_array(),
                               np.hypot(ds["psi_re"].values, ds["psi_im"].values))  # fmt: skip
    picked = [0, 2, 4, 6]  # 4 of the 7 snapshots, evenly: round(linspace(0, 6, 4))
    for im, k in zip(images[2:], picked, strict=True):
        assert isinstance(im, AxesImage)
        np.testing.assert_array_equal(im.get_array(), ds["psi_re_snap"].values[k])
    titles = [a.get_title() for a in fig.axes]
    assert "Re ψ at t = 60 (4 of 7 snapshots)" in titles
    hist = next(a for a in fig.axes if a.get_title().startswith("in-run labels"))
    ticks = [t.get_text() for t in hist.get_yticklabels()]
    assert ticks == ["hexagons", "labyrinth", "stripes"]  # in order of first appearance
    offsets = hist.collections[0].get_offsets()
    np.testing.assert_array_equal(offsets[:, 0], ds["label_time"].values)
    np.testing.assert_array_equal(offsets[:, 1], [0, 1, 1, 2, 1, 1, 1, 1])
    rate = next(a for a in fig.axes if a.get_title().startswith("relative rate"))
    assert rate.get_yscale() == "log"
    np.testing.assert_allclose(rate.lines[0].get_ydata(), ds["rate"].values)
    assert "stop reason label_settled, t reached 70 of t_end 400" in fig._suptitle.get_text()


@pytest.fixture(scope="module")
def density_study(tmp_path_factory):
    work = tmp_path_factory.mktemp("density_cli")
    build_study(work, DENSITY)
    return work / "results" / "denstiny"


def test_query_selects_model_axes_and_names_the_run_file(density_study, capsys):
    """--K and --epsilon select a density cube's points; each row's run_file is that point's
    state.nc, whose K and epsilon (attributes) are the row's."""
    cube = density_study / "cube.nc"
    assert main(["query", str(cube), "--K", "1.2", "--epsilon", "0.04", "--format", "csv"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    head, rows = lines[0].split(","), [r.split(",") for r in lines[1:]]
    assert len(rows) == 1
    row = dict(zip(head, rows[0], strict=True))
    assert float(row["K"]) == 1.2
    assert float(row["epsilon"]) == 0.04
    path = row["run_file"]
    assert path.endswith("K~1.2/init~noise/seed~1/state.nc")
    with xr.open_dataset(path) as run:
        # the run solved K = zeta rho0 / beta = 1.2 at gamma = (1 + epsilon) gamma_c
        assert run.attrs["zeta"] * 1.0 / 1.0 == pytest.approx(1.2)
    assert main(["query", str(cube), "--K", "0.8"]) == 0
    assert len(capsys.readouterr().out.strip().splitlines()) == 1 + 2  # header + two epsilons
    assert main(["query", str(cube), "--zeta", "1.0"]) == 2
    assert "the cube has no axis 'zeta'" in capsys.readouterr().err


def test_show_a_run_file_and_a_cube_point(density_study, tmp_path, capsys):
    """pgl show draws a run file (its PNG stamped with the numerics version) and the point of a
    cube that the flags pick, from its run file; a cube without a point picked, or a run file
    with axis flags, is refused in one line."""
    cube = density_study / "cube.nc"
    assert main(["show", str(cube), "--K", "0.8", "--epsilon", "0.02", "-o",
                 str(tmp_path / "p.png")]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "in-run labels" in out  # drawn from the point's run file, not the cube alone
    meta = Image.open(tmp_path / "p.png").info
    assert meta["numerics_version"] == NUMERICS_VERSION
    state = next(density_study.glob("runs/**/K~0.8/init~noise/seed~1/state.nc"))
    assert main(["show", str(state), "-o", str(tmp_path / "r.png")]) == 0
    assert (tmp_path / "r.png").stat().st_size > 10_000
    assert main(["show", str(cube), "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "pick a point" in err
    assert main(["show", str(cube), "--K", "0.8", "-o", str(tmp_path / "x.png")]) == 2
    assert "2 points" in capsys.readouterr().err
    assert main(["show", str(state), "--K", "0.8"]) == 2
    assert "FILE is a run file" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


def test_decode_flags_names_the_codes_of_a_cube(density_study):
    """decode_flags maps every code of the cube's pattern and status to the name its CF
    attributes give, lazily on a dask-backed cube; unknown codes give '?'."""
    from pglsolver import open_cube

    with open_cube(density_study / "cube.nc") as ds:
        names = decode_flags(ds["pattern"])
        assert names.chunks is not None  # lazy
        codes = ds["pattern"].values
        inv = {v: k for k, v in PATTERN_FLAGS.items()}
        assert (names.values == np.vectorize(inv.get)(codes)).all()
        meanings = ds["status"].attrs["flag_meanings"].split()
        values = list(ds["status"].attrs["flag_values"])
        st = decode_flags(ds["status"]).values
        assert (st == np.vectorize(lambda c: meanings[values.index(c)])(ds["status"].values)).all()
    assert decode_flags(np.array([7, 99])).tolist() == ["labyrinth", "?"]


@pytest.mark.parametrize(
    "argv",
    [["--bogus"], ["query", "x.nc", "--bogus", "1"], ["run", "--omega", "x"], ["show"]],
)
def test_unknown_or_malformed_arguments_get_one_line(argv, capsys):
    """argparse's own errors are one line 'pgl[ COMMAND]: error: ...' and exit 2."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("pgl")
    assert ": error: " in err
    assert "usage:" not in err


def test_run_help_marks_the_required_flags_and_says_the_equation(capsys):
    """pgl run --help marks every flag a pgle run needs REQUIRED and writes the equation out."""
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    raw = capsys.readouterr().out
    text = " ".join(raw.split())
    options = " ".join(raw.split("options:", 1)[1].split())  # after the usage lines
    for flag in ("--omega OMEGA", "--gamma GAMMA", "--b B", "--L L", "--N N", "--dt DT",
                 "--t-end T_END", "-o OUTPUT, --output OUTPUT"):  # fmt: skip
        i = options.index(flag + " ")
        assert options[i + len(flag) :].lstrip().startswith("REQUIRED"), flag
    assert "gamma psi* - (1 - i omega) psi + (1 + i b) lap psi - |psi|^2 psi" in text


def test_nearest_takes_a_density_cubes_K_and_says_when_it_breaks_a_tie(density_study, capsys):
    """Issue 36:13: --nearest is honoured on a model axis (K = 0.8, 1.2 here; it was compared
    as text), and a value halfway between two grid values takes the smaller one and says so."""
    cube = density_study / "cube.nc"
    def ks(out: str) -> set[float]:
        head, *rows = out.strip().splitlines()
        return {float(r.split(",")[head.split(",").index("K")]) for r in rows}

    assert main(["query", str(cube), "--K", "0.85", "--nearest", "--format", "csv"]) == 0
    cap = capsys.readouterr()
    assert ks(cap.out) == {0.8}
    assert "note" not in cap.err
    assert main(["query", str(cube), "--K", "1.0", "--nearest", "--format", "csv"]) == 0
    cap = capsys.readouterr()
    assert ks(cap.out) == {0.8}
    assert "pgl query: note: K=1.0 lies halfway between the grid values 0.8 and 1.2: took " \
        "the smaller, 0.8" in cap.err  # fmt: skip


def test_json_is_plain_and_format_applies_to_as_command(density_study, capsys):
    """JSON output writes paths with plain slashes; --as-command honours --format (a JSON
    record or CSV row per point with its command; the table form is the bare lines)."""
    import json

    cube = density_study / "cube.nc"
    assert main(["query", str(cube), "--K", "1.2", "--format", "json"]) == 0
    text = capsys.readouterr().out
    assert "\\/" not in text
    assert all(r["run_file"].endswith("/state.nc") for r in json.loads(text))
    assert main(["query", str(cube), "--K", "1.2", "--as-command"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 2
    assert all(line.startswith("pgl run ") for line in lines)
    assert main(["query", str(cube), "--K", "1.2", "--as-command", "--format", "json"]) == 0
    recs = json.loads(capsys.readouterr().out)
    assert [r["command"] for r in recs] == lines
    assert {r["K"] for r in recs} == {1.2}
    assert main(["query", str(cube), "--K", "1.2", "--as-command", "--format", "csv"]) == 0
    csv = capsys.readouterr().out.strip().splitlines()
    assert csv[0].split(",")[-1] == "command"
    assert len(csv) == 3


def test_show_of_a_cube_point_writes_beside_the_cube(density_study, tmp_path, monkeypatch,
                                                    capsys):  # fmt: skip
    """`pgl show CUBE --K ... --epsilon ...` without -o writes show_<point>.png beside the cube
    (not in the working directory)."""
    monkeypatch.chdir(tmp_path)
    cube = density_study / "cube.nc"
    assert main(["show", str(cube), "--K", "0.8", "--epsilon", "0.02"]) == 0
    out = Path(capsys.readouterr().out.split(":", 1)[0])
    assert out.parent == cube.parent
    assert out.name.startswith("show_")
    assert out.is_file()
    assert not list(tmp_path.iterdir())
    out.unlink()
