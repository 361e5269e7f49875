# End-to-end test (tests/test_workflow_e2e.py): tiny grid, short times, two modes, one
# frequency. Checks the plumbing, not the physics: its models are not expected to validate.
# The default's numerics (RKL2, local-step base flow, aligned edges, one multisine per mode).
modes: [1, 2]
mach: [0.2]
grid: {extent: 10.0, nx: 48, ny: 40, dx_min: 0.05}
solver: {sponge_width: 2.5}
baseflow: {residual_tol: 5.0e-3, t_max: 30.0}
pulse: {a: 100.0, t1: 0.05, t2: 0.06, t_end: 8.0, dt_output: 0.01, dt_output_fine: 0.002,
        t_fine: 0.3}
sine: {omega: [2.0], settle_time: 1.0, fit_periods: 1, ramp_periods: 0.5, dt_output: 0.01}
maneuvers:
  combined:
    corners: [0.5, 1.0, 1.5, 2.0]
    t_end: 3.0
    dt_output: 0.01
    inputs: {mode1: {w_max: 0.01}, mode2: {w_max: -0.005}}
figures: {dpi: 60}
# the tiny run (t_end 8) is too short to settle: its mode-1 lift still drifts ~50% (plumbing only)
sysid: {settle_tol: 1.0}
