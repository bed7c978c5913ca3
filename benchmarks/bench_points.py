"""A study's solve jobs, this checkout against another, interleaved: the same points, medians.

    python benchmarks/bench_points.py config/paper_b4.yaml --other ../base --sample 48 --rounds 5

solves a seeded sample of the config's points as one solve job does (``solve_batch``: solve,
in-run label checks, run file, final label), in a fresh process, alternately with this
checkout's and with ``--other``'s Python (its ``.venv``, or ``--other-python``), and prints per
code the medians over the rounds of the sample's summed times by part (from each point's log
line: solve, of it the label checks, write, final label) and of the process's CPU, with the
ratios this / other. The rounds interleave (this, other, other, this, …) so that a drift of the
machine's speed falls on both alike: two whole studies run one after the other differ by ±10 %
on this shared machine for the same code. Every label and stop time is compared between the
two: a difference is reported (it would mean the two do not compute the same thing).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

#: each point's log line of pglsolver.timing.POINT_LINE
_POINT = re.compile(r"solve ([\d.]+) s \(label checks ([\d.]+) s\), write ([\d.]+) s, "
                    r"classify ([\d.na]+) s")  # fmt: skip
PARTS = ("solve", "label_checks", "write", "classify")

_CHILD = r"""
import json, logging, resource, sys, io
stream = io.StringIO()
logging.basicConfig(stream=stream, level=logging.INFO)
from pglsolver.study.jobs import solve_batch
job = json.loads(sys.stdin.read())
solve_batch(job["runs"], job["outs"], job["labels"], job["settings"])
import xarray as xr
labels = []
for s, lab in zip(job["outs"], job["labels"]):
    with xr.open_dataset(s) as st, xr.open_dataset(lab) as lb:
        labels.append([int(lb["pattern"]), float(st.attrs.get("t_reached", "nan"))])
r = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({"log": stream.getvalue(), "cpu": r.ru_utime + r.ru_stime, "labels": labels}))
"""


def sample_runs(config: str, n: int, seed: int) -> tuple[list[dict], dict]:
    """``n`` of the config's solve parameter sets (seeded), and its classifier settings."""
    from pglsolver.study.config import grid, load_config, solve_params

    cfg = load_config([config])
    recs = grid(cfg).to_dict("records")
    random.Random(seed).shuffle(recs)
    return [solve_params(cfg, r) for r in recs[:n]], dict(cfg.get("classifier") or {})


def one_round(python: str, runs: list[dict], settings: dict) -> dict:
    """The sample solved by ``python`` in a fresh process: summed parts, CPU, labels."""
    with tempfile.TemporaryDirectory() as tmp:
        outs = [str(Path(tmp) / f"p{i}" / "state.nc") for i in range(len(runs))]
        for o in outs:
            Path(o).parent.mkdir()
        job = {"runs": runs, "outs": outs, "labels": [o.replace("state", "label") for o in outs],
               "settings": settings}  # fmt: skip
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        out = subprocess.run([python, "-P", "-c", _CHILD], input=json.dumps(job), env=env,
                             cwd=tmp, capture_output=True, text=True, check=True)  # fmt: skip
    got = json.loads(out.stdout.strip().splitlines()[-1])
    sums = dict.fromkeys(PARTS, 0.0)
    for m in _POINT.finditer(got["log"]):
        for part, v in zip(PARTS, m.groups(), strict=True):
            sums[part] += float(v) if v != "nan" else 0.0
    return {**sums, "cpu": got["cpu"], "labels": got["labels"]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("config")
    ap.add_argument("--other", required=True, help="the other checkout (its .venv is used)")
    ap.add_argument("--other-python", help="the other's Python (default OTHER/.venv/bin/python)")
    ap.add_argument("--python", default=sys.executable, help="this checkout's Python")
    ap.add_argument("--sample", type=int, default=48)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", help="write the medians here")
    args = ap.parse_args(argv)
    other = args.other_python or str(Path(args.other) / ".venv" / "bin" / "python")
    runs, settings = sample_runs(args.config, args.sample, args.seed)
    codes = {"this": args.python, "other": other}
    got: dict[str, list[dict]] = {"this": [], "other": []}
    order = ["this", "other", "other", "this"]
    for r in range(args.rounds):
        for name in order if r % 2 == 0 else order[::-1]:
            got[name].append(one_round(codes[name], runs, settings))
        print(f"round {r + 1}/{args.rounds}: this solve {got['this'][-1]['solve']:.2f} s, "
              f"other {got['other'][-1]['solve']:.2f} s", file=sys.stderr)  # fmt: skip
    same = all(a["labels"] == b["labels"] for a in got["this"] for b in got["other"])
    med = {n: {k: statistics.median(g[k] for g in got[n]) for k in (*PARTS, "cpu")}
           for n in got}  # fmt: skip
    load = os.getloadavg()[0]
    print(
        f"## {args.config}: {len(runs)} points, {2 * args.rounds} rounds each (medians, "
        f"load {load:.1f} at the end)\n"
    )
    print("| part | this (s) | other (s) | this / other |\n|---|---:|---:|---:|")
    for k in (*PARTS, "cpu"):
        a, b = med["this"][k], med["other"][k]
        print(f"| {k} | {a:.2f} | {b:.2f} | {a / b if b else float('nan'):.3f} |")
    print(f"\nlabels and stop times the same in every round: {'yes' if same else 'NO'}")
    if args.json:
        summary = {"config": args.config, "points": len(runs), "rounds": args.rounds,
                   "medians": med, "same_labels": same, "load": load}  # fmt: skip
        Path(args.json).write_text(json.dumps(summary, indent=1))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
