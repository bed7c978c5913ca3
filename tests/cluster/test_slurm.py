"""The cluster path on a real SLURM (tests/cluster/slurm-up: one node, this machine), through the
commands of docs/cluster.md as written (``<study>`` replaced, :data:`FAST`
added): jobs through sbatch with the requests the study computed, Snakemake killed and the
study finished by ``pgl retry`` with no point solved twice, the cube of a local run, and a job
killed for its time limit."""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import signal
import time
from pathlib import Path

import pytest
import xarray as xr

import pglsolver
from pglsolver.io import LABEL_FILE, STATE_FILE, STATUS_FLAGS
from pglsolver.study.batches import balanced
from pglsolver.study.config import grid, load_config, run_params
from pglsolver.study.numerics_rule import rule_enabled
from pglsolver.study.resources import run_seconds, study_solve_resources
from tests.cluster.conftest import ACCOUNT, PARTITION, Study, queue_of, sacct, submitted
from tests.docs.test_snippets import DOCS, blocks, commands
from tests.workflow.conftest import run_snakemake, write_config

RUN_BY = "tests/cluster/test_slurm.py"
DOC_BLOCKS = [b for doc in DOCS for b in blocks(doc) if b.run_by == RUN_BY]
#: every command of the docs run here
DOC_COMMANDS = {c for b in DOC_BLOCKS if b.lang == "bash" for c, _ in commands(b.code)}
#: docs/cluster.md's, in the order it has them
DRY, RUN, RETRY = (c for b in DOC_BLOCKS if b.lang == "bash" and b.doc.name == "cluster.md"
                   for c, _ in commands(b.code))  # fmt: skip
#: the site profile of docs/cluster.md with the test cluster's account and partition
SITE = next(b.code for b in DOC_BLOCKS if b.lang == "yaml")


#: Added to every command: one job per batch (so that each job's request is its batch's), the
#: first status check after 5 s (the plugin's default, 40 s, would make each stage of a small
#: study wait that long).
FAST = ["--group-components", "points=1", "--slurm-init-seconds-before-status-checks", "5"]


#: 4 x 3 x 2 points from noise, N = 16, in batches of 9: the rule's caps (t = 8000 at b = 1,
#: 14630 at b = 8) and dt (0.25, 0.214 at gamma = 3.8) budget 33, 33 and 22 minutes, while
#: the label stop ends every point between t = 10 and 220 (seconds of work in all).
ATLAS: dict = {
    "study": "slurm_atlas",
    "grid": {"omega": [1.5, 2.0, 2.5, 3.0], "gamma": [2.0, 2.9, 3.8], "b": [1.0, 8.0],
             "init": ["noise"]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 8000.0, "steady_tol": None},
    "numerics_rule": {"enabled": True, "b_ref": 4.0, "cap_max": 40000.0},
    "convergence": {"enabled": True, "label_every": 1.0, "label_window": 2.0},
    "theory": {"omega_points": 7, "line7_points": 2},
    "plot": {"dpi": 40},
    "resources": {"batch_size": 9, "other": {"threads": 1, "mem_mb": 800, "runtime": 20}},
}  # fmt: skip
#: the variables a cluster run must reproduce bit for bit (not wall_time, not history)
DETERMINISTIC = ("pattern", "confidence", "status", "converged", "t_reached", "psi_re", "psi_im")


def _expected(cfg: dict, comment: str) -> dict[str, int]:
    """What a job should ask SLURM for (TimelimitRaw, ReqMem in MB, ReqCPUS), from the rules its
    comment names: a rule of resources.other (the merge at least 2 CPUs), or a bundle of
    batches (each solves and labels its points): the sum of their threads and memory, the
    longest one's runtime (Snakemake's group job runs the bundle's batches side by side)."""
    other = cfg["resources"]["other"]
    batches = sorted({int(i) for i in re.findall(r"solve_batch_(\d+)", comment)})
    if not batches:  # the merge reads the point files with two processes (MERGE_THREADS)
        merge = re.match(r"rule_merge(_wildcards|$)", comment)
        cpus = max(other["threads"], 2) if merge else other["threads"]
        return {"runtime": other["runtime"], "mem_mb": other["mem_mb"], "cpus": cpus}
    runs = [run_params(cfg, p) for p in grid(cfg).to_dict("records")]
    cut = balanced([run_seconds(r) for r in runs], cfg["resources"]["batch_size"])  # the workflow's
    batch = [[runs[i] for i in cut[b]] for b in batches]
    if rule_enabled(cfg):  # each batch budgets the steps of its longest point
        solves = [study_solve_resources(cfg, runs=b) for b in batch]
    else:
        solves = [study_solve_resources(cfg, points=len(b)) for b in batch]
    threads = cfg["resources"]["solve"]["threads"]
    return {
        "runtime": max(s["runtime"] for s in solves),
        "mem_mb": sum(s["mem_mb"] for s in solves),
        "cpus": len(batches) * threads,
    }


