# Interface-drift study (speed, Fig. interf_speed): straight interfaces (init: interface) in a
# quasi-1D periodic box, subharmonic forcing q e^{i Phi} (eq_11); the interface velocity of every
# run (analysis.drift) becomes the cube variables v, v_stderr and the figure drift.png (v vs q
# and vs Phi with the theory q alpha sin(Phi - Phi0)). 4 x 6 points, about 1 s each:
#   snakemake --cores 2 --configfile config/drift.yaml
study: drift
grid:
  omega: [1.0]
  gamma: [2.5]
  b: [4.0]
  q: [0.005, 0.01, 0.015, 0.02]
  # k pi / 3, k = -2..3
  Phi: [-2.0943951024, -1.0471975512, 0.0, 1.0471975512, 2.0943951024, 3.1415926536]
  init: [interface]
  seed: [1]
mesh:
  # two interfaces 48 apart (~30 decay lengths of the oscillatory tails at b = 4)
  L: 96.0
  N: 256
  Ly: 2.5
  Ny: 8
numerics:
  stepper: split
  dt: 0.05
  t_end: 240.0
  steady_tol: null
  diag_every: 1.0
initial:
  noise: 0.0
analysis:
  drift: true
