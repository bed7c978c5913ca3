"""Every registered model's declared facts against what the solver does with it.

The tests iterate :data:`pglsolver.numerics.models.MODELS`: a model's file fields are those of
its run file, its flat state is a steady uniform solution of its own right-hand side, its
onset is where its trivial state's growth rate crosses zero, its declared parameters are its
coefficients (checked as declared), and the study's views (MODEL_KEYS, MODEL_AXES, ...) are
what the classes declare. tests/study/test_declared_parameters.py: the schema, the flags and
the axis attributes built from the declarations.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pglsolver.errors import ParameterError
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.models import MODELS, FieldSetup, build_model, is_eq1
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.study.points import DERIVED_AXES, MODEL_AXES, ONSET_MODELS
from pglsolver.study.schema import EQ1_LINE_MODELS, MODEL_KEYS, schema

#: parameters of each model where it has flat states (s = √(γ² − ω²) > 1 for eq1's)
EXAMPLES = {
    "pgle": {"omega": 1.0, "gamma": 2.5, "b": 4.0},
    "sh": {"delta": 1.0},
    "density": {"omega": 1.0, "gamma": 2.5, "b": 4.0, "zeta": 1.0, "beta": 1.0},
}
NAMES = list(MODELS)
NUMPY = FieldSetup(kernels="numpy")


def spec_of(name: str, **kw) -> RunSpec:
    return RunSpec.from_dict({"model": name, **EXAMPLES[name], "L": 20.0, "N": 16, "dt": 0.05,
                              "t_end": 0.5, "seed": 3, **kw})  # fmt: skip


def test_every_model_has_an_example():
    """A new model gets its example parameters here, so the tests below run it too."""
    assert set(EXAMPLES) == set(MODELS)


@pytest.mark.parametrize("name", NAMES)
def test_declared_parameters_are_the_coefficients(name):
    """The coefficients among a model's declared parameters are the fields of its
    coefficients class, in order: a required one has no default there, any other the declared
    default; a derived axis sets a coefficient, an axis the equation does not take has a
    default; the file fields start with ψ and hold every component."""
    cls = MODELS[name]
    fields = dataclasses.fields(cls.params_class)
    coefficients = [p for p in cls.parameters if p.coefficient]
    assert [p.name for p in coefficients] == [f.name for f in fields]
    for p, f in zip(coefficients, fields, strict=True):
        has_default = f.default is not dataclasses.MISSING
        assert has_default == (not p.required), p.name
        if has_default:
            assert f.default == p.default, p.name
        assert p.required or p.default is not None, p.name
        assert p.long_name, p.name
        assert p.description, p.name
    for p in cls.parameters:
        assert p.sets is None or p.sets in {f.name for f in fields}
        assert p.runs or p.default is not None
    assert set(cls.grid_axes()) >= set(cls.optional_axes()) | set(cls.derived_axes())
    assert cls.file_fields[:2] == ("psi_re", "psi_im")
    assert set(cls.components) <= set(cls.file_fields)
    assert cls.components[: cls.psi_components()] == ("psi_re", "psi_im")[: cls.psi_components()]


@pytest.mark.parametrize("name", NAMES)
def test_coefficients_refuse_what_the_declarations_refuse(name):
    """Each coefficient is checked as declared: a non-number (or a value out of its choices),
    NaN, and a value below its bound are refused naming the parameter."""
    cls = MODELS[name]
    good = {**EXAMPLES[name]}
    for p in (p for p in cls.parameters if p.coefficient):
        bad = [p.choices[0] + "?"] if p.choices else ["x", math.nan, True]
        if p.minimum is not None:
            bad.append(p.minimum - 0.5)
        if p.exclusive_minimum is not None:
            bad.append(p.exclusive_minimum)
        for value in bad:
            with pytest.raises(ParameterError) as err:
                cls.params_class(**{**good, p.name: value})
            assert err.value.field == p.name


def test_study_views_are_the_classes_facts():
    """MODEL_KEYS, MODEL_AXES, EQ1_LINE_MODELS, ONSET_MODELS, DERIVED_AXES and the schema's
    model names are what the registered classes declare, nothing more."""
    studied = [n for n, c in MODELS.items() if c.studied]
    assert {n: MODELS[n].config_keys() for n in studied} == MODEL_KEYS
    optional = {n: MODELS[n].optional_axes() for n in studied if MODELS[n].optional_axes()}
    assert optional == MODEL_AXES
    assert tuple(n for n in MODELS if is_eq1(n)) == EQ1_LINE_MODELS
    assert tuple(n for n, c in MODELS.items() if c.has_onset) == ONSET_MODELS
    assert {a for c in MODELS.values() for a in c.derived_axes()} < set(DERIVED_AXES)
    props = schema()["properties"]["model"]["properties"]
    assert props["name"]["enum"] == studied == list(MODEL_KEYS)


@pytest.mark.parametrize("name", NAMES)
def test_run_file_holds_the_declared_fields(name):
    """A run's fields are the model's file fields, in order; a field that is no component is
    zero; reading them back gives the final state (file_form then from_file)."""
    spec = spec_of(name)
    ds = run(spec, progress=False)
    cls = MODELS[name]
    assert [v for v in ds.data_vars if ds[v].dims == ("y", "x")] == list(cls.file_fields)
    for f in set(cls.file_fields) - set(cls.components):
        assert not np.any(ds[f].values)
    psi = ds.psi_re.values + 1j * ds.psi_im.values
    others = {n: ds[n].values for n in cls.components if n not in ("psi_re", "psi_im")}
    X = cls.from_file(psi, others, spec.params)
    assert X.shape == (len(cls.components), 16, 16)
    for n, f in cls.file_form(X).items():
        np.testing.assert_array_equal(f, ds[n].values)


@pytest.mark.parametrize("name", NAMES)
def test_flat_frame_is_a_steady_uniform_state(name):
    """ψ = ±R e^{iθ} (the others uniform) makes the model's right-hand side L(0) X + N(X) + F
    vanish: the declared flat state solves the model's own equation."""
    spec = spec_of(name)
    cls = MODELS[name]
    R, theta = cls.flat_frame(spec.params)
    grid = Grid(spec.domain)
    model = build_model(name, spec.params, grid, NUMPY)
    for sign in (1, -1):
        X = cls.compose(spec.params, np.full(grid.shape, sign * R), theta)
        rhs = model.nonlinear(X, np.empty_like(X)) + model.forcing()[:, None, None]
        for comps, symbol in model.linear_blocks(np.zeros(1)):
            rhs[list(comps)] += np.einsum("ij,jyx->iyx", symbol[0], X[list(comps)])
        assert np.max(np.abs(rhs)) < 1e-12