def _requested(row: dict[str, str]) -> dict[str, int]:
    mem = re.fullmatch(r"(\d+)M\w*", row["ReqMem"])
    assert mem, row
    return {"runtime": int(row["TimelimitRaw"]), "mem_mb": int(mem[1]),
            "cpus": int(row["ReqCPUS"])}  # fmt: skip


def _cube_vars(path):
    with xr.open_dataset(path) as ds:
        names = [v for v in ds.data_vars if v in DETERMINISTIC or v.startswith("feature_")]
        out = ds[names].load()
    out.attrs.pop("history", None)  # the merge's time stamp
    return out


def _contents(paths) -> dict[str, tuple[int, str]]:
    """(inode, content hash) of each file: the same pair later means the same file, not a new
    solve. (Snakemake touches a job's outputs, so a batch that runs again and links its kept
    solves back changes their mtime, not their inode or bytes.)"""
    out = {}
    for p in paths:
        with contextlib.suppress(FileNotFoundError):
            out[str(p)] = (p.stat().st_ino, hashlib.sha256(p.read_bytes()).hexdigest())
    return out


def _finished(root) -> dict[str, tuple[int, str]]:
    """:func:`_contents` of each point's state file that its label follows (solved and
    classified)."""
    return _contents(p.with_name(STATE_FILE) for p in root.glob(f"runs/**/{LABEL_FILE}"))


def test_docs_name_three_commands_and_a_site_profile():
    """The run-by blocks (docs/cluster.md) are a dry run, a run and a retry of one
    study, all through the slurm workflow profile and the site profile, whose account and
    partition the tests replace."""
    assert {DRY, RUN, RETRY} == DOC_COMMANDS
    assert DRY.endswith(" -n")
    assert DRY.removesuffix(" -n") == RUN
    assert RETRY.startswith("pgl retry config/<study>.yaml -- ")
    for cmd in DOC_COMMANDS:
        assert "--profile mysite --workflow-profile workflow/profiles/slurm" in cmd
    assert "slurm_account: myproject" in SITE
    assert "slurm_partition: standard" in SITE


@pytest.fixture(scope="module")
def atlas_local(tmp_path_factory):
    """The cube of the study run locally (the default executor, 2 cores)."""
    work = tmp_path_factory.mktemp("atlas_local")
    cfg = write_config(work / "atlas.yaml", ATLAS)
    run_snakemake(work, cfg, f"results/{ATLAS['study']}/cube.nc")
    return work / "results" / ATLAS["study"] / "cube.nc"


def test_study_killed_on_slurm_is_finished_by_pgl_retry(atlas_local, slurm, one_at_a_time,
                                                        tmp_path):  # fmt: skip
    site = SITE.replace("myproject", ACCOUNT).replace("standard", PARTITION)
    study = Study(tmp_path / "work", ATLAS, site=site)
    cfg, extra = load_config(ATLAS), FAST
    report = [f"study {study.name}: {len(grid(cfg))} points, batches of 9, node {slurm} CPUs"]
    t0 = time.monotonic()

    dry = study.run(DRY, *extra)
    assert dry.returncode == 0, dry.stdout[-3000:]
    assert "Using profiles mysite and workflow specific profile workflow/profiles/slurm" in (
        dry.stdout
    )
    assert not study.root.exists()

    # the run, killed once a batch is solved and classified while others wait or run
    proc = study.start(RUN, *extra, log=tmp_path / "run.log")
    try:
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and proc.poll() is None and not _finished(study.root):
            time.sleep(0.2)
        left = queue_of(study.dir)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    first = (tmp_path / "run.log").read_text()
    finished = _finished(study.root)
    assert finished, first[-3000:]
    assert left, "the run ended before it was killed"
    assert not (study.root / "cube.nc").exists()
    states = {j: r["State"] for j, r in sacct(left).items()}
    report.append(
        f"killed after {time.monotonic() - t0:.0f} s with {len(finished)} points "
        f"finished; jobs left: {states}"
    )

    retry = study.run(RETRY, *extra)
    assert retry.returncode == 0, retry.stdout[-4000:]
    m = re.search(r"cancelled (\d+) SLURM jobs of the interrupted run: (.*)", retry.stdout)
    assert m, retry.stdout[:3000]
    cancelled = re.findall(r"(\d+) \(", m[2])
    report.append(f"pgl retry, done {time.monotonic() - t0:.0f} s after the start: {m[0]}")
    assert set(cancelled) <= set(left)
    assert cancelled
    assert not queue_of(study.dir)  # no job of the study left in the queue
    assert _finished(study.root) == {**_finished(study.root), **finished}  # none recomputed
    assert len(_finished(study.root)) == len(grid(cfg))

    # every job went through sbatch with what the study computed for it
    jobs = {**submitted(first), **submitted(retry.stdout)}
    acct = sacct(jobs)
    assert set(acct) == set(jobs)
    for j in cancelled:
        assert acct[j]["State"].startswith("CANCELLED"), acct[j]
    report.append("job  state      requested (min, MB, CPUs)  computed    rules")
    for j, row in sorted(acct.items(), key=lambda kv: int(kv[0])):
        want, got = _expected(cfg, row["Comment"]), _requested(row)
        report.append(f"{j:>4} {row['State'][:10]:10} {tuple(got.values())!s:26} "
                      f"{tuple(want.values())!s:11} {row['Comment']}")  # fmt: skip
        assert got == want, (j, row)
    solve_rows = [r for r in acct.values() if "solve_batch" in r["Comment"]]
    assert solve_rows
    runtimes = {_requested(r)["runtime"] for r in solve_rows}
    assert min(runtimes) > 20 + 5  # the rule's budgets, above the 5 min floor

    local, cluster = _cube_vars(atlas_local), _cube_vars(study.root / "cube.nc")
    assert {"pattern", "status", "psi_re", "psi_im", "t_reached"} <= set(local.data_vars)
    xr.testing.assert_identical(local, cluster)
    report.append(f"cube identical to the local run's: {sorted(local.data_vars)}")
    print("\n".join(report))


