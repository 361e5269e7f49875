# The Mach sweep: modes 1 and 2 at M = 0.1, 0.2 and 0.3 on the default grid.
# Overlays config/config.yaml:
#   snakemake mach_sweep --cores 2 --configfile config/mach_sweep.yaml
# (the target before --configfile, which takes every word after it as a file)
# builds the pulses, the models, results/tables/mach_sweep.csv and figure pulse_vs_mach
# (`snakemake --configfile config/mach_sweep.yaml` alone runs the whole campaign at each Mach).
# The coarse grid's sweep (docs/results/coarse/): --configfile config/coarse.yaml
# config/mach_sweep.yaml.
modes: [1, 2]
# plunge (rigid: [plunge]) is left out: its quasi-steady lift is ~0, and the identification's
# settling check, relative to that lift, fails at M = 0.3 (drift 1.18 % of 0.00069 against 1 %)
rigid: []
mach: [0.1, 0.2, 0.3]
# the step grows with M (acoustic limit), and the stage blend's steady state moves with the step
# (docs/dns.md): with it mode 1's C_W fell 4 % per 0.1 in M on the coarse grid. The
# step-independent blend relaxes over the grid's free-stream explicit step instead, which on
# the default grid is the viscous limit, the same at every M of the sweep.
solver: {step_independent: true}
figures: {pulse_inputs: [mode1, mode2]}
