closed_loop_spectral_radius: 0.9891788758559655
stable: true
disk_gain_margin_db_mode1: 10.546104853467682
disk_phase_margin_deg_mode1: 56.92160335109155
disk_gain_margin_db_mode2: 7.748639509804789
disk_phase_margin_deg_mode2: 45.432727020779666
disk_gain_margin_db_mode3: 28.857447355911688
disk_phase_margin_deg_mode3: 85.86864954576556
disk_gain_margin_db_min: 7.748639509804789
disk_phase_margin_deg_min: 45.432727020779666
disk_gain_margin_db_output: 10.89789331002722
disk_phase_margin_deg_output: 58.16677552276624
S_peak: 1.3987867147707016
S_peak_omega: 28.76183983517848
rhp_zeros_z: []
rhp_zeros_s: []
S_at_rhp_zeros: []
bandwidth: 2.0426913170008576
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
  - 0.24026399336904627
  - 0.22819391929587862
  - 0.04914975400976268
  lqr_poles_max_abs: 0.989178875855966
  estimator_poles_max_abs: 0.9881627022633552
