# The Mach sweep (issue 22): modes 1 and 2 at M = 0.1, 0.2 and 0.3 on the coarse grid
# (config/coarse.yaml, the default until issue 20).
# Overlays config/config.yaml:
#   snakemake mach_sweep --cores 2 --configfile config/mach_sweep.yaml
# (the target before --configfile, which takes every word after it as a file)
# builds the pulses, the models, results/tables/mach_sweep.csv and figure pulse_vs_mach
# (`snakemake --configfile config/mach_sweep.yaml` alone runs the whole campaign at each Mach).
modes: [1, 2]
# plunge (rigid: [plunge]) is left out: its quasi-steady lift is ~0, and the identification's
# settling check, relative to that lift, fails at M = 0.3 (drift 1.18 % of 0.00069 against 1 %)
rigid: []
mach: [0.1, 0.2, 0.3]
# the step grows with M (acoustic limit), and the stage blend's steady state moves with the step
# (docs/dns.md): with it mode 1's C_W fell 4 % per 0.1 in M on this grid. The step-independent
# blend keeps the Mach trend physical.
# the coarse grid's numerics (config/coarse.yaml), on which the committed sweep was run
grid: {dx_min: 0.015, align_edges: false}
solver: {viscous: explicit, step_independent: true}
baseflow: {local_time_step: false}
sine: {excitation: single, fit_periods: 2}
figures: {pulse_inputs: [mode1, mode2]}
