# `snakemake steady_lift --configfile config/steady_consistent_t3.yaml --cores 2` (overlay of
# config.yaml): check 6's camber lift on a geometrically consistent family at a fixed 3.0 %
# plate, the second thickness of the trend toward the plate's own 0.9 % (the first is
# config/steady_consistent.yaml at 4.28 %). As there, every grid has a node on each edge
# (grid.align_edges) and dx_min solved (grid.dx_min_placing_surface) so that the surfaces lie
# exactly 2, 3 and 4 cells from the centre line; nx dx_min = 2.92 and ny = 0.8 nx, as on the
# 4.28 % family (2.89). Refinement ratios 1.50 and 1.33. Local time steps and grid sequencing,
# residual 3e-6: below it the lift changes by less than 2e-5 of its value (the 4.28 % s5 runs),
# and the march is about half as long as to 1e-6. About 1 h per input on 2 cores.
body: {thickness: 0.03, kernel_width: 2.0, pitch_axis: 0.25, bdim_order: 1}
baseflow: {local_time_step: true, residual_tol: 3.0e-6}
steady_lift:
  study: consistent_t3  # table results/tables/steady_lift_consistent_t3.csv, figure likewise
  mach: 0.2
  inputs: {pitch: null, mode1: 0.0017453, mode2: 0.0017453, mode3: 0.0017453}  # null: not run
  sequence: true
  grids:
    c300_s2: {nx: 400, ny: 320, dx_min: 0.0073043, align_edges: true}
    c300_s3: {nx: 600, ny: 480, dx_min: 0.0048740, align_edges: true}
    c300_s4: {nx: 800, ny: 640, dx_min: 0.0036567, align_edges: true}
resources: {dns_threads: 2}
