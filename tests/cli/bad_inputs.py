"""The bad inputs the CLI suite tries: one record per case, the source of docs/bad_inputs.md.

Each case is a ``pgl`` command line (placeholders: ``{cube}`` a result cube, ``{run}`` a run
file, ``{corrupt}`` a truncated cube, ``{cfg}`` the study config, ``{tmp}`` an empty writable
folder, ``{dir_nc}`` a folder named ``d.nc``), the text the one-line error must hold, and
optionally an exception that a patched function raises (the failures no input can provoke
on demand: a full disk, a read-only file system, memory). ``config`` edits the study config
before the command runs. ``python -m tests.cli.bad_inputs`` prints docs/bad_inputs.md.
"""

from __future__ import annotations

import errno
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Case:
    """One bad input: what is run, what the error line must say."""

    id: str
    what: str
    argv: tuple[str, ...]
    expect: str
    config: dict[str, Any] = field(default_factory=dict)
    patch: tuple[str, BaseException] | None = None


#: Refinement fragments with one bad point (id, what, the error holds); tests/cli/
#: test_bad_inputs.py writes ``fragment-<id>.yaml`` with that point.
FRAGMENTS: list[tuple[str, str, str]] = [
    ("gamma", "gamma -1", "points[0].gamma=-1.0"),
    ("init", "init bogus", "points[0].init='bogus'"),
    ("seed", "seed -1", "points[0].seed=-1"),
    ("seed-float", "seed 1.5", "points[0].seed=1.5"),
    ("nan", "gamma NaN", "points[0].gamma=nan"),
]
FRAGMENT_POINTS: dict[str, dict[str, Any]] = {
    "gamma": {"gamma": -1.0}, "init": {"init": "bogus"}, "seed": {"seed": -1},
    "seed-float": {"seed": 1.5}, "nan": {"gamma": float("nan")},
}

