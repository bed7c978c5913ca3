$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  Configuration of one pglsolver parameter study (config/config.yaml or config/<study>.yaml).
  Every key has a default except the grid axes of the model that have none (pgle, density:
  grid.omega and grid.gamma, or grid.epsilon); unknown keys are refused. The model's keys and
  grid axes, their bounds and defaults are injected from the models' parameter declarations
  (pglsolver.numerics.models, by pglsolver.study.schema).
type: object
additionalProperties: false

$defs:
  range:
    description: "Evenly spaced values: numpy.linspace(start, stop, num), both ends included."
    type: object
    additionalProperties: false
    required: [start, stop, num]
    properties:
      start: {type: number, description: "first value"}
      stop: {type: number, description: "last value (included)"}
      num: {type: integer, minimum: 1, description: "number of values"}
  resources:
    type: object
    additionalProperties: false
    properties:
      threads: {type: integer, minimum: 1, default: 1, description: "threads of each job"}
      mem_mb: {type: integer, minimum: 1, default: 1000, description: "memory of each job (MB)"}
      runtime: {type: integer, minimum: 1, default: 30, description: "wall-time limit of each job (minutes)"}
    default: {}
  point:
    description: "One grid point (the form `pgl refine` writes): every axis, one value each."
    type: object
    additionalProperties: false
    # required and the number axes (omega, gamma, b, q, Phi: pglsolver.study.points.AXES)
    # injected from the default model's declarations by pglsolver.study.schema
    properties:
      init: {type: string}  # enum: pglsolver.numerics.params.INIT_KINDS (injected)
      seed: {type: integer, minimum: 0}

