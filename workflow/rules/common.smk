# Common helpers: validate the config (pglsolver.study.config, the same code the CLI and tests
# use), expand the grid into points and their paths (pglsolver.study.points: Paramspace), cut
# them into batches of about equal cost (pglsolver.study.batches), ask the study's kinds
# (pglsolver.study.kinds) for its per-point files and figure jobs, name the study's files and
# hold the one resources table of the rules.
import copy
import shlex
import json
import os
import sys

import pglsolver
from pglsolver.study.jobs import PLAN_ENV, plan_stamp

# The jobs run `python -m pglsolver.cli.job ...`: let that be the interpreter running
# Snakemake (the one with pglsolver installed) even when its environment is not activated,
# e.g. `.venv/bin/snakemake`. A --use-conda environment still comes first on its jobs' PATH.
# Every job, shell and script alike, imports the pglsolver that plans the study: never a
# source tree in its working directory (PYTHONSAFEPATH, as `python -P`), that package's
# folder first (PYTHONPATH); and it refuses to run under another one (PGLSOLVER_PLANNED,
# pglsolver.study.jobs.check_plan).
_path = os.environ["PATH"]
os.environ["PATH"] = os.pathsep.join([os.path.dirname(sys.executable), _path])
os.environ[PLAN_ENV] = plan_stamp()
os.environ["PYTHONSAFEPATH"] = "1"
if not workflow.deployment_settings.deployment_method:  # no conda env with its own install
    _pkg_parent = os.path.dirname(os.path.dirname(os.path.abspath(pglsolver.__file__)))
    os.environ["PYTHONPATH"] = os.pathsep.join(
        [_pkg_parent, *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    )
else:  # a conda environment has its own install: the same version, any folder
    os.environ.setdefault("PYTHONPATH", "")
    os.environ[PLAN_ENV] = "*|" + plan_stamp().split("|", 1)[1]


envvars:
    "PATH",
    "PYTHONPATH",
    "PYTHONSAFEPATH",
    PLAN_ENV,

from pglsolver.io import DRIFT_FILE, LABEL_FILE, STATE_FILE, read_yaml_mapping
from pglsolver.study.config import axis_values, grid, load_config, solve_params, theory_omega
from pglsolver.study.config import previous_state as study_previous_state
from pglsolver.study.points import AXES, SWEEP, paramspace, point_paths
from pglsolver.study.layout import StudyLayout, UnlistedPointsError
from pglsolver.study.provenance import RECHECK_KEY, audit_study, cube_records_config, plan_rechecks
from snakemake.exceptions import WorkflowError
from pglsolver.study.batches import balanced
from pglsolver.study.kinds import config_kinds, figure_jobs, point_files as kind_point_files
from pglsolver.study.resources import run_seconds, study_solve_resources
from pglsolver.study.numerics_rule import rule_enabled
from pglsolver.study.schema import has_eq1_lines

# A study config is read alone, the way `pgl` reads it (pglsolver.study.config.read_config):
# the --configfile files (merged in order) and --config overrides *replace* config/config.yaml
# rather than being merged over it; keys they leave out take the schema's defaults. Without
# --configfile, config/config.yaml (and --config) is the study. A wrong key, type or value
# stops here, before any job, naming the key path and the value.
_raw = (
    copy.deepcopy(dict(workflow.config_settings.overwrite_config))
    if workflow.config_settings.configfiles
    else dict(config)
)
for _f in workflow.config_settings.configfiles:  # as pgl reads them: a key given twice stops
    read_yaml_mapping(_f, "configfile")
config.clear()
config.update(load_config(_raw))

# The validated config as JSON, the merge's params (its job reads it on stdin): the same mapping in
# the same order.
STUDY_CONFIG_JSON = json.dumps(config)

# Every path of the study (runs/, cube.nc, points.nc, theory/, logs/, the figures) comes from
# its layout (pglsolver.study.layout), as in the CLI and the jobs.
LAYOUT = StudyLayout.of(config)
STUDY = str(LAYOUT.root)
GRID = grid(config)

# Before any job: a refined study must not shrink silently. Solved points in runs/ that the
# config no longer lists (a refinement fragment left out of point_files) stop the workflow
# here, unless cube.drop_points says to leave them out (the check pgl merge makes too).
try:
    LAYOUT.check_unlisted(GRID, config["cube"]["drop_points"])
except UnlistedPointsError as _exc:
    raise WorkflowError(str(_exc)) from None
# Before any job (pglsolver.study.provenance, reading only): a point whose state file does not
# match what the config asks (a truncated or foreign file, a point's file swapped with
# another's, a label or cube copied there, NaN fields, another numerics_version) or whose label
# file is bad gets a recheck mark in its batch's params, so Snakemake runs the batch again (its
# matching points are linked back: pglsolver.study.resume); the solve keeps the mark in
# runs/<point>/.recheck, so it stays the same afterwards. Bad cube or theory files are named
# here; `pgl retry` moves every bad file to quarantine/ with its reason and makes it again.
RECHECK = {}
if workflow.is_main_process:
    RECHECK, _stale = plan_rechecks(config, GRID, LAYOUT.runs)
    if _stale:
        print(
            f"pglsolver: {len(_stale)} points of {STUDY} have a state or label file that does "
            f"not match the config; they are made again (e.g. {_stale[0]})",
            file=sys.stderr,
        )
    _bad = audit_study(config, states=False)
    if _bad:
        print(
            f"pglsolver: {len(_bad)} files of {STUDY} are bad (e.g. {_bad[0]}); "
            "`pgl retry <config>` moves them to quarantine/ and makes them again",
            file=sys.stderr,
        )
PARAMSPACE = paramspace(GRID)
POINT = PARAMSPACE.wildcard_pattern
RUN = str(LAYOUT.run_dir(POINT))
LOGS = str(LAYOUT.logs)
B_VALUES = axis_values(config, "b")
CUBE = str(LAYOUT.cube)
POINTS = str(LAYOUT.points)
RULE = rule_enabled(config)  # per-point L, dt, t_end (pglsolver.study.numerics_rule)
# What the study's kinds add to the grid (pglsolver.study.kinds): a chain (hysteresis: points
# solved one after the other), files per point (drift.nc) and figure jobs (one rule each,
# plot.smk), the plain grid's phase diagram, gallery, boundary table and explorer first.
KINDS = config_kinds(config)
CHAINED = any(k.chained for k in KINDS)
EXTRA_POINT_FILES = kind_point_files(KINDS)
FIGURE_JOBS = figure_jobs(KINDS)
FIGURE_FILES = {f.name: {k: str(LAYOUT.root / v) for k, v in f.outputs.items()} for f in FIGURE_JOBS}
FIGURES = [p for files in FIGURE_FILES.values() for p in files.values()]
THEORY_PATTERN = str(LAYOUT.theory_file("{b}"))
THEORY = expand(THEORY_PATTERN, b=B_VALUES)

# The points in grid order with their run directories and run parameters, cut into batches of
# about resources.batch_size points and equal predicted cost (pglsolver.study.batches: most
# expensive first, each to the least loaded batch; a hysteresis chain solves its points one
# after the other: batches of 1). Each batch is one job (workflow/rules/solve.smk) that solves
# and labels its points; a batch of 1 is one job per point.
RECORDS = GRID.to_dict("records")
RUN_DIRS = [str(LAYOUT.run_dir(p)) for p in point_paths(GRID)]
RUNS = [solve_params(config, r) for r in RECORDS]
BATCH_SIZE = 1 if CHAINED else config["resources"]["batch_size"]
BATCHES = balanced([run_seconds(r) for r in RUNS], BATCH_SIZE)
# on a cluster `--group-components points=50` submits 50 batch jobs as one cluster job
# (docs/cluster.md)
GROUP = "points"

# The resources of every rule but solve (classify, drift, theory, merge and the plots).
OTHER = config["resources"]["other"]
OTHER_THREADS = OTHER["threads"]
OTHER_RESOURCES = {"mem_mb": OTHER["mem_mb"], "runtime": OTHER["runtime"]}
# The merge waits for every point and the figures wait for it: it reads the point files with
# two processes (Snakemake gives it fewer where --cores is 1)
MERGE_THREADS = max(OTHER_THREADS, 2)


wildcard_constraints:
    **{axis: "[^/]+" for axis in (SWEEP, *AXES)},


# A hole (a point without its state file while the cube exists: a kill during --forcerun, a
# deleted failure record) is not rerun by Snakemake on its own ("Nothing to be done"): say so,
# unless the cube was merged from another config (a grid value added): then this run merges
# again and solves them.
_holes = [d for d in RUN_DIRS if not os.path.exists(f"{d}/{STATE_FILE}")]
_unlabelled = [d for d in RUN_DIRS if d not in _holes and not os.path.exists(f"{d}/{LABEL_FILE}")]
if (_holes or _unlabelled) and not cube_records_config(CUBE, config):
    _holes = _unlabelled = []
if _holes and os.path.exists(CUBE):
    print(
        f"pglsolver: {len(_holes)} points of {STUDY} have no {STATE_FILE} (e.g. {_holes[0]}); "
        "`pgl retry <config>` solves them and remerges",
        file=sys.stderr,
    )
if _unlabelled and os.path.exists(CUBE):
    print(
        f"pglsolver: {len(_unlabelled)} points of {STUDY} have no {LABEL_FILE} (e.g. "
        f"{_unlabelled[0]}); `pgl retry <config>` classifies them and remerges",
        file=sys.stderr,
    )


def point_files(name):
    """The file `name` of every grid point (input of the merge)."""
    return [f"{d}/{name}" for d in RUN_DIRS]


def batch_files(batch, name):
    """The file `name` of every point of a batch."""
    return [f"{RUN_DIRS[i]}/{name}" for i in batch]


_POINT_INDEX = {d: i for i, d in enumerate(RUN_DIRS)}


def point_index(wildcards):
    """The grid index of the point whose run directory the wildcards name (rules solve and
    classify at batch size 1)."""
    run = RUN.format(**dict(wildcards.items()))
    try:
        return _POINT_INDEX[run]
    except KeyError:
        raise WorkflowError(f"{run} is not a point of the study {STUDY}") from None


def previous_state(i):
    """Hysteresis: the state file of the point before point i in its sweep (None: a fresh
    start, and always None outside a hysteresis study)."""
    return study_previous_state(config, RECORDS[i])


def batch_runs(batch):
    """The RunSpec mappings of a batch's points, as JSON (pglsolver.study.config.solve_params:
    a chained point's init is the previous point's state file), with the recheck mark of a
    point whose files do not match (RECHECK)."""
    runs = []
    for i in batch:
        run = dict(RUNS[i])
        if i in RECHECK:
            run[RECHECK_KEY] = RECHECK[i]
        runs.append(run)
    return json.dumps(runs, sort_keys=True)


# Who holds the study while Snakemake runs (pid, host, command line, log): `pgl retry` refuses
# to unlock a study whose holder is alive (pglsolver.study.owner) and cancels the cluster jobs
# that a killed one left (pglsolver.study.slurm_jobs).
from pglsolver.study.owner import claim, release_claim
from pglsolver.study.slurm_jobs import report_failed_jobs


onstart:
    claim(STUDY, logs=log)  # log: Snakemake's log files (SLURM: the run ID of its jobs)


onsuccess:
    release_claim(STUDY)


onerror:
    report_failed_jobs(log)  # which SLURM jobs SLURM ended, and why (a group's error omits it)
    release_claim(STUDY)


def solve_resources(batch):
    """mem_mb and runtime of the job solving the points `batch` (indices): the config's, else
    derived; with a numerics rule, from the batch's own runs (their dt and caps differ)."""
    runs = [RUNS[i] for i in batch] if RULE else None
    res = study_solve_resources(config, points=len(batch), runs=runs)
    given = config["resources"]["solve"]
    if given.get("mem_mb") is not None:
        res["mem_mb"] = given["mem_mb"]
    if given.get("runtime") is not None:
        res["runtime"] = given["runtime"]  # of the job, as mem_mb (the schema)
    return res

