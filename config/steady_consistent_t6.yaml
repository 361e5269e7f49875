# `snakemake steady_lift --configfile config/steady_consistent_t6.yaml --cores 2` (overlay of
# config.yaml): check 6's camber lift on a geometrically consistent family at a fixed 6.0 %
# plate, the third thickness of the trend toward the plate's own 0.9 % (with
# config/steady_consistent_t3.yaml at 3.0 %, steady_consistent.yaml at 4.28 % and
# steady_consistent_t8.yaml at 8.55 %). As there, every grid has a node on each edge
# (grid.align_edges) and dx_min solved (grid.dx_min_placing_surface) so that the surfaces lie
# exactly 2, 3, 4 and 5 cells from the centre line; nx dx_min = 2.91 and ny = 0.8 nx.
# Refinement ratios 1.50, 1.33 and 1.25. Local time steps and grid sequencing, residual 1e-6:
# at 3e-6 the short sequenced marches on s3 leave the lift up to 6e-4 from its converged value,
# which moves f0 by up to 2e-3. 12-15 min per input on one thread at 3e-6.
body: {thickness: 0.06, kernel_width: 2.0, pitch_axis: 0.25, bdim_order: 1}
baseflow: {local_time_step: true, residual_tol: 1.0e-6}
steady_lift:
  study: consistent_t6  # table results/tables/steady_lift_consistent_t6.csv, figure likewise
  mach: 0.2
  inputs: {pitch: null, mode1: 0.0017453, mode2: 0.0017453, mode3: 0.0017453}  # null: not run
  sequence: true
  grids:
    c600_s2: {nx: 204, ny: 164, dx_min: 0.0142389, align_edges: true}
    c600_s3: {nx: 306, ny: 244, dx_min: 0.0095056, align_edges: true}
    c600_s4: {nx: 408, ny: 326, dx_min: 0.0071352, align_edges: true}
    c600_s5: {nx: 510, ny: 408, dx_min: 0.0057106, align_edges: true}
resources: {dns_threads: 2}
