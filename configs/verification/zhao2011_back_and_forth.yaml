# Zhao et al.'s gaze loop of the back-and-forth experiment (configs/zhao2011/back_and_forth.yaml:
# Fig. 10, its constant-acceleration target filter, docs/zhao2011.md section 9) verified from the
# system's own definition as zhao2011.yaml does for the rotation, at the middle of the motion:
# the target at 600 mm, camera 3 selected (z_23 = 453 mm < 600 mm < z_34 = 732 mm).
# Run: saccade verify configs/verification/zhao2011_back_and_forth.yaml --out out/zhao2011_back_and_forth
system: zhao2011
description: "Zhao et al. gaze loop (pan), configs/zhao2011/back_and_forth.yaml, 500 Hz, camera 3 at 600 mm"
system_config: ../zhao2011/back_and_forth.yaml
operating_point:
  target_position_m: [0.0, 0.0, 0.6]
loop_break: platform.voltage[0]        # the pan motor's voltage
step_comparison:
  target_offset_m: 0.003               # 3 mm sideways at 600 mm, 5 mrad of pan: inside the innovation gate (8 sigma of 0.5 mm)
  duration_s: 0.2
spec:
  stable: "== 1"
  gain_margin_db: ">= 6"
  phase_margin_deg: ">= 45"
monte_carlo:                           # the identified pan axis, as zhao2011.yaml
  samples: 32
  seed: 3
  min_fraction_passing: 0.95
  covariance: ../identification/zhao_pan_covariance.yaml
