"""Shared test settings: headless plotting, strict floating point, a seeded rng, and no wait
for an absent SLURM controller."""

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

TESTS = Path(__file__).parent
#: Test folders whose every test runs Snakemake or a cluster (seconds to minutes each): marked
#: ``slow``, so ``pytest -m "not slow"`` is the inner loop (CI runs everything). Single slow
#: modules elsewhere set ``pytestmark = pytest.mark.slow`` themselves.
SLOW_FOLDERS = ("workflow", "cluster")


def _folder(item) -> str | None:
    try:
        return Path(item.fspath).resolve().relative_to(TESTS).parts[0]
    except ValueError:
        return None


def pytest_configure(config):
    """Under ``-n`` (pytest-xdist), hand out whole files (``--dist loadfile``, unless another
    ``--dist`` is given) in the collection's order: a workflow module's study fixture is then
    made once, not once per worker, and the longest files go first."""
    if getattr(config.option, "dist", None) == "load":  # xdist's default under -n
        config.option.dist = "loadfile"
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False  # keep the order of pytest_collection_modifyitems


def pytest_collection_modifyitems(config, items):
    """Mark the slow folders' tests, and order them first: the cluster's tests (minutes of
    queue waits in one file), then the workflow's, so that no worker is left finishing them
    alone at the end."""
    for item in items:
        if _folder(item) in SLOW_FOLDERS:
            item.add_marker(pytest.mark.slow)
    first = {name: i for i, name in enumerate(("cluster", "workflow"))}
    items[:] = sorted(items, key=lambda item: first.get(_folder(item), len(first)))


def _controller_down() -> bool:
    """SLURM's client is installed here but no slurmctld runs on this machine."""
    if shutil.which("scontrol") is None:
        return False
    return subprocess.run(["pgrep", "-x", "slurmctld"], capture_output=True).returncode != 0


@pytest.fixture(scope="session", autouse=True)
def _no_slurm_wait():
    """Where SLURM's client is installed without a controller (the test cluster of
    tests/cluster is down), the SLURM executor plugin's ``scontrol show config`` waits 9 s for
    its timeout at every Snakemake start; an ``scontrol`` that fails at once, as on a machine
    without SLURM, takes its place on PATH for the session's subprocesses."""
    if not _controller_down():
        yield
        return
    with tempfile.TemporaryDirectory(prefix="pgl-no-slurm-") as shim:
        fake = Path(shim) / "scontrol"
        fake.write_text("#!/bin/sh\necho 'slurm_load_ctl_conf error: no controller' >&2\nexit 1\n")
        fake.chmod(0o755)
        old = os.environ["PATH"]
        os.environ["PATH"] = f"{shim}{os.pathsep}{old}"
        yield
        os.environ["PATH"] = old


@pytest.fixture(autouse=True)
def _strict_floats():
    """Any floating-point overflow, division by zero or invalid operation fails the test."""
    old = np.seterr(all="raise", under="ignore")
    yield
    np.seterr(**old)


@pytest.fixture
def rng():
    """A seeded generator, so every random test repeats exactly."""
    return np.random.default_rng(12345)
