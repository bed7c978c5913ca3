# Common helpers: validate the config (pglsolver.studyconfig, the same code the CLI and tests
# use), expand the grid into a Paramspace and name the study's files.
import json

import pglsolver
from snakemake.utils import Paramspace
from pglsolver.pipeline import theory_omega
from pglsolver.studyconfig import AXES, axis_values, grid, load_config, run_params, study_dir

# A wrong key, type or value stops here, before any job, naming the key path and the value.
config.update(load_config(config))

STUDY = str(study_dir(config))
PARAMSPACE = Paramspace(grid(config), filename_params=None)
POINT = PARAMSPACE.wildcard_pattern
RUN = f"{STUDY}/runs/{POINT}"
LOGS = f"{STUDY}/logs"
B_VALUES = axis_values(config, "b")
CUBE = f"{STUDY}/cube.nc"
FIGURES = [
    f"{STUDY}/phase_diagram.png",
    f"{STUDY}/phase_diagram.svg",
    f"{STUDY}/gallery.png",
]
THEORY = expand(f"{STUDY}/theory/b~{{b}}.nc", b=B_VALUES)
RESOURCES = config["resources"]


wildcard_constraints:
    **{axis: "[^/]+" for axis in AXES},


def point_files(name):
    """The file `name` of every grid point (input of the merge)."""
    return expand(f"{STUDY}/runs/{{point}}/{name}", point=PARAMSPACE.instance_patterns)


def solve_params(wildcards):
    """The RunSpec mapping of the point named by the wildcards, as JSON."""
    return json.dumps(run_params(config, PARAMSPACE.instance(wildcards)), sort_keys=True)
