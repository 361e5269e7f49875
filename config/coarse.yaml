# The coarse campaign: the default's 200 x 160 nodes
# over 30 c with dx_min 0.015, edges not aligned (the 0.9 % plate represented about 6 % thick),
# the explicit viscous step, a base flow marched with one global step and one DNS per
# validation frequency fitted over two periods. 39 jobs, 17 of them DNS, 7 min 47 s on 2 cores.
# Overlays config/config.yaml, and reproduces every result docs/ reports for "the coarse grid"
# and the grid-convergence and default studies:
#   snakemake --cores 2 --configfile config/coarse.yaml
# Measured (docs/results/coarse/rom_summary.csv): C_W 1.83 / 1.82 / 0.32 for modes 1-3, 19 / 13 /
# 35 % below the converged campaign's (docs/results/converged/rom_summary.csv); pulse lift at
# peak W_dot 0.822 / 0.817 of piston theory.
grid: {dx_min: 0.015, align_edges: false}
# the plate its results were measured with: the 2-cell kernel, the geometry moving on the grid
body: {kernel_width: 2.0, frame: lab}
solver: {viscous: explicit}
baseflow: {local_time_step: false}
sine: {excitation: single, fit_periods: 2}
# the ERA orders its committed results were identified with (the default's max_order is 22)
sysid: {max_order: 20}