CASES: list[Case] = [
    # --- pgl query
    Case("query-nan", "query at omega = NaN", ("query", "{cube}", "--omega", "nan"), "omega=nan"),
    Case("query-inf", "query at omega = inf", ("query", "{cube}", "--omega", "inf"), "omega=inf"),
    Case("query-minus-inf", "query at gamma = -inf", ("query", "{cube}", "--gamma=-inf"),
         "gamma=-inf"),
    Case("query-run-as-cube", "a run file given as the cube", ("query", "{run}"),
         "is a run file"),
    Case("query-corrupt", "a truncated cube", ("query", "{corrupt}"), "not a readable netCDF"),
    Case("query-missing", "a cube that does not exist", ("query", "{tmp}/none.nc"), "no such"),
    Case("query-pattern", "an unknown pattern class", ("query", "{cube}", "--pattern", "blobs"),
         "unknown class"),
    Case("query-off-grid", "an axis value between grid values",
         ("query", "{cube}", "--gamma", "2.2"), "not a grid value"),
    Case("query-out-of-range", "an axis value outside the grid",
         ("query", "{cube}", "--omega", "9"), "outside the cube's range"),
    Case("query-unknown-flag", "an unknown flag", ("query", "{cube}", "--bogus", "1"),
         "unrecognized arguments: --bogus 1"),
    Case("query-axis-not-in-cube", "an axis the cube does not have",
         ("query", "{cube}", "--K", "1"), "the cube has no axis 'K'"),
    # --- pgl explore, pgl show
    Case("explore-run-as-cube", "a run file given as the cube", ("explore", "{run}"),
         "is a run file"),
    Case("explore-thumb-0", "--thumb 0", ("explore", "{cube}", "--thumb", "0"), "--thumb=0"),
    Case("explore-output-suffix", "-o not ending in .html",
         ("explore", "{cube}", "-o", "{tmp}/page.txt"), "must end in .html"),
    Case("show-cube-no-point", "a cube without axis flags", ("show", "{cube}"), "pick a point"),
    Case("show-run-with-axis", "a run file with an axis flag", ("show", "{run}", "--omega", "1"),
         "FILE is a run file"),
    Case("show-off-grid", "an axis value between grid values",
         ("show", "{cube}", "--omega", "0.5", "--gamma", "2.2"), "not a grid value"),
    # --- pgl plot
    Case("plot-dpi-0", "--dpi 0", ("plot", "{cube}", "--dpi", "0"), "--dpi=0"),
    Case("plot-run-as-cube", "a run file given as the cube", ("plot", "{run}"), "is a run file"),
    Case("plot-corrupt", "a truncated cube", ("plot", "{corrupt}"), "not a readable netCDF"),
    Case("plot-theory-missing", "a --theory file that does not exist",
         ("plot", "{cube}", "--theory", "{tmp}/none.nc"), "no such"),
    Case("plot-outdir-missing", "--outdir in a missing folder",
         ("plot", "{cube}", "-d", "{tmp}/no/figs"), "does not exist"),
    # --- pgl refine
    Case("refine-corrupt", "a truncated cube", ("refine", "{corrupt}", "-o", "{tmp}/r.yaml"),
         "not a readable netCDF"),
    Case("refine-run-as-cube", "a run file given as the cube",
         ("refine", "{run}", "-o", "{tmp}/r.yaml"), "is a run file"),
    Case("refine-levels-0", "--levels 0", ("refine", "{cube}", "--levels", "0"), "levels=0"),
    Case("refine-levels-huge", "--levels 40 (2^40 points per edge)",
         ("refine", "{cube}", "--levels", "40", "-o", "{tmp}/r.yaml"), "--allow-large"),
    Case("refine-output-missing-dir", "-o into a missing folder",
         ("refine", "{cube}", "-o", "{tmp}/no/r.yaml"), "does not exist"),
    Case("refine-output-over-fragment", "-o naming an existing fragment (a round's points)",
         ("refine", "{cube}", "-o", "{n_string}"), "exists (a fragment of a refinement round?)"),
    # --- pgl classify
    Case("classify-out-suffix", "-o not ending in .nc", ("classify", "{run}", "-o", "{tmp}/x.txt"),
         "must end in .nc"),
    Case("classify-out-missing-dir", "-o into a missing folder",
         ("classify", "{run}", "-o", "{tmp}/no/x.nc"), "does not exist"),
    # --- outputs: never over a result file unless --force, never over the command's own input
    Case("classify-out-over-input", "-o naming the run file it classifies",
         ("classify", "{run}", "-o", "{run}"), "is the input FILE too"),
    Case("classify-out-over-input-forced", "-o naming its own input, with --force",
         ("classify", "{run}", "-o", "{run}", "--force"), "is the input FILE too"),
    Case("classify-out-over-label", "-o naming a study's label file",
         ("classify", "{run}", "-o", "{label}"), "exists and is a label file"),
    Case("merge-out-over-state", "-o naming a study's state file (its input)",
         ("merge", "{cfg}", "-o", "{run}", "--force"), "the merge's input"),
    Case("merge-out-over-cube", "-o naming another study's cube",
         ("merge", "{cfg}", "-o", "{cube2}"), "exists and is a result cube"),
    Case("merge-no-workers", "no process to read the files",
         ("merge", "{cfg}", "--workers", "0"), "--workers=0: must be at least 1"),
    Case("theory-out-over-cube", "-o naming a study's cube",
         ("theory", "--omega", "0:1:3", "-o", "{cube}"), "--force replaces it"),
    # --- pgl run
    *[
        Case(f"run-{cid}", what, ("run", "--omega", "1", "--gamma", "2", "--b", "4", "--L", "20",
                                  "--N", "16", "--dt", "0.1", "--t-end", "0.5", *extra), expect)
        for cid, what, extra, expect in [
            ("output-directory", "-o naming a directory", ("-o", "{dir_nc}"), "is a directory"),
            ("output-missing-dir", "-o into a missing folder", ("-o", "{tmp}/no/x.nc"),
             "does not exist"),
            ("output-suffix", "-o not ending in .nc", ("-o", "{tmp}/x.txt"), "must end in .nc"),
            ("checkpoint-missing-dir", "--checkpoint into a missing folder",
             ("-o", "{tmp}/x.nc", "--checkpoint", "{tmp}/no/c.nc"), "does not exist"),
            ("N-huge", "N = 32768 (MemoryError before)", ("--N", "32768", "-o", "{tmp}/x.nc"),
             "--allow-large"),
            ("omega-nan", "omega = NaN", ("--omega", "nan", "-o", "{tmp}/x.nc"), "omega=nan"),
            ("init-missing", "--init naming a missing file",
             ("--init", "{tmp}/none.nc", "-o", "{tmp}/x.nc"), "no such file"),
            ("init-cube", "--init naming a cube", ("--init", "{cube}", "-o", "{tmp}/x.nc"),
             "is a result cube"),
            ("init-corrupt", "--init naming a truncated file",
             ("--init", "{corrupt}", "-o", "{tmp}/x.nc"), "not a readable netCDF"),
            ("steps-huge", "--dt 1e-9 --t-end 1e9 (10^18 steps)",
             ("--dt", "1e-9", "--t-end", "1e9", "-o", "{tmp}/x.nc"), "time steps"),
            ("snapshots-huge", "--snapshot-every 1 at N = 64, t_end 1e6 (65 GB)",
             ("--N", "64", "--t-end", "1e6", "--snapshot-every", "1", "-o", "{tmp}/x.nc"),
             "GB of snapshots"),
            ("config-missing", "--config naming a missing file",
             ("--config", "{tmp}/none.yaml", "-o", "{tmp}/x.nc"), "cannot be read"),
            ("output-over-state", "-o naming a study's state file", ("-o", "{run}"),
             "exists and is a run file"),
            ("L-huge", "--L 1e308 (infinite wavenumbers)", ("--L", "1e308", "-o", "{tmp}/x.nc"),
             "L=1e+308: gives the mesh spacing"),
            ("L-tiny", "--L 1e-300 (a blow-up blamed on dt)",
             ("--L", "1e-300", "-o", "{tmp}/x.nc"), "L=1e-300: gives the mesh spacing"),
            ("noise-huge", "--noise 1e308 (a blow-up blamed on dt)",
             ("--noise", "1e308", "-o", "{tmp}/x.nc"), "noise=1e+308: must be below"),
            ("seed-huge", "--seed 2^63 (beyond int64)",
             ("--seed", "9223372036854775808", "-o", "{tmp}/x.nc"), "seed=9223372036854775808"),
            ("config-dev-zero", "--config /dev/zero (read forever)",
             ("--config", "/dev/zero", "-o", "{tmp}/x.nc"), "is not a regular file"),
            ("config-alias-bomb", "--config: 300 bytes of YAML aliases (4.9e8 nodes)",
             ("--config", "{bomb}", "-o", "{tmp}/x.nc"), "YAML nodes through its aliases"),
            ("output-over-init", "-o naming its own --init file, with --force",
             ("--init", "{run}", "-o", "{run}", "--force"), "is the input --init too"),
        ]
    ],
    Case("run-missing-flags", "only --omega: every required flag missing",
         ("run", "--omega", "1"),
         "--gamma, --b, --L (or --Lx and --Ly), --N (or --Nx and --Ny), --dt, --t-end, -o"),
    Case("run-config-N-string", 'N: "16.0" in a --config file',
         ("run", "--config", "{n_string}", "-o", "{tmp}/x.nc"), "N='16.0'"),
    # --- pgl theory
    Case("theory-omega-huge", "--omega 0:3:1000000000",
         ("theory", "--omega", "0:3:1000000000", "-o", "{tmp}/l.nc"), "--allow-large"),
    Case("theory-omega-inf", "--omega 0:inf:3 (a range to infinity)",
         ("theory", "--omega", "0:inf:3", "-o", "{tmp}/l.nc"), "--omega stop=inf"),
    Case("theory-output-missing-dir", "-o into a missing folder",
         ("theory", "--omega", "0:1:3", "-o", "{tmp}/no/l.nc"), "does not exist"),
    Case("theory-interface-nan", "interface at omega = NaN",
         ("theory", "interface", "--omega", "nan", "--gamma", "2"), "omega=nan"),
    Case("theory-branch-b-negative", "superoscillon-branch --b -1 (blamed omega)",
         ("theory", "superoscillon-branch", "--b", "-1", "-o", "{tmp}/s.nc"),
         "b=-1.0: line 7 does not exist"),
    Case("theory-branch-radius-huge", "superoscillon-branch --radius 1e9 (blamed gamma)",
         ("theory", "superoscillon-branch", "--radius", "1e9", "-o", "{tmp}/s.nc"),
         "radius=1000000000.0: gives the radial cell"),
    # --- pgl merge (the study config; the workflow reads it the same way)
    Case("merge-range-without-num", "a range without num",
         ("merge", "{cfg}"), "grid.omega.num",
         config={"grid": {"omega": {"start": 0.5, "stop": 1.0}}}),
    Case("merge-axis-nan", "NaN in a grid range", ("merge", "{cfg}"), "grid.gamma.start=nan",
         config={"grid": {"gamma": {"start": float("nan"), "stop": 2.5, "num": 2}}}),
    Case("merge-axis-inf", "inf in a grid list", ("merge", "{cfg}"), "grid.omega[0]=inf",
         config={"grid": {"omega": [float("inf")]}}),
    Case("merge-results-up", "results: ../x", ("merge", "{cfg}"), "results='../x'",
         config={"results": "../x"}),
    Case("merge-results-absolute", "results: an absolute path", ("merge", "{cfg}"),
         "results='/tmp/x'", config={"results": "/tmp/x"}),
    Case("merge-grid-huge", "a 300 x 300 grid", ("merge", "{cfg}"), "allow_large: true",
         config={"grid": {"omega": {"start": 0.5, "stop": 1, "num": 300},
                          "gamma": {"start": 1, "stop": 3, "num": 300}}}),
    Case("merge-num-huge", "num: 1000000000", ("merge", "{cfg}"), "grid.omega.num=1000000000",
         config={"grid": {"omega": {"start": 0.5, "stop": 1, "num": 1000000000}}}),
    Case("merge-stale-mesh", "mesh.N changed after the solves", ("merge", "{cfg}"), "Nx=16",
         config={"mesh": {"N": 32}}),
    Case("merge-stale-mesh-int", "mesh.N changed after the solves (N was printed as 32.0)",
         ("merge", "{cfg}"), "but the config gives 32: those solves are stale",
         config={"mesh": {"N": 32}}),
    Case("merge-stale-t-end", "numerics.t_end changed after the solves", ("merge", "{cfg}"),
         "t_end=0.5", config={"numerics": {"t_end": 1.0}}),
    Case("merge-t-end-huge", "t_end: 1e12 (10^13 steps)", ("merge", "{cfg}"),
         "numerics.t_end=1000000000000.0", config={"numerics": {"t_end": 1e12}}),
    Case("merge-omega-points-huge", "theory.omega_points: 1e9", ("merge", "{cfg}"),
         "theory.omega_points=1000000000", config={"theory": {"omega_points": 10**9}}),
    Case("merge-line7-points-huge", "theory.line7_points: 100000", ("merge", "{cfg}"),
         "theory.line7_points=100000", config={"theory": {"line7_points": 100000}}),
    Case("merge-rule-steps", "numerics_rule at gamma = 1e6 (dt 6e-7 there; the first point "
         "alone was checked)", ("merge", "{cfg}"), "gamma=1e+06, b=4': gives dt=6e-07",
         config={"grid": {"gamma": [2.0, 1e6]}, "numerics": {"t_end": 100.0},
                 "numerics_rule": {"enabled": True}}),
    Case("merge-rule-box", "numerics_rule at b = 2.0001 (a box of 1534 at N = 16)",
         ("merge", "{cfg}"), "numerics_rule='b=2.0001': gives the box L=1534",
         config={"grid": {"b": [2.0001]}, "numerics_rule": {"enabled": True}}),
    Case("merge-rule-cap-nan", "numerics_rule.cap_growth_times: NaN", ("merge", "{cfg}"),
         "numerics_rule.cap_growth_times=nan",
         config={"numerics_rule": {"enabled": True, "cap_growth_times": float("nan")}}),
    Case("merge-rule-cap-inf", "numerics_rule.cap_growth_times: inf", ("merge", "{cfg}"),
         "numerics_rule.cap_growth_times=inf",
         config={"numerics_rule": {"enabled": True, "cap_growth_times": float("inf")}}),
    Case("merge-rule-t-end", "numerics_rule's cap below dt (named as the rule's, not "
         "numerics.t_end)", ("merge", "{cfg}"), "numerics_rule='omega=0.5, gamma=2, b=4': "
         "gives dt=", config={"numerics": {"dt": 0.5, "t_end": 0.5},
                              "numerics_rule": {"enabled": True, "cap_max": 0.25}}),
    Case("merge-mesh-L-huge", "mesh.L: 1e308 (every point failed)", ("merge", "{cfg}"),
         "mesh.L=1e+308", config={"mesh": {"L": 1e308}}),
    Case("merge-mesh-L-tiny", "mesh.L: 1e-300", ("merge", "{cfg}"), "mesh.L=1e-300",
         config={"mesh": {"L": 1e-300}}),
    Case("merge-noise-huge", "initial.noise: 1e308", ("merge", "{cfg}"),
         "initial.noise=1e+308", config={"initial": {"noise": 1e308}}),
    Case("merge-dpi-huge", "plot.dpi: 100000 (MemoryError after the old figures went)",
         ("merge", "{cfg}"), "plot.dpi=100000", config={"plot": {"dpi": 100000}}),
    Case("merge-seed-huge", "grid.seed: [2^63] (wrapped to -2^63)", ("merge", "{cfg}"),
         "grid.seed=9223372036854775808", config={"grid": {"seed": [2**63]}}),
    Case("merge-point-files-dev-zero", "point_files: [/dev/zero] (15.9 GB read)",
         ("merge", "{cfg}"), "point_files='/dev/zero': is not a regular file",
         config={"point_files": ["/dev/zero"]}),
    Case("merge-config-dev-zero", "a config /dev/zero", ("merge", "/dev/zero"),
         "configfile='/dev/zero': is not a regular file"),
    Case("merge-config-alias-bomb", "a config of 300 bytes of YAML aliases (4.9e8 nodes)",
         ("merge", "{bomb}"), "YAML nodes through its aliases, more than the limit"),
    *[
        Case(f"merge-fragment-{cid}", f"a refinement fragment with {what}", ("merge", "{cfg}"),
             expect, config={"point_files": [f"fragment-{cid}.yaml"]})
        for cid, what, expect in FRAGMENTS
    ],
    Case("merge-duplicate-key", "a config giving a key twice", ("merge", "{dup}"),
         "key 'study' given twice"),
    Case("merge-output-missing-dir", "-o into a missing folder",
         ("merge", "{cfg}", "-o", "{tmp}/no/cube.nc"), "does not exist"),
    Case("merge-config-missing", "a config that does not exist", ("merge", "{tmp}/none.yaml"),
         "cannot be read"),
    # --- pgl retry
    Case("retry-config-missing", "a config that does not exist", ("retry", "{tmp}/none.yaml"),
         "cannot be read"),
    Case("retry-snakefile-missing", "-s naming a missing Snakefile",
         ("retry", "{cfg}", "-s", "{tmp}/none"), "--snakefile="),
    # --- failures no flag can provoke: the one handler in pglsolver.cli.main
    Case("disk-full", "the disk fills up while the cube is written",
         ("merge", "{cfg}", "-o", "{tmp}/cube.nc"), "No space left on device",
         patch=("pglsolver.study.jobs.merge_study",
                OSError(errno.ENOSPC, "No space left on device", "cube.nc"))),
    Case("read-only-fs", "the file system is read-only",
         ("merge", "{cfg}", "-o", "{tmp}/cube.nc"), "Read-only file system",
         patch=("pglsolver.study.jobs.merge_study",
                OSError(errno.EROFS, "Read-only file system", "cube.nc"))),
    Case("out-of-memory", "memory runs out", ("query", "{cube}"), "out of memory",
         patch=("pglsolver.cube.query.query", MemoryError())),
    Case("hdf-error", "an HDF error while reading data", ("query", "{cube}"),
         "corrupt or unreadable netCDF", patch=("pglsolver.cube.query.query",
                                                RuntimeError("NetCDF: HDF error"))),
]  # fmt: skip

