# The full gaze loop of Zhao et al. (pan axis): the visual loop around the joint servo.
#   L(z) = C_g(z) (f / delta) z^-m T_s(z)
# T_s: the linearised pan joint servo closed from its reference to the angle (500 Hz);
# f / delta: image Jacobian gain of camera 2 (f = 6 mm, Zhao et al. III-A; pixel pitch 10 um,
# not stated in the paper, configs/zhao2011/camera_head.yaml) = 600 px/rad for a target on the
# optical axis (small angles); z^-m: one frame of processing latency at 500 fps (III-B: the
# frame captured at k is processed during k and acted on at k + 1); C_g: the gaze law, a PI on
# the weighted image error of eq. (15) (the paper only says the error is minimised; we decide
# k_p + k_i T z/(z - 1), rad/px, docs/verification.md).
system: gaze_loop
description: "Zhao et al. gaze loop (pan): joint servo + weighted-centroid visual loop, 500 Hz"
axis:
  file: ../plants/rsf5a_axis.yaml
servo:
  pid:
    period: 0.002
    kp: 200.0
    kd: 0.6
    derivative_filter_time: 5.0e-4
    output_min: -24.0
    output_max: 24.0
  velocity_gain: 0.0
servo_latency_samples: 0
operating_point_rad: 0.0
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
