# `snakemake steady_lift --configfile config/steady_consistent_t8.yaml --cores 2` (overlay of
# config.yaml): check 6's camber lift on a geometrically consistent family at a fixed 8.55 %
# plate (0.085536 c, twice the 4.28 % of config/steady_consistent.yaml), the thickest of the
# four thicknesses from which the trend toward the plate's own 0.9 % is fitted and tested
# (README, "The thickness trend on consistent families"). As there, every grid has a node on
# each edge (grid.align_edges) and dx_min solved (grid.dx_min_placing_surface) so that the
# surfaces lie exactly 2, 3, 4, 5 and 6 cells from the centre line; nx dx_min = 2.91 and
# ny = 0.8 nx. Refinement ratios 1.50, 1.33, 1.25 and 1.20. Local time steps and grid
# sequencing, residual 1e-6 (at 3e-6 the short marches on s2 and s3 leave the lift up to 2e-4
# from its converged value). About 10 min per input on one thread at 3e-6.
body: {thickness: 0.085536, kernel_width: 2.0, pitch_axis: 0.25, bdim_order: 1}
baseflow: {local_time_step: true, residual_tol: 1.0e-6}
steady_lift:
  study: consistent_t8  # table results/tables/steady_lift_consistent_t8.csv, figure likewise
  mach: 0.2
  inputs: {pitch: null, mode1: 0.0017453, mode2: 0.0017453, mode3: 0.0017453}  # null: not run
  sequence: true
  grids:
    c855_s2: {nx: 146, ny: 116, dx_min: 0.0198480, align_edges: true}
    c855_s3: {nx: 220, ny: 176, dx_min: 0.0132855, align_edges: true}
    c855_s4: {nx: 292, ny: 234, dx_min: 0.0099717, align_edges: true}
    c855_s5: {nx: 364, ny: 292, dx_min: 0.0079801, align_edges: true}
    c855_s6: {nx: 438, ny: 350, dx_min: 0.0066512, align_edges: true}
resources: {dns_threads: 2}
