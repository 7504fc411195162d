# The gaze loop of Zhao et al. (pan axis): the visual loop around the joint servo.
#   L(z) = C_g(z) (f / delta) z^-m T_s(z)
# T_s: the servo-step system of configs/step/pan_step.yaml, its diagram linearised at rest and
# closed from its reference to the angle (500 Hz); f / delta: image Jacobian gain of camera 2
# (f = 6 mm, Zhao et al. III-A; pixel pitch 10 um, not stated in the paper,
# configs/zhao2011/camera_head.yaml) = 600 px/rad for a target on the optical axis (small
# angles); z^-m: one frame of processing latency at 500 fps (III-B: the frame captured at k is
# processed during k and acted on at k + 1); C_g: a PI on the weighted image error of eq. (15)
# (the paper only says the error is minimised; we decide k_p + k_i T z/(z - 1), rad/px,
# docs/verification.md). The visual part is still by hand: Zhao et al.'s diagram has no public
# builder to linearise yet (docs/verification.md, "What remains").
system: gaze_loop
description: "Zhao et al. gaze loop (pan): joint servo (configs/step/pan_step.yaml) + a PI visual loop, 500 Hz"
system_config: ../step/pan_step.yaml
operating_point:
  angle_rad: 0.0
vision:
  focal_length_m: 0.006          # 6.0 mm, camera 2, Zhao et al. III-A
  pixel_pitch: 10.0e-6         # 10 um, configs/zhao2011/camera_head.yaml
  latency_frames: 1
gaze:
  kp_rad_per_px: 0.0
  ki_rad_per_px_s: 0.05          # loop integrator gain k_i f/delta = 30 /s
spec:
  gain_margin_db: ">= 6"
  phase_margin_deg: ">= 45"
  overshoot_pct: "<= 10"
  settling_time_s: "<= 0.3"
  stable: "== 1"
