# `snakemake steady_lift --configfile config/steady_lean_t2.yaml config/steady_lean_t2_s5.yaml
# --cores 2` (stacked on the 2 % lean overlay): a fourth grid of that family for mode 1. At 2 %
# the lean family's three-grid limit (2.139 per unit W) and the consistent family's (2.035)
# differ by 5 %; this grid is a holdout for the lean family's law. The surfaces lie exactly
# 5 cells from the centre line (grid.dx_min_placing_surface with cells = 5, ny = 348),
# nx = 5 x 87 and nx dx_min = 0.80 as on the coarser grids: 435 x 348 (151 k cells). Only mode 1
# is run (modes 2 and 3 are nulled), on both threads: 25 min for s2 -> s5 (s5: 17 min).
# Table and figure: results/tables/steady_lift_lean_t2_s5.csv.
steady_lift:
  study: lean_t2_s5
  inputs: {mode2: null, mode3: null}
  grids:
    l200_s5: {nx: 435, ny: 348, dx_min: 0.0018421733, align_edges: true}
resources: {dns_threads: 2}
