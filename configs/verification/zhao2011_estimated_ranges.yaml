# Zhao et al.'s gaze loop verified from the system's own definition: the controller and actuator
# of configs/zhao2011/rotation.yaml as systems/zhao2011/zhao2011_definition.cpp wires them
# (stereo eq. (14) and (7), the Kalman predictor, the weighted-centroid controller eq. (15)-(16)
# with its reference-rate feed-forward, the lost-target rule, the JointServo with its
# feed-forward and the PanTiltPlatform), with an ideal point measurement standing in for the four
# renderers and the vision block (its one frame of latency kept), linearised block by block at
# the operating point and simulated. Replaces zhao_gaze_loop.yaml (a hand-typed visual loop with
# a PI the controller does not have).
# This file: the same loop as zhao2011.yaml with the Monte Carlo over ESTIMATED ranges of the pan
# motor instead of the identified covariance: robustness to the mismatch between the model and a
# real motor, which an identification on simulated data cannot show (docs/zhao2011.md, section 9).
# Run: saccade verify configs/verification/zhao2011_estimated_ranges.yaml --out out/zhao2011_ranges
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
monte_carlo:                           # estimated ranges of the RSF-5A-50 class pan motor (docs/motor-model.md)
  samples: 32
  seed: 3
  min_fraction_passing: 0.95
  parameters:
    resistance: {distribution: normal, mean: 4.0, sd: 0.2}            # +-5 % (1 sd)
    torque_constant: {distribution: normal, mean: 0.02, sd: 0.001}
    load_inertia: {distribution: uniform, min: 1.5e-4, max: 2.5e-4}   # tilt stage about the pan axis, +-25 %
    viscous_friction: {distribution: uniform, min: 5.0e-4, max: 2.0e-3}