#: 4 x 4 points from noise, N = 64, to t = 2800 without a stop: about 8 s of work each on an
#: idle node, over 2 minutes for the one batch, which SLURM kills 60 to 95 s after its start (it
#: checks time limits every 30 s, then KillWait); at t = 1600 an idle node finished all 16.
SLOW: dict = {
    "study": "slurm_slow",
    "grid": {"omega": [0.5, 0.75, 1.0, 1.25], "gamma": [2.0, 2.5, 3.0, 3.5], "init": ["noise"]},
    "mesh": {"L": 20.0, "N": 64},
    "numerics": {"stepper": "etdrk4", "dt": 0.1, "t_end": 2800.0, "steady_tol": None},
    "convergence": {"enabled": False},
    "theory": {"omega_points": 21, "line7_points": 2},
    "plot": {"dpi": 40},
    "resources": {"batch_size": 16},
}


def test_job_killed_for_its_time_limit_is_reported_and_retried(slurm, one_at_a_time, tmp_path):
    """The batch alone in a job (--groups) of 1 minute (--set-resources), no Snakemake retry:
    SLURM kills it and the workflow's output says so; then `pgl retry` (without the site
    profile: the default account) solves the points it had not finished, with the request the
    study computes. Only the cube is made (its target), not the theory and figures."""
    study = Study(tmp_path / "work", SLOW)
    run, retry = (c.replace("--profile mysite ", "") for c in (RUN, RETRY))
    cube = f"results/{study.name}/cube.nc"
    limit = ["--groups", "solve_batch_0=alone", "--set-resources", "solve_batch_0:runtime=1",
             "--retries", "0"]  # fmt: skip
    first = study.run(run, *FAST, *limit, cube)
    assert first.returncode != 0
    # named at the end of the workflow's output (Snakemake's error of a group job omits it)
    m = re.search(r"pglsolver: SLURM job (\d+) \(alone_solve_batch_0\) ended TIMEOUT, limit 1 min",
                  first.stdout)  # fmt: skip
    assert m, first.stdout[-4000:]
    job = m[1]
    row = sacct([job])[job]
    assert row["State"] == "TIMEOUT"
    assert row["TimelimitRaw"] == "1"
    assert "solve_batch_0" in row["Comment"]
    log = submitted(first.stdout)[job]  # the job's log, which Snakemake's error names
    assert f"{log} (check log file(s) for error details)" in first.stdout
    assert "DUE TO TIME LIMIT" in Path(log).read_text()
    kept = _contents(study.root.glob("runs/**/.solved.*.nc"))  # the points solved in time
    assert len(kept) < len(grid(load_config(SLOW)))

    second = study.run(retry, *FAST, cube)
    assert second.returncode == 0, second.stdout[-4000:]
    states = _contents(study.root.glob(f"runs/**/{STATE_FILE}"))
    assert len(states) == 16
    # each kept solve is its point's state file now (the same inode and bytes), not a new solve
    assert len(set(states.values()) & set(kept.values())) == len(kept)
    with pglsolver.open_cube(study.root / "cube.nc") as ds:
        assert int((ds["status"] == STATUS_FLAGS["ok"]).sum()) == 16
        assert float(ds["t_reached"].min()) == pytest.approx(SLOW["numerics"]["t_end"])
    acct = sacct(submitted(second.stdout))
    again = {j: _requested(r) for j, r in acct.items() if "solve_batch_0" in r["Comment"]}
    assert [r["State"] for r in acct.values()] == ["COMPLETED"] * len(acct)
    for r in acct.values():
        assert _requested(r) == _expected(load_config(SLOW), r["Comment"]), r
    print(
        f"job {job}: {row['State']} at a limit of {row['TimelimitRaw']} min, {len(kept)} of 16 "
        f"points solved in time; pgl retry: job {again} solved the others, kept those"
    )
