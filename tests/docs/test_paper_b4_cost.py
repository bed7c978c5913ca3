"""config/paper_b4.yaml's measured cost is one number wherever the docs quote it: the committed
profile of the from-empty run (benchmarks/study_profiles/paper_b4_v5.json), its wall time,
CPU, Σ solve and efficiency, and the batch size it ran with."""

from __future__ import annotations

import json
import re

import yaml

from tests.docs.test_quoted_numbers import ROOT, text

PROFILE = json.loads((ROOT / "benchmarks/study_profiles/paper_b4_v5.json").read_text())
PAGE = " ".join(text("docs/paper_b4.md").split())


def _wall() -> str:
    minutes, seconds = divmod(round(PROFILE["wall_s"]), 60)
    return f"{minutes} min {seconds} s"


def test_the_page_quotes_the_committed_profile() -> None:
    assert PROFILE["config"] == "config/paper_b4.yaml"
    assert PROFILE["points"] == 1692  # the solved points of both starts
    assert f"**{_wall()}** wall, {PROFILE['study_cpu_s']:.0f} s CPU" in PAGE
    share = PROFILE["other_processes_cpu_s"] / (PROFILE["cores"] * PROFILE["wall_s"])
    assert f"other processes used {100 * share:.1f} % of the machine" in PAGE
    assert f"The points' solves sum to {PROFILE['solve_sum_s']:.0f} s, so " in PAGE
    assert f"so {PROFILE['efficiency']:.2f} of the two cores' time goes to solving" in PAGE


def test_the_wall_time_agrees_wherever_quoted() -> None:
    wall = _wall()
    assert f"| {wall} on 2 cores |" in text("README.md")
    workflow = " ".join(text("docs/workflow.md").split())
    assert f"### Cost of `config/paper_b4.yaml` (run here: {wall})" in workflow
    assert f"the figures included), took {wall} on this" in workflow
    performance = " ".join(text("docs/performance.md").split())
    assert f"{wall} wall, efficiency {PROFILE['efficiency']:.2f}" in performance


def test_the_batch_size_quoted_is_the_configs() -> None:
    config = yaml.safe_load((ROOT / "config/paper_b4.yaml").read_text())
    size = config["resources"]["batch_size"]
    assert f"cap t = 1000, batches of {size} points." in PAGE
    jobs = int(re.search(r"solve-batch \((\d+) jobs\)", (ROOT / "benchmarks/study_profiles/"
                                                          "paper_b4_v5.md").read_text())[1])
    assert jobs == -(-2046 // size)  # the profile ran with the config's batches
    assert f"per batch of {size}, {jobs} jobs)" in PAGE
