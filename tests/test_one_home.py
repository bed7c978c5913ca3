"""What has one home in the package is computed or written there only: s(ω, γ) and "has flat
states", "a finite number or an error naming the field", the CF ``Conventions`` string, and
the writes of result files (through the atomic writers).

Each claim is checked twice: the home gives the right answer (against an independent
computation or the behaviour a user sees), and a scan of the package's source finds no second
home.
"""

from __future__ import annotations

import ast
import math
import re
from pathlib import Path

import numpy as np
import pytest

from pglsolver.errors import ParameterError, QueryError, finite_number
from pglsolver.theory._common import TheoryError, has_flat_states, s_of

PKG = Path(__file__).resolve().parents[1] / "pglsolver"


def sources(*exclude: str):
    """(relative path, source) of every module of the package but ``exclude``."""
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG).as_posix()
        if rel not in exclude:
            yield rel, path.read_text()


# --- s(ω, γ) = √(γ² − ω²) (eq2a) and s > 1


def test_s_is_the_root_of_gamma_squared_minus_omega_squared():
    """s(3, 5) = 4 exactly (a Pythagorean triple), NaN where γ < |ω|, 0 at γ = |ω|; arrays
    broadcast; the flat states exist for s > 1 only (γ = √2 at ω = 1 is s = 1: none)."""
    assert s_of(3.0, 5.0) == 4.0
    assert math.isnan(s_of(2.0, 1.0))
    assert s_of(1.5, 1.5) == 0.0
    np.testing.assert_array_equal(s_of(np.array([0.0, 3.0, 4.0]), 5.0), [5.0, 4.0, 3.0])
    assert has_flat_states(0.0, 1.5)
    assert not has_flat_states(1.0, math.sqrt(2.0) - 1e-12)
    assert not has_flat_states(2.0, 1.0)
    np.testing.assert_array_equal(has_flat_states(1.0, np.array([1.0, 1.5, 3.0])),
                                  [False, True, True])  # fmt: skip


#: γ² − ω² spelled out: ``gamma**2 - omega**2``, ``gamma * gamma - omega * omega`` (any prefix,
#: ``p.gamma``), and the other way round.
_S2 = re.compile(
    r"(\w+\.)?(gamma|omega)\s*(\*\*\s*2|\*\s*(\w+\.)?(gamma|omega))\s*-\s*"
    r"(\w+\.)?(gamma|omega)\s*(\*\*\s*2|\*\s*(\w+\.)?(gamma|omega))"
)


def test_s_is_computed_in_its_home_only():
    """No module but pglsolver/theory/_common.py writes γ² − ω² (or ω² − γ²) itself: the
    models, the theory, the classifier, the numerics rule and the figures call s_of and
    has_flat_states."""
    found = [f"{rel}: {m.group(0)}" for rel, text in sources("theory/_common.py")
             for m in _S2.finditer(text)]  # fmt: skip
    assert found == []


# --- a finite number, or an error naming the field


def _message(fn, *args) -> str:
    with pytest.raises(Exception) as err:  # noqa: PT011 - the class is checked by the caller
        fn(*args)
    return f"{type(err.value).__name__}: {err.value}"


def test_every_finite_check_says_the_same_naming_the_field(tmp_path):
    """Run parameters, flags, grid axes, extra points, queries and theory inputs refuse NaN
    with the same words, the field named and the error of their layer."""
    from pglsolver.cli.checks import finite as flag_finite
    from pglsolver.numerics.validate import finite
    from pglsolver.study.config import load_config
    from pglsolver.study.schema import validate_points
    from pglsolver.theory._common import finite_scalar

    inf_stop = {"omega": [1.0], "gamma": [2.0], "b": {"start": 0.0, "stop": math.inf, "num": 2}}
    point = {"omega": 1.0, "gamma": math.nan, "b": 4.0, "q": 0.0, "Phi": 0.0, "init": "noise",
             "seed": 1}  # fmt: skip
    got = [
        _message(finite, "omega", math.nan),
        _message(flag_finite, "--omega", math.nan),
        _message(load_config, {"grid": {"omega": [math.nan], "gamma": [2.0]}}),
        _message(load_config, {"grid": inf_stop}),
        _message(validate_points, [point], ""),
        _message(finite_number, "gamma", math.nan, QueryError),
        _message(finite_scalar, "omega", math.nan),
    ]
    assert got == [
        "ParameterError: omega=nan: must be a finite number",
        "ParameterError: --omega=nan: must be a finite number",
        "ParameterError: grid.omega[0]=nan: must be a finite number",
        "ParameterError: grid.b.stop=inf: must be a finite number",
        "ParameterError: points[0].gamma=nan: must be a finite number",
        "QueryError: gamma=nan: must be a finite number",
        "TheoryError: omega=nan: must be a finite number",
    ]
    assert issubclass(TheoryError, ValueError)
    assert _message(finite_number, "b", True) == (
        "ParameterError: b=True: must be a real number, not a boolean")
    assert isinstance(ParameterError.naming("x", 1, "r"), ParameterError)


