# Chance above line 7: paper_b4's noise start (b = 4, L = 100, N = 128, split dt = 0.1) on a
# strip of four omega (0.9-1.2) and 16 gamma (1.6-2.35, from 0.45 below to 0.69 above line 7),
# each with four seeds, every point run to the cap t = 1000 (the label window equals the cap,
# so no point stops early: each label is the state at the cap, and the cube records how fast
# its coarsening measures still changed there, label_change_ratio). Runs on 2 cores:
#   snakemake --cores 2 --configfile config/seeds_b4.yaml
# The class fractions over the seeds against gamma - line 7, with the figure:
#   python scripts/seed_fractions.py results/seeds_b4/cube.nc docs/seeds_b4
# (docs/paper_b4.md, "Chance above line 7").
study: seeds_b4
grid:
  omega: {start: 0.9, stop: 1.2, num: 4}
  gamma: {start: 1.6, stop: 2.35, num: 16}
  b: [4.0]
  q: [0.0]
  Phi: [0.0]
  init: [noise]
  seed: [1, 2, 3, 4]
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
  label_window: 1000.0
theory:
  omega_points: 121
  line7_points: 7
cube:
  fields: true
resources:
  batch_size: 32
  solve:
    threads: 1
    mem_mb: 1000
    runtime: 30
