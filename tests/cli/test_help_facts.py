"""What the help texts and the schema say about a default is what the code does."""

from __future__ import annotations

import math

import pytest

from pglsolver.numerics import kernels
from pglsolver.study.schema import schema


def _kernels_help() -> str:
    from pglsolver.cli import build_parser

    parser = build_parser("run")
    run = next(a for a in parser._actions if hasattr(a, "choices") and a.choices)
    flag = next(a for a in run.choices["run"]._actions if "--kernels" in a.option_strings)
    return " ".join(flag.help.split())


def test_kernels_auto_is_described_by_its_mesh_threshold(monkeypatch) -> None:
    """`auto` compiles from N = 128 (AUTO_MIN_POINTS points) up and runs numpy below; the
    `pgl run --kernels` help and the config schema say so, not "numba where installed"."""
    if not kernels.available():
        pytest.skip("numba is not installed")
    monkeypatch.delenv(kernels.ENV, raising=False)
    n = math.isqrt(kernels.AUTO_MIN_POINTS)
    assert n == 128
    assert kernels.resolve("auto", n * n) == "numba"
    assert kernels.resolve("auto", (n - 2) ** 2) == "numpy"
    assert f"N = {n}), numpy below" in _kernels_help()
    desc = schema()["properties"]["numerics"]["properties"]["kernels"]["description"]
    assert f"N = {n} and more, numpy below" in desc
