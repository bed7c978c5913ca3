# The paper regenerated (docs/paper.md): every numerical figure of the paper from one command,
#   snakemake --cores 2 --configfile config/paper.yaml
# The study part of this file is the coarse noise-start Fig. phase (used when the paper_b4 cube,
# paper.phase_cube, has not been run); the paper: section lists the output folder, the page and
# the sequences (runs with snapshot times, pglsolver.study.sequence): each is a sequence figure
# of pglsolver.paper.registry, which declares every figure (the theory figures with the
# paper's captions' parameters: they need no settings here).
study: paper
grid:
  omega: {start: 0.5, stop: 3.0, num: 6}
  gamma: {start: 0.9, stop: 3.9, num: 11}
  b: [4.0]
  q: [0.0]
  Phi: [0.0]
  init: [noise]
  seed: [1]
model:
  name: pgle
mesh:
  L: 50.0
  N: 64
numerics:
  stepper: split
  dt: 0.1
  t_end: 400.0
  steady_tol: 1.0e-4
convergence:
  enabled: true
resources:
  batch_size: 6
plot:
  dpi: 90
paper:
  out: docs/paper
  page: docs/paper.md
  dpi: 90
  # Fig. phase from the publication-resolution study when its cube exists
  # (snakemake --configfile config/paper_b4.yaml), else from this file's coarse study
  phase_cube: results/paper_b4/cube.nc
  phase_theory: [results/paper_b4/theory/b~4.0.nc]
  sequences:
    interf_fig:
      # two straight interfaces: at the default noise 0.01 the paper's sequence comes about
      # 500 time units late (1/lambda_max = 226 per e-fold); noise 0.1 (2.3 e-folds more)
      # brings it onto the paper's times
      run: {model: pgle, omega: 2.0, gamma: 2.9, b: 4.0, L: 100.0, N: 128, dt: 0.1,
            stepper: split, init: interface, seed: 1, noise: 0.1}
      times: [1000, 1600, 2300, 4640]
      series_every: 20
      title: "Fig. interf_fig: ω = 2, γ = 2.9, b = 4, L = 100, N = 128"
      start: "two straight interfaces + seeded noise 0.1 (seed 1)"
    supos_a:
      run: {model: pgle, omega: 1.2, gamma: 1.85, b: 4.0, eps: 0.002, r0: 40.0, w_norm: none,
            L: 160.0, N: 128, dt: 0.1, stepper: split, init: interface, seed: 1, noise: 0.01}
      times: [1000, 3000, 5000]
      series_every: 50
      title: "Fig. supos (a): ω = 1.2, γ = 1.85, b = 4, ε = 0.002, r0 = 40, L = 160, N = 128, w_norm none"
      start: "two straight interfaces + seeded noise 0.01 (seed 1)"
    supos_b:
      # continued from (a)'s final state, gamma lowered to 1.75 (a continuation from (a) down
      # in gamma); the clock goes on from (a)'s t = 5000
      run: {model: pgle, omega: 1.2, gamma: 1.75, b: 4.0, eps: 0.002, r0: 40.0, w_norm: none,
            L: 160.0, N: 128, dt: 0.1, stepper: split, init: results/paper/sequences/supos_a.nc,
            perturb: 0.01, seed: 1, t_end: 3000.0}
      times: [6000, 8000]
      series_every: 50
      title: "Fig. supos (b): ω = 1.2, γ = 1.75, b = 4, ε = 0.002, r0 = 40, L = 160, N = 128, w_norm none"
      start: "the final state of (a) (γ = 1.85, t = 5000) + seeded noise 0.01, γ lowered to 1.75"
    supos_c:
      run: {model: pgle, omega: 1.2, gamma: 2.2, b: 4.0, eps: 0.002, r0: 40.0, w_norm: none,
            L: 100.0, N: 128, dt: 0.1, stepper: split, init: spot, radius: 10.0, seed: 1,
            noise: 0.01}
      times: [500, 1000, 2000]
      series_every: 20
      title: "Fig. supos (c): ω = 1.2, γ = 2.2, b = 4, ε = 0.002, r0 = 40, L = 100, N = 128, w_norm none"
      start: "a spot of the other phase, radius 10, + seeded noise 0.01 (seed 1)"
    interf_fig1:
      run: {model: sh, delta: 1.4, L: 100.0, N: 128, dt: 0.1, stepper: split, init: spot,
            radius: 10.0, seed: 1, noise: 0.01}
      times: [200, 1300, 1700, 1900]
      series_every: 20
      title: "Fig. interf_fig1: SHE, δ = 1.4, L = 100, N = 128"
      start: "a circular spot, radius 10, + seeded noise 0.01 (seed 1)"
    density_squares:
      # K = zeta rho0 / beta = 1.4 > 1, epsilon = 0.04 (gamma = 1.04 gamma_c, gamma_c = 3.3541
      # at omega = 3.5, b = 2): squares (docs/density.md)
      run: {model: density, omega: 3.5, gamma: 3.48826, b: 2.0, zeta: 1.4, beta: 1.0,
            rho0: 1.0, L: 25.132741228718345, N: 64, dt: 0.1, stepper: split, init: noise,
            seed: 1}
      times: [500, 1000, 1500]
      series_every: 25
      title: "density model (eq0a/eq0b): K = 1.4, ε = 0.04, ω = 3.5, b = 2, L = 8π, N = 64"
      start: "seeded noise 0.01 (seed 1)"
  # what each picture shows (written after looking at it), printed after its table
  notes: docs/paper/notes.yaml
