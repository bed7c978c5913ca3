"""The paper workflow's sequence study end to end on a tiny box (workflow/rules/paper.smk)."""

from __future__ import annotations

import copy
import json

import numpy as np
import xarray as xr

from pglsolver.paper.page import FIGURE_ORDER, render_page
from tests.workflow.conftest import TINY, job_counts, run_snakemake, stage_jobs, write_config

SEQ = {"run": {"model": "pgle", "omega": 2.0, "gamma": 2.9, "b": 4.0, "L": 30.0, "N": 32,
               "dt": 0.1, "stepper": "split", "init": "interface", "seed": 1, "noise": 0.05},
       "times": [2.0, 5.0], "series_every": 1.0, "title": "tiny", "start": "two walls"}  # fmt: skip


def test_a_sequence_runs_once_and_gives_its_panels_series_and_numbers(tmp_path):
    cfg = copy.deepcopy(TINY)
    cfg["paper"] = {"out": "docs/paper_out", "page": "docs/paper.md", "dpi": 40,
                    "sequences": {"interf_fig": SEQ}}  # fmt: skip
    conf = write_config(tmp_path / "paper.yaml", cfg)
    outs = [f"docs/paper_out/interf_fig{s}" for s in (".png", "_series.png", ".json")]
    proc = run_snakemake(tmp_path, conf, *outs)
    counts = job_counts(proc.stdout)
    assert counts.get("paper_sequence") == 1
    assert counts.get("paper_figure_interf_fig") == 1
    assert stage_jobs(counts, "solve") == 0  # no study point was needed
    ds = xr.load_dataset(tmp_path / "results/tiny/sequences/interf_fig.nc")
    np.testing.assert_allclose(ds["t_snap"].values, [2.0, 5.0])
    assert ds.sizes["t_series"] == 5
    numbers = json.loads((tmp_path / "docs/paper_out/interf_fig.json").read_text())
    assert [s["t"] for s in numbers["snapshots"]] == [2.0, 5.0]
    assert numbers["start"] == "two walls"
    assert numbers["params"]["gamma"] == 2.9
    page = render_page({"interf_fig": numbers})
    assert "![Fig. interf_fig](paper/interf_fig.png)" in page
    assert "| t = 5 |" in page
    assert "two walls" in page
    assert page.count("not made in this run") == len(FIGURE_ORDER) - 1
    again = run_snakemake(tmp_path, conf, *outs)
    assert "Nothing to be done" in again.stdout
