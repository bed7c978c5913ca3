# A tiny study for the workflow tests: 2 x 2 points, N = 16, short runs (seconds in all).
study: tiny
grid:
  omega: [0.5, 1.0]
  gamma: {start: 1.5, stop: 2.5, num: 2}
  b: [4.0]
  q: [0.0]
  Phi: [0.0]
  init: [noise]
  seed: [1]
mesh:
  L: 20.0
  N: 16
numerics:
  stepper: etdrk4
  dt: 0.2
  t_end: 10.0
  steady_tol: null
