closed_loop_spectral_radius: 0.9918442437151328
stable: true
disk_gain_margin_db_mode1: 10.966743150091068
disk_phase_margin_deg_mode1: 58.40551738056745
disk_gain_margin_db_mode2: 8.009035116975182
disk_phase_margin_deg_mode2: 46.625234130071064
disk_gain_margin_db_mode3: 27.672115531760085
disk_phase_margin_deg_mode3: 85.2652221741354
disk_gain_margin_db_min: 8.009035116975182
disk_phase_margin_deg_min: 46.625234130071064
disk_gain_margin_db_output: 10.751387702635819
disk_phase_margin_deg_output: 57.65337970851656
S_peak: 1.408207097926215
S_peak_omega: 28.76183983517848
rhp_zeros_z: []
rhp_zeros_s: []
S_at_rhp_zeros: []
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
  - 0.2704365173908734
  - 0.2697212303939666
  - 0.04785211656226368
  lqr_poles_max_abs: 0.9918312894145016
  estimator_poles_max_abs: 0.9918442437151334
