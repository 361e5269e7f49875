# `snakemake steady_lift --configfile config/steady_fine.yaml --cores 2` (overlay of config.yaml):
# check 6's camber study on six grids of the grid_convergence family, dx_min 0.0212 down to
# 0.00375 (effective plate thickness 8.6 % down to 1.5 %). Each grid starts from the converged
# flow of the one before it (sequence: true), so the runs of one input go in series.
# The marches use local time steps (baseflow.local_time_step; README, "Local time stepping"):
# 2.4x fewer steps than one global step on 400 x 320, and the same steady lift to 1.3e-4 there.
# Cost on 2 cores, per input, with one global step: about 2 h, most of it the finest grid
# (800 x 640, viscous time step 1.4e-4, 72 min); local steps cut that. The results go to
# results/steady_lift/ and results/tables/steady_lift.csv, as for the default study.
baseflow: {local_time_step: true}
steady_lift:
  mach: 0.2
  inputs: {pitch: null, mode1: 0.0017453, mode2: 0.0017453, mode3: null}  # null: not run
  sequence: true
  grids:
    coarse: {nx: 142, ny: 114, dx_min: 0.0212}
    medium: {nx: 200, ny: 160, dx_min: 0.015}
    fine: {nx: 282, ny: 226, dx_min: 0.0106}
    xfine: {nx: 400, ny: 320, dx_min: 0.0075}
    xxfine: {nx: 566, ny: 452, dx_min: 0.0053}
    x3fine: {nx: 800, ny: 640, dx_min: 0.00375}
resources: {dns_threads: 2}
