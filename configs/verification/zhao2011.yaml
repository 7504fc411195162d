# Zhao et al.'s gaze loop verified from the system's own definition: the controller and actuator
# of configs/zhao2011/rotation.yaml as systems/zhao2011/zhao2011_definition.cpp wires them
# (stereo eq. (14) and (7), the Kalman predictor, the weighted-centroid controller eq. (15)-(16)
# with its reference-rate feed-forward, the lost-target rule, the JointServo with its
# feed-forward and the PanTiltPlatform), with an ideal point measurement standing in for the four
# renderers and the vision block (its one frame of latency kept), linearised block by block at
# the operating point and simulated. Replaces zhao_gaze_loop.yaml (a hand-typed visual loop with
# a PI the controller does not have).
# Run: saccade verify configs/verification/zhao2011.yaml --out out/zhao2011
system: zhao2011
description: "Zhao et al. gaze loop (pan), configs/zhao2011/rotation.yaml, 500 Hz, camera 2 at 350 mm"
system_config: ../zhao2011/rotation.yaml
operating_point:
  target_position_m: [0.0, 0.0, 0.35]  # the centre of the Fig. 9 circle (IV-A: 35 cm)
loop_break: platform.voltage[0]        # the pan motor's voltage
step_comparison:
  target_offset_m: 0.0035              # 3.5 mm sideways at 350 mm: 10 mrad of pan (the friction dead band, 0.4 mrad, is 4 % of it)
  duration_s: 0.2
spec:
  stable: "== 1"
  gain_margin_db: ">= 6"
  phase_margin_deg: ">= 45"
# step_comparison_error_fraction (in verify.json, 0.042 nominal) is the linear model's fidelity, not a
# spec of the loop: over the Monte Carlo the friction dead band tau_c R / (N K K_p) moves it across 5 %
# (docs/zhao2011.md, section 9), so it is reported, not required.
monte_carlo:                           # the identified pan axis (issue 14, item 5; docs/zhao2011.md, section 9)
  samples: 32
  seed: 3
  min_fraction_passing: 0.95
  # Multivariate normal over J, b, tau_c, K, R, L from the Ceres covariance of the identification of
  # the simulated RSF-5A pan axis carrying the head (configs/identification/motor_chirp.yaml):
  #   saccade simulate configs/identification/motor_chirp.yaml --out out/motor_chirp
  #   saccade identify motor out/motor_chirp/log.csv --out out/motor_chirp/motor.yaml \
  #     --covariance configs/identification/zhao_pan_covariance.yaml
  # Its standard deviations are the noise of that simulated log only (0.02-5.5 %); the mismatch
  # between a model and a real motor is larger, and is what zhao2011_estimated_ranges.yaml samples
  # (R, K +-5 %, inertia +-25 %, friction 0.5-2x). The sampled total inertia J includes the head,
  # which the platform adds itself (ZhaoVerification subtracts it at the operating point's tilt).
  covariance: ../identification/zhao_pan_covariance.yaml
