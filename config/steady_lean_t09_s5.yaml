# `snakemake steady_lift --configfile config/steady_lean_t09.yaml config/steady_lean_t09_s5.yaml
# --cores 2` (stacked on the 0.9 % lean overlay): a fourth grid of that family for mode 1, to
# test the irregular step of its three-grid sequence (2.2665 / 2.2659 / 2.2509 per unit W).
# The surfaces lie exactly 5 cells from the centre line (grid.dx_min_placing_surface with
# cells = 5, ny = 414), nx dx_min = 0.43 and ny = 0.8 nx as on the three coarser grids:
# 517 x 414 (214 k cells), largest x-ratio about 1.04. Only mode 1 is run (modes 2 and 3 are
# nulled), on both threads: the sequence s2 -> s5 took 0.65 M local steps, 81 min on this
# 2-core machine (s5: 50 min). Table and figure: results/tables/steady_lift_lean_t09_s5.csv.
steady_lift:
  study: lean_t09_s5
  inputs: {mode2: null, mode3: null}
  grids:
    l090_s5: {nx: 517, ny: 414, dx_min: 0.0008322656, align_edges: true}
resources: {dns_threads: 2}