#: Other suites' bad inputs, counted in docs/bad_inputs.md: (test, what, how answered).
OTHER_SUITES = [
    ("tests/study/test_config.py::test_bad_config_names_key_path_and_value",
     "study configs (unknown key, odd mesh, wrong type or value, dt > t_end, ...)",
     "ParameterError naming the key path and the value"),
    ("tests/study/test_failure_paths.py", "NaN/inf in Python query(), a state file of "
     "another numerics_version, solved points the config dropped, stale temporaries",
     "QueryError / VersionError / refused merge; live writers' temporaries kept"),
    ("tests/workflow/test_failure_paths.py", "changed settings, a dropped refinement "
     "fragment, a range without num under Snakemake, holes, failed points, SIGKILLs",
     "exactly the affected solves rerun; refused before any job; `pgl retry` finishes"),
    ("tests/workflow/test_recovery.py", "a setting older state files lack turned on (steady_tol); "
     "truncated, empty, garbage, swapped, foreign-kind (label or cube as state.nc), NaN-field "
     "and old-numerics_version point files, a truncated cube and theory file; alone: another "
     "point's label.nc copied over a point's, a garbage label, an empty theory file; a source "
     "tree of another numerics_version in the working directory, a checkout (Snakefile and "
     "pglsolver) of another or the same numerics_version there; `pgl retry` beside a running "
     "Snakemake; SIGKILL during `pgl plot --dpi 600`",
     "`pgl retry` quarantines bad files with their reason (plain Snakemake re-solves bad "
     "state and label files too), solves only what does not match, and ends with the cube of "
     "a clean run (variable by variable); a retry beside a live run names its pid and changes "
     "nothing; every job imports the pglsolver that planned the study; a checkout of another "
     "numerics_version is refused in one line; a figure is the old one or a whole new one"),
    ("tests/workflow/test_failure_paths.py::test_a_study_solving_its_new_points_does_not_send_"
     "the_user_to_retry", "a grid value added while the cube exists",
     "no `pgl retry` hint (the run solves them); a real hole still gets it"),
    ("tests/cli/test_outputs.py", "--force over a label and a run file, a full disk (HDF5's "
     "\"Permission denied\"), a disk without room, `pgl retry -n` on a read-only study",
     "replaced only with --force; the output and the free space named, no temporary left; "
     "refused before the solve; nothing written"),
    ("tests/figures/test_explorer.py", "hostile strings (`</script>`, `<!--<script`, markup "
     "with handlers, entities, U+2028/9) in the study name, source, a start's name, a failure, "
     "stop and label reason and a feature's name; a study config that is not YAML, not a "
     "mapping, or an alias bomb", "escaped in the page's JSON, shown as text in Chromium, no "
     "script run; a page without commands"),
    ("tests/paper/test_paper_settings.py", "paper.out/page outside docs/ or results/ (../, "
     "absolute, README.md, a page not written by pglsolver), sequences of 1e12 time units, "
     "series_every 0 or 1e-9, 4000 snapshots at N = 256, paper.dpi 100000",
     "ParameterError naming the key, the value and the limit"),
    ("tests/numerics/test_kernels.py::test_a_corrupt_cache_is_compiled_again",
     "every file of numba's cache garbage", "a warning, the kernels compiled again, the run "
     "equal to the numpy kernels'"),
    ("tests/study/test_provenance.py", "a key an older state file lacks, swapped and "
     "foreign files, a kept solve of other settings, bad refinement fragments, a down-sweep "
     "from a start that does not exist, sizes of steps and theory samples",
     "the default is compared; never linked back or merged; one line naming the point and "
     "key; not_applicable, not failed; refused before work with the limit"),
]  # fmt: skip