properties:
  study:
    description: "Name of the study; outputs go to <results>/<study>/."
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    default: default
  results:
    description: "Directory that holds every study's outputs: results or a folder inside it (relative, no '..')."
    type: string
    minLength: 1
    default: results
  allow_large:
    description: "Lift the size limits (grid points, values per axis, mesh points; pglsolver.study.limits) for a deliberately large study."
    type: boolean
    default: false
  grid:
    description: >-
      The axes of the study; the grid is their Cartesian product, one job per point. The
      axes are the model's (pglsolver.study.axes): pgle omega, gamma, b, q, Phi, and eps, r0
      where given; density the same with zeta, beta, rho0 and K = zeta rho0/beta, and epsilon
      in place of gamma; then init and seed. Each axis's bounds, description and default (by
      model) are injected from the model's parameter declarations by pglsolver.study.schema.
    type: object
    additionalProperties: false
    # the axes of the models' parameters and epsilon injected (pglsolver.study.schema); the
    # required ones checked by pglsolver.study.points.check_grid_axes
    properties:
      init:
        description: "Initial conditions, one axis value each."
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string}  # enum: pglsolver.numerics.params.INIT_KINDS (injected)
        # default [InitSpec.kind] injected per model (pglsolver.study.schema.grid_defaults)
      seed:
        description: "Random seeds (replicates): a list of integers >= 0 or a {start, stop, num} range of integers."
        oneOf:
          - type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 0}
          - $ref: "#/$defs/range"
        # default [InitSpec.seed] injected per model (pglsolver.study.schema.grid_defaults):
        # the seed of a lone `pgl run`
  points:
    description: >-
      Extra points appended to the grid (deduplicated), e.g. a refinement round written by
      `pgl refine cube.nc -o refine.yaml` and passed as a second --configfile.
    type: array
    items: {$ref: "#/$defs/point"}
    default: []
  point_files:
    description: >-
      Fragment files of `pgl refine` (paths relative to the working directory) whose points are
      appended to the grid: one file per refinement round (Snakemake's config merge replaces
      lists, so successive rounds are listed here rather than as several `points:` lists).
    type: array
    items: {type: string, minLength: 1}
    default: []
  hysteresis:
    description: >-
      Continuation sweeps: the grid's `axis` is stepped up (from its first value, started from
      the grid's init) and then down (from its last value), each point started from the final
      state of the previous one plus the point's seeded noise (amplitude initial.noise); the
      cube gets a dim `sweep` = up, down and a variable `start` (each point's actual start).
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: false, description: "run the study as up and down sweeps"}
      # enum: the models' always-present number axes (injected)
      axis: {type: string, default: gamma, description: "the stepped axis"}
      down_start:
        description: "initial state of the down-sweep's first point: an init kind, or `continue` (the up-sweep's last final state)"
        type: string  # enum: continue and pglsolver.numerics.params.INIT_KINDS (injected)
        default: flat
  analysis:
    description: "Measurements made from each run besides the pattern class."
    type: object
    additionalProperties: false
    default: {}
    properties:
      drift:
        description: "measure the interface velocity (pglsolver.analysis.drift.interface_velocity) of every point: cube variables v, v_stderr and the figure drift.png (for init: interface runs in quasi-1D boxes)"
        type: boolean
        default: false
  model:
    description: "The equation and its parameters that do not vary over the grid."
    type: object
    additionalProperties: false
    default: {}
    properties:
      name:
        # enum injected from pglsolver.numerics.models.MODELS by pglsolver.study.schema
        description: "pgle: eq1 (with non-local term when eps > 0); density: eq0a/eq0b."
        type: string
        default: pgle
      # the parameter keys (eps, r0, w_norm, zeta, ...) injected from each model's parameter
      # declarations (pglsolver.numerics.models) by pglsolver.study.schema
  mesh:
    description: "Periodic box L x L on an N x N mesh; Lx, Ly, Nx, Ny override one side (quasi-1D boxes)."
    type: object
    additionalProperties: false
    default: {}
    properties:
      L: {type: number, exclusiveMinimum: 0, default: 50.0, description: "box side L"}
      N: {type: integer, minimum: 8, multipleOf: 2, default: 64, description: "mesh points per side (even)"}
      Lx: {type: number, exclusiveMinimum: 0, description: "box length along x (default: L)"}
      Ly: {type: number, exclusiveMinimum: 0, description: "box length along y (default: L)"}
      Nx: {type: integer, minimum: 8, multipleOf: 2, description: "mesh points along x (default: N)"}
      Ny: {type: integer, minimum: 8, multipleOf: 2, description: "mesh points along y (default: N)"}
  numerics:
    description: "Time stepping and run control of every solve."
    type: object
    additionalProperties: false
    default: {}
    properties:
      stepper:
        # enum and default injected from pglsolver.numerics.steppers (SCHEMES, DEFAULT_STEPPER)
        # by pglsolver.study.config.schema
        type: string
        description: "time stepper (a scheme of pglsolver.numerics.steppers.SCHEMES)"
      dt: {type: number, exclusiveMinimum: 0, default: 0.1, description: "time step"}
      t_end: {type: number, exclusiveMinimum: 0, default: 300.0, description: "final time (unless steady earlier)"}
      precision:
        # enum and default injected from pglsolver.numerics (_fft.PRECISIONS, Numerics.precision)
        type: string
        description: "dtype of the fields while stepping: float64, or float32 (single-precision FFTW and fields; changes results beyond round-off, so changing it reruns the solves)"
      kernels:
        # enum and default injected from pglsolver.numerics (kernels.KERNELS, Numerics.kernels)
        type: string
        description: "pointwise work of the steppers: auto (compiled with numba where installed on meshes of N = 128 and more, numpy below, unless PGLSOLVER_KERNELS=numpy), numpy (the reference) or numba; the two agree to round-off"
      steady_tol:
        description: "stop once ||d_t psi||/||psi|| < steady_tol for steady_window; null: run to t_end"
        type: [number, "null"]
        exclusiveMinimum: 0
        # default injected from pglsolver.numerics.params.Numerics (null: off), as below
      steady_window: {type: number, exclusiveMinimum: 0, description: "time the steady criterion must hold"}
      diag_every: {type: number, exclusiveMinimum: 0, description: "time between diagnostics samples"}
      max_amplitude: {type: number, exclusiveMinimum: 0, description: "|psi| above this is a blow-up (the point is marked failed)"}
  numerics_rule:
    description: >-
      Per-point numerics for a study over b (pglsolver.study.numerics_rule, docs/resolution.md):
      mesh.L, numerics.dt and numerics.t_end are taken as validated at b = b_ref, and each
      point gets the box L scaled with the onset wavelength of line 1 at the study's largest
      omega (N unchanged), dt = min(numerics.dt, the stepper's stability limit at its gamma)
      and a cap t_end of at least t_end (L/L_ref)^2 and cap_growth_times growth times of the
      noise, at most cap_max.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: false, description: "take each point's L, dt and t_end from the rule"}
      b_ref: {type: number, exclusiveMinimum: 0, default: 4.0, description: "the b at which mesh and numerics were validated"}
      cap_growth_times: {type: number, exclusiveMinimum: 0, default: 4.0, description: "the cap is at least this many growth times ln(1/noise)/sigma* of the fastest mode of psi = 0"}
      cap_max:
        type: ["number", "null"]
        exclusiveMinimum: 0
        default: null
        description: "largest cap (null: 2 x numerics.t_end)"
  convergence:
    description: >-
      The label-stability stop (pglsolver.analysis.convergence): classify the field during each
      solve and stop once its label and deciding features stayed the same for a window of
      W = max(label_window, label_window_factor / |sigma|), sigma the point's slowest linear rate,
      and its coarsening measures (wall length, minority area, domains, spots) would change by
      less than their tolerance up to the cap; t_end stays the cap, and a point that reaches it
      still changing is provisional. Changing these reruns the solves.
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: false, description: "classify during the solves and stop on a settled label and a stationary state"}
      label_every: {type: number, exclusiveMinimum: 0, default: 10.0, description: "time between in-run classifications (~50 ms each at N = 256)"}
      label_window: {type: number, exclusiveMinimum: 0, description: "least time the label must hold (the floor of W)"}
      label_window_factor: {type: number, exclusiveMinimum: 0, description: "W is at least this many linear time scales 1/|sigma| (a linear perturbation changes by e^factor over W)"}
      label_tol: {type: number, exclusiveMinimum: 0, description: "allowed spread over W of the confidence and fractions (absolute) and of amplitudes and k_dom (relative)"}
  initial:
    # defaults of these keys, of numerics.steady_tol ... max_amplitude and of convergence.label_window
    # ... label_tol are injected from the dataclasses of pglsolver.numerics.params (the one registry
    # of run defaults, shared with `pgl run`) by pglsolver.study.schema
    description: "Settings of the initial conditions named in grid.init."
    type: object
    additionalProperties: false
    default: {}
    properties:
      noise: {type: number, minimum: 0, description: "amplitude of the seeded noise"}
      sign: {enum: [1, -1], description: "sign of the flat state +-sqrt(s-1)"}
      radius: {type: number, exclusiveMinimum: 0, description: "spot radius"}
      hex_k: {type: [number, "null"], exclusiveMinimum: 0, description: "hexagon wavenumber (null: most unstable)"}
  classifier:
    description: "Overrides of pglsolver.analysis.classify.ClassifierSettings (name: value); changing them reruns only classify, merge and plot."
    type: object
    default: {}
  theory:
    description: "Theory lines drawn over the phase diagram."
    type: object
    additionalProperties: false
    default: {}
    properties:
      omega_points: {type: integer, minimum: 2, default: 301, description: "omega samples of lines 1-6"}
      line7_points: {type: integer, minimum: 2, default: 9, description: "omega samples of line 7 (one interface BVP each), interpolated"}
  cube:
    description: "Contents of the result cube."
    type: object
    additionalProperties: false
    default: {}
    properties:
      fields: {type: boolean, default: true, description: "store the final psi_re, psi_im of every point (needed by the gallery)"}
      drop_points: {type: boolean, default: false, description: "let the merge leave out solved points in runs/ that the config no longer lists (e.g. a refinement round's fragment removed from point_files); false: the merge refuses, so a refined study never shrinks silently"}
  paper:
    description: >-
      The paper's figures (config/paper.yaml, workflow/rules/paper.smk): output folder, page,
      the sequences (runs with snapshot times) and the cube of Fig. phase; checked by
      pglsolver.paper.numbers.paper_settings. No default: a study without it has no paper target.
    type: object
  plot:
    description: "Figures."
    type: object
    additionalProperties: false
    default: {}
    properties:
      dpi: {type: integer, minimum: 20, maximum: 1200, default: 150, description: "resolution of the PNG figures (at most 1200, as pgl plot --dpi)"}
  resources:
    description: "Threads and resources of the jobs (per rule group)."
    type: object
    additionalProperties: false
    default: {}
    properties:
      batch_size:
        description: >-
          Grid points solved (and classified) per job: 1 gives one job per point and stage;
          k > 1 gives one solve job and one classify job per k points (one process, imports and
          FFT plans reused), for studies of many short solves. Not used by hysteresis sweeps.
        type: integer
        minimum: 1
        default: 1
      solve:
        description: >-
          the solve jobs; mem_mb and runtime left null are derived from the mesh, t_end, dt and
          the stepper (pglsolver.study.resources.solve_resources)
        type: object
        additionalProperties: false
        default: {}
        properties:
          threads: {type: integer, minimum: 1, default: 1, description: "threads of each solve job"}
          mem_mb:
            type: ["integer", "null"]
            minimum: 1
            default: null
            description: "memory of each solve job (MB); null: derived from N"
          runtime:
            type: ["integer", "null"]
            minimum: 1
            default: null
            description: "wall-time limit of each solve job (minutes); null: derived from N, t_end, dt"
      other:
        $ref: "#/$defs/resources"
        description: "classify, theory, merge and plot jobs"
        default: {}
