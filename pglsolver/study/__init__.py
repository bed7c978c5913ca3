"""A parameter study: its config, grid points and folder, and the jobs the workflow runs.

Modules: ``schema`` and ``config`` (the validated config and its grid), ``axes`` (a study's grid
axes: its model's declared ones, and init, seed, epsilon, sweep), ``points`` (point tables,
``name~value`` paths, fragments), ``commands`` (the ``pgl run`` flags from the declarations,
and a point's ``pgl run`` line), ``layout`` (every path of a study's folder, and the
unlisted-points check), ``limits`` (size bounds), ``numerics_rule`` (each point's box, step
and cap in a study over b), ``jobs`` (what the rules and the CLI call: solve, classify,
theory, merge), ``run_record`` (what a state file was computed with and what a config asks of
it), ``provenance`` (each file checked against its record), ``resume`` (finished points kept),
``owner`` (who holds a study), ``resources`` (cluster time and memory of a solve),
``sequence`` (runs with snapshot times). The cube and what is read from it:
:mod:`pglsolver.cube`; the paper's figures: :mod:`pglsolver.paper`. docs/workflow.md.
"""
