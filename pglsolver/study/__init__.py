"""A parameter study: its config, grid points and folder, the jobs the workflow runs, its cube.

Modules: ``schema`` and ``config`` (the validated config and its grid), ``points`` (axes, point
tables, ``name~value`` paths, fragments), ``layout`` (every path of a study's folder, and the
unlisted-points check), ``limits`` (size bounds), ``jobs`` (what the rules and the CLI call:
solve, classify, theory, merge), ``provenance`` (what each file was computed with), ``resume``
(finished points kept), ``owner`` (who holds a study), ``resources`` (cluster time and memory
of a solve), ``cube`` (merge, netCDF form, lazy opening), ``query``, ``boundaries`` (class
boundaries against the theory lines), ``refine`` (new points at class boundaries).
docs/workflow.md.
"""