@pytest.mark.parametrize("name", NAMES)
def test_noise_goes_to_psi_only(name):
    """A noise start: the ψ components carry the seeded noise (RMS ``noise``), the others are
    their uniform values."""
    spec = spec_of(name, init="noise", noise=0.01)
    cls = MODELS[name]
    X = make_initial(spec, Grid(spec.domain))
    n = cls.psi_components()
    for c in range(n):
        assert np.sqrt(np.mean(X[c] ** 2)) == pytest.approx(0.01)
    uniform = cls.uniform_values(spec.params)
    for c, comp in enumerate(cls.components[n:], start=n):
        assert np.all(X[c] == uniform[comp])


def _trivial_growth(model, k2: np.ndarray, X0: np.ndarray) -> float:
    """The largest growth rate over k² of small ψ perturbations of the uniform state X0, from
    the linear blocks and a finite-difference Jacobian of N at X0 (N pointwise in ψ there)."""
    h = 1e-7
    n0 = model.nonlinear(X0.copy(), np.empty_like(X0))[:2, 0, 0]
    J = np.empty((2, 2))
    for j in range(2):
        Xp = X0.copy()
        Xp[j] += h
        J[:, j] = (model.nonlinear(Xp, np.empty_like(Xp))[:2, 0, 0] - n0) / h
    (comps, M), *_ = model.linear_blocks(k2)
    assert comps == (0, 1)
    return float(np.max(np.linalg.eigvals(M + J).real))


@pytest.mark.parametrize("name", [n for n, c in MODELS.items() if c.has_onset])
def test_onset_is_where_the_trivial_state_turns_unstable(name):
    """γ = onset_gamma(ε) puts the trivial state ψ = 0 at its instability threshold: the
    largest growth rate over k is 0 at ε = 0, negative below and positive above."""
    cls = MODELS[name]
    par = {**EXAMPLES[name], "rho0": 0.5}
    k2 = np.linspace(0.0, 4.0, 20001)
    rates = []
    for eps in (-0.05, 0.0, 0.05):
        gamma = cls.onset_gamma(eps, par["omega"], par["b"], par)
        spec = RunSpec.from_dict({"model": name, **par, "gamma": gamma, "L": 20.0, "N": 16,
                                  "dt": 0.1, "t_end": 1.0})  # fmt: skip
        grid = Grid(spec.domain)
        model = build_model(name, spec.params, grid, NUMPY)
        X0 = cls.compose(spec.params, np.zeros(grid.shape), 0.0)
        rates.append(_trivial_growth(model, k2, X0))
    assert rates[0] < 0 < rates[2]
    assert abs(rates[1]) < 1e-4


@pytest.mark.parametrize("name", [n for n, c in MODELS.items() if c.derived_axes()])
def test_derived_axes_invert_their_definition(name):
    """The density model's K = ζρ0/β: derived_value('K') gives the ζ with that K."""
    cls = MODELS[name]
    par = {"beta": 0.5, "rho0": 2.0}
    zeta = cls.derived_value("K", 3.0, par)
    assert zeta * par["rho0"] / par["beta"] == pytest.approx(3.0, rel=1e-14)


def test_no_model_name_switch_outside_the_models():
    """Outside pglsolver/numerics/models no code compares anything with a model's name (==,
    !=, in, match): what differs between models is asked of the model's class."""
    import ast
    from pathlib import Path

    pkg = Path(__file__).resolve().parents[2] / "pglsolver"
    names = set(MODELS)

    def named(node: ast.AST) -> bool:
        if isinstance(node, ast.Constant):
            return node.value in names
        if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
            return any(named(e) for e in node.elts)
        return False

    found = []
    for path in sorted(pkg.rglob("*.py")):
        if (pkg / "numerics" / "models") in path.parents:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Compare) and any(map(named, [node.left, *node.comparators])):
                found.append(f"{path.relative_to(pkg)}:{node.lineno}")
            elif isinstance(node, ast.match_case) and named(getattr(node.pattern, "value", None)):
                found.append(f"{path.relative_to(pkg)}:{node.pattern.lineno}")
    assert found == []
