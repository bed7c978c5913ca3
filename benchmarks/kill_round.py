"""The kill round: SIGKILL a batched study and its `pgl retry` at random moments, again and again.

A small batched study (``resources.batch_size`` > 1, a few dozen points, N = 16) is run once
to the end: the reference. Then, trial after trial, the same study is started from nothing in
a fresh folder and its Snakemake is SIGKILLed, with every job of its process group, at a
random moment or while a batch job labels its points; then `pgl retry` is started and
SIGKILLed three times the same way (the moments alternate), and a last `pgl retry` runs to
the end. After every kill the script takes note of the finished files; at the end of a
trial it checks:

* no point lost: every point has its state and label file, the cube no ``not_run`` cell;
* no finished file rewritten: every state and label file that was complete when a kill came
  (present, and not among the outputs Snakemake marked incomplete) has the same inode, mtime
  and content (sha256) at the end;
* the cube and points file equal the reference's, variable by variable (``wall_time``
  excepted; the attributes but ``history``).

    python benchmarks/kill_round.py                 # 6 trials: 24 SIGKILLs (18 of pgl retry)
    python benchmarks/kill_round.py --trials 2 --seed 5 --keep /tmp/kills   # keep the folders

It prints one line per kill and per trial and a summary; the exit code is 1 if any check
fails. Runtime: a clean run's and a little more per trial (the machine's load is printed).
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import hashlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEFILE = ROOT / "Snakefile"
BIN = Path(sys.executable).parent
#: 4 x 6 = 24 points from noise in batches of 6 (4 batch jobs, each solving and labelling its
#: points), N = 16.
STUDY: dict = {
    "study": "kills",
    "grid": {"omega": [0.5, 1.0, 1.5, 2.0], "gamma": [1.2, 1.6, 2.0, 2.4, 2.8, 3.2],
             "init": ["noise"], "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 4.0, "steady_tol": None},
    "theory": {"omega_points": 11, "line7_points": 2},
    "resources": {"batch_size": 6},
}  # fmt: skip
TARGETS = ("results/kills/cube.nc", "results/kills/points.nc")
RUNS = Path("results/kills/runs")


def snakemake_cmd(*args: str) -> list[str]:
    """Snakemake on the study of the current folder (its config ``kills.yaml``)."""
    return [str(BIN / "snakemake"), "-s", str(SNAKEFILE), "--configfile", "kills.yaml",
            "--cores", "2", "--scheduler", "greedy", *args]  # fmt: skip


def retry_cmd() -> list[str]:
    """`pgl retry` of the study, to the cube and points file."""
    return [str(BIN / "pgl"), "retry", "kills.yaml", "--cores", "2", "-s", str(SNAKEFILE),
            "--", "--scheduler", "greedy", *TARGETS]  # fmt: skip


def incomplete_outputs(work: Path) -> set[Path]:
    """The outputs Snakemake marked incomplete (its jobs were running when it died): the
    files under ``.snakemake/incomplete/``, named by the urlsafe base64 of the output path
    (split into folders ``@<part>`` when long)."""
    root = work / ".snakemake" / "incomplete"
    out: set[Path] = set()
    if not root.is_dir():
        return out
    for f in root.rglob("*"):
        if not f.is_file() or f.name == "migration_underway":
            continue
        b64 = "".join(p.removeprefix("@") for p in f.relative_to(root).parts)
        with contextlib.suppress(ValueError):
            path = Path(base64.urlsafe_b64decode(b64.encode()).decode())
            out.add((work / path).resolve() if not path.is_absolute() else path.resolve())
    return out


def file_id(p: Path) -> tuple[int, int, str]:
    """(inode, mtime_ns, sha256) of a file: any rewrite changes one of them."""
    st = p.stat()
    return st.st_ino, st.st_mtime_ns, hashlib.sha256(p.read_bytes()).hexdigest()


def finished_files(work: Path) -> dict[str, tuple[int, int, str]]:
    """Every state and label file of the study that is complete now (present and not marked
    incomplete by Snakemake), with its :func:`file_id`."""
    bad = incomplete_outputs(work)
    out = {}
    for p in sorted((work / RUNS).rglob("*.nc")):
        if p.name in ("state.nc", "label.nc") and p.resolve() not in bad:
            with contextlib.suppress(FileNotFoundError):
                out[str(p.relative_to(work))] = file_id(p)
    return out


def start(cmd: list[str], work: Path, log: str) -> subprocess.Popen:
    """``cmd`` in ``work`` in a session of its own (its process group: itself and its jobs)."""
    fh = open(work / log, "a")  # noqa: SIM115 (closed with the process)
    return subprocess.Popen(cmd, cwd=work, stdout=fh, stderr=subprocess.STDOUT,
                            start_new_session=True)  # fmt: skip


def kill_when(
    proc: subprocess.Popen, moment: str, rng: random.Random, horizon: float, limit: float = 900,
    work: Path | None = None,
) -> str:  # fmt: skip
    """SIGKILL ``proc``'s whole process group at ``moment``: ``random`` (after a random time
    up to ``horizon`` seconds) or ``label`` (a random instant after a batch job wrote a label
    file in ``work``: it labels its points one after another, the next one then).
    Returns what happened: ``killed ...`` or ``ended before`` (the run finished first)."""
    t0 = time.monotonic()
    when = t0 + rng.uniform(1.0, horizon)
    extra = rng.uniform(0.0, 0.4)
    seen = None
    labels = len(list((work / RUNS).rglob("label.nc"))) if work else 0
    while proc.poll() is None and time.monotonic() - t0 < limit:
        now = time.monotonic()
        if moment == "random" and now >= when:
            break
        if moment == "label":
            if seen is None and len(list((work / RUNS).rglob("label.nc"))) > labels:
                seen = now
            if seen is not None and now >= seen + extra:
                break
        time.sleep(0.02)
    if proc.poll() is not None:
        return "ended before"
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    return f"killed {moment} at {time.monotonic() - t0:.1f} s"


def same_dataset(a: Path, b: Path) -> list[str]:
    """The variables and attributes in which two netCDF files differ (wall_time, history
    excepted)."""
    diff = []
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        if set(x.variables) != set(y.variables):
            diff.append(f"variables {sorted(set(x.variables) ^ set(y.variables))}")
        for name in set(x.variables) & set(y.variables):
            if name == "wall_time":
                continue
            u, v = x[name].values, y[name].values
            eq = np.array_equal(u, v, equal_nan=u.dtype.kind in "fc") if u.shape == v.shape \
                else False  # fmt: skip
            if not eq:
                diff.append(name)
        for key in set(x.attrs) | set(y.attrs):
            if key != "history" and str(x.attrs.get(key)) != str(y.attrs.get(key)):
                diff.append(f"attribute {key}")
    return diff


def new_study(parent: Path, name: str) -> Path:
    """An empty study folder ``parent/name`` with its config."""
    work = parent / name
    work.mkdir(parents=True)
    (work / "kills.yaml").write_text(yaml.safe_dump(STUDY, sort_keys=False))
    return work


def trial(
    i: int, parent: Path, ref: Path, rng: random.Random, counts: dict, clean: float,
    retry_kills: int = 3,
) -> dict:  # fmt: skip
    """One trial: a first run SIGKILLed, ``retry_kills`` `pgl retry` SIGKILLed after it, a
    last `pgl retry` to the end; the kill moments alternate between random and while a batch
    labels its points, and from trial to trial."""
    work = new_study(parent, f"trial{i:02d}")
    seen: dict[str, tuple[int, int, str]] = {}
    rewritten: set[str] = set()
    kills = []

    def record() -> None:
        now = finished_files(work)
        for k, v in now.items():
            if k in seen and seen[k] != v:
                rewritten.add(k)
            seen.setdefault(k, v)

    moments = ["random", "label"]
    runs = [("snakemake", snakemake_cmd(*TARGETS))] + [("pgl retry", retry_cmd())] * retry_kills
    for j, (name, cmd) in enumerate(runs):
        moment = moments[(i + j) % 2]
        # the first run within most of a clean run's time, a retry within half of it
        horizon = (0.8 if j == 0 else 0.5) * clean
        what = kill_when(start(cmd, work, f"killed{j}.log"), moment, rng, horizon, work=work)
        kills.append(f"{name} {what}")
        killed = what.startswith("killed")
        counts["kills"] += killed
        counts["retry_kills"] += killed and name == "pgl retry"
        counts["label_kills"] += what.startswith("killed label")
        record()
    proc = subprocess.run(retry_cmd(), cwd=work, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=900)  # fmt: skip
    (work / "retry.log").write_text(proc.stdout)
    problems = []
    if proc.returncode != 0:
        problems.append(f"pgl retry exit {proc.returncode}")
    record()
    for k, v in seen.items():
        p = work / k
        if not p.is_file():
            problems.append(f"{k} gone")
        elif file_id(p) != v:
            rewritten.add(k)
    states = sorted((work / RUNS).rglob("state.nc"))
    points = len(STUDY["grid"]["omega"]) * len(STUDY["grid"]["gamma"])
    lost = points - sum(s.with_name("label.nc").is_file() for s in states)
    for name in ("cube.nc", "points.nc"):
        got = work / "results" / "kills" / name
        if not got.is_file():
            problems.append(f"no {name}")
            continue
        d = same_dataset(got, ref / "results" / "kills" / name)
        if d:
            problems.append(f"{name} differs from the clean run's in {d}")
    cube = work / "results" / "kills" / "cube.nc"
    if cube.is_file():
        with xr.open_dataset(cube) as ds:
            lost = max(lost, int((ds["status"].values == -1).sum()))  # not_run
    return {"trial": i, "kills": kills, "lost": lost, "finished_files": len(seen),
            "rewritten": sorted(rewritten), "problems": problems}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=6, help="trials (default 6)")
    ap.add_argument("--retry-kills", type=int, default=3,
                    help="SIGKILLs of pgl retry per trial (default 3: 24 SIGKILLs in all)")
    ap.add_argument("--seed", type=int, default=36, help="random seed of the kill moments")
    ap.add_argument("--keep", type=Path, help="keep the study folders here")
    args = ap.parse_args(argv)
    rng = random.Random(args.seed)
    parent = args.keep or Path(tempfile.mkdtemp(prefix="kill_round_"))
    parent.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    print(f"load average {os.getloadavg()[0]:.1f}; studies in {parent}", flush=True)
    ref = new_study(parent, "clean")
    subprocess.run(snakemake_cmd(*TARGETS), cwd=ref, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)  # fmt: skip
    clean = time.monotonic() - t0
    print(f"clean run: {clean:.0f} s", flush=True)
    counts = {"kills": 0, "retry_kills": 0, "label_kills": 0}
    results = []
    for i in range(args.trials):
        r = trial(i, parent, ref, rng, counts, clean, args.retry_kills)
        results.append(r)
        ok = not (r["lost"] or r["rewritten"] or r["problems"])
        print(f"trial {i:2d}: {'; '.join(r['kills'])}; lost {r['lost']}, finished files "
              f"{r['finished_files']}, rewritten {len(r['rewritten'])}; "
              f"{'cube and points equal to the clean run' if ok else r['problems']}",
              flush=True)  # fmt: skip
    bad = [r for r in results if r["lost"] or r["rewritten"] or r["problems"]]
    summary = {
        "trials": len(results), "sigkills": counts["kills"],
        "sigkills_of_pgl_retry": counts["retry_kills"],
        "sigkills_while_labelling": counts["label_kills"],
        "points_lost": sum(r["lost"] for r in results),
        "finished_files_rewritten": sum(len(r["rewritten"]) for r in results),
        "trials_equal_to_clean": len(results) - len(bad),
        "clean_run_seconds": round(clean), "seconds": round(time.monotonic() - t0),
        "load_average_end": os.getloadavg()[0],
    }  # fmt: skip
    print(json.dumps(summary))
    if args.keep is None and not bad:
        shutil.rmtree(parent, ignore_errors=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
