# Density-model study (eq0a/eq0b, docs/density.md "The density study"): rolls -> squares as the
# coupling K = zeta rho0/beta crosses 1. Grid axes K (sets zeta = K beta/rho0 per point) and
# epsilon = gamma/gamma_c - 1 (sets gamma = (1 + epsilon) gamma_c, gamma_c = 3.3541 at
# omega = 3.5, b = 2, rho0 = 1; pglsolver.theory.density). Box 4 critical wavelengths
# (k_c = 1: L = 8 pi), N = 64, split stepper. The phase diagram is drawn over (K, epsilon) with
# the density theory's lines (K = 1, K = 9/5, onset epsilon = 0), not lines 1-7 of eq1.
# 8 x 4 points of about 5 s each:
#   snakemake --cores 2 --configfile config/density.yaml
study: density
grid:
  omega: [3.5]
  epsilon: [0.01, 0.02, 0.04, 0.08]
  b: [2.0]
  K: [0.8, 0.9, 1.1, 1.2, 1.4, 1.6, 1.8, 2.0]
  init: [noise]
  seed: [1]
model:
  name: density
  beta: 1.0
  rho0: 1.0
mesh:
  L: 25.132741228718345
  N: 64
numerics:
  stepper: split
  dt: 0.1
  t_end: 1500.0
  steady_tol: null
resources:
  batch_size: 4
plot:
  dpi: 100
