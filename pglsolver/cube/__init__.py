"""The result cube of a study and what is read from it.

Modules: ``merge`` (a study's point files merged into the cube and its point form, the cube's
netCDF format and lazy opening) with ``point_reader`` (a point's files read for the merge) and
``field_stream`` (the fields streamed block-wise with dask); ``query`` (points by axis values,
class or status), ``boundaries`` (class boundaries against the theory lines) and ``refine``
(new points at class boundaries). docs/workflow.md.
"""