def render() -> str:
    """docs/bad_inputs.md."""
    lines = [
        "## Bad inputs the test suite tries",
        "",
        "Generated from `tests/cli/bad_inputs.py` (`python -m tests.cli.bad_inputs > "
        "docs/bad_inputs.md`; `tests/cli/test_bad_inputs.py` checks this file is current).",
        "",
        f"**{len(CASES)} command lines** through `pgl` (`tests/cli/test_bad_inputs.py`). Every "
        "one is answered by one line `pgl <command>: error: ...` on stderr and exit code 2, "
        "before any work starts and without writing or changing a file; the line holds the "
        "text in the last column (the field and the value, or the cause). The handler is "
        "`pglsolver.cli.main`; the checks are `pglsolver.cli.checks` (paths, kinds of files, "
        "sizes: `--allow-large` lifts a size limit) and `pglsolver.study.config.load_config` "
        "(study configs, read the same way by Snakemake). `pgl ... | head` stops quietly (exit "
        "0); a query that matches nothing says so on stderr (exit 1).",
        "",
        "| case | bad input | command | the error line holds |",
        "|---|---|---|---|",
    ]
    for c in CASES:
        cmd = " ".join(("pgl", *c.argv)).replace("|", "\\|")
        how = f"`{c.expect}`" + (f" (config: `{c.config}`)" if c.config else "")
        if c.patch:
            how += f" ({c.patch[0]} raises {type(c.patch[1]).__name__})"
        lines.append(f"| {c.id} | {c.what} | `{cmd}` | {how} |")
    lines += ["", "Further bad inputs, in other suites:", ""]
    for test, what, how in OTHER_SUITES:
        lines.append(f"- `{test}`: {what} — {how}.")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # pragma: no cover
    print(render(), end="")
