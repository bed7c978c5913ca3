"""Analysis of solved fields: the pattern classifier, its features and validation, drift.

Modules: ``patterns`` (the registry of pattern classes: CF flags, colours, families),
``settings`` (every threshold of the classifier, and its version: light, read while the workflow
plans), ``spectrum``, ``topology`` (Fourier and periodic-mask tools), ``features`` and
``amplitude`` (the features of a final field), ``rules`` (the decision on the features),
``classify`` (a field or a run file to a label file), ``convergence`` (the label-stability stop,
a tracker of the run), ``drift`` (interface velocity from runs, eq_11), ``synthetic`` and
``validation``/``validation_runs`` (the classifier's test patterns and its labelled validation
set), ``lab_fits`` (the experiment's data, eq2_1). docs/classify.md.
"""
