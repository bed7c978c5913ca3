# Hysteresis (continuation) sweep at omega = 1, b = 4: gamma stepped up from 1.4 (started from
# noise) and then down from 1.5 (started from hexagons), each later point from the previous
# point's final state plus its own seeded noise (amplitude initial.noise: an unstable state
# leaves instead of passing as steady). Theory at omega = 1, b = 4 (pglsolver.theory): line 5
# gamma = 1.417, line 4 1.425, line 3 1.489, line 6 1.516; stripes and hexagons coexist
# between lines 4 and 3. The down-sweep starts below line 6 (hexagons started at 1.53 decay to
# the flat state). As shipped: stripes all the way up; hexagons down to 1.46, mixed at 1.44,
# stripes at 1.42 and 1.4, so the branches differ at 1.44-1.5 (docs/figures.md). The cube gets
# a dim sweep (up, down) and a variable start (each point's actual start); hysteresis.png marks
# where the branches differ. 2 x 6 chained solves to t_end (about 8 s each, 3 min in all;
# L = 100, N = 128; L = 50 holds too few wavelengths for hexagons):
#   snakemake --cores 2 --configfile config/hysteresis.yaml
study: hysteresis
grid:
  omega: [1.0]
  gamma: {start: 1.40, stop: 1.50, num: 6}
  b: [4.0]
  q: [0.0]
  Phi: [0.0]
  init: [noise]
  seed: [1]
hysteresis:
  enabled: true
  axis: gamma
  down_start: hexagons
mesh:
  L: 100.0
  N: 128
numerics:
  stepper: etdrk4
  dt: 0.1
  t_end: 400.0
  steady_tol: 1.0e-4
