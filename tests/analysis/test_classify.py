"""The classifier: labels of synthetic patterns and their invariance, settings, label files."""

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.amplitude import AMPLITUDE_INFO
from pglsolver.analysis.classify import (
    CLASSIFIER_VERSION,
    ClassifierSettings,
    Label,
    classify,
    classify_file,
    label_dataset,
    theory_point,
)
from pglsolver.analysis.patterns import PATTERN_FLAGS, class_names
from pglsolver.analysis.synthetic import SYNTHETIC_PATTERNS, Transform, synthetic
from pglsolver.cli import main
from pglsolver.errors import RunFileError
from pglsolver.io import CONVENTIONS, grid_coords

TRANSFORMS = [
    Transform(),
    Transform(shift=(13.7, 41.2)),
    Transform(mirror=True),
    Transform(flip=True),
    Transform(noise=0.05),
    Transform(n=64),
    Transform(n=512),
    Transform(length=160.0, n=256),
]


def test_every_class_has_a_synthetic_pattern():
    """The classifier's tests need an example of every class the classifier can give."""
    assert set(SYNTHETIC_PATTERNS) == set(class_names())


@pytest.mark.parametrize("kind", class_names())
def test_label_invariant_under_translation_mirror_sign_noise_mesh(kind):
    labels = []
    for t in TRANSFORMS:
        psi, box = synthetic(kind, t, seed=3)
        labels.append(classify(psi, box).pattern)
    assert labels == [kind] * len(TRANSFORMS)


@pytest.mark.parametrize("kind", ["stripes", "hexagons", "squares", "mixed"])
def test_label_invariant_under_arbitrary_rotation(kind):
    # the rotated wavevector set is built analytically (snapped to the box's lattice)
    for angle in (0.0, 0.3, 0.77, 1.234, 2.9):
        psi, box = synthetic(kind, Transform(angle=angle, n=128), seed=5)
        lab = classify(psi, box)
        assert lab.pattern == kind, (angle, lab.reason)


def test_hexagon_up_down_is_a_feature_and_flip_keeps_the_class():
    up = down = None
    for seed in range(10):
        psi, box = synthetic("hexagons", Transform(), seed=seed)
        lab = classify(psi, box)
        assert lab.pattern == "hexagons"
        if lab.features["hex_skewness"] > 0:
            up = (psi, box)
        else:
            down = (psi, box)
    assert up is not None
    assert down is not None


def test_super_oscillon_count():
    for seed in range(4):
        psi, box = synthetic("super_oscillons", Transform(), seed=seed)
        lab = classify(psi, box)
        assert lab.pattern == "super_oscillons"
        assert 1 <= lab.features["n_spots"] <= 4


def test_confidence_range_and_features_are_finite():
    psi, box = synthetic("labyrinth", Transform(noise=0.05), seed=1)
    lab = classify(psi, box)
    assert 0.0 <= lab.confidence <= 1.0
    # without omega, gamma only the flat-state features are NaN; with them all are finite
    assert {k for k, v in lab.features.items() if not np.isfinite(v)} == set(AMPLITUDE_INFO)
    lab = classify(psi, box, omega=2.0, gamma=2.9, b=4.0)
    assert all(np.isfinite(v) for v in lab.features.values())


def test_settings_reject_unknown_key_and_accept_overrides():
    with pytest.raises(ValueError, match="'none_abs3'"):
        ClassifierSettings(none_abs3=1.0)
    st = ClassifierSettings(none_abs2=10.0)
    assert st.none_abs2 == 10.0
    psi, box = synthetic("flat", Transform(), seed=0)  # mean |psi|^2 < 2 < 10 -> none
    assert classify(psi, box, settings=st).pattern == "none"
    with pytest.raises(ValueError, match="not a number"):
        ClassifierSettings(flat_modulation="abc")
    for bad in (-1, 0):  # issue 12: `--set min_periods=-1` was accepted silently
        with pytest.raises(ValueError, match=rf"min_periods={bad}.*must be > 0"):
            ClassifierSettings(min_periods=bad)