def test_the_finite_check_has_one_home():
    """The words of a refused non-finite number appear in pglsolver/errors.py only: no
    module raises its own "must be finite" (analysis/settings.py's ClassifierSettings, a
    ValueError of its own, aside)."""
    words = re.compile(r"must be finite|must be a finite number|not a finite number")
    found = [rel for rel, text in sources("errors.py", "analysis/settings.py")
             for node in ast.walk(ast.parse(text))
             if isinstance(node, ast.Raise) and words.search(ast.unparse(node))]  # fmt: skip
    assert found == []


# --- the CF version


def test_the_cf_version_is_spelt_once():
    """No string of the package but pglsolver/cf.py names a CF version: every writer takes
    :data:`pglsolver.cf.CONVENTIONS`."""
    found = [f"{rel}:{node.lineno}" for rel, text in sources("cf.py")
             for node in ast.walk(ast.parse(text))
             if isinstance(node, ast.Constant) and isinstance(node.value, str)
             and re.search(r"CF-\d", node.value)]  # fmt: skip
    assert found == []


def test_run_label_and_theory_files_declare_the_one_version(tmp_path):
    """A run file, its label file and a theory-lines file all say CONVENTIONS (the cube's is
    checked with compliance-checker in tests/workflow)."""
    import xarray as xr

    from pglsolver.analysis.classify import classify_file
    from pglsolver.cf import CONVENTIONS
    from pglsolver.numerics.params import RunSpec
    from pglsolver.numerics.solver import run
    from pglsolver.theory.lines import phase_lines

    spec = RunSpec.from_dict({"omega": 1.0, "gamma": 2.5, "b": 4.0, "L": 20.0, "N": 16,
                              "dt": 0.1, "t_end": 0.5})  # fmt: skip
    run(spec, out=tmp_path / "run.nc", progress=False)
    classify_file(tmp_path / "run.nc", out=tmp_path / "run.label.nc")
    lines = phase_lines(np.linspace(0.5, 1.5, 3), 4.0, lines=(1, 2, 3))
    declared = [lines.attrs["Conventions"]]
    for name in ("run.nc", "run.label.nc"):
        with xr.open_dataset(tmp_path / name) as ds:
            declared.append(ds.attrs["Conventions"])
    assert declared == [CONVENTIONS] * 3
    assert CONVENTIONS == "CF-1.8"


# --- every write atomic


def _writes(node: ast.AST) -> str | None:
    """What a call writes a file with, when it writes one directly: ``savefig``,
    ``to_netcdf``, ``write_text``, ``write_bytes``, ``to_csv``/``to_json`` to a path, or
    ``open`` in a writing mode."""
    if not isinstance(node, ast.Call):
        return None
    f = node.func
    name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else ""
    if name in ("savefig", "to_netcdf", "write_text", "write_bytes"):
        return name
    if name in ("to_csv", "to_json") and node.args:
        target = ast.unparse(node.args[0])
        return None if target in ("sys.stdout", "buf") else name
    if name == "open" and isinstance(f, ast.Name):
        modes = list(node.args[1:2]) + [k.value for k in node.keywords if k.arg == "mode"]
        if any(isinstance(m, ast.Constant) and set(str(m.value)) & set("wax+") for m in modes):
            return "open"
    return None


def test_every_write_goes_through_the_atomic_writers():
    """No module but pglsolver/atomic.py and pglsolver/io.py writes a file itself: pictures,
    netCDF files, text and tables go through write_atomic, write_text_atomic, savefig_atomic
    or atomic_path (a kill mid-write leaves the previous file, never a truncated one)."""
    found = [f"{rel}:{node.lineno} {_writes(node)}"
             for rel, text in sources("atomic.py", "io.py")
             for node in ast.walk(ast.parse(text)) if _writes(node)]  # fmt: skip
    assert found == []
