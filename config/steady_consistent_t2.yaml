# `snakemake steady_lift --configfile config/steady_consistent_t2.yaml --cores 2` (overlay of
# config.yaml): check 6's camber lift on a geometrically consistent family at a fixed 2.0 %
# plate, the thinnest of the five thicknesses from which the trend toward the plate's own
# 0.9 % is fitted and tested (README, "Four thicknesses" and "A family at 2 %"). As there, every
# grid has a node on each edge (grid.align_edges) and dx_min solved
# (grid.dx_min_placing_surface) so that the surfaces lie exactly 2, 3 and 4 cells from the
# centre line; nx dx_min = 2.91 and ny = 0.8 nx (rounded to even). Refinement ratios 1.50 and
# 1.33. Local time steps and grid sequencing, residual 3e-6: the marches here are long
# (26 000 / 36 700 / about 60 000 local steps; the viscous limit sets the step, so their number
# grows as dx_min^-2), and the runs' last change per unit W is in the table's iterative_change
# column. About 20 min / 45 min / 2.1-2.5 h per input on one thread.
body: {thickness: 0.02, kernel_width: 2.0, pitch_axis: 0.25, bdim_order: 1}
baseflow: {local_time_step: true, residual_tol: 3.0e-6}
steady_lift:
  study: consistent_t2  # table results/tables/steady_lift_consistent_t2.csv, figure likewise
  mach: 0.2
  inputs: {pitch: null, mode1: 0.0017453, mode2: 0.0017453, mode3: 0.0017453}  # null: not run
  sequence: true
  grids:
    c200_s2: {nx: 592, ny: 474, dx_min: 0.0049117, align_edges: true}
    c200_s3: {nx: 888, ny: 710, dx_min: 0.0032763547, align_edges: true}
    c200_s4: {nx: 1184, ny: 948, dx_min: 0.0024578754, align_edges: true}
resources: {dns_threads: 2}
