# `snakemake steady_lift --configfile config/steady_consistent.yaml --cores 2` (overlay of
# config.yaml): check 6's camber lift of modes 1-3 on a geometrically consistent grid family.
# The lift of these modes depends by several percent on where the plate's edges and surfaces fall
# between the nodes (README, "Sub-cell position of the edges and surfaces"), so a family whose
# grids put them at different sub-cell positions scatters instead of converging. Here every
# grid has (a) a node on each edge (grid.align_edges) and (b) dx_min solved so that the plate's
# surfaces (thickness 0.042768 c, 4.28 %) lie exactly 2, 3, 4 and 5 cells from the centre line,
# half-way between two nodes (the thinning family has them at 1.90-1.98 cells: h_eff = 2 dx_min).
# Refinement ratios 1.50, 1.33 and 1.25. On these four grids the lift follows
# f0 + a h + b h^2 (table columns mixed_*, validation.mixed_order_extrapolation); the power law
# through three grids (order, extrapolated, gci_fine) gives a false low order for modes 1 and 3.
# Local time steps and grid sequencing; 35-45 min per input on 2 cores, 22-37 of them on the
# finest grid.
body: {thickness: 0.042768, kernel_width: 2.0, pitch_axis: 0.25, bdim_order: 1}
baseflow: {local_time_step: true}
steady_lift:
  study: consistent  # table results/tables/steady_lift_consistent.csv, figure likewise
  mach: 0.2
  inputs: {pitch: null, mode1: 0.0017453, mode2: 0.0017453, mode3: 0.0017453}  # null: not run
  sequence: true
  grids:
    c428_s2: {nx: 282, ny: 226, dx_min: 0.0102970, align_edges: true}
    c428_s3: {nx: 420, ny: 336, dx_min: 0.0068709, align_edges: true}
    c428_s4: {nx: 562, ny: 448, dx_min: 0.0051557, align_edges: true}
    c428_s5: {nx: 700, ny: 560, dx_min: 0.0041255, align_edges: true}
resources: {dns_threads: 2}
