# `snakemake steady_lift --configfile config/steady_lean_t09.yaml
# config/steady_lean_t09_s5_mode2.yaml --cores 2` (stacked on the 0.9 % lean overlay): the
# fourth grid of config/steady_lean_t09_s5.yaml (l090_s5, 517 x 414, surfaces exactly 5 cells
# from the centre line) for mode 2, whose three-grid sequence (s2-s4) gave only a bracket.
# Only mode 2 is run (modes 1 and 3 are nulled), on both threads: the sequence s2 -> s5 took
# 97 min on this 2-core machine (s5: 280 759 local steps, 60 min).
# Table and figure: results/tables/steady_lift_lean_t09_s5_mode2.csv.
steady_lift:
  study: lean_t09_s5_mode2
  inputs: {mode1: null, mode3: null}
  grids:
    l090_s5: {nx: 517, ny: 414, dx_min: 0.0008322656, align_edges: true}
resources: {dns_threads: 2}
