# The Mach sweep (issue 22): modes 1 and 2 and plunge at M = 0.1, 0.2 and 0.3 on the default
# grid. Overlays config/config.yaml:
#   snakemake mach_sweep --cores 2 --configfile config/mach_sweep.yaml
# (the target before --configfile, which takes every word after it as a file)
# builds the pulses, the models, results/tables/mach_sweep.csv and figure pulse_vs_mach
# (`snakemake --configfile config/mach_sweep.yaml` alone runs the whole campaign at each Mach).
modes: [1, 2]
rigid: [plunge]
mach: [0.1, 0.2, 0.3]
figures: {pulse_inputs: [mode1, mode2]}
