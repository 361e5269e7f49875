# The paper's setup (use with: snakemake --cores all --configfile config/paper.yaml).
# Overlays config/config.yaml. Grid 60c x 60c, 409 x 460 cells, dx_min = 1e-3, modes 1-10,
# pulse of 0.001 c/U with a = 1000 (W_max = 0.0017453), M = 0.2, Re = 100. Days of CPU time.
modes: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
mach: [0.2]
reynolds: 100.0
body: {thickness: 0.009}
grid: {extent: 60.0, nx: 409, ny: 460, dx_min: 0.001, align_edges: false}
# the explicit scheme and one DNS per frequency (paper_pulse.yaml: RKL2)
solver: {viscous: explicit}
baseflow: {local_time_step: false}
pulse: {w_max: 0.0017453, a: 1000.0, t1: 0.01, t2: 0.011, t_end: 40.0, dt_output: 0.01,
        dt_output_fine: 0.0001, t_fine: 0.5}
sine: {omega: [0.1, 0.3, 1.0, 3.0, 10.0], settle_time: 20.0, dt_output: 0.001, excitation: single,
       fit_periods: 2}
resources: {dns_threads: 2, dns_mem_mb: 8000, dns_runtime_min: 10080}
grid_convergence:
  grids:
    # names as in config.yaml (overlays merge per key); medium is the paper's grid
    coarse: {nx: 205, ny: 230, dx_min: 0.002}
    medium: {nx: 409, ny: 460, dx_min: 0.001}
    fine: {nx: 818, ny: 920, dx_min: 0.0005}
