# One mode-1 pulse at the paper's resolution (issue 20): the paper's grid (60c x 60c, 409 x 460,
# dx_min 1e-3) with the default campaign's pulse, so its peak and C_W stand beside the converged
# profile's (config/converged.yaml). Overlays config/config.yaml:
#   snakemake --cores 2 results/rom/M0.2/mode1.nc --configfile config/paper_pulse.yaml
# About 2 h on 2 cores (base flow with local steps, then the pulse to t = 30 with RKL2).
modes: [1]
rigid: []
grid: {extent: 60.0, nx: 409, ny: 460, dx_min: 0.001}
solver: {viscous: rkl2, step_independent: true}
baseflow: {local_time_step: true, residual_tol: 3.0e-6}
resources: {dns_threads: 2, baseflow_threads: 2, dns_mem_mb: 4000, dns_runtime_min: 300}
