# One mode-1 pulse at the paper's resolution: the paper's grid (60c x 60c, 409 x 460,
# dx_min 1e-3) with the default campaign's pulse, so its peak and C_W stand beside the converged
# profile's (config/converged.yaml). Overlays config/config.yaml:
#   snakemake --cores 2 results/dns/M0.2/pulse/mode1.nc --configfile config/paper_pulse.yaml
# Measured on 2 cores: the base flow with local steps 40 min, the pulse with RKL2 1.64 h; the
# identification's settling check fails at t = 20 (docs/results/README.md).
modes: [1]
rigid: []
grid: {extent: 60.0, nx: 409, ny: 460, dx_min: 0.001, align_edges: false}
sine: {excitation: single, fit_periods: 2}
solver: {viscous: rkl2, step_independent: true}
# the base flow to residual 2e-3 (t = 1.5 at this grid's viscous step): its lift is zero
# by symmetry at any residual, and on the lean s2 grid the pulse peak from a base flow marched
# to t = 0.55 equals the converged one's to 7e-5 (docs/validation.md)
baseflow: {local_time_step: true, residual_tol: 2.0e-3}
resources: {dns_threads: 2, baseflow_threads: 2, dns_mem_mb: 4000, dns_runtime_min: 300}
# the pulse to t = 20, not 30: a run to 30 (2.5 h on 2 cores) is long for a laptop
# beside the base flow; identified from records cut at t = 20, mode 1's C_W is 0.22 % (default
# grid) and 0.18 % (lean s2) above the values from t = 30
pulse: {t_end: 20.0}
