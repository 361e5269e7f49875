# Models about a base incidence: modes 1-3 at alpha0 = 0, 2, 4 and 6 deg on the default grid,
# M = 0.2. Overlays config/config.yaml:
#   snakemake incidence_sweep --cores 2 --configfile config/incidence.yaml
# (the target before --configfile). One base flow per incidence, the stream turned by alpha0
# (docs/dns.md, "Base incidence"); every pulse, multisine and maneuver run from it; the
# models, their checks and control facts per incidence in results/tables/rom_summary.csv
# (column alpha0) and the figure models_vs_incidence. alpha0 = 0 keeps the default
# campaign's paths (results/dns/M0.2/...); the others are results/dns/M0.2_a{alpha0}/.
# Measured (docs/results/incidence/, docs/validation.md "Models about a base incidence"), run
# before pulse.paired existed (= with --config 'pulse={paired: false}'): 110 jobs, 1 h 14 min on
# 2 cores; mode 2's and mode 3's pulse checks fail at 2-6 deg, from the response's even-order
# part. The +-W pulse pairs below remove it (measured at 6 deg: pulse errors 0.04 % and 0.29 %);
# the sweep with them has not been run yet.
alpha0: [0, 2, 4, 6]
# At incidence the base flow carries lift, so it must be a steady state of the forced runs'
# own scheme: marched with global steps and the step-independent blend (a base flow of local
# steps with the stage blend drifts by 18 % of a pulse's lift at 4 deg on the test grid;
# config.check_config refuses it). The time-accurate march also detects shedding (the residual
# stalls, the lift oscillates) and stops with the Strouhal number.
solver: {step_independent: true}
baseflow: {local_time_step: false}
# identify every model from the odd part of a +W / -W pulse pair (one more pulse per input)
pulse: {paired: true}
