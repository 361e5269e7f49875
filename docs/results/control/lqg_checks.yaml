closed_loop_spectral_radius: 0.9889264608084705
stable: true
disk_gain_margin_db_mode1: 10.931492752170682
disk_phase_margin_deg_mode1: 58.283485165644
disk_gain_margin_db_mode2: 7.81651019039708
disk_phase_margin_deg_mode2: 45.746026873493925
disk_gain_margin_db_mode3: 29.336625571419546
disk_phase_margin_deg_mode3: 86.0902158733101
disk_gain_margin_db_min: 7.81651019039708
disk_phase_margin_deg_min: 45.746026873493925
disk_gain_margin_db_output: 11.180996910081284
disk_phase_margin_deg_output: 59.13821043220599
S_peak: 1.3810379923621205
S_peak_omega: 28.57038701027346
rhp_zeros_z: []
rhp_zeros_s: []
S_at_rhp_zeros: []
bandwidth: 1.8603522332878057
bandwidth_limit: 13.333333333333332
design:
  kind: lqg_servo
  inputs:
  - mode1
  - mode2
  - mode3
  dt: 0.05
  w_max: 0.0035
  w_ddot_max: 0.003
  cl_scale: 0.0032
  integral_time: 1.0
  noise_ratio: 0.01
  W_per_unit_lift:
  - 0.2416286542407888
  - 0.2509731115852047
  - 0.0460475938436853
  lqr_poles_max_abs: 0.9889264608084698
  estimator_poles_max_abs: 0.9875766596901824