def test_classify_rejects_nan():
    psi = np.ones((32, 32), complex)
    psi[3, 4] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        classify(psi, (10.0, 10.0))


def _plain_file(path, psi, L, attrs=None):
    n = psi.shape[0]
    coords = grid_coords(L, L, n, n)
    ds = xr.Dataset(
        {"psi_re": (("y", "x"), psi.real), "psi_im": (("y", "x"), psi.imag)}, coords=coords
    )
    ds.attrs = attrs or {}
    ds.to_netcdf(path)
    return path


def test_classify_file_writes_cf_label_next_to_run_file(tmp_path):
    psi, _ = synthetic("stripes", Transform(length=80.0), seed=2)
    attrs = {"omega": 1.2, "gamma": 1.4, "b": 4.0, "status": "not_converged"}
    run = _plain_file(tmp_path / "run.nc", psi, 80.0, attrs)
    lab = classify_file(run)
    assert lab.pattern == "stripes"
    out = tmp_path / "run.label.nc"
    with xr.open_dataset(out, mask_and_scale=False) as ds:
        assert ds.attrs["Conventions"] == CONVENTIONS
        assert ds["pattern"].dtype == np.int8
        assert int(ds["pattern"]) == PATTERN_FLAGS["stripes"]
        assert list(ds["pattern"].attrs["flag_values"]) == list(PATTERN_FLAGS.values())
        assert ds["pattern"].attrs["flag_meanings"].split() == list(PATTERN_FLAGS)
        assert int(ds["converged"]) == 0
        assert 0 <= float(ds["confidence"]) <= 1
        assert "units" in ds["feature_k_dom"].attrs
        assert float(ds["feature_k_dom"]) == pytest.approx(lab.features["k_dom"])
        assert ds.attrs["gamma"] == 1.4


