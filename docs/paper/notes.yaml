# What each picture of docs/paper.md shows, written after looking at it (read by the rule
# paper_page and printed after the figure's table; changing it redraws nothing).
int_num: >-
  As the caption: A (solid) rises from −√(s−1) to +√(s−1) through x = 0 with one overshoot on
  each side; B (dashed) is a small odd bump, positive left of the centre and negative right of it.
int_spec: >-
  Both curves in one panel as in the paper: the solid one (ω = 1.3) is positive for 0 < k < 0.268
  (the inset), the dashed one (ω = 1) is below zero for every k > 0. The kinks near k = 0.8 are
  where the largest eigenvalue changes branch.
adj: >-
  A⁺ (solid) is one even peak at the interface with small side lobes, B⁺ (dashed) an even trough
  of the opposite sign; both vanish by |x| ≈ 15.
interf_fig: >-
  The paper's four stages at its four times: (a) a slightly undulating pair of walls, (b)
  fingers grown from them across the box, (c) a labyrinth, (d) a labyrinth whose wall length
  changed by 2 % since (c). The start's noise 0.1 is ten times the default: at 226 time units
  per e-fold that brings the stages ln 10 × 226 ≈ 520 time units earlier, the delay seen in a run
  with the default noise.
  The series shows the labels interface → decorated interface → mixed → labyrinth and the
  wall length growing eightfold between t ≈ 1000 and 2300, then flat.
supos_a: >-
  A straight pair of walls at t = 1000, undulating at t = 3000 and a strongly decorated
  interface of about five periodic undulations per wall at t = 5000, as the paper's (a). The
  wall length is 1.4 times its start at t = 3000 and 2.4 times at t = 5000, where its growth
  has nearly stopped: the interface is not yet saturated at t = 3000.
supos_b: |-
  **A long transient, not a stationary state.** Continued from (a)'s final state with γ0
  lowered to 1.75 (the first table), the decorations lengthen into long interleaved fingers (wall
  length from 748 to about 1160 by t = 8000, then level; the classifier calls them `squares`,
  a misnomer: no class describes interleaved fingers) and no spot forms. The walls feel
  γ0 + w, not γ0; from the stored final fields with the model's own eq. w
  (`python scripts/supos_spots.py forcing`; walls: |A| < R/2), against line 7 and the isolated
  super-oscillon's fold 1 and saddle-node at ω = 1.2 (docs/theory.md):

  | state | γ0 | γ0 + w on the walls (10–90 % of the wall pixels) | γ0 + the box mean of w | line 7 | fold 1 | saddle-node |
  |---|---|---|---|---|---|---|
  | (a) saturated interface | 1.85 | 2.0595 (2.048–2.073) | 2.048 | 2.0473 | 2.0477 | 2.3447 |
  | (b) continued from (a) | 1.75 | 2.0560 (2.050–2.062) | 2.055 | 2.0473 | 2.0477 | 2.3447 |
  | (c) single spot | 2.2 | 2.2421 (at the spot) | | 2.0473 | 2.0477 | 2.3447 |

  Both saturated interfaces sit 0.01 above line 7 (eq. w holds the walls at zero line
  tension; r0 = 40 spreads w over the box, so the box mean is close), (c) inside the window of
  stable spots. A spot beside (b)'s walls feels ≈ 2.056, just above fold 1, where an isolated
  super-oscillon is stable but large and marginal (its radius grows without bound as γ falls
  to line 7). Spots seeded into (a)'s state at γ0 = 1.75 (discs of the other phase 3 from the
  walls, no noise; `python scripts/supos_spots.py spots 12000`, to t = 17000, four times the
  (b) run's 3000): four of radius 5 grow at once to radius ≈ 7 (area 630 at t = 5250) and then
  stay bound beside the decorations, their area within 8 % of 681 for t ≈ 5750–7750 — the
  caption's picture, an interface with bound super-oscillons (panels (a)–(c) below) — and
  afterwards keep growing (area ×2.6 by t = 17000, from 4 to 8 small domains as they lengthen
  and split); of four of radius 10, two join the walls at once and the other two grow from
  t = 5250 on (area 455 → 1350, ×3.0). Bound super-oscillons in this model are marginal: long
  transients whose life depends on the start.
  ![spots' area and number against t](figures/supos_b_spots.png)
  ![four spots of radius 5 at t = 5250 to 17000](figures/supos_b_spots_n4_r5.png)
supos_c: >-
  The spot of radius 10 shrinks within t ≈ 200 to a stable single super-oscillon of radius
  about 3.5 (wall length 22 = its circumference), unchanged to t = 2000, as the paper's (c).
sup_osc: >-
  (a) Both stable states at γ = 1.8: left, A(0) = −0.942; right, a wider one, A(0) = −0.666.
  Which of them the paper's (a) shows is not known: the paper's source has no figure files. (b) Their m = 0 eigenfunctions, peaked at the
  spot's wall (r ≈ 6 and 10).
phase_theory: >-
  Lines 1–7 alone, numbered where they leave the frame (line 7 through the top, its number
  above it; lines 2, 4 and 5 share one number): line 1 lowest, lines 2, 4, 5 nearly on one
  another, then 3 and 6, line 7 highest; all meet near γ = 1 as ω → 0.
phase:
  # by the study the picture is drawn from (the table's source row): paper.phase_cube when it
  # exists (snakemake --cores 2 --configfile config/paper_b4.yaml first), else this config's own
  paper_b4: >-
    The paper_b4 study (config/paper_b4.yaml: b = 4, 31 × 33 points from noise, left, and from
    two straight interfaces, right; L = 100, N = 128, dt = 0.1, up to t = 1000 with the
    label-stability stop): none below line 1, stripes between line 1 and lines 3–6, labyrinths
    between lines 3 and 7, super-oscillons, interfaces and then flat states above line 7 from
    noise; from the interface start straight walls everywhere above line 7, decorating into
    labyrinths below it — the regions of the paper's caption (docs/paper_b4.md has the counts).
  paper: >-
    The coarse noise study of config/paper.yaml (b = 4, 6 × 11 points from noise; L = 50, N = 64,
    up to t = 400), drawn because the paper_b4 cube does not exist: none below line 1, stripes
    from line 1 up to lines 3–6, labyrinths between them and line 7, above line 7 interfaces,
    with super-oscillons and decorated interfaces next to it at ω = 1.5–2, flat states only at
    ω = 0.5. Its cells are too large to show the bands between lines 2 and 6; the paper's
    picture is the paper_b4 study's (29 min on 2 cores, docs/paper_b4.md).
interf_fig1: >-
  The spot's wall (t = 200) breaks into fingers that fill most of the box by t = 1300 (the
  classifier says `squares` there) and a
  labyrinth by t = 1700, unchanged at t = 1900: the paper's sequence at its times, from a spot of
  radius 10 and noise 0.01 (the paper does not state them).
interf_speed: >-
  The simulated velocities (•) lie on the theory line in both panels, as in the paper; the
  inset's Φ = ±π point is at the right edge.
density_squares: >-
  From noise, a disordered pattern at t = 500 orders into squares by t = 1000 (labelled
  `squares`) and stays so to t = 1500.
