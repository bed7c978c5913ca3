"""The pseudo-spectral solver: equations, schemes, run parameters, the run loop and its files.

Modules: ``models`` (one module per equation, registered in ``MODELS``: each class is the one
home of what differs between models), ``steppers`` (the schemes, registered in ``SCHEMES`` with
their order, citation, cost and dt limit), ``operators`` (the block-diagonal linear operators),
``matfuncs`` (matrix φ-functions), ``_fft`` (the only pyFFTW user), ``kernels`` (numpy or numba
pointwise work), ``grid``, ``params`` (the frozen, validated ``RunSpec``), ``validate``,
``initial`` (initial states), ``solver`` (the loop) and ``trackers`` (its observers),
``diagnostics``, ``runfile`` (the run file and checkpoints), ``stability`` (the dt rule a study
is checked against), ``batch`` (many PGLE points stepped in one process: tested and
benchmarked, not used by the workflow).

See docs/numerics.md for the modules and the equations they implement (eq1, eq_11, sh1, eq0a).
"""
