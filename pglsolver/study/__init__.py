"""A parameter study: its config, grid points and folder, the jobs the workflow runs, its cube.

Modules: ``schema`` and ``config`` (the validated config and its grid), ``points`` (axes, point
tables, ``name~value`` paths, fragments), ``layout`` (every path of a study's folder, and the
unlisted-points check), ``limits`` (size bounds), ``numerics_rule`` (each point's box, step
and cap in a study over b), ``jobs`` (what the rules and the CLI call:
solve, classify, theory, merge), ``run_record`` (what a state file was computed with and what
a config asks of it), ``provenance`` (each file checked against its record), ``resume``
(finished points kept), ``owner`` (who holds a study), ``resources`` (cluster time and memory
of a solve), ``cube`` (merge, netCDF form, lazy opening) with ``point_reader`` (a point's files
read for the merge) and ``field_stream`` (the fields streamed with dask), ``query``,
``boundaries`` (class boundaries against the theory lines), ``refine`` (new points at class
boundaries), ``sequence`` (runs with snapshot times), ``paper`` and ``paper_page`` (the paper's
parameters, runs and numbers; docs/paper.md). docs/workflow.md.
"""
