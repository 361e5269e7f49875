# A finer default-sized campaign (issue 20): the same 200 x 160 nodes with dx_min 0.004 (edges
# aligned), RKL2 super-time-stepping of the viscous terms and one multisine validation run per
# mode. Overlays config/config.yaml:
#   snakemake --cores 2 --configfile config/fine_campaign.yaml
# Measured (docs/results/README.md): 22 min on 2 cores; C_W 5 / 2 / 11 % below the converged
# values for modes 1-3 (the default grid: 20 / 8 / 43 %), pulse lift at peak W_dot 0.914 and
# 0.906 of piston theory for modes 1 and 3 (the default grid: 0.82). The stage blend (not the
# step-independent one): on this grid it gives 0.9 % more peak at the same cost.
grid: {extent: 30.0, nx: 200, ny: 160, dx_min: 0.004, align_edges: true}
solver: {viscous: rkl2}
sine: {excitation: multisine}
