study: paper_b4_subset50
grid:
  omega:
  - 1.0
  - 2.0
  gamma:
    start: 1.6
    stop: 4.0
    num: 25
  b:
  - 4.0
  q:
  - 0.0
  Phi:
  - 0.0
  init:
  - noise
  - interface
  seed:
  - 1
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
  omega_points: 101
  line7_points: 9
cube:
  fields: true
resources:
  batch_size: 16
  solve:
    threads: 1
    mem_mb: 1000
    runtime: 30
