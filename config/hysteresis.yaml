# Hysteresis (continuation) sweep at omega = 1, b = 4: gamma stepped up from 1.30 (started from
# noise) and then down from 1.50 (started from the flat state), each point from the previous
# point's final state. Theory at omega = 1, b = 4 (pglsolver.theory): line 5 gamma = 1.417,
# line 4 1.425, line 3 1.489, line 6 1.516. The cube gets a dim sweep (up, down) and
# hysteresis.png marks where the branches differ.
#   snakemake --cores 2 --configfile config/hysteresis.yaml
study: hysteresis
grid:
  omega: [1.0]
  gamma: {start: 1.30, stop: 1.50, num: 5}
  b: [4.0]
  q: [0.0]
  Phi: [0.0]
  init: [noise]
  seed: [1]
hysteresis:
  enabled: true
  axis: gamma
  down_start: flat
mesh:
  L: 50.0
  N: 64
numerics:
  stepper: etdrk4
  dt: 0.1
  t_end: 400.0
  steady_tol: 1.0e-4
