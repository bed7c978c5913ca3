# The phase atlas: the numerical diagram of eq1 over (omega, gamma, b), from two starts: noise
# and two straight interfaces (as config/paper_b4.yaml; the interface start shows where straight
# walls stay straight, line 7, and needs flat states: points with s <= 1 are not_applicable).
#   snakemake --cores 2 --configfile config/atlas.yaml
# (wall time, figures and what they show: docs/atlas.md)
#
# b = 0.5, 1, 2, 4, 8 a factor 2 apart, and 3, 6 between: b enters the lines through omega*b
# (line 1 and line 3 need omega*b > 1) and 1 + b^2, so steps in log b see the change evenly;
# b = 4 is the paper's plane. More b values extend the same cube: only their points are
# solved (3 and 6 were added so, docs/atlas.md).
# omega in [0, 3] and gamma in [0.8, 5.0], steps of 0.2 (16 x 22 per plane, 2464 points):
# gamma = 0.8 lies below line 1 at every (omega, b) (line 1 >= 1), and gamma = 5 above line 7
# at every omega and b (line 7 is at most 4.69, at omega = 3, b = 8); one gamma range for
# every b keeps the cube a full box that `sel(b=...)` and the small multiples compare cell by
# cell.
# Numerics: those of config/paper_b4.yaml (validated at b = 4, docs/resolution.md), carried to
# each point by the numerics rule (pglsolver.study.numerics_rule): N = 128 everywhere, the box
# L = 100 scaled with the onset wavelength of line 1 at omega = 3, dt = 0.1 (the split step has
# no stability limit), the cap t = 1000 (L/100)^2 (domains shrink by curvature; never below
# 1000) or four growth times of the noise if longer, at most 2000. The rule's check at b = 0.5,
# 1 and 8: docs/resolution.md.
study: atlas
grid:
  omega: {start: 0.0, stop: 3.0, num: 16}
  gamma: {start: 0.8, stop: 5.0, num: 22}
  b: [0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0]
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
numerics_rule:
  enabled: true
  b_ref: 4.0
  cap_growth_times: 4.0
  cap_max: 2000.0
convergence:
  enabled: true
theory:
  omega_points: 601
  line7_points: 31
cube:
  # 2 x 2464 fields of 128 x 128 float32 x 2 = 0.65 GB before compression (gallery, explorer)
  fields: true
resources:
  # 154 jobs: each pays a fresh Python, numba and pyFFTW once (~1.4 s), for ~40 s of solves
  batch_size: 32
  solve:
    threads: 1
    mem_mb: 1000
