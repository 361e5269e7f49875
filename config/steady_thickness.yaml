# `snakemake steady_lift --configfile config/steady_thickness.yaml --cores 2` (overlay of
# config.yaml): check 6's mode-1 camber lift on three grids with the represented plate held at
# one thickness, so that refining the grid no longer also thins the plate. The plate is
# 0.030185 c thick (3.0 %): the coarsest grid's kernel-limited thickness 4 dx_min, so on that grid
# the body is the one of the default study's 400 x 320 run, and on the two finer grids the
# plate is resolved by 5.7 and 8 cells. The grid names carry the thickness, so the files do not
# collide with the other studies' (results/steady_lift/t3_*/mode1.nc); the table
# is results/tables/steady_lift_thickness.csv. Local time steps and
# grid sequencing; about 30 min on 2 cores. For the 4.28 % family use thickness 0.042768 on
# the 282 x 226, 400 x 320 and 566 x 452 grids (README, "Steady lift").
body: {thickness: 0.030185, kernel_width: 2.0, pitch_axis: 0.25, bdim_order: 1}
baseflow: {local_time_step: true}
steady_lift:
  study: thickness  # table results/tables/steady_lift_thickness.csv, figure likewise
  mach: 0.2
  inputs: {pitch: null, mode1: 0.0017453, mode2: null, mode3: null}  # null: not run
  sequence: true
  grids:
    t3_xfine: {nx: 400, ny: 320, dx_min: 0.0075}
    t3_xxfine: {nx: 566, ny: 452, dx_min: 0.0053}
    t3_x3fine: {nx: 800, ny: 640, dx_min: 0.00375}
resources: {dns_threads: 2}
