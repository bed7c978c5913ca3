study: paper_b4_subset396
grid:
  omega:
  - 0.5
  - 1.0
  - 1.5
  - 2.0
  - 2.5
  - 3.0
  gamma:
    start: 0.8
    stop: 4.0
    num: 33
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
  omega_points: 601
  line7_points: 31
cube:
  fields: true
resources:
  batch_size: 16
  solve:
    threads: 1
    mem_mb: 1000
    runtime: 30
