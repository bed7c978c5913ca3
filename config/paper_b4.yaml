# The paper's Fig. phase at publication resolution: b = 4, omega in [0, 3], gamma in [0.8, 4]
# (31 x 33 = 1023 points, steps of 0.1), box L = 100, from two starts: noise and two straight
# interfaces (the figure has a panel for each, side by side). Numerics chosen by the
# resolution study (docs/resolution.md,
# benchmarks/bench_resolution.py): N = 128, split step dt = 0.1, the label-stability stop with
# a cap t = 1000 agreed with N = 256, ETDRK4 dt = 0.2 run to t = 1000 on 33 of 33 sampled
# points at 1.6 % of its cost. Runs on 2 cores:
#   snakemake --cores 2 --configfile config/paper_b4.yaml
# (measured wall time, counts and figures: docs/paper_b4.md). An interface start needs flat
# states: the 354 points with s = sqrt(gamma^2 - omega^2) <= 1 are recorded not_applicable.
study: paper_b4
grid:
  omega: {start: 0.0, stop: 3.0, num: 31}
  gamma: {start: 0.8, stop: 4.0, num: 33}
  b: [4.0]
  q: [0.0]
  Phi: [0.0]
  init: [noise, interface]
  seed: [1]
model:
  name: pgle
mesh:
  L: 100.0
  N: 128
numerics:
  stepper: split
  dt: 0.1
  t_end: 1000.0
  steady_tol: null
convergence:
  enabled: true
theory:
  omega_points: 601
  line7_points: 31
cube:
  # 2 x 1023 fields of 128 x 128 float32 x 2 = 0.27 GB before compression (the gallery needs
  # them)
  fields: true
resources:
  # 64 jobs: each pays a fresh Python, numba and pyFFTW once (~1.4 s), for ~25 s of solves
  batch_size: 32
  solve:
    threads: 1
    mem_mb: 1000
    # a batch of 32 points: ~1 CPU s per noise-start point on average, up to ~15 s for a point
    # that runs to the cap (10 000 steps), as most interface starts between lines 3 and 7 do
    runtime: 30
