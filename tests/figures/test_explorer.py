"""The explorer page (pglsolver.figures.explorer, ``pgl explore``): every point on it with what the
cube says, its image the point's field, and — in a real headless Chromium — a click on a cell
shows that point, the filters hide what they say, and the page fetches nothing."""

from __future__ import annotations

import base64
import io
import json
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from headless import Browser, find_chromium

from pglsolver.analysis.patterns import pattern_name
from pglsolver.cli import main
from pglsolver.figures.explorer import _rdbu, thumbnail_png
from pglsolver.io import STATUS_FLAGS
from tests.cli.conftest import build_study

#: Two starts (two panels) on a 2 x 3 (omega, gamma) grid, N = 16: a second of solving.
CFG = {
    "study": "exptiny",
    "grid": {"omega": [0.5, 1.0], "gamma": [2.0, 2.5, 3.0], "init": ["noise", "flat"],
             "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 2.0, "steady_tol": None},
}  # fmt: skip

needs_browser = pytest.mark.skipif(find_chromium() is None, reason="no chromium on PATH")

pytestmark = pytest.mark.slow  # studies' explorer pages, a browser


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    """The study folder and its explorer page, written by ``pgl explore``."""
    work = tmp_path_factory.mktemp("explorer")
    build_study(work, CFG)
    cube = work / "results" / "exptiny" / "cube.nc"
    assert main(["explore", str(cube), "-o", str(work / "page.html")]) == 0
    return work


def _data(page: Path) -> dict:
    text = page.read_text(encoding="utf-8")
    blob = re.search(r'<script id="data" type="application/json">(.*?)</script>', text, re.S)
    return json.loads(blob.group(1).replace("<\\/", "</"))


def _decode(uri: str) -> np.ndarray:
    """Palette indices of an embedded PNG, as Re ψ / vmax in [-1, 1], row 0 at the bottom."""
    from PIL import Image

    img = Image.open(io.BytesIO(base64.b64decode(uri.split(",", 1)[1])))
    assert img.mode == "P"
    return (np.asarray(img, dtype=float) / 127.5 - 1.0)[::-1]


def test_thumbnail_is_the_field_block_averaged(rng):
    """The PNG's palette indices give back the block means of the field to the quantisation
    step (2/255 of the scale), y upwards; its palette is RdBu_r."""
    from PIL import Image

    f = rng.standard_normal((32, 48))
    png = thumbnail_png(f, vmax=4.0, most=16)
    got = _decode("data:image/png;base64," + base64.b64encode(png).decode())
    # blocks of 3 x 3 (48 / 16): 32 // 3 = 10 rows, 16 columns, each the mean of its block
    want = np.array([[f[3 * i : 3 * i + 3, 3 * j : 3 * j + 3].mean() for j in range(16)]
                     for i in range(10)]) / 4.0  # fmt: skip
    assert got.shape == (10, 16)
    np.testing.assert_allclose(got, want, atol=1.0 / 255 + 1e-12)
    pal = np.asarray(Image.open(io.BytesIO(png)).getpalette()[: 3 * 256]).reshape(256, 3)
    np.testing.assert_array_equal(pal, _rdbu())


def test_page_holds_every_point_as_the_cube_says(study, capsys):
    """Every point of the cube is on the page once, with its class, status, confidence, t,
    command (the `pgl query --as-command` line) and an image equal to its final field."""
    data = _data(study / "page.html")
    with xr.open_dataset(study / "results/exptiny/cube.nc") as ds:
        ds = ds.load()
    pts = [p for panel in data["panels"] for p in panel["points"]]
    assert len(data["panels"]) == 2
    assert {panel["title"] for panel in data["panels"]} == {"b = 4, init = noise",
                                                             "b = 4, init = flat"}  # fmt: skip
    assert len(pts) == ds["pattern"].size == 12
    vmax = float(np.abs(ds["psi_re"]).max())
    cfg = yaml.safe_load(ds.attrs["study_config"])
    for p in pts:
        at = ds.sel(p["point"])
        assert p["pattern"] == pattern_name(int(at["pattern"]))
        assert STATUS_FLAGS[p["status"]] == int(at["status"])
        assert p["conf"] == pytest.approx(float(at["confidence"]), rel=1e-3)
        assert p["t"] == pytest.approx(float(at["t_reached"]))
        words = shlex.split(p["cmd"])
        assert words[:2] == ["pgl", "run"]
        assert float(words[words.index("--omega") + 1]) == p["point"]["omega"]
        assert float(words[words.index("--gamma") + 1]) == p["point"]["gamma"]
        assert ("--init" in words) == (p["point"]["init"] != "noise")  # noise: the default
        assert float(words[words.index("--t-end") + 1]) == cfg["numerics"]["t_end"]
        capsys.readouterr()
        args = [f"--{k}={v}" for k, v in p["point"].items()]
        assert main(["query", str(study / "results/exptiny/cube.nc"), *args, "--as-command"]) == 0
        assert capsys.readouterr().out.strip() == p["cmd"]
        field = at["psi_re"].values.astype(float)
        own = float(np.abs(field).max())
        weak = own < 0.2 * vmax  # gallery.WEAK_FRACTION: a weak field on its own scale
        assert p["scale"].startswith("own scale" if weak else "shared scale")
        scale = own if weak else vmax
        assert p["vmax"] == pytest.approx(scale)
        np.testing.assert_allclose(_decode(p["img"]), np.clip(field / scale, -1, 1),
                                   atol=1.0 / 255 + 1e-6)  # fmt: skip
        # the rules on the cube's features give the cube's class again, with their reason
        assert p["rule_class"] == p["pattern"]
        assert p["label_reason"] == p["rule"]
        assert p["stop_reason"] == "t_end"


def test_a_cube_without_the_reasons_takes_them_from_its_run_files(study):
    """A cube merged before it held ``stop_reason`` and ``label_reason`` gets the same page:
    the reasons read from the run and label files beside it."""
    from pglsolver.figures.explorer import explorer_data

    root = study / "results/exptiny"
    with xr.open_dataset(root / "cube.nc") as ds:
        ds = ds.load()
    new = explorer_data(ds, cube_dir=root, lines=False)
    old = explorer_data(ds.drop_vars(["stop_reason", "label_reason"]), cube_dir=root,
                        lines=False)  # fmt: skip
    assert old == new
    pts = [p for panel in new["panels"] for p in panel["points"]]
    assert {p["stop_reason"] for p in pts} == {"t_end"}
    assert all(p["label_reason"] for p in pts if p["pattern"] != "not_run")


def _cell_centre(b: Browser, cell_id: str) -> tuple[float, float]:
    js = ".getBoundingClientRect();return [e.x+e.width/2,e.y+e.height/2]})()"
    r = b.evaluate(f"(function(){{var e=document.getElementById('{cell_id}')" + js)
    return r[0], r[1]


def _text(b: Browser, el: str) -> str:
    return b.evaluate(f"document.getElementById('{el}').textContent")


@needs_browser
def test_click_shows_the_point_in_chromium(study):
    """In headless Chromium: the page loads from a file without fetching anything, a real
    click on the cell (omega = 1, gamma = 2.5) of the flat start shows that point — its
    coordinates, class, status, t and command — and its image is the embedded one; a second
    click unpins it; unchecking a class dims exactly that class's cells."""
    data = _data(study / "page.html")
    panel = next(i for i, p in enumerate(data["panels"]) if p["title"].endswith("flat"))
    k, want = next((k, p) for k, p in enumerate(data["panels"][panel]["points"])
                   if p["point"]["omega"] == 1.0 and p["point"]["gamma"] == 2.5)  # fmt: skip
    with Browser(width=1300, height=900) as b:
        b.open(study / "page.html")
        assert b.evaluate("document.body.dataset.ready") is not None
        assert b.requests  # the page itself
        assert all(u.split(":", 1)[0] in ("file", "data") for u in b.requests)
        assert b.evaluate("document.getElementById('d-body').style.display") == "none"
        b.click(*_cell_centre(b, f"cell-{panel}-{k}"))
        assert "omega=1," in _text(b, "d-where")
        assert "gamma=2.5," in _text(b, "d-where")
        assert "init=flat" in _text(b, "d-where")
        assert _text(b, "d-pattern") == want["pattern"].replace("_", " ")
        assert _text(b, "d-status") == want["status"]
        assert float(_text(b, "d-t")) == want["t"]
        assert _text(b, "d-cmd") == want["cmd"]
        assert _text(b, "d-stop") == "t_end"
        assert b.evaluate("document.getElementById('d-img').src") == want["img"]
        assert b.evaluate("document.getElementById('d-img').naturalWidth") == 16
        assert b.evaluate(f"document.getElementById('cell-{panel}-{k}')"
                          ".classList.contains('pinned')")  # fmt: skip
        # pinned: hovering elsewhere does not change the panel; clicking again unpins
        j = (k + 1) % 6
        theirs = data["panels"][panel]["points"][j]["point"]
        where = ", ".join(
            f"{a}={v:g}" if isinstance(v, float) else f"{a}={v}" for a, v in theirs.items()
        )  # JavaScript writes 3.0 as 3
        other = _cell_centre(b, f"cell-{panel}-{j}")
        b.hover(*other)
        assert _text(b, "d-where") != where
        b.click(*_cell_centre(b, f"cell-{panel}-{k}"))
        b.hover(*other)
        assert _text(b, "d-where") == where
        # the class filter: unchecking the first class dims exactly its cells
        pts = [p for P in data["panels"] for p in P["points"]]
        name = pts[0]["pattern"]
        box = b.evaluate(
            f"(function(){{var e=document.getElementById('f-{name}')"
            ".getBoundingClientRect();return [e.x+e.width/2,e.y+e.height/2]})()"
        )
        b.click(*box)
        dimmed = b.evaluate("document.querySelectorAll('svg.diagram g.dim').length")
        assert dimmed == sum(p["pattern"] == name for p in pts)
        assert _text(b, "summary").endswith(f"{len(pts) - dimmed} shown")


#: Strings that break a page which trusts them: the script element closed or turned into a
#: comment (`<!--<script`), markup with a handler, HTML entities, JavaScript's line separators.
HOSTILE = ('</script><script>window.pwned=1</script><!--<script <img src=x '
           'onerror="window.pwned=2"> &amp; & \u2028\u2029 >')  # fmt: skip
#: The same without "/" (a path component: the start's name is a folder of the study).
HOSTILE_INIT = '<!--<script <img src=x onerror="window.pwned=3"> &lt;\u2028'
HOSTILE_FEATURE = "feature_<img src=x onerror=window.pwned=4>"


@pytest.fixture(scope="module")
def hostile(tmp_path_factory, study) -> tuple[Path, dict]:
    """A copy of the study whose cube and run files hold :data:`HOSTILE` strings in every text
    the page shows: study name, source, a start's name (panel title, point, command), a failure
    reason, a stop reason, a label reason and a feature's name; and its page."""
    import shutil

    import netCDF4

    work = tmp_path_factory.mktemp("hostile")
    shutil.copytree(study / "results", work / "results")
    root = work / "results" / "exptiny"
    with xr.open_dataset(root / "cube.nc") as ds:
        ds = ds.load()
    inits = [HOSTILE_INIT if v == "flat" else str(v) for v in ds["init"].values]
    ds = ds.assign_coords(init=("init", np.array(inits, dtype=object)))
    ds.attrs.update(study=HOSTILE, source=HOSTILE)
    reason = ds["failure_reason"].values.astype(object)
    reason.flat[0] = HOSTILE
    ds["failure_reason"] = (ds["failure_reason"].dims, reason)
    for name in ("stop_reason", "label_reason"):  # the page shows the cube's
        ds[name] = (ds[name].dims, np.full(ds[name].shape, HOSTILE, dtype=object))
    ds = ds.rename({"feature_a_sat": HOSTILE_FEATURE})
    (root / "cube.nc").unlink()
    ds.to_netcdf(root / "cube.nc")
    for d in sorted(root.glob("runs/**/init~flat")):
        d.rename(d.with_name(f"init~{HOSTILE_INIT}"))
    for state in root.glob("runs/**/state.nc"):
        with netCDF4.Dataset(state, "a") as nc:
            nc.setncattr("stop_reason", HOSTILE)
        with netCDF4.Dataset(state.with_name("label.nc"), "a") as nc:
            nc.setncattr("label_reason", HOSTILE)
    page = work / "page.html"
    assert main(["explore", str(root / "cube.nc"), "-o", str(page)]) == 0
    return page, _data(page)


def test_page_data_holds_hostile_strings_verbatim_and_escaped(hostile):
    """The embedded JSON holds none of < > & U+2028 U+2029 raw (each escaped), and decodes to
    the strings as they are."""
    page, data = hostile
    text = page.read_text(encoding="utf-8")
    blob = re.search(r'<script id="data" type="application/json">(.*?)</script>', text, re.S)
    assert blob is not None
    assert not set("<>&\u2028\u2029") & set(blob.group(1))
    assert data["study"] == HOSTILE
    assert HOSTILE_INIT in {p["point"]["init"] for P in data["panels"] for p in P["points"]}


@needs_browser
def test_hostile_strings_are_shown_as_text_in_chromium(hostile):
    """Issue 36:6: in headless Chromium the page with hostile strings in every field it shows
    loads whole (not blank), runs none of their markup or script (on load, hover or click), and
    shows each string verbatim as text where it belongs."""
    page, data = hostile
    with Browser(width=1300, height=2000) as b:  # every panel in view: hovered for real
        b.open(page)
        assert b.evaluate("document.body.dataset.ready") is not None  # the script ran to its end
        assert b.evaluate("document.title") == f"pglsolver explorer \u2014 {HOSTILE}"
        assert _text(b, "title") == f"pglsolver explorer \u2014 {HOSTILE}"
        assert HOSTILE in _text(b, "summary")
        titles = b.evaluate("Array.from(document.querySelectorAll('.panel h2'))"
                            ".map(function (e) { return e.textContent; })")  # fmt: skip
        assert any(HOSTILE_INIT in t for t in titles), titles
        for ip, P in enumerate(data["panels"]):
            for k, p in enumerate(P["points"]):
                b.hover(*_cell_centre(b, f"cell-{ip}-{k}"))
                assert f"init={p['point']['init']}" in _text(b, "d-where")
                assert _text(b, "d-stop") == HOSTILE
                assert _text(b, "d-rule").startswith(HOSTILE)
                assert HOSTILE_FEATURE[8:] + " = " in _text(b, "d-features")
                assert _text(b, "d-cmd") == p["cmd"]
                if p["failure"]:
                    assert _text(b, "d-status") == f"{p['status']}: {p['failure']}"
        ip, k = next((ip, k) for ip, P in enumerate(data["panels"])
                     for k, p in enumerate(P["points"]) if p["failure"] == HOSTILE)  # fmt: skip
        b.click(*_cell_centre(b, f"cell-{ip}-{k}"))
        assert _text(b, "d-status").endswith(f": {HOSTILE}")
        assert b.evaluate("window.pwned === undefined")
        assert b.evaluate("document.querySelectorAll('img').length") == 1  # d-img alone
        assert b.evaluate("document.querySelectorAll('script').length") == 2
        assert b.evaluate("document.querySelectorAll('[onerror]').length") == 0


@pytest.mark.parametrize(
    "text", ["{[ not: yaml", "- a list\n- not a mapping\n",
             "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
                 f"{n}: &{n} [{', '.join(['*' + p] * 10)}]\n"
                 for p, n in zip("abcdefg", "bcdefgh", strict=True))],  # 10^8 nodes
    ids=["not-yaml", "not-a-mapping", "alias-bomb"],
)
def test_a_cube_whose_study_config_is_unreadable_gets_a_page_without_commands(
    study, tmp_path, text
):
    """Issue 36:9: `pgl explore` of a cube whose recorded study config is not a YAML mapping
    (or expands to 10^8 nodes) writes the page, every point on it, without `pgl run` lines."""
    import shutil

    cube = tmp_path / "cube.nc"
    shutil.copy(study / "results/exptiny/cube.nc", cube)
    with xr.open_dataset(cube) as ds:
        ds = ds.load()
    ds.attrs["study_config"] = text
    cube.unlink()
    ds.to_netcdf(cube)
    assert main(["explore", str(cube), "-o", str(tmp_path / "page.html")]) == 0
    pts = [p for P in _data(tmp_path / "page.html")["panels"] for p in P["points"]]
    assert len(pts) == ds["pattern"].size
    assert not any("cmd" in p for p in pts)