def test_cli_prints_pattern_first_and_plain_file_box_from_coords(tmp_path, capsys):
    psi, _ = synthetic("hexagons", Transform(length=128.0, n=128), seed=4)
    f = _plain_file(tmp_path / "other_solver.nc", psi, 128.0)
    assert main(["classify", str(f)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "pattern: hexagons"
    assert out[1].startswith("confidence: ")
    assert (tmp_path / "other_solver.label.nc").exists()


@pytest.mark.parametrize("case", ["not_netcdf", "missing", "nan"])
def test_cli_bad_input_exits_2(tmp_path, capsys, case):
    f = tmp_path / "bad.nc"
    if case == "not_netcdf":
        f.write_text("hello")
    elif case == "missing":
        xr.Dataset({"rho": (("y", "x"), np.zeros((8, 8)))}).to_netcdf(f)
    else:
        psi = np.ones((16, 16), complex)
        psi[2, 2] = np.nan
        _plain_file(f, psi, 10.0)
    assert main(["classify", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pgl classify: error: ")
    assert not (tmp_path / "bad.label.nc").exists()


def test_cli_unknown_setting_exits_2(tmp_path, capsys):
    psi, _ = synthetic("flat", Transform(n=32, length=20.0), seed=0)
    f = _plain_file(tmp_path / "r.nc", psi, 20.0)
    assert main(["classify", "--set", "bogus=1", str(f)]) == 2
    assert "bogus" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("status", "flag"), [("ok", 1), ("provisional", 0), ("not_converged", 0), (None, 0)]
)
def test_converged_only_for_status_ok_and_version_stamped(status, flag):
    attrs = {"omega": 1.0} if status is None else {"status": status, "omega": 1.0}
    ds = label_dataset(Label("flat", 0.9, {"mean_abs2": 1.0}), attrs)
    assert int(ds["converged"]) == flag
    assert isinstance(CLASSIFIER_VERSION, str)
    assert ds.attrs["classifier_version"] == CLASSIFIER_VERSION


def test_theory_point_only_for_plain_eq1_runs():
    base = {"omega": 2.0, "gamma": 2.9, "b": 4.0}
    assert theory_point(base) == (2.0, 2.9, 4.0)
    assert theory_point({**base, "model": "pgle", "eps": 0.0, "q": float("nan")}) is not None
    assert theory_point({**base, "model": "density"}) is None
    assert theory_point({**base, "eps": 0.002}) is None
    assert theory_point({**base, "q": 0.1}) is None
    assert theory_point({"omega": 2.0}) is None
    assert theory_point({"omega": 2.0, "gamma": 2.9}) == (2.0, 2.9, None)


def test_label_dataset_roundtrip_fields():
    lab = Label("flat", 0.9, {"mean_abs2": 1.0})
    ds = label_dataset(lab, {"status": "ok", "omega": 1.0})
    assert int(ds["converged"]) == 1
    assert ds["feature_mean_abs2"].attrs["units"] == "1"
    with pytest.raises(ValueError, match="unknown class"):
        label_dataset(Label("blob", 0.5, {}), {})


def test_read_errors_are_runfile_errors(tmp_path):
    with pytest.raises(RunFileError):
        classify_file(tmp_path / "nothing.nc")


def test_classifier_version_is_light():
    """CLASSIFIER_VERSION lives in the light settings module (the classify rule reads it while
    Snakemake builds the DAG): importing it and the study's planning modules loads no scipy."""
    import subprocess
    import sys

    code = ("import sys, pglsolver.study.config, pglsolver.study.layout; "
            "from pglsolver.analysis.settings import CLASSIFIER_VERSION; "
            "print(CLASSIFIER_VERSION, 'scipy' in sys.modules)")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()  # fmt: skip
    assert out == [CLASSIFIER_VERSION, "False"]


def test_features_take_the_settings_whole():
    """extract_features and amplitude_features read their parameters from one
    ClassifierSettings (its defaults are the only ones): a changed field changes the features
    it governs, and no other default exists (no keyword parameters besides settings)."""
    import inspect

    from pglsolver.analysis.amplitude import amplitude_features
    from pglsolver.analysis.features import extract_features

    for f in (extract_features, amplitude_features):
        params = inspect.signature(f).parameters.values()
        kw = {p.name: p.default for p in params if p.kind == p.KEYWORD_ONLY}
        assert kw.pop("settings") is None
        assert set(kw) <= {"theta"}
    n, L = 64, 40.0
    x = np.arange(n) * L / n
    X, _ = np.meshgrid(x, x)
    psi = (0.05 + np.cos(2 * np.pi * 5 * X / L)).astype(complex)
    base = extract_features(psi, (L, L))
    assert base == extract_features(psi, (L, L), settings=ClassifierSettings())
    quiet = extract_features(psi, (L, L), settings=ClassifierSettings(quiet_level=0.9))
    assert quiet["quiet_fraction"] > base["quiet_fraction"]


def test_label_file_records_the_settings_it_was_decided_with(tmp_path):
    """A study's classify job (pglsolver.study.jobs.classify_point, the config's classifier
    overrides) writes every setting, defaults and overrides alike, into the label file.
    Thresholds above the stripes' coherence (1.0) and their 7.2 wavelengths turn the label
    into mixed, and the file says which thresholds did it."""
    import dataclasses
    import json

    from pglsolver.study.jobs import classify_point

    psi, _ = synthetic("stripes", Transform(length=80.0), seed=2)
    attrs = {"omega": 1.2, "gamma": 1.4, "b": 4.0, "status": "ok"}
    run = _plain_file(tmp_path / "run.nc", psi, 80.0, attrs)
    defaults = dataclasses.asdict(ClassifierSettings())
    labels = {}
    above = {"min_periods": 10.0, "coherence_min": 1.5, "roll_coherence_min": 1.5}
    for name, overrides in (("a", {}), ("b", above)):
        labels[name] = classify_point(run, tmp_path / f"{name}.nc", overrides)
        with xr.open_dataset(tmp_path / f"{name}.nc") as ds:
            assert json.loads(ds.attrs["classifier_settings"]) == {**defaults, **overrides}
    assert labels["a"] == "stripes"
    assert labels["b"] == "mixed"
